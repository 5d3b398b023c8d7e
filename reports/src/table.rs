//! The study table: one row per case, written as `study.parquet` and
//! `study.csv` (contract 5 of ARCHITECTURE.md) and read back from the Parquet.
//!
//! Column order: `case_id`, `status`, `failure`, every parameter (sorted by
//! name), `particles`, `steps`, `wall_time_s`, `mean_error`,
//! `mean_error_low`, `mean_error_high` (the error band: post's errors against
//! the profile moved by -/+ the digitising scatter), `mean_error_floor` (the
//! metric's own floor at the case's d0), `pressure_noise_pa`
//! (the probe's noise), then `error_00..`, `front_00..`, `t_exp_00..` (one
//! per reference time). A table written before the band and the noise
//! existed reads back with them missing. A
//! parameter's column type follows its values: all integers give Int64, all
//! numbers Float64 (integers widened, so they read back as floats), all
//! booleans Boolean, all strings String; anything else (lists, tables, mixed
//! types) is stored as JSON text in a String column, and a String cell that
//! holds a JSON list or table reads back as that value. A case without a
//! parameter, a missing per-time value and a failed case's numbers are nulls.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use polars::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ReportError;
use crate::atomic::write_atomically;

/// File name of the Parquet study table inside the study directory.
pub const STUDY_PARQUET: &str = "study.parquet";
/// File name of the CSV study table inside the study directory.
pub const STUDY_CSV: &str = "study.csv";

/// The fixed columns before the parameters.
const LEADING: [&str; 3] = ["case_id", "status", "failure"];
/// The fixed columns after the parameters.
const TRAILING: [&str; 8] = [
    "particles",
    "steps",
    "wall_time_s",
    "mean_error",
    "mean_error_low",
    "mean_error_high",
    "mean_error_floor",
    "pressure_noise_pa",
];
/// Prefixes of the per-reference-time columns, in table order.
const PER_TIME: [&str; 3] = ["error", "front", "t_exp"];

/// Status of a finished case.
pub const STATUS_OK: &str = "ok";
/// Status of a case whose run or post-processing failed.
pub const STATUS_FAILED: &str = "failed";

/// One case of a study, as a row of the study table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyRow {
    /// The stable case id (the directory name under `cases/`).
    pub case_id: String,
    /// `"ok"` or `"failed"`.
    pub status: String,
    /// Why the case failed (`None` when it is ok).
    pub failure: Option<String>,
    /// Every case parameter, flattened (`eos`, `res`, `q1`, ...).
    pub params: BTreeMap<String, serde_json::Value>,
    /// Number of fluid particles.
    pub particles: u64,
    /// Number of time steps taken.
    pub steps: u64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Mean overlap error over the reference times (fraction), docs/metric.md §5.6.
    pub mean_error: Option<f64>,
    /// Lower end of the error band (fraction): the smallest of the mean
    /// errors against the profile as digitised and moved down and up by the
    /// digitising scatter (`post/metrics.json` `mean_error_low`).
    pub mean_error_low: Option<f64>,
    /// Upper end of the error band (fraction): the largest of the three.
    pub mean_error_high: Option<f64>,
    /// The metric's floor at the case's d0 (fraction): the reference's own
    /// water sampled at d0 and scored against itself (`post/metrics.json`
    /// `floor.mean_error`); no case at that d0 can score lower.
    #[serde(default)]
    pub mean_error_floor: Option<f64>,
    /// Pressure noise at the probe: the standard deviation of the
    /// high-pass part of `probe.csv`, Pa; `None` without a probe.
    pub pressure_noise_pa: Option<f64>,
    /// Overlap error per reference time (fraction), in reference order.
    pub errors: Vec<f64>,
    /// Simulated wave-front position per reference time, m from the left wall.
    pub fronts: Vec<f64>,
    /// Experimental times of the reference profiles, s.
    pub t_exp: Vec<f64>,
}

impl StudyRow {
    /// True when the case finished and was post-processed.
    pub fn is_ok(&self) -> bool {
        self.status == STATUS_OK
    }

