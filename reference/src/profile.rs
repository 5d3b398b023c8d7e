//! A free-surface profile at one time, and a named set of them.

use std::path::PathBuf;

use serde::Serialize;

use crate::archive::Verdict;
use crate::front::front_position;

/// Where a profile came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum ProfileSource {
    /// One of the archive files shipped inside the binary.
    Shipped,
    /// Sampled from the Stoker shallow-water solution.
    Stoker,
    /// A user's file, with the result of its checksum check.
    File {
        /// The file.
        path: PathBuf,
        /// Whether it is the archive's file.
        verdict: Verdict,
    },
}

/// One free-surface profile: the surface height y over x at one time.
///
/// Points are kept in the order of the file. The order is the contour the
/// digitiser traced, which runs backwards where the bore overturns, so it
/// must never be sorted: the water is the region inside [`Profile::polygon`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Profile {
    /// A short name: the archive label (`d38_3`) or `stoker@0.281`.
    pub label: String,
    /// Time of the profile on the experiment's clock, s.
    pub time: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    /// Where the profile came from.
    pub source: ProfileSource,
}

impl Profile {
    /// A profile from its points (m), in the order given.
    ///
    /// # Panics
    /// If `x` and `y` differ in length or are empty: callers build both
    /// from the same list of points, so that is a bug, not bad input.
    pub fn new(label: String, time: f64, x: Vec<f64>, y: Vec<f64>, source: ProfileSource) -> Self {
        assert_eq!(
            x.len(),
            y.len(),
            "profile {label}: x and y differ in length"
        );
        assert!(!x.is_empty(), "profile {label}: no points");
        Self {
            label,
            time,
            x,
            y,
            source,
        }
    }

    /// Horizontal positions, m from the upstream tank wall, in file order.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Surface heights above the bed, m, in file order.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false: a profile has at least one point.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The points as `[x, y]` pairs (m), in file order.
    pub fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.x.iter().zip(&self.y).map(|(&x, &y)| [x, y])
    }

    /// The water region as a polygon (m): the points in file order up to
    /// the furthest downstream one, then down to the bed there and back
    /// along the bed to the first point's x, `(x_max, 0), (x_first, 0)`;
    /// the closing edge to the first point is implied (docs/metric.md §5.6). Where the
    /// bore overturns, the contour runs backwards and on again, and the
    /// polygon self-intersects: use the even-odd rule. Points after the
    /// furthest downstream one run back over water already enclosed (the
    /// digitiser's far field going back and forth, as in `d38_2`, which
    /// reaches 103.17 cm and ends at 98.33 cm); closing at the last point
    /// instead would leave the wet bed beyond it dry, so they are left out.
    /// The points are never sorted.
    pub fn polygon(&self) -> Vec<[f64; 2]> {
        let furthest = self.furthest_downstream();
        let mut polygon: Vec<[f64; 2]> = self.points().take(furthest + 1).collect();
        polygon.push([self.x[furthest], 0.0]);
        polygon.push([self.x[0], 0.0]);
        polygon
    }

    /// The furthest downstream point `[x, y]` (m), where the polygon meets
    /// the bed.
    pub fn furthest_downstream_point(&self) -> [f64; 2] {
        let k = self.furthest_downstream();
        [self.x[k], self.y[k]]
    }

    /// Index of the furthest downstream point (largest x; the first of
    /// equals).
    fn furthest_downstream(&self) -> usize {
        self.x
            .iter()
            .enumerate()
            .fold(0, |best, (k, &x)| if x > self.x[best] { k } else { best })
    }

    /// The horizontal extent of the profile `(x_min, x_max)`, m: the window
    /// inside which the overlap error is counted.
    pub fn x_window(&self) -> (f64, f64) {
        span(&self.x)
    }

    /// The highest surface point, m.
    pub fn y_max(&self) -> f64 {
        span(&self.y).1
    }

    /// The bore front: the most downstream x (m) where the surface exceeds
    /// `depth + threshold`; see [`front_position`]. `None` also when the
    /// surface still exceeds that level at the profile's last point: the
    /// front has then left the profile's window, and its end is no front.
    pub fn front(&self, depth: f64, threshold: f64) -> Option<f64> {
        let still_high_at_end = self.y[self.y.len() - 1] > depth + threshold;
        if still_high_at_end {
            return None;
        }
        front_position(&self.x, &self.y, depth, threshold)
    }
}

