//! When a study case writes checkpoints: by default every case whose
//! estimated time exceeds a couple of minutes, often enough that a kill
//! loses little. The interval is kept out of the case's identity (see
//! `CaseConfig::identity`), so this policy can change without re-running
//! a finished case.

use wetbed_solver::CaseConfig;

use wetbed_solver::cost::estimate;

/// Cases estimated to take longer than this get checkpoints by default, s.
pub const DEFAULT_CHECKPOINT_AFTER_S: f64 = 120.0;

/// The wall time between two checkpoints aimed at, as a share of the case's
/// estimated time: about twenty checkpoints a case.
const CHECKPOINTS_PER_CASE: f64 = 20.0;

/// Never more often than this, s of estimated wall time: a checkpoint is a
/// full copy of the particles, synced to the disk.
const SHORTEST_WALL_INTERVAL_S: f64 = 2.0;

/// Never less often than this, s of estimated wall time.
const LONGEST_WALL_INTERVAL_S: f64 = 120.0;

/// Which study cases write checkpoints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckpointPolicy {
    /// Cases estimated to take longer than this (s) get checkpoints;
    /// infinite: none do (unless the case itself sets an interval).
    pub after_s: f64,
}

impl Default for CheckpointPolicy {
    fn default() -> Self {
        Self {
            after_s: DEFAULT_CHECKPOINT_AFTER_S,
        }
    }
}

impl CheckpointPolicy {
    /// No checkpoints but those a case asks for.
    pub fn off() -> Self {
        Self {
            after_s: f64::INFINITY,
        }
    }

    /// The checkpoint interval of `case`, simulated s (0: none): the case's
    /// own when it sets one; else, for a case estimated to take longer than
    /// [`CheckpointPolicy::after_s`], about one twentieth of its estimated
    /// time, kept between 2 s and 2 min of wall time.
    pub fn interval(&self, case: &CaseConfig) -> f64 {
        if case.checkpoint_every > 0.0 {
            return case.checkpoint_every;
        }
        let Ok(cost) = estimate(case) else {
            return 0.0;
        };
        if cost.cpu_s.is_nan() || cost.cpu_s <= self.after_s {
            return 0.0;
        }
        let wall_interval = (cost.cpu_s / CHECKPOINTS_PER_CASE)
            .clamp(SHORTEST_WALL_INTERVAL_S, LONGEST_WALL_INTERVAL_S);
        case.t_end * wall_interval / cost.cpu_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d38_res4(t_end: f64) -> CaseConfig {
        CaseConfig {
            depth: 0.038,
            t_end,
            ..CaseConfig::default()
        }
    }

    #[test]
    fn short_cases_write_no_checkpoints() {
        let policy = CheckpointPolicy::default();
        assert_eq!(policy.interval(&d38_res4(0.001)), 0.0);
        assert_eq!(CheckpointPolicy::off().interval(&d38_res4(10.0)), 0.0);
    }

    /// A case over the threshold gets about twenty checkpoints, each at
    /// least 2 s of estimated wall time apart.
    #[test]
    fn long_cases_write_about_twenty() {
        let policy = CheckpointPolicy { after_s: 0.0 };
        let case = d38_res4(0.5);
        let cpu_s = estimate(&case).unwrap().cpu_s;
        let every = policy.interval(&case);
        let checkpoints = case.t_end / every;
        let expected = (cpu_s / CHECKPOINTS_PER_CASE).clamp(2.0, 120.0);
        assert!(
            (cpu_s / checkpoints - expected).abs() < 1e-9 * cpu_s,
            "{checkpoints}"
        );
    }

    #[test]
    fn a_case_keeps_its_own_interval() {
        let case = CaseConfig {
            checkpoint_every: 0.05,
            ..d38_res4(0.5)
        };
        assert_eq!(CheckpointPolicy::default().interval(&case), 0.05);
    }
}
