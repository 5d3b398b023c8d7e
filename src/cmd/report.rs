//! `wetbed report`: the figures and the HTML page of a study.

use std::path::PathBuf;

use clap::Args;
use wetbed_reports::{ReportError, ReportOptions, write_report_with};

use crate::exit::bad_input;

/// Arguments of `wetbed report`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed report demo
  wetbed report studies/paper-res4 --case gruneisen_q1-1_res4_wall1_hstatic --time 5

Reads STUDY_DIR/study.parquet and every case's run.json and post/ files, and
writes STUDY_DIR/report/index.html (open it in a browser; it needs no
network), the figures as PNG and SVG under report/figures/, and
report/figures.json (every figure and the numbers behind Figure 9).
Shards of a study written into the same STUDY_DIR are reported together.")]
pub struct ReportArgs {
    /// The study directory (written by `wetbed study` or `wetbed demo`).
    study_dir: PathBuf,
    /// Case of the velocity-field figure (Figure 3); default: the lowest mean error.
    #[arg(long, value_name = "CASE_ID")]
    case: Option<String>,
    /// Reference time of Figure 3, numbered as in the panel captions (1 = first); default: the middle one.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    time: Option<u32>,
}

/// True when the error is about what the user pointed at (a missing or
/// malformed study), not an internal failure.
fn is_users_input(err: &ReportError) -> bool {
    match err {
        ReportError::Io { source, .. } => source.kind() == std::io::ErrorKind::NotFound,
        ReportError::Table { .. } | ReportError::Json { .. } | ReportError::Content { .. } => true,
        ReportError::Draw { .. } => false,
    }
}

/// Draws the report and says where it is.
pub fn execute(args: ReportArgs) -> anyhow::Result<()> {
    if !args.study_dir.is_dir() {
        return Err(bad_input(format!(
            "{}: not a directory (expected a study directory with study.parquet)",
            args.study_dir.display()
        )));
    }
    let options = ReportOptions {
        field_case: args.case,
        field_time: args.time.map(|n| n as usize - 1),
    };
    eprintln!("drawing the report of {} ...", args.study_dir.display());
    let summary = write_report_with(&args.study_dir, &options).map_err(|e| {
        if is_users_input(&e) {
            bad_input(e)
        } else {
            anyhow::Error::new(e)
        }
    })?;
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    println!(
        "report: {} ({} figures, {} cases, {} failed{})",
        summary.index.display(),
        summary.figures,
        summary.cases,
        summary.failed,
        summary
            .best_case
            .as_deref()
            .map(|b| format!("; lowest mean error: {b}"))
            .unwrap_or_default()
    );
    Ok(())
}
