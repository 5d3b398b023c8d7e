//! `write_report`: draws every figure of a study and writes the page and
//! `figures.json` into `STUDY_DIR/report/`.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::ReportError;
use crate::atomic::write_bytes_atomically;
use crate::boundary_pressure::{CaseBoundaryPressure, PressureExtremes, boundary_pressures};
use crate::convergence::{ConvergenceNumbers, convergence_numbers};
use crate::figures::{
    BuiltFigure, FigureKind, MeanErrorNumbers, case_figure, convergence_figures, error_time_figure,
    field_figure, fig9_axes, fig9_figure, fig9_numbers, front_time_figure, noise_figure,
    probe_figure, reading_front_figures, surface_figures,
};
use crate::floor::{InstrumentShare, instrument_shares};
use crate::html::{Drawn, Page, number, percent};
use crate::noise::{NoiseGroup, noise_groups};
use crate::plot::{FigureFiles, render};
use crate::questions::{Answers, answer};
use crate::scorecard::{ScorecardRow, paper_scorecard, thresholds_text};
use crate::study::Study;

/// Choices the user can make about the report.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// Case of Figure 3; `None`: the one with the lowest mean error.
    pub field_case: Option<String>,
    /// Reference time of Figure 3, 0-based (the page numbers them from 1);
    /// `None`: the middle one.
    pub field_time: Option<usize>,
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone, Serialize)]
pub struct ReportSummary {
    /// `STUDY_DIR/report/index.html`.
    pub index: PathBuf,
    /// `STUDY_DIR/report/figures.json`.
    pub figures_json: PathBuf,
    /// Number of figures drawn (each as PNG and SVG).
    pub figures: usize,
    /// Cases in the table.
    pub cases: usize,
    /// Cases that failed.
    pub failed: usize,
    /// The case with the lowest mean error.
    pub best_case: Option<String>,
    /// Things that could not be drawn, and why.
    pub warnings: Vec<String>,
}

/// One entry of `figures.json`.
#[derive(Debug, Serialize)]
struct FigureEntry<'a> {
    stem: &'a str,
    title: &'a str,
    kind: &'a FigureKind,
    case_id: Option<&'a str>,
    caption: &'a str,
    #[serde(flatten)]
    files: &'a FigureFiles,
}

/// `figures.json`: every figure and the numbers behind Figure 9.
#[derive(Debug, Serialize)]
struct FiguresJson<'a> {
    format_version: u32,
    best_case: Option<&'a str>,
    shift: f64,
    figures: Vec<FigureEntry<'a>>,
    figure9: &'a [MeanErrorNumbers],
    instrument_floor: &'a [InstrumentShare],
    convergence: &'a ConvergenceNumbers,
    pressure_noise: &'a [NoiseGroup],
    boundary_pressure: &'a [CaseBoundaryPressure],
    paper_scorecard: &'a [ScorecardRow],
    open_questions: &'a Answers,
    warnings: &'a [String],
}

/// Name of the report directory inside the study directory.
pub const REPORT_DIR: &str = "report";
/// Name of the figure directory inside the report directory.
const FIGURE_DIR: &str = "figures";

/// Writes the report of the study in `study_dir` with default choices.
pub fn write_report(study_dir: &Path) -> Result<ReportSummary, ReportError> {
    write_report_with(study_dir, &ReportOptions::default())
}

