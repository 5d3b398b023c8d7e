//! The real [`CaseEngine`]: `wetbed_solver::run_case` and
//! `wetbed_postproc::post_run`, plus the study's choices of reference and
//! dump times.
//!
//! Dump times: unless a matrix sets `at` itself, every case dumps exactly at
//! the matrix reference's profile times minus the matrix's shift (those up
//! to `t_end`), so the comparison needs no interpolation in time. They come
//! from the matrix, not from `--reference` or `--shift`, so judging a study
//! against another reference re-runs only the post-processing.

use std::path::Path;

use crate::progress::CaseProgress;
use serde::Serialize;
use serde_json::Value;

use wetbed_solver::resume::ResumePlan;

use super::matrix::{Matrix, Params};
use super::runner::CaseEngine;
use crate::checkpoints::CheckpointPolicy;

/// The paper's time shift t_exp - t_sim, s (section 2.4), post's default.
pub use wetbed_postproc::DEFAULT_SHIFT;

/// Dump times are rounded to whole microseconds (so that 0.593 - 0.043 is 0.55).
const MICROSECONDS_PER_S: f64 = 1e6;

/// Half a microsecond, s: two times closer than this are one.
const TIME_TOLERANCE: f64 = 0.5e-6;

/// The post-processing options of a study (stored in every case's record:
/// a change re-runs the post-processing of every case).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PostSettings {
    /// Reference name or file(s), as `wetbed post --reference` takes it.
    pub reference: String,
    /// Time shift t_exp - t_sim, s.
    pub shift: f64,
    /// Grid spacing, m (`None`: post's default).
    pub grid: Option<f64>,
    /// The metric's version ([`wetbed_postproc::METRIC_VERSION`]): when it
    /// changes, every finished case is post-processed again, not re-run.
    pub metric_version: u32,
}

impl PostSettings {
    /// The settings of this wetbed's metric.
    pub fn new(reference: String, shift: f64, grid: Option<f64>) -> Self {
        Self {
            reference,
            shift,
            grid,
            metric_version: wetbed_postproc::METRIC_VERSION,
        }
    }
}

/// Checks that a parameter table is a case the solver accepts.
pub fn check_case(params: &Params) -> Result<(), String> {
    case_config(&Value::Object(params.clone())).map(|_| ())
}

/// A case table deserialised into the solver's case, defaults filled in,
/// and range-checked.
fn case_config(case: &Value) -> Result<wetbed_solver::CaseConfig, String> {
    let config: wetbed_solver::CaseConfig =
        serde_json::from_value(case.clone()).map_err(|e| e.to_string())?;
    config.validate()?;
    Ok(config)
}

/// The reference a matrix is judged against when the user gives none: its
/// own, else the Stoker solution at the SPHERIC profile times the run
/// reaches (the paper's d = 18 mm profiles cannot be shipped).
pub fn default_reference(matrix: &Matrix) -> String {
    if let Some(reference) = &matrix.reference {
        return reference.clone();
    }
    let shift = matrix.shift.unwrap_or(DEFAULT_SHIFT);
    let reached = reachable_times(matrix, &spheric_times());
    let times: Vec<String> = spheric_times()
        .into_iter()
        .filter(|t| {
            reached
                .iter()
                .any(|r| (t - shift - r).abs() < 2.0 * TIME_TOLERANCE)
        })
        .map(|t| format!("{t}"))
        .collect();
    format!("{}:{}", wetbed_reference::STOKER, times.join(","))
}

/// The SPHERIC Test 5 profile times, s.
fn spheric_times() -> Vec<f64> {
    wetbed_reference::spheric_d38().times()
}

/// The simulation times `t_exp - shift` of `times` that lie in (0, t_end],
/// rounded to whole microseconds.
fn reachable_times(matrix: &Matrix, times: &[f64]) -> Vec<f64> {
    let shift = matrix.shift.unwrap_or(DEFAULT_SHIFT);
    let t_end = fixed_config(matrix).map_or(f64::INFINITY, |c| c.t_end);
    times
        .iter()
        .map(|t| ((t - shift) * MICROSECONDS_PER_S).round() / MICROSECONDS_PER_S)
        .filter(|&t| t > 0.0 && t <= t_end + TIME_TOLERANCE)
        .collect()
}

