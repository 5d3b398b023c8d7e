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

/// The largest run.json read, bytes: one dump entry takes about 80 bytes,
/// so this is some 800,000 dumps; a bigger file is not a run.json and is
/// not read into memory.
pub const MAX_RUN_JSON_BYTES: u64 = 64 << 20;

/// Reads `run.json`; a syntax error names the line and column, and so does
/// a dump whose time is not a finite number after the previous dump's
/// (wetbed lists its dumps in increasing time; anything else is a damaged
/// or hand-edited file).
pub fn read_run_json(path: &Path) -> Result<RunJson, PostError> {
    let size = std::fs::metadata(path)
        .map_err(|e| PostError::io(path, e))?
        .len();
    if size > MAX_RUN_JSON_BYTES {
        return Err(PostError::input(
            path,
            format!(
                "{size} bytes: too large for a run.json (at most {MAX_RUN_JSON_BYTES} bytes expected)"
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
    let run: RunJson = serde_json::from_str(&text).map_err(|e| {
        PostError::input(
            path,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })?;
    check_dump_times(&run.dumps, &text).map_err(|message| PostError::input(path, message))?;
    Ok(run)
}

/// Every dump time finite and after the one before; the message names the
/// line of the offending entry (found by its file name) and both times.
fn check_dump_times(dumps: &[DumpJson], text: &str) -> Result<(), String> {
    let mut previous: Option<&DumpJson> = None;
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

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle)
        .map(|at| text[..at].matches('\n').count() + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_json(dumps: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.json");
        std::fs::write(&path, format!("{{\n  \"dumps\": [\n{dumps}\n  ]\n}}\n")).unwrap();
        (dir, path)
    }

    /// Lines: 1 `{`, 2 `"dumps": [`, then one entry per line from line 3.
    #[test]
    fn dumps_out_of_order_name_the_line_and_both_times() {
        let (_dir, path) = run_json(
            "    {\"time\": 0.0, \"file\": \"dumps/00000.parquet\"},\n\
             \x20   {\"time\": 0.2, \"file\": \"dumps/00001.parquet\"},\n\
             \x20   {\"time\": 0.1, \"file\": \"dumps/00002.parquet\"}",
        );
        let err = read_run_json(&path).unwrap_err().to_string();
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
        let (_dir, path) = run_json(
            "    {\"time\": 0.1, \"file\": \"a.parquet\"},\n    {\"time\": 0.1, \"file\": \"b.parquet\"}",
        );
        let err = read_run_json(&path).unwrap_err().to_string();
        assert!(err.contains("line 4: dump 1 (b.parquet)"), "{err}");
    }

    #[test]
    fn increasing_times_are_read() {
        let (_dir, path) = run_json(
            "    {\"time\": 0.0, \"file\": \"a.parquet\"},\n    {\"time\": 0.05, \"file\": \"b.parquet\"}",
        );
        assert_eq!(read_run_json(&path).unwrap().dumps.len(), 2);
    }
}