/// Writes `STUDY_DIR/report/index.html`, its figures (PNG and SVG, under
/// `report/figures/`) and `report/figures.json`. A figure whose inputs are
/// missing or malformed is left out and named in the summary's warnings;
/// an unreadable study table or an unknown `field_case` is an error.
pub fn write_report_with(
    study_dir: &Path,
    options: &ReportOptions,
) -> Result<ReportSummary, ReportError> {
    let mut study = Study::load(study_dir)?;
    let report_dir = study_dir.join(REPORT_DIR);
    let figure_dir = report_dir.join(FIGURE_DIR);
    fs::create_dir_all(&figure_dir).map_err(|e| ReportError::io(&figure_dir, e))?;

    let field_case = match &options.field_case {
        Some(id) => Some(
            study
                .case(id)
                .ok_or_else(|| unknown_case(&study, id))?
                .row
                .case_id
                .clone(),
        ),
        None => study.best().map(|c| c.row.case_id.clone()),
    };
    let times = study.times().len();
    if let Some(k) = options.field_time.filter(|&k| k >= times) {
        return Err(ReportError::content(
            study_dir.join("study.parquet"),
            format!(
                "there is no reference time number {}: the study has {times} (numbered 1 to {times})",
                k + 1
            ),
        ));
    }
    let field_time = options.field_time.unwrap_or(times / 2);

    let mut warnings = Vec::new();
    let numbers: Vec<MeanErrorNumbers> = fig9_axes(&study)
        .iter()
        .map(|a| fig9_numbers(&study, a))
        .collect();
    let fig9: Vec<BuiltFigure> = numbers.iter().map(|n| fig9_figure(&study, n)).collect();
    let surfaces = kept(surface_figures(&study), &mut warnings).unwrap_or_default();
    let field: Vec<BuiltFigure> = field_case
        .as_deref()
        .and_then(|id| study.case(id))
        .and_then(|case| kept(field_figure(&study, case, field_time), &mut warnings).flatten())
        .into_iter()
        .collect();
    let mut over_time = vec![error_time_figure(&study), front_time_figure(&study)];
    over_time.extend(reading_front_figures(&study));
    let convergence = convergence_numbers(&study);
    let convergence_built = convergence_figures(&study, &convergence);
    let noise = noise_groups(&study);
    let pressure_built: Vec<BuiltFigure> = kept(probe_figure(&study, &noise), &mut warnings)
        .flatten()
        .into_iter()
        .chain(noise_figure(&noise))
        .collect();
    let answers = answer(&study);
    let boundary = boundary_pressures(&study);
    let scorecard = paper_scorecard(&study);
    let per_case: Vec<BuiltFigure> = study
        .cases
        .iter()
        .filter(|c| c.row.is_ok())
        .filter_map(|c| kept(case_figure(&study, c), &mut warnings))
        .collect();

    let fig9_drawn = draw_all(&fig9, &figure_dir)?;
    let surfaces_drawn = draw_all(&surfaces, &figure_dir)?;
    let field_drawn = draw_all(&field, &figure_dir)?;
    let time_drawn = draw_all(&over_time, &figure_dir)?;
    let convergence_drawn = draw_all(&convergence_built, &figure_dir)?;
    let pressure_drawn = draw_all(&pressure_built, &figure_dir)?;
    let case_drawn = draw_all(&per_case, &figure_dir)?;

    study.warnings.extend(warnings);
    let all: Vec<&Drawn> = fig9_drawn
        .iter()
        .chain(&surfaces_drawn)
        .chain(&field_drawn)
        .chain(&time_drawn)
        .chain(&convergence_drawn)
        .chain(&pressure_drawn)
        .chain(&case_drawn)
        .collect();
    remove_stale_figures(&figure_dir, &all)?;

    let mut page = Page::new(&study);
    page.summary();
    page.section("fig9", "Which parameters matter: mean error (Figure 9)", "Mean overlap error per EOS x viscosity pair, one chart per parameter that varies in the study.");
    fig9_drawn.iter().for_each(|d| page.figure(d));
    let shares = instrument_shares(&study);
    if !shares.is_empty() {
        page.subheading("How much of each bar is the instrument's");
        page.paragraph("The metric's floor is what a perfect simulation at the cases' particle spacing would score: the experiment's own water, each profile closed down to the bed, sampled as particles on that d0 lattice and post-processed and scored like any dump (`wetbed calibrate`; `mean_error_floor` in the study table). Read every error against it.");
        page.list(
            &shares
                .iter()
                .map(InstrumentShare::sentence)
                .collect::<Vec<_>>(),
        );
    }
    page.section(
        "surfaces",
        "Free surfaces against the experiment (Figures 5-8)",
        "One panel per reference time.",
    );
    surfaces_drawn.iter().for_each(|d| page.figure(d));
    if surfaces_drawn.is_empty() {
        page.paragraph("No finished case has surface files.");
    }
    page.section(
        "field",
        "Velocity field and streamlines (Figure 3)",
        "For the chosen case and time (`wetbed report --case ID --time K` picks others).",
    );
    field_drawn.iter().for_each(|d| page.figure(d));
    if field_drawn.is_empty() {
        page.paragraph("No grid file for the chosen case and time.");
    }
    page.section(
        "time",
        "Error and front position against time",
        "When the study varies q_convention, one front figure per reading of (q1, q2) follows the one of every case.",
    );
    time_drawn.iter().for_each(|d| page.figure(d));
    page.section(
        "convergence",
        "Convergence with resolution",
        "Mean error and front position against the particle spacing d0, one line per configuration (the cases that differ only in resolution).",
    );
    convergence_drawn.iter().for_each(|d| page.figure(d));
    convergence_section_table(&mut page, &convergence);
    page.section(
        "pressure",
        "Pressure: the probe's noise and the particles near walls and the surface",
        "The paper reports pressure oscillations of about 1e6 Pa with the physical speed of sound and names density filters as the cure.",
    );
    pressure_drawn.iter().for_each(|d| page.figure(d));
    noise_section_table(&mut page, &noise);
    boundary_pressure_table(&mut page, &boundary);
    page.section(
        "scorecard",
        "Paper scorecard",
        "Each claim of the paper against this study's numbers, under each reading of (q1, q2) the study runs.",
    );
    page.paragraph(&thresholds_text());
    scorecard_table(&mut page, &scorecard);
    page.section(
        "questions",
        "Open questions",
        "The paper's open questions, answered with the numbers of this study (sentences are phrased from the computed comparisons).",
    );
    for (title, sentences) in [
        ("Does DBC remove the front-ahead tendency?", &answers.fronts),
        (
            "Does the modern preset beat every configuration of the paper?",
            &answers.modern,
        ),
        (
            "How does the pressure noise change with c0, delta-SPH and Shepard?",
            &answers.noise,
        ),
        ("Best mean error", &answers.best),
    ] {
        page.subheading(title);
        page.list(sentences);
    }
    page.section(
        "cases",
        "Cases by mean error",
        "Lowest mean error first; failed cases last, with their reason.",
    );
    page.case_table();
    for case in &study.cases {
        let own: Vec<Drawn> = case_drawn
            .iter()
            .filter(|d| d.built.case_id.as_deref() == Some(case.row.case_id.as_str()))
            .map(|d| Drawn {
                built: d.built,
                files: d.files.clone(),
            })
            .collect();
        page.case_section(case, &own);
    }
    let index = report_dir.join("index.html");
    write_bytes_atomically(&index, page.finish().as_bytes())?;

    let best_case = study.best().map(|c| c.row.case_id.clone());
    let listing = FiguresJson {
        format_version: 1,
        best_case: best_case.as_deref(),
        shift: study.shift,
        figures: all
            .iter()
            .map(|d| FigureEntry {
                stem: &d.built.figure.stem,
                title: &d.built.figure.title,
                kind: &d.built.kind,
                case_id: d.built.case_id.as_deref(),
                caption: &d.built.caption,
                files: &d.files,
            })
            .collect(),
        figure9: &numbers,
        instrument_floor: &shares,
        convergence: &convergence,
        pressure_noise: &noise,
        boundary_pressure: &boundary,
        paper_scorecard: &scorecard,
        open_questions: &answers,
        warnings: &study.warnings,
    };
    let figures_json = report_dir.join("figures.json");
    let text = serde_json::to_string_pretty(&listing).expect("figures.json is plain data");
    write_bytes_atomically(&figures_json, text.as_bytes())?;
    Ok(ReportSummary {
        index,
        figures_json,
        figures: all.len(),
        cases: study.cases.len(),
        failed: study.cases.iter().filter(|c| !c.row.is_ok()).count(),
        best_case,
        warnings: study.warnings.clone(),
    })
}

