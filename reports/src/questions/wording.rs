//! The open questions' sentences, phrased from the numbers of
//! [`super::analysis`]; a comparison without the cases it needs says so.

use super::analysis::{
    FrontVerdict, PairedMeans, beaten_by, best_of, case_front_shift, configuration_bests,
    front_lead, matched_pairs, noise_comparisons, paired_means, pairs_by_c0,
};
use crate::noise::{case_noise, noise_groups, varying_noise_params};
use crate::study::{Case, Study, short_value};

/// The paper's mean error range for d = 18 mm (its section 4, Figure 9).
const PAPER_ERROR_RANGE: &str = "15 to 20 % (for its d = 18 mm)";

fn cm(m: f64) -> String {
    format!("{:.1} cm", 100.0 * m)
}

fn ahead_or_behind(lead: f64) -> &'static str {
    if lead > 0.0 { "ahead of" } else { "behind" }
}

/// Does DBC remove the front-ahead tendency? Matched penalty/dbc pairs,
/// over all of them and, when the speed of sound varies, at each c0 (the
/// Monaghan viscosity scales with c0, so the two speeds answer differently).
pub(super) fn fronts_answer(study: &Study) -> Vec<String> {
    let pairs = matched_pairs(study, "walls", "penalty", "dbc");
    let Some(leads) = paired_means(&pairs, front_lead) else {
        return vec!["Penalty against DBC walls: not enough cases (no pair of finished cases that differ only in the wall model and have a front).".to_owned()];
    };
    let mut text = vec![format!(
        "Over {} that differ only in the wall model, the simulated front is on average {}.",
        counted(leads.pairs, "pair of cases", "pairs of cases"),
        wall_leads(leads)
    )];
    let sentence = match paired_means(&pairs, |c| case_front_shift(c, study.shift)) {
        Some(PairedMeans { first: shift_p, second: shift_d, pairs: m }) => format!(
            "The time shift that puts the simulated front on the experiment's is {shift_p:.3} s with penalty walls and {shift_d:.3} s with DBC walls (mean over {}; the comparison uses {:.3} s, and a larger best shift means the front runs ahead).",
            counted(m, "pair", "pairs"),
            study.shift
        ),
        None => "The front-based time shift: not enough cases (no pair has an experimental front within both simulated front tracks).".to_owned(),
    };
    text.push(sentence);
    text.extend(fronts_by_c0(study, &pairs));
    text.push(verdict_sentence(FrontVerdict::of(leads.first, leads.second)).to_owned());
    text
}

/// One sentence per speed of sound of the matched wall pairs, with its
/// verdict, when there is more than one.
fn fronts_by_c0(study: &Study, pairs: &[(&Case, &Case)]) -> Vec<String> {
    pairs_by_c0(pairs)
        .iter()
        .filter_map(|at_c0| {
            let leads = paired_means(at_c0, front_lead)?;
            let shifts = paired_means(at_c0, |c| case_front_shift(c, study.shift))
                .map(|s| {
                    format!(
                        "; front-based time shift {:.3} s against {:.3} s",
                        s.first, s.second
                    )
                })
                .unwrap_or_default();
            let c0_text = at_c0[0]
                .0
                .row
                .params
                .get("c0")
                .map(short_value)
                .unwrap_or_default();
            Some(format!(
                "At c0 = {c0_text} ({}): the front is {}{shifts}. {}",
                counted(leads.pairs, "pair", "pairs"),
                wall_leads(leads),
                verdict_sentence(FrontVerdict::of(leads.first, leads.second))
            ))
        })
        .collect()
}

/// `4.0 cm ahead of the experiment's with penalty walls and 1.0 cm behind
/// it with DBC walls`, from the mean front leads (m, penalty first).
fn wall_leads(leads: PairedMeans) -> String {
    let (lead_p, lead_d) = (leads.first, leads.second);
    format!(
        "{} {} the experiment's with penalty walls and {} {} it with DBC walls",
        cm(lead_p.abs()),
        ahead_or_behind(lead_p),
        cm(lead_d.abs()),
        ahead_or_behind(lead_d)
    )
}

/// The sentence of a verdict on the front-ahead tendency.
fn verdict_sentence(verdict: FrontVerdict) -> &'static str {
    match verdict {
        FrontVerdict::NoLeadToRemove => {
            "With penalty walls the front does not run ahead here, so there is no front-ahead tendency for DBC to remove."
        }
        FrontVerdict::RemovedWithOvershoot => {
            "DBC walls remove the front-ahead tendency, and overshoot: on average the DBC front lags the experiment's by more than the penalty front leads it."
        }
        FrontVerdict::Removed => "DBC walls remove the front-ahead tendency.",
        FrontVerdict::Reduced => "DBC walls reduce the front-ahead tendency but do not remove it.",
        FrontVerdict::NotReduced => "DBC walls do not reduce the front-ahead tendency.",
    }
}

