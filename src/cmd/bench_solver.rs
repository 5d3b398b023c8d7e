//! `wetbed bench solver`: pair interactions and steps per second on the res-10 case.

use clap::Args;
use wetbed_solver::{BenchConfig, BenchReport, CaseConfig};

use crate::exit::bad_input;

/// Arguments of `wetbed bench solver`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed bench solver                  # 1 and 2 threads, one table
  wetbed bench solver --threads 2 --json")]
pub struct BenchSolverArgs {
    /// Rayon threads; without it, 1 thread then 2.
    #[arg(long)]
    threads: Option<usize>,
    /// Steps timed (after 5 warm-up steps).
    #[arg(long, default_value_t = 200)]
    steps: u64,
    /// Resolution N of the depth-0.018 case (10: about 26,500 particles).
    #[arg(long, default_value_t = 10)]
    res: u32,
    /// Force a neighbour-list rebuild every this many timed steps (a
    /// flowing run at the physical c0 rebuilds about every 245 steps; the
    /// bench starts at rest, where it never would).
    #[arg(long, default_value_t = 100)]
    rebuild_every: u64,
    /// Print one JSON object per thread count (one line each) instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs the benchmark for each thread count and prints a table or JSON lines.
pub fn execute(args: BenchSolverArgs) -> anyhow::Result<()> {
    if args.threads == Some(0) || args.steps == 0 || args.res == 0 || args.rebuild_every == 0 {
        return Err(bad_input(
            "--threads, --steps, --res and --rebuild-every must be at least 1",
        ));
    }
    let thread_counts = match args.threads {
        Some(n) => vec![n],
        None => vec![1, 2],
    };
    for threads in thread_counts {
        let config = BenchConfig {
            case: CaseConfig {
                res: args.res,
                ..CaseConfig::default()
            },
            steps: args.steps,
            threads,
            rebuild_every: args.rebuild_every,
            ..BenchConfig::default()
        };
        let report = wetbed_solver::bench(&config)?;
        if args.json {
            println!("{}", serde_json::to_string(&report)?);
        } else {
            print_table(&report);
        }
    }
    Ok(())
}

/// A human-readable summary with the stage split.
fn print_table(r: &BenchReport) {
    let c = &r.counters;
    let total = c.total_s().max(f64::MIN_POSITIVE);
    let share = |s: f64| 100.0 * s / total;
    println!(
        "threads {}: {} particles, {} steps in {:.2} s: {:.1} steps/s, {:.1} M pairs/s, {:.2} neighbours/particle",
        r.threads,
        r.particles,
        r.steps,
        r.wall_s,
        r.steps_per_s,
        r.pairs_per_s / 1e6,
        r.neighbours_mean
    );
    if let (Some(cpu), Some(per_cpu)) = (r.cpu_s, r.pairs_per_cpu_s) {
        println!(
            "  CPU time {:.2} s ({:.0}% of wall x threads): {:.1} M pairs per CPU second",
            cpu,
            100.0 * cpu / (r.wall_s * r.threads as f64),
            per_cpu / 1e6
        );
    }
    println!(
        "  stages: pair loop {:.0}%, neighbour search {:.0}%, eos {:.0}%, walls {:.0}%, integration {:.0}%, checks {:.0}%",
        share(c.pair_loop_s),
        share(c.neighbour_search_s),
        share(c.eos_s),
        share(c.walls_s),
        share(c.integration_s),
        share(c.checks_s)
    );
    println!(
        "  neighbour lists built: {} in {} steps",
        c.neighbour_builds, r.steps
    );
}
