//! The numbers behind the paper scorecard, per reading of (q1, q2), and the
//! verdict each gives. No sentence is made here; [`super::wording`]
//! phrases these.
//!
//! Thresholds, and why:
//! - A parameter's *effect* on the mean error is the spread (largest minus
//!   smallest) of the mean errors of its groups: the reading's finished
//!   cases grouped by the parameter's value, each group's mean error
//!   averaged. It needs two values of the parameter.
//! - *Barely matters*: an effect below [`BARELY_MATTERS_POINTS`] percentage
//!   points and, when the (q1, q2) pair varies, below
//!   [`BARELY_MATTERS_SHARE`] of the pair's effect. The paper's Figure 9
//!   bars of one pair across EOS, h mode or wall scaling differ by a point
//!   or two; its two pairs differ by several.
//! - *Dominates*: the pair's effect exceeds each of the EOS', the h mode's
//!   and the wall scaling's that the study varies.
//! - *Fronts ahead*: the mean over the reading's cases of their mean front
//!   lead (simulated minus experimental front over the times both exist)
//!   above [`FRONT_MARGIN_M`], the front's own threshold (the surface 1 cm
//!   above the bed): a smaller lead is within what the front can resolve.
//! - *Finer resolution, higher error*: over the cases that differ only in
//!   resolution, coarsest against finest, the finest's mean error higher.
//! - *(1, 1)*: its cases' mean error below the other pairs' and, at the
//!   coarsest resolution, its mean front lead below -[`FRONT_MARGIN_M`]
//!   (behind the experiment: a viscous flow).
//! - *Pressure of order 1e6 Pa*: the largest particle |p| near the walls or
//!   on the surface, over the reading's cases and times, within half a
//!   decade of 1e6 Pa (10^5.5 to 10^6.5 Pa).
//! - *A reduced c0 collapses*: of the cases whose twin at the highest c0
//!   (every other parameter equal) finished, more than half failed.
//!
//! The fronts, the (1, 1) flow and the pressures are judged on the cases at
//! the paper's physical c0 = [`PHYSICAL_C0`] m/s only (a case that names no
//! c0 runs at it): the Monaghan viscosity's linear term and the pressure
//! fluctuations scale with c0, so a reduced-c0 case says nothing about
//! them. The parameters' effects are judged on every case of the reading:
//! they compare the study's cases with one another.

use super::Verdict;
use crate::boundary_pressure::{PressureExtremes, case_boundary_pressure};
use crate::study::{Case, Study};

/// Below this many percentage points a parameter barely matters.
pub const BARELY_MATTERS_POINTS: f64 = 2.0;
/// ... and below this share of the (q1, q2) pair's effect.
pub const BARELY_MATTERS_SHARE: f64 = 0.5;
/// A front lead smaller than this is neither ahead nor behind, m.
pub const FRONT_MARGIN_M: f64 = 0.01;
/// The paper's pressure oscillations, Pa.
pub const PAPER_PRESSURE_PA: f64 = 1e6;
/// How far from [`PAPER_PRESSURE_PA`] is still "of that order", decades.
pub const PRESSURE_ORDER_DECADES: f64 = 0.5;

/// The paper's speed of sound (the solver's default), m/s.
pub const PHYSICAL_C0: f64 = 1484.0;

/// The parameters whose effect the paper says is small, with their names.
pub const SMALL_EFFECT_PARAMS: [&str; 3] = ["eos", "h", "wall_scale"];

