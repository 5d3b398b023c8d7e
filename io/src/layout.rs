//! The names of wetbed's files and folders, in one place: a run folder, its
//! post-processing and a study folder.
//!
//! ```text
//! RUN_DIR/run.json               the run manifest (run_json)
//! RUN_DIR/dumps/NNNNN.parquet    one particle dump per output time
//! RUN_DIR/probe.csv              the pressure probe (probe_csv)
//! RUN_DIR/checkpoint             the solver's restart file
//! RUN_DIR/post/metrics.json      post-processing's summary, written last
//! STUDY_DIR/study.json           the matrix as run
//! STUDY_DIR/study.parquet, .csv  the study table
//! STUDY_DIR/cases/<id>/          one run folder per case, plus
//!                  study-case.json   the case's record (identity, outcome)
//! ```

use std::path::{Path, PathBuf};

/// The run manifest, in a run folder.
pub const RUN_JSON: &str = "run.json";
/// The folder of particle dumps, in a run folder.
pub const DUMPS_DIR: &str = "dumps";
/// The pressure probe's series, in a run folder.
pub const PROBE_CSV: &str = "probe.csv";
/// The folder post-processing writes into, in a run folder.
pub const POST_DIR: &str = "post";
/// Post-processing's summary, in a post folder: written last, so its
/// presence marks a finished post-processing.
pub const METRICS_JSON: &str = "metrics.json";
/// The matrix as run, in a study folder.
pub const STUDY_JSON: &str = "study.json";
/// The folder of cases, in a study folder.
pub const CASES_DIR: &str = "cases";
/// A study case's record, in its case folder.
pub const STUDY_CASE_JSON: &str = "study-case.json";

/// The run manifest of a run folder.
pub fn run_json(run_dir: &Path) -> PathBuf {
    run_dir.join(RUN_JSON)
}

/// The probe series of a run folder.
pub fn probe_csv(run_dir: &Path) -> PathBuf {
    run_dir.join(PROBE_CSV)
}

/// The default post folder of a run folder.
pub fn post_dir(run_dir: &Path) -> PathBuf {
    run_dir.join(POST_DIR)
}

/// The metrics of a post folder.
pub fn metrics_json(post_dir: &Path) -> PathBuf {
    post_dir.join(METRICS_JSON)
}

/// The folder of the case `id` in a study folder.
pub fn case_dir(study_dir: &Path, id: &str) -> PathBuf {
    study_dir.join(CASES_DIR).join(id)
}
