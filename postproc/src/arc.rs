//! ARC boundary detection (Dilts 2000, MLSPH II), docs/metric.md §5.1.
//!
//! Every fluid particle gets a circle of radius r. Neighbours and walls
//! cover arcs of it; what stays uncovered faces air, and a particle with an
//! uncovered arc is a boundary node. The covered arcs are merged exactly as
//! angular intervals on [0, 2 pi) with wrap-around, never sampled on spokes.

use crate::neighbours::CellGrid;
use crate::{Snapshot, Walls};
use rayon::prelude::*;
use std::f64::consts::TAU;

/// Gaps narrower than this (radians) count as covered: they are rounding
/// noise where two arcs meet exactly (lattice tangencies).
const GAP_TOLERANCE: f64 = 1e-9;

/// An uncovered arc of one particle's ARC circle: the free surface there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeArc {
    /// Index of the particle in its [`Snapshot`].
    pub particle: u32,
    /// Direction where the arc starts, radians in [0, 2 pi), counter-clockwise from +x.
    pub start: f64,
    /// Angular width of the arc, radians in (0, 2 pi].
    pub width: f64,
}

/// The result of ARC on one snapshot.
#[derive(Debug, Clone, Default)]
pub struct Boundary {
    /// ARC radius used, m.
    pub radius: f64,
    /// Every uncovered arc, grouped by particle in index order.
    pub arcs: Vec<FreeArc>,
}

impl Boundary {
    /// Per particle: true when it is a boundary node (has an uncovered arc).
    pub fn mask(&self, particles: usize) -> Vec<bool> {
        let mut mask = vec![false; particles];
        for arc in &self.arcs {
            mask[arc.particle as usize] = true;
        }
        mask
    }

    /// Indices of the boundary nodes, ascending.
    pub fn particles(&self) -> Vec<u32> {
        let mut ids: Vec<u32> = self.arcs.iter().map(|a| a.particle).collect();
        ids.dedup();
        ids
    }
}

/// Half-angle of the arc of circle i (radius `ri`) covered by circle j
/// (radius `rj`) at centre distance `d` (docs/metric.md §5.1):
/// acos((ri^2 + d^2 - rj^2) / (2 ri d)), radians, when the circles cross
/// (|ri - rj| < d < ri + rj). `Some(PI)` when circle i lies inside j (all
/// covered); `None` when they do not touch or j lies inside i.
pub fn covered_half_angle(ri: f64, rj: f64, d: f64) -> Option<f64> {
    if d >= ri + rj {
        return None;
    }
    if d <= (ri - rj).abs() {
        return (rj > ri || (rj == ri && d == 0.0)).then_some(std::f64::consts::PI);
    }
    let cos = (ri * ri + d * d - rj * rj) / (2.0 * ri * d);
    Some(cos.clamp(-1.0, 1.0).acos())
}

/// The uncovered gaps of a circle, given its covered arcs as
/// `(start, width)` in radians (any start, width >= 0): the covered arcs
/// are folded onto [0, 2 pi), sorted, merged, and the complement is
/// returned as `(start, width)` with an arc that crosses 0 kept whole.
pub fn uncovered_arcs(covered: &mut Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if covered.iter().any(|&(_, w)| w >= TAU - GAP_TOLERANCE) {
        return Vec::new();
    }
    // Fold onto [0, 2 pi): an arc crossing 2 pi becomes two pieces.
    let n = covered.len();
    for k in 0..n {
        let (start, width) = covered[k];
        let lo = start.rem_euclid(TAU);
        let hi = lo + width;
        covered[k] = (lo, hi.min(TAU));
        if hi > TAU {
            covered.push((0.0, hi - TAU));
        }
    }
    covered.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut gaps = Vec::new();
    let mut reach = 0.0; // everything in [0, reach) is covered
    for &(lo, hi) in covered.iter() {
        if lo > reach + GAP_TOLERANCE {
            gaps.push((reach, lo - reach));
        }
        reach = f64::max(reach, hi);
    }
    if reach < TAU - GAP_TOLERANCE {
        gaps.push((reach, TAU - reach));
    }
    // Wrap-around: a gap ending at 2 pi and one starting at 0 are one arc.
    if gaps.len() > 1 && gaps[0].0 == 0.0 {
        let last = gaps.len() - 1;
        if gaps[last].0 + gaps[last].1 >= TAU - GAP_TOLERANCE {
            let first = gaps.remove(0);
            gaps[last - 1].1 += first.1;
        }
    }
    gaps
}

