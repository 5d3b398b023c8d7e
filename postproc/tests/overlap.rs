//! The overlap error end to end on synthetic blocks (docs/metric.md §5.6).

mod common;
use common::{D0, snapshot};
use wetbed_postproc::{GridSpec, NodeValues, Walls, interpolate_to_grid, overlap_error};

const H: f64 = 0.001;

/// Particles that stand for the water of [x0, x1] x [0, top]: a lattice
/// whose outer centres are d0/2 inside it (each particle's d0 x d0 cell).
fn filling(x0: f64, x1: f64, top: f64) -> (Vec<f64>, Vec<f64>) {
    let nx = ((x1 - x0) / D0).round() as usize;
    let ny = (top / D0).round() as usize;
    let mut x = Vec::new();
    let mut y = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            x.push(x0 + D0 / 2.0 + i as f64 * D0);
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
    let (_, mesh) = common::mesh(&snap, &walls);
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

/// A block that stands for the rectangular "experiment" exactly has error
/// 0 to grid resolution (what is left are the rounded top corners).
#[test]
fn a_block_that_fills_the_profile_has_no_error() {
    let rect = [0.1, 0.4, 0.09];
    let e = error_of(filling(0.1, 0.4, 0.09), rect);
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
    let rect = [0.1, 0.4, 0.09];
    let e = error_of(filling(0.15, 0.45, 0.09), rect);
    let analytic = 0.05 / 0.3;
    assert!(
        (e - analytic).abs() < resolution(rect),
        "error {e} vs {analytic}"
    );
}

/// d38_2 runs out to x = 103.17 cm and back to 98.33 cm at its end: the
/// wet bed under its far field, beyond the last point, is water (docs/metric.md §5.6).
#[test]
fn the_far_field_of_d38_2_is_wet_beyond_its_last_point() {
    let set = wetbed_reference::resolve("spheric-d38", 0.038).unwrap();
    let d38_2 = set.profiles.iter().find(|p| p.label == "d38_2").unwrap();
    let last = *d38_2.x().last().unwrap();
    assert!((last - 0.983301).abs() < 1e-9, "last point at {last}");
    let polygon = d38_2.polygon();
    for x in [0.99, 1.01, 1.03] {
        assert!(
            wetbed_postproc::point_in_polygon(&polygon, x, 0.02),
            "x = {x}: dry"
        );
    }
    assert!(!wetbed_postproc::point_in_polygon(&polygon, 1.01, 0.06));
}
