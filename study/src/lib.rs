//! The parameter-study orchestration: matrices, case ids, filters and
//! shards, resumable parallel runs, and the study directory.
//!
//! The pieces, in the order a study uses them: [`matrix`] expands a named or
//! TOML matrix into cases with stable ids, [`select`] narrows them
//! (`--filter`, `--shard`), [`store`] decides per case what is left to do
//! from what is on disk, [`runner`] computes the rest in parallel through an
//! [`runner::CaseEngine`]. No physics and no geometry here: the solver and the
//! post-processor do the work.

pub mod checkpoints;
pub mod disk;
pub mod engine;
pub mod error;
pub mod estimate;
pub mod gather;
pub mod import;
pub mod matrix;
pub mod progress;
pub mod runner;
pub mod select;
pub mod store;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::{Value, json};

pub use crate::error::{Result, StudyError};
use checkpoints::CheckpointPolicy;
use engine::{PostSettings, WetbedEngine, check_case};
use matrix::{Case, Matrix};
use progress::StudyProgress;
use runner::{CaseOutcome, Parallelism, Summary};
use select::{Filter, Shard};
use store::StudyDir;

/// What the user asked for: a matrix, how to narrow it, how to judge it.
#[derive(Clone, Debug, Default)]
pub struct StudyRequest {
    /// A built-in matrix name or a TOML file.
    pub matrix: String,
    /// `--filter` text.
    pub filter: Option<String>,
    /// `--shard` text.
    pub shard: Option<String>,
    /// `--reference` (overrides the matrix's).
    pub reference: Option<String>,
    /// `--shift` (overrides the matrix's).
    pub shift: Option<f64>,
    /// `--grid`.
    pub grid: Option<f64>,
    /// `--checkpoint-after`: cases estimated to take longer than this many
    /// seconds write checkpoints (`None`: the default, two minutes).
    pub checkpoint_after: Option<f64>,
}

/// The cases a study runs and the options they are post-processed with.
#[derive(Clone, Debug)]
pub struct Selection {
    /// The matrix, with the dump times of its reference added.
    pub matrix: Matrix,
    /// The `--filter` as given (stored in `study.json`).
    pub filter: Option<String>,
    /// The ids of the filtered matrix, before sharding (every shard agrees).
    pub filtered_ids: Vec<String>,
    /// The cases of this run (filtered, then sharded), sorted by id.
    pub cases: Vec<Case>,
    /// The post-processing options.
    pub post: PostSettings,
    /// Which cases write checkpoints.
    pub checkpoints: CheckpointPolicy,
}

/// Expands, checks and narrows the matrix of a request. Every problem with
/// the user's input is a bad-input error (exit code 2).
pub fn select(request: &StudyRequest) -> crate::Result<Selection> {
    let mut matrix = load_matrix(&request.matrix)?;
    let shift = request
        .shift
        .or(matrix.shift)
        .unwrap_or(engine::DEFAULT_SHIFT);
    engine::add_reference_dumps(&mut matrix).map_err(StudyError::input)?;
    let mut cases = matrix.cases(check_case).map_err(StudyError::input)?;
    if let Some(text) = &request.filter {
        let filter: Filter = text.parse().map_err(StudyError::input)?;
        cases = filter.apply(&matrix, cases).map_err(StudyError::input)?;
    }
    cases.sort_by(|a, b| a.id.cmp(&b.id));
    let filtered_ids = cases.iter().map(|c| c.id.clone()).collect();
    if let Some(text) = &request.shard {
        let shard: Shard = text.parse().map_err(StudyError::input)?;
        cases = shard.select(cases);
    }
    let reference = request
        .reference
        .clone()
        .unwrap_or_else(|| engine::default_reference(&matrix));
    let post = PostSettings::new(reference, shift, request.grid);
    Ok(Selection {
        matrix,
        filter: request.filter.clone(),
        filtered_ids,
        cases,
        post,
        checkpoints: request
            .checkpoint_after
            .map_or_else(CheckpointPolicy::default, |after_s| CheckpointPolicy {
                after_s,
            }),
    })
}

/// A built-in matrix by name, else a TOML file.
fn load_matrix(name: &str) -> crate::Result<Matrix> {
    if let Some(m) = matrix::built_in(name) {
        return Ok(m);
    }
    let path = Path::new(name);
    if path.is_file() {
        return matrix::from_toml_file(path, check_case).map_err(StudyError::input);
    }
    Err(StudyError::input(format!(
        "unknown matrix `{name}`: the built-in ones are {} (see --list), or give a matrix TOML file",
        matrix::BUILT_IN.join(", ")
    )))
}

/// The `--list` text: name, number of cases and description per matrix.
pub fn list_matrices() -> String {
    let mut text = String::new();
    for name in matrix::BUILT_IN {
        let m = matrix::built_in(name).expect("BUILT_IN names built-in matrices");
        text += &format!("{name:<14} {:>4} cases  {}\n", m.len(), m.description);
        text += &format!("{:<14}             axes: {}\n", "", m.axes_summary());
    }
    text += "\nA matrix can also be a TOML file (axes, fixed parameters, reference, shift);\n\
             see the README section \"Parameter studies\".\n";
    text
}

/// What a study run did, printed at its end.
#[derive(Clone, Debug, Serialize)]
pub struct StudyDone {
    /// The study directory.
    pub study_dir: PathBuf,
    /// Counts of this run.
    #[serde(flatten)]
    pub summary: Summary,
    /// Rows in the table (every finished case of the directory, all shards).
    pub table_rows: usize,
    /// The folders of `cases/` not in the table, and why.
    pub left_out: Vec<gather::LeftOut>,
    /// The Parquet study table.
    pub table: PathBuf,
    /// Per case: what was done.
    pub outcomes: Vec<CaseOutcome>,
}

