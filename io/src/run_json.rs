//! The run manifest (`run.json` in a run folder): one type for the solver
//! that writes it and for every reader, generic over the case it holds.
//!
//! The solver writes every field, with its typed case; readers that do not
//! need the case (post-processing, the report, the study table) read it as
//! a [`serde_json::Value`]. Every field has a default, so a hand-written or
//! older manifest reads too, and unknown keys are ignored.

use std::io::Write as _;
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::layout;
use crate::locate::line_of;
use crate::read_error::{ReadError, parse_json, read_text};

/// Version of the manifest's layout.
pub const FORMAT_VERSION: u32 = 1;

/// The largest manifest read, bytes: one dump entry takes about 80 bytes,
/// so this is some 800,000 dumps; a bigger file is not a run manifest.
pub const MAX_BYTES: u64 = 64 << 20;

/// Everything a run manifest holds. `Case` is the solver's case type for
/// the writer, a JSON value for readers that only look into it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RunManifest<Case = serde_json::Value> {
    /// Layout version ([`FORMAT_VERSION`]).
    pub format_version: u32,
    /// Version of wetbed that wrote the run.
    pub wetbed_version: String,
    /// The full case: a manifest is itself a valid case file.
    pub case: Case,
    /// Particle spacing, m (absent in a hand-written manifest).
    pub d0: Option<f64>,
    /// Initial smoothing length, m.
    pub h0: Option<f64>,
    /// Particle counts.
    pub particles: ParticleCounts,
    /// Fixed wall lines (the gate excluded).
    pub walls: Vec<WallLine>,
    /// The gate and its motion.
    pub gate: Option<Gate>,
    /// Whole dumps written so far, in time order.
    pub dumps: Vec<DumpEntry>,
    /// running, finished or failed (running when absent).
    pub status: RunStatus,
    /// What went wrong, when failed.
    pub failure: Option<String>,
    /// Steps taken so far.
    pub steps: u64,
    /// Wall-clock time so far, s.
    pub wall_time_s: f64,
    /// The pressure probe's file and where and how often it samples (none
    /// when the case turns the probe off).
    pub probe: Option<ProbeEntry>,
}

/// Particle counts by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct ParticleCounts {
    /// Fluid particles.
    pub fluid: usize,
    /// Fixed wall particles.
    pub wall: usize,
    /// Gate particles.
    pub gate: usize,
}

/// A straight wall segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallLine {
    /// Name: bed, left, end, ...
    #[serde(default)]
    pub name: String,
    /// First end point, m.
    pub a: [f64; 2],
    /// Second end point, m.
    pub b: [f64; 2],
}

/// The gate: a thin vertical wall at `x` whose lower edge rises at `speed`.
/// Its upper edge stays at `y_top` (the plate slides up through the lid);
/// the gate is gone once its lower edge passes `y_top`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gate {
    /// Position of the plate, m.
    pub x: f64,
    /// Plate thickness, m (0: both faces at `x`).
    #[serde(default)]
    pub thickness: f64,
    /// Lifting speed, m/s.
    pub speed: f64,
    /// Lower edge at t = 0, m.
    #[serde(default)]
    pub y_bottom_at_t0: f64,
    /// Upper edge, m.
    pub y_top: f64,
}

impl Gate {
    /// Height of the lower edge at time t, m.
    pub fn bottom(&self, t: f64) -> f64 {
        self.y_bottom_at_t0 + self.speed * t
    }
}

/// One dump of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DumpEntry {
    /// Position in the run's dump list (0-based).
    #[serde(default)]
    pub index: usize,
    /// Exact simulated time, s.
    pub time: f64,
    /// Path relative to the run folder.
    pub file: String,
}

impl DumpEntry {
    /// Dump `index` at `time`, in the run folder's dumps folder.
    pub fn numbered(index: usize, time: f64) -> Self {
        Self {
            index,
            time,
            file: dump_file(index, "parquet"),
        }
    }
}

/// The path of dump `index` relative to the run folder, with extension
/// `extension` (`parquet`; `vtp` beside it when VTK output is on).
pub fn dump_file(index: usize, extension: &str) -> String {
    format!("{}/{index:05}.{extension}", layout::DUMPS_DIR)
}

/// The state of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunStatus {
    /// Still stepping (or stopped before it could say otherwise).
    #[default]
    Running,
    /// Reached t_end.
    Finished,
    /// Blew up or failed to write; see `failure`.
    Failed,
}

/// The manifest's record of the pressure probe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeEntry {
    /// Path relative to the run folder (the probe series, see
    /// [`crate::probe_csv`]).
    pub file: String,
    /// Probe position x, m.
    pub x: f64,
    /// Probe position y, m.
    pub y: f64,
    /// Sampling interval, s (each sample is taken at the first step at or
    /// after a multiple of it, at that step's time).
    pub every: f64,
}

impl<Case: Serialize> RunManifest<Case> {
    /// Writes the manifest of the run folder `dir`, atomically.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        let mut text = serde_json::to_string_pretty(self).map_err(std::io::Error::other)?;
        text.push('\n');
        crate::write_atomically(&layout::run_json(dir), |out| out.write_all(text.as_bytes()))
            .map_err(|e| e.into_error(|io| io))
    }
}