/// What a claim needs and the study lacks.
#[derive(Debug, Clone, PartialEq)]
pub enum Missing {
    /// No finished case of the reading.
    Cases,
    /// The parameter takes one value only.
    Fixed(&'static str),
    /// No case has both a simulated and an experimental front.
    Fronts,
    /// No pair of finished cases differs only in resolution.
    ResolutionTwins,
    /// No (1, 1) case, or no case of another pair.
    UnitPair,
    /// No case has particle pressures in its metrics.
    Pressures,
    /// No two cases differ only in c0 with the faster one finished.
    C0Twins,
    /// No case runs at the physical c0.
    PhysicalC0,
}

/// One (q1, q2) pair's fronts against the experiment's.
#[derive(Debug, Clone, PartialEq)]
pub struct PairLead {
    /// The pair, as "(q1, q2)".
    pub pair: String,
    /// Mean over the pair's cases of their mean front lead, m.
    pub lead_m: f64,
    /// Cases with a lead.
    pub cases: usize,
}

/// The numbers of one claim under one reading.
#[derive(Debug, Clone, PartialEq)]
pub enum Evidence {
    /// The claim cannot be judged.
    Lacking(Missing),
    /// The fronts against the experiment's, per (q1, q2) pair (the paper
    /// finds them ahead "for all studied cases").
    FrontLead(Vec<PairLead>),
    /// The pair's effect beside the others'.
    Dominance {
        /// The (q1, q2) pair's effect, percentage points.
        pair_points: f64,
        /// Each other varying parameter's effect, percentage points.
        others: Vec<(&'static str, f64)>,
    },
    /// One parameter's effect.
    Effect {
        /// The parameter.
        param: &'static str,
        /// Its effect, percentage points.
        points: f64,
        /// The (q1, q2) pair's, when the pair varies.
        pair_points: Option<f64>,
    },
    /// Coarsest against finest resolution over cases differing only there.
    Resolution {
        /// The coarsest `res`.
        coarse: String,
        /// The finest `res`.
        fine: String,
        /// Mean error at the coarsest (fraction).
        coarse_error: f64,
        /// Mean error at the finest (fraction).
        fine_error: f64,
        /// Pairs of cases compared.
        twins: usize,
    },
    /// (1, 1) against the other pairs.
    UnitPair {
        /// Mean error of the (1, 1) cases (fraction).
        unit_error: f64,
        /// Mean error of the other pairs' cases (fraction).
        other_error: f64,
        /// The coarsest `res`.
        coarse: String,
        /// The (1, 1) cases' mean front lead there, m (none without fronts).
        coarse_lead_m: Option<f64>,
    },
    /// The largest particle pressures.
    Pressure {
        /// Near the walls.
        wall: Option<PressureExtremes>,
        /// On the free surface.
        surface: Option<PressureExtremes>,
        /// Cases with pressures.
        cases: usize,
    },
    /// Reduced-c0 cases against their twin at the highest c0.
    Collapse {
        /// Reduced-c0 cases that failed.
        failed: usize,
        /// Reduced-c0 cases whose twin at the highest c0 finished.
        twins: usize,
    },
}

impl Evidence {
    /// The verdict these numbers give (thresholds in the module docs).
    pub fn verdict(&self) -> Verdict {
        let judged = |reproduced: bool| match reproduced {
            true => Verdict::Reproduced,
            false => Verdict::NotReproduced,
        };
        match self {
            Evidence::Lacking(_) => Verdict::NotJudged,
            Evidence::FrontLead(pairs) => {
                judged(!pairs.is_empty() && pairs.iter().all(|p| p.lead_m > FRONT_MARGIN_M))
            }
            Evidence::Dominance {
                pair_points,
                others,
            } => judged(others.iter().all(|(_, p)| pair_points > p)),
            Evidence::Effect {
                points,
                pair_points,
                ..
            } => judged(barely_matters(*points, *pair_points)),
            Evidence::Resolution {
                coarse_error,
                fine_error,
                ..
            } => judged(fine_error > coarse_error),
            Evidence::UnitPair {
                unit_error,
                other_error,
                coarse_lead_m,
                ..
            } => judged(
                unit_error < other_error && coarse_lead_m.is_some_and(|l| l < -FRONT_MARGIN_M),
            ),
            Evidence::Pressure { wall, surface, .. } => {
                let largest =
                    PressureExtremes::max(*wall, *surface).map_or(0.0, |e| e.largest_abs_pa);
                let decades = (largest.log10() - PAPER_PRESSURE_PA.log10()).abs();
                judged(decades <= PRESSURE_ORDER_DECADES)
            }
            Evidence::Collapse { failed, twins } => judged(2 * failed > *twins),
        }
    }
}

/// Does an effect of `points` barely matter beside the pair's?
fn barely_matters(points: f64, pair_points: Option<f64>) -> bool {
    points < BARELY_MATTERS_POINTS
        && pair_points.is_none_or(|pair| points < BARELY_MATTERS_SHARE * pair)
}

/// The cases of one reading.
pub struct Reading<'s> {
    /// The study, for its experiment's fronts.
    study: &'s Study,
    /// Every case of the reading, failed ones included.
    cases: Vec<&'s Case>,
}

impl<'s> Reading<'s> {
    /// The cases of `study` that read (q1, q2) as `reading`.
    pub fn new(study: &'s Study, reading: &str) -> Self {
        let cases = study
            .cases
            .iter()
            .filter(|c| c.reading() == reading)
            .collect();
        Self { study, cases }
    }

