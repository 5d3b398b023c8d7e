//! The study directory on disk and what makes a study resumable.
//!
//! ```text
//! STUDY_DIR/study.json               the matrix as run (rewritten by every run)
//! STUDY_DIR/cases/<id>/              a normal run directory (run.json, dumps/, post/)
//! STUDY_DIR/cases/<id>/study-case.json   the study's record of the case
//! STUDY_DIR/cases/.trash-*           directories being deleted (a killed wipe)
//! ```
//!
//! The record says with which case parameters and post-processing options
//! the case was completed, and whether it ended ok or failed (with the
//! reason). It is written last, atomically, so a case killed half way has
//! no record that claims it is done. A case is skipped only when its record,
//! its `run.json` (status `finished`, same parameters) and its
//! `post/metrics.json` all agree.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use wetbed_io::layout;
use wetbed_io::run_json::{RunManifest, RunStatus};

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// File name of the study's record inside a case directory.
pub const RECORD_FILE: &str = layout::STUDY_CASE_JSON;

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaseStatus {
    /// Run and post-processing finished.
    Ok,
    /// The run or its post-processing failed; `failure` says why.
    Failed,
}

/// The study's record of one case (`cases/<id>/study-case.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// The case id.
    pub id: String,
    /// The canonical case configuration the case was computed with.
    pub case: Value,
    /// The post-processing options it was post-processed with.
    pub post: Value,
    /// Ok or failed.
    pub status: CaseStatus,
    /// Why it failed (`run: ...` or `post: ...`).
    pub failure: Option<String>,
}

/// What the study must do for one case.
#[derive(Clone, Debug, PartialEq)]
pub enum CasePlan {
    /// Finished with the same parameters and options: nothing to do.
    Done,
    /// Failed before with the same parameters and options (the reason).
    KnownFailure(String),
    /// The run is finished and current; only the post-processing is redone.
    PostOnly,
    /// Run from scratch (whatever is in the directory is wiped first).
    Run,
}

/// The study directory.
#[derive(Clone, Debug)]
pub struct StudyDir {
    root: PathBuf,
}

impl StudyDir {
    /// The study directory at `root` (nothing is created yet).
    pub fn new(root: impl Into<PathBuf>) -> Self {
        StudyDir { root: root.into() }
    }

    /// The directory itself.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `STUDY_DIR/cases`.
    pub fn cases_dir(&self) -> PathBuf {
        self.root.join(layout::CASES_DIR)
    }

    /// `STUDY_DIR/cases/<id>`.
    pub fn case_dir(&self, id: &str) -> PathBuf {
        self.cases_dir().join(id)
    }

    /// Creates `cases/` and removes the trash a killed study left behind.
    /// Best effort: another shard may be deleting the same trash right now.
    pub fn prepare(&self) -> io::Result<()> {
        fs::create_dir_all(self.cases_dir())?;
        for entry in fs::read_dir(self.cases_dir())?.flatten() {
            if entry.file_name().to_string_lossy().starts_with(".trash-") {
                let _ = fs::remove_dir_all(entry.path());
            }
        }
        Ok(())
    }

    /// Writes `study.json` atomically.
    pub fn write_study_json(&self, value: &Value) -> io::Result<()> {
        let text = serde_json::to_string_pretty(value).map_err(io::Error::other)?;
        write_atomic(&self.root.join(layout::STUDY_JSON), text.as_bytes())
    }

    /// Deletes a directory so that no half-deleted state is ever seen under
    /// its name: rename to a trash name in `cases/`, then delete.
    pub fn wipe(&self, dir: &Path) -> io::Result<()> {
        if !dir.exists() {
            return Ok(());
        }
        let trash = self.cases_dir().join(unique_name(".trash-"));
        fs::rename(dir, &trash)?;
        // Once renamed the directory is gone from its name, which is what
        // counts; trash that cannot be deleted now (another shard's
        // `prepare` may be at it) goes at the next start.
        let _ = fs::remove_dir_all(trash);
        Ok(())
    }

