//! The rows of the study table, gathered from every case directory of a
//! study (whichever shard or run made it), for `wetbed_reports`.
//!
//! A case is in the table once the study has recorded it (ok or failed).
//! Every other folder under `cases/` is left out with its reason, which the
//! study prints: a case still running or killed half way (no record yet), a
//! record that does not read, a hidden folder (no case id starts with a
//! dot). The numbers come from the case's run manifest (particles, steps,
//! wall time; an imported run's import record gives its particles) and its
//! metrics (errors, error band, fronts, pressure noise): a missing file is a
//! missing cell, but a file that is there and malformed is an error naming
//! it (exit code 2), never a silently empty row.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;
use wetbed_io::Found as _;
use wetbed_io::layout;
use wetbed_io::run_json::RunManifest;
use wetbed_postproc::Metrics;
use wetbed_reports::StudyRow;
use wetbed_reports::case_files::read_json;
use wetbed_reports::table::{STATUS_FAILED, STATUS_OK};

use super::store::{CaseRecord, CaseStatus, StudyDir, record_state};
use crate::error::StudyError;

/// A folder under `cases/` that is not in the table, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LeftOut {
    /// The folder's name.
    pub folder: String,
    /// Why it is not in the table.
    pub reason: String,
}

/// The table's rows and the folders left out of it.
#[derive(Clone, Debug, Default)]
pub struct Gathered {
    /// One row per recorded case, sorted by id.
    pub rows: Vec<StudyRow>,
    /// Every other folder of `cases/`, sorted by name.
    pub left_out: Vec<LeftOut>,
}

/// The part of an imported run's import record the table needs (it has
/// no run manifest: no steps, no wall time).
#[derive(Deserialize, Default)]
#[serde(default)]
struct ImportFacts {
    fluid_particles: u64,
}

/// One row per recorded case under `STUDY_DIR/cases`, sorted by id, and
/// every other folder with the reason it is left out. A malformed file of a
/// recorded case is an error naming it.
pub fn rows(study: &StudyDir) -> crate::Result<Gathered> {
    let mut gathered = Gathered::default();
    for dir in study.case_dirs()? {
        let folder = dir
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let left_out = |reason: String| LeftOut {
            folder: folder.clone(),
            reason,
        };
        if folder.starts_with('.') {
            let why = "a hidden folder, not a case (no case id starts with a dot)";
            gathered.left_out.push(left_out(why.to_string()));
            continue;
        }
        match record_state(&dir) {
            Ok(Some(record)) => gathered.rows.push(row(&dir, record)?),
            Ok(None) => gathered.left_out.push(left_out(
                "unfinished: no study-case.json yet (running, killed, or another shard's)"
                    .to_string(),
            )),
            Err(why) => gathered.left_out.push(left_out(format!(
                "its record does not read ({why}); the next study run redoes the case"
            ))),
        }
    }
    Ok(gathered)
}

/// The row of a recorded case directory.
fn row(dir: &Path, record: CaseRecord) -> crate::Result<StudyRow> {
    let run: Option<RunManifest> = RunManifest::read(dir).found().map_err(StudyError::input)?;
    let import = read_json::<ImportFacts>(&dir.join(super::import::IMPORT_FILE))
        .map_err(StudyError::input)?;
    let particles = match (&import, &run) {
        (Some(import), _) => import.fluid_particles,
        (None, Some(run)) => run.particles.fluid as u64,
        (None, None) => 0,
    };
    let ok = record.status == CaseStatus::Ok;
    let metrics = match ok {
        true => Metrics::read(&layout::post_dir(dir)).map_err(StudyError::input)?,
        false => None,
    };
    let per_time = metrics.as_ref().map_or(&[][..], |m| &m.per_time[..]);
    Ok(StudyRow {
        case_id: record.id,
        status: if ok { STATUS_OK } else { STATUS_FAILED }.to_string(),
        failure: record.failure,
        params: parameters(&record.case),
        particles,
        steps: run.as_ref().map_or(0, |r| r.steps),
        wall_time_s: run.as_ref().map_or(0.0, |r| r.wall_time_s),
        mean_error: metrics.as_ref().map(|m| m.mean_error),
        mean_error_low: metrics.as_ref().and_then(|m| m.mean_error_low),
        mean_error_high: metrics.as_ref().and_then(|m| m.mean_error_high),
        mean_error_floor: metrics
            .as_ref()
            .and_then(|m| m.floor.as_ref())
            .map(|f| f.mean_error),
        pressure_noise_pa: metrics.as_ref().and_then(|m| m.pressure_noise_pa),
        errors: per_time.iter().map(|t| t.error).collect(),
        fronts: per_time
            .iter()
            .map(|t| t.front_sim.unwrap_or(f64::NAN))
            .collect(),
        t_exp: per_time.iter().map(|t| t.t_exp).collect(),
    })
}

