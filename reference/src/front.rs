//! Bore-front tracking on a surface polyline, and the front speed by least
//! squares. The same functions serve the experiment, the simulation's
//! surface and the Stoker profiles, so their fronts are comparable.

use serde::Serialize;

/// Default front threshold, m: the front is where the surface stands 1 cm
/// above the undisturbed depth. The digitised far field scatters by about
/// +-0.7 cm (far-field levels read 3.5 to 4.6 cm against 3.8 cm), so a
/// smaller threshold would pick up scatter as "front".
pub const DEFAULT_FRONT_THRESHOLD: f64 = 0.01;

/// The bore front of a surface polyline: the most downstream x where the
/// polyline exceeds `depth + threshold` (all in m).
///
/// The polyline is walked in its own point order (never sorted), so an
/// overturning front, whose contour runs backwards, is handled: every
/// segment contributes the largest x of its part above the level, which is
/// an endpoint or the crossing found by linear interpolation on the
/// segment. Returns `None` when no point is above the level.
pub fn front_position(xs: &[f64], ys: &[f64], depth: f64, threshold: f64) -> Option<f64> {
    let level = depth + threshold;
    let points: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
    let lone_points = points.iter().filter(|p| p.1 > level).map(|p| p.0);
    let segment_crossings = points
        .windows(2)
        .filter_map(|pair| downstream_end_above(pair[0], pair[1], level));
    lone_points.chain(segment_crossings).reduce(f64::max)
}

/// The largest x of the part of segment a-b that lies above `level`, if any.
fn downstream_end_above(a: (f64, f64), b: (f64, f64), level: f64) -> Option<f64> {
    match (a.1 > level, b.1 > level) {
        (false, false) => None,
        (true, true) => Some(a.0.max(b.0)),
        (above_a, _) => {
            let (high, low) = if above_a { (a, b) } else { (b, a) };
            // high.1 > level >= low.1, so the denominator is positive.
            let fraction = (high.1 - level) / (high.1 - low.1);
            let crossing = high.0 + fraction * (low.0 - high.0);
            Some(high.0.max(crossing))
        }
    }
}

/// A straight-line fit x = intercept + speed t of front positions, with the
/// standard errors of ordinary least squares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrontFit {
    /// Front speed, m/s.
    pub speed: f64,
    /// Standard error of the speed, m/s.
    pub speed_se: f64,
    /// Front position at t = 0 of the data's clock, m (for the experiment
    /// the clock origin is not documented, so this is not the gate opening).
    pub intercept: f64,
    /// Standard error of the intercept, m.
    pub intercept_se: f64,
    /// Standard deviation of the residuals, m (n - 2 degrees of freedom).
    pub residual_sd: f64,
    /// Number of points fitted.
    pub n: usize,
}

