//! The fluid region the triangle rule keeps (docs/metric.md §5.3) and the linear
//! reproduction of the barycentric grid (docs/metric.md §5.4).

mod common;
use common::{D0, block, jitter, mesh, mesh_with, snapshot};
use std::f64::consts::PI;
use wetbed_postproc::{
    GridSpec, NodeValues, Segment, Snapshot, SurfaceParams, Walls, interpolate_to_grid,
};

/// A shape made of lattice cells (in units of d0, cell (i, j) the square
/// [i, i+1] x [j, j+1] with its particle at the centre): its true water is
/// the union of the cells, d0/2 beyond the outer particle centres.
struct Cells {
    cells: std::collections::BTreeSet<(i64, i64)>,
    /// A bed at y = 0 under it (cells from row 0 touch it).
    on_bed: bool,
}

impl Cells {
    fn new(cells: impl IntoIterator<Item = (i64, i64)>, on_bed: bool) -> Self {
        Cells {
            cells: cells.into_iter().collect(),
            on_bed,
        }
    }

    fn rect(i0: i64, j0: i64, w: i64, h: i64) -> Vec<(i64, i64)> {
        (j0..j0 + h)
            .flat_map(|j| (i0..i0 + w).map(move |i| (i, j)))
            .collect()
    }

    fn particles(&self, d0: f64) -> Snapshot {
        let (x, y) = self
            .cells
            .iter()
            .map(|&(i, j)| ((i as f64 + 0.5) * d0, (j as f64 + 0.5) * d0))
            .unzip();
        Snapshot::at_rest(0.0, x, y)
    }

    fn walls(&self) -> Walls {
        if self.on_bed {
            Walls {
                segments: vec![Segment {
                    a: [-1.0, 0.0],
                    b: [1.0, 0.0],
                }],
            }
        } else {
            Walls::none()
        }
    }

    fn wet(&self, x: f64, y: f64, d0: f64) -> bool {
        self.cells
            .contains(&((x / d0).floor() as i64, (y / d0).floor() as i64))
    }

    /// The cell edges with air on one side (free surface; along the bed
    /// they are walls), as segments in m.
    fn free_edges(&self, d0: f64) -> Vec<[[f64; 2]; 2]> {
        let mut edges = Vec::new();
        for &(i, j) in &self.cells {
            let (x0, y0, x1, y1) = (i as f64, j as f64, i as f64 + 1.0, j as f64 + 1.0);
            let sides = [
                ((i, j - 1), [[x0, y0], [x1, y0]]),
                ((i, j + 1), [[x0, y1], [x1, y1]]),
                ((i - 1, j), [[x0, y0], [x0, y1]]),
                ((i + 1, j), [[x1, y0], [x1, y1]]),
            ];
            for (next, edge) in sides {
                let bed = self.on_bed && next.1 < 0;
                if !self.cells.contains(&next) && !bed {
                    edges.push(edge.map(|p| p.map(|v| v * d0)));
                }
            }
        }
        edges
    }

