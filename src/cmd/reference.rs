//! `wetbed reference` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed reference`.
#[derive(Args)]
pub struct ReferenceArgs {}

pub fn execute(_args: ReferenceArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `reference` is being built")
}
