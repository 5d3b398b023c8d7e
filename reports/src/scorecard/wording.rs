//! The scorecard's text: each claim in a few words, the paper's statement,
//! and "ours" phrased from the numbers of [`super::analysis`].

use super::analysis::{
    BARELY_MATTERS_POINTS, BARELY_MATTERS_SHARE, Evidence, FRONT_MARGIN_M, Missing, PHYSICAL_C0,
    PRESSURE_ORDER_DECADES,
};
use super::{Claim, ReadingVerdict};
use crate::boundary_pressure::PressureExtremes;

/// The claim in a few words.
pub(super) fn claim(claim: Claim) -> &'static str {
    match claim {
        Claim::FrontsAhead => "Fronts ahead of the experiment",
        Claim::ViscosityDominates => "Artificial viscosity coefficients dominate",
        Claim::EosBarelyMatters => "EOS barely matters",
        Claim::HModeBarelyMatters => "Smoothing-length mode barely matters",
        Claim::WallScaleBarelyMatters => "Wall scaling barely matters",
        Claim::FinerIsWorse => "Finer resolution gives a higher mean error",
        Claim::UnitPairViscous => {
            "(1, 1) gives a lower mean error and a viscous flow at coarse resolution"
        }
        Claim::PressureOscillations => {
            "Pressure oscillations of order 1e6 Pa near walls and the free surface"
        }
        Claim::ReducedC0Collapses => "A reduced speed of sound collapses",
    }
}

/// What the paper says.
pub(super) fn paper(claim: Claim) -> &'static str {
    match claim {
        Claim::FrontsAhead => {
            "At the physical c0 = 1484 m/s the simulated wave front is ahead of the experiment's, \"evident for all studied cases\" (Figure 3)."
        }
        Claim::ViscosityDominates => {
            "The artificial viscosity coefficients (q1, q2) and the resolution change the mean error most (Figure 9)."
        }
        Claim::EosBarelyMatters => "The three equations of state give nearly the same mean error.",
        Claim::HModeBarelyMatters => {
            "Static and dynamic smoothing length give nearly the same mean error."
        }
        Claim::WallScaleBarelyMatters => "The wall segment scaling hardly changes the mean error.",
        Claim::FinerIsWorse => {
            "The finest resolution (L_CD/10) scores the highest mean error (Figure 9), against expectation."
        }
        Claim::UnitPairViscous => {
            "(q1, q2) = (1, 1) scores lower than (0.1, 0), its flow viscous (slow) at coarse resolution."
        }
        Claim::PressureOscillations => {
            "Particle pressures oscillate by about +-1e6 Pa, especially near the walls and the free surface."
        }
        Claim::ReducedC0Collapses => {
            "With a reduced speed of sound, c0 = 10 (g H_ref)^1/2 = 12.1 m/s, the particles collapse (severe contact instabilities)."
        }
    }
}

fn points(p: f64) -> String {
    format!("{p:.1} points")
}

fn percent(e: f64) -> String {
    format!("{:.1} %", 100.0 * e)
}

fn cm(m: f64) -> String {
    format!("{:.1} cm", 100.0 * m)
}

fn pascal(p: f64) -> String {
    format!("{p:.2e} Pa")
}

/// `4.0 cm ahead of`, `2.0 cm behind`, `level with` the experiment.
fn lead_text(lead: f64) -> String {
    if lead > FRONT_MARGIN_M {
        format!("{} ahead of the experiment", cm(lead))
    } else if lead < -FRONT_MARGIN_M {
        format!("{} behind the experiment", cm(-lead))
    } else {
        format!("level with the experiment ({} lead)", cm(lead))
    }
}

/// What the study lacks, as the end of "not judged: ...".
fn missing(what: &Missing) -> String {
    match what {
        Missing::Cases => "no finished case".to_owned(),
        Missing::Fixed(param) => format!("{param} takes one value only in this study"),
        Missing::Fronts => "no case has both a simulated and an experimental front".to_owned(),
        Missing::ResolutionTwins => "no two finished cases differ only in resolution".to_owned(),
        Missing::UnitPair => "the study lacks a (1, 1) case or a case of another (q1, q2)".to_owned(),
        Missing::Pressures => "no case has particle pressures near walls and the surface in its metrics (post-processed before they were recorded?)".to_owned(),
        Missing::PhysicalC0 => format!("no case of this reading runs at the paper's physical c0 = {PHYSICAL_C0} m/s, where the claim was made"),
        Missing::C0Twins => "no two cases of this reading differ only in c0 with the faster one finished".to_owned(),
    }
}

