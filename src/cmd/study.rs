//! `wetbed study`: run and post-process a parameter matrix, resumably.

use std::path::PathBuf;

use clap::Args;

use crate::exit::bad_input;
use wetbed_study::{self as study, StudyRequest};

/// Arguments of `wetbed study`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:
  wetbed study --list
  wetbed study --matrix paper --filter res=4 --dry-run
  wetbed study --matrix open-questions --filter c0=1484 --dry-run   # what the physical c0 costs
  wetbed study --matrix paper-d38 --out study-d38
  wetbed study --matrix paper --reference ~/SPHERIC_TestCase5/ --out study-d18
  wetbed study --matrix my-matrix.toml --shard 3/8 --jobs 1 --out study
  wetbed study --import runs.csv --reference spheric-d38 --shift 0.043 --out sweep

A killed study, run again with the same command, finishes the rest: a case
whose run and post-processing are complete with the same parameters is never
recomputed. Shards of one study write into the same STUDY_DIR; every run
rewrites the study table from all the cases finished so far.")]
pub struct StudyArgs {
    /// A built-in matrix (`paper`, `paper-d38`, `quick`, `open-questions`;
    /// see --list) or a matrix TOML file.
    #[arg(long, default_value = "quick")]
    pub matrix: String,
    /// Keep only the cases with these axis values, e.g. `eos=morris,res=4`
    /// (repeat a key for alternatives: `res=4,res=5`; `default` selects the
    /// cases an axis does not apply to, e.g. `density_diffusion=default`).
    #[arg(long)]
    pub filter: Option<String>,
    /// Run only the K-th of N disjoint parts (1-based), e.g. `2/8`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Cases run at once [default: one per core]; the cores are split
    /// between them.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// The study directory.
    #[arg(long, value_name = "STUDY_DIR")]
    pub out: Option<PathBuf>,
    /// Reference to compare with (a name such as `spheric-d38`, `stoker`, or
    /// SPHERIC archive files) [default: the matrix's].
    #[arg(long, value_name = "NAME-or-FILE")]
    pub reference: Option<String>,
    /// Time shift t_exp - t_sim of the comparison, s [default: the matrix's,
    /// else 0.043].
    #[arg(long)]
    pub shift: Option<f64>,
    /// Grid spacing of the post-processing, m [default: post's].
    #[arg(long, value_name = "M")]
    pub grid: Option<f64>,
    /// Cases estimated to take longer than this write checkpoints, so a
    /// killed study goes on from them (`never`: only cases that ask for
    /// them). The interval is not part of a case: changing it re-runs nothing.
    #[arg(long, value_name = "SECONDS", value_parser = parse_checkpoint_after)]
    pub checkpoint_after: Option<f64>,
    /// Run again the cases that failed in an earlier run.
    #[arg(long)]
    pub retry_failed: bool,
    /// Print the ids of the cases that would run, one per line, and stop;
    /// stderr gets each case's particles, steps and estimated CPU time, and
    /// the total.
    #[arg(long)]
    pub dry_run: bool,
    /// List the built-in matrices and stop.
    #[arg(long)]
    pub list: bool,
    /// Post-process and tabulate another code's runs instead of a matrix: RUNS.csv has
    /// a header and one row per run (folder, format, [columns, times, tank, id,]
    /// parameter columns...; see the README).
    #[arg(long, value_name = "RUNS.csv", conflicts_with_all = ["matrix", "filter", "shard", "dry_run"])]
    pub import: Option<PathBuf>,
    /// Print the summary as JSON on stdout (counts of skipped, run, failed).
    #[arg(long)]
    pub json: bool,
}

/// Runs `wetbed study`.
pub fn execute(args: StudyArgs) -> anyhow::Result<()> {
    if args.list {
        print!("{}", study::list_matrices());
        return Ok(());
    }
    if let Some(runs) = &args.import {
        let out = args
            .out
            .ok_or_else(|| bad_input("wetbed study --import: --out STUDY_DIR is needed"))?;
        let post = study::engine::PostSettings::new(
            args.reference
                .unwrap_or_else(|| wetbed_reference::SPHERIC_D38.to_string()),
            args.shift.unwrap_or(study::engine::DEFAULT_SHIFT),
            args.grid,
        );
        let bars = crate::bars::StudyBars::new();
        let done = study::run_import(&out, runs, post, args.jobs, args.retry_failed, &bars)?;
        return print_done(&done, args.json);
    }
    let request = StudyRequest {
        matrix: args.matrix,
        filter: args.filter,
        shard: args.shard,
        reference: args.reference,
        shift: args.shift,
        grid: args.grid,
        checkpoint_after: args.checkpoint_after,
    };
    let selection = study::select(&request)?;
    if args.dry_run {
        for case in &selection.cases {
            println!("{}", case.id);
        }
        // The ids alone on stdout (scripts read them); the costs for people.
        let costs = study::estimate::cost_table(&selection.cases).map_err(bad_input)?;
        eprint!("{costs}");
        eprint!(
            "{}",
            study::disk::dry_run_line(&selection, args.out.as_deref())?
        );
        return Ok(());
    }
    let out = args
        .out
        .ok_or_else(|| bad_input("wetbed study: --out STUDY_DIR is needed (or --dry-run)"))?;
    let bars = crate::bars::StudyBars::new();
    let done = study::run(&out, &selection, args.jobs, args.retry_failed, &bars)?;
    print_done(&done, args.json)
}

fn print_done(done: &study::StudyDone, json: bool) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(done)?);
    } else {
        print!("{}", done.describe());
    }
    Ok(())
}

/// `--checkpoint-after`: seconds >= 0, or `never`.
fn parse_checkpoint_after(text: &str) -> Result<f64, String> {
    if text == "never" {
        return Ok(f64::INFINITY);
    }
    text.parse::<f64>()
        .ok()
        .filter(|s| *s >= 0.0 && s.is_finite())
        .ok_or_else(|| format!("expected seconds >= 0 or `never`, found {text:?}"))
}