/// `1 pair`, `3 pairs`.
fn counted(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A mean error with its band, in percent: `12.1 % (band 11.0 to 17.8 %)`.
fn error_with_band(case: &Case) -> String {
    let e = case.mean_error().unwrap_or(f64::NAN);
    match case.error_band() {
        Some((lo, hi)) => format!(
            "{:.1} % (band {:.1} to {:.1} %)",
            100.0 * e,
            100.0 * lo,
            100.0 * hi
        ),
        None => format!("{:.1} %", 100.0 * e),
    }
}

/// Does the modern preset beat every configuration of the paper? Each
/// configuration of the paper's model ([`is_paper_model`](super::analysis::is_paper_model)) counts with its
/// best mean error over resolution.
pub(super) fn modern_answer(study: &Study) -> Vec<String> {
    let is_modern = |c: &&Case| c.param("preset") == "modern";
    let Some(modern) = best_of(study.cases.iter().filter(is_modern)) else {
        return vec![
            "Modern preset: not enough cases (no finished case with preset = modern).".to_owned(),
        ];
    };
    let bests = configuration_bests(study);
    if bests.is_empty() {
        return vec![format!(
            "The modern preset's best mean error is {}, case {}; there is no finished case of the paper's model to compare with: not enough cases.",
            error_with_band(modern),
            modern.row.case_id
        )];
    }
    let (beaten, beyond_band) = beaten_by(modern, &bests);
    let best_paper = best_of(bests.iter().copied()).expect("at least one configuration");
    let verdict = if beaten == bests.len() {
        "The modern preset beats every configuration of the paper's model in mean error"
    } else {
        "The modern preset does not beat every configuration of the paper's model"
    };
    let mut text = vec![
        format!(
            "The modern preset's best mean error is {}, case {}. It is lower than the best mean error (over resolution) of {beaten} of the {} of the paper's model (without density filters), and lower beyond both error bands for {beyond_band} of them.",
            error_with_band(modern),
            modern.row.case_id,
            counted(bests.len(), "configuration", "configurations")
        ),
        format!(
            "{verdict}; the best of those is {} with {}.",
            best_paper.row.case_id,
            error_with_band(best_paper)
        ),
    ];
    let penalty: Vec<&Case> = bests
        .iter()
        .copied()
        .filter(|c| c.param("walls") == "penalty")
        .collect();
    let best_penalty = best_of(penalty.iter().copied());
    if let Some(best_penalty) = best_penalty.filter(|_| penalty.len() < bests.len()) {
        let (beaten, beyond_band) = beaten_by(modern, &penalty);
        text.push(format!(
            "With the paper's own (penalty) walls only: lower than {beaten} of the {} (beyond both bands for {beyond_band}); the best of those is {} with {}.",
            counted(penalty.len(), "configuration", "configurations"),
            best_penalty.row.case_id,
            error_with_band(best_penalty)
        ));
    }
    text
}

/// How does the pressure noise change with c0, delta-SPH and Shepard?
pub(super) fn noise_answer(study: &Study) -> Vec<String> {
    let params = varying_noise_params(study);
    if !study.cases.iter().any(|c| case_noise(c).is_some()) {
        return vec![
            "Pressure noise: not enough cases (no finished case has a probe.csv).".to_owned(),
        ];
    }
    if params.is_empty() {
        return vec!["Pressure noise: not enough cases (c0, density diffusion, delta and the Shepard filter do not vary in this study).".to_owned()];
    }
    let groups: Vec<String> = noise_groups(study)
        .iter()
        .map(|g| {
            let n = counted(g.cases.len(), "case", "cases");
            format!("{}: {:.0} Pa ({n})", g.label, g.mean_pa)
        })
        .collect();
    let mut text = vec![format!(
        "Mean noise per group (groups may differ in more than one parameter): {}.",
        groups.join("; ")
    )];
    for param in params {
        let comparisons = noise_comparisons(study, param);
        if comparisons.is_empty() {
            text.push(format!(
                "{param}: not enough cases (no two finished cases with a probe differ only in {param})."
            ));
        }
        for comparison in comparisons {
            let short = |v: &str| {
                short_value(
                    &serde_json::from_str(v).unwrap_or(serde_json::Value::String(v.to_owned())),
                )
            };
            let PairedMeans {
                first: noise_a,
                second: noise_b,
                pairs,
            } = comparison.noise;
            text.push(format!(
                "{param} = {} against {param} = {}: mean noise {:.0} Pa against {:.0} Pa over {} that differ only in {param}, a ratio of {:.2}.",
                short(&comparison.b),
                short(&comparison.a),
                noise_b,
                noise_a,
                counted(pairs, "pair", "pairs"),
                noise_b / noise_a
            ));
        }
    }
    text
}

/// The best mean error of the study beside the paper's.
pub(super) fn best_answer(study: &Study) -> Vec<String> {
    let Some(best) = study.best() else {
        return vec!["No finished case: not enough cases.".to_owned()];
    };
    vec![format!(
        "The lowest mean error of this study is {}, case {} (res {}); the paper reports {PAPER_ERROR_RANGE}.",
        error_with_band(best),
        best.row.case_id,
        best.param("res")
    )]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::varying_axes;
    use crate::table::StudyRow;
    use serde_json::{Value, json};
    use std::path::PathBuf;
    use wetbed_postproc::{Metrics, TimeMetrics};

    /// A finished case with `params`, a mean error, a noise and fronts
    /// (sim, exp) at t_exp = 0.2 and 0.3 s.
    fn case(id: &str, params: Value, error: f64, noise: f64, fronts: [(f64, f64); 2]) -> Case {
        let per_time = [0.2, 0.3]
            .iter()
            .zip(fronts)
            .map(|(&t, (sim, exp))| TimeMetrics {
                t_exp: t,
                t_sim: t - 0.043,
                front_sim: Some(sim),
                front_exp: Some(exp),
                ..TimeMetrics::default()
            })
            .collect();
        Case {
            row: StudyRow {
                case_id: id.to_owned(),
                status: "ok".to_owned(),
                failure: None,
                params: serde_json::from_value(params).unwrap(),
                particles: 1000,
                steps: 100,
                wall_time_s: 1.0,
                mean_error: Some(error),
                mean_error_low: Some(error - 0.01),
                mean_error_high: Some(error + 0.02),
                mean_error_floor: None,
                pressure_noise_pa: Some(noise),
                errors: vec![error, error],
                fronts: fronts.iter().map(|f| f.0).collect(),
                t_exp: vec![0.2, 0.3],
            },
            post_dir: PathBuf::new(),
            metrics: Some(Metrics {
                mean_error: error,
                per_time,
                ..Metrics::default()
            }),
            run: None,
        }
    }

    fn study(cases: Vec<Case>) -> Study {
        Study {
            dir: PathBuf::new(),
            axes: varying_axes(&cases),
            cases,
            pairs: Vec::new(),
            reference: None,
            depth: Some(0.038),
            shift: 0.043,
            warnings: Vec::new(),
        }
    }

    /// Penalty fronts lead by 5 cm at res 4 (1.05 vs 1.00, 1.25 vs 1.20)
    /// and 3 cm at res 6; DBC by 1 cm at both: means 4 cm and 1 cm over 2
    /// pairs, still ahead, so reduced but not removed. The modern preset's
    /// 0.10 beats the penalty configuration's best (0.12) but not DBC's
    /// (0.09): 1 of 2, and beyond both bands for none (0.12 + 0.02 is not
    /// below 0.12 - 0.01).
    #[test]
    fn the_wall_and_modern_questions_come_from_matched_pairs_and_bests() {
        let ahead = |d: f64| [(1.0 + d, 1.0), (1.2 + d, 1.2)];
        let s = study(vec![
            case(
                "p4",
                json!({"walls": "penalty", "res": 4}),
                0.14,
                1.0,
                ahead(0.05),
            ),
            case(
                "p6",
                json!({"walls": "penalty", "res": 6}),
                0.12,
                1.0,
                ahead(0.03),
            ),
            case(
                "d4",
                json!({"walls": "dbc", "res": 4}),
                0.11,
                1.0,
                ahead(0.01),
            ),
            case(
                "d6",
                json!({"walls": "dbc", "res": 6}),
                0.09,
                1.0,
                ahead(0.01),
            ),
            // A density-filtered case is not a configuration of the paper's
            // model: its 0.05 must not count.
            case(
                "f6",
                json!({"walls": "dbc", "res": 6, "density_diffusion": "molteni"}),
                0.05,
                1.0,
                ahead(0.01),
            ),
            case(
                "m4",
                json!({"walls": "dbc", "res": 4, "preset": "modern"}),
                0.10,
                1.0,
                ahead(0.0),
            ),
        ]);
        let fronts = fronts_answer(&s);
        assert_eq!(
            fronts[0],
            "Over 2 pairs of cases that differ only in the wall model, the simulated front is on average 4.0 cm ahead of the experiment's with penalty walls and 1.0 cm ahead of it with DBC walls."
        );
        assert_eq!(
            fronts[2],
            "DBC walls reduce the front-ahead tendency but do not remove it."
        );
        let modern = modern_answer(&s);
        assert!(
            modern[0].starts_with("The modern preset's best mean error is 10.0 % (band 9.0 to 12.0 %), case m4. It is lower than the best mean error (over resolution) of 1 of the 2 configurations of the paper's model (without density filters), and lower beyond both error bands for 0 of them."),
            "{}",
            modern[0]
        );
        assert_eq!(
            modern[1],
            "The modern preset does not beat every configuration of the paper's model; the best of those is d6 with 9.0 % (band 8.0 to 11.0 %)."
        );
        assert_eq!(
            modern[2],
            "With the paper's own (penalty) walls only: lower than 1 of the 1 configuration (beyond both bands for 0); the best of those is p6 with 12.0 % (band 11.0 to 14.0 %)."
        );
    }

    /// One pair at each c0: at 12.1 the penalty front leads by 5 cm and
    /// DBC's by 1 cm; at 1484 penalty lags by 1 cm, DBC by 9 cm. Means: +2
    /// and -4 cm, so DBC removes the lead and overshoots. Front shifts
    /// (fronts x + d at t_exp 0.2, 0.3 s, experiment 1.0, 1.2 m, run shift
    /// 0.043 s): d = 0.05 reaches 1.2 m at t_sim 0.157 + 0.15/0.2 x 0.1 =
    /// 0.232, shift 0.068; d = 0.01: 0.252, 0.048; d = -0.01 reaches 1.0 m
    /// at 0.162, 0.038; d = -0.09: 0.202, -0.002.
    #[test]
    fn the_wall_answer_is_given_at_each_c0_and_names_an_overshoot() {
        let ahead = |d: f64| [(1.0 + d, 1.0), (1.2 + d, 1.2)];
        let pair = |walls: &str, c0: f64, d: f64| {
            let id = format!("{walls}{c0}");
            case(&id, json!({"walls": walls, "c0": c0}), 0.1, 1.0, ahead(d))
        };
        let s = study(vec![
            pair("penalty", 12.1, 0.05),
            pair("dbc", 12.1, 0.01),
            pair("penalty", 1484.0, -0.01),
            pair("dbc", 1484.0, -0.09),
        ]);
        assert_eq!(
            fronts_answer(&s)[2..],
            [
                "At c0 = 12.1 (1 pair): the front is 5.0 cm ahead of the experiment's with penalty walls and 1.0 cm ahead of it with DBC walls; front-based time shift 0.068 s against 0.048 s. DBC walls reduce the front-ahead tendency but do not remove it.",
                "At c0 = 1484 (1 pair): the front is 1.0 cm behind the experiment's with penalty walls and 9.0 cm behind it with DBC walls; front-based time shift 0.038 s against -0.002 s. With penalty walls the front does not run ahead here, so there is no front-ahead tendency for DBC to remove.",
                "DBC walls remove the front-ahead tendency, and overshoot: on average the DBC front lags the experiment's by more than the penalty front leads it.",
            ]
        );
    }

    /// Noise 1e5 and 2e5 Pa at c0 = 1484, 1e3 and 2e3 Pa at c0 = 12.1 (res
    /// 4 and 6): two pairs, means 150,000 and 1,500 Pa, ratio 100.
    #[test]
    fn the_noise_question_compares_cases_that_differ_only_in_c0() {
        let still = [(1.0, 1.0), (1.2, 1.2)];
        let s = study(vec![
            case("a", json!({"c0": 1484.0, "res": 4}), 0.1, 1e5, still),
            case("b", json!({"c0": 1484.0, "res": 6}), 0.1, 2e5, still),
            case("c", json!({"c0": 12.1, "res": 4}), 0.1, 1e3, still),
            case("d", json!({"c0": 12.1, "res": 6}), 0.1, 2e3, still),
        ]);
        assert_eq!(
            noise_answer(&s),
            [
                "Mean noise per group (groups may differ in more than one parameter): c0 = 12.1: 1500 Pa (2 cases); c0 = 1484: 150000 Pa (2 cases).",
                "c0 = 1484 against c0 = 12.1: mean noise 150000 Pa against 1500 Pa over 2 pairs that differ only in c0, a ratio of 100.00."
            ]
        );
    }

    /// The chart's group labels: one short line per varying noise
    /// parameter, groups quietest first.
    #[test]
    fn noise_groups_have_short_chart_labels() {
        let still = [(1.0, 1.0), (1.2, 1.2)];
        let filters = |d: &str, n: u32| json!({"c0": 12.1, "density_diffusion": d, "shepard": n});
        let s = study(vec![
            case("plain", filters("none", 0), 0.1, 3.0, still),
            case("delta", filters("fourtakas", 0), 0.1, 1.0, still),
            case("shepard", filters("none", 30), 0.1, 2.0, still),
        ]);
        let labels: Vec<String> = noise_groups(&s)
            .into_iter()
            .map(|g| g.chart_label)
            .collect();
        assert_eq!(
            labels,
            [
                "diffusion fourtakas\nno Shepard",
                "diffusion none\nShepard 30",
                "diffusion none\nno Shepard"
            ]
        );
    }
}
