//! `wetbed bench_post` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed bench_post`.
#[derive(Args)]
pub struct BenchPostArgs {}

pub fn execute(_args: BenchPostArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `bench_post` is being built")
}
