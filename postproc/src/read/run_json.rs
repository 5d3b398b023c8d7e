//! A tolerant reader of `run.json` (contract 2): only the keys
//! post-processing needs, every other key ignored.

use crate::PostError;
use serde::Deserialize;
use std::path::Path;

/// The part of `run.json` post-processing reads.
#[derive(Debug, Clone, Deserialize)]
pub struct RunJson {
    /// The wetbed version that wrote the run.
    #[serde(default)]
    pub wetbed_version: Option<String>,
    /// The case as run (only `depth` is read).
    #[serde(default)]
    pub case: serde_json::Value,
    /// Particle spacing, m.
    #[serde(default)]
    pub d0: Option<f64>,
    /// Fixed wall segments.
    #[serde(default)]
    pub walls: Vec<WallJson>,
    /// The gate, if any.
    #[serde(default)]
    pub gate: Option<GateJson>,
    /// The dumps written so far.
    #[serde(default)]
    pub dumps: Vec<DumpJson>,
}

/// A fixed wall segment of `run.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct WallJson {
    /// Its name (`bed`, `left`, ...).
    #[serde(default)]
    pub name: String,
    /// One end, m.
    pub a: [f64; 2],
    /// The other end, m.
    pub b: [f64; 2],
}

/// The gate of `run.json`: a vertical wall at `x` whose lower edge is at
/// `y_bottom_at_t0 + speed t`.
#[derive(Debug, Clone, Deserialize)]
pub struct GateJson {
    /// Its x, m.
    pub x: f64,
    /// Lift speed, m/s.
    pub speed: f64,
    /// Lower edge at t = 0, m.
    #[serde(default)]
    pub y_bottom_at_t0: f64,
    /// Upper edge, m.
    pub y_top: f64,
}

/// A dump entry of `run.json`.
#[derive(Debug, Clone, Deserialize)]
pub struct DumpJson {
    /// Exact dump time, s.
    pub time: f64,
    /// The file, relative to the run directory.
    pub file: String,
}

impl RunJson {
    /// The channel depth of the case, m, when stated.
    pub fn depth(&self) -> Option<f64> {
        self.case.get("depth").and_then(|d| d.as_f64())
    }
}

/// Reads `run.json`; a syntax error names the line and column.
pub fn read_run_json(path: &Path) -> Result<RunJson, PostError> {
    let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        PostError::input(
            path,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })
}