    /// The cases of the reading at the physical c0 (none when no case is).
    pub fn at_physical_c0(&self) -> Option<Self> {
        let physical = |c: &Case| {
            let c0 = c.param("c0");
            c0.is_empty() || c0.parse::<f64>().is_ok_and(|v| v == PHYSICAL_C0)
        };
        let cases: Vec<&Case> = self.cases.iter().copied().filter(|c| physical(c)).collect();
        (!cases.is_empty()).then_some(Self {
            study: self.study,
            cases,
        })
    }

    fn finished(&self) -> impl Iterator<Item = &'s Case> + '_ {
        self.cases
            .iter()
            .copied()
            .filter(|c| c.mean_error().is_some())
    }

    /// The effect of the grouping `key` on the mean error, percentage
    /// points; none with fewer than two groups.
    fn effect(&self, key: impl Fn(&Case) -> String) -> Option<f64> {
        let mut groups: Vec<(String, Vec<f64>)> = Vec::new();
        for case in self.finished() {
            let (k, e) = (key(case), case.mean_error().unwrap_or_default());
            match groups.iter_mut().find(|(g, _)| *g == k) {
                Some((_, errors)) => errors.push(e),
                None => groups.push((k, vec![e])),
            }
        }
        if groups.len() < 2 {
            return None;
        }
        let means = groups
            .iter()
            .map(|(_, e)| e.iter().sum::<f64>() / e.len() as f64);
        let (low, high) = means.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), m| {
            (l.min(m), h.max(m))
        });
        Some(100.0 * (high - low))
    }

    fn pair_effect(&self) -> Option<f64> {
        self.effect(q_pair)
    }

    /// The mean front lead of `case` over the times where it and the
    /// experiment both have a front, m.
    fn front_lead(&self, case: &Case) -> Option<f64> {
        let experiment = self.study.experiment_fronts();
        let metrics_front = |k: usize| {
            let t = case.metrics.as_ref()?.per_time.get(k)?;
            t.front_exp
        };
        let leads: Vec<f64> = case
            .row
            .t_exp
            .iter()
            .zip(&case.row.fronts)
            .enumerate()
            .filter(|(_, (_, x))| x.is_finite())
            .filter_map(|(k, (&t, &x))| {
                let exp = metrics_front(k).or_else(|| {
                    experiment
                        .iter()
                        .find(|(te, _)| (te - t).abs() < 1e-6)
                        .map(|p| p.1)
                })?;
                Some(x - exp)
            })
            .collect();
        mean(&leads)
    }

    /// Fronts ahead of the experiment, each (q1, q2) pair on its own: a
    /// mean over the pairs would let a fast pair hide a slow one.
    pub fn fronts_ahead(&self) -> Evidence {
        let mut by_pair: Vec<(String, Vec<f64>)> = Vec::new();
        for (case, lead) in self
            .finished()
            .filter_map(|c| Some((c, self.front_lead(c)?)))
        {
            let pair = q_pair(case);
            match by_pair.iter_mut().find(|(p, _)| *p == pair) {
                Some((_, leads)) => leads.push(lead),
                None => by_pair.push((pair, vec![lead])),
            }
        }
        by_pair.sort_by(|a, b| a.0.cmp(&b.0));
        let pairs: Vec<PairLead> = by_pair
            .into_iter()
            .filter_map(|(pair, leads)| {
                Some(PairLead {
                    lead_m: mean(&leads)?,
                    cases: leads.len(),
                    pair,
                })
            })
            .collect();
        match pairs.is_empty() {
            true => Evidence::Lacking(Missing::Fronts),
            false => Evidence::FrontLead(pairs),
        }
    }

    /// The (q1, q2) pair's effect beside the others'.
    pub fn viscosity_dominates(&self) -> Evidence {
        let Some(pair_points) = self.pair_effect() else {
            return Evidence::Lacking(self.lacking("q1/q2"));
        };
        let others: Vec<(&'static str, f64)> = SMALL_EFFECT_PARAMS
            .iter()
            .filter_map(|&p| Some((p, self.effect(|c| c.param(p))?)))
            .collect();
        match others.is_empty() {
            true => Evidence::Lacking(Missing::Fixed("eos, h and wall_scale")),
            false => Evidence::Dominance {
                pair_points,
                others,
            },
        }
    }

    /// The effect of `param` (one of [`SMALL_EFFECT_PARAMS`]).
    pub fn barely_matters(&self, param: &'static str) -> Evidence {
        match self.effect(|c| c.param(param)) {
            Some(points) => Evidence::Effect {
                param,
                points,
                pair_points: self.pair_effect(),
            },
            None => Evidence::Lacking(self.lacking(param)),
        }
    }

    /// No finished case, or `param` fixed.
    fn lacking(&self, param: &'static str) -> Missing {
        match self.finished().next() {
            None => Missing::Cases,
            Some(_) => Missing::Fixed(param),
        }
    }

    /// The values of `param` among the finished cases, ascending numbers.
    fn numeric_values(&self, param: &str) -> Vec<(f64, String)> {
        let mut values: Vec<(f64, String)> = self
            .finished()
            .filter_map(|c| {
                let text = c.param(param);
                Some((text.parse().ok()?, text))
            })
            .collect();
        values.sort_by(|a, b| a.0.total_cmp(&b.0));
        values.dedup_by(|a, b| a.1 == b.1);
        values
    }

    /// Finer resolution, higher mean error.
    pub fn finer_is_worse(&self) -> Evidence {
        let res = self.numeric_values(RESOLUTION);
        let (Some((_, coarse)), Some((_, fine))) = (res.first(), res.last()) else {
            return Evidence::Lacking(self.lacking(RESOLUTION));
        };
        if coarse == fine {
            return Evidence::Lacking(Missing::Fixed(RESOLUTION));
        }
        let twins = self.twins(RESOLUTION, coarse, fine);
        let errors = |pick: fn(&(&'s Case, &'s Case)) -> &'s Case| {
            mean(
                &twins
                    .iter()
                    .filter_map(|t| pick(t).mean_error())
                    .collect::<Vec<_>>(),
            )
        };
        match (errors(|t| t.0), errors(|t| t.1)) {
            (Some(coarse_error), Some(fine_error)) => Evidence::Resolution {
                coarse: coarse.clone(),
                fine: fine.clone(),
                coarse_error,
                fine_error,
                twins: twins.len(),
            },
            _ => Evidence::Lacking(Missing::ResolutionTwins),
        }
    }

    /// The cases of the reading with `param` = `a` and their twin with
    /// `param` = `b` (every other parameter equal); `finished` limits the
    /// first ones to finished cases.
    fn twins_of(&self, param: &str, a: &str, b: &str, finished: bool) -> Vec<(&'s Case, &'s Case)> {
        let others: Vec<&str> = self
            .study
            .axes
            .iter()
            .map(|x| x.name.as_str())
            .filter(|n| *n != param)
            .collect();
        let pool = || self.cases.iter().copied();
        pool()
            .filter(|c| c.param(param) == a && (!finished || c.mean_error().is_some()))
            .filter_map(|ca| {
                pool()
                    .filter(|c| c.mean_error().is_some())
                    .find(|cb| {
                        cb.param(param) == b && others.iter().all(|n| cb.param(n) == ca.param(n))
                    })
                    .map(|cb| (ca, cb))
            })
            .collect()
    }

    fn twins(&self, param: &str, a: &str, b: &str) -> Vec<(&'s Case, &'s Case)> {
        self.twins_of(param, a, b, true)
    }

    /// (1, 1): lower mean error, and behind the experiment at the coarsest
    /// resolution.
    pub fn unit_pair_is_viscous(&self) -> Evidence {
        let is_unit = |c: &Case| q_pair(c) == UNIT_PAIR;
        let errors = |unit: bool| {
            let e: Vec<f64> = self
                .finished()
                .filter(|c| is_unit(c) == unit)
                .filter_map(Case::mean_error)
                .collect();
            mean(&e)
        };
        let (Some(unit_error), Some(other_error)) = (errors(true), errors(false)) else {
            return Evidence::Lacking(Missing::UnitPair);
        };
        let coarse = self
            .numeric_values(RESOLUTION)
            .first()
            .map(|v| v.1.clone())
            .unwrap_or_default();
        let leads: Vec<f64> = self
            .finished()
            .filter(|c| is_unit(c) && c.param(RESOLUTION) == coarse)
            .filter_map(|c| self.front_lead(c))
            .collect();
        Evidence::UnitPair {
            unit_error,
            other_error,
            coarse,
            coarse_lead_m: mean(&leads),
        }
    }

    /// The largest particle pressures near walls and on the surface.
    pub fn pressure_order(&self) -> Evidence {
        let cases: Vec<_> = self
            .cases
            .iter()
            .filter_map(|c| case_boundary_pressure(c))
            .collect();
        if cases.is_empty() {
            return Evidence::Lacking(Missing::Pressures);
        }
        let fold = |pick: fn(
            &crate::boundary_pressure::CaseBoundaryPressure,
        ) -> Option<PressureExtremes>| {
            cases.iter().map(pick).fold(None, PressureExtremes::max)
        };
        Evidence::Pressure {
            wall: fold(|c| c.wall),
            surface: fold(|c| c.surface),
            cases: cases.len(),
        }
    }

    /// A reduced c0 collapses: the cases below the highest c0 whose twin
    /// at it finished, and how many of them failed.
    pub fn reduced_c0_collapses(&self) -> Evidence {
        let mut speeds: Vec<(f64, String)> = self
            .cases
            .iter()
            .filter_map(|c| {
                let text = c.param("c0");
                Some((text.parse().ok()?, text))
            })
            .collect();
        speeds.sort_by(|a, b| a.0.total_cmp(&b.0));
        speeds.dedup_by(|a, b| a.1 == b.1);
        let Some((_, fastest)) = speeds.last() else {
            return Evidence::Lacking(Missing::C0Twins);
        };
        let twins: Vec<(&Case, &Case)> = speeds[..speeds.len() - 1]
            .iter()
            .flat_map(|(_, slow)| self.twins_of("c0", slow, fastest, false))
            .collect();
        if twins.is_empty() {
            return Evidence::Lacking(Missing::C0Twins);
        }
        Evidence::Collapse {
            failed: twins.iter().filter(|(slow, _)| !slow.row.is_ok()).count(),
            twins: twins.len(),
        }
    }
}