/// ARC boundary detection on one snapshot (docs/metric.md §5.1): every particle's
/// uncovered arcs after its neighbours (all particles within 2 r) and the
/// `walls` (the directions that hit a wall within r) have covered theirs.
/// `radius` is the ARC radius r, m; it must exceed d0 / sqrt(2) for the
/// interior of a square lattice to be covered. Runs in parallel.
pub fn detect_boundary(snap: &Snapshot, walls: &Walls, radius: f64) -> Boundary {
    let grid = CellGrid::new(&snap.x, &snap.y, 2.0 * radius);
    let mut arcs = (0..snap.len())
        .into_par_iter()
        .fold(Scratch::default, |mut scratch, i| {
            neighbour_offsets(snap, &grid, radius, i, &mut scratch.offsets);
            let centre = [snap.x[i], snap.y[i]];
            let near_wall = walls
                .segments
                .iter()
                .any(|seg| Walls::facing_interval(seg, centre, radius).is_some());
            if near_wall || !surely_covered(&scratch.offsets, radius) {
                covering_arcs(
                    &scratch.offsets,
                    walls,
                    centre,
                    radius,
                    &mut scratch.covered,
                );
                for (start, width) in uncovered_arcs(&mut scratch.covered) {
                    scratch.arcs.push(FreeArc {
                        particle: i as u32,
                        start,
                        width,
                    });
                }
            }
            scratch
        })
        .map(|scratch| scratch.arcs)
        .reduce(Vec::new, |mut a, b| {
            a.extend(b);
            a
        });
    arcs.sort_by_key(|a| a.particle);
    Boundary { radius, arcs }
}

/// Per-thread buffers of [`detect_boundary`].
#[derive(Default)]
struct Scratch {
    arcs: Vec<FreeArc>,
    offsets: Vec<[f64; 2]>,
    covered: Vec<(f64, f64)>,
}

/// Offsets (m) from particle i to every other particle closer than 2 r
/// (duplicates at distance 0 say nothing about directions and are left out).
fn neighbour_offsets(
    snap: &Snapshot,
    grid: &CellGrid,
    radius: f64,
    i: usize,
    out: &mut Vec<[f64; 2]>,
) {
    out.clear();
    let (xi, yi) = (snap.x[i], snap.y[i]);
    grid.for_each_near(xi, yi, |j| {
        let (dx, dy) = (snap.x[j] - xi, snap.y[j] - yi);
        let d2 = dx * dx + dy * dy;
        if j != i && d2 > 0.0 && d2 < 4.0 * radius * radius {
            out.push([dx, dy]);
        }
    });
}

/// A trig-free shortcut for interior particles: true when every point
/// where the circle meets a neighbour's circle lies strictly inside some
/// other neighbour's disk. An uncovered gap would end at such a point
/// left uncovered, so a true answer proves the circle fully covered; a
/// false one only sends the particle to the exact interval merge.
fn surely_covered(offsets: &[[f64; 2]], radius: f64) -> bool {
    let r2 = radius * radius;
    let inside = |p: [f64; 2], skip: usize| {
        offsets.iter().enumerate().any(|(l, c)| {
            l != skip && (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) < r2 * (1.0 - 1e-12)
        })
    };
    !offsets.is_empty()
        && offsets.iter().enumerate().all(|(j, c)| {
            // Equal circles meet on the perpendicular bisector of the centres.
            let d2 = c[0] * c[0] + c[1] * c[1];
            let h = (r2 / d2 - 0.25).sqrt();
            let (mx, my) = (0.5 * c[0], 0.5 * c[1]);
            inside([mx - h * c[1], my + h * c[0]], j) && inside([mx + h * c[1], my - h * c[0]], j)
        })
}

