//! The paper's figures, redrawn for a study, one module per figure family:
//! each function turns the study into a [`Figure`](crate::plot::Figure)
//! description (and, for Figure 9, the numbers behind it);
//! `crate::plot::render` draws them.

mod mean_error;
mod pressure;
mod profiles;
mod resolution;
mod time_series;
mod velocity_field;

pub use mean_error::{
    MeanErrorBar, MeanErrorGroup, MeanErrorNumbers, fig9_axes, fig9_figure, fig9_numbers,
    same_grouping,
};
pub use pressure::{noise_figure, probe_figure};
pub use profiles::{case_figure, profile_figure, surface_figures};
pub use resolution::convergence_figures;
pub use time_series::{error_time_figure, front_time_figure, reading_front_figures};
pub use velocity_field::field_figure;

use serde::Serialize;

use crate::plot::Figure;
use crate::study::{RESOLUTION_PARAM, Study};

/// Grey of the experiment, as in the paper's Figures 5-8.
const EXPERIMENT_GREY: plotters::style::RGBColor = plotters::style::RGBColor(120, 120, 120);
/// Red of the experimental points and dummy nodes in the paper's Figure 3.
const PAPER_RED: plotters::style::RGBColor = plotters::style::RGBColor(220, 30, 30);
/// Blue of the streamlines in the paper's Figure 3.
const PAPER_BLUE: plotters::style::RGBColor = plotters::style::RGBColor(30, 80, 220);

/// What a figure shows, for `figures.json` and the page.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FigureKind {
    /// Figure 9: mean error per EOS x viscosity pair.
    MeanError,
    /// Figures 5-8: free surfaces over the experiment.
    Surfaces,
    /// Figure 3: the |v| field and the streamlines.
    Field,
    /// Error against time.
    ErrorTime,
    /// Front position against time.
    FrontTime,
    /// One case's surfaces.
    Case,
    /// Mean error and front position against d0.
    Convergence,
    /// Pressure at the probe against time.
    PressureProbe,
    /// The pressure noise measure per case.
    PressureNoise,
}

/// A figure ready to draw, with what the page says about it.
#[derive(Debug, Clone)]
pub struct BuiltFigure {
    /// The drawing.
    pub figure: Figure,
    /// What it shows.
    pub kind: FigureKind,
    /// The case it belongs to, for per-case figures.
    pub case_id: Option<String>,
    /// A sentence under the figure.
    pub caption: String,
}

/// A file-name-safe version of `text`: ASCII letters, digits, `-`, `.`
/// and `_` are kept, any other character becomes `_`; when one did, a
/// hash of `text` follows, so that texts differing only there (case ids
/// `a<b` and `a>b`) keep their own files and anchors.
pub fn file_stem(text: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '.' | '_');
    let stem: String = text
        .chars()
        .map(|c| if safe(c) { c } else { '_' })
        .collect();
    if text.chars().all(safe) {
        stem
    } else {
        format!("{stem}-{:08x}", fnv1a(text))
    }
}

/// The 32-bit FNV-1a hash: short and the same on every machine and run.
fn fnv1a(text: &str) -> u32 {
    text.bytes().fold(0x811c_9dc5, |hash, byte| {
        (hash ^ u32::from(byte)).wrapping_mul(0x0100_0193)
    })
}

/// How a group of cases sharing `value` of parameter `axis` is named:
/// the paper's notation where it has one (`res = 4 (L_CD/4)`).
pub fn group_label(axis: &str, value: &str) -> String {
    match axis {
        "" => "all cases".to_owned(),
        RESOLUTION_PARAM => format!("res = {value} (d0 = L_CD/{value})"),
        "wall_scale" => format!("wall_scale = {value} (segments {value} d0)"),
        "h" => format!("{value} h"),
        _ => format!("{axis} = {value}"),
    }
}

/// The time caption of panel `k`: experiment and simulation clocks.
fn time_caption(study: &Study, k: usize, t_exp: f64) -> String {
    format!(
        "{}: t_exp = {t_exp:.3} s (t_sim = {:.3} s)",
        k + 1,
        t_exp - study.shift
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_are_safe_file_names() {
        assert_eq!(file_stem("case_gruneisen_q0.1-0"), "case_gruneisen_q0.1-0");
        let (a, b) = (
            file_stem("fig9_wall scale/2"),
            file_stem("fig9_wall/scale 2"),
        );
        assert!(a.starts_with("fig9_wall_scale_2-"), "{a}");
        assert_ne!(a, b, "texts that differ only in replaced characters");
        // FNV-1a of "a" by hand: (0x811c9dc5 ^ 0x61) * 0x01000193 mod 2^32.
        assert_eq!(fnv1a("a"), 0xe40c_292c);
    }

    #[test]
    fn groups_use_the_papers_names() {
        assert_eq!(group_label("res", "10"), "res = 10 (d0 = L_CD/10)");
        assert_eq!(group_label("", ""), "all cases");
        assert_eq!(group_label("c0", "20"), "c0 = 20");
    }
}
