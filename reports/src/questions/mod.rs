//! The paper's open questions, answered from the study's numbers:
//! does DBC remove the front-ahead tendency of the penalty walls, does the
//! `modern` preset beat every configuration of the paper, and how does the
//! pressure noise change with c0, density diffusion and the Shepard
//! filter. [`analysis`] computes the comparisons, [`wording`] phrases each
//! sentence from one of them; a comparison without the cases it needs
//! says so.
//!
//! Like is compared with like: a "matched pair" is two finished cases that
//! differ in one parameter only (every other parameter that varies in the
//! study, resolution included, is equal).

mod analysis;
mod wording;

pub use analysis::{case_front_shift, front_lead, front_time_shift, matched_pairs};

use serde::Serialize;

use crate::study::Study;

/// The answers: numbers for `figures.json` and sentences for the page.
#[derive(Debug, Clone, Serialize, Default)]
pub struct Answers {
    /// Penalty against DBC walls: front lead and front-based time shift.
    pub fronts: Vec<String>,
    /// The modern preset against the paper's configurations.
    pub modern: Vec<String>,
    /// The pressure noise against c0, density diffusion and Shepard.
    pub noise: Vec<String>,
    /// The best mean error of the study, beside the paper's.
    pub best: Vec<String>,
}

/// Answers the open questions from `study`.
pub fn answer(study: &Study) -> Answers {
    Answers {
        fronts: wording::fronts_answer(study),
        modern: wording::modern_answer(study),
        noise: wording::noise_answer(study),
        best: wording::best_answer(study),
    }
}
