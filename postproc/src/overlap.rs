//! The overlap error against an experimental profile (SPEC 5.6).

use crate::{GridSpec, PostError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The error of one profile time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OverlapError {
    /// mismatch_nodes / exp_nodes (a fraction, not per cent).
    pub error: f64,
    /// Grid nodes in the profile's x window where the experiment has water.
    pub exp_nodes: usize,
    /// Nodes in the window where exactly one of experiment and simulation has water.
    pub mismatch_nodes: usize,
}

/// Even-odd point-in-polygon: true when a ray from (x, y) to +x crosses
/// the closed `polygon` (vertices in order, the last joined to the first)
/// an odd number of times. Works for self-overlapping (overturning)
/// profiles; the points are never sorted.
pub fn point_in_polygon(polygon: &[[f64; 2]], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut prev = match polygon.last() {
        Some(p) => *p,
        None => return false,
    };
    for &cur in polygon {
        // Half-open in y so a vertex on the ray is counted once.
        if (cur[1] > y) != (prev[1] > y) {
            let t = (y - cur[1]) / (prev[1] - cur[1]);
            if x < cur[0] + t * (prev[0] - cur[0]) {
                inside = !inside;
            }
        }
        prev = cur;
    }
    inside
}

/// The overlap error of SPEC 5.6: within the profile's `x_window` (m,
/// inclusive), count the grid nodes where exactly one of "inside the
/// experimental `polygon`" (even-odd) and "simulation has fluid" (`fluid`,
/// one flag per node of `grid`) holds, and divide by the number of nodes
/// inside the polygon. Errors when the window holds no experimental water.
pub fn overlap_error(
    grid: &GridSpec,
    fluid: &[bool],
    polygon: &[[f64; 2]],
    x_window: (f64, f64),
) -> Result<OverlapError, PostError> {
    assert_eq!(fluid.len(), grid.len(), "one fluid flag per grid node");
    let columns: Vec<usize> = (0..grid.nx)
        .filter(|&i| grid.x(i) >= x_window.0 && grid.x(i) <= x_window.1)
        .collect();
    let (exp_nodes, mismatch_nodes) = (0..grid.ny)
        .into_par_iter()
        .map(|j| {
            let y = grid.y(j);
            columns.iter().fold((0usize, 0usize), |(exp, miss), &i| {
                let wet = point_in_polygon(polygon, grid.x(i), y);
                (
                    exp + wet as usize,
                    miss + (wet != fluid[j * grid.nx + i]) as usize,
                )
            })
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    if exp_nodes == 0 {
        return Err(PostError::Invalid(format!(
            "overlap error: no grid node lies inside the experimental profile within x = {} .. {} m; is the grid window right?",
            x_window.0, x_window.1
        )));
    }
    Ok(OverlapError {
        error: mismatch_nodes as f64 / exp_nodes as f64,
        exp_nodes,
        mismatch_nodes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bow tie (self-crossing) polygon: even-odd puts (0.25, 0.5) and
    /// (0.75, 0.5) inside, (0.5, 0.9) outside; a square's inside is inside.
    #[test]
    fn even_odd_handles_a_self_crossing_polygon() {
        let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(point_in_polygon(&bow, 0.1, 0.5));
        assert!(point_in_polygon(&bow, 0.9, 0.5));
        assert!(!point_in_polygon(&bow, 0.5, 0.9));
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(point_in_polygon(&square, 0.5, 0.5));
        assert!(!point_in_polygon(&square, 1.5, 0.5));
    }

    /// A 10 x 10 node grid at spacing 1, a polygon covering x, y in
    /// (-0.5, 4.5): 5 x 5 = 25 wet nodes; a fluid mask of columns 0..=5
    /// over rows 0..=4 adds 5 mismatches: error 5 / 25 = 0.2.
    #[test]
    fn counts_nodes_by_hand() {
        let grid = GridSpec::with_counts([0.0, 9.0, 0.0, 9.0], 10, 10).unwrap();
        let poly = [[-0.5, -0.5], [4.5, -0.5], [4.5, 4.5], [-0.5, 4.5]];
        let fluid: Vec<bool> = (0..100).map(|n| n % 10 <= 5 && n / 10 <= 4).collect();
        let e = overlap_error(&grid, &fluid, &poly, (0.0, 9.0)).unwrap();
        assert_eq!((e.exp_nodes, e.mismatch_nodes), (25, 5));
        assert!((e.error - 0.2).abs() < 1e-15);
        // The window x <= 4 hides the mismatched column 5.
        assert_eq!(
            overlap_error(&grid, &fluid, &poly, (0.0, 4.0))
                .unwrap()
                .mismatch_nodes,
            0
        );
    }
}
