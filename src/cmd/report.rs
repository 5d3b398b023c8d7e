//! `wetbed report` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed report`.
#[derive(Args)]
pub struct ReportArgs {}

pub fn execute(_args: ReportArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `report` is being built")
}
