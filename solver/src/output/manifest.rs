//! `RUN_DIR/run.json` (ARCHITECTURE.md contract 2).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::write_atomically;
use crate::config::CaseConfig;
use crate::error::SolverError;
use crate::geometry::{Gate, WallLine};

/// Version of the run.json layout.
pub const FORMAT_VERSION: u32 = 1;

/// Particle counts by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ParticleCounts {
    /// Fluid particles.
    pub fluid: usize,
    /// Fixed wall particles.
    pub wall: usize,
    /// Gate particles.
    pub gate: usize,
}

/// One dump of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DumpEntry {
    /// Position in the run's dump list (0-based).
    pub index: usize,
    /// Exact simulated time, s.
    pub time: f64,
    /// Path relative to the run directory.
    pub file: String,
}

/// The state of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunStatus {
    /// Still stepping.
    Running,
    /// Reached t_end.
    Finished,
    /// Blew up or failed to write; see `failure`.
    Failed,
}

/// Everything in run.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunManifest {
    /// Layout version (1).
    pub format_version: u32,
    /// Version of wetbed that wrote the run.
    pub wetbed_version: String,
    /// The full case: a run.json is itself a valid case file.
    pub case: CaseConfig,
    /// Particle spacing, m.
    pub d0: f64,
    /// Initial smoothing length, m.
    pub h0: f64,
    /// Particle counts.
    pub particles: ParticleCounts,
    /// Fixed wall lines (the gate excluded).
    pub walls: Vec<WallLine>,
    /// The gate and its motion.
    pub gate: Option<Gate>,
    /// Whole dumps written so far, in time order.
    pub dumps: Vec<DumpEntry>,
    /// running, finished or failed.
    pub status: RunStatus,
    /// What went wrong, when failed.
    pub failure: Option<String>,
    /// Steps taken so far.
    pub steps: u64,
    /// Wall-clock time so far, s.
    pub wall_time_s: f64,
    /// The pressure probe's file and where and how often it samples (none
    /// when the case turns the probe off; absent in older run.json files).
    #[serde(default)]
    pub probe: Option<ProbeEntry>,
}

/// run.json's record of the pressure probe (issue 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeEntry {
    /// Path relative to the run directory (`probe.csv`: `time_s,pressure_pa`).
    pub file: String,
    /// Probe position x, m.
    pub x: f64,
    /// Probe position y, m.
    pub y: f64,
    /// Sampling interval, s (each sample is taken at the first step at or
    /// after a multiple of it, at that step's time).
    pub every: f64,
}

impl RunManifest {
    /// Writes `dir/run.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), SolverError> {
        let path = dir.join("run.json");
        let text = serde_json::to_string_pretty(self).map_err(|e| SolverError::output(&path, e))?;
        write_atomically(&path, |out| {
            use std::io::Write;
            out.write_all(text.as_bytes()).map_err(|e| e.to_string())?;
            out.write_all(b"\n").map_err(|e| e.to_string())
        })
    }
}
