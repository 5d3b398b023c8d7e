//! The pressure probe: the fluid pressure at a fixed point, sampled at a
//! fixed interval, written as the run's probe series
//! ([`wetbed_io::probe_csv`]). Its noise is post-processing's
//! (`wetbed_postproc::noise`).

use std::path::Path;

use wetbed_io::probe_csv::ProbeSeries;

use crate::error::SolverError;
use crate::simulation::Simulation;

/// Height of the dam break's default probe above the bed, in d0: 1.5 d0,
/// above the first fluid row (d0/2) so that the interpolation is not
/// truncated by the bed, and below the second row's top.
pub const DEFAULT_PROBE_HEIGHT_OVER_D0: f64 = 1.5;

/// x of the dam break's default probe, m (0.12 m downstream of the gate,
/// where the bore passes over the wet bed).
pub const DEFAULT_PROBE_X: f64 = 0.5;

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
        let series = ProbeSeries::read(path).map_err(|e| SolverError::Case {
            path: path.display().to_string(),
            message: e.message(),
        })?;
        let series = series.until(until);
        self.times = series.times;
        self.pressures = series.pressures;
        Ok(())
    }

    /// Writes the samples to `path` atomically ([`ProbeSeries`]' format).
    pub fn write_csv(&self, path: &Path) -> Result<(), SolverError> {
        let series = ProbeSeries {
            times: self.times.clone(),
            pressures: self.pressures.clone(),
        };
        series.write(path).map_err(|e| SolverError::output(path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let path = wetbed_io::layout::probe_csv(dir.path());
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
        let path = wetbed_io::layout::probe_csv(dir.path());
        probe.write_csv(&path).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "time_s,pressure_pa\n0,372.5\n0.0001,NaN\n"
        );
    }
}