    /// The directories in `cases/` (whatever matrix or shard made them,
    /// hidden ones included: the table says why it leaves them out), sorted
    /// by name, without trash.
    pub fn case_dirs(&self) -> io::Result<Vec<PathBuf>> {
        let mut dirs = Vec::new();
        let Ok(entries) = fs::read_dir(self.cases_dir()) else {
            return Ok(dirs);
        };
        for entry in entries {
            let entry = entry?;
            let trash = entry.file_name().to_string_lossy().starts_with(".trash-");
            if entry.file_type()?.is_dir() && !trash {
                dirs.push(entry.path());
            }
        }
        dirs.sort();
        Ok(dirs)
    }
}

/// Reads a case's record; `None` when it is missing or unreadable (a record
/// that cannot be read cannot vouch for the case).
pub fn read_record(case_dir: &Path) -> Option<CaseRecord> {
    record_state(case_dir).ok().flatten()
}

/// A case's record: `Ok(None)` when there is none yet (the case is
/// unfinished), an error saying why when the file does not read.
pub fn record_state(case_dir: &Path) -> Result<Option<CaseRecord>, String> {
    let path = case_dir.join(RECORD_FILE);
    let text = match fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes a case's record atomically.
pub fn write_record(case_dir: &Path, record: &CaseRecord) -> io::Result<()> {
    let text = serde_json::to_string_pretty(record).map_err(io::Error::other)?;
    write_atomic(&case_dir.join(RECORD_FILE), text.as_bytes())
}

/// Decides what to do with a case.
///
/// `case` is the canonical configuration the case must have; `finished` is
/// the canonical configuration of the finished run the case directory
/// holds (`None`: none; the engine knows where a run is, see
/// `CaseEngine::finished_case`). `post` is the post-processing options.
pub fn plan_case(
    case_dir: &Path,
    case: &Value,
    post: &Value,
    finished: Option<Value>,
    retry_failed: bool,
) -> CasePlan {
    let run_current = finished.is_some_and(|stored| &stored == case);
    let record = read_record(case_dir).filter(|r| &r.case == case && &r.post == post);
    let post_done = layout::metrics_json(&layout::post_dir(case_dir)).is_file();
    match record {
        Some(r) if r.status == CaseStatus::Ok && run_current && post_done => CasePlan::Done,
        Some(r) if r.status == CaseStatus::Failed && !retry_failed => {
            CasePlan::KnownFailure(r.failure.unwrap_or_default())
        }
        _ if run_current => CasePlan::PostOnly,
        _ => CasePlan::Run,
    }
}

/// The case of the run manifest in `case_dir` when its run is finished.
pub fn finished_run_case(case_dir: &Path) -> Option<Value> {
    let run: RunManifest = RunManifest::read(case_dir).ok()?;
    (run.status == RunStatus::Finished).then_some(run.case)
}

/// Writes a file atomically and durably (the workspace's one writer,
/// [`wetbed_io::write_bytes_atomically`]), creating its directory first.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    wetbed_io::write_bytes_atomically(path, bytes)
}

