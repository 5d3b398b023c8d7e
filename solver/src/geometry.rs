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

impl Geometry {
    /// The same geometry with a gate plate `thickness` thick whose upstream
    /// face stays at the gate line (so the tank keeps its water): the plate
    /// occupies [x, x + thickness], the water blocks that started at the
    /// gate line start at its downstream face, and `gate.x` becomes the
    /// plate's centre. Dynamic boundary particles need room for their
    /// layers; without a gate the geometry is returned unchanged.
    pub fn with_gate_plate(&self, thickness: f64) -> Geometry {
        let mut g = self.clone();
        if let Some(gate) = &mut g.gate {
            let face = gate.x - 0.5 * gate.thickness;
            for b in g.blocks.iter_mut().filter(|b| (b.x0 - face).abs() < 1e-12) {
                b.x0 = face + thickness;
            }
            gate.x = face + 0.5 * thickness;
            gate.thickness = thickness;
        }
        g
    }

    /// Positions of `layers` rows of wall particles behind every fixed wall,
    /// on lines (k + 1/2) d0 outside it (k = 0..layers, "outside" = away from
    /// the domain's centre), spaced d0 along it from d0/2 past its first end
    /// and extended by `layers` particles beyond both ends so that corners
    /// are filled; a particle closer than d0/2 to one of an earlier wall is
    /// left out (the corners are shared). Walls in the order of `walls`.
    pub fn wall_particles(&self, d0: f64, layers: usize) -> Vec<[f64; 2]> {
        let [x0, x1, y0, y1] = self.domain;
        let centre = [0.5 * (x0 + x1), 0.5 * (y0 + y1)];
        let mut points: Vec<[f64; 2]> = Vec::new();
        for w in &self.walls {
            let earlier = points.len();
            for p in wall_layers(w, centre, d0, layers) {
                let taken = points[..earlier]
                    .iter()
                    .any(|q| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < 0.25 * d0 * d0);
                if !taken {
                    points.push(p);
                }
            }
        }
        points
    }

    /// Positions of the gate plate's particles at t = 0: columns d0 apart
    /// across its thickness (d0/2 from each face), rows d0 apart from d0/2
    /// above its lower edge to its upper edge. Empty without a gate.
    pub fn gate_particles(&self, d0: f64) -> Vec<[f64; 2]> {
        let Some(g) = self.gate else {
            return Vec::new();
        };
        let face = g.x - 0.5 * g.thickness;
        let columns = lattice_count(g.thickness, d0);
        let rows = lattice_count(g.y_top - g.y_bottom_at_t0, d0);
        (0..rows)
            .flat_map(|j| {
                (0..columns).map(move |i| {
                    [
                        face + (i as f64 + 0.5) * d0,
                        g.y_bottom_at_t0 + (j as f64 + 0.5) * d0,
                    ]
                })
            })
            .collect()
    }

    /// Depth of a point below the water surface at rest that its wall
    /// particle faces, m (0 above it): the surface of the block nearest in
    /// x (a block covering x is at distance 0; on a tie, the higher one).
    /// Wall particles start with the density of this hydrostatic pressure.
    pub fn depth_at_rest(&self, p: [f64; 2]) -> f64 {
        let distance = |b: &WaterBlock| (b.x0 - p[0]).max(p[0] - b.x1).max(0.0);
        let nearest = self.blocks.iter().min_by(|a, b| {
            distance(a)
                .total_cmp(&distance(b))
                .then(b.y1.total_cmp(&a.y1))
        });
        nearest.map_or(0.0, |b| (b.y1 - p[1]).max(0.0))
    }
}

