//! The overlap error against an experimental profile (docs/metric.md §5.6).

use crate::{GridSpec, PostError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use wetbed_reference::Profile;

/// Default vertical offset of the experimental profile for the error band,
/// m: the digitising scatter of the SPHERIC Test 5 profiles, about +-0.7 cm
/// (docs/reference.md §6).
pub const DEFAULT_PROFILE_OFFSET: f64 = 0.007;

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

/// The overlap error of docs/metric.md §5.6: within the profile's `x_window` (m,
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

/// The experimental profile moved vertically by `dy` (m, positive up):
/// every surface point's height plus `dy`, never below the bed (y = 0).
/// Its [`Profile::polygon`] still closes along the bed, so raising the
/// profile adds a band of water under the whole surface and lowering it
/// removes one; the x window is unchanged. The errors against the profile
/// moved by -dy and +dy bracket what the digitising scatter allows.
pub fn offset_profile(profile: &Profile, dy: f64) -> Profile {
    let y = profile.y().iter().map(|&y| (y + dy).max(0.0)).collect();
    Profile::new(
        format!("{} {:+.1} cm", profile.label, 100.0 * dy),
        profile.time,
        profile.x().to_vec(),
        y,
        profile.source.clone(),
    )
}

/// The uncertainty band of an error: the smallest and largest of the
/// error against the profile as digitised (`central`) and against it moved
/// down and up ([`offset_profile`]), all fractions. `None` when either
/// offset error is unknown (a lowered profile with no water in the window).
pub fn error_band(central: f64, down: Option<f64>, up: Option<f64>) -> Option<(f64, f64)> {
    let (down, up) = (down?, up?);
    Some((central.min(down).min(up), central.max(down).max(up)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_reference::ProfileSource;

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

    /// A flat profile 4 m deep over x = 0..4 on the 10 x 10 unit grid of
    /// `counts_nodes_by_hand`, against a fluid mask of rows 0..=4 in the
    /// columns 0..=4: the polygon (0,4), (4,4), (4,0), (0,0) holds rows 0..=3
    /// (row 4 lies on its top edge, outside by the half-open rule) in columns
    /// 0..=3 (column 4 on its right edge): 16 wet nodes; the mask adds row 4
    /// and column 4: 25 - 16 = 9 mismatches. Raised by 1: rows 0..=4, 20 wet,
    /// 5 mismatches (column 4). Lowered by 1: rows 0..=2, 12 wet, 13
    /// mismatches. Errors 9/16, 5/20, 13/12; band (0.25, 13/12).
    #[test]
    fn offset_profiles_move_the_surface_and_keep_the_bed() {
        let grid = GridSpec::with_counts([0.0, 9.0, 0.0, 9.0], 10, 10).unwrap();
        let fluid: Vec<bool> = (0..100).map(|n| n % 10 <= 4 && n / 10 <= 4).collect();
        let flat = Profile::new(
            "flat".into(),
            0.1,
            vec![0.0, 4.0],
            vec![4.0, 4.0],
            ProfileSource::Stoker,
        );
        let error = |dy: f64| {
            let moved = offset_profile(&flat, dy);
            let e = overlap_error(&grid, &fluid, &moved.polygon(), moved.x_window()).unwrap();
            (e.exp_nodes, e.mismatch_nodes, e.error)
        };
        assert_eq!(error(0.0), (16, 9, 9.0 / 16.0));
        assert_eq!(error(1.0), (20, 5, 0.25));
        assert_eq!(error(-1.0), (12, 13, 13.0 / 12.0));
        assert_eq!(
            error_band(9.0 / 16.0, Some(13.0 / 12.0), Some(0.25)),
            Some((0.25, 13.0 / 12.0))
        );
        assert_eq!(error_band(0.5, None, Some(0.25)), None);
    }

    #[test]
    fn a_lowered_profile_never_goes_below_the_bed() {
        let p = Profile::new(
            "p".into(),
            0.2,
            vec![0.0, 1.0, 2.0],
            vec![0.005, 0.02, 0.001],
            ProfileSource::Stoker,
        );
        let down = offset_profile(&p, -0.007);
        // 0.02 - 0.007 = 0.013; the other two clamp at the bed.
        assert_eq!((down.y()[0], down.y()[2]), (0.0, 0.0));
        assert!((down.y()[1] - 0.013).abs() < 1e-15);
        assert_eq!(down.x(), p.x());
    }
}
