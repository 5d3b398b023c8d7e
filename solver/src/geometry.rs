//! The case geometry (docs/model.md §1): water blocks filled with a square
//! lattice, fixed wall lines and the gate.

use crate::config::CaseConfig;
use crate::constants::{DOMAIN_LENGTH, DOMAIN_TOP, GATE_SPEED, TANK_LENGTH, WALL_HEIGHT};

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

pub use wetbed_io::run_json::{Gate, WallLine};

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
    /// The dam break of a case: its channel `depth` and `tank_fill`.
    pub fn of_case(case: &CaseConfig) -> Geometry {
        Geometry::dam_break(case.depth, case.tank_fill)
    }

    /// docs/model.md §1: a tank 0.38 m long filled to `tank_fill` (H = 0.15 m
    /// by default) behind the gate, channel water of `depth` from the gate
    /// to the end wall at x = 2 m.
    pub fn dam_break(depth: f64, tank_fill: f64) -> Geometry {
        Geometry {
            blocks: vec![
                WaterBlock {
                    x0: 0.0,
                    x1: TANK_LENGTH,
                    y0: 0.0,
                    y1: tank_fill,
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

    /// The fluid lattice of every block at spacing d0 ([`WaterBlock::fill`]),
    /// each point with its depth below the top of its lattice column (for
    /// the hydrostatic initial density). Blocks in order; within a block,
    /// rows bottom to top, x fastest.
    pub fn lattice(&self, d0: f64) -> Vec<LatticePoint> {
        self.blocks.iter().flat_map(|b| b.lattice(d0)).collect()
    }
}

/// One fluid particle of the initial lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticePoint {
    /// Position, m.
    pub p: [f64; 2],
    /// Depth below the water surface at rest of its lattice column, m.
    pub depth: f64,
}

/// How the square lattice of spacing d0 fills a [`WaterBlock`]: `rows`
/// full rows of `columns` particles and, on top, `extra` (< `columns`)
/// particles in the columns nearest the block's left edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BlockFill {
    /// Columns: as many as fit with d0/2 to spare at both side edges.
    pub columns: usize,
    /// Full rows.
    pub rows: usize,
    /// Particles of the partial top row.
    pub extra: usize,
}

impl BlockFill {
    /// Particles in the block.
    pub fn count(&self) -> usize {
        self.columns * self.rows + self.extra
    }

    /// Particles in column `i` (0 = the left edge's).
    pub fn rows_in(&self, i: usize) -> usize {
        self.rows + usize::from(i < self.extra)
    }
}

impl WaterBlock {
    /// The block's lattice: it holds the block's water, round(area / d0^2)
    /// particles of d0^2 each (so the fluid area is the block's to half a
    /// particle at every resolution, docs/model.md §1), on the square lattice
    /// of spacing d0 that starts d0/2 from the left and bottom edges. The
    /// particles fill rows of as many columns as fit; the remainder is a
    /// partial top row from the left edge (a step of d0 in the surface
    /// rather than a head lowered by up to d0: whole rows alone,
    /// floor(height / d0), lose 5 % of the tank's head at d = 38 mm, res 4).
    /// Its top may stand above `y1` by up to d0 when the columns leave a
    /// gap below d0 at the right edge: the gap's water is on top. Left at
    /// the left edge, the remainder of the channel block (a few particles
    /// at d = 38 mm, where 1.62 m is not a whole number of d0) sits by the
    /// gate, which the bore passes at once, not as lone bumps downstream.
    pub fn fill(&self, d0: f64) -> BlockFill {
        let columns = lattice_count(self.x1 - self.x0, d0);
        if columns == 0 {
            return BlockFill {
                columns,
                rows: 0,
                extra: 0,
            };
        }
        let area = (self.x1 - self.x0) * (self.y1 - self.y0);
        let particles = (area / (d0 * d0)).round() as usize;
        BlockFill {
            columns,
            rows: particles / columns,
            extra: particles % columns,
        }
    }

    /// The points of [`WaterBlock::fill`], each with its depth below its
    /// column's top, (rows in the column - j - 1/2) d0 for row j: the
    /// weight of the particles above it and half its own, so a run starts
    /// in hydrostatic equilibrium with the water the lattice holds.
    pub fn lattice(&self, d0: f64) -> Vec<LatticePoint> {
        let fill = self.fill(d0);
        let mut points = Vec::with_capacity(fill.count());
        for j in 0..=fill.rows {
            for i in (0..fill.columns).filter(|&i| j < fill.rows_in(i)) {
                points.push(LatticePoint {
                    p: [
                        self.x0 + (i as f64 + 0.5) * d0,
                        self.y0 + (j as f64 + 0.5) * d0,
                    ],
                    depth: (fill.rows_in(i) as f64 - j as f64 - 0.5) * d0,
                });
            }
        }
        points
    }

    /// Height of the water surface at rest above abscissa x, m: the top of
    /// the lattice column nearest x.
    pub fn surface_at(&self, x: f64, d0: f64) -> f64 {
        let fill = self.fill(d0);
        let column = ((x - self.x0) / d0).floor().max(0.0) as usize;
        let column = column.min(fill.columns.saturating_sub(1));
        self.y0 + fill.rows_in(column) as f64 * d0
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
    /// particle faces, m (0 above it): the surface of the lattice at spacing
    /// d0 ([`WaterBlock::surface_at`]) of the block nearest in x (a block
    /// covering x is at distance 0; on a tie, the higher one). Wall
    /// particles start with the density of this hydrostatic pressure.
    pub fn depth_at_rest(&self, p: [f64; 2], d0: f64) -> f64 {
        let distance = |b: &WaterBlock| (b.x0 - p[0]).max(p[0] - b.x1).max(0.0);
        let nearest = self.blocks.iter().min_by(|a, b| {
            distance(a)
                .total_cmp(&distance(b))
                .then(b.y1.total_cmp(&a.y1))
        });
        nearest.map_or(0.0, |b| (b.surface_at(p[0], d0) - p[1]).max(0.0))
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
    use crate::constants::{CHANNEL_LENGTH, TANK_DEPTH};

    /// depth 0.018, res 4: d0 = 0.0045; the tank's 0.38 x 0.15 = 0.057 m^2
    /// is 2814.8 -> 2815 particles in 0.38/0.0045 = 84.4 -> 84 columns:
    /// 33 rows and 43 on top; the channel 1.62 x 0.018 / 0.0045^2 = 1440 =
    /// 360 columns x 4 rows exactly.
    /// res 10: d0 = 0.0018; 0.057 / 3.24e-6 = 17592.6 -> 17593 = 83 x 211
    /// + 80; the channel 900 x 10.
    #[test]
    fn counts_at_res_4_and_10() {
        let g = Geometry::dam_break(0.018, TANK_DEPTH);
        let tank = g.blocks[0].fill(0.0045);
        assert_eq!(
            (tank.columns, tank.rows, tank.extra),
            (84, 33, 43),
            "{tank:?}"
        );
        assert_eq!(g.lattice(0.0045).len(), 2815 + 1440);
        assert_eq!(g.lattice(0.0018).len(), 17593 + 9000);
    }

    /// The fluid area, particles x d0^2, is 0.38 H + 1.62 d to 0.5 % (and
    /// each block's to half a particle) at res 4, 5, 6, 10 for both
    /// depths. Whole rows (floor(H / d0)) were 2.6 % short at d = 38 mm,
    /// res 4: 1,280 particles for 1,314.
    #[test]
    fn fluid_area_is_the_tanks_water_at_every_resolution() {
        for depth in [0.018, 0.038] {
            let g = Geometry::dam_break(depth, TANK_DEPTH);
            let want = TANK_LENGTH * TANK_DEPTH + CHANNEL_LENGTH * depth;
            for res in [4, 5, 6, 10] {
                let d0 = depth / f64::from(res);
                let area = g.lattice(d0).len() as f64 * d0 * d0;
                assert!(
                    (area / want - 1.0).abs() < 5e-3,
                    "d = {depth}, res {res}: {area} vs {want}"
                );
                for b in &g.blocks {
                    let block = (b.x1 - b.x0) * (b.y1 - b.y0);
                    let held = b.fill(d0).count() as f64 * d0 * d0;
                    assert!((held - block).abs() <= 0.5 * d0 * d0 + 1e-15);
                }
            }
        }
        let d0 = 0.0095;
        assert_eq!(
            Geometry::dam_break(0.038, TANK_DEPTH).lattice(d0).len(),
            1314
        );
    }

    /// `tank_fill` = 0.168 (the paper's counts): at d = 18 mm, res 4, the
    /// tank holds 0.38 x 0.168 / 0.0045^2 = 3152.6 -> 3153 particles, 4,593
    /// with the channel's 1,440; its area is within half a particle of
    /// 0.38 x 0.168 = 0.06384 m^2. (Whole rows, 84 x floor(37.3) = 3108,
    /// gave the paper's "about 4,550": 4,548.)
    #[test]
    fn tank_fill_sets_the_tanks_water() {
        let g = Geometry::dam_break(0.018, 0.168);
        assert_eq!(g.blocks[0].y1, 0.168);
        let d0 = 0.0045;
        assert_eq!(g.blocks[0].fill(d0).count(), 3153);
        assert_eq!(g.lattice(d0).len(), 3153 + 1440);
        let case = CaseConfig {
            tank_fill: 0.168,
            ..CaseConfig::default()
        };
        assert_eq!(Geometry::of_case(&case), g);
    }

    /// The lattice is square at d0, d0/2 from the bed, the side walls and
    /// the gate, with the partial top row at the left (d = 38 mm, res 4:
    /// tank 15 rows of 40 and 32 on top, top-row centre 15.5 d0 = 0.14725).
    #[test]
    fn lattice_keeps_half_a_spacing_from_the_walls() {
        for (depth, d0) in [(0.018, 0.0045), (0.038, 0.0095)] {
            let points = Geometry::dam_break(depth, TANK_DEPTH).lattice(d0);
            for LatticePoint { p, .. } in &points {
                assert!(p[0] >= 0.5 * d0 - 1e-12 && p[0] <= DOMAIN_LENGTH - 0.5 * d0 + 1e-12);
                assert!(p[1] >= 0.5 * d0 - 1e-12);
                assert!(
                    (p[0] - TANK_LENGTH).abs() >= 0.5 * d0 - 1e-12,
                    "{p:?} touches the gate"
                );
                let on_lattice = |v: f64| ((v / d0 - 0.5).round() - (v / d0 - 0.5)).abs() < 1e-6;
                assert!(on_lattice(p[0]) || p[0] > TANK_LENGTH, "{p:?}");
                assert!(on_lattice(p[1]), "{p:?}");
            }
        }
        let top: Vec<f64> = Geometry::dam_break(0.038, TANK_DEPTH).blocks[0]
            .lattice(0.0095)
            .iter()
            .filter(|q| (q.p[1] - 0.147_25).abs() < 1e-9)
            .map(|q| q.p[0])
            .collect();
        assert_eq!(top.len(), 32);
        assert!((top[31] - 31.5 * 0.0095).abs() < 1e-12);
    }

    /// Depths below the column tops: d = 38 mm, res 4, tank column 0 has
    /// 16 rows (top 0.152 m), column 39 has 15 (top 0.1425 m); the bottom
    /// particle of each is 15.5 d0 = 0.14725 and 14.5 d0 = 0.13775 deep;
    /// the top particle of column 0 is d0/2 = 0.00475 deep.
    #[test]
    fn lattice_depths_are_below_the_column_tops() {
        let d0 = 0.0095;
        let tank = Geometry::dam_break(0.038, TANK_DEPTH).blocks[0];
        let points = tank.lattice(d0);
        let at = |x: f64, y: f64| {
            points
                .iter()
                .find(|q| (q.p[0] - x).abs() < 1e-9 && (q.p[1] - y).abs() < 1e-9)
                .map(|q| q.depth)
        };
        let close = |a: Option<f64>, b: f64| a.is_some_and(|a| (a - b).abs() < 1e-12);
        assert!(close(at(0.00475, 0.00475), 0.14725));
        assert!(close(at(39.5 * d0, 0.00475), 0.13775));
        assert!(close(at(0.00475, 15.5 * d0), 0.00475));
        assert!(at(39.5 * d0, 15.5 * d0).is_none());
        assert!((tank.surface_at(0.001, d0) - 0.152).abs() < 1e-12);
        assert!((tank.surface_at(0.379, d0) - 0.1425).abs() < 1e-12);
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
        // The water is 5 whole rows of 10: no partial row.
        assert_eq!(g.lattice(d0).len(), 50);
    }

    /// A 3 d0 gate plate at res 4 of d = 38 mm (d0 = 9.5 mm): the channel
    /// starts at 0.38 + 0.0285 = 0.4085 m, the tank is unchanged, the plate
    /// has 3 columns and 0.3 / 0.0095 = 31.6 -> 31 rows, its centre column
    /// at the plate centre 0.39425 m.
    #[test]
    fn gate_plate_makes_room_downstream() {
        let d0 = 0.0095;
        let g = Geometry::dam_break(0.038, TANK_DEPTH).with_gate_plate(3.0 * d0);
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
            .flat_map(|f| {
                plate
                    .iter()
                    .map(move |q| (f.p[0] - q[0]).hypot(f.p[1] - q[1]))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            (min_gap - d0).abs() < 1e-9,
            "closest fluid to the plate: {min_gap}"
        );
    }

    /// d = 38 mm, res 4 (d0 = 9.5 mm): the bed under tank column 36 (15
    /// rows, top 0.1425 m) at y = -0.002 is 0.1445 deep; the left wall
    /// faces column 0 (16 rows, top 0.152 m); the end wall faces the
    /// channel's last column (4 rows, top 0.038 m); above the water: 0.
    #[test]
    fn depth_at_rest_follows_the_nearest_block() {
        let g = Geometry::dam_break(0.038, TANK_DEPTH);
        let d0 = 0.0095;
        assert!((g.depth_at_rest([0.35, -0.002], d0) - 0.1445).abs() < 1e-12);
        assert!((g.depth_at_rest([-0.003, 0.05], d0) - 0.102).abs() < 1e-12);
        assert!((g.depth_at_rest([2.003, 0.01], d0) - 0.028).abs() < 1e-12);
        assert_eq!(g.depth_at_rest([2.003, 0.2], d0), 0.0);
    }
}