    /// The per-time series of this row, in the order of [`PER_TIME`].
    fn per_time(&self) -> [&[f64]; 3] {
        [&self.errors, &self.fronts, &self.t_exp]
    }
}

/// Name of the `k`-th per-time column with `prefix` (`error_03`).
fn per_time_column(prefix: &str, k: usize) -> String {
    format!("{prefix}_{k:02}")
}

/// True when `name` is one of the table's own (non-parameter) columns.
pub fn is_fixed_column(name: &str) -> bool {
    LEADING.contains(&name)
        || TRAILING.contains(&name)
        || PER_TIME.iter().any(|p| {
            name.strip_prefix(p)
                .and_then(|rest| rest.strip_prefix('_'))
                .is_some_and(|digits| digits.chars().all(|c| c.is_ascii_digit()))
        })
}

/// Builds the polars column of one parameter from its values in every row.
fn param_column(name: &str, values: &[Option<&serde_json::Value>]) -> Column {
    use serde_json::Value;
    let present = || values.iter().flatten();
    let name: PlSmallStr = name.into();
    if present().all(|v| v.is_i64()) {
        let cells: Vec<Option<i64>> = values.iter().map(|v| v.and_then(Value::as_i64)).collect();
        Column::new(name, cells)
    } else if present().all(|v| v.is_number()) {
        let cells: Vec<Option<f64>> = values.iter().map(|v| v.and_then(Value::as_f64)).collect();
        Column::new(name, cells)
    } else if present().all(|v| v.is_boolean()) {
        let cells: Vec<Option<bool>> = values.iter().map(|v| v.and_then(Value::as_bool)).collect();
        Column::new(name, cells)
    } else {
        let cells: Vec<Option<String>> = values
            .iter()
            .map(|v| {
                v.map(|v| match v {
                    Value::String(s) => s.clone(),
                    other => other.to_string(),
                })
            })
            .collect();
        Column::new(name, cells)
    }
}

/// Reads one optional number of a row.
type RowNumber = fn(&StudyRow) -> Option<f64>;

/// Builds the data frame of the study table.
fn study_frame(rows: &[StudyRow]) -> Result<DataFrame, String> {
    let param_names: std::collections::BTreeSet<&String> =
        rows.iter().flat_map(|r| r.params.keys()).collect();
    if let Some(bad) = param_names.iter().find(|n| is_fixed_column(n)) {
        return Err(format!(
            "parameter `{bad}` has the name of a study-table column; rename the parameter"
        ));
    }
    let text = |f: fn(&StudyRow) -> Option<String>| rows.iter().map(f).collect::<Vec<_>>();
    let mut columns = vec![
        Column::new("case_id".into(), text(|r| Some(r.case_id.clone()))),
        Column::new("status".into(), text(|r| Some(r.status.clone()))),
        Column::new("failure".into(), text(|r| r.failure.clone())),
    ];
    for name in &param_names {
        let values: Vec<_> = rows.iter().map(|r| r.params.get(*name)).collect();
        columns.push(param_column(name, &values));
    }
    columns.push(Column::new(
        "particles".into(),
        rows.iter().map(|r| r.particles).collect::<Vec<u64>>(),
    ));
    columns.push(Column::new(
        "steps".into(),
        rows.iter().map(|r| r.steps).collect::<Vec<u64>>(),
    ));
    columns.push(Column::new(
        "wall_time_s".into(),
        rows.iter().map(|r| r.wall_time_s).collect::<Vec<f64>>(),
    ));
    let optional: [(&str, RowNumber); 5] = [
        ("mean_error", |r| r.mean_error),
        ("mean_error_low", |r| r.mean_error_low),
        ("mean_error_high", |r| r.mean_error_high),
        ("mean_error_floor", |r| r.mean_error_floor),
        ("pressure_noise_pa", |r| r.pressure_noise_pa),
    ];
    for (name, value) in optional {
        let cells: Vec<Option<f64>> = rows.iter().map(value).collect();
        columns.push(Column::new(name.into(), cells));
    }
    for (i, prefix) in PER_TIME.iter().enumerate() {
        let times = rows
            .iter()
            .map(|r| r.per_time()[i].len())
            .max()
            .unwrap_or(0);
        for k in 0..times {
            let cells: Vec<Option<f64>> = rows
                .iter()
                .map(|r| r.per_time()[i].get(k).copied().filter(|v| !v.is_nan()))
                .collect();
            columns.push(Column::new(per_time_column(prefix, k).into(), cells));
        }
    }
    DataFrame::new(rows.len(), columns).map_err(|e| e.to_string())
}

