//! The numbers behind the open questions: front leads and front-based time
//! shifts, matched pairs of cases and their means, the best configurations
//! of the paper's model, and the noise comparisons. No sentence is made
//! here; [`super::wording`] phrases these.

use crate::convergence::Configurations;
use crate::noise::case_noise;
use crate::study::{Case, Study, value_text};

/// How far the simulated front is ahead of the experiment's, m: the mean
/// over the reference times where both are known of front_sim - front_exp.
pub fn front_lead(case: &Case) -> Option<f64> {
    let metrics = case.metrics.as_ref()?;
    let leads: Vec<f64> = metrics
        .per_time
        .iter()
        .filter_map(|t| Some(t.front_sim? - t.front_exp?))
        .collect();
    mean(&leads)
}

/// The time shift that puts the simulated front where the experiment's is,
/// s: for each reference time k with an experimental front x_k, the
/// simulation time at which the simulated front track (front_sim at
/// t_exp - `shift`) reaches x_k, by linear interpolation on the first
/// segment that crosses it; the shift is the mean of t_exp,k minus those
/// times. A shift above the one used (0.043 s in the paper) means the
/// simulated front runs ahead. Times, s; fronts, m. `None` when no
/// experimental front lies within the simulated track.
pub fn front_time_shift(
    t_exp: &[f64],
    front_sim: &[Option<f64>],
    front_exp: &[Option<f64>],
    shift: f64,
) -> Option<f64> {
    let track: Vec<(f64, f64)> = t_exp
        .iter()
        .zip(front_sim)
        .filter_map(|(&t, x)| Some((t - shift, (*x)?)))
        .collect();
    let crossing = |x: f64| {
        track.windows(2).find_map(|w| {
            let ((t0, x0), (t1, x1)) = (w[0], w[1]);
            let inside = (x0 <= x && x <= x1) || (x1 <= x && x <= x0);
            (inside && x1 != x0).then(|| t0 + (x - x0) / (x1 - x0) * (t1 - t0))
        })
    };
    let lags: Vec<f64> = t_exp
        .iter()
        .zip(front_exp)
        .filter_map(|(&t, x)| crossing((*x)?).map(|t_sim| t - t_sim))
        .collect();
    mean(&lags)
}

/// [`front_time_shift`] of a case from its `metrics.json`.
pub fn case_front_shift(case: &Case, shift: f64) -> Option<f64> {
    let per_time = &case.metrics.as_ref()?.per_time;
    let t: Vec<f64> = per_time.iter().map(|p| p.t_exp).collect();
    let sim: Vec<Option<f64>> = per_time.iter().map(|p| p.front_sim).collect();
    let exp: Vec<Option<f64>> = per_time.iter().map(|p| p.front_exp).collect();
    front_time_shift(&t, &sim, &exp, shift)
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The finished cases with `param` = `a` and = `b` that agree on every
/// other varying parameter, as (a case, b case) pairs.
pub fn matched_pairs<'s>(
    study: &'s Study,
    param: &str,
    a: &str,
    b: &str,
) -> Vec<(&'s Case, &'s Case)> {
    let others: Vec<&str> = study
        .axes
        .iter()
        .map(|x| x.name.as_str())
        .filter(|n| *n != param)
        .collect();
    let finished = || study.cases.iter().filter(|c| c.mean_error().is_some());
    finished()
        .filter(|c| c.param(param) == a)
        .filter_map(|ca| {
            finished()
                .find(|cb| {
                    cb.param(param) == b && others.iter().all(|n| cb.param(n) == ca.param(n))
                })
                .map(|cb| (ca, cb))
        })
        .collect()
}

/// The means of one value over the first and over the second cases of
/// matched pairs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PairedMeans {
    /// Mean over the first cases.
    pub first: f64,
    /// Mean over the second cases.
    pub second: f64,
    /// Pairs where both cases have the value.
    pub pairs: usize,
}

/// Means of `value` over the first and the second cases of `pairs` (the
/// pairs where both have a value).
pub(super) fn paired_means(
    pairs: &[(&Case, &Case)],
    value: impl Fn(&Case) -> Option<f64>,
) -> Option<PairedMeans> {
    let both: Vec<(f64, f64)> = pairs
        .iter()
        .filter_map(|(a, b)| Some((value(a)?, value(b)?)))
        .collect();
    let (xs, ys): (Vec<f64>, Vec<f64>) = both.iter().copied().unzip();
    Some(PairedMeans {
        first: mean(&xs)?,
        second: mean(&ys)?,
        pairs: both.len(),
    })
}

/// The matched pairs split by their speed of sound (the first case's c0),
/// slowest first (a value that is not a number last); empty when they all
/// share one c0. The Monaghan viscosity scales with c0, so the two speeds
/// can answer the wall question differently.
pub(super) fn pairs_by_c0<'s>(pairs: &[(&'s Case, &'s Case)]) -> Vec<Vec<(&'s Case, &'s Case)>> {
    let mut speeds: Vec<String> = pairs.iter().map(|(a, _)| a.param("c0")).collect();
    let by_value = |s: &String| s.parse::<f64>().unwrap_or(f64::INFINITY);
    speeds.sort_by(|a, b| by_value(a).total_cmp(&by_value(b)).then_with(|| a.cmp(b)));
    speeds.dedup();
    if speeds.len() < 2 {
        return Vec::new();
    }
    speeds
        .iter()
        .map(|c0| {
            pairs
                .iter()
                .copied()
                .filter(|(a, _)| a.param("c0") == *c0)
                .collect()
        })
        .collect()
}