    /// What the stages make of the shape at spacing `d0` and ARC radius
    /// `r_d0` (in d0): extra area per unit free perimeter (in d0), and the
    /// largest distance (in d0) of a wrongly classified grid node from the
    /// true free surface.
    fn measure(&self, d0: f64, r_d0: f64) -> (f64, f64, usize) {
        let params = SurfaceParams::for_spacing(d0, Some(r_d0 * d0), None).unwrap();
        let snap = self.particles(d0);
        let (_, mesh) = mesh_with(&snap, &self.walls(), params);
        let edges = self.free_edges(d0);
        let perimeter = edges.len() as f64 * d0;
        let area = self.cells.len() as f64 * d0 * d0;
        let extra = (mesh.fluid_area() - area) / perimeter / d0;
        let (xs, ys): (Vec<f64>, Vec<f64>) = (snap.x.clone(), snap.y.clone());
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min) - 3.0 * d0;
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 3.0 * d0;
        let spec = GridSpec::from_window([lo(&xs), hi(&xs), lo(&ys).max(0.0), hi(&ys)], d0 / 10.0)
            .unwrap();
        let grid = interpolate_to_grid(&mesh, &spec, &NodeValues::none());
        let mut worst: f64 = 0.0;
        for n in 0..spec.len() {
            let (x, y) = (spec.x(n % spec.nx), spec.y(n / spec.nx));
            if grid.fluid[n] != self.wet(x, y, d0) {
                let near = edges
                    .iter()
                    .map(|e| distance_to_segment([x, y], e[0], e[1]))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(near / d0);
            }
        }
        (extra, worst, mesh.region_count())
    }
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// The known shapes of the calibration: a flat block, an L, a film one
/// particle thick, a single particle, a block with a 2 d0 cavity, a blob
/// above the bed.
fn known_shapes() -> Vec<(&'static str, Cells, usize)> {
    let mut cavity = Cells::rect(0, 0, 16, 16);
    cavity.retain(|&(i, j)| !((7..9).contains(&i) && (7..9).contains(&j)));
    vec![
        ("flat block", Cells::new(Cells::rect(0, 0, 40, 10), true), 1),
        (
            "L",
            Cells::new(
                Cells::rect(0, 0, 30, 5)
                    .into_iter()
                    .chain(Cells::rect(0, 5, 6, 15)),
                true,
            ),
            1,
        ),
        ("film", Cells::new(Cells::rect(0, 0, 40, 1), true), 1),
        ("single particle", Cells::new([(0, 0)], false), 1),
        ("2 d0 cavity", Cells::new(cavity, true), 1),
        (
            "blob above the bed",
            Cells::new(Cells::rect(0, 3, 12, 6), true),
            1,
        ),
    ]
}

/// Every known shape, at several d0 and ARC radii from 0.8 to 1.2 d0:
/// the region's extra area per unit of free perimeter is within +-0.1 d0
/// (the surface stands where the particles' water ends, d0/2 beyond the
/// outer centres, whatever r), no grid node is on the wrong side farther
/// than d0 from the true surface, and the shape stays one region.
#[test]
fn known_shapes_stand_where_their_water_ends() {
    for (name, shape, regions) in known_shapes() {
        for d0 in [0.002, 0.0095] {
            for r_d0 in [0.8, 1.0, 1.2] {
                let (extra, worst, count) = shape.measure(d0, r_d0);
                let at = format!("{name}, d0 = {d0} m, r = {r_d0} d0");
                println!("{at}: extra {extra:+.3} d0, worst {worst:.2} d0, {count} region(s)");
                assert!(
                    extra.abs() <= 0.1,
                    "{at}: extra area per perimeter {extra} d0"
                );
                assert!(
                    worst <= 1.0,
                    "{at}: a node {worst} d0 off on the wrong side"
                );
                assert_eq!(count, regions, "{at}");
            }
        }
    }
}

/// The same block with jitter of 0.1 d0: one region, and the area of the
/// lattice's cells (40 x 20 d0^2) to 2 %.
#[test]
fn a_jittered_block_is_still_the_block() {
    let (nx, ny) = (40, 20);
    let (mut x, mut y) = block(nx, ny, 0.0, 0.0);
    jitter(&mut x, &mut y, 0.1 * D0, 11);
    let (_, mesh) = mesh(&snapshot((x, y)), &Walls::none());
    let expected = (nx * ny) as f64 * D0 * D0;
    assert!(
        (mesh.fluid_area() / expected - 1.0).abs() < 0.02,
        "{} vs {expected}",
        mesh.fluid_area()
    );
    assert_eq!(mesh.region_count(), 1);
}

