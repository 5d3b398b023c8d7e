//! The overlap error end to end on synthetic blocks (SPEC 5.6).

mod common;
use common::{D0, snapshot};
use wetbed_postproc::{
    GridSpec, NodeValues, Walls, detect_boundary, interpolate_to_grid, overlap_error, seed_dummies,
    seed_wall_nodes, triangulate,
};

const R: f64 = D0;
const H: f64 = 0.001;

/// Particles that fill [x0, x1] x [0, top] once grown by r: centres from
/// x0 + r to x1 - r and from d0/2 (on the bed) to top - r.
fn filling(x0: f64, x1: f64, top: f64) -> (Vec<f64>, Vec<f64>) {
    let nx = ((x1 - x0 - 2.0 * R) / D0).round() as usize + 1;
    let ny = ((top - R - D0 / 2.0) / D0).round() as usize + 1;
    let mut x = Vec::new();
    let mut y = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            x.push(x0 + R + i as f64 * D0);
            y.push(D0 / 2.0 + j as f64 * D0);
        }
    }
    (x, y)
}

fn error_of(particles: (Vec<f64>, Vec<f64>), rect: [f64; 3]) -> f64 {
    let snap = snapshot(particles);
    let walls = Walls {
        segments: vec![wetbed_postproc::Segment {
            a: [-1.0, 0.0],
            b: [2.0, 0.0],
        }],
    };
    let boundary = detect_boundary(&snap, &walls, R);
    let dummies = seed_dummies(&snap, &boundary, D0 / 2.0);
    let mesh = triangulate(&snap, &dummies, &seed_wall_nodes(&snap, &walls, R), R).unwrap();
    let spec = GridSpec::from_window([0.0, 0.6, 0.0, 0.2], H).unwrap();
    let grid = interpolate_to_grid(&mesh, &spec, &NodeValues::none());
    let [x0, x1, top] = rect;
    let polygon = [[x0, top], [x1, top], [x1, 0.0], [x0, 0.0]];
    overlap_error(&spec, &grid.fluid, &polygon, (x0, x1))
        .unwrap()
        .error
}

/// "To grid resolution": one row of nodes along the wetted outline
/// (top and both sides, the bed is matched by the wall nodes) may differ,
/// (width + 2 height) / h nodes out of width height / h^2.
fn resolution(rect: [f64; 3]) -> f64 {
    let [x0, x1, top] = rect;
    ((x1 - x0) + 2.0 * top) * H / ((x1 - x0) * top)
}

/// A block that fills the rectangular "experiment" exactly has error 0
/// to grid resolution (what is left are the scallops between the surface
/// particles and the rounded top corners).
#[test]
fn a_block_that_fills_the_profile_has_no_error() {
    let rect = [0.1, 0.4, 0.095];
    let e = error_of(filling(0.1, 0.4, 0.095), rect);
    assert!(
        e < resolution(rect),
        "error {e} vs resolution {}",
        resolution(rect)
    );
}

/// The same block shifted downstream by s = 0.05 m: within the profile's
/// window [x0, x1] the strip [x0, x0 + s] of water is missing, and the
/// block's overhang beyond x1 is outside the window, so the error is
/// s (top) / ((x1 - x0) top) = s / (x1 - x0) = 0.05 / 0.3 = 1/6.
#[test]
fn a_shifted_block_has_the_analytic_error() {
    let rect = [0.1, 0.4, 0.095];
    let e = error_of(filling(0.15, 0.45, 0.095), rect);
    let analytic = 0.05 / 0.3;
    assert!(
        (e - analytic).abs() < resolution(rect),
        "error {e} vs {analytic}"
    );
}
