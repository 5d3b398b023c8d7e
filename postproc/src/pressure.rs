//! Particle pressures the paper's way: its "pressure oscillations of about
//! 1e6 Pa" are particle pressures near the walls and at the free surface,
//! not a smoothed probe. Per state, the fluid particles within 2 d0 of a
//! wall and the ARC surface particles: how many, their range, and their
//! spread about the hydrostatic pressure of their depth.

use serde::{Deserialize, Serialize};
use wetbed_io::dam_break::{GRAVITY, WATER_DENSITY};

use crate::{Boundary, Snapshot, Walls};

/// Particles this many d0 from a wall or closer count as near it.
pub const NEAR_WALL_D0: f64 = 2.0;

/// The pressures of one set of particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PressureSpread {
    /// Particles in the set.
    pub particles: usize,
    /// Lowest pressure, Pa.
    pub min_pa: f64,
    /// Highest pressure, Pa.
    pub max_pa: f64,
    /// Root mean square of p - p_hydrostatic over the set, Pa.
    pub rms_about_hydrostatic_pa: f64,
}

/// The pressures near the walls and on the free surface of one state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundaryPressures {
    /// Fluid particles within [`NEAR_WALL_D0`] d0 of a wall or the gate
    /// (none: no particle is).
    pub wall: Option<PressureSpread>,
    /// ARC's surface particles (none: no particle is).
    pub surface: Option<PressureSpread>,
}

impl BoundaryPressures {
    /// The two sets of `snap` (its ARC result `boundary`, the walls of its
    /// time, particle spacing `d0`).
    pub fn of(snap: &Snapshot, boundary: &Boundary, walls: &Walls, d0: f64) -> Self {
        let n = snap.x.len();
        let hydrostatic = hydrostatic_pressures(snap, d0);
        let on_surface = boundary.mask(n);
        let near_wall: Vec<bool> = (0..n)
            .map(|i| distance_to_walls(walls, [snap.x[i], snap.y[i]]) <= NEAR_WALL_D0 * d0)
            .collect();
        let spread = |chosen: &[bool]| spread_of(&snap.p, &hydrostatic, chosen);
        BoundaryPressures {
            wall: spread(&near_wall),
            surface: spread(&on_surface),
        }
    }
}

/// The hydrostatic pressure of each particle, Pa: rho0 g times its depth
/// below the water's top in its column of width d0 (the highest particle
/// there plus d0/2, the edge of its cell).
pub fn hydrostatic_pressures(snap: &Snapshot, d0: f64) -> Vec<f64> {
    let column = |x: f64| (x / d0).floor() as i64;
    let mut tops = std::collections::HashMap::<i64, f64>::new();
    for (&x, &y) in snap.x.iter().zip(&snap.y) {
        let top = tops.entry(column(x)).or_insert(f64::NEG_INFINITY);
        *top = top.max(y);
    }
    snap.x
        .iter()
        .zip(&snap.y)
        .map(|(&x, &y)| WATER_DENSITY * GRAVITY * (tops[&column(x)] + 0.5 * d0 - y))
        .collect()
}

/// Distance from `point` to the nearest wall segment, m (infinite without walls).
fn distance_to_walls(walls: &Walls, point: [f64; 2]) -> f64 {
    walls
        .segments
        .iter()
        .map(|s| {
            let (dx, dy) = (s.b[0] - s.a[0], s.b[1] - s.a[1]);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((point[0] - s.a[0]) * dx + (point[1] - s.a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (point[0] - s.a[0] - t * dx).hypot(point[1] - s.a[1] - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The spread of the chosen particles' pressures (NaN pressures left out).
fn spread_of(p: &[f64], hydrostatic: &[f64], chosen: &[bool]) -> Option<PressureSpread> {
    let picked: Vec<(f64, f64)> = p
        .iter()
        .zip(hydrostatic)
        .zip(chosen)
        .filter(|&((p, _), &c)| c && p.is_finite())
        .map(|((&p, &h), _)| (p, h))
        .collect();
    if picked.is_empty() {
        return None;
    }
    let square_sum: f64 = picked.iter().map(|(p, h)| (p - h).powi(2)).sum();
    Some(PressureSpread {
        particles: picked.len(),
        min_pa: picked.iter().map(|x| x.0).fold(f64::INFINITY, f64::min),
        max_pa: picked.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max),
        rms_about_hydrostatic_pa: (square_sum / picked.len() as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FreeArc, Segment};

    /// Three particles in one column of width d0 = 0.01 m at y = 0.005,
    /// 0.015, 0.025: the top is 0.025 + 0.005 = 0.03 m, so their depths
    /// are 0.025, 0.015, 0.005 m and, at rho0 g = 9810 Pa/m, 245.25,
    /// 147.15 and 49.05 Pa.
    fn column(p: [f64; 3]) -> Snapshot {
        Snapshot {
            time: 0.0,
            id: vec![0, 1, 2],
            x: vec![0.505; 3],
            y: vec![0.005, 0.015, 0.025],
            vx: vec![0.0; 3],
            vy: vec![0.0; 3],
            p: p.to_vec(),
            rho: vec![1000.0; 3],
        }
    }

    #[test]
    fn hydrostatic_pressure_by_hand() {
        let h = hydrostatic_pressures(&column([0.0; 3]), 0.01);
        for (got, want) in h.iter().zip([245.25, 147.15, 49.05]) {
            assert!((got - want).abs() < 1e-9, "{got} {want}");
        }
    }

    /// The bed y = 0: the two lower particles (0.005 and 0.015 m) are
    /// within 2 d0 = 0.02 m of it, the top one (0.025 m) is not; only the
    /// top one has an uncovered arc. Pressures 1245.25, 147.15, 1049.05:
    /// near the wall the deviations are +1000 and 0 (rms sqrt(1e6 / 2) =
    /// 707.1 Pa), on the surface +1000.
    #[test]
    fn spreads_by_hand() {
        let snap = column([1245.25, 147.15, 1049.05]);
        let walls = Walls {
            segments: vec![Segment {
                a: [0.0, 0.0],
                b: [2.0, 0.0],
            }],
        };
        let boundary = Boundary {
            radius: 0.01,
            arcs: vec![FreeArc {
                particle: 2,
                start: 0.0,
                width: 1.0,
            }],
        };
        let b = BoundaryPressures::of(&snap, &boundary, &walls, 0.01);
        let wall = b.wall.unwrap();
        assert_eq!(wall.particles, 2);
        assert_eq!((wall.min_pa, wall.max_pa), (147.15, 1245.25));
        assert!((wall.rms_about_hydrostatic_pa - (0.5e6f64).sqrt()).abs() < 1e-6);
        let surface = b.surface.unwrap();
        assert_eq!(surface.particles, 1);
        assert!((surface.rms_about_hydrostatic_pa - 1000.0).abs() < 1e-6);
    }

    #[test]
    fn no_walls_no_wall_set() {
        let snap = column([0.0; 3]);
        let boundary = Boundary {
            radius: 0.01,
            arcs: vec![],
        };
        let b = BoundaryPressures::of(&snap, &boundary, &Walls::none(), 0.01);
        assert_eq!((b.wall, b.surface), (None, None));
    }
}
