//! `wetbed bench solver|case|post`.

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
    /// Time to solution of the modern DBC and the physical-c0 d38 cases to a short end time.
    Case(super::bench_case::BenchCaseArgs),
    /// The post-processing of one res-10 snapshot, stage by stage.
    Post(super::bench_post::BenchPostArgs),
}

pub fn execute(args: BenchArgs) -> anyhow::Result<()> {
    match args.target {
        BenchTarget::Solver(a) => super::bench_solver::execute(a),
        BenchTarget::Case(a) => super::bench_case::execute(a),
        BenchTarget::Post(a) => super::bench_post::execute(a),
    }
}
