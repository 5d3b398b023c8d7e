//! `wetbed bench case`: time to solution of whole cases (output included),
//! steps per second, microseconds per particle-step and the stage split.

use clap::{Args, ValueEnum};
use wetbed_solver::bench::{BenchCase, CaseBenchReport, bench_case};

use crate::exit::bad_input;

/// Arguments of `wetbed bench case`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed bench case                        # the three cases, 1 and 2 threads, to t = 0.02 s
  wetbed bench case --case modern --threads 2 --t-end 0.3
  wetbed bench case --json")]
pub struct BenchCaseArgs {
    /// Rayon threads; without it, 1 thread then 2.
    #[arg(long)]
    threads: Option<usize>,
    /// End time of each run, s.
    #[arg(long, default_value_t = 0.02)]
    t_end: f64,
    /// One case only (default: all three).
    #[arg(long, value_enum)]
    case: Option<CaseChoice>,
    /// Print one JSON object per run (one line each) instead of a table.
    #[arg(long)]
    json: bool,
}

/// The cases on the command line.
#[derive(Clone, Copy, ValueEnum)]
enum CaseChoice {
    /// `--preset modern --depth 0.038 --res 10` (DBC walls, predictor-corrector, CFL 0.4).
    Modern,
    /// The same at the preset's integration before (leap-frog, CFL 0.2).
    ModernLeapfrog,
    /// The paper's model at d = 38 mm, res 4, c0 = 1484 m/s, CFL 0.9.
    PhysicalC0,
}

/// Runs each case for each thread count and prints a table or JSON lines.
pub fn execute(args: BenchCaseArgs) -> anyhow::Result<()> {
    if args.threads == Some(0) || !args.t_end.is_finite() || args.t_end <= 0.0 {
        return Err(bad_input(
            "--threads must be at least 1 and --t-end a positive number",
        ));
    }
    let threads = match args.threads {
        Some(n) => vec![n],
        None => vec![1, 2],
    };
    let cases = match args.case {
        Some(CaseChoice::Modern) => vec![BenchCase::ModernDbc],
        Some(CaseChoice::ModernLeapfrog) => vec![BenchCase::ModernLeapfrog],
        Some(CaseChoice::PhysicalC0) => vec![BenchCase::PhysicalC0],
        None => BenchCase::ALL.to_vec(),
    };
    for case in cases {
        for &n in &threads {
            let dir = tempfile::tempdir()?;
            let report = bench_case(case, args.t_end, n, dir.path())?;
            if args.json {
                println!("{}", serde_json::to_string(&report)?);
            } else {
                print_table(&report);
            }
        }
    }
    Ok(())
}

/// A human-readable summary with the stage split.
fn print_table(r: &CaseBenchReport) {
    let c = &r.counters;
    let share = |s: f64| 100.0 * s / r.wall_s.max(f64::MIN_POSITIVE);
    println!(
        "{} on {} thread(s): {} particles, {} steps to t = {} s in {:.2} s: {:.1} steps/s, {:.3} us per particle-step",
        r.case,
        r.threads,
        r.particles,
        r.steps,
        r.t_end,
        r.wall_s,
        r.steps_per_s,
        r.us_per_particle_step
    );
    if let Some(cpu) = r.cpu_s {
        println!(
            "  CPU time {:.2} s ({:.0}% of wall x threads)",
            cpu,
            100.0 * cpu / (r.wall_s * r.threads as f64)
        );
    }
    let untimed = r.wall_s - c.total_s();
    println!(
        "  wall time: pair loop {:.0}%, neighbour search {:.0}%, eos and packing {:.0}%, walls and rates {:.0}%, integration {:.0}%, checks {:.0}%, output {:.0}%, set-up and other {:.0}%",
        share(c.pair_loop_s),
        share(c.neighbour_search_s),
        share(c.eos_s),
        share(c.walls_s),
        share(c.integration_s),
        share(c.checks_s),
        share(c.output_s),
        share(untimed)
    );
    println!(
        "  neighbour lists built: {} in {} steps; {} pair-loop passes",
        c.neighbour_builds, r.steps, c.evaluations
    );
}
