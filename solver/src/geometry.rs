//! The case geometry (SPEC section 1): water blocks filled with a square
//! lattice, fixed wall lines and the gate.

use serde::{Deserialize, Serialize};

use crate::constants::{
    DOMAIN_LENGTH, DOMAIN_TOP, GATE_SPEED, TANK_DEPTH, TANK_LENGTH, WALL_HEIGHT,
};

/// A rectangle of water at rest, filled with the lattice; its top is the free surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterBlock {
    /// Left edge, m.
    pub x0: f64,
    /// Right edge, m.
    pub x1: f64,
    /// Bottom (the bed), m.
    pub y0: f64,
    /// Free surface, m.
    pub y1: f64,
}

/// A straight fixed wall from `a` to `b` (run.json's `walls` entries).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallLine {
    /// Name: bed, left, end, ...
    pub name: String,
    /// First end point, m.
    pub a: [f64; 2],
    /// Second end point, m.
    pub b: [f64; 2],
}

/// The gate: a thin vertical wall at `x` whose lower edge rises at `speed`
/// (run.json's `gate`). Its upper edge stays at `y_top` (the plate slides up
/// through the lid); the gate is gone once its lower edge passes `y_top`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gate {
    /// Position of the plate, m.
    pub x: f64,
    /// Plate thickness, m (0: both faces at `x`).
    pub thickness: f64,
    /// Lifting speed, m/s.
    pub speed: f64,
    /// Lower edge at t = 0, m.
    pub y_bottom_at_t0: f64,
    /// Upper edge, m.
    pub y_top: f64,
}

impl Gate {
    /// Height of the lower edge at time t, m.
    pub fn bottom(&self, t: f64) -> f64 {
        self.y_bottom_at_t0 + self.speed * t
    }
}

/// Everything the solver needs to know about the domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Water at rest at t = 0.
    pub blocks: Vec<WaterBlock>,
    /// Fixed walls.
    pub walls: Vec<WallLine>,
    /// The moving gate, if any.
    pub gate: Option<Gate>,
    /// The domain [x_min, x_max, y_min, y_max]: a particle outside has blown up.
    pub domain: [f64; 4],
}

impl Geometry {
    /// SPEC section 1: tank 0.38 m x 0.15 m behind the gate, channel water
    /// of `depth` from the gate to the end wall at x = 2 m.
    pub fn dam_break(depth: f64) -> Geometry {
        Geometry {
            blocks: vec![
                WaterBlock {
                    x0: 0.0,
                    x1: TANK_LENGTH,
                    y0: 0.0,
                    y1: TANK_DEPTH,
                },
                WaterBlock {
                    x0: TANK_LENGTH,
                    x1: DOMAIN_LENGTH,
                    y0: 0.0,
                    y1: depth,
                },
            ],
            walls: box_walls(DOMAIN_LENGTH, WALL_HEIGHT),
            gate: Some(Gate {
                x: TANK_LENGTH,
                thickness: 0.0,
                speed: GATE_SPEED,
                y_bottom_at_t0: 0.0,
                y_top: WALL_HEIGHT,
            }),
            domain: [0.0, DOMAIN_LENGTH, 0.0, DOMAIN_TOP],
        }
    }

    /// A closed box `width` x `height` holding a column of water `water` deep
    /// (the still-water test).
    pub fn closed_box(width: f64, water: f64, height: f64) -> Geometry {
        let mut walls = box_walls(width, height);
        walls.push(WallLine {
            name: "lid".into(),
            a: [0.0, height],
            b: [width, height],
        });
        Geometry {
            blocks: vec![WaterBlock {
                x0: 0.0,
                x1: width,
                y0: 0.0,
                y1: water,
            }],
            walls,
            gate: None,
            domain: [0.0, width, 0.0, height],
        }
    }

    /// Lattice positions of every block: spacing d0, the first row and column
    /// d0/2 from the block's edges, and only as many as fit with d0/2 to spare
    /// at the far edges (a block whose size is not a multiple of d0 leaves a
    /// gap below d0 at its right and top). Rows bottom to top, x fastest.
    pub fn lattice(&self, d0: f64) -> Vec<[f64; 2]> {
        let mut points = Vec::new();
        for b in &self.blocks {
            let nx = lattice_count(b.x1 - b.x0, d0);
            let ny = lattice_count(b.y1 - b.y0, d0);
            for j in 0..ny {
                for i in 0..nx {
                    points.push([b.x0 + (i as f64 + 0.5) * d0, b.y0 + (j as f64 + 0.5) * d0]);
                }
            }
        }
        points
    }

    /// Free-surface height above the particle at (x, y): the top of the block
    /// holding it (for the hydrostatic initial density), m.
    pub fn surface_above(&self, x: f64, y: f64) -> f64 {
        self.blocks
            .iter()
            .find(|b| x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1)
            .map_or(y, |b| b.y1)
    }
}

/// Bed, left wall and end wall of a box `length` long and `height` high.
fn box_walls(length: f64, height: f64) -> Vec<WallLine> {
    vec![
        WallLine {
            name: "bed".into(),
            a: [0.0, 0.0],
            b: [length, 0.0],
        },
        WallLine {
            name: "left".into(),
            a: [0.0, 0.0],
            b: [0.0, height],
        },
        WallLine {
            name: "end".into(),
            a: [length, 0.0],
            b: [length, height],
        },
    ]
}

/// Number of lattice points of spacing d0 that fit in `length` with d0/2 at
/// both ends (the 1e-9 absorbs round-off when length is a multiple of d0).
fn lattice_count(length: f64, d0: f64) -> usize {
    (length / d0 + 1e-9).floor() as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// depth 0.018, res 4: d0 = 0.0045; tank 0.38/0.0045 = 84.4 -> 84 columns,
    /// 0.15/0.0045 = 33.3 -> 33 rows; channel 1.62/0.0045 = 360 x 4 rows.
    #[test]
    fn counts_at_res_4_and_10() {
        let g = Geometry::dam_break(0.018);
        assert_eq!(g.lattice(0.018 / 4.0).len(), 84 * 33 + 360 * 4);
        // res 10: d0 = 0.0018; 211.1 -> 211, 83.3 -> 83, 900 x 10.
        assert_eq!(g.lattice(0.018 / 10.0).len(), 211 * 83 + 900 * 10);
    }

    #[test]
    fn lattice_keeps_half_a_spacing_from_the_walls() {
        let d0 = 0.0045;
        let points = Geometry::dam_break(0.018).lattice(d0);
        for p in &points {
            assert!(p[0] >= 0.5 * d0 - 1e-12 && p[0] <= DOMAIN_LENGTH - 0.5 * d0 + 1e-12);
            assert!(p[1] >= 0.5 * d0 - 1e-12);
            assert!(
                (p[0] - TANK_LENGTH).abs() >= 0.5 * d0 - 1e-12,
                "{p:?} touches the gate"
            );
        }
    }

    #[test]
    fn surface_of_each_block() {
        let g = Geometry::dam_break(0.038);
        assert_eq!(g.surface_above(0.1, 0.05), TANK_DEPTH);
        assert_eq!(g.surface_above(1.0, 0.01), 0.038);
    }
}