/// The arcs of a circle (radius r, at `centre`) covered by the neighbours
/// at `offsets` (the half-angle of docs/metric.md §5.1 via [`covered_half_angle`]) and by the walls.
fn covering_arcs(
    offsets: &[[f64; 2]],
    walls: &Walls,
    centre: [f64; 2],
    radius: f64,
    covered: &mut Vec<(f64, f64)>,
) {
    covered.clear();
    for &[dx, dy] in offsets {
        if let Some(half) = covered_half_angle(radius, radius, dx.hypot(dy)) {
            covered.push((dy.atan2(dx) - half, 2.0 * half));
        }
    }
    for seg in &walls.segments {
        if let Some(arc) = Walls::facing_interval(seg, centre, radius) {
            covered.push(arc);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Equal circles at distance r: cos = (r^2 + r^2 - r^2) / (2 r r) = 1/2, 60 degrees.
    #[test]
    fn half_angle_of_equal_circles_one_radius_apart_is_60_degrees() {
        let half = covered_half_angle(1.0, 1.0, 1.0).unwrap();
        assert!((half - PI / 3.0).abs() < 1e-15);
        assert_eq!(covered_half_angle(1.0, 1.0, 2.0), None);
        assert_eq!(covered_half_angle(1.0, 3.0, 1.0), Some(PI));
        assert_eq!(covered_half_angle(3.0, 1.0, 1.0), None);
    }

    /// Arcs [350, 370] and [90, 100] degrees leave [10, 90] and [100, 350].
    #[test]
    fn gaps_are_merged_across_zero() {
        let deg = |d: f64| d.to_radians();
        let mut covered = vec![(deg(350.0), deg(20.0)), (deg(90.0), deg(10.0))];
        let gaps = uncovered_arcs(&mut covered);
        assert_eq!(gaps.len(), 2);
        assert!((gaps[0].0 - deg(10.0)).abs() < 1e-12 && (gaps[0].1 - deg(80.0)).abs() < 1e-12);
        assert!((gaps[1].0 - deg(100.0)).abs() < 1e-12 && (gaps[1].1 - deg(250.0)).abs() < 1e-12);
    }

    /// One arc [10, 20] degrees leaves one gap from 20 round to 10 (350 wide):
    /// the pieces before 10 and after 20 are joined across 0.
    #[test]
    fn a_gap_through_zero_is_one_arc() {
        let deg = |d: f64| d.to_radians();
        let gaps = uncovered_arcs(&mut vec![(deg(10.0), deg(10.0))]);
        assert_eq!(gaps.len(), 1);
        assert!((gaps[0].0 - deg(20.0)).abs() < 1e-12 && (gaps[0].1 - deg(350.0)).abs() < 1e-12);
        assert_eq!(uncovered_arcs(&mut Vec::new()), vec![(0.0, TAU)]);
    }

    /// The shortcut agrees with the exact merge: four neighbours at r
    /// (+-60 degrees each) close the circle; drop one and a gap opens.
    #[test]
    fn the_shortcut_agrees_with_the_merge() {
        let four = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
        assert!(surely_covered(&four, 1.0));
        assert!(!surely_covered(&four[..3], 1.0));
        let mut covered = Vec::new();
        covering_arcs(&four[..3], &Walls::none(), [0.0, 0.0], 1.0, &mut covered);
        assert_eq!(uncovered_arcs(&mut covered).len(), 1);
        assert!(!surely_covered(&[], 1.0));
    }

    /// On the deformed, jittered bench snapshot the shortcut changes
    /// nothing: the arcs equal those of the exact merge for every particle.
    #[test]
    fn the_shortcut_changes_no_arc_of_a_real_snapshot() {
        let (snap, walls) = crate::bench::synthetic_snapshot();
        let r = crate::bench::BENCH_D0;
        let fast = detect_boundary(&snap, &walls, r);
        let grid = CellGrid::new(&snap.x, &snap.y, 2.0 * r);
        let (mut offsets, mut covered, mut exact) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..snap.len() {
            neighbour_offsets(&snap, &grid, r, i, &mut offsets);
            covering_arcs(&offsets, &walls, [snap.x[i], snap.y[i]], r, &mut covered);
            for (start, width) in uncovered_arcs(&mut covered) {
                exact.push(FreeArc {
                    particle: i as u32,
                    start,
                    width,
                });
            }
        }
        assert!(exact.len() > 1000);
        assert_eq!(fast.arcs, exact);
    }

    /// Overlapping arcs that together close the circle leave nothing.
    #[test]
    fn overlapping_arcs_close_the_circle() {
        let mut covered: Vec<(f64, f64)> =
            (0..4).map(|k| (k as f64 * PI / 2.0 - 0.9, 1.8)).collect();
        assert!(uncovered_arcs(&mut covered).is_empty());
    }
}