/// What the mean front leads with penalty and with DBC walls say about the
/// front-ahead tendency of the penalty walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FrontVerdict {
    /// The penalty front does not run ahead.
    NoLeadToRemove,
    /// The DBC front lags by more than the penalty front leads.
    RemovedWithOvershoot,
    /// The DBC front does not run ahead.
    Removed,
    /// The DBC front runs ahead by less than the penalty front.
    Reduced,
    /// The DBC front runs ahead by as much or more.
    NotReduced,
}

impl FrontVerdict {
    /// The verdict from the mean front leads (m) with penalty and DBC walls.
    pub(super) fn of(lead_penalty: f64, lead_dbc: f64) -> Self {
        if lead_penalty <= 0.0 {
            Self::NoLeadToRemove
        } else if lead_dbc <= 0.0 && -lead_dbc > lead_penalty {
            Self::RemovedWithOvershoot
        } else if lead_dbc <= 0.0 {
            Self::Removed
        } else if lead_dbc < lead_penalty {
            Self::Reduced
        } else {
            Self::NotReduced
        }
    }
}

/// Is `case` a configuration of the paper's model: not the modern preset
/// and without the density filters LS-DYNA lacked (no delta-SPH, no
/// Shepard filter; the paper's section 5 names them as the missing cure)?
/// Walls, viscosity, resolution and c0 may be any.
pub(super) fn is_paper_model(case: &Case) -> bool {
    let unset_or = |name: &str, off: &[&str]| {
        let v = case.param(name);
        v.is_empty() || off.contains(&v.as_str())
    };
    case.param("preset") != "modern"
        && unset_or("density_diffusion", &["none"])
        && unset_or("shepard", &["0", "0.0"])
}

/// The best case of `cases` by mean error.
pub(super) fn best_of<'a>(cases: impl Iterator<Item = &'a Case>) -> Option<&'a Case> {
    cases.filter(|c| c.mean_error().is_some()).min_by(|a, b| {
        a.mean_error()
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.mean_error().unwrap_or(f64::INFINITY))
    })
}

/// The best case over resolution of each configuration of the paper's model.
pub(super) fn configuration_bests(study: &Study) -> Vec<&Case> {
    let labels = Configurations::new(study);
    let paper: Vec<&Case> = study
        .cases
        .iter()
        .filter(|c| is_paper_model(c) && c.mean_error().is_some())
        .collect();
    let mut configurations: Vec<String> = paper.iter().map(|c| labels.label(c)).collect();
    configurations.sort();
    configurations.dedup();
    configurations
        .iter()
        .filter_map(|label| best_of(paper.iter().copied().filter(|c| labels.label(c) == *label)))
        .collect()
}

/// How many of `bests` `modern` has a lower mean error than, and how many
/// it is lower than beyond both error bands.
pub(super) fn beaten_by(modern: &Case, bests: &[&Case]) -> (usize, usize) {
    let e = modern.mean_error().unwrap_or(f64::INFINITY);
    let beaten = bests
        .iter()
        .filter(|c| e < c.mean_error().unwrap_or(f64::NEG_INFINITY))
        .count();
    let beyond_band = match modern.error_band() {
        Some((_, high)) => bests
            .iter()
            .filter(|c| c.error_band().is_some_and(|(low, _)| high < low))
            .count(),
        None => 0,
    };
    (beaten, beyond_band)
}

/// The mean noise of the cases with `param` = `a` against those with
/// `param` = `b`, over the pairs that differ only in `param`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct NoiseComparison {
    /// The earlier value on the axis.
    pub a: String,
    /// The later value on the axis.
    pub b: String,
    /// Mean noise (Pa) with `a` and with `b`, and the pairs compared.
    pub noise: PairedMeans,
}

/// Every two values of `param`'s axis, in axis order, that some matched
/// pairs with a probe compare.
pub(super) fn noise_comparisons(study: &Study, param: &str) -> Vec<NoiseComparison> {
    let values: Vec<String> = study
        .axis(param)
        .map(|a| a.values.iter().map(value_text).collect())
        .unwrap_or_default();
    let mut comparisons = Vec::new();
    for (i, a) in values.iter().enumerate() {
        for b in &values[i + 1..] {
            let pairs = matched_pairs(study, param, a, b);
            if let Some(noise) = paired_means(&pairs, case_noise) {
                comparisons.push(NoiseComparison {
                    a: a.clone(),
                    b: b.clone(),
                    noise,
                });
            }
        }
    }
    comparisons
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simulated front x = 1 + 2 t_sim, sampled at t_exp = 0.2, 0.3,
    /// 0.4 s with the shift 0.043 s (t_sim 0.157, 0.257, 0.357: x = 1.314,
    /// 1.514, 1.714 m); the experiment's front is x = 1 + 2 (t_exp - 0.06):
    /// 1.28, 1.48, 1.68 m. The first lies before the track (t_sim 0.14 s)
    /// and is skipped; the others are reached at t_sim 0.24 and 0.34 s, lags
    /// 0.06 s each: the best shift is 0.06 s.
    #[test]
    fn the_front_shift_is_the_lag_of_the_simulated_front() {
        let t = [0.2, 0.3, 0.4];
        let sim = t.map(|t| Some(1.0 + 2.0 * (t - 0.043)));
        let exp = t.map(|t| Some(1.0 + 2.0 * (t - 0.06)));
        let s = front_time_shift(&t, &sim, &exp, 0.043).unwrap();
        assert!((s - 0.06).abs() < 1e-12, "{s}");
        assert_eq!(front_time_shift(&t, &sim, &[None, None, None], 0.043), None);
    }
}