/// The layers of wall particles behind one wall line (see
/// [`Geometry::wall_particles`]).
fn wall_layers(w: &WallLine, centre: [f64; 2], d0: f64, layers: usize) -> Vec<[f64; 2]> {
    let (ex, ey) = (w.b[0] - w.a[0], w.b[1] - w.a[1]);
    let length = ex.hypot(ey);
    let t = [ex / length, ey / length];
    // The normal pointing away from the domain's centre.
    let mut n = [-t[1], t[0]];
    if (centre[0] - w.a[0]) * n[0] + (centre[1] - w.a[1]) * n[1] > 0.0 {
        n = [-n[0], -n[1]];
    }
    let along = lattice_count(length, d0) as i64;
    let extra = layers as i64;
    let mut out = Vec::new();
    for k in 0..layers {
        let off = (k as f64 + 0.5) * d0;
        for i in -extra..along + extra {
            let s = (i as f64 + 0.5) * d0;
            out.push([
                w.a[0] + s * t[0] + off * n[0],
                w.a[1] + s * t[1] + off * n[1],
            ]);
        }
    }
    out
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

    /// A 0.1 x 0.3 box (d0 = 0.01, 3 layers): each bed row holds the 10
    /// lattice points under the water plus 3 beyond each end (the corners),
    /// 16; every particle is outside the box and within 3 d0 of it; no two
    /// are closer than d0/2.
    #[test]
    fn wall_particles_frame_the_box() {
        let g = Geometry::closed_box(0.1, 0.05, 0.3);
        let d0 = 0.01;
        let points = g.wall_particles(d0, 3);
        let bed = points
            .iter()
            .filter(|p| (p[1] + 0.005).abs() < 1e-12)
            .count();
        assert_eq!(bed, 16);
        for p in &points {
            let inside = p[0] > 0.0 && p[0] < 0.1 && p[1] > 0.0 && p[1] < 0.3;
            assert!(!inside, "{p:?} inside the box");
            assert!(p[0] > -0.03 && p[0] < 0.13 && p[1] > -0.03 && p[1] < 0.33);
        }
        for (k, p) in points.iter().enumerate() {
            for q in &points[..k] {
                assert!((p[0] - q[0]).hypot(p[1] - q[1]) >= 0.5 * d0 - 1e-12);
            }
        }
        // The lattice below the water's left half is covered to 3 layers.
        for k in 0..3 {
            let y = -(k as f64 + 0.5) * d0;
            assert!(
                points
                    .iter()
                    .any(|p| (p[0] - 0.005).abs() < 1e-12 && (p[1] - y).abs() < 1e-12)
            );
        }
    }

    /// A 3 d0 gate plate at res 4 of d = 38 mm (d0 = 9.5 mm): the channel
    /// starts at 0.38 + 0.0285 = 0.4085 m, the tank is unchanged, the plate
    /// has 3 columns and 0.3 / 0.0095 = 31.6 -> 31 rows, its centre column
    /// at the plate centre 0.39425 m.
    #[test]
    fn gate_plate_makes_room_downstream() {
        let d0 = 0.0095;
        let g = Geometry::dam_break(0.038).with_gate_plate(3.0 * d0);
        assert_eq!(g.blocks[0].x1, TANK_LENGTH);
        assert!((g.blocks[1].x0 - 0.4085).abs() < 1e-12);
        let gate = g.gate.unwrap();
        assert!((gate.x - 0.39425).abs() < 1e-12 && gate.thickness == 3.0 * d0);
        let plate = g.gate_particles(d0);
        assert_eq!(plate.len(), 3 * 31);
        assert!(plate.iter().any(|p| (p[0] - gate.x).abs() < 1e-12));
        let fluid = g.lattice(d0);
        let min_gap = fluid
            .iter()
            .flat_map(|f| plate.iter().map(move |q| (f[0] - q[0]).hypot(f[1] - q[1])))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (min_gap - d0).abs() < 1e-9,
            "closest fluid to the plate: {min_gap}"
        );
    }

    /// Bed under the tank: depth 0.15 - y; left wall: tank; end wall:
    /// channel; above the water: 0.
    #[test]
    fn depth_at_rest_follows_the_nearest_block() {
        let g = Geometry::dam_break(0.038);
        assert!((g.depth_at_rest([0.1, -0.002]) - 0.152).abs() < 1e-12);
        assert!((g.depth_at_rest([-0.003, 0.05]) - 0.1).abs() < 1e-12);
        assert!((g.depth_at_rest([2.003, 0.01]) - 0.028).abs() < 1e-12);
        assert_eq!(g.depth_at_rest([2.003, 0.2]), 0.0);
    }

    #[test]
    fn surface_of_each_block() {
        let g = Geometry::dam_break(0.038);
        assert_eq!(g.surface_above(0.1, 0.05), TANK_DEPTH);
        assert_eq!(g.surface_above(1.0, 0.01), 0.038);
    }
}