/// A name no other thread or process of this machine is using right now.
fn unique_name(prefix: &str) -> String {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    format!("{prefix}{}-{n}", std::process::id())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// The case of the finished run in `dir`, as it stands.
    fn same(dir: &Path) -> Option<Value> {
        finished_run_case(dir)
    }

    fn finished_case(dir: &Path, case: &Value, post: &Value, status: CaseStatus) {
        fs::create_dir_all(layout::post_dir(dir)).unwrap();
        let run = json!({"status": "finished", "case": case});
        fs::write(layout::run_json(dir), run.to_string()).unwrap();
        fs::write(dir.join("post/metrics.json"), "{}").unwrap();
        let record = CaseRecord {
            id: "c".into(),
            case: case.clone(),
            post: post.clone(),
            status,
            failure: (status == CaseStatus::Failed).then(|| "post: boom".into()),
        };
        write_record(dir, &record).unwrap();
    }

    #[test]
    fn a_complete_case_is_done_and_any_change_is_noticed() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("c");
        let (case, post) = (json!({"res": 4}), json!({"shift": 0.043}));
        finished_case(&dir, &case, &post, CaseStatus::Ok);
        assert_eq!(
            plan_case(&dir, &case, &post, same(&dir), false),
            CasePlan::Done
        );
        // Other post options: the run stays, the post-processing is redone.
        let other_post = json!({"shift": 0.0});
        assert_eq!(
            plan_case(&dir, &case, &other_post, same(&dir), false),
            CasePlan::PostOnly
        );
        // Other parameters: run again.
        assert_eq!(
            plan_case(&dir, &json!({"res": 5}), &post, same(&dir), false),
            CasePlan::Run
        );
        // Post output gone: post again.
        fs::remove_file(dir.join("post/metrics.json")).unwrap();
        assert_eq!(
            plan_case(&dir, &case, &post, same(&dir), false),
            CasePlan::PostOnly
        );
    }

    #[test]
    fn an_unfinished_run_is_run_again() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("c");
        fs::create_dir_all(&dir).unwrap();
        let case = json!({"res": 4});
        let run = json!({"status": "running", "case": case});
        fs::write(layout::run_json(&dir), run.to_string()).unwrap();
        assert_eq!(
            plan_case(&dir, &case, &json!({}), same(&dir), false),
            CasePlan::Run
        );
        assert_eq!(
            plan_case(
                &tmp.path().join("none"),
                &case,
                &json!({}),
                same(&tmp.path().join("none")),
                false
            ),
            CasePlan::Run
        );
    }

    #[test]
    fn a_known_failure_is_kept_unless_retried() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("c");
        let (case, post) = (json!({"res": 4}), json!({}));
        finished_case(&dir, &case, &post, CaseStatus::Failed);
        assert_eq!(
            plan_case(&dir, &case, &post, same(&dir), false),
            CasePlan::KnownFailure("post: boom".into())
        );
        assert_eq!(
            plan_case(&dir, &case, &post, same(&dir), true),
            CasePlan::PostOnly
        );
    }

    #[test]
    fn the_stored_case_is_compared_in_canonical_form() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("c");
        let (case, post) = (json!({"res": 4, "cfl": 0.3}), json!({}));
        finished_case(&dir, &json!({"res": 4}), &post, CaseStatus::Ok);
        let record = CaseRecord {
            case: case.clone(),
            ..read_record(&dir).unwrap()
        };
        write_record(&dir, &record).unwrap();
        // The solver wrote {"res": 4}; canonical form fills the default cfl.
        let fill = |v: &Value| {
            let mut v = v.clone();
            v.as_object_mut()?.entry("cfl").or_insert(json!(0.3));
            Some(v)
        };
        assert_eq!(
            plan_case(
                &dir,
                &case,
                &post,
                finished_run_case(&dir).and_then(|v| fill(&v)),
                false
            ),
            CasePlan::Done
        );
    }

    #[test]
    fn wipe_removes_the_directory_and_prepare_clears_old_trash() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        study.prepare().unwrap();
        let case = study.case_dir("a");
        fs::create_dir_all(case.join("dumps")).unwrap();
        fs::create_dir_all(study.cases_dir().join(".trash-killed")).unwrap();
        study.wipe(&case).unwrap();
        assert!(!case.exists());
        assert_eq!(study.case_dirs().unwrap(), Vec::<PathBuf>::new());
        study.prepare().unwrap();
        assert_eq!(fs::read_dir(study.cases_dir()).unwrap().count(), 0);
    }

    #[test]
    fn an_atomic_write_creates_its_directory() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("cases/a/f.json");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "two");
        assert_eq!(fs::read_dir(path.parent().unwrap()).unwrap().count(), 1);
    }
}
