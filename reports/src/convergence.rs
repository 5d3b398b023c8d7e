//! Convergence with resolution: the cases that differ only in resolution
//! (one "configuration"), their mean error and front position against the
//! particle spacing d0, and the observed order of convergence from the
//! three finest (Richardson; the unequal-ratio form of Celik et al. 2008,
//! "Procedure for estimation and reporting of uncertainty due to
//! discretization in CFD applications", J. Fluids Eng. 130).

use serde::Serialize;

use crate::study::{Case, RESOLUTION_PARAM, Study, short_value};

/// Parameters that set the resolution (a configuration is everything else).
const RESOLUTION_KEYS: [&str; 2] = [RESOLUTION_PARAM, "dp"];

/// What the three finest resolutions say about convergence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind", content = "order")]
pub enum Convergence {
    /// Monotone convergence with the observed order p.
    Order(f64),
    /// The differences change sign or do not shrink with d0.
    NotConverging,
    /// Fewer than three resolutions with a value.
    TooFewResolutions,
}

impl Convergence {
    /// `p = 1.73`, `not converging` or `fewer than 3 resolutions`.
    pub fn describe(&self) -> String {
        match self {
            Convergence::Order(p) => format!("p = {p:.2}"),
            Convergence::NotConverging => "not converging".to_owned(),
            Convergence::TooFewResolutions => "fewer than 3 resolutions".to_owned(),
        }
    }
}

/// The observed order of convergence of a quantity phi from three
/// spacings h1 < h2 < h3 (fine to coarse) and its values there.
///
/// With e21 = phi2 - phi1, e32 = phi3 - phi2 and R = e32 / e21, the error
/// model phi = phi0 + C h^p gives R = r21^p (r32^p - 1) / (r21^p - 1) with
/// r21 = h2/h1, r32 = h3/h2, i.e. p solves
/// p ln r21 = ln R + ln((r21^p - 1) / (r32^p - 1)) (Celik et al. 2008,
/// Eq. 3-4 with s = 1); for a constant ratio r it is p = ln(R) / ln(r),
/// the p = ln((e1 - e2)/(e2 - e3)) / ln(r) with e1 the coarsest.
/// A positive root exists only for R > ln r32 / ln r21 (R > 1 at a
/// constant ratio): the differences then have one sign and shrink.
/// Otherwise (R <= 0: oscillating; smaller R: growing differences) the
/// values are not converging. `h` in any unit of length, `phi` in any
/// unit; p is dimensionless.
pub fn observed_order(h: [f64; 3], phi: [f64; 3]) -> Convergence {
    let (e21, e32) = (phi[1] - phi[0], phi[2] - phi[1]);
    let ordered = h[0] > 0.0 && h[0] < h[1] && h[1] < h[2];
    let ratio = e32 / e21;
    // NaN (e21 = 0) or a sign change: not a monotone sequence.
    let monotone = ratio.is_finite() && ratio > 0.0;
    if !ordered || !monotone {
        return Convergence::NotConverging;
    }
    let (r21, r32) = (h[1] / h[0], h[2] / h[1]);
    if ratio <= r32.ln() / r21.ln() {
        return Convergence::NotConverging;
    }
    if (r21 - r32).abs() < 1e-12 * r21 {
        return Convergence::Order(ratio.ln() / r21.ln());
    }
    // g(0+) < 0 < g(large p): bisect the sign change.
    let g = |p: f64| p * r21.ln() - ratio.ln() - ((r21.powf(p) - 1.0) / (r32.powf(p) - 1.0)).ln();
    let (mut lo, mut hi) = (1e-9, 1.0);
    while g(hi) < 0.0 {
        hi *= 2.0;
        if hi > 1e3 {
            return Convergence::NotConverging;
        }
    }
    const BISECTIONS: usize = 100;
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Convergence::Order(0.5 * (lo + hi))
}

/// The observed order of the three finest of `points` (d0, value); points
/// with a non-finite value are left out.
pub fn finest_order(points: &[(f64, f64)]) -> Convergence {
    let mut known: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(h, v)| h.is_finite() && v.is_finite())
        .collect();
    known.sort_by(|a, b| a.0.total_cmp(&b.0));
    match known.as_slice() {
        [f, m, c, ..] => observed_order([f.0, m.0, c.0], [f.1, m.1, c.1]),
        _ => Convergence::TooFewResolutions,
    }
}