/// The convergence numbers as a table: per configuration, the mean error
/// and front per d0 and the observed orders.
fn convergence_section_table(page: &mut Page, numbers: &ConvergenceNumbers) {
    if numbers.series.is_empty() {
        page.paragraph("Not enough cases: no configuration was run at two or more resolutions.");
        return;
    }
    let rows: Vec<Vec<String>> = numbers
        .series
        .iter()
        .map(|s| {
            let list = |v: &[f64], f: &dyn Fn(f64) -> String| {
                v.iter().map(|&x| f(x)).collect::<Vec<_>>().join(", ")
            };
            vec![
                s.label.clone(),
                list(&s.d0, &|d| number(Some(1000.0 * d), 2)),
                list(&s.mean_error, &|e| percent(Some(e))),
                s.error_order.describe(),
                list(&s.front, &|x| number(Some(x), 3)),
                s.front_order.describe(),
            ]
        })
        .collect();
    page.table(
        &[
            "configuration",
            "d0 (mm)",
            "mean error (%)",
            "order (error)",
            "front (m)",
            "order (front)",
        ],
        &rows,
    );
}

/// The noise groups as a table.
fn noise_section_table(page: &mut Page, groups: &[NoiseGroup]) {
    if groups.is_empty() {
        page.paragraph("No finished case has a pressure probe (probe.csv).");
        return;
    }
    let rows: Vec<Vec<String>> = groups
        .iter()
        .map(|g| {
            vec![
                g.label.clone(),
                g.cases.len().to_string(),
                number(Some(g.mean_pa), 0),
                number(Some(g.min_pa), 0),
                number(Some(g.max_pa), 0),
            ]
        })
        .collect();
    page.table(
        &["group", "cases", "mean noise (Pa)", "min (Pa)", "max (Pa)"],
        &rows,
    );
}

