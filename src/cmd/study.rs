//! `wetbed study` (placeholder until its issue lands).

use clap::Args;

/// Arguments of `wetbed study`.
#[derive(Args)]
pub struct StudyArgs {}

pub fn execute(_args: StudyArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet: `study` is being built")
}
