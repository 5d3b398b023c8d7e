//! `wetbed bench solver|post`.

use clap::{Args, Subcommand};

/// Measure the speed of one part of wetbed.
#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    target: BenchTarget,
}

#[derive(Subcommand)]
enum BenchTarget {
    /// The solver on the res-10 case: pair interactions and steps per second.
    Solver(super::bench_solver::BenchSolverArgs),
    /// The post-processing of one res-10 snapshot, stage by stage.
    Post(super::bench_post::BenchPostArgs),
}

pub fn execute(args: BenchArgs) -> anyhow::Result<()> {
    match args.target {
        BenchTarget::Solver(a) => super::bench_solver::execute(a),
        BenchTarget::Post(a) => super::bench_post::execute(a),
    }
}
