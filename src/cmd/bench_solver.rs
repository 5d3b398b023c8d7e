//! `wetbed bench_solver` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed bench_solver`.
#[derive(Args)]
pub struct BenchSolverArgs {}

pub fn execute(_args: BenchSolverArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `bench_solver` is being built")
}