/// The particle pressures near walls and on the surface, one row per
/// case: the largest |p| and rms about hydrostatic over its times.
fn boundary_pressure_table(page: &mut Page, cases: &[CaseBoundaryPressure]) {
    page.subheading("Particle pressures near walls and on the free surface");
    if cases.is_empty() {
        page.paragraph("No finished case has particle pressures in its metrics (metrics.json written before post-processing recorded them): nothing to set beside the paper's 1e6 Pa.");
        return;
    }
    page.paragraph("The fluid particles within 2 d0 of a wall or the gate, and ARC's free-surface particles, at each reference time: the largest |p| and the largest rms of p minus the hydrostatic pressure of the particle's depth over the case's times (per time in figures.json, boundary_pressure).");
    let cells = |e: Option<PressureExtremes>| match e {
        Some(e) => [
            number(Some(e.largest_abs_pa), 0),
            number(Some(e.largest_rms_pa), 0),
        ],
        None => ["no particles".to_owned(), "–".to_owned()],
    };
    let rows: Vec<Vec<String>> = cases
        .iter()
        .map(|c| {
            let mut row = vec![c.id.clone(), c.times.len().to_string()];
            row.extend(cells(c.wall));
            row.extend(cells(c.surface));
            row
        })
        .collect();
    page.table(
        &[
            "case",
            "times",
            "walls: largest |p| (Pa)",
            "walls: rms about hydrostatic (Pa)",
            "surface: largest |p| (Pa)",
            "surface: rms about hydrostatic (Pa)",
        ],
        &rows,
    );
}

/// The scorecard as a table.
fn scorecard_table(page: &mut Page, rows: &[ScorecardRow]) {
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.claim.clone(),
                r.paper.clone(),
                r.ours.clone(),
                r.verdict.text().to_owned(),
            ]
        })
        .collect();
    page.text_table(&["claim", "paper", "ours", "verdict"], &cells);
}

/// The value of a figure builder; its error becomes a warning.
fn kept<T>(built: Result<T, ReportError>, warnings: &mut Vec<String>) -> Option<T> {
    built.map_err(|e| warnings.push(e.to_string())).ok()
}

/// Draws every figure of `built` into `dir`.
fn draw_all<'a>(built: &'a [BuiltFigure], dir: &Path) -> Result<Vec<Drawn<'a>>, ReportError> {
    built
        .iter()
        .map(|b| render(&b.figure, dir).map(|files| Drawn { built: b, files }))
        .collect()
}

/// The error for a Figure 3 case that is not in the study.
fn unknown_case(study: &Study, id: &str) -> ReportError {
    let known: Vec<&str> = study
        .cases
        .iter()
        .take(5)
        .map(|c| c.row.case_id.as_str())
        .collect();
    ReportError::content(
        study.dir.join("study.parquet"),
        format!(
            "no case `{id}` in the study (cases include: {})",
            known.join(", ")
        ),
    )
}

/// Removes figure files of earlier reports that this one did not draw.
fn remove_stale_figures(dir: &Path, drawn: &[&Drawn]) -> Result<(), ReportError> {
    let current: BTreeSet<&str> = drawn
        .iter()
        .flat_map(|d| [d.files.png.as_str(), d.files.svg.as_str()])
        .collect();
    let entries = fs::read_dir(dir).map_err(|e| ReportError::io(dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_figure = name.ends_with(".png") || name.ends_with(".svg");
        if is_figure && !current.contains(name.as_str()) {
            fs::remove_file(entry.path()).map_err(|e| ReportError::io(entry.path(), e))?;
        }
    }
    Ok(())
}