/// Writes `study.parquet` and `study.csv` into `study_dir`, each atomically
/// (temporary file in the same directory, then rename). Rows are written in
/// the order given. NaN per-time values are written as nulls.
pub fn write_study_table(study_dir: &Path, rows: &[StudyRow]) -> Result<(), ReportError> {
    fs::create_dir_all(study_dir).map_err(|e| ReportError::io(study_dir, e))?;
    let parquet_path = study_dir.join(STUDY_PARQUET);
    let csv_path = study_dir.join(STUDY_CSV);
    let mut frame = study_frame(rows).map_err(|m| ReportError::content(&parquet_path, m))?;
    write_atomically(&parquet_path, |w| {
        ParquetWriter::new(w)
            .finish(&mut frame)
            .map(|_| ())
            .map_err(|e| ReportError::table(&parquet_path, e))
    })?;
    write_atomically(&csv_path, |w| {
        CsvWriter::new(w)
            .include_header(true)
            .finish(&mut frame)
            .map_err(|e| ReportError::table(&csv_path, e))
    })
}

/// Reads the study table back from `study_dir/study.parquet`.
pub fn read_study_table(study_dir: &Path) -> Result<Vec<StudyRow>, ReportError> {
    let path = study_dir.join(STUDY_PARQUET);
    let file = fs::File::open(&path).map_err(|e| ReportError::io(&path, e))?;
    let frame = ParquetReader::new(file)
        .finish()
        .map_err(|e| ReportError::table(&path, e))?;
    rows_from_frame(&frame).map_err(|m| ReportError::content(&path, m))
}

/// A typed view of one column, for reading cells by row.
struct ColumnReader<'a> {
    column: &'a Column,
}

impl<'a> ColumnReader<'a> {
    fn find(frame: &'a DataFrame, name: &str) -> Result<Self, String> {
        frame
            .column(name)
            .map(|column| Self { column })
            .map_err(|_| format!("missing column `{name}`"))
    }

    fn cell(&self, row: usize) -> Result<AnyValue<'a>, String> {
        self.column
            .get(row)
            .map_err(|e| format!("column `{}`, row {}: {e}", self.column.name(), row + 1))
    }

    fn text(&self, row: usize) -> Result<Option<String>, String> {
        match self.cell(row)? {
            AnyValue::Null => Ok(None),
            AnyValue::String(s) => Ok(Some(s.to_owned())),
            AnyValue::StringOwned(s) => Ok(Some(s.to_string())),
            other => Err(self.unexpected(row, "text", &other)),
        }
    }

    fn number(&self, row: usize) -> Result<Option<f64>, String> {
        let value = self.cell(row)?;
        if value.is_null() {
            return Ok(None);
        }
        value
            .extract::<f64>()
            .map(Some)
            .ok_or_else(|| self.unexpected(row, "a number", &value))
    }

    fn count(&self, row: usize) -> Result<u64, String> {
        let value = self.cell(row)?;
        value
            .extract::<u64>()
            .ok_or_else(|| self.unexpected(row, "a non-negative integer", &value))
    }

    fn json(&self, row: usize) -> Result<Option<serde_json::Value>, String> {
        use serde_json::Value;
        Ok(match self.cell(row)? {
            AnyValue::Null => None,
            AnyValue::Boolean(b) => Some(Value::Bool(b)),
            AnyValue::Int64(i) => Some(Value::from(i)),
            AnyValue::Float64(f) => Some(Value::from(f)),
            AnyValue::String(s) => Some(text_param(s)),
            AnyValue::StringOwned(s) => Some(text_param(&s)),
            other => {
                let number = other.extract::<f64>();
                Some(
                    number
                        .map(Value::from)
                        .ok_or_else(|| self.unexpected(row, "a number, boolean or text", &other))?,
                )
            }
        })
    }

    fn unexpected(&self, row: usize, expected: &str, found: &AnyValue) -> String {
        format!(
            "column `{}`, row {}: expected {expected}, found {found:?}",
            self.column.name(),
            row + 1
        )
    }
}

