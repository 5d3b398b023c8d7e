//! The study as the report sees it: every case's row and files, the axes
//! that vary, the EOS x viscosity pair of each case, and the reference.

use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use serde_json::Value;
use wetbed_reference::{DEFAULT_FRONT_THRESHOLD, ReferenceSet, front_position};

use crate::ReportError;
use wetbed_io::layout;
use wetbed_io::run_json::RunManifest;

use wetbed_postproc::Metrics;

use crate::case_files::{read_metrics, read_run};
use crate::table::{StudyRow, read_study_table};

/// The parameters that make up the paper's "EOS x viscosity pair" (Table 2).
pub const PAIR_PARAMS: [&str; 3] = ["eos", "q1", "q2"];
/// The parameter the paper's Figures 5-8 are split by (Table 3).
pub const RESOLUTION_PARAM: &str = "res";

/// The parameter that says how (q1, q2) are read (Eq. (13) as printed, or
/// LS-DYNA's bulk-viscosity order); the report judges the paper under each.
pub const Q_CONVENTION_PARAM: &str = "q_convention";
/// The reading of a case that does not name one: the solver's default.
pub const DEFAULT_Q_CONVENTION: &str = "eq13";

/// One case: its table row and what its directory holds.
#[derive(Debug, Clone)]
pub struct Case {
    /// The row of the study table.
    pub row: StudyRow,
    /// `STUDY_DIR/cases/<id>/post`.
    pub post_dir: PathBuf,
    /// `post/metrics.json`, when present.
    pub metrics: Option<Metrics>,
    /// `run.json`, when present.
    pub run: Option<RunManifest>,
}

impl Case {
    /// The case's label in the EOS x viscosity pairing, e.g.
    /// `gruneisen q=(0.1, 0)`; the case id when the parameters are absent.
    pub fn pair(&self) -> String {
        let p = &self.row.params;
        match (p.get("eos"), p.get("q1"), p.get("q2")) {
            (Some(eos), Some(q1), Some(q2)) => {
                format!(
                    "{} q=({}, {})",
                    value_text(eos),
                    value_text(q1),
                    value_text(q2)
                )
            }
            _ => self.row.case_id.clone(),
        }
    }

    /// The mean error, when the case finished.
    pub fn mean_error(&self) -> Option<f64> {
        self.row
            .mean_error
            .filter(|e| self.row.is_ok() && e.is_finite())
    }

    /// The error band of the mean error (fractions): the lowest and
    /// highest of the mean errors against the profile as digitised and moved
    /// by the digitising scatter; `None` when the case has no band.
    pub fn error_band(&self) -> Option<(f64, f64)> {
        self.mean_error()?;
        let (low, high) = (self.row.mean_error_low?, self.row.mean_error_high?);
        (low.is_finite() && high.is_finite()).then_some((low, high))
    }

    /// How the case reads (q1, q2): its `q_convention`, the default when
    /// it names none.
    pub fn reading(&self) -> String {
        match self.param(Q_CONVENTION_PARAM) {
            v if v.is_empty() => DEFAULT_Q_CONVENTION.to_owned(),
            v => v,
        }
    }

    /// The value of parameter `name` as text ("" when absent).
    pub fn param(&self, name: &str) -> String {
        self.row
            .params
            .get(name)
            .map(value_text)
            .unwrap_or_default()
    }
}

/// A parameter whose value differs between cases, with its values in order.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Parameter name.
    pub name: String,
    /// Its distinct values (numbers ascending, then text).
    pub values: Vec<Value>,
}

/// Everything the report is drawn from.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study directory.
    pub dir: PathBuf,
    /// Cases sorted by mean error (failed and unscored last, then by id).
    pub cases: Vec<Case>,
    /// Parameters that vary, in name order.
    pub axes: Vec<Axis>,
    /// EOS x viscosity pairs present, in order.
    pub pairs: Vec<String>,
    /// The reference the cases were compared with, if it could be loaded.
    pub reference: Option<ReferenceSet>,
    /// Channel depth of the study, m.
    pub depth: Option<f64>,
    /// Time shift between experiment and simulation, s.
    pub shift: f64,
    /// Things the reader should know (a file that could not be used, ...).
    pub warnings: Vec<String>,
}