/// The case of the fixed parameters alone (defaults for the rest).
fn fixed_config(matrix: &Matrix) -> Option<wetbed_solver::CaseConfig> {
    case_config(&Value::Object(matrix.fixed.clone())).ok()
}

/// Adds `at` (the reference's times minus the matrix's shift) to the fixed
/// parameters unless the matrix sets `at` somewhere.
pub fn add_reference_dumps(matrix: &mut Matrix) -> Result<(), String> {
    let sets_at =
        matrix.fixed.contains_key("at") || matrix.axes.iter().any(|a| a.keys().contains(&"at"));
    if sets_at {
        return Ok(());
    }
    let times = match &matrix.reference {
        Some(reference) => wetbed_reference::resolve_spec(reference, None)
            .map_err(|e| format!("matrix `{}`: reference: {e}", matrix.name))?
            .times(),
        None => spheric_times(),
    };
    let at = reachable_times(matrix, &times);
    matrix.fixed.insert("at".to_string(), Value::from(at));
    Ok(())
}

/// The solver and the post-processor with a study's post options and
/// checkpoint policy.
pub struct WetbedEngine {
    post: PostSettings,
    checkpoints: CheckpointPolicy,
}

impl WetbedEngine {
    /// An engine for `post`; fails when the reference cannot be resolved
    /// for the depths of the matrix.
    pub fn new(
        post: PostSettings,
        checkpoints: CheckpointPolicy,
        matrix: &Matrix,
    ) -> Result<Self, String> {
        for depth in depths(matrix) {
            wetbed_reference::resolve(&post.reference, depth)
                .map_err(|e| format!("--reference {}: {e}", post.reference))?;
        }
        Ok(WetbedEngine { post, checkpoints })
    }
}

/// The channel depths a matrix's cases have.
fn depths(matrix: &Matrix) -> Vec<f64> {
    let mut depths: Vec<f64> = matrix
        .axes
        .iter()
        .flat_map(|a| a.values.iter())
        .filter_map(|v| v.get("depth").and_then(Value::as_f64))
        .collect();
    if depths.is_empty() {
        depths.extend(fixed_config(matrix).map(|c| c.depth));
    }
    depths.sort_by(f64::total_cmp);
    depths.dedup();
    depths
}

impl CaseEngine for WetbedEngine {
    fn canonical_case(&self, case: &Value) -> Result<Value, String> {
        // The checkpoint interval is not part of a case's identity: turning
        // checkpoints on or changing their interval never re-runs a case.
        let config = case_config(case)?.identity();
        // Through text, as run.json stores it, so both sides compare alike.
        let text = serde_json::to_string(&config).map_err(|e| e.to_string())?;
        serde_json::from_str(&text).map_err(|e| e.to_string())
    }

    fn post_key(&self) -> Value {
        serde_json::to_value(&self.post).unwrap_or(Value::Null)
    }

