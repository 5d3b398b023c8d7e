//! `wetbed demo`: the `quick` matrix end to end, then its report.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use wetbed_study::{self as study, StudyRequest};

/// Arguments of `wetbed demo`.
#[derive(Args, Debug)]
#[command(after_help = "Example:
  wetbed demo --out demo    # then open demo/report/index.html

Runs the `quick` matrix (the six EOS x viscosity cases at res 4 and 5,
reduced c0, d = 38 mm) against the shipped SPHERIC profiles,
post-processes it and writes the report. Run again, it only redraws.")]
pub struct DemoArgs {
    /// The study directory.
    #[arg(long, default_value = "demo")]
    pub out: PathBuf,
    /// Cases run at once [default: one per core].
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
}

/// Runs `wetbed demo`.
pub fn execute(args: DemoArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let request = StudyRequest {
        matrix: "quick".to_string(),
        ..StudyRequest::default()
    };
    let selection = study::select(&request)?;
    let done = study::run(
        &args.out,
        &selection,
        args.jobs,
        false,
        &crate::bars::StudyBars::new(),
    )?;
    print!("{}", done.describe());
    let report = wetbed_reports::write_report(&args.out)?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    println!(
        "report: {} ({} figures, {:.0} s in all)",
        report.index.display(),
        report.figures,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