/// Every parameter of the case but the unset ones (a `null` has no column type).
fn parameters(case: &Value) -> BTreeMap<String, Value> {
    case.as_object()
        .into_iter()
        .flatten()
        .filter(|(_, v)| !v.is_null())
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::write_record;
    use serde_json::json;
    use std::fs;

    #[test]
    fn rows_come_from_recorded_cases_only() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        study.prepare().unwrap();
        let ok = study.case_dir("a");
        fs::create_dir_all(layout::post_dir(&ok)).unwrap();
        let run = json!({"particles": {"fluid": 812}, "steps": 90, "wall_time_s": 1.5});
        fs::write(layout::run_json(&ok), run.to_string()).unwrap();
        let time = |t_exp: f64, error: f64, front_sim: Option<f64>| {
            json!({"t_exp": t_exp, "t_sim": t_exp - 0.043, "error": error, "exp_nodes": 100,
                   "mismatch_nodes": 20, "interpolated": false, "front_sim": front_sim,
                   "front_exp": null})
        };
        let metrics = json!({"mean_error": 0.25, "shift": 0.043, "grid_spacing": 0.001,
            "reference": "spheric-d38", "arc_radius": 0.01, "dummy_spacing": 0.005,
            "d0": 0.0095, "wetbed_version": "test", "window": [0.38, 2.0, 0.0, 0.3],
            "per_time": [time(0.156, 0.2, Some(0.61)), time(0.219, 0.3, None)]});
        fs::write(ok.join("post/metrics.json"), metrics.to_string()).unwrap();
        let record = CaseRecord {
            id: "a".into(),
            case: json!({"res": 4, "dp": null}),
            post: json!({}),
            status: CaseStatus::Ok,
            failure: None,
        };
        write_record(&ok, &record).unwrap();
        let failed = study.case_dir("b");
        fs::create_dir_all(&failed).unwrap();
        let record = CaseRecord {
            id: "b".into(),
            status: CaseStatus::Failed,
            failure: Some("run: blow-up".into()),
            ..record
        };
        write_record(&failed, &record).unwrap();
        fs::create_dir_all(study.case_dir("c-still-running")).unwrap();
        fs::create_dir_all(study.case_dir(".hidden")).unwrap();

        let Gathered { rows, left_out } = rows(&study).unwrap();
        let folders: Vec<&str> = left_out.iter().map(|l| l.folder.as_str()).collect();
        assert_eq!(folders, [".hidden", "c-still-running"]);
        assert!(left_out[1].reason.starts_with("unfinished"), "{left_out:?}");
        assert_eq!(rows.len(), 2);
        let a = &rows[0];
        assert_eq!((a.particles, a.steps, a.mean_error), (812, 90, Some(0.25)));
        assert_eq!(a.errors, [0.2, 0.3]);
        assert_eq!(a.t_exp, [0.156, 0.219]);
        assert!(a.fronts[1].is_nan());
        assert_eq!(a.params.keys().collect::<Vec<_>>(), ["res"]);
        let b = &rows[1];
        assert_eq!(
            (b.status.as_str(), b.failure.as_deref()),
            ("failed", Some("run: blow-up"))
        );
        assert_eq!(b.mean_error, None);
    }

    /// A recorded ok case whose metrics.json is malformed is an error that
    /// names the file and the place, not a row of empty cells.
    #[test]
    fn a_malformed_metrics_file_is_an_error_naming_it() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        study.prepare().unwrap();
        let dir = study.case_dir("a");
        fs::create_dir_all(layout::post_dir(&dir)).unwrap();
        fs::write(dir.join("post/metrics.json"), "{\"mean_error\": 0.2,").unwrap();
        let record = CaseRecord {
            id: "a".into(),
            case: json!({}),
            post: json!({}),
            status: CaseStatus::Ok,
            failure: None,
        };
        write_record(&dir, &record).unwrap();
        let err = format!("{:#}", rows(&study).unwrap_err());
        let path = dir.join("post/metrics.json");
        assert!(
            err.starts_with(&format!("{}: line 1", path.display())),
            "{err}"
        );
    }
}
