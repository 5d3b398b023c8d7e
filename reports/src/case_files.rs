//! Reading what a study left on disk: the table, each case's `run.json`
//! (contract 2) and `post/` files (contract 4). Readers are tolerant of
//! missing keys and files (a case without post files is drawn without
//! them), but a file that exists and is malformed is an error naming it.

use std::fs;
use std::path::{Path, PathBuf};
use wetbed_io::Found as _;
use wetbed_io::probe_csv::ProbeSeries;
use wetbed_io::run_json::RunManifest;
use wetbed_postproc::Metrics;

use polars::prelude::*;
use serde::de::DeserializeOwned;

use crate::ReportError;

/// The metrics of the post folder `post_dir` (`wetbed_postproc::Metrics`,
/// the one reader of the file); `Ok(None)` when post-processing has not
/// finished there.
pub fn read_metrics(post_dir: &Path) -> Result<Option<Metrics>, ReportError> {
    Metrics::read(post_dir).map_err(|e| match e {
        wetbed_postproc::PostError::Input { path, message } => ReportError::content(path, message),
        other => ReportError::content(post_dir, other.to_string()),
    })
}

/// The run manifest of `case_dir`; `Ok(None)` when it has none (an
/// imported run).
pub fn read_run(case_dir: &Path) -> Result<Option<RunManifest>, ReportError> {
    Ok(RunManifest::read(case_dir).found()?)
}

/// Polylines, each a list of (x, y) points, m.
pub type Polylines = Vec<Vec<(f64, f64)>>;

/// A scalar field on the regular post-processing grid (x fastest).
#[derive(Debug, Clone)]
pub struct Grid {
    /// Nodes per row.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// First node, m.
    pub origin: (f64, f64),
    /// Node spacing, m.
    pub spacing: (f64, f64),
    /// |v| per node, m/s; NaN where there is no fluid.
    pub vmag: Vec<f64>,
}

/// Reads a JSON file into `T`; `Ok(None)` when it does not exist.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<Option<T>, ReportError> {
    let text = match fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ReportError::io(path, e)),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| ReportError::Json {
            path: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })
}

/// A post file of reference time `k`: `post/<stem>_<k:02>.<ext>`.
pub fn post_file(post_dir: &Path, stem: &str, k: usize, ext: &str) -> PathBuf {
    post_dir.join(format!("{stem}_{k:02}.{ext}"))
}

/// Reads a table (CSV with a header, or Parquet by extension); `Ok(None)`
/// when the file does not exist.
fn read_table(path: &Path) -> Result<Option<DataFrame>, ReportError> {
    if !path.exists() {
        return Ok(None);
    }
    let frame = if path.extension().is_some_and(|e| e == "parquet") {
        let file = fs::File::open(path).map_err(|e| ReportError::io(path, e))?;
        ParquetReader::new(file).finish()
    } else {
        CsvReadOptions::default()
            .with_has_header(true)
            .try_into_reader_with_file_path(Some(path.to_owned()))
            .and_then(|reader| reader.finish())
    };
    frame.map(Some).map_err(|e| ReportError::table(path, e))
}

