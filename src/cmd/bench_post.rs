//! `wetbed bench post`: one synthetic res-10 snapshot through ARC,
//! dummies, triangulation and the 5-field grid, stage by stage.

use clap::Args;
use std::path::PathBuf;
use wetbed_postproc::bench::{BENCH_GRID, run_bench};

/// Arguments of `wetbed bench post`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed bench post
  wetbed bench post --threads 2 --json
  scripts/bench_post_scipy.sh   # the same points and grid through scipy, side by side")]
pub struct BenchPostArgs {
    /// Threads (default: 1, then 2).
    #[arg(long)]
    threads: Option<usize>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Repetitions per thread count; the median is reported.
    #[arg(long, default_value_t = 7)]
    repetitions: usize,
    /// Also write the triangulation's nodes and their 5 field values (CSV) here.
    #[arg(long)]
    points: Option<PathBuf>,
}

pub fn execute(args: BenchPostArgs) -> anyhow::Result<()> {
    let threads = match args.threads {
        Some(0) => return Err(crate::exit::bad_input("--threads must be at least 1")),
        Some(n) => vec![n],
        None => vec![1, 2],
    };
    let report = run_bench(&threads, args.repetitions, args.points.as_deref())?;
    let last = report.runs.last().expect("one run per thread count");
    if args.json {
        let mut value = serde_json::to_value(&report)?;
        let top = serde_json::json!({
            "ms_per_snapshot": last.ms_per_snapshot,
            "threads": last.threads,
            "stages": last.stages,
        });
        for (k, v) in top.as_object().expect("object") {
            value[k] = v.clone();
        }
        println!("{}", serde_json::to_string(&value)?);
        return Ok(());
    }
    let ([x0, x1, y0, y1], nx, ny) = BENCH_GRID;
    println!(
        "one snapshot: {} fluid particles + {} dummies + {} wall nodes; {} fields onto {nx} x {ny} nodes over {x0}..{x1} x {y0}..{y1} m (median of {})",
        report.particles, report.dummies, report.wall_nodes, report.fields, report.repetitions
    );
    println!("threads  total ms     ARC  dummies  triangulation  interpolation");
    for r in &report.runs {
        let s = &r.stages;
        println!(
            "{:>7}  {:>8.1}  {:>6.1}  {:>7.1}  {:>13.1}  {:>13.1}",
            r.threads, r.ms_per_snapshot, s.arc, s.dummies, s.triangulation, s.interpolation
        );
    }
    Ok(())
}