/// One reading's numbers as a sentence.
pub(super) fn ours(evidence: &Evidence) -> String {
    match evidence {
        Evidence::Lacking(what) => format!("Not judged: {}.", missing(what)),
        Evidence::FrontLead(pairs) => {
            let each: Vec<String> = pairs
                .iter()
                .map(|p| format!("{} {} over {} cases", p.pair, lead_text(p.lead_m), p.cases))
                .collect();
            format!("Mean front: {}.", each.join("; "))
        }
        Evidence::Dominance {
            pair_points,
            others,
        } => {
            let others: Vec<String> = others
                .iter()
                .map(|(p, v)| format!("{p} {}", points(*v)))
                .collect();
            format!(
                "Spread of the group mean errors: (q1, q2) {}, against {}.",
                points(*pair_points),
                others.join(", ")
            )
        }
        Evidence::Effect {
            param,
            points: p,
            pair_points,
        } => {
            let pair = pair_points.map_or(String::new(), |q| format!(" ((q1, q2): {})", points(q)));
            format!(
                "Spread of the group mean errors over {param}: {}{pair}.",
                points(*p)
            )
        }
        Evidence::Resolution {
            coarse,
            fine,
            coarse_error,
            fine_error,
            twins,
        } => format!(
            "Over {twins} pairs differing only in resolution: res {coarse} {}, res {fine} {}.",
            percent(*coarse_error),
            percent(*fine_error)
        ),
        Evidence::UnitPair {
            unit_error,
            other_error,
            coarse,
            coarse_lead_m,
        } => format!(
            "(1, 1) {} against {} for the other pairs; at res {coarse} its front is {}.",
            percent(*unit_error),
            percent(*other_error),
            coarse_lead_m.map_or("unknown (no fronts)".to_owned(), lead_text)
        ),
        Evidence::Pressure {
            wall,
            surface,
            cases,
        } => format!(
            "Over {cases} cases: near walls {}; on the surface {}.",
            extremes(wall),
            extremes(surface)
        ),
        Evidence::Collapse { failed, twins } => format!(
            "{failed} of {twins} cases at a reduced c0 failed where their twin at the highest c0 finished."
        ),
    }
}

/// `largest |p| 1.20e6 Pa, largest rms about hydrostatic 3.00e5 Pa`.
fn extremes(e: &Option<PressureExtremes>) -> String {
    match e {
        Some(e) => format!(
            "largest |p| {}, largest rms about hydrostatic {}",
            pascal(e.largest_abs_pa),
            pascal(e.largest_rms_pa)
        ),
        None => "no particles".to_owned(),
    }
}

/// The row's "ours": the one reading's sentence, or each reading's,
/// prefixed by its name and verdict.
pub(super) fn combined_ours(readings: &[ReadingVerdict], several: bool) -> String {
    if !several {
        return readings.first().map(|r| r.ours.clone()).unwrap_or_default();
    }
    readings
        .iter()
        .map(|r| format!("{} ({}): {}", r.reading, r.verdict.text(), r.ours))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The thresholds of the verdicts, for the page.
pub(super) fn thresholds() -> String {
    format!(
        "How the verdicts are reached, under each reading of (q1, q2) separately: a parameter's effect is the spread (largest minus smallest) of the mean errors of the groups of finished cases sharing each of its values. It barely matters when that spread is below {BARELY_MATTERS_POINTS} percentage points and below {:.0} % of the (q1, q2) spread (when the pair varies); (q1, q2) dominates when its spread exceeds those of EOS, h mode and wall scaling that vary. Fronts are ahead when, for every (q1, q2) pair, the mean front lead of its cases exceeds {} (the front's own threshold; the paper finds the fronts ahead \"for all studied cases\"). Finer resolution is worse when, over pairs of cases differing only in resolution, the finest scores above the coarsest. (1, 1) must score below the other pairs and lag the experiment by more than {} at the coarsest resolution. Pressures are of order 1e6 Pa when the largest particle |p| near walls or on the surface lies within {PRESSURE_ORDER_DECADES} decades of it. Fronts, the (1, 1) flow and the pressures are judged on the cases at the physical c0 = {PHYSICAL_C0} m/s only (the viscosity and the pressure fluctuations scale with c0). A reduced c0 collapses when more than half of the cases whose twin at the highest c0 finished failed. A row is reproduced when some reading reproduces it.",
        100.0 * BARELY_MATTERS_SHARE,
        cm(FRONT_MARGIN_M),
        cm(FRONT_MARGIN_M)
    )
}