/// A String parameter cell: a JSON list or table is parsed back, any other
/// text is the string itself.
fn text_param(text: &str) -> serde_json::Value {
    let trimmed = text.trim_start();
    let looks_like_json = trimmed.starts_with('[') || trimmed.starts_with('{');
    if looks_like_json && let Ok(value) = serde_json::from_str(text) {
        return value;
    }
    serde_json::Value::String(text.to_owned())
}

/// Reads every row of a study frame; parameters are the columns between
/// `failure` and `particles`.
fn rows_from_frame(frame: &DataFrame) -> Result<Vec<StudyRow>, String> {
    let names: Vec<String> = frame
        .get_column_names()
        .iter()
        .map(|n| n.to_string())
        .collect();
    let first_param = names
        .iter()
        .position(|n| n == "failure")
        .ok_or("missing column `failure`")?
        + 1;
    let end_param = names
        .iter()
        .position(|n| n == "particles")
        .ok_or("missing column `particles`")?;
    let params: Vec<ColumnReader> = names[first_param..end_param]
        .iter()
        .map(|n| ColumnReader::find(frame, n))
        .collect::<Result<_, _>>()?;
    let col = |n: &str| ColumnReader::find(frame, n);
    let (case_id, status, failure) = (col("case_id")?, col("status")?, col("failure")?);
    let (particles, steps) = (col("particles")?, col("steps")?);
    let (wall_time, mean_error) = (col("wall_time_s")?, col("mean_error")?);
    // Columns added after the first studies were written: absent is empty.
    let later = |n: &str| ColumnReader::find(frame, n).ok();
    let (low, high) = (later("mean_error_low"), later("mean_error_high"));
    let noise = later("pressure_noise_pa");
    let floor = later("mean_error_floor");
    let optional = |reader: &Option<ColumnReader>, row: usize| match reader {
        Some(r) => r.number(row),
        None => Ok(None),
    };
    let per_time: Vec<Vec<ColumnReader>> = PER_TIME
        .iter()
        .map(|prefix| {
            (0..)
                .map(|k| per_time_column(prefix, k))
                .take_while(|n| names.contains(n))
                .map(|n| ColumnReader::find(frame, &n))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()?;
    (0..frame.height())
        .map(|row| {
            let series = |i: usize| -> Result<Vec<f64>, String> {
                let mut values = per_time[i]
                    .iter()
                    .map(|c| c.number(row))
                    .collect::<Result<Vec<_>, _>>()?;
                while values.last() == Some(&None) {
                    values.pop();
                }
                Ok(values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
            };
            let mut param_values = BTreeMap::new();
            for reader in &params {
                if let Some(value) = reader.json(row)? {
                    param_values.insert(reader.column.name().to_string(), value);
                }
            }
            Ok(StudyRow {
                case_id: case_id.text(row)?.ok_or("case_id is empty")?,
                status: status.text(row)?.ok_or("status is empty")?,
                failure: failure.text(row)?,
                params: param_values,
                particles: particles.count(row)?,
                steps: steps.count(row)?,
                wall_time_s: wall_time.number(row)?.unwrap_or(f64::NAN),
                mean_error: mean_error.number(row)?,
                mean_error_low: optional(&low, row)?,
                mean_error_high: optional(&high, row)?,
                mean_error_floor: optional(&floor, row)?,
                pressure_noise_pa: optional(&noise, row)?,
                errors: series(0)?,
                fronts: series(1)?,
                t_exp: series(2)?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn row(id: &str, eos: &str, res: i64, q1: f64, ok: bool) -> StudyRow {
        let params = BTreeMap::from([
            ("eos".to_owned(), json!(eos)),
            ("res".to_owned(), json!(res)),
            ("q1".to_owned(), json!(q1)),
            ("vtk".to_owned(), json!(false)),
            ("at".to_owned(), json!([0.1, 0.2])),
        ]);
        StudyRow {
            case_id: id.to_owned(),
            status: if ok { STATUS_OK } else { STATUS_FAILED }.to_owned(),
            failure: (!ok).then(|| "blew up at t = 0.12 s".to_owned()),
            params,
            particles: 4550,
            steps: if ok { 1234 } else { 0 },
            wall_time_s: 1.5,
            mean_error: ok.then_some(0.25),
            mean_error_low: ok.then_some(0.2),
            mean_error_high: ok.then_some(0.31),
            mean_error_floor: ok.then_some(0.04),
            pressure_noise_pa: ok.then_some(1520.5),
            errors: if ok { vec![0.2, 0.3] } else { vec![] },
            fronts: if ok { vec![0.9, 1.1] } else { vec![] },
            t_exp: if ok { vec![0.156, 0.219] } else { vec![] },
        }
    }

    #[test]
    fn table_round_trips_through_parquet() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![
            row("morris_res4", "morris", 4, 0.1, true),
            row("tait_res5", "tait", 5, 1.0, false),
        ];
        write_study_table(dir.path(), &rows).unwrap();
        assert_eq!(read_study_table(dir.path()).unwrap(), rows);
    }

    #[test]
    fn csv_has_the_contract_columns_in_order() {
        let dir = tempfile::tempdir().unwrap();
        write_study_table(dir.path(), &[row("a", "morris", 4, 0.1, true)]).unwrap();
        let csv = fs::read_to_string(dir.path().join(STUDY_CSV)).unwrap();
        let header = csv.lines().next().unwrap();
        assert_eq!(
            header,
            "case_id,status,failure,at,eos,q1,res,vtk,particles,steps,wall_time_s,\
             mean_error,mean_error_low,mean_error_high,mean_error_floor,pressure_noise_pa,\
             error_00,error_01,front_00,front_01,t_exp_00,t_exp_01"
        );
    }

    #[test]
    fn missing_values_become_nulls_and_nan() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = row("a", "morris", 4, 0.1, true);
        a.errors = vec![f64::NAN, 0.3, 0.4];
        a.params.remove("q1");
        let b = row("b", "tait", 4, 1.0, true);
        write_study_table(dir.path(), &[a.clone(), b]).unwrap();
        let back = read_study_table(dir.path()).unwrap();
        assert!(back[0].errors[0].is_nan());
        assert_eq!(back[0].errors[1..], [0.3, 0.4]);
        assert_eq!(back[1].errors, vec![0.2, 0.3], "trailing nulls are dropped");
        assert!(!back[0].params.contains_key("q1"));
    }

    #[test]
    fn a_parameter_named_like_a_column_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = row("a", "morris", 4, 0.1, true);
        a.params.insert("steps".to_owned(), json!(3));
        let err = write_study_table(dir.path(), &[a]).unwrap_err();
        assert!(err.to_string().contains("`steps`"), "{err}");
    }

    /// A study table written before the error band and the noise existed.
    #[test]
    fn a_table_without_the_later_columns_reads_with_them_empty() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![row("a", "morris", 4, 0.1, true)];
        let mut frame = study_frame(&rows).unwrap().drop_many([
            "mean_error_low",
            "mean_error_high",
            "pressure_noise_pa",
        ]);
        let file = fs::File::create(dir.path().join(STUDY_PARQUET)).unwrap();
        ParquetWriter::new(file).finish(&mut frame).unwrap();
        let back = read_study_table(dir.path()).unwrap();
        assert_eq!(back[0].mean_error, Some(0.25));
        let later = (
            back[0].mean_error_low,
            back[0].mean_error_high,
            back[0].pressure_noise_pa,
        );
        assert_eq!(later, (None, None, None));
    }

    #[test]
    fn a_missing_table_names_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let err = read_study_table(dir.path()).unwrap_err();
        assert!(err.to_string().contains("study.parquet"), "{err}");
    }
}
