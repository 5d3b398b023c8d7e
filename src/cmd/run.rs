//! `wetbed run` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed run`.
#[derive(Args)]
pub struct RunArgs {}

pub fn execute(_args: RunArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `run` is being built")
}
