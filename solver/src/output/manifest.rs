//! The run manifest the solver writes: the workspace's one manifest type
//! ([`wetbed_io::run_json`]) with the solver's typed case.

use std::path::Path;

pub use wetbed_io::run_json::{DumpEntry, FORMAT_VERSION, ParticleCounts, ProbeEntry, RunStatus};

use crate::config::CaseConfig;
use crate::error::SolverError;

/// The manifest of a run of this solver.
pub type RunManifest = wetbed_io::run_json::RunManifest<CaseConfig>;

/// Writes `dir`'s manifest atomically; a failure names the file.
pub(crate) fn write_manifest(manifest: &RunManifest, dir: &Path) -> Result<(), SolverError> {
    manifest
        .write(dir)
        .map_err(|e| SolverError::output(&wetbed_io::layout::run_json(dir), e))
}
