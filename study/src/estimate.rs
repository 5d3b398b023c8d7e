//! The `--dry-run` cost table of a study: each case's particles, steps and
//! CPU time by the solver's own cost model ([`wetbed_solver::cost`]).

use std::fmt::Write as _;

use serde_json::Value;
use wetbed_solver::CaseConfig;
use wetbed_solver::cost::estimate;

use super::matrix::Case;

/// The `--dry-run` cost table: one line per case (id, particles, steps,
/// estimated CPU time), then the count and the total. Fails on a case the
/// solver does not accept (the matrix check has already caught those).
pub fn cost_table(cases: &[Case]) -> Result<String, String> {
    let width = cases.iter().map(|c| c.id.len()).max().unwrap_or(4).max(4);
    let mut text = format!(
        "{:<width$} {:>9} {:>10} {:>11}\n",
        "case", "particles", "steps", "CPU (est.)"
    );
    let mut total = 0.0;
    for case in cases {
        let config: CaseConfig = serde_json::from_value(Value::Object(case.params.clone()))
            .map_err(|e| format!("case {}: {e}", case.id))?;
        let cost = estimate(&config).map_err(|e| format!("case {}: {e}", case.id))?;
        total += cost.cpu_s;
        let _ = writeln!(
            text,
            "{:<width$} {:>9} {:>10} {:>11}",
            case.id,
            cost.particles,
            cost.steps,
            human_duration(cost.cpu_s)
        );
    }
    let _ = writeln!(
        text,
        "{} cases, estimated CPU time {} in all (the simulations alone, from \
         steps of Eq. (16) x particles x the measured CPU s per particle-step of the \
         integrator; the wall time is about this divided by the cores)",
        cases.len(),
        human_duration(total)
    );
    Ok(text)
}

/// A duration for people: `45 s`, `12.5 min`, `3.2 h`.
pub fn human_duration(seconds: f64) -> String {
    const MINUTE: f64 = 60.0;
    const HOUR: f64 = 3600.0;
    if seconds < MINUTE {
        format!("{seconds:.0} s")
    } else if seconds < HOUR {
        format!("{:.1} min", seconds / MINUTE)
    } else {
        format!("{:.1} h", seconds / HOUR)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_naturally() {
        assert_eq!(human_duration(42.0), "42 s");
        assert_eq!(human_duration(750.0), "12.5 min");
        assert_eq!(human_duration(3.0 * 3600.0), "3.0 h");
    }
}