/// One configuration across resolutions.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    /// The configuration's parameters that vary in the study, e.g.
    /// `walls = dbc, q1 = 0.1`; `all cases` when only resolution varies.
    pub label: String,
    /// Case ids, coarsest first.
    pub cases: Vec<String>,
    /// Particle spacing per case, m.
    pub d0: Vec<f64>,
    /// Mean error per case (fraction).
    pub mean_error: Vec<f64>,
    /// Front position at [`ConvergenceNumbers::front_time`], m
    /// (NaN where unknown).
    pub front: Vec<f64>,
    /// Observed order of the mean error.
    pub error_order: Convergence,
    /// Observed order of the front position.
    pub front_order: Convergence,
}

/// The convergence analysis of a study.
#[derive(Debug, Clone, Serialize)]
pub struct ConvergenceNumbers {
    /// Index of the reference time whose fronts are compared (the latest
    /// at which every finished case has a simulated front), if any.
    pub front_time: Option<usize>,
    /// Experiment time of that reference time, s.
    pub front_t_exp: Option<f64>,
    /// Configurations with at least two resolutions.
    pub series: Vec<Series>,
}

/// The particle spacing of a case, m: run.json's d0, else depth / res.
pub fn case_d0(case: &Case) -> Option<f64> {
    if let Some(d0) = case.run.as_ref().and_then(|r| r.d0) {
        return Some(d0);
    }
    let p = &case.row.params;
    let depth = p.get("depth")?.as_f64()?;
    p.get("dp")
        .and_then(serde_json::Value::as_f64)
        .or_else(|| Some(depth / p.get(RESOLUTION_PARAM)?.as_f64()?))
}

/// How the cases are told apart apart from their resolution: the varying
/// parameters other than `res`/`dp`, one per way of grouping the cases (a
/// preset changes eos, cfl, integrator and more at once; of such a set the
/// label keeps a parameter that some cases lack, the preset itself, else
/// the first by name).
pub struct Configurations {
    params: Vec<String>,
}

impl Configurations {
    /// The label parameters of `study`.
    pub fn new(study: &Study) -> Self {
        let candidates: Vec<&str> = study
            .axes
            .iter()
            .map(|a| a.name.as_str())
            .filter(|n| !RESOLUTION_KEYS.contains(n))
            .collect();
        let absent_somewhere = |n: &str| study.cases.iter().any(|c| !c.row.params.contains_key(n));
        let mut params: Vec<String> = Vec::new();
        for name in &candidates {
            let grouping = study.partition(name);
            let alike: Vec<&str> = candidates
                .iter()
                .copied()
                .filter(|m| study.partition(m) == grouping)
                .collect();
            let chosen = alike
                .iter()
                .copied()
                .find(|m| absent_somewhere(m))
                .unwrap_or(alike[0]);
            if !params.iter().any(|p| p == chosen) {
                params.push(chosen.to_owned());
            }
        }
        params.sort();
        Configurations { params }
    }

    /// The label of a case: `c0 = 12.1, q1 = 0.01, walls = dbc` (a
    /// parameter the case lacks is left out); `all cases` when only the
    /// resolution varies.
    pub fn label(&self, case: &Case) -> String {
        let parts: Vec<String> = self
            .params
            .iter()
            .filter_map(|p| Some(format!("{p} = {}", short_value(case.row.params.get(p)?))))
            .collect();
        if parts.is_empty() {
            "all cases".to_owned()
        } else {
            parts.join(", ")
        }
    }
}

/// The latest reference time at which every finished case has a front.
fn common_front_time(study: &Study) -> Option<usize> {
    let finished: Vec<&Case> = study
        .cases
        .iter()
        .filter(|c| c.mean_error().is_some())
        .collect();
    let times = finished.iter().map(|c| c.row.fronts.len()).min()?;
    (0..times)
        .rev()
        .find(|&k| finished.iter().all(|c| c.row.fronts[k].is_finite()))
}

