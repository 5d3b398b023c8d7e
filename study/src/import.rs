//! `wetbed study --import RUNS.csv`: runs another code made (a sweep),
//! post-processed and tabulated as a study of wetbed's own would be.
//!
//! RUNS.csv has a header and one row per run, comma-separated (a cell in
//! double quotes may hold commas: `"0,2"`):
//!
//! | column | meaning |
//! | --- | --- |
//! | `folder` | the run's folder (required), relative to RUNS.csv's folder |
//! | `format` | `wetbed`, `csv`, `dualsphysics-csv`, `vtk` (default `wetbed`) |
//! | `columns`, `times`, `tank` | as `wetbed post` takes them (`times` relative to RUNS.csv's folder) |
//! | `id` | the case id (default: the folder's name) |
//! | any other | a parameter of the run: a number when it reads as one, else text; empty leaves it unset |
//!
//! Each run is one case of `STUDY_DIR/cases/<id>/`: its `post/` (the run's
//! own folder is only read), `import.json` (where it came from, its dumps
//! and fluid particles) and the study's record, written last. The record's
//! case is the run's parameters and its post key the post options and the
//! source, so a study run again posts only the runs whose row or options
//! changed (resumable as a case is). Figure 9 of the report groups by the
//! parameters that vary.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wetbed_io::layout;

use crate::progress::CaseProgress;
use serde::Serialize;
use serde_json::{Value, json};

use super::engine::PostSettings;
use super::matrix::{Case, Params, folder_name_problem};
use super::runner::CaseEngine;
use crate::error::StudyError;
use wetbed_postproc::read::{FORMATS, SourceOptions, parse_tank};

/// File name of an imported case's record of its source.
pub const IMPORT_FILE: &str = "import.json";

/// The columns of RUNS.csv that describe the source, not a parameter.
const SOURCE_COLUMNS: [&str; 6] = ["id", "folder", "format", "columns", "times", "tank"];

/// One run of RUNS.csv.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImportedRun {
    /// The case id.
    pub id: String,
    /// The line of RUNS.csv it came from (1-based).
    #[serde(skip)]
    pub line: usize,
    /// The run's folder.
    pub folder: PathBuf,
    /// The dump format.
    pub format: String,
    /// The column mapping of csv/vtk dumps.
    pub columns: Option<String>,
    /// The times file.
    pub times: Option<PathBuf>,
    /// The tank walls, m.
    pub tank: Option<(f64, f64)>,
    /// The run's parameters.
    #[serde(skip)]
    pub params: Params,
}

impl ImportedRun {
    /// The case the study runner computes.
    pub fn case(&self) -> Case {
        Case {
            id: self.id.clone(),
            choice: Vec::new(),
            params: self.params.clone(),
        }
    }
}

/// Splits a CSV line at commas outside double quotes (`""` inside quotes
/// is one quote); `None` when a quote is left open.
fn split_csv(line: &str) -> Option<Vec<String>> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                cells.last_mut()?.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(String::new()),
            (c, _) => cells.last_mut()?.push(c),
        }
    }
    (!quoted).then(|| cells.into_iter().map(|c| c.trim().to_string()).collect())
}

/// A parameter cell: a number when it reads as one (whole numbers as
/// integers), else text; NaN and infinities are refused.
fn parameter_value(cell: &str) -> Result<Value, String> {
    match cell.parse::<f64>() {
        Ok(v) if !v.is_finite() => Err(format!("expected a finite number or text, found {cell:?}")),
        Ok(v) if v.fract() == 0.0 && v.abs() < 1e15 => Ok(Value::from(v as i64)),
        Ok(v) => Ok(Value::from(v)),
        Err(_) => Ok(Value::from(cell)),
    }
}

/// Refuses a parameter column that mixes numbers and text (a typo in a
/// number), naming the first cell that differs from the column's first.
fn check_column_kinds(runs: &[ImportedRun]) -> Result<(), String> {
    let names: std::collections::BTreeSet<&String> =
        runs.iter().flat_map(|r| r.params.keys()).collect();
    for name in names {
        let mut first: Option<(&ImportedRun, bool)> = None;
        for run in runs {
            let Some(value) = run.params.get(name) else {
                continue;
            };
            match first {
                None => first = Some((run, value.is_number())),
                Some((earlier, numeric)) if numeric != value.is_number() => {
                    let kind = |n: bool| if n { "a number" } else { "text" };
                    return Err(format!(
                        "line {}: column {name}: expected {} like line {}'s, found {value}",
                        run.line,
                        kind(numeric),
                        earlier.line
                    ));
                }
                Some(_) => {}
            }
        }
    }
    Ok(())
}