/// Two blocks whose facing particle columns are 3 d0 apart: 2 d0 of air
/// between their water, and the rule keeps it: two regions.
#[test]
fn two_blobs_three_spacings_apart_stay_two() {
    let (mut x, mut y) = block(15, 10, 0.0, 0.0);
    let (x2, y2) = block(15, 10, 14.0 * D0 + 3.0 * D0, 0.0);
    x.extend(x2);
    y.extend(y2);
    let (_, mesh) = mesh(&snapshot((x, y)), &Walls::none());
    assert_eq!(mesh.region_count(), 2);
}

/// An air cavity of radius 4 d0 (no particle centre inside it) in a block:
/// the water reaches about d0/2 into it, the rest stays air: no grid node
/// within 3.4 d0 of its centre is fluid, and the kept area is the block's
/// cells minus a disk of about radius 3.5 d0.
#[test]
fn an_air_cavity_stays_empty() {
    let (nx, ny) = (30, 30);
    let (bx, by) = block(nx, ny, 0.0, 0.0);
    let c = (15.0 * D0, 15.0 * D0);
    let (x, y): (Vec<f64>, Vec<f64>) = bx
        .into_iter()
        .zip(by)
        .filter(|&(x, y)| (x - c.0).hypot(y - c.1) >= 4.0 * D0)
        .unzip();
    let snap = snapshot((x, y));
    let (_, mesh) = mesh(&snap, &Walls::none());
    assert_eq!(mesh.region_count(), 1);
    let spec = GridSpec::from_window([-0.01, 0.31, -0.01, 0.31], D0 / 10.0).unwrap();
    let grid = interpolate_to_grid(&mesh, &spec, &NodeValues::none());
    let wet_in_cavity = (0..spec.len())
        .filter(|&n| grid.fluid[n])
        .filter(|&n| (spec.x(n % spec.nx) - c.0).hypot(spec.y(n / spec.nx) - c.1) < 3.4 * D0)
        .count();
    assert_eq!(wet_in_cavity, 0);
    // ... while the block around it is wet: 30 x 30 d0^2 less the cavity, 100 nodes per d0^2.
    assert!(grid.fluid_nodes() as f64 > 0.95 * (900.0 - PI * 16.0) * 100.0);
    // The cavity holds at least the disk of radius 3.4 d0 of air.
    assert!(mesh.fluid_area() < (30.0 * D0).powi(2) - PI * (3.4 * D0).powi(2));
}

/// A linear field f = 3 + 2x - 5y (x, y in m) given at every vertex is
/// reproduced by Eq. (18) to 1e-12 at every fluid grid node, on a
/// jittered block with a bed and a second blob.
#[test]
fn a_linear_field_is_reproduced_exactly() {
    let (mut x, mut y) = block(30, 12, 0.0, 0.0);
    let (x2, y2) = block(8, 6, 0.4, 0.0);
    x.extend(x2);
    y.extend(y2);
    jitter(&mut x, &mut y, 0.1 * D0, 3);
    let snap = snapshot((x, y));
    let (_, mesh) = mesh(&snap, &Walls::tank(-0.01, 0.6, 0.3));
    let f = |x: f64, y: f64| 3.0 + 2.0 * x - 5.0 * y;
    let values = NodeValues::from_nodes(&mesh, &["f"], |node, out| {
        out[0] = f(node.position.x, node.position.y)
    });
    let spec = GridSpec::from_window([-0.01, 0.6, 0.0, 0.2], 0.001).unwrap();
    let grid = interpolate_to_grid(&mesh, &spec, &values);
    assert!(grid.fluid_nodes() > 20_000);
    for n in (0..spec.len()).filter(|&n| grid.fluid[n]) {
        let (gx, gy) = (spec.x(n % spec.nx), spec.y(n / spec.nx));
        assert!(
            (grid.value(n, 0) - f(gx, gy)).abs() < 1e-12,
            "node ({gx}, {gy})"
        );
    }
    // A node far from the fluid is not fluid and NaN.
    let far = spec.len() - 1;
    assert!(!grid.fluid[far] && grid.value(far, 0).is_nan());
}
