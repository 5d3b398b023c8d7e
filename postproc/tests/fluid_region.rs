//! The fluid region the triangle rule keeps (SPEC 5.3) and the linear
//! reproduction of the barycentric grid (SPEC 5.4).

mod common;
use common::{D0, block, jitter, snapshot};
use std::f64::consts::PI;
use wetbed_postproc::{
    Dummies, FluidMesh, GridSpec, NodeValues, Snapshot, Walls, detect_boundary,
    interpolate_to_grid, seed_dummies, seed_wall_nodes, triangulate,
};

const R: f64 = D0;

fn mesh(snap: &Snapshot, walls: &Walls) -> (Dummies, FluidMesh) {
    let boundary = detect_boundary(snap, walls, R);
    let dummies = seed_dummies(snap, &boundary, D0 / 2.0);
    let wall_nodes = seed_wall_nodes(snap, walls, R);
    let mesh = triangulate(snap, &dummies, &wall_nodes, R).unwrap();
    (dummies, mesh)
}

/// The block's particle rectangle W x H grown by r is a rounded rectangle
/// of area (W + 2r)(H + 2r) - (4 - pi) r^2; the kept triangles cover it to
/// 2 % (the scallops between surface particles lose about 4.5 % of the
/// r-wide rim, about 0.6 % of the total here).
#[test]
fn a_block_gives_the_block_grown_by_r() {
    let (nx, ny) = (40, 20);
    let snap = snapshot(block(nx, ny, 0.0, 0.0));
    let (_, mesh) = mesh(&snap, &Walls::none());
    let (w, h) = ((nx - 1) as f64 * D0, (ny - 1) as f64 * D0);
    let expected = (w + 2.0 * R) * (h + 2.0 * R) - (4.0 - PI) * R * R;
    let area = mesh.fluid_area();
    assert!(
        (area / expected - 1.0).abs() < 0.02,
        "area {area} vs {expected}"
    );
    assert_eq!(mesh.region_count(), 1);
}

/// The same with jitter of 0.1 d0: still one region, still the area.
#[test]
fn a_jittered_block_is_still_the_block() {
    let (nx, ny) = (40, 20);
    let (mut x, mut y) = block(nx, ny, 0.0, 0.0);
    jitter(&mut x, &mut y, 0.1 * D0, 11);
    let (_, mesh) = mesh(&snapshot((x, y)), &Walls::none());
    let (w, h) = ((nx - 1) as f64 * D0, (ny - 1) as f64 * D0);
    let expected = (w + 2.0 * R) * (h + 2.0 * R) - (4.0 - PI) * R * R;
    assert!((mesh.fluid_area() / expected - 1.0).abs() < 0.02);
    assert_eq!(mesh.region_count(), 1);
}

/// Two blocks whose facing particle columns are 3 d0 apart: their disks
/// leave 1 d0 of air between them, and the rule keeps it: two regions.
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
/// the disks reach 1 d0 into it, the rest (radius 3 d0) stays air: no
/// grid node within 2.9 d0 of its centre is fluid, and the kept area is
/// the grown block minus a disk of about radius 3 d0.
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
        .filter(|&n| (spec.x(n % spec.nx) - c.0).hypot(spec.y(n / spec.nx) - c.1) < 2.9 * D0)
        .count();
    assert_eq!(wet_in_cavity, 0);
    // ... while the block around it is wet: (31 d0)^2 less the cavity, 100 nodes per d0^2.
    assert!(grid.fluid_nodes() as f64 > 0.95 * (31.0f64.powi(2) - PI * 9.0) * 100.0);
    // The cavity holds at least the disk of radius 2.9 d0 of air.
    let full = (31.0 * D0).powi(2); // 29 d0 of particles grown by r = d0 on each side
    assert!(mesh.fluid_area() < full - PI * (2.9 * D0).powi(2));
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