    fn run(&self, params: &Params, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String> {
        let mut config = case_config(&Value::Object(params.clone()))?;
        config.checkpoint_every = self.checkpoints.interval(&config);
        let mut sink = BarSink(bar);
        let result = if self.resumable(params, dir) {
            wetbed_solver::run::resume_run(dir, &mut sink)
        } else {
            wetbed_solver::run_case(&config, dir, &mut sink)
        };
        result.map(|_| ()).map_err(|e| e.to_string())
    }

    /// A readable checkpoint of this very case (same parameters, whatever
    /// the checkpoint interval): the run goes on from it, bit for bit as if
    /// never stopped.
    fn resumable(&self, params: &Params, dir: &Path) -> bool {
        let Ok(config) = case_config(&Value::Object(params.clone())) else {
            return false;
        };
        ResumePlan::of(dir).is_ok_and(|plan| plan.continues(&config))
    }

    fn post(&self, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String> {
        bar.fraction(0, 1);
        let defaults = wetbed_postproc::PostOptions::default();
        let options = wetbed_postproc::PostOptions {
            reference: self.post.reference.clone(),
            shift: wetbed_postproc::Shift::Fixed(self.post.shift),
            grid: self.post.grid.unwrap_or(defaults.grid),
            ..defaults
        };
        let progress = |done: usize, total: usize| {
            bar.fraction(done as u64, total.max(1) as u64);
            bar.message(&format!("post {done}/{total}"));
        };
        wetbed_postproc::post_run(dir, &options, &progress)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}

/// Shows a run's progress on its bar: simulated time out of t_end.
struct BarSink<'a>(&'a dyn CaseProgress);

impl wetbed_solver::ProgressSink for BarSink<'_> {
    fn update(&mut self, p: &wetbed_solver::Progress) {
        const PER_MILLE: f64 = 1000.0;
        self.0
            .fraction((p.time / p.t_end * PER_MILLE) as u64, PER_MILLE as u64);
        self.0.message(&format!(
            "run t = {:.3}/{} s, {:.0} steps/s",
            p.time, p.t_end, p.steps_per_s
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::built_in;

    #[test]
    fn quick_dumps_at_every_spheric_time_minus_the_shift() {
        let mut m = built_in("quick").unwrap();
        add_reference_dumps(&mut m).unwrap();
        // 0.156 - 0.043 = 0.113, ..., 0.593 - 0.043 = 0.550 = t_end (kept).
        let at: Vec<f64> = serde_json::from_value(m.fixed["at"].clone()).unwrap();
        assert_eq!(at, [0.113, 0.176, 0.238, 0.3, 0.363, 0.425, 0.488, 0.55]);
    }

    #[test]
    fn paper_is_judged_against_stoker_at_the_times_it_reaches() {
        let mut m = built_in("paper").unwrap();
        add_reference_dumps(&mut m).unwrap();
        // t_end 0.488 s: the last profile it reaches is 0.531 s (0.531 - 0.043 = 0.488).
        let at: Vec<f64> = serde_json::from_value(m.fixed["at"].clone()).unwrap();
        assert_eq!(at.len(), 7);
        assert_eq!(at[6], 0.488);
        assert_eq!(
            default_reference(&m),
            "stoker:0.156,0.219,0.281,0.343,0.406,0.468,0.531"
        );
    }

    #[test]
    fn the_canonical_case_fills_the_solver_defaults() {
        let engine = WetbedEngine {
            post: PostSettings::new("stoker".into(), 0.043, None),
            checkpoints: CheckpointPolicy::default(),
        };
        let canonical = engine
            .canonical_case(&serde_json::json!({"res": 5}))
            .unwrap();
        assert_eq!(canonical["res"], 5);
        assert_eq!(canonical["eos"], "gruneisen");
        assert!(
            engine
                .canonical_case(&serde_json::json!({"bogus": 1}))
                .is_err()
        );
        assert!(check_case(&Params::from_iter([("res".into(), Value::from(0))])).is_err());
    }

    /// `q_convention` and `tank_fill` are case keys a matrix can vary
    /// (their values are checked like any other key's).
    #[test]
    fn a_matrix_can_vary_the_q_convention_and_the_tank_fill() {
        let text = r#"
name = "reading"
[fixed]
depth = 0.038
[[axis]]
name = "q_convention"
values = ["eq13", "ls-dyna"]
[[axis]]
name = "tank_fill"
prefix = "fill"
values = [0.15, 0.168]
"#;
        let path = std::path::Path::new("reading.toml");
        let m = crate::matrix::from_toml_str(text, path, check_case).unwrap();
        let ids: Vec<String> = m
            .cases(check_case)
            .unwrap()
            .into_iter()
            .map(|c| c.id)
            .collect();
        assert_eq!(
            ids,
            [
                "eq13_fill0.15",
                "eq13_fill0.168",
                "ls-dyna_fill0.15",
                "ls-dyna_fill0.168"
            ]
        );
        let bad = text.replace("\"ls-dyna\"", "\"lsdyna\"");
        assert!(crate::matrix::from_toml_str(&bad, path, check_case).is_err());
    }
}