/// Reads RUNS.csv; every problem is bad input naming the file, the line
/// and the column.
pub fn read_runs(path: &Path) -> crate::Result<Vec<ImportedRun>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| StudyError::input(format!("{}: {e}", path.display())))?;
    // Spreadsheets save CSV with a byte-order mark, which would otherwise
    // turn the first column's name into a parameter.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let base = path.parent().unwrap_or(Path::new("."));
    let fail = |line: usize, message: String| {
        StudyError::input(format!("{}: line {line}: {message}", path.display()))
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(StudyError::input(format!(
            "{}: empty file: expected a header naming the columns (folder, format, ...)",
            path.display()
        )));
    };
    let names =
        split_csv(header).ok_or_else(|| fail(header_line, "a quote is left open".into()))?;
    if !names.iter().any(|n| n == "folder") {
        return Err(fail(
            header_line,
            format!("no `folder` column in the header {header:?}: expected folder, format, ..."),
        ));
    }
    if let Some(name) = names
        .iter()
        .enumerate()
        .find(|(k, n)| n.is_empty() || names[..*k].contains(n))
        .map(|(_, n)| n)
    {
        return Err(fail(
            header_line,
            format!("column name {name:?} is empty or repeated"),
        ));
    }
    if let Some(name) = names
        .iter()
        .find(|n| wetbed_reports::table::is_fixed_column(n))
    {
        return Err(fail(
            header_line,
            format!("parameter {name:?} has the name of a study-table column: rename it"),
        ));
    }
    let mut runs: Vec<ImportedRun> = Vec::new();
    for (line, row) in lines {
        let cells = split_csv(row).ok_or_else(|| fail(line, "a quote is left open".into()))?;
        if cells.len() != names.len() {
            return Err(fail(
                line,
                format!(
                    "{} cells, the header has {} columns",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let run = run_of_row(&names, &cells, base).map_err(|(column, why)| {
            fail(
                line,
                format!("column {} ({}): {why}", column + 1, names[column]),
            )
        })?;
        if let Some(earlier) = runs.iter().find(|r| r.id == run.id) {
            return Err(fail(
                line,
                format!(
                    "case id {:?} repeats line {}'s: give an `id` column",
                    run.id, earlier.line
                ),
            ));
        }
        runs.push(ImportedRun { line, ..run });
    }
    if runs.is_empty() {
        return Err(StudyError::input(format!(
            "{}: no runs: expected one row per run after the header",
            path.display()
        )));
    }
    check_column_kinds(&runs).map_err(|e| StudyError::input(format!("{}: {e}", path.display())))?;
    Ok(runs)
}

/// The run of one row; an error is the column (0-based) and why.
fn run_of_row(
    names: &[String],
    cells: &[String],
    base: &Path,
) -> Result<ImportedRun, (usize, String)> {
    let at = |name: &str| names.iter().position(|n| n == name);
    let cell = |name: &str| {
        at(name)
            .map(|k| cells[k].as_str())
            .filter(|c| !c.is_empty())
    };
    let folder_column = at("folder").expect("checked in the header");
    let folder = cell("folder")
        .map(|f| base.join(f))
        .ok_or((folder_column, "expected the run's folder".to_string()))?;
    // Absolute, so the record (and whether the run must be posted again)
    // does not depend on where the study is started from.
    let folder = std::fs::canonicalize(&folder)
        .ok()
        .filter(|f| f.is_dir())
        .ok_or((
            folder_column,
            format!("{} is not a folder", folder.display()),
        ))?;
    let format = cell("format").unwrap_or("wetbed").to_string();
    let tank = match cell("tank") {
        Some(text) => Some(parse_tank(text).map_err(|e| (at("tank").unwrap(), e))?),
        None => None,
    };
    let times = match cell("times") {
        Some(t) => Some(
            std::fs::canonicalize(base.join(t))
                .ok()
                .filter(|t| t.is_file())
                .ok_or((at("times").unwrap(), format!("{t} is not a file")))?,
        ),
        None => None,
    };
    let columns = cell("columns").map(str::to_string);
    SourceOptions::named(&format, columns.as_deref(), times.clone(), tank).map_err(|e| {
        let column = if FORMATS.contains(&format.as_str()) {
            at("columns")
        } else {
            at("format")
        };
        (column.unwrap_or(folder_column), e)
    })?;
    let id = match cell("id") {
        Some(id) => id.to_string(),
        None => folder
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
    };
    if let Some(problem) = folder_name_problem(&id) {
        let column = at("id").unwrap_or(folder_column);
        return Err((
            column,
            format!("case id {id:?} cannot be a folder name: {problem}"),
        ));
    }
    let params = names
        .iter()
        .zip(cells)
        .enumerate()
        .filter(|(_, (name, cell))| !SOURCE_COLUMNS.contains(&name.as_str()) && !cell.is_empty())
        .map(|(k, (name, cell))| Ok((name.clone(), parameter_value(cell).map_err(|e| (k, e))?)))
        .collect::<Result<Params, (usize, String)>>()?;
    Ok(ImportedRun {
        id,
        line: 0,
        folder,
        format,
        columns,
        times,
        tank,
        params,
    })
}

/// The post-processor on imported runs (there is nothing to simulate).
pub struct ImportEngine {
    post: PostSettings,
    runs: BTreeMap<String, ImportedRun>,
}

impl ImportEngine {
    /// An engine for `runs` post-processed with `post`.
    pub fn new(post: PostSettings, runs: &[ImportedRun]) -> Self {
        ImportEngine {
            post,
            runs: runs.iter().map(|r| (r.id.clone(), r.clone())).collect(),
        }
    }

    fn run_of(&self, dir: &Path) -> Result<&ImportedRun, String> {
        let id = dir.file_name().map(|n| n.to_string_lossy().into_owned());
        id.and_then(|id| self.runs.get(&id))
            .ok_or_else(|| format!("{} is not an imported run", dir.display()))
    }
}

impl CaseEngine for ImportEngine {
    fn canonical_case(&self, case: &Value) -> Result<Value, String> {
        Ok(case.clone())
    }

    fn post_key(&self) -> Value {
        serde_json::to_value(&self.post).unwrap_or(Value::Null)
    }

    fn case_post_key(&self, case: &Case) -> Value {
        json!({ "post": self.post, "source": self.runs.get(&case.id) })
    }

    /// The other code's run is finished by definition: its parameters.
    fn finished_case(&self, dir: &Path) -> Option<Value> {
        self.run_of(dir)
            .ok()
            .map(|r| Value::Object(r.params.clone()))
    }

    fn run(&self, _params: &Params, dir: &Path, _bar: &dyn CaseProgress) -> Result<(), String> {
        Err(format!(
            "{}: an imported run is post-processed, never simulated",
            dir.display()
        ))
    }

    fn post(&self, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String> {
        let run = self.run_of(dir)?;
        let source = SourceOptions::named(
            &run.format,
            run.columns.as_deref(),
            run.times.clone(),
            run.tank,
        )?;
        let opened = wetbed_postproc::read::RunSource::open(&run.folder, &source)
            .map_err(|e| e.to_string())?;
        let fluid_particles = opened.load(0).map_err(|e| e.to_string())?.len();
        let defaults = wetbed_postproc::PostOptions::default();
        let options = wetbed_postproc::PostOptions {
            reference: self.post.reference.clone(),
            shift: wetbed_postproc::Shift::Fixed(self.post.shift),
            grid: self.post.grid.unwrap_or(defaults.grid),
            out: Some(layout::post_dir(dir)),
            source,
            ..defaults
        };
        let progress = |done: usize, total: usize| {
            bar.fraction(done as u64, total.max(1) as u64);
            bar.message(&format!("post {done}/{total}"));
        };
        wetbed_postproc::post_run(&run.folder, &options, &progress).map_err(|e| e.to_string())?;
        let record = json!({
            "folder": run.folder,
            "format": run.format,
            "columns": run.columns,
            "times": run.times,
            "tank": run.tank,
            "dumps": opened.dumps.len(),
            "fluid_particles": fluid_particles,
        });
        let text = serde_json::to_string_pretty(&record).map_err(|e| e.to_string())?;
        super::store::write_atomic(&dir.join(IMPORT_FILE), text.as_bytes())
            .map_err(|e| format!("{}: {e}", dir.join(IMPORT_FILE).display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_cells_keep_their_commas() {
        assert_eq!(
            split_csv(r#"a, "0,2" ,"say ""hi""","#).unwrap(),
            ["a", "0,2", r#"say "hi""#, ""]
        );
        assert_eq!(split_csv(r#"a,"open"#), None);
    }

    #[test]
    fn parameter_cells_are_numbers_when_they_read_as_one() {
        assert_eq!(parameter_value("4"), Ok(json!(4)));
        assert_eq!(parameter_value("0.0063"), Ok(json!(0.0063)));
        assert_eq!(parameter_value("wendland"), Ok(json!("wendland")));
        assert!(parameter_value("NaN").is_err());
    }
}
