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

use crate::particles::{Particles, PermuteScratch};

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
    scratch: PermuteScratch,
}

impl CellGrid {
    /// Sorts `particles` by cell (cells of side `cell_size`, at least the
    /// largest pair support) and rebuilds the cell ranges. Stable: particles
    /// in one cell keep their previous relative order, so the result depends
    /// only on the particle state, never on threads.
    pub fn rebuild(&mut self, particles: &mut Particles, cell_size: f64) {
        let n = particles.len();
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (&x, &y) in particles.x.iter().zip(&particles.y) {
            xmin = xmin.min(x);
            xmax = xmax.max(x);
            ymin = ymin.min(y);
            ymax = ymax.max(y);
        }
        self.inv_cell = 1.0 / cell_size;
        // One and a half cells of margin: the extreme particles land in the
        // second cell from the edge whatever the round-off.
        self.x0 = xmin - 1.5 * cell_size;
        self.y0 = ymin - 1.5 * cell_size;
        self.ncx = ((xmax - self.x0) * self.inv_cell) as usize + 2;
        self.ncy = ((ymax - self.y0) * self.inv_cell) as usize + 2;
        let ncells = self.ncx * self.ncy;

        let (x0, y0, inv, ncx) = (self.x0, self.y0, self.inv_cell, self.ncx);
        self.cells.clear();
        self.cells.extend(
            particles
                .x
                .iter()
                .zip(&particles.y)
                .map(|(&x, &y)| cell_number(x, y, x0, y0, inv, ncx)),
        );
        // Counting sort: histogram, exclusive prefix sum, scatter.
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
        for k in 0..ncells {
            let (a, b) = (self.starts[k] as usize, self.starts[k + 1] as usize);
            self.cells[a..b].fill(k as u32);
        }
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
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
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
}
