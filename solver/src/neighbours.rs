//! Neighbour search: a cell-linked list with square cells of the kernel
//! support, particles sorted by cell (counting sort, stable).
//!
//! After [`CellGrid::rebuild`] the particles of cell k are the contiguous
//! index range `starts[k]..starts[k + 1]`, cells numbered row by row
//! (k = cy * ncx + cx). The 3 x 3 cells around a particle are therefore 3
//! contiguous ranges, one per row, which the pair loop walks in a fixed
//! order. The grid is padded by one empty cell on every side so that no
//! range needs a bounds check.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use crate::particles::{Particles, PermuteScratch, kind::FLUID};
use crate::tasks::STREAM_MIN_LEN;

/// The cell-linked list of one step.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    x0: f64,
    y0: f64,
    inv_cell: f64,
    ncx: usize,
    ncy: usize,
    /// First particle of each cell; `starts[ncells]` = number of particles.
    starts: Vec<u32>,
    /// Cell of each particle (sorted order).
    cells: Vec<u32>,
    order: Vec<u32>,
    cursor: Vec<u32>,
    /// The cells in the new order while it is made (swapped with `cells`).
    sorted_cells: Vec<u32>,
    scratch: PermuteScratch,
}

impl CellGrid {
    /// Sorts `particles` by cell (cells of side `cell_size`, at least the
    /// largest pair support) and rebuilds the cell ranges. Stable: particles
    /// in one cell keep their previous relative order, so the result depends
    /// only on the particle state, never on threads.
    pub fn rebuild(&mut self, particles: &mut Particles, cell_size: f64) {
        let n = particles.len();
        let (x, y) = (&particles.x, &particles.y);
        let [xmin, xmax, ymin, ymax] = bounds(x, y);
        self.inv_cell = 1.0 / cell_size;
        // One and a half cells of margin: the extreme particles land in the
        // second cell from the edge whatever the round-off.
        self.x0 = xmin - 1.5 * cell_size;
        self.y0 = ymin - 1.5 * cell_size;
        self.ncx = ((xmax - self.x0) * self.inv_cell) as usize + 2;
        self.ncy = ((ymax - self.y0) * self.inv_cell) as usize + 2;
        // The 3 x 3 rows are ascending and disjoint (NeighbourList's rows
        // are sorted) only with at least three cells a row.
        debug_assert!(self.ncx >= 3, "{} cells a row", self.ncx);
        let ncells = self.ncx * self.ncy;

        let (x0, y0, inv, ncx) = (self.x0, self.y0, self.inv_cell, self.ncx);
        self.cells.clear();
        self.cells.par_extend(
            (x, y)
                .into_par_iter()
                .with_min_len(STREAM_MIN_LEN)
                .map(|(&x, &y)| cell_number(x, y, x0, y0, inv, ncx)),
        );
        // Counting sort: histogram, exclusive prefix sum, scatter (serial,
        // a few passes over 4-byte counts; the gathers below are the cost).
        self.starts.clear();
        self.starts.resize(ncells + 1, 0);
        for &c in &self.cells {
            self.starts[c as usize + 1] += 1;
        }
        for k in 0..ncells {
            self.starts[k + 1] += self.starts[k];
        }
        self.order.clear();
        self.order.resize(n, 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.starts[..ncells]);
        for (i, &c) in self.cells.iter().enumerate() {
            let slot = &mut self.cursor[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        particles.permute(&self.order, &mut self.scratch);
        let cells = &self.cells;
        self.sorted_cells.clear();
        self.sorted_cells.par_extend(
            self.order
                .par_iter()
                .with_min_len(STREAM_MIN_LEN)
                .map(|&k| cells[k as usize]),
        );
        std::mem::swap(&mut self.cells, &mut self.sorted_cells);
    }

    /// The order of the last [`CellGrid::rebuild`]: position k now holds
    /// the particle that was at `order()[k]` before it.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// The three index ranges (rows below, at and above) of the 3 x 3 cells
    /// around particle `i` (sorted order), in that fixed order.
    #[inline]
    pub fn neighbour_rows(&self, i: usize) -> [Range<usize>; 3] {
        let c = self.cells[i] as usize;
        let row = |k: usize| self.starts[k - 1] as usize..self.starts[k + 2] as usize;
        [row(c - self.ncx), row(c), row(c + self.ncx)]
    }

    /// Number of cells (with the padding).
    pub fn cell_count(&self) -> usize {
        self.ncx * self.ncy
    }
}

/// Particles per block of the list build and of the pair loop: blocks are
/// processed in parallel and joined in index order, so nothing depends on
/// the thread count. 128 rather than 512: the paper's res-4 case (1,314
/// particles) then splits into 11 blocks, not 3 for two threads (2-thread
/// bench 1.27x faster, the same bytes).
pub const BLOCK: usize = 128;

/// List builds so far in this process, over all lists: a build's number
/// ([`NeighbourList::generation`]) names it alone, so the pair cache, which
/// trusts the slots it recorded for a build, never replays them over
/// another list's build of the same count.
static BUILDS: AtomicU64 = AtomicU64::new(0);

/// A Verlet neighbour list: for each particle, the particles that were
/// within the pair support plus a `skin` when it was built, in the fixed
/// walk order of [`CellGrid::neighbour_rows`], which is ascending index
/// order since a grid row has at least three cells. Compressed rows: the
/// candidates of particle i are `j[start[i]..start[i + 1]]`.
///
/// Why: at the physical c0 a particle moves about 1e-3 d0 per step, so the
/// cell sort and the 3 x 3 cell walk (about 52 candidates for 19 pairs) can
/// be done once per hundreds of steps; the passes in between walk about 24
/// candidates. The list stays exact (never misses a pair) while
/// `2 max|x - x_ref| + support max(h - h_ref) <= skin`: a pair closer than
/// `support hbar` now was closer than `support hbar_ref + skin` at the build.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    start: Vec<u32>,
    j: Vec<u32>,
    /// For slot (i, j): the slot of (j, i) in j's row (the list is
    /// symmetric: its test is).
    mate: Vec<u32>,
    /// In the first `upper_count[i]` slots of i's candidate range: the
    /// positions (0-based in the row) of i's candidates j > i, in row order.
    /// The pair loop evaluates each pair from its lower index: this lets it
    /// walk those without testing every candidate.
    upper: Vec<u32>,
    /// Candidates j > i of each particle i.
    upper_count: Vec<u32>,
    /// Which build this is, unique in the process (see [`BUILDS`]): a
    /// cache of per-slot data is valid for one build.
    generation: u64,
    x_ref: Vec<f64>,
    y_ref: Vec<f64>,
    h_ref: Vec<f64>,
    skin: f64,
}

impl NeighbourList {
    /// Candidates of particle i (indices in the current memory order).
    #[inline]
    pub fn candidates(&self, i: usize) -> &[u32] {
        &self.j[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The candidate in slot `slot` of the flat slot arrays.
    #[inline]
    pub fn candidate(&self, slot: usize) -> usize {
        self.j[slot] as usize
    }

    /// Offset of particle i's first candidate in the flat slot arrays.
    #[inline]
    pub fn offset(&self, i: usize) -> usize {
        self.start[i] as usize
    }

    /// The positions in i's row ([`NeighbourList::candidates`]) of its
    /// candidates j > i, in row order.
    #[inline]
    pub fn upper(&self, i: usize) -> &[u32] {
        let first = self.start[i] as usize;
        &self.upper[first..first + self.upper_count[i] as usize]
    }

    /// The slot of pair (j, i) for the slot of pair (i, j).
    #[inline]
    pub fn mate(&self, slot: usize) -> usize {
        self.mate[slot] as usize
    }

    /// Total candidate slots (the size of per-slot caches).
    pub fn slots(&self) -> usize {
        self.j.len()
    }

    /// The positions x, y and smoothing lengths h of the list's build (memory
    /// order), `None` before the first build: with the memory order, all a
    /// checkpoint needs to build the same list again.
    pub fn reference(&self) -> Option<[&[f64]; 3]> {
        (!self.start.is_empty()).then_some([&self.x_ref[..], &self.y_ref[..], &self.h_ref[..]])
    }

    /// Forgets the list: the next [`NeighbourList::is_stale`] is true.
    pub fn invalidate(&mut self) {
        self.start.clear();
    }

    /// True when the list may miss a pair of the current state: never
    /// built, another particle count, or moved or grown past the skin.
    pub fn is_stale(&self, particles: &Particles, support: f64) -> bool {
        if self.x_ref.len() != particles.len() || self.start.is_empty() {
            return true;
        }
        let (moved2, grown) = (0..particles.len())
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .map(|i| {
                let dx = particles.x[i] - self.x_ref[i];
                let dy = particles.y[i] - self.y_ref[i];
                (dx * dx + dy * dy, particles.h[i] - self.h_ref[i])
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        2.0 * moved2.sqrt() + support * grown > self.skin
    }

    /// Builds the list for the current state of `particles`, which `grid`
    /// was rebuilt for (sorted by cell): j is a candidate of i when
    /// |x_ij| < support hbar_ij + skin and one of them is fluid. The grid's cells must be at least
    /// `support h_max + skin` wide.
    pub fn build(&mut self, grid: &CellGrid, particles: &Particles, support: f64, skin: f64) {
        let n = particles.len();
        let (x, y, h, kind) = (&particles.x, &particles.y, &particles.h, &particles.kind);
        // Wall-wall pairs add nothing to any sum (a wall particle's density
        // follows its fluid neighbours only, and walls are not accelerated):
        // leaving them out saves their kernel evaluations.
        let blocks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let range = b * BLOCK..((b + 1) * BLOCK).min(n);
                let mut counts = Vec::with_capacity(range.len());
                let mut js = Vec::with_capacity(range.len() * 32);
                for i in range {
                    let before = js.len();
                    let rows = grid.neighbour_rows(i);
                    // Every particle of the rows is written at the list's end,
                    // which advances past it when it is a candidate: about
                    // half are, and a branch on it mispredicted (counted:
                    // 3.9 of the modern case's 15 M mispredicts).
                    js.resize(before + rows.iter().map(|r| r.len()).sum::<usize>(), 0);
                    let out = &mut js[before..];
                    let (xi, yi, hi, fluid_i) = (x[i], y[i], h[i], kind[i] == FLUID);
                    let mut found = 0;
                    for row in rows {
                        let first = row.start;
                        let (xs, ys) = (&x[row.clone()], &y[row.clone()]);
                        let (hs, kinds) = (&h[row.clone()], &kind[row]);
                        let cells = xs.iter().zip(ys).zip(hs).zip(kinds).enumerate();
                        for (k, (((&xk, &yk), &hk), &kind_k)) in cells {
                            let k = first + k;
                            let (dx, dy) = (xi - xk, yi - yk);
                            let reach = support * 0.5 * (hi + hk) + skin;
                            out[found] = k as u32;
                            let close = dx * dx + dy * dy < reach * reach;
                            // Wall-wall pairs are left out (see above).
                            found += usize::from((k != i) & close & (fluid_i | (kind_k == FLUID)));
                        }
                    }
                    let end = before + found;
                    js.truncate(end);
                    counts.push((end - before) as u32);
                }
                (counts, js)
            })
            .collect();
        self.start.clear();
        self.start.push(0);
        let mut last = 0;
        for &count in blocks.iter().flat_map(|(counts, _)| counts) {
            last += count;
            self.start.push(last);
        }
        // The blocks' rows joined in parallel: the serial copy was about a
        // twentieth of a 1-thread build.
        let mut j = std::mem::take(&mut self.j);
        j.resize(last as usize, 0);
        self.split_at_blocks(&mut j)
            .into_par_iter()
            .zip(&blocks)
            .for_each(|(to, (_, js))| to.copy_from_slice(js));
        self.j = j;
        self.find_mates();
        [
            (&mut self.x_ref, x),
            (&mut self.y_ref, y),
            (&mut self.h_ref, h),
        ]
        .into_par_iter()
        .for_each(|(to, from)| to.clone_from(from));
        self.skin = skin;
        self.generation = BUILDS.fetch_add(1, Ordering::Relaxed) + 1;
    }

    /// Which build the list is: it changes with every build and no two
    /// lists' builds share it (a copy of a list shares its build's).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// How many particles the list was built for.
    pub fn particles(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
}

impl NeighbourList {
    /// Fills `mate` (each slot (i, j)'s position of i in j's row) and the
    /// rows' upper candidates ([`NeighbourList::upper`]).
    fn find_mates(&mut self) {
        let (n, slots) = (self.particles(), self.slots());
        let (mut mate, mut upper) = (
            std::mem::take(&mut self.mate),
            std::mem::take(&mut self.upper),
        );
        let mut upper_count = std::mem::take(&mut self.upper_count);
        mate.resize(slots, 0);
        upper.resize(slots, 0);
        upper_count.resize(n, 0);
        let list = &*self;
        list.split_at_blocks(&mut mate)
            .into_par_iter()
            .zip(list.split_at_blocks(&mut upper))
            .zip(upper_count.par_chunks_mut(BLOCK))
            .enumerate()
            .for_each(|(b, ((mates, upper), upper_count))| {
                let base = list.offset(b * BLOCK);
                for (k, upper_count) in upper_count.iter_mut().enumerate() {
                    let i = b * BLOCK + k;
                    let first = list.offset(i) - base;
                    let (mates, row_upper) = (&mut mates[first..], &mut upper[first..]);
                    let mut count = 0;
                    for (k, &j) in list.candidates(i).iter().enumerate() {
                        // Rows are in ascending index order (the walk's three
                        // ranges are), and the test of `build` is symmetric in
                        // i and j bit for bit: i is in j's row.
                        let row = list.candidates(j as usize);
                        let at = row.binary_search(&(i as u32));
                        let at = at.expect("neighbour list rows are symmetric and sorted");
                        mates[k] = (list.offset(j as usize) + at) as u32;
                        if j as usize > i {
                            row_upper[count] = k as u32;
                            count += 1;
                        }
                    }
                    *upper_count = count as u32;
                }
            });
        (self.mate, self.upper, self.upper_count) = (mate, upper, upper_count);
    }

    /// `slots` (one entry per candidate slot) split at block boundaries:
    /// block b holds the slots of particles b BLOCK .. (b + 1) BLOCK.
    pub fn split_at_blocks<'a, T>(&self, slots: &'a mut [T]) -> Vec<&'a mut [T]> {
        let n = self.particles();
        assert_eq!(slots.len(), self.offset(n), "one entry per slot");
        let ends = (1..n.div_ceil(BLOCK) + 1).map(|b| self.offset((b * BLOCK).min(n)));
        split_at_ends(slots, ends)
    }
}

/// `slice` cut into consecutive parts ending at each of `ends` (ascending
/// offsets into `slice`).
pub fn split_at_ends<T>(
    mut slice: &mut [T],
    ends: impl ExactSizeIterator<Item = usize>,
) -> Vec<&mut [T]> {
    let mut done = 0;
    let mut parts = Vec::with_capacity(ends.len());
    for end in ends {
        let (head, tail) = std::mem::take(&mut slice).split_at_mut(end - done);
        parts.push(head);
        (slice, done) = (tail, end);
    }
    parts
}

/// The extent of the points, [xmin, xmax, ymin, ymax].
fn bounds(x: &[f64], y: &[f64]) -> [f64; 4] {
    let far = [f64::MAX, f64::MIN, f64::MAX, f64::MIN];
    (x, y)
        .into_par_iter()
        .with_min_len(STREAM_MIN_LEN)
        .fold(
            || far,
            |[x0, x1, y0, y1], (&x, &y)| [x0.min(x), x1.max(x), y0.min(y), y1.max(y)],
        )
        .reduce(
            || far,
            |a, b| {
                [
                    a[0].min(b[0]),
                    a[1].max(b[1]),
                    a[2].min(b[2]),
                    a[3].max(b[3]),
                ]
            },
        )
}

/// Cell number (row by row) of a point in the grid with origin (x0, y0),
/// inverse cell size `inv` and `ncx` cells per row.
#[inline]
fn cell_number(x: f64, y: f64, x0: f64, y0: f64, inv: f64, ncx: usize) -> u32 {
    let cx = ((x - x0) * inv) as usize;
    let cy = ((y - y0) * inv) as usize;
    (cy * ncx + cx) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every pair closer than the cell size is found in the 3 x 3 rows, and the
    /// particle set is a permutation of the input.
    #[test]
    fn finds_every_close_pair() {
        let mut p = Particles::default();
        let mut next = crate::test_support::uniform(12345);
        for _ in 0..500 {
            p.push(0, [next() * 0.3, next() * 0.1], 1000.0, 0.01, 0.1);
        }
        let mut grid = CellGrid::default();
        let cell = 0.02;
        grid.rebuild(&mut p, cell);
        let mut ids: Vec<u32> = p.id.clone();
        ids.sort_unstable();
        assert_eq!(ids, (0..500).collect::<Vec<u32>>());
        for i in 0..p.len() {
            let mut found: Vec<usize> = grid.neighbour_rows(i).into_iter().flatten().collect();
            found.sort_unstable();
            for j in 0..p.len() {
                let d = (p.x[i] - p.x[j]).hypot(p.y[i] - p.y[j]);
                if d < cell {
                    assert!(
                        found.binary_search(&j).is_ok(),
                        "pair {i} {j} at {d} missed"
                    );
                }
            }
        }
    }

    /// The list holds every pair within the support while the particles
    /// move less than the skin allows, and says so when they move more.
    #[test]
    fn list_stays_exact_within_the_skin() {
        let mut p = Particles::default();
        let mut next = crate::test_support::uniform(777);
        let h = 0.01;
        for _ in 0..400 {
            p.push(0, [next() * 0.2, next() * 0.1], 1000.0, h, 0.1);
        }
        let (support, skin) = (2.0, 0.004);
        let mut grid = CellGrid::default();
        grid.rebuild(&mut p, support * h + skin);
        let mut list = NeighbourList::default();
        assert!(list.is_stale(&p, support));
        list.build(&grid, &p, support, skin);
        assert!(!list.is_stale(&p, support));
        // Every particle moves by just under skin / 2 in a random direction.
        for i in 0..p.len() {
            let a = 2.0 * std::f64::consts::PI * next();
            p.x[i] += 0.4999 * skin * a.cos();
            p.y[i] += 0.4999 * skin * a.sin();
        }
        assert!(!list.is_stale(&p, support));
        for i in 0..p.len() {
            for j in 0..p.len() {
                let d = (p.x[i] - p.x[j]).hypot(p.y[i] - p.y[j]);
                if i != j && d < support * h {
                    assert!(
                        list.candidates(i).contains(&(j as u32)),
                        "pair {i} {j} at {d} missed"
                    );
                }
            }
        }
        p.x[7] += 0.5 * skin;
        assert!(
            list.is_stale(&p, support),
            "a move past the skin must be seen"
        );
        p.x[7] -= 0.5 * skin;
        p.h[3] += 0.5 * skin;
        assert!(list.is_stale(&p, support), "growth of h must be seen");
    }

    /// Each row's `upper` is the positions of its candidates j > i in row
    /// order, and each slot's mate is the slot of the same pair in j's row,
    /// over more particles than one block (the bookkeeping is per block).
    #[test]
    fn rows_know_their_upper_candidates_and_mates() {
        let mut p = Particles::default();
        let h = 0.01;
        for k in 0..3 * BLOCK {
            let (col, row) = ((k % 40) as f64, (k / 40) as f64);
            p.push(0, [col * 0.008 + 0.001 * row, row * 0.008], 1000.0, h, 0.1);
        }
        let (support, skin) = (2.0, 0.002);
        let mut grid = CellGrid::default();
        grid.rebuild(&mut p, support * h + skin);
        let mut list = NeighbourList::default();
        list.build(&grid, &p, support, skin);
        let mut uppers = 0;
        for i in 0..p.len() {
            let row = list.candidates(i);
            assert!(
                row.windows(2).all(|w| w[0] < w[1]),
                "row {i} is not ascending"
            );
            let expected: Vec<u32> = (0..row.len() as u32)
                .filter(|&k| row[k as usize] as usize > i)
                .collect();
            assert_eq!(list.upper(i), &expected[..], "row {i}");
            uppers += expected.len();
            for (k, &j) in row.iter().enumerate() {
                let mate = list.mate(list.offset(i) + k);
                let mate_row = list.offset(j as usize)..list.offset(j as usize + 1);
                assert!(mate_row.contains(&mate), "slot ({i}, {j})");
                assert_eq!(list.j[mate] as usize, i, "slot ({i}, {j})");
            }
        }
        // Each pair is once the upper candidate of its lower particle.
        assert_eq!(2 * uppers, list.slots());
        assert!(
            uppers > 3 * BLOCK,
            "{uppers} pairs: the lattice is too sparse"
        );
    }
}
