//! Pressure noise at the probe: the cases grouped by what the paper
//! says should change it (the speed of sound, density diffusion and
//! the Shepard filter), with the noise measure of each case (the study
//! table's `pressure_noise_pa`: the standard deviation of the high-pass
//! part of the probe series, computed by post-processing into the metrics).

use serde::Serialize;

use crate::study::{Case, Study, short_value};

/// The parameters whose effect on the pressure noise the report shows.
pub const NOISE_PARAMS: [&str; 4] = ["c0", "density_diffusion", "delta", "shepard"];

/// The cases sharing one choice of the varying [`NOISE_PARAMS`].
#[derive(Debug, Clone, Serialize)]
pub struct NoiseGroup {
    /// `c0 = 1484, density_diffusion = none`; `all cases` when none varies.
    pub label: String,
    /// The same in short lines for a chart's axis: `c0 = 1484`,
    /// `diffusion none`, `no Shepard`.
    pub chart_label: String,
    /// Case ids with a noise value.
    pub cases: Vec<String>,
    /// Their noise, Pa.
    pub noise_pa: Vec<f64>,
    /// Mean of the noise, Pa.
    pub mean_pa: f64,
    /// Smallest noise, Pa.
    pub min_pa: f64,
    /// Largest noise, Pa.
    pub max_pa: f64,
}

/// The varying noise parameters of the study, in [`NOISE_PARAMS`] order.
pub fn varying_noise_params(study: &Study) -> Vec<&'static str> {
    NOISE_PARAMS
        .into_iter()
        .filter(|p| study.axis(p).is_some())
        .collect()
}

/// The noise group label of a case: `c0 = 1484, density_diffusion = none`.
pub fn noise_label(case: &Case, params: &[&str]) -> String {
    noise_parts(case, params, |p, v| format!("{p} = {v}")).join(", ")
}

/// [`noise_label`] in short lines, one per parameter, for a chart axis:
/// `c0 = 1484`, `diffusion none`, `no Shepard`.
pub fn noise_chart_label(case: &Case, params: &[&str]) -> String {
    let line = |p: &str, v: &str| match (p, v) {
        ("density_diffusion", "") => "diffusion none".to_owned(),
        ("density_diffusion", v) => format!("diffusion {v}"),
        ("shepard", "" | "0") => "no Shepard".to_owned(),
        ("shepard", v) => format!("Shepard {v}"),
        (p, v) => format!("{p} = {v}"),
    };
    noise_parts(case, params, line).join("\n")
}

/// One `describe(parameter, short value)` per parameter of `params`;
/// `all cases` alone when there is none.
fn noise_parts(
    case: &Case,
    params: &[&str],
    describe: impl Fn(&str, &str) -> String,
) -> Vec<String> {
    if params.is_empty() {
        return vec!["all cases".to_owned()];
    }
    params
        .iter()
        .map(|p| {
            let value = case.row.params.get(*p).map(short_value).unwrap_or_default();
            describe(p, &value)
        })
        .collect()
}

/// The noise of a case, Pa, when it finished and has a probe.
pub fn case_noise(case: &Case) -> Option<f64> {
    case.row
        .pressure_noise_pa
        .filter(|n| case.row.is_ok() && n.is_finite())
}

/// The cases with a noise value, grouped by the varying noise parameters
/// (groups in order of their mean noise, quietest first).
pub fn noise_groups(study: &Study) -> Vec<NoiseGroup> {
    let params = varying_noise_params(study);
    let mut groups: Vec<NoiseGroup> = Vec::new();
    for case in &study.cases {
        let Some(noise) = case_noise(case) else {
            continue;
        };
        let label = noise_label(case, &params);
        let group = match groups.iter_mut().position(|g| g.label == label) {
            Some(i) => &mut groups[i],
            None => {
                groups.push(NoiseGroup {
                    label,
                    chart_label: noise_chart_label(case, &params),
                    cases: Vec::new(),
                    noise_pa: Vec::new(),
                    mean_pa: 0.0,
                    min_pa: 0.0,
                    max_pa: 0.0,
                });
                groups.last_mut().expect("just pushed")
            }
        };
        group.cases.push(case.row.case_id.clone());
        group.noise_pa.push(noise);
    }
    for g in &mut groups {
        g.mean_pa = g.noise_pa.iter().sum::<f64>() / g.noise_pa.len() as f64;
        g.min_pa = g.noise_pa.iter().copied().fold(f64::INFINITY, f64::min);
        g.max_pa = g.noise_pa.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    }
    groups.sort_by(|a, b| a.mean_pa.total_cmp(&b.mean_pa));
    groups
}