/// The resolution parameter.
const RESOLUTION: &str = crate::study::RESOLUTION_PARAM;
/// The (q1, q2) pair the paper finds viscous, as [`q_pair`] writes it.
const UNIT_PAIR: &str = "(1, 1)";

/// A case's (q1, q2) as `(q1, q2)` in short numbers: `(1, 1)`, `(0.1, 0)`.
pub fn q_pair(case: &Case) -> String {
    let short = |name: &str| {
        case.row
            .params
            .get(name)
            .map(crate::study::short_value)
            .unwrap_or_default()
    };
    format!("({}, {})", short("q1"), short("q2"))
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pressure(largest_abs_pa: f64) -> Evidence {
        let extremes = PressureExtremes {
            largest_abs_pa,
            largest_rms_pa: 0.0,
        };
        Evidence::Pressure {
            wall: Some(extremes),
            surface: None,
            cases: 1,
        }
    }

    /// 1.9 points barely matter alone and beside a 4-point pair (half: 2),
    /// not beside a 3-point pair (half: 1.5); 2.0 points never do.
    #[test]
    fn barely_matters_is_absolute_and_relative_to_the_pair() {
        assert!(barely_matters(1.9, None));
        assert!(barely_matters(1.9, Some(4.0)));
        assert!(!barely_matters(1.9, Some(3.0)));
        assert!(!barely_matters(2.0, None));
    }

    /// Half a decade around 1e6 Pa: 10^5.5 = 3.16e5 to 10^6.5 = 3.16e6.
    #[test]
    fn pressures_of_order_1e6_lie_within_half_a_decade() {
        assert_eq!(pressure(4e5).verdict(), Verdict::Reproduced);
        assert_eq!(pressure(3e6).verdict(), Verdict::Reproduced);
        assert_eq!(pressure(3e5).verdict(), Verdict::NotReproduced);
        assert_eq!(pressure(4e6).verdict(), Verdict::NotReproduced);
    }

    /// A lead must exceed the 1 cm margin to be ahead, for every pair; 2 of
    /// 3 reduced cases failing is a collapse, 1 of 2 is not.
    #[test]
    fn fronts_and_collapses_need_more_than_the_margin() {
        let pair = |pair: &str, lead_m| PairLead {
            pair: pair.to_owned(),
            lead_m,
            cases: 1,
        };
        let lead = |pairs| Evidence::FrontLead(pairs).verdict();
        assert_eq!(lead(vec![pair("(0.1, 0)", 0.011)]), Verdict::Reproduced);
        assert_eq!(lead(vec![pair("(0.1, 0)", 0.009)]), Verdict::NotReproduced);
        // Every pair must be ahead: a fast pair does not hide a slow one.
        let mixed = vec![pair("(0.1, 0)", 0.30), pair("(1, 1)", -0.05)];
        assert_eq!(lead(mixed), Verdict::NotReproduced);
        let collapse = |failed, twins| Evidence::Collapse { failed, twins }.verdict();
        assert_eq!(collapse(2, 3), Verdict::Reproduced);
        assert_eq!(collapse(1, 2), Verdict::NotReproduced);
        assert_eq!(
            Evidence::Lacking(Missing::C0Twins).verdict(),
            Verdict::NotJudged
        );
    }
}
