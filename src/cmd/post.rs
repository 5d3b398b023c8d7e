//! `wetbed post` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed post`.
#[derive(Args)]
pub struct PostArgs {}

pub fn execute(_args: PostArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `post` is being built")
}