/// Least-squares front speed of `(t, x)` pairs (s, m).
///
/// speed = S_tx / S_tt, intercept = mean(x) - speed mean(t), with
/// s^2 = sum(residual^2) / (n - 2), se(speed) = s / sqrt(S_tt) and
/// se(intercept) = s sqrt(1/n + mean(t)^2 / S_tt). Needs at least three
/// points at two or more distinct times (else the error is undefined):
/// returns `None` otherwise.
pub fn fit_front_speed(track: &[(f64, f64)]) -> Option<FrontFit> {
    let n = track.len();
    if n < 3 {
        return None;
    }
    let count = n as f64;
    let t_mean = track.iter().map(|p| p.0).sum::<f64>() / count;
    let x_mean = track.iter().map(|p| p.1).sum::<f64>() / count;
    let s_tt: f64 = track.iter().map(|p| (p.0 - t_mean).powi(2)).sum();
    if s_tt <= 0.0 {
        return None;
    }
    let s_tx: f64 = track.iter().map(|p| (p.0 - t_mean) * (p.1 - x_mean)).sum();
    let speed = s_tx / s_tt;
    let intercept = x_mean - speed * t_mean;
    let squared_residuals: f64 = track
        .iter()
        .map(|p| (p.1 - intercept - speed * p.0).powi(2))
        .sum();
    let residual_sd = (squared_residuals / (count - 2.0)).sqrt();
    Some(FrontFit {
        speed,
        speed_se: residual_sd / s_tt.sqrt(),
        intercept,
        intercept_se: residual_sd * (1.0 / count + t_mean * t_mean / s_tt).sqrt(),
        residual_sd,
        n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_is_interpolated_on_the_segment() {
        // Surface falls from 2 at x = 1 to 0 at x = 3: it is at 0.5 + 0.5 = 1
        // halfway, x = 2.
        let front = front_position(&[0.0, 1.0, 3.0], &[2.0, 2.0, 0.0], 0.5, 0.5);
        assert_eq!(front, Some(2.0));
    }

    #[test]
    fn overturning_front_takes_the_most_downstream_point_in_file_order() {
        // The contour goes out to x = 5 high up, comes back to x = 3 and only
        // then drops to the bed level and runs on to x = 9 at the depth.
        let xs = [0.0, 5.0, 3.0, 4.0, 9.0];
        let ys = [3.0, 2.5, 0.9, 0.5, 0.5];
        // Level 1: segment (5, 2.5)-(3, 0.9) crosses at x = 5 - 2 * 1.5/1.6,
        // but x = 5 itself is above, so the front is 5.
        assert_eq!(front_position(&xs, &ys, 0.5, 0.5), Some(5.0));
    }

    #[test]
    fn rising_segment_uses_its_crossing_when_it_is_downstream() {
        // From (4, 0) up to (2, 2): the part above 1 is x in [2, 3]; the
        // largest x is the crossing x = 3.
        assert_eq!(
            front_position(&[4.0, 2.0], &[0.0, 2.0], 1.0, 0.0),
            Some(3.0)
        );
    }

    #[test]
    fn no_front_when_nothing_exceeds_and_lone_point_counts() {
        assert_eq!(front_position(&[0.0, 1.0], &[1.0, 1.0], 1.0, 0.0), None);
        assert_eq!(front_position(&[7.0], &[2.0], 1.0, 0.0), Some(7.0));
        assert_eq!(front_position(&[], &[], 1.0, 0.0), None);
    }

    #[test]
    fn fit_matches_hand_computed_least_squares() {
        // (0,1), (1,3), (2,4): mean t 1, mean x 8/3, S_tt 2, S_tx 3, so speed
        // 3/2 and intercept 7/6; residuals -1/6, 1/3, -1/6 sum to 1/6 in
        // squares, s^2 = 1/6, se(speed) = sqrt(1/12), se(intercept) =
        // sqrt(1/6 (1/3 + 1/2)) = sqrt(5)/6.
        let fit = fit_front_speed(&[(0.0, 1.0), (1.0, 3.0), (2.0, 4.0)]).unwrap();
        assert!((fit.speed - 1.5).abs() < 1e-15);
        assert!((fit.intercept - 7.0 / 6.0).abs() < 1e-15);
        assert!((fit.speed_se - (1.0f64 / 12.0).sqrt()).abs() < 1e-15);
        assert!((fit.intercept_se - 5f64.sqrt() / 6.0).abs() < 1e-15);
        assert!((fit.residual_sd - (1.0f64 / 6.0).sqrt()).abs() < 1e-15);
        assert_eq!(fit.n, 3);
    }

    #[test]
    fn exact_line_has_zero_error_and_degenerate_tracks_have_no_fit() {
        let fit = fit_front_speed(&[(1.0, 2.0), (2.0, 3.5), (4.0, 6.5)]).unwrap();
        assert!((fit.speed - 1.5).abs() < 1e-14 && fit.speed_se < 1e-14);
        assert_eq!(fit_front_speed(&[(0.0, 1.0), (1.0, 2.0)]), None);
        assert_eq!(fit_front_speed(&[(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]), None);
    }
}