impl<Case: DeserializeOwned + Default> RunManifest<Case> {
    /// Reads the manifest of the run folder `dir`. A syntax error names the
    /// line and column, and so does a dump whose time is not a finite
    /// number after the previous dump's (wetbed lists its dumps in
    /// increasing time; anything else is a damaged or hand-edited file).
    pub fn read(dir: &Path) -> Result<Self, ReadError> {
        Self::read_file(&layout::run_json(dir))
    }

    /// [`RunManifest::read`] of a manifest by its own path.
    pub fn read_file(path: &Path) -> Result<Self, ReadError> {
        let text = read_text(path, MAX_BYTES, "run manifest")?;
        let run: Self = parse_json(path, &text)?;
        check_dump_times(&run.dumps, &text).map_err(|message| ReadError::invalid(path, message))?;
        Ok(run)
    }
}

impl RunManifest<serde_json::Value> {
    /// The channel depth of the case, m, when stated.
    pub fn depth(&self) -> Option<f64> {
        self.case.get("depth").and_then(|d| d.as_f64())
    }
}

/// Every dump time finite and after the one before; the message names the
/// line of the offending entry (found by its file name) and both times.
fn check_dump_times(dumps: &[DumpEntry], text: &str) -> Result<(), String> {
    let mut previous: Option<&DumpEntry> = None;
    for (k, dump) in dumps.iter().enumerate() {
        let broken = match previous {
            _ if !dump.time.is_finite() => Some("a finite time in s".to_string()),
            Some(p) if dump.time <= p.time => Some(format!(
                "a time after the previous dump's {} s ({}): the dumps must be listed in increasing time",
                p.time, p.file
            )),
            _ => None,
        };
        if let Some(expected) = broken {
            let place = line_of(text, &format!("\"{}\"", dump.file))
                .map_or(String::new(), |line| format!("line {line}: "));
            return Err(format!(
                "{place}dump {k} ({}) at t = {} s: expected {expected}",
                dump.file, dump.time
            ));
        }
        previous = Some(dump);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_json(dumps: &str) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        let text = format!("{{\n  \"dumps\": [\n{dumps}\n  ]\n}}\n");
        std::fs::write(layout::run_json(dir.path()), text).unwrap();
        dir
    }

    fn read(dir: &tempfile::TempDir) -> Result<RunManifest, ReadError> {
        RunManifest::read(dir.path())
    }

    /// Lines: 1 `{`, 2 `"dumps": [`, then one entry per line from line 3.
    #[test]
    fn dumps_out_of_order_name_the_line_and_both_times() {
        let dir = run_json(
            "    {\"time\": 0.0, \"file\": \"dumps/00000.parquet\"},\n\
             \x20   {\"time\": 0.2, \"file\": \"dumps/00001.parquet\"},\n\
             \x20   {\"time\": 0.1, \"file\": \"dumps/00002.parquet\"}",
        );
        let err = read(&dir).unwrap_err().to_string();
        assert!(
            err.contains("line 5: dump 2 (dumps/00002.parquet) at t = 0.1 s"),
            "{err}"
        );
        assert!(
            err.contains("after the previous dump's 0.2 s (dumps/00001.parquet)"),
            "{err}"
        );
    }

    #[test]
    fn a_repeated_time_is_out_of_order_too() {
        let dir = run_json(
            "    {\"time\": 0.1, \"file\": \"a.parquet\"},\n    {\"time\": 0.1, \"file\": \"b.parquet\"}",
        );
        let err = read(&dir).unwrap_err().to_string();
        assert!(err.contains("line 4: dump 1 (b.parquet)"), "{err}");
    }

    #[test]
    fn a_sparse_manifest_reads_with_defaults() {
        let dir = run_json(
            "    {\"time\": 0.0, \"file\": \"a.parquet\"},\n    {\"time\": 0.05, \"file\": \"b.parquet\"}",
        );
        let run = read(&dir).unwrap();
        assert_eq!(run.dumps.len(), 2);
        assert_eq!(run.status, RunStatus::Running);
        assert_eq!(run.d0, None);
        assert_eq!(run.depth(), None);
    }

    #[test]
    fn a_manifest_reads_back_as_written() {
        let dir = tempfile::tempdir().unwrap();
        let run = RunManifest {
            format_version: FORMAT_VERSION,
            case: serde_json::json!({"depth": 0.038}),
            d0: Some(0.0095),
            dumps: vec![DumpEntry::numbered(0, 0.0), DumpEntry::numbered(1, 0.1)],
            status: RunStatus::Finished,
            ..RunManifest::default()
        };
        run.write(dir.path()).unwrap();
        let back: RunManifest = RunManifest::read(dir.path()).unwrap();
        assert_eq!(back, run);
        assert_eq!(back.dumps[1].file, "dumps/00001.parquet");
        assert_eq!(back.depth(), Some(0.038));
    }

    #[test]
    fn a_syntax_error_names_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(layout::run_json(dir.path()), "{\n  \"steps\": x\n}\n").unwrap();
        let err = RunManifest::<serde_json::Value>::read(dir.path())
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 2, column"), "{err}");
    }
}
