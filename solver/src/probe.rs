//! The pressure probe (issue 6): the fluid pressure at a fixed point,
//! sampled at a fixed interval, written as `RUN_DIR/probe.csv`
//! (`time_s,pressure_pa`), and the noise measure of such a signal.
//!
//! The paper reports pressure oscillations of about 1e6 Pa with the
//! physical c0; [`high_pass_noise`] puts a number on them so that c0,
//! delta-SPH and the Shepard filter can be compared.

use std::io::Write;
use std::path::Path;

use crate::error::SolverError;
use crate::output::write_atomically;
use crate::simulation::Simulation;

/// The probe file's name in the run directory.
pub const PROBE_FILE: &str = "probe.csv";

/// Height of the dam break's default probe above the bed, in d0: 1.5 d0,
/// above the first fluid row (d0/2) so that the interpolation is not
/// truncated by the bed, and below the second row's top.
pub const DEFAULT_PROBE_HEIGHT_OVER_D0: f64 = 1.5;

/// x of the dam break's default probe, m (0.12 m downstream of the gate,
/// where the bore passes over the wet bed).
pub const DEFAULT_PROBE_X: f64 = 0.5;

/// Default window of the centred moving average of [`high_pass_noise`], s.
pub const DEFAULT_NOISE_WINDOW_S: f64 = 0.01;

/// The probe position of a case, m: its `probe`, else the dam break's
/// default (x = 0.5 m, 1.5 d0 above the bed).
pub fn probe_point(case: &crate::config::CaseConfig) -> [f64; 2] {
    case.probe
        .unwrap_or([DEFAULT_PROBE_X, DEFAULT_PROBE_HEIGHT_OVER_D0 * case.d0()])
}

/// A pressure probe: where, how often, and the samples so far.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Position [x, y], m.
    pub point: [f64; 2],
    /// Sampling interval, s.
    pub every: f64,
    /// Sample times, s (the simulation times of the samples).
    pub times: Vec<f64>,
    /// Pressures, Pa (NaN where no fluid reached the point).
    pub pressures: Vec<f64>,
}

impl Probe {
    /// A probe at `point` sampling every `every` seconds, with no samples.
    pub fn new(point: [f64; 2], every: f64) -> Probe {
        Probe {
            point,
            every,
            times: Vec::new(),
            pressures: Vec::new(),
        }
    }

    /// The next sample time: k * every for the first k past the last
    /// sample (0 before any), s.
    pub fn next_time(&self) -> f64 {
        match self.times.last() {
            None => 0.0,
            Some(&t) => ((t / self.every + 1e-9).floor() + 1.0) * self.every,
        }
    }

    /// Samples the simulation when its time has reached the next sample
    /// time: the first step at or after each k * every is sampled, at its
    /// own time (so samples are up to one step late, never early).
    pub fn sample_if_due(&mut self, sim: &Simulation) {
        if sim.time() >= self.next_time() - 1e-12 {
            self.times.push(sim.time());
            self.pressures.push(sim.probe_pressure(self.point));
        }
    }

    /// Takes the samples of a probe file written by [`Probe::write_csv`]
    /// with times up to `until` (s), replacing the current ones. A line that
    /// is not two numbers is a [`SolverError::Case`] naming the file and line.
    pub fn read_samples_until(&mut self, path: &Path, until: f64) -> Result<(), SolverError> {
        let bad = |message: String| SolverError::Case {
            path: path.display().to_string(),
            message,
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
        self.times.clear();
        self.pressures.clear();
        for (k, line) in text.lines().enumerate().skip(1) {
            let fields: Vec<&str> = line.split(',').collect();
            let parsed = match fields[..] {
                [t, p] => t
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .zip(p.trim().parse::<f64>().ok()),
                _ => None,
            };
            let (t, p) = parsed.ok_or_else(|| {
                bad(format!(
                    "line {}: expected `time_s,pressure_pa` (two numbers), got {line:?}",
                    k + 1
                ))
            })?;
            if t <= until {
                self.times.push(t);
                self.pressures.push(p);
            }
        }
        Ok(())
    }

    /// Writes the samples to `path` atomically: header `time_s,pressure_pa`,
    /// one row per sample, times and pressures with full precision, `NaN`
    /// where no fluid reached the probe.
    pub fn write_csv(&self, path: &Path) -> Result<(), SolverError> {
        write_atomically(path, |out| {
            let mut text = String::from("time_s,pressure_pa\n");
            for (t, p) in self.times.iter().zip(&self.pressures) {
                text.push_str(&format!("{t},{p}\n"));
            }
            out.write_all(text.as_bytes()).map_err(|e| e.to_string())
        })
    }
}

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
    #[test]
    fn next_sample_times() {
        let mut probe = Probe::new([0.5, 0.01], 1e-4);
        assert_eq!(probe.next_time(), 0.0);
        probe.times.push(0.0);
        assert!((probe.next_time() - 1e-4).abs() < 1e-18);
        probe.times.push(2.3e-4);
        assert!((probe.next_time() - 3e-4).abs() < 1e-18);
        probe.times.push(3e-4);
        assert!((probe.next_time() - 4e-4).abs() < 1e-15);
    }

    /// d = 0.038, res 4: d0 = 9.5 mm, default probe at (0.5, 0.01425).
    #[test]
    fn default_point_is_above_the_bed() {
        let case = crate::config::CaseConfig {
            depth: 0.038,
            ..Default::default()
        };
        let p = probe_point(&case);
        assert_eq!(p[0], 0.5);
        assert!((p[1] - 0.01425).abs() < 1e-15);
    }

    /// What is written reads back (NaN included), cut at the given time;
    /// a malformed line names its line number.
    #[test]
    fn samples_read_back_until_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(PROBE_FILE);
        let mut probe = Probe::new([0.5, 0.01], 1e-4);
        probe.times = vec![0.0, 1e-4, 2.000_000_1e-4];
        probe.pressures = vec![1.5, f64::NAN, 0.1 + 0.2];
        probe.write_csv(&path).unwrap();
        let mut back = Probe::new([0.5, 0.01], 1e-4);
        back.read_samples_until(&path, 1.5e-4).unwrap();
        assert_eq!(back.times, vec![0.0, 1e-4]);
        assert!(back.pressures[0] == 1.5 && back.pressures[1].is_nan());
        back.read_samples_until(&path, 1.0).unwrap();
        assert_eq!(back.pressures[2], 0.1 + 0.2);
        std::fs::write(&path, "time_s,pressure_pa\n0,1\n0.1;2\n").unwrap();
        let err = back.read_samples_until(&path, 1.0).unwrap_err().to_string();
        assert!(err.contains("line 3") && err.contains("probe.csv"), "{err}");
    }

    #[test]
    fn csv_is_written_with_its_header() {
        let dir = tempfile::tempdir().unwrap();
        let mut probe = Probe::new([0.5, 0.01], 1e-4);
        probe.times = vec![0.0, 1e-4];
        probe.pressures = vec![372.5, f64::NAN];
        let path = dir.path().join(PROBE_FILE);
        probe.write_csv(&path).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "time_s,pressure_pa\n0,372.5\n0.0001,NaN\n"
        );
    }
}