/// Groups the finished cases by configuration and computes each series'
/// orders; configurations with one resolution are left out.
pub fn convergence_numbers(study: &Study) -> ConvergenceNumbers {
    let front_time = common_front_time(study);
    let configurations = Configurations::new(study);
    let mut labels: Vec<String> = Vec::new();
    let finished: Vec<&Case> = study
        .cases
        .iter()
        .filter(|c| c.mean_error().is_some())
        .collect();
    for case in &finished {
        let label = configurations.label(case);
        if !labels.contains(&label) {
            labels.push(label);
        }
    }
    labels.sort();
    let series = labels
        .into_iter()
        .filter_map(|label| {
            let mut members: Vec<(&Case, f64)> = finished
                .iter()
                .filter(|c| configurations.label(c) == label)
                .filter_map(|c| case_d0(c).map(|d0| (*c, d0)))
                .collect();
            members.sort_by(|a, b| b.1.total_cmp(&a.1));
            (members.len() >= 2).then(|| series_of(label, &members, front_time))
        })
        .collect();
    ConvergenceNumbers {
        front_time,
        front_t_exp: front_time.and_then(|k| study.times().get(k).copied()),
        series,
    }
}

/// One series from its cases (coarsest first) and their spacings.
fn series_of(label: String, members: &[(&Case, f64)], front_time: Option<usize>) -> Series {
    let d0: Vec<f64> = members.iter().map(|m| m.1).collect();
    let mean_error: Vec<f64> = members
        .iter()
        .map(|m| m.0.mean_error().unwrap_or(f64::NAN))
        .collect();
    let front: Vec<f64> = members
        .iter()
        .map(|m| {
            front_time
                .and_then(|k| m.0.row.fronts.get(k).copied())
                .unwrap_or(f64::NAN)
        })
        .collect();
    let points = |v: &[f64]| {
        d0.iter()
            .copied()
            .zip(v.iter().copied())
            .collect::<Vec<_>>()
    };
    Series {
        label,
        cases: members.iter().map(|m| m.0.row.case_id.clone()).collect(),
        error_order: finest_order(&points(&mean_error)),
        front_order: finest_order(&points(&front)),
        d0,
        mean_error,
        front,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn order(c: Convergence) -> f64 {
        match c {
            Convergence::Order(p) => p,
            other => panic!("{other:?}"),
        }
    }

    /// phi = 1 + h^2 at h = 1, 2, 4: 2, 5, 17; e21 = 3, e32 = 12, R = 4,
    /// p = ln 4 / ln 2 = 2.
    #[test]
    fn a_constant_ratio_gives_ln_r_over_ln_ratio() {
        let p = order(observed_order([1.0, 2.0, 4.0], [2.0, 5.0, 17.0]));
        assert!((p - 2.0).abs() < 1e-12, "{p}");
    }

    /// The resolutions 10, 6, 4 of depth 0.038 m: d0 = 3.8, 6.333, 9.5 mm
    /// (ratios 1.667 and 1.5). phi = 0.1 + 40 d0^1.5 (d0 in m) gives
    /// 0.109370, 0.120161, 0.137038 (computed by hand from the formula), and
    /// the implicit equation must give back p = 1.5; the constant-ratio
    /// formula with r21 would not (ln(16.877/10.791)/ln(1.667) = 0.876).
    #[test]
    fn unequal_ratios_recover_the_order_of_a_power_law() {
        let h = [0.038 / 10.0, 0.038 / 6.0, 0.038 / 4.0];
        let phi = h.map(|h: f64| 0.1 + 40.0 * h.powf(1.5));
        assert!((phi[0] - 0.109370).abs() < 1e-6 && (phi[2] - 0.137038).abs() < 1e-6);
        let p = order(observed_order(h, phi));
        assert!((p - 1.5).abs() < 1e-9, "{p}");
    }

    /// 2, 5, 3: the differences change sign. 2, 3, 3.5 at h = 1, 2, 4: they
    /// shrink with h (R = 0.5 < 1), growing towards the fine end.
    #[test]
    fn oscillating_or_diverging_values_are_not_converging() {
        let h = [1.0, 2.0, 4.0];
        assert_eq!(
            observed_order(h, [2.0, 5.0, 3.0]),
            Convergence::NotConverging
        );
        assert_eq!(
            observed_order(h, [2.0, 3.0, 3.5]),
            Convergence::NotConverging
        );
        assert_eq!(
            observed_order(h, [2.0, 2.0, 3.0]),
            Convergence::NotConverging
        );
    }

    #[test]
    fn the_three_finest_of_unsorted_points_are_used() {
        // h = 8 (coarsest, off the power law) is ignored; 1, 2, 4 give p = 2.
        let points = [(4.0, 17.0), (8.0, 0.0), (1.0, 2.0), (2.0, 5.0)];
        assert!((order(finest_order(&points)) - 2.0).abs() < 1e-12);
        assert_eq!(finest_order(&points[..2]), Convergence::TooFewResolutions);
    }
}