/// A parameter value as shown to people: strings bare, numbers as JSON.
pub fn value_text(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A parameter value in few characters, for labels: strings bare, numbers
/// to 4 significant digits without trailing zeros (`24.26`, `1484`, `0.03`).
pub fn short_value(value: &Value) -> String {
    const SIGNIFICANT: i32 = 4;
    match value.as_f64() {
        Some(x) if x != 0.0 && x.is_finite() => {
            let decimals = (SIGNIFICANT - 1 - x.abs().log10().floor() as i32).max(0) as usize;
            let text = format!("{x:.decimals$}");
            match text.contains('.') {
                true => text.trim_end_matches('0').trim_end_matches('.').to_owned(),
                false => text,
            }
        }
        Some(0.0) => "0".to_owned(),
        _ => value_text(value),
    }
}

/// Order of parameter values: numbers by value before any text.
fn compare_values(a: &Value, b: &Value) -> Ordering {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => value_text(a).cmp(&value_text(b)),
    }
}

/// Order of cases in the report: lowest mean error first, cases without one
/// last, ties by id.
fn compare_cases(a: &Case, b: &Case) -> Ordering {
    let key = |c: &Case| c.mean_error().unwrap_or(f64::INFINITY);
    key(a)
        .total_cmp(&key(b))
        .then_with(|| a.row.case_id.cmp(&b.row.case_id))
}

/// The value of a tolerant read; a malformed file becomes a warning.
fn usable<T>(read: Result<Option<T>, ReportError>, warnings: &mut Vec<String>) -> Option<T> {
    read.unwrap_or_else(|e| {
        warnings.push(e.to_string());
        None
    })
}

/// The parameters whose values differ between `cases`.
pub(crate) fn varying_axes(cases: &[Case]) -> Vec<Axis> {
    let names: std::collections::BTreeSet<&String> =
        cases.iter().flat_map(|c| c.row.params.keys()).collect();
    names
        .into_iter()
        .filter_map(|name| {
            let mut values: Vec<Value> = Vec::new();
            for case in cases {
                let v = case.row.params.get(name).cloned().unwrap_or(Value::Null);
                if !values.contains(&v) {
                    values.push(v);
                }
            }
            values.sort_by(compare_values);
            (values.len() > 1).then(|| Axis {
                name: name.clone(),
                values,
            })
        })
        .collect()
}

impl Study {
    /// Reads the study table and every case's run manifest and metrics,
    /// and resolves the reference named in the metrics.
    pub fn load(dir: &Path) -> Result<Self, ReportError> {
        let rows = read_study_table(dir)?;
        let mut warnings = Vec::new();
        let mut cases = Vec::with_capacity(rows.len());
        for row in rows {
            let case_dir = layout::case_dir(dir, &row.case_id);
            let post_dir = layout::post_dir(&case_dir);
            let metrics = read_metrics(&post_dir);
            let metrics = usable(metrics, &mut warnings);
            let run = usable(read_run(&case_dir), &mut warnings);
            cases.push(Case {
                post_dir,
                row,
                metrics,
                run,
            });
        }
        cases.sort_by(compare_cases);
        let axes = varying_axes(&cases);
        let mut pairs: Vec<String> = Vec::new();
        for case in &cases {
            if !pairs.contains(&case.pair()) {
                pairs.push(case.pair());
            }
        }
        pairs.sort();
        let depth = cases
            .iter()
            .find_map(|c| c.run.as_ref().and_then(RunManifest::depth))
            .or_else(|| {
                cases
                    .iter()
                    .find_map(|c| c.row.params.get("depth")?.as_f64())
            });
        let metrics = cases.iter().find_map(|c| c.metrics.as_ref());
        let shift = metrics.map_or(0.0, |m| m.shift);
        let reference = match (metrics.map(|m| m.reference.clone()), depth) {
            (Some(name), Some(depth)) => wetbed_reference::resolve(&name, depth)
                .map_err(|e| warnings.push(format!("reference `{name}`: {e}")))
                .ok(),
            // Imported runs state no depth: an experimental set has its
            // own, and Stoker takes the shipped profiles' (a `depth`
            // parameter column says otherwise).
            (Some(name), None) => wetbed_reference::resolve_spec(&name, None)
                .map_err(|e| warnings.push(format!("reference `{name}`: {e}")))
                .ok(),
            _ => {
                warnings.push(
                    "no case names its reference and depth: figures show no experiment".into(),
                );
                None
            }
        };
        let depth = depth.or(reference.as_ref().map(|r| r.depth));
        Ok(Self {
            dir: dir.to_owned(),
            cases,
            axes,
            pairs,
            reference,
            depth,
            shift,
            warnings,
        })
    }

