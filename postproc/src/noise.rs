//! The pressure noise of a run: the standard deviation of the high-pass
//! part of its probe series, written into the metrics so the study table
//! and the report read one number and never recompute it.
//!
//! The paper reports pressure oscillations of about 1e6 Pa with the
//! physical c0; [`high_pass_noise`] puts a number on them so that c0,
//! delta-SPH and the Shepard filter can be compared.

use std::path::Path;

use wetbed_io::Found as _;
use wetbed_io::probe_csv::ProbeSeries;

use crate::PostError;

/// Default window of the centred moving average of [`high_pass_noise`], s.
pub const DEFAULT_NOISE_WINDOW_S: f64 = 0.01;

/// The noise of a sampled signal: the standard deviation of its high-pass
/// part, the signal minus its centred moving average over `window` seconds
/// (samples with |t_j - t_k| <= window/2). Samples closer than window/2 to
/// either end of the record (whose average would be one-sided) and NaN
/// samples (kept out of the averages too) are left out. Units of `values`
/// (Pa for a probe). NaN when no sample qualifies. O(n): a sliding window.
pub fn high_pass_noise(times: &[f64], values: &[f64], window: f64) -> f64 {
    let n = times.len().min(values.len());
    if n == 0 {
        return f64::NAN;
    }
    let half = 0.5 * window * (1.0 + 1e-9);
    let (t_first, t_last) = (times[0], times[n - 1]);
    let (mut lo, mut hi) = (0, 0);
    let (mut sum, mut count) = (0.0, 0usize);
    let mut high_pass = Vec::new();
    for k in 0..n {
        while hi < n && times[hi] <= times[k] + half {
            if values[hi].is_finite() {
                sum += values[hi];
                count += 1;
            }
            hi += 1;
        }
        while times[lo] < times[k] - half {
            if values[lo].is_finite() {
                sum -= values[lo];
                count -= 1;
            }
            lo += 1;
        }
        let inside = times[k] - t_first >= half / (1.0 + 1e-9) - 1e-12
            && t_last - times[k] >= half / (1.0 + 1e-9) - 1e-12;
        if inside && values[k].is_finite() && count > 0 {
            high_pass.push(values[k] - sum / count as f64);
        }
    }
    standard_deviation(&high_pass)
}

/// Population standard deviation, NaN for an empty slice.
fn standard_deviation(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// The noise of the probe series of the run folder `run_dir`, Pa, over the
/// default window; `None` without a probe file or when no sample qualifies
/// (no fluid reached the probe). A file that is there but does not read is
/// an error naming it and the line.
pub fn probe_noise(run_dir: &Path) -> Result<Option<f64>, PostError> {
    let Some(series) = ProbeSeries::read(&wetbed_io::layout::probe_csv(run_dir)).found()? else {
        return Ok(None);
    };
    let noise = high_pass_noise(&series.times, &series.pressures, DEFAULT_NOISE_WINDOW_S);
    Ok(noise.is_finite().then_some(noise))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples every 1e-4 s over 0.5 s.
    fn times() -> Vec<f64> {
        (0..=5000).map(|k| k as f64 * 1e-4).collect()
    }

    /// A linear signal is its own centred average: noise 0 (round-off).
    #[test]
    fn a_linear_signal_has_no_noise() {
        let t = times();
        let v: Vec<f64> = t.iter().map(|t| 1000.0 + 2.0e4 * t).collect();
        assert!(high_pass_noise(&t, &v, 0.01) < 1e-8);
    }

    /// Alternating +-A on every sample: a window of 0.01 s holds 101
    /// samples, 51 of the centre's sign and 50 of the other, so the average
    /// is +-A/101 and the high-pass part +-A (100/101): standard deviation
    /// 100 A / 101 = 99.0099 for A = 100 (times sqrt(1 - 1/n^2) for the odd
    /// number n = 4901 of samples away from the ends: 2e-6 less). Added to a
    /// slow sine of amplitude 1000 Pa and period 0.5 s, whose moving average
    /// differs from it by about 1000 (omega w)^2 / 24 = 0.66 Pa, it gives
    /// sqrt(99.0099^2 + 0.66^2 / 2) = 99.0121, tested to 0.01 Pa.
    #[test]
    fn alternating_noise_by_hand() {
        let t = times();
        let v: Vec<f64> = (0..t.len())
            .map(|k| if k % 2 == 0 { 100.0 } else { -100.0 })
            .collect();
        let noise = high_pass_noise(&t, &v, 0.01);
        assert!((noise - 10_000.0 / 101.0).abs() < 1e-5, "{noise}");
        let omega = 2.0 * std::f64::consts::PI / 0.5;
        let with_sine: Vec<f64> = t
            .iter()
            .zip(&v)
            .map(|(t, v)| v + 1000.0 * (omega * t).sin())
            .collect();
        let noise = high_pass_noise(&t, &with_sine, 0.01);
        assert!((noise - 99.0121).abs() < 0.01, "{noise}");
    }

    /// NaN samples are skipped (a constant with a gap has no noise); an
    /// empty record gives NaN.
    #[test]
    fn nan_samples_are_skipped() {
        let t = times();
        let mut v = vec![5.0; t.len()];
        v[2000] = f64::NAN;
        assert!(high_pass_noise(&t, &v, 0.01) < 1e-8);
        assert!(high_pass_noise(&[], &[], 0.01).is_nan());
    }

    /// Sample times: 0, then the first step at or after each k * every.
    /// A square wave of +-100 Pa on 1000 Pa, flipping every sample (1 ms).
    /// The 10 ms centred window holds 11 samples: for a 1100 Pa sample, 5
    /// of 1100 and 6 of 900, mean (5500 + 5400)/11 = 990.91 Pa, high-pass
    /// +109.09 Pa; the 900 Pa samples mirror it. Standard deviation
    /// 1200/11 = 109.09 Pa.
    #[test]
    fn a_square_wave_has_its_amplitude_as_noise() {
        let tmp = tempfile::tempdir().unwrap();
        let mut text = String::from("time_s,pressure_pa\n");
        for k in 0..200 {
            let p = if k % 2 == 0 { 1100.0 } else { 900.0 };
            text.push_str(&format!("{},{p}\n", k as f64 * 1e-3));
        }
        std::fs::write(wetbed_io::layout::probe_csv(tmp.path()), text).unwrap();
        let noise = probe_noise(tmp.path()).unwrap().unwrap();
        assert!((noise - 1200.0 / 11.0).abs() < 1e-9, "{noise}");
    }

    #[test]
    fn no_probe_file_or_no_fluid_is_no_noise() {
        let tmp = tempfile::tempdir().unwrap();
        assert_eq!(probe_noise(tmp.path()).unwrap(), None);
        let path = wetbed_io::layout::probe_csv(tmp.path());
        std::fs::write(&path, "time_s,pressure_pa\n0,NaN\n").unwrap();
        assert_eq!(probe_noise(tmp.path()).unwrap(), None);
    }

    #[test]
    fn a_malformed_probe_file_is_an_error_naming_file_and_line() {
        let tmp = tempfile::tempdir().unwrap();
        let path = wetbed_io::layout::probe_csv(tmp.path());
        std::fs::write(&path, "time_s,pressure_pa\n0,1\n0.1;2\n").unwrap();
        let err = probe_noise(tmp.path()).unwrap_err().to_string();
        assert_eq!(
            err,
            format!(
                "{}: line 3: expected `time_s,pressure_pa` (two numbers), got \"0.1;2\"",
                path.display()
            )
        );
    }
}
