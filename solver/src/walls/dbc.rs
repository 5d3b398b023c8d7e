//! Dynamic boundary particles (Crespo, Gomez-Gesteira and Dalrymple 2007),
//! beyond the paper (docs/model.md §4).
//!
//! The walls are layers of particles on the fluid's lattice spacing behind
//! the bed, the tank's back wall, the end wall and (both faces) the gate
//! plate. They take part in the fluid's continuity and momentum sums like
//! fluid particles: their density evolves by Eq. (1) from their fluid
//! neighbours, their pressure follows from the EOS, and a fluid particle
//! approaching a wall compresses the wall particles until their pressure
//! pushes it back. They are never integrated in position or velocity: the
//! fixed ones stay where they are, the gate's follow its prescribed lift.
//! So this model exerts no acceleration of its own ([`WallModel::acceleration`]
//! is zero): everything goes through the pair loop.

use super::{WallModel, through_gate};
use crate::geometry::{Gate, WallLine};
use crate::particles::{Particles, kind};
use crate::tasks::STREAM_MIN_LEN;
use rayon::prelude::*;

/// The DBC wall model: the wall lines (for run.json), the gate and the
/// gate particles' positions at t = 0 (by id), which its prescribed motion
/// starts from.
#[derive(Debug, Clone)]
pub struct DynamicBoundary {
    walls: Vec<WallLine>,
    gate: Option<Gate>,
    /// Id of the first gate particle; the gate's ids are contiguous.
    first_gate_id: u32,
    /// Gate particle positions at t = 0, by id - first_gate_id, m.
    gate_start: Vec<[f64; 2]>,
}

/// The number of wall-particle layers that fills the kernel support of the
/// fluid particle nearest the wall: ceil(support h_max / d0), e.g. 3 for
/// the cubic spline at h = 1.2 d0 (support 2.4 d0: a fluid particle d0/2
/// from the wall sees layers at d0 and 2 d0, and one nearer the wall after
/// a slight approach also the third), 4 for the dynamic-h clamp 1.5 h0.
pub fn wall_layers_for(support: f64, h_max: f64, d0: f64) -> usize {
    (support * h_max / d0 - 1e-9).ceil() as usize
}

impl DynamicBoundary {
    /// The model for `walls` and `gate`, whose gate particles have the ids
    /// `first_gate_id..` and these positions at t = 0.
    pub fn new(
        walls: Vec<WallLine>,
        gate: Option<Gate>,
        first_gate_id: u32,
        gate_start: Vec<[f64; 2]>,
    ) -> Self {
        DynamicBoundary {
            walls,
            gate,
            first_gate_id,
            gate_start,
        }
    }
}

impl WallModel for DynamicBoundary {
    fn name(&self) -> &'static str {
        "dbc"
    }

    /// Zero: the walls act through the pair loop.
    fn acceleration(&self, _t: f64, _x: [f64; 2], _v: [f64; 2]) -> [f64; 2] {
        [0.0, 0.0]
    }

    fn crossing(&self, t: f64, from: [f64; 2], to: [f64; 2]) -> Option<String> {
        through_gate(self.gate.as_ref()?, t, from, to)
    }

    /// The gate particles at time t: their start raised by speed t, moving
    /// up at the gate's speed; fixed wall particles at rest.
    fn prescribe(&self, t: f64, p: &mut Particles) -> bool {
        let speed = self.gate.map_or(0.0, |g| g.speed);
        let (first_gate_id, gate_start) = (self.first_gate_id, &self.gate_start);
        let Particles {
            id,
            kind,
            x,
            y,
            vx,
            vy,
            ..
        } = p;
        (
            &id[..],
            &kind[..],
            &mut x[..],
            &mut y[..],
            &mut vx[..],
            &mut vy[..],
        )
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .map(|(&id, &which, x, y, vx, vy)| match which {
                kind::GATE => {
                    let start = gate_start[(id - first_gate_id) as usize];
                    let at = (start[0], start[1] + speed * t);
                    let moved = (*x, *y) != at;
                    (*x, *y) = at;
                    (*vx, *vy) = (0.0, speed);
                    moved
                }
                kind::WALL => {
                    (*vx, *vy) = (0.0, 0.0);
                    false
                }
                _ => false,
            })
            .reduce(|| false, |a, b| a | b)
    }

    fn fixed_walls(&self) -> &[WallLine] {
        &self.walls
    }

    fn gate(&self) -> Option<&Gate> {
        self.gate.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::TANK_DEPTH;
    use crate::geometry::Geometry;

    /// Cubic spline (support 2) at h = 1.2 d0: 2.4 -> 3 layers; at the
    /// dynamic clamp 1.8 d0: 3.6 -> 4; exactly 2 d0 support stays 2.
    #[test]
    fn layers_fill_the_support() {
        assert_eq!(wall_layers_for(2.0, 1.2 * 0.01, 0.01), 3);
        assert_eq!(wall_layers_for(2.0, 1.8 * 0.01, 0.01), 4);
        assert_eq!(wall_layers_for(2.0, 0.01, 0.01), 2);
    }

    /// At t = 0.1 s the gate particles are 0.15 m above their start, moving
    /// up at 1.5 m/s; wall and fluid particles are left alone.
    #[test]
    fn gate_particles_follow_the_lift() {
        let g = Geometry::dam_break(0.038, TANK_DEPTH).with_gate_plate(0.03);
        let start = g.gate_particles(0.01);
        let mut p = Particles::default();
        p.push(kind::FLUID, [0.1, 0.1], 1000.0, 0.012, 0.1);
        p.push(kind::WALL, [0.1, -0.005], 1000.0, 0.012, 0.1);
        for &s in &start {
            p.push(kind::GATE, s, 1000.0, 0.012, 0.1);
        }
        p.vx[0] = 0.3;
        let model = DynamicBoundary::new(g.walls.clone(), g.gate, 2, start.clone());
        model.prescribe(0.1, &mut p);
        assert_eq!((p.x[0], p.y[0], p.vx[0]), (0.1, 0.1, 0.3));
        assert_eq!((p.x[1], p.y[1]), (0.1, -0.005));
        for (k, s) in start.iter().enumerate() {
            assert_eq!(p.x[k + 2], s[0]);
            assert!((p.y[k + 2] - (s[1] + 0.15)).abs() < 1e-15);
            assert_eq!(p.vy[k + 2], 1.5);
        }
        assert_eq!(
            model.acceleration(0.0, [0.1, 0.001], [0.0, -1.0]),
            [0.0, 0.0]
        );
    }
}
