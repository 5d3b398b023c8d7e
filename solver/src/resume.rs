//! How a stopped run folder goes on: the one plan `wetbed run --resume` and
//! a study both follow, so the two never disagree about a run.

use std::path::Path;

use wetbed_io::layout;

use crate::config::CaseConfig;
use crate::error::SolverError;
use crate::output::manifest::{RunManifest, RunStatus};
use crate::run::{CHECKPOINT_FILE, Checkpoint};

/// What a run folder holds, and so how its run goes on.
#[derive(Debug, Clone)]
pub enum ResumePlan {
    /// A checkpoint that reads: the run goes on from it, bit for bit as if
    /// never stopped ([`crate::run::resume_run`]).
    FromCheckpoint(Box<Checkpoint>),
    /// The manifest says the run is finished: nothing is left to do.
    Finished(Box<CaseConfig>),
    /// Stopped before its first checkpoint: the manifest's case starts
    /// again from t = 0.
    Restart(Box<CaseConfig>),
    /// Neither a checkpoint nor a manifest: no run to go on with.
    Nothing,
}

impl ResumePlan {
    /// The plan for the run folder `dir`. A checkpoint or manifest that is
    /// there but does not read is an error naming it.
    pub fn of(dir: &Path) -> Result<ResumePlan, SolverError> {
        let checkpoint = dir.join(CHECKPOINT_FILE);
        if checkpoint.exists() {
            return Ok(Self::FromCheckpoint(Box::new(Checkpoint::read(
                &checkpoint,
            )?)));
        }
        let manifest = layout::run_json(dir);
        if !manifest.is_file() {
            return Ok(Self::Nothing);
        }
        let case = CaseConfig::from_path(&manifest)?;
        let status = RunManifest::read_file(&manifest)
            .map(|run| run.status)
            .map_err(|e| SolverError::Case {
                path: manifest.display().to_string(),
                message: e.message(),
            })?;
        Ok(match status {
            RunStatus::Finished => Self::Finished(Box::new(case)),
            RunStatus::Running | RunStatus::Failed => Self::Restart(Box::new(case)),
        })
    }

    /// Whether the run goes on from a checkpoint of the very run `case`
    /// describes (the checkpoint interval aside, which changes no result).
    pub fn continues(&self, case: &CaseConfig) -> bool {
        matches!(self, Self::FromCheckpoint(c) if c.case.identity() == case.identity())
    }
}