/// Column `name` of `frame` as f64 (nulls as NaN); an error naming the file
/// when the column is absent or not numeric.
fn numbers(frame: &DataFrame, name: &str, path: &Path) -> Result<Vec<f64>, ReportError> {
    let column = frame
        .column(name)
        .map_err(|_| ReportError::content(path, format!("expected a column `{name}`")))?;
    let cast = column
        .cast(&DataType::Float64)
        .map_err(|e| ReportError::content(path, format!("column `{name}` is not numeric: {e}")))?;
    let values = cast.f64().map_err(|e| ReportError::table(path, e))?;
    Ok(values.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

/// Splits points into polylines wherever `line` (a per-point polyline id)
/// changes.
fn split_by_id(ids: &[f64], points: Vec<(f64, f64)>) -> Polylines {
    let mut lines: Polylines = Vec::new();
    for (i, point) in points.into_iter().enumerate() {
        if i == 0 || ids[i] != ids[i - 1] {
            lines.push(Vec::new());
        }
        lines.last_mut().expect("a line was started").push(point);
    }
    lines
}

/// Reads `x`/`y` polylines from a CSV: with a `line` column, one polyline
/// per id; without one, a single polyline (NaN rows break it when drawn).
fn read_polylines(path: &Path, y_name: &str) -> Result<Option<Polylines>, ReportError> {
    let Some(frame) = read_table(path)? else {
        return Ok(None);
    };
    let x = numbers(&frame, "x", path)?;
    let y = numbers(&frame, y_name, path)?;
    let points: Vec<(f64, f64)> = x.into_iter().zip(y).collect();
    if frame.column("line").is_ok() {
        let ids = numbers(&frame, "line", path)?;
        Ok(Some(split_by_id(&ids, points)))
    } else {
        Ok(Some(vec![points]))
    }
}

/// A step this many times the median step starts a new polyline.
const GAP_FACTOR: f64 = 4.0;

/// Splits polylines where a step is longer than [`GAP_FACTOR`] times the
/// median step: the dummy nodes of separate surface pieces (a drop, the far
/// side of a cavity) follow each other in the file but are not one curve.
pub fn break_at_gaps(lines: Polylines) -> Polylines {
    let step = |a: &(f64, f64), b: &(f64, f64)| (b.0 - a.0).hypot(b.1 - a.1);
    let mut steps: Vec<f64> = lines
        .iter()
        .flat_map(|l| l.windows(2).map(|w| step(&w[0], &w[1])))
        .filter(|s| s.is_finite())
        .collect();
    if steps.is_empty() {
        return lines;
    }
    steps.sort_by(f64::total_cmp);
    let limit = GAP_FACTOR * steps[steps.len() / 2];
    let mut pieces = Vec::new();
    for line in lines {
        let mut piece: Vec<(f64, f64)> = Vec::new();
        for point in line {
            if piece.last().is_some_and(|last| step(last, &point) > limit) {
                pieces.push(std::mem::take(&mut piece));
            }
            piece.push(point);
        }
        pieces.push(piece);
    }
    pieces
}

/// The free surface of reference time `k`: the dummy nodes of
/// `surface_kk.csv` (broken at gaps, see [`break_at_gaps`]), or else the
/// `eta_kk.csv` profile; `None` when neither exists.
pub fn read_surface(post_dir: &Path, k: usize) -> Result<Option<Polylines>, ReportError> {
    if let Some(surface) = read_polylines(&post_file(post_dir, "surface", k, "csv"), "y")? {
        return Ok(Some(break_at_gaps(surface)));
    }
    read_polylines(&post_file(post_dir, "eta", k, "csv"), "eta")
}

/// The dummy nodes of reference time `k` as points (`surface_kk.csv`).
pub fn read_dummies(post_dir: &Path, k: usize) -> Result<Option<Vec<(f64, f64)>>, ReportError> {
    let lines = read_polylines(&post_file(post_dir, "surface", k, "csv"), "y")?;
    Ok(lines.map(|l| l.into_iter().flatten().collect()))
}

/// The streamlines of reference time `k` (`streamlines_kk.csv`).
pub fn read_streamlines(post_dir: &Path, k: usize) -> Result<Option<Polylines>, ReportError> {
    read_polylines(&post_file(post_dir, "streamlines", k, "csv"), "y")
}

/// A sampled signal: times (s) and values.
pub type Signal = (Vec<f64>, Vec<f64>);

/// The pressure probe of the run in `case_dir`: times (s) and pressures
/// (Pa, NaN where no fluid reached the probe); `Ok(None)` when the run
/// wrote no probe.
pub fn read_probe(case_dir: &Path) -> Result<Option<Signal>, ReportError> {
    let series = ProbeSeries::read(&wetbed_io::layout::probe_csv(case_dir)).found()?;
    Ok(series.map(|s| (s.times, s.pressures)))
}

/// The |v| grid of reference time `k` (`grid_kk.parquet`): nodes one row
/// each, x fastest; a node without fluid gets NaN whatever `vmag` says.
pub fn read_grid(post_dir: &Path, k: usize) -> Result<Option<Grid>, ReportError> {
    let path = post_file(post_dir, "grid", k, "parquet");
    let Some(frame) = read_table(&path)? else {
        return Ok(None);
    };
    let x = numbers(&frame, "x", &path)?;
    let y = numbers(&frame, "y", &path)?;
    let fluid = numbers(&frame, "fluid", &path)?;
    let mut vmag = numbers(&frame, "vmag", &path)?;
    for (v, f) in vmag.iter_mut().zip(&fluid) {
        if *f != 1.0 {
            *v = f64::NAN;
        }
    }
    let nx = y.iter().take_while(|&&v| v == y[0]).count();
    if x.is_empty() || nx == 0 || x.len() % nx != 0 {
        return Err(ReportError::content(
            &path,
            "expected a full regular grid, one row per node with x fastest",
        ));
    }
    let ny = x.len() / nx;
    let dx = if nx > 1 { x[1] - x[0] } else { 1.0 };
    let dy = if ny > 1 { y[nx] - y[0] } else { 1.0 };
    Ok(Some(Grid {
        nx,
        ny,
        origin: (x[0], y[0]),
        spacing: (dx, dy),
        vmag,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_io::layout;

    #[test]
    fn a_long_step_starts_a_new_piece() {
        // Steps 1, 1, 10, 1: median 1, so the 10 (> 4) breaks the line.
        let line = vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (12.0, 0.0), (13.0, 0.0)];
        let pieces = break_at_gaps(vec![line]);
        assert_eq!(
            pieces,
            vec![
                vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)],
                vec![(12.0, 0.0), (13.0, 0.0)]
            ]
        );
    }

    #[test]
    fn polylines_split_where_the_line_id_changes() {
        let pts = vec![(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)];
        let lines = split_by_id(&[0.0, 0.0, 1.0], pts);
        assert_eq!(lines, vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(2.0, 0.0)]]);
    }

    #[test]
    fn eta_is_used_when_there_is_no_surface_file_and_empty_cells_are_nan() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(
            dir.path().join("eta_00.csv"),
            "x,eta\n0.1,0.05\n0.2,\n0.3,0.04\n",
        )
        .unwrap();
        let lines = read_surface(dir.path(), 0).unwrap().unwrap();
        assert_eq!(lines.len(), 1);
        assert!(lines[0][1].1.is_nan());
        assert_eq!(lines[0][2], (0.3, 0.04));
        assert!(read_surface(dir.path(), 1).unwrap().is_none());
    }

    #[test]
    fn a_grid_file_with_a_missing_column_names_the_file_and_column() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("streamlines_00.csv"), "line,x\n0,1\n").unwrap();
        let err = read_streamlines(dir.path(), 0).unwrap_err().to_string();
        assert!(
            err.contains("streamlines_00.csv") && err.contains("`y`"),
            "{err}"
        );
    }

    #[test]
    fn malformed_json_reports_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = layout::metrics_json(dir.path());
        fs::write(&path, "{\n  \"mean_error\": oops\n}").unwrap();
        let err = read_metrics(dir.path()).unwrap_err().to_string();
        assert!(err.contains("metrics.json: line 2"), "{err}");
    }
}
