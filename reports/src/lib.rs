//! `wetbed-reports`: what a person reads after a parameter study.
//!
//! This crate owns the study table (`study.parquet` and `study.csv`, one row
//! per case, see [`table`]), the figures of the paper redrawn for a study
//! (plotters, PNG and SVG, text in the bundled DejaVu font), and the HTML
//! report `STUDY_DIR/report/index.html` with `report/figures.json` beside it.
//! It reads what `wetbed post` wrote (contract 4 of ARCHITECTURE.md) and the
//! reference data; it never runs a simulation, never post-processes a dump
//! and never decides which cases a study holds.
//!
//! Entry points: [`write_study_table`] / [`read_study_table`] for the study
//! runner, [`write_report`] (or [`write_report_with`] to pick the case and
//! time of Figure 3) for `wetbed report` and `wetbed demo`. Every figure is
//! a [`plot::Figure`] (a grid of x-y, bar or field panels) built by a
//! function of [`figures`] (one module per figure family) and drawn by
//! [`plot::render`]; Figure 9 accepts an uncertainty interval per bar
//! ([`figures::MeanErrorBar::low`]/`high`).
//! [`surfaces`] draws a single run's surfaces (gauges, the animated GIF)
//! from the numbers `wetbed_postproc` computed.

#![warn(missing_docs)]

mod atomic;
pub mod boundary_pressure;
pub mod case_files;
pub mod convergence;
mod error;
pub mod figures;
pub mod floor;
mod fonts;
mod html;
pub mod noise;
pub mod plot;
pub mod questions;
mod report;
pub mod scorecard;
pub mod study;
pub mod surfaces;
pub mod table;

pub use error::ReportError;
pub use report::{REPORT_DIR, ReportOptions, ReportSummary, write_report, write_report_with};
pub use table::{StudyRow, read_study_table, write_study_table};
