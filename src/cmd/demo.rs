//! `wetbed demo` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed demo`.
#[derive(Args)]
pub struct DemoArgs {}

pub fn execute(_args: DemoArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `demo` is being built")
}