    /// The axis called `name`, if it varies.
    pub fn axis(&self, name: &str) -> Option<&Axis> {
        self.axes.iter().find(|a| a.name == name)
    }

    /// The distinct values of parameter `name` as text, in axis order (one
    /// value when it does not vary); `[""]` for the empty name (all cases).
    pub fn values_of(&self, name: &str) -> Vec<String> {
        if name.is_empty() {
            return vec![String::new()];
        }
        if let Some(axis) = self.axis(name) {
            return axis.values.iter().map(value_text).collect();
        }
        let first = self.cases.iter().find_map(|c| c.row.params.get(name));
        vec![first.map(value_text).unwrap_or_default()]
    }

    /// How parameter `name` splits the cases: per case (in study order)
    /// the index of its value among the values in order of first
    /// appearance. Two parameters with one partition group the cases alike.
    pub fn partition(&self, name: &str) -> Vec<usize> {
        let mut seen: Vec<String> = Vec::new();
        self.cases
            .iter()
            .map(|c| {
                let v = c.param(name);
                seen.iter().position(|s| *s == v).unwrap_or_else(|| {
                    seen.push(v);
                    seen.len() - 1
                })
            })
            .collect()
    }

    /// The readings of (q1, q2) among the cases, in axis order (one when
    /// the study does not vary them).
    pub fn readings(&self) -> Vec<String> {
        let mut readings: Vec<String> = Vec::new();
        for value in self.values_of(Q_CONVENTION_PARAM) {
            let reading = match value.is_empty() {
                true => DEFAULT_Q_CONVENTION.to_owned(),
                false => value,
            };
            if !readings.contains(&reading) {
                readings.push(reading);
            }
        }
        readings
    }

    /// The case with the lowest mean error.
    pub fn best(&self) -> Option<&Case> {
        self.cases.first().filter(|c| c.mean_error().is_some())
    }

    /// The case called `id`.
    pub fn case(&self, id: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.row.case_id == id)
    }

    /// The experiment's front per reference time, (t_exp s, x m): from the
    /// reference's profiles when it is loaded, else the `front_exp` the
    /// cases' metrics recorded (the first case that has any).
    pub fn experiment_fronts(&self) -> Vec<(f64, f64)> {
        if let Some(reference) = &self.reference {
            return reference
                .profiles
                .iter()
                .filter_map(|p| {
                    front_position(p.x(), p.y(), reference.depth, DEFAULT_FRONT_THRESHOLD)
                        .map(|x| (p.time, x))
                })
                .collect();
        }
        self.cases
            .iter()
            .filter_map(|c| c.metrics.as_ref())
            .map(|m| {
                m.per_time
                    .iter()
                    .filter_map(|t| Some((t.t_exp, t.front_exp?)))
                    .collect::<Vec<_>>()
            })
            .find(|fronts| !fronts.is_empty())
            .unwrap_or_default()
    }

    /// Number of reference times (profiles).
    pub fn times(&self) -> Vec<f64> {
        if let Some(reference) = &self.reference {
            return reference.times();
        }
        self.cases
            .iter()
            .map(|c| c.row.t_exp.clone())
            .max_by_key(Vec::len)
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn short_values_keep_four_significant_digits() {
        // 20 sqrt(9.81 x 0.15) = 24.2610..., the modern preset's c0.
        assert_eq!(short_value(&json!(24.261079942986875)), "24.26");
        assert_eq!(short_value(&json!(1484.0)), "1484");
        assert_eq!(short_value(&json!(12.1)), "12.1");
        assert_eq!(short_value(&json!(0.03)), "0.03");
        assert_eq!(short_value(&json!(0)), "0");
        assert_eq!(short_value(&json!(0.0)), "0");
        assert_eq!(short_value(&json!("dbc")), "dbc");
    }

    #[test]
    fn values_sort_numbers_first_by_value() {
        let mut v = vec![json!("b"), json!(10), json!(2.5), json!("a")];
        v.sort_by(compare_values);
        assert_eq!(v, vec![json!(2.5), json!(10), json!("a"), json!("b")]);
    }
}
