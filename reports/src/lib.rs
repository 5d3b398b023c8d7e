//! `wetbed-reports`: what a person reads after a parameter study.
//!
//! This crate owns the study table (`study.parquet` and `study.csv`, one row
//! per case, see [`table`]), the figures of the paper redrawn for a study
//! (plotters, PNG and SVG, text in the bundled DejaVu font), and the HTML
//! report `STUDY_DIR/report/index.html` with `report/figures.json` beside it.
//! It reads what `wetbed post` wrote (contract 4 of ARCHITECTURE.md) and the
//! reference data; it never runs a simulation, never post-processes a dump
//! and never decides which cases a study holds.

mod atomic;
mod error;
pub mod figure;
pub mod figures;
mod fonts;
mod html;
pub mod inputs;
mod report;
pub mod study;
pub mod table;

pub use error::ReportError;
pub use report::{REPORT_DIR, ReportOptions, ReportSummary, write_report, write_report_with};
pub use table::{StudyRow, read_study_table, write_study_table};