/// Smallest and largest value of a non-empty slice.
fn span(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// A named set of profiles of one experiment (or of the Stoker solution).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceSet {
    /// The name it is known by (`spheric-d38`, `stoker`, or the path given).
    pub name: String,
    /// One line saying what it is and where it comes from.
    pub description: String,
    /// Channel (wet-bed) water depth d, m.
    pub depth: f64,
    /// Tank (reservoir) water depth H, m.
    pub tank_depth: f64,
    /// The profiles, by increasing time.
    pub profiles: Vec<Profile>,
}

impl ReferenceSet {
    /// The profile times, s.
    pub fn times(&self) -> Vec<f64> {
        self.profiles.iter().map(|p| p.time).collect()
    }

    /// The union of the profiles' x windows, m.
    pub fn x_window(&self) -> (f64, f64) {
        self.profiles
            .iter()
            .map(Profile::x_window)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
                (lo.min(a), hi.max(b))
            })
    }

    /// The bore front of every profile that has one, as `(t, x)` pairs
    /// (s, m), ready for [`crate::front::fit_front_speed`].
    pub fn front_track(&self, threshold: f64) -> Vec<(f64, f64)> {
        self.profiles
            .iter()
            .filter_map(|p| p.front(self.depth, threshold).map(|x| (p.time, x)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> Profile {
        // An overturning contour: x runs 0 -> 2 -> 1 (backwards at the end).
        Profile::new(
            "t".into(),
            0.5,
            vec![0.0, 2.0, 1.0],
            vec![1.0, 3.0, 2.0],
            ProfileSource::Stoker,
        )
    }

    /// The overturning contour 0 -> 2 -> 1 ends behind its furthest point
    /// (2, 3): the polygon stops there and closes to the bed at x = 2.
    #[test]
    fn polygon_closes_to_the_bed_at_the_furthest_downstream_point() {
        let polygon = triangle().polygon();
        assert_eq!(
            polygon,
            vec![[0.0, 1.0], [2.0, 3.0], [2.0, 0.0], [0.0, 0.0]]
        );
    }

    /// A front that overturns (x runs 0, 3, 2, 4: the jet tip at 3 hangs
    /// over the face at 2) and then runs on to the far field keeps every
    /// point in file order and closes at the last, furthest point.
    #[test]
    fn an_overturning_front_keeps_its_points_in_file_order() {
        let p = Profile::new(
            "o".into(),
            0.5,
            vec![0.0, 3.0, 2.0, 4.0],
            vec![2.0, 1.5, 0.5, 0.2],
            ProfileSource::Stoker,
        );
        assert_eq!(
            p.polygon(),
            vec![
                [0.0, 2.0],
                [3.0, 1.5],
                [2.0, 0.5],
                [4.0, 0.2],
                [4.0, 0.0],
                [0.0, 0.0]
            ]
        );
    }

    #[test]
    fn window_spans_all_points_whatever_their_order() {
        let p = triangle();
        assert_eq!(p.x_window(), (0.0, 2.0));
        assert_eq!(p.y_max(), 3.0);
    }

    #[test]
    fn set_window_is_the_union_and_track_skips_flat_profiles() {
        let flat = Profile::new(
            "f".into(),
            0.1,
            vec![-1.0, 0.5],
            vec![0.1, 0.1],
            ProfileSource::Stoker,
        );
        let set = ReferenceSet {
            name: "s".into(),
            description: String::new(),
            depth: 0.1,
            tank_depth: 1.0,
            profiles: vec![flat, triangle()],
        };
        assert_eq!(set.x_window(), (-1.0, 2.0));
        assert_eq!(set.times(), vec![0.1, 0.5]);
        // Flat at the depth: no front. The triangle exceeds 0.1 + 1.95 only
        // near its apex (2, 3) and ends below that level, so its front is x = 2.
        assert_eq!(set.front_track(1.95), vec![(0.5, 2.0)]);
    }

    #[test]
    fn front_that_left_the_window_is_none() {
        // Still 3 m high at the last point: the front is beyond x = 2.
        let p = Profile::new(
            "p".into(),
            0.1,
            vec![0.0, 2.0],
            vec![3.0, 3.0],
            ProfileSource::Stoker,
        );
        assert_eq!(p.front(1.0, 0.5), None);
        assert_eq!(crate::front_position(p.x(), p.y(), 1.0, 0.5), Some(2.0));
    }
}