impl StudyDone {
    /// The human summary: counts, failures, where the table is.
    pub fn describe(&self) -> String {
        let s = &self.summary;
        let mut text = format!(
            "{} cases: {} ran, {} post-processed only, {} already complete, {} failed\n",
            s.cases, s.ran, s.posted, s.skipped, s.failed
        );
        for failure in &s.failures {
            let _ = writeln!(text, "  failed {}: {}", failure.id, failure.reason);
        }
        let _ = writeln!(
            text,
            "study table ({} cases): {} (and study.csv)",
            self.table_rows,
            self.table.display()
        );
        if !self.left_out.is_empty() {
            let n = self.left_out.len();
            let plural = if n == 1 { "" } else { "s" };
            let _ = writeln!(text, "left out of the table: {n} case folder{plural}");
        }
        for folder in &self.left_out {
            let _ = writeln!(text, "  {}: {}", folder.folder, folder.reason);
        }
        text
    }
}

/// Runs a selection in `out`: writes `study.json`, computes what is missing,
/// then rewrites the study table from every case in `out/cases`.
pub fn run(
    out: &Path,
    selection: &Selection,
    jobs: Option<usize>,
    retry_failed: bool,
    progress: &dyn StudyProgress,
) -> crate::Result<StudyDone> {
    if jobs == Some(0) {
        return Err(StudyError::input("--jobs must be at least 1"));
    }
    let engine = WetbedEngine::new(
        selection.post.clone(),
        selection.checkpoints,
        &selection.matrix,
    )
    .map_err(StudyError::input)?;
    let study = StudyDir::new(out);
    // Refuse before anything is written when the results cannot fit.
    let need = disk::estimate_study(Some(&study), selection, &engine, retry_failed)?;
    disk::ensure_room(out, &need).map_err(StudyError::input)?;
    study.prepare().map_err(|e| {
        StudyError::internal(format!(
            "cannot prepare the study directory {}: {e}",
            out.display()
        ))
    })?;
    study.write_study_json(&study_json(selection))?;
    run_cases_of(
        &study,
        &selection.cases,
        &engine,
        jobs,
        retry_failed,
        progress,
    )
}

/// Runs an imported sweep (`wetbed study --import RUNS.csv`, see
/// [`import`]) in `out`: writes `study.json`, post-processes every run not
/// yet done with `post`, then rewrites the study table.
pub fn run_import(
    out: &Path,
    runs_file: &Path,
    post: PostSettings,
    jobs: Option<usize>,
    retry_failed: bool,
    progress: &dyn StudyProgress,
) -> crate::Result<StudyDone> {
    if jobs == Some(0) {
        return Err(StudyError::input("--jobs must be at least 1"));
    }
    let runs = import::read_runs(runs_file)?;
    wetbed_reference::resolve_spec(&post.reference, None)
        .map_err(|e| StudyError::input(format!("--reference {}: {e}", post.reference)))?;
    let engine = import::ImportEngine::new(post.clone(), &runs);
    let study = StudyDir::new(out);
    study.prepare().map_err(|e| {
        StudyError::internal(format!(
            "cannot prepare the study directory {}: {e}",
            out.display()
        ))
    })?;
    study.write_study_json(&json!({
        "wetbed_version": env!("CARGO_PKG_VERSION"),
        "import": runs_file,
        "runs": runs,
        "post": post,
        "cases": runs.iter().map(|r| r.id.clone()).collect::<Vec<_>>(),
    }))?;
    let cases: Vec<Case> = runs.iter().map(import::ImportedRun::case).collect();
    run_cases_of(&study, &cases, &engine, jobs, retry_failed, progress)
}

/// Computes what is missing of `cases` in `study` with `engine` and
/// rewrites the study table as each case ends and at the end.
fn run_cases_of(
    study: &StudyDir,
    cases: &[Case],
    engine: &dyn runner::CaseEngine,
    jobs: Option<usize>,
    retry_failed: bool,
    progress: &dyn StudyProgress,
) -> crate::Result<StudyDone> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let parallelism = Parallelism::new(jobs, cores, cases.len());
    // The table is rewritten as each case ends (one writer at a time), so a
    // study killed part way, e.g. by a batch time limit, leaves a current table.
    let table_lock = std::sync::Mutex::new(());
    let refresh_table = |_: &CaseOutcome| {
        let _one_writer = table_lock.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = write_table(study) {
            progress.warn(&format!(
                "warning: the study table is not up to date: {e:#}"
            ));
        }
    };
    let outcomes = runner::run_cases(
        study,
        cases,
        engine,
        parallelism,
        retry_failed,
        progress,
        &refresh_table,
    )?;
    let gathered = write_table(study)?;
    Ok(StudyDone {
        study_dir: study.root().to_path_buf(),
        summary: Summary::of(&outcomes),
        table_rows: gathered.rows.len(),
        left_out: gathered.left_out,
        table: study.root().join(wetbed_reports::table::STUDY_PARQUET),
        outcomes,
    })
}

/// Writes `study.parquet` and `study.csv` from every recorded case of the
/// study directory; returns the rows and the folders left out.
fn write_table(study: &StudyDir) -> crate::Result<gather::Gathered> {
    let gathered = gather::rows(study)?;
    wetbed_reports::write_study_table(study.root(), &gathered.rows)?;
    Ok(gathered)
}

/// `study.json`: the matrix as run (without the shard, so every shard of
/// one study writes the same file).
fn study_json(selection: &Selection) -> Value {
    json!({
        "wetbed_version": env!("CARGO_PKG_VERSION"),
        "matrix": selection.matrix,
        "filter": selection.filter,
        "post": selection.post,
        "cases": selection.filtered_ids,
    })
}
