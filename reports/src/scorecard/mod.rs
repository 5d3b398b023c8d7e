//! The paper scorecard: one row per claim of the paper, with the paper's
//! statement, what this study's numbers say under each reading of (q1, q2)
//! (`q_convention`: Eq. (13) as printed, or LS-DYNA's order) and a verdict.
//! [`analysis`] computes the numbers and the verdict of each reading (its
//! module docs define the thresholds); [`wording`] phrases them.
//!
//! A row's verdict: `reproduced` when some reading reproduces the claim
//! (`ours` names which), `not reproduced` when every reading that could
//! judge it does not, `not judged` when none could (`ours` says what the
//! study lacks).

pub mod analysis;
mod wording;

use serde::Serialize;

use crate::study::Study;
use analysis::{Evidence, Missing, Reading};

/// What the study's numbers say about a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Verdict {
    /// The numbers agree with the claim.
    #[serde(rename = "reproduced")]
    Reproduced,
    /// The numbers contradict it.
    #[serde(rename = "not reproduced")]
    NotReproduced,
    /// The study lacks the cases to judge it.
    #[serde(rename = "not judged")]
    NotJudged,
}

impl Verdict {
    /// The verdict as the page and `figures.json` write it.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "not reproduced",
            Verdict::NotJudged => "not judged",
        }
    }

    /// The row's verdict from its readings' (see the module docs).
    fn combined(verdicts: &[Verdict]) -> Verdict {
        if verdicts.contains(&Verdict::Reproduced) {
            Verdict::Reproduced
        } else if verdicts.contains(&Verdict::NotReproduced) {
            Verdict::NotReproduced
        } else {
            Verdict::NotJudged
        }
    }
}

/// The claims of the paper the scorecard judges, in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Claim {
    /// The simulated fronts run ahead of the experiment's.
    FrontsAhead,
    /// The artificial viscosity coefficients matter most.
    ViscosityDominates,
    /// The equation of state barely matters.
    EosBarelyMatters,
    /// The smoothing-length mode barely matters.
    HModeBarelyMatters,
    /// The wall scaling barely matters.
    WallScaleBarelyMatters,
    /// A finer resolution gives a higher mean error.
    FinerIsWorse,
    /// (1, 1) gives a lower mean error and a viscous flow at coarse resolution.
    UnitPairViscous,
    /// Pressure oscillations of order 1e6 Pa near walls and the surface.
    PressureOscillations,
    /// A reduced speed of sound makes the simulation collapse.
    ReducedC0Collapses,
}

impl Claim {
    /// Every claim, in the scorecard's order.
    pub const ALL: [Claim; 9] = [
        Claim::FrontsAhead,
        Claim::ViscosityDominates,
        Claim::EosBarelyMatters,
        Claim::HModeBarelyMatters,
        Claim::WallScaleBarelyMatters,
        Claim::FinerIsWorse,
        Claim::UnitPairViscous,
        Claim::PressureOscillations,
        Claim::ReducedC0Collapses,
    ];

    /// The numbers of this claim under `reading`.
    pub fn evidence(self, reading: &Reading) -> Evidence {
        let physical = || reading.at_physical_c0();
        let lacking = || Evidence::Lacking(Missing::PhysicalC0);
        match self {
            Claim::FrontsAhead => physical().map_or_else(lacking, |r| r.fronts_ahead()),
            Claim::ViscosityDominates => reading.viscosity_dominates(),
            Claim::EosBarelyMatters => reading.barely_matters("eos"),
            Claim::HModeBarelyMatters => reading.barely_matters("h"),
            Claim::WallScaleBarelyMatters => reading.barely_matters("wall_scale"),
            Claim::FinerIsWorse => reading.finer_is_worse(),
            Claim::UnitPairViscous => physical().map_or_else(lacking, |r| r.unit_pair_is_viscous()),
            Claim::PressureOscillations => physical().map_or_else(lacking, |r| r.pressure_order()),
            Claim::ReducedC0Collapses => reading.reduced_c0_collapses(),
        }
    }
}

/// One claim under one reading.
#[derive(Debug, Clone, Serialize)]
pub struct ReadingVerdict {
    /// The `q_convention` value.
    pub reading: String,
    /// What the numbers say.
    pub ours: String,
    /// Their verdict.
    pub verdict: Verdict,
}

/// One row of the scorecard: `figures.json` `paper_scorecard`.
#[derive(Debug, Clone, Serialize)]
pub struct ScorecardRow {
    /// The claim, in a few words.
    pub claim: String,
    /// What the paper says.
    pub paper: String,
    /// What this study's numbers say, under each reading.
    pub ours: String,
    /// `reproduced`, `not reproduced` or `not judged`.
    pub verdict: Verdict,
    /// Each reading's own verdict.
    pub readings: Vec<ReadingVerdict>,
}

/// The scorecard of `study`: one row per [`Claim`].
pub fn paper_scorecard(study: &Study) -> Vec<ScorecardRow> {
    let readings: Vec<(String, Reading)> = study
        .readings()
        .into_iter()
        .map(|r| {
            let reading = Reading::new(study, &r);
            (r, reading)
        })
        .collect();
    let several = readings.len() > 1;
    Claim::ALL
        .iter()
        .map(|&claim| {
            let per_reading: Vec<ReadingVerdict> = readings
                .iter()
                .map(|(name, reading)| {
                    let evidence = claim.evidence(reading);
                    ReadingVerdict {
                        reading: name.clone(),
                        ours: wording::ours(&evidence),
                        verdict: evidence.verdict(),
                    }
                })
                .collect();
            let verdicts: Vec<Verdict> = per_reading.iter().map(|r| r.verdict).collect();
            ScorecardRow {
                claim: wording::claim(claim).to_owned(),
                paper: wording::paper(claim).to_owned(),
                ours: wording::combined_ours(&per_reading, several),
                verdict: Verdict::combined(&verdicts),
                readings: per_reading,
            }
        })
        .collect()
}

/// The thresholds of the verdicts, for the page.
pub fn thresholds_text() -> String {
    wording::thresholds()
}
