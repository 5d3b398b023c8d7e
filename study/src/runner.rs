//! Running the cases of a study: in parallel, resumable, failures kept apart.
//!
//! `jobs` cases run at once, each on its own rayon pool of
//! `max(1, cores / jobs)` threads, so the solver's and the post-processor's
//! parallel loops share the machine without oversubscribing it. A case that
//! fails (a blow-up, a post-processing error, even a panic) is recorded as
//! failed with its reason and the others go on.

use crate::StudyError;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use wetbed_io::layout;

use crate::progress::{CaseProgress, StudyProgress};
use serde::Serialize;
use serde_json::Value;

use super::matrix::{Case, Params};
use super::store::{
    CasePlan, CaseRecord, CaseStatus, StudyDir, finished_run_case, plan_case, write_record,
};

/// What computes a case: the solver and the post-processor behind one face,
/// so the orchestration can be tested without them.
pub trait CaseEngine: Sync {
    /// The canonical JSON of a case configuration (defaults filled in, as the
    /// solver would write it to `run.json`), or why it is not a valid case.
    fn canonical_case(&self, case: &Value) -> Result<Value, String>;
    /// The post-processing options every case of the study gets, as JSON.
    fn post_key(&self) -> Value;
    /// The post-processing options of `case` (stored in its record: a
    /// change posts it again); the study's [`CaseEngine::post_key`] unless the
    /// engine gives each case its own (an imported run's source).
    fn case_post_key(&self, _case: &Case) -> Value {
        self.post_key()
    }
    /// The canonical case of the finished run the case directory `dir`
    /// holds, `None` when there is none: by default the `case` of its
    /// `run.json` when that run is finished.
    fn finished_case(&self, dir: &Path) -> Option<Value> {
        finished_run_case(dir).and_then(|stored| self.canonical_case(&stored).ok())
    }
    /// Runs the simulation of `params` into `dir`: from its checkpoint when
    /// [`CaseEngine::resumable`] says so, else into the (empty) directory.
    fn run(&self, params: &Params, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String>;
    /// True when `dir` holds a checkpoint of exactly this case, so that an
    /// interrupted run can go on instead of starting again.
    fn resumable(&self, _params: &Params, _dir: &Path) -> bool {
        false
    }
    /// Post-processes the finished run in `dir`.
    fn post(&self, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String>;
}

/// How many cases at once and on how many threads each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parallelism {
    /// Cases running at the same time.
    pub jobs: usize,
    /// Rayon threads of each case.
    pub threads_per_case: usize,
}

impl Parallelism {
    /// `jobs` cases at once (default: one per core, never more than there
    /// are cases), and the cores split evenly between them, at least one
    /// thread each.
    pub fn new(jobs: Option<usize>, cores: usize, cases: usize) -> Self {
        let jobs = jobs.unwrap_or(cores).clamp(1, cases.max(1));
        let threads_per_case = (cores / jobs).max(1);
        Parallelism {
            jobs,
            threads_per_case,
        }
    }
}

/// What happened to one case in this run of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    /// Already complete: nothing recomputed.
    Skipped,
    /// Failed in an earlier run with the same parameters: not retried.
    SkippedFailed,
    /// Simulated and post-processed.
    Ran,
    /// Simulated on from the checkpoint an interrupted run left, then
    /// post-processed.
    Resumed,
    /// Only post-processed (the run was current).
    Posted,
}

/// The outcome of one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseOutcome {
    /// The case id.
    pub id: String,
    /// What this run of the study did with it.
    pub action: Action,
    /// How the case stands now.
    pub status: CaseStatus,
    /// Why it failed, when it did.
    pub failure: Option<String>,
}

impl CaseOutcome {
    /// One line for the log: `morris_q1-1: ran, ok (12.3 s)`.
    fn log_line(&self, seconds: f64) -> String {
        let action = match self.action {
            Action::Skipped => "already complete",
            Action::SkippedFailed => "failed before, not retried",
            Action::Ran => "ran",
            Action::Resumed => "resumed from its checkpoint",
            Action::Posted => "post-processed",
        };
        let status = match (&self.status, &self.failure) {
            (CaseStatus::Failed, Some(why)) => format!("FAILED: {why}"),
            (CaseStatus::Failed, None) => "FAILED".to_string(),
            (CaseStatus::Ok, _) => "ok".to_string(),
        };
        format!("{}: {action}, {status} ({seconds:.1} s)", self.id)
    }
}

/// Counts of a study run, printed as JSON by `wetbed study --json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Cases selected.
    pub cases: usize,
    /// Cases found complete and not recomputed.
    pub skipped: usize,
    /// Cases simulated (and post-processed) now.
    pub ran: usize,
    /// Of those, the ones that went on from a checkpoint.
    pub resumed: usize,
    /// Cases only post-processed now.
    pub posted: usize,
    /// Cases that stand failed (now or before).
    pub failed: usize,
    /// The failed cases and why.
    pub failures: Vec<Failure>,
}

/// A failed case and why it failed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// The case id.
    pub id: String,
    /// The reason (`run: ...` or `post: ...`).
    pub reason: String,
}

impl Summary {
    /// Tallies the outcomes.
    pub fn of(outcomes: &[CaseOutcome]) -> Self {
        let count = |a: Action| outcomes.iter().filter(|o| o.action == a).count();
        let failures: Vec<Failure> = outcomes
            .iter()
            .filter(|o| o.status == CaseStatus::Failed)
            .map(|o| Failure {
                id: o.id.clone(),
                reason: o.failure.clone().unwrap_or_default(),
            })
            .collect();
        Summary {
            cases: outcomes.len(),
            skipped: count(Action::Skipped),
            ran: count(Action::Ran) + count(Action::Resumed),
            resumed: count(Action::Resumed),
            posted: count(Action::Posted),
            failed: failures.len(),
            failures,
        }
    }
}

/// Runs `cases` in `study`, skipping what is complete, and calls
/// `after_each` as each case ends; returns one outcome per case in the
/// order given. Only an I/O failure of the study directory
/// itself is an error; case failures are outcomes.
pub fn run_cases(
    study: &StudyDir,
    cases: &[Case],
    engine: &dyn CaseEngine,
    parallelism: Parallelism,
    retry_failed: bool,
    progress: &dyn StudyProgress,
    after_each: &(dyn Fn(&CaseOutcome) + Sync),
) -> crate::Result<Vec<CaseOutcome>> {
    study.prepare()?;
    progress.study_started(cases.len());
    let next = AtomicUsize::new(0);
    let outcomes = Mutex::new(vec![None; cases.len()]);
    let worker = || -> crate::Result<()> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(parallelism.threads_per_case)
            .build()?;
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(case) = cases.get(i) else {
                return Ok(());
            };
            let started = std::time::Instant::now();
            let outcome = {
                let bar = progress.case_started(&case.id);
                pool.install(|| complete_case(study, case, engine, retry_failed, bar.as_ref()))?
            };
            let failed =
                failed_so_far(&outcomes) + usize::from(outcome.status == CaseStatus::Failed);
            progress.case_ended(
                &outcome,
                &outcome.log_line(started.elapsed().as_secs_f64()),
                failed,
            );
            after_each(&outcome);
            outcomes.lock().expect("no worker panics holding the lock")[i] = Some(outcome);
        }
    };
    let results: Vec<crate::Result<()>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..parallelism.jobs).map(|_| scope.spawn(worker)).collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a study worker panicked"))
            .collect()
    });
    progress.study_ended();
    results.into_iter().collect::<crate::Result<()>>()?;
    let outcomes = outcomes.into_inner().expect("workers are done");
    Ok(outcomes
        .into_iter()
        .map(|o| o.expect("every case ran"))
        .collect())
}

fn failed_so_far(outcomes: &Mutex<Vec<Option<CaseOutcome>>>) -> usize {
    let outcomes = outcomes.lock().expect("no worker panics holding the lock");
    outcomes
        .iter()
        .flatten()
        .filter(|o| o.status == CaseStatus::Failed)
        .count()
}

/// What the study must do for a case, with the keys its record is written with.
pub struct Planned {
    /// The canonical case configuration.
    pub canonical: Value,
    /// The post-processing options.
    pub post_key: Value,
    /// What is left to do.
    pub plan: CasePlan,
}

/// Decides what is left to do for `case` from what is on disk.
pub fn plan(
    study: &StudyDir,
    case: &Case,
    engine: &dyn CaseEngine,
    retry_failed: bool,
) -> crate::Result<Planned> {
    let canonical = engine
        .canonical_case(&Value::Object(case.params.clone()))
        .map_err(|e| StudyError::internal(format!("case {}: {e}", case.id)))?;
    let post_key = engine.case_post_key(case);
    let dir = study.case_dir(&case.id);
    let finished = engine.finished_case(&dir);
    let plan = plan_case(&dir, &canonical, &post_key, finished, retry_failed);
    Ok(Planned {
        canonical,
        post_key,
        plan,
    })
}

/// Brings one case to completion (or to a recorded failure).
fn complete_case(
    study: &StudyDir,
    case: &Case,
    engine: &dyn CaseEngine,
    retry_failed: bool,
    bar: &dyn CaseProgress,
) -> crate::Result<CaseOutcome> {
    let dir = study.case_dir(&case.id);
    let outcome = |action, status, failure| CaseOutcome {
        id: case.id.clone(),
        action,
        status,
        failure,
    };
    let Planned {
        canonical,
        post_key,
        plan,
    } = plan(study, case, engine, retry_failed)?;
    let action = match plan {
        CasePlan::Done => return Ok(outcome(Action::Skipped, CaseStatus::Ok, None)),
        CasePlan::KnownFailure(why) => {
            return Ok(outcome(
                Action::SkippedFailed,
                CaseStatus::Failed,
                Some(why),
            ));
        }
        CasePlan::PostOnly => {
            study.wipe(&layout::post_dir(&dir))?;
            Action::Posted
        }
        CasePlan::Run if engine.resumable(&case.params, &dir) => Action::Resumed,
        CasePlan::Run => {
            study.wipe(&dir)?;
            std::fs::create_dir_all(&dir)?;
            Action::Ran
        }
    };
    let result = compute(case, &dir, engine, action, bar);
    let (status, failure) = match result {
        Ok(()) => (CaseStatus::Ok, None),
        Err(why) => (CaseStatus::Failed, Some(why)),
    };
    let record = CaseRecord {
        id: case.id.clone(),
        case: canonical,
        post: post_key,
        status,
        failure: failure.clone(),
    };
    write_record(&dir, &record)?;
    Ok(outcome(action, status, failure))
}

/// Runs (if asked) and post-processes; a panic counts as a failure.
fn compute(
    case: &Case,
    dir: &Path,
    engine: &dyn CaseEngine,
    action: Action,
    bar: &dyn CaseProgress,
) -> Result<(), String> {
    let guarded =
        |stage: &str, f: &dyn Fn() -> Result<(), String>| match catch_unwind(AssertUnwindSafe(f)) {
            Ok(Ok(())) => Ok(()),
            Ok(Err(why)) => Err(format!("{stage}: {why}")),
            Err(panic) => Err(format!("{stage}: panicked: {}", panic_message(&panic))),
        };
    if matches!(action, Action::Ran | Action::Resumed) {
        bar.message("running");
        guarded("run", &|| engine.run(&case.params, dir, bar))?;
    }
    bar.message("post-processing");
    guarded("post", &|| engine.post(dir, bar))
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::{Axis, Matrix};
    use serde_json::json;
    use std::fs;

    /// An engine that writes the files a real run and post would (run.json
    /// with the case, post/metrics.json), counts its calls and fails the
    /// cases it is told to.
    struct FakeEngine {
        runs: AtomicUsize,
        posts: AtomicUsize,
        fail_run: &'static str,
        panic_post: &'static str,
        shift: f64,
    }

    impl FakeEngine {
        fn new() -> Self {
            FakeEngine {
                runs: AtomicUsize::new(0),
                posts: AtomicUsize::new(0),
                fail_run: "-",
                panic_post: "-",
                shift: 0.043,
            }
        }
    }

    impl CaseEngine for FakeEngine {
        fn canonical_case(&self, case: &Value) -> Result<Value, String> {
            let mut case = case.clone();
            case.as_object_mut()
                .ok_or("not a table")?
                .entry("cfl")
                .or_insert(json!(0.3));
            Ok(case)
        }
        fn post_key(&self) -> Value {
            json!({ "shift": self.shift })
        }
        fn run(&self, params: &Params, dir: &Path, _: &dyn CaseProgress) -> Result<(), String> {
            self.runs.fetch_add(1, Ordering::SeqCst);
            if dir.ends_with(self.fail_run) {
                return Err("blew up at step 7".into());
            }
            let run = json!({ "status": "finished", "case": params });
            fs::write(layout::run_json(dir), run.to_string()).map_err(|e| e.to_string())
        }
        fn post(&self, dir: &Path, _: &dyn CaseProgress) -> Result<(), String> {
            self.posts.fetch_add(1, Ordering::SeqCst);
            assert!(!dir.ends_with(self.panic_post), "index out of bounds");
            fs::create_dir_all(layout::post_dir(dir)).map_err(|e| e.to_string())?;
            fs::write(dir.join("post/metrics.json"), "{}").map_err(|e| e.to_string())
        }
    }

    fn cases() -> Vec<Case> {
        let m = Matrix {
            name: "t".into(),
            description: String::new(),
            fixed: Params::new(),
            axes: vec![Axis::scalar(
                "res",
                "res",
                vec![json!(1), json!(2), json!(3)],
            )],
            reference: None,
            shift: None,
            parts: Vec::new(),
        };
        m.cases(|_| Ok(())).unwrap()
    }

    fn run(study: &StudyDir, engine: &FakeEngine, retry: bool) -> Summary {
        let par = Parallelism::new(Some(2), 2, 3);
        let progress = crate::progress::Lines;
        let ended = AtomicUsize::new(0);
        let count = |_: &CaseOutcome| {
            ended.fetch_add(1, Ordering::SeqCst);
        };
        let outcomes = run_cases(study, &cases(), engine, par, retry, &progress, &count).unwrap();
        assert_eq!(ended.load(Ordering::SeqCst), outcomes.len());
        Summary::of(&outcomes)
    }

    #[test]
    fn parallelism_splits_the_cores_between_the_jobs() {
        assert_eq!(
            Parallelism::new(None, 8, 100),
            Parallelism {
                jobs: 8,
                threads_per_case: 1
            }
        );
        assert_eq!(
            Parallelism::new(Some(2), 8, 100),
            Parallelism {
                jobs: 2,
                threads_per_case: 4
            }
        );
        assert_eq!(
            Parallelism::new(Some(3), 2, 100),
            Parallelism {
                jobs: 3,
                threads_per_case: 1
            }
        );
        // One case left: it gets every core.
        assert_eq!(
            Parallelism::new(None, 2, 1),
            Parallelism {
                jobs: 1,
                threads_per_case: 2
            }
        );
    }

    #[test]
    fn a_second_run_recomputes_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        let engine = FakeEngine::new();
        let first = run(&study, &engine, false);
        assert_eq!((first.ran, first.skipped, first.failed), (3, 0, 0));
        let second = run(&study, &engine, false);
        assert_eq!((second.ran, second.skipped), (0, 3));
        assert_eq!(engine.runs.load(Ordering::SeqCst), 3);
        assert_eq!(engine.posts.load(Ordering::SeqCst), 3);
    }

    #[test]
    fn changed_post_options_repost_without_rerunning() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        run(&study, &FakeEngine::new(), false);
        let engine = FakeEngine {
            shift: 0.0,
            ..FakeEngine::new()
        };
        let again = run(&study, &engine, false);
        assert_eq!((again.ran, again.posted), (0, 3));
        assert_eq!(engine.runs.load(Ordering::SeqCst), 0);
    }

    #[test]
    fn an_interrupted_case_is_wiped_and_rerun() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        run(&study, &FakeEngine::new(), false);
        // As if killed mid-run: run.json says running, a stray dump lies around.
        let dir = study.case_dir("res2");
        fs::write(layout::run_json(&dir), r#"{"status":"running","case":{}}"#).unwrap();
        fs::write(dir.join("stray.parquet"), "x").unwrap();
        let engine = FakeEngine::new();
        let again = run(&study, &engine, false);
        assert_eq!((again.ran, again.skipped), (1, 2));
        assert!(!dir.join("stray.parquet").exists());
    }

    /// An engine that can resume a case whose directory holds `checkpoint`.
    struct ResumingEngine(FakeEngine);

    impl CaseEngine for ResumingEngine {
        fn canonical_case(&self, case: &Value) -> Result<Value, String> {
            self.0.canonical_case(case)
        }
        fn post_key(&self) -> Value {
            self.0.post_key()
        }
        fn run(&self, params: &Params, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String> {
            self.0.run(params, dir, bar)
        }
        fn resumable(&self, _: &Params, dir: &Path) -> bool {
            dir.join("checkpoint").is_file()
        }
        fn post(&self, dir: &Path, bar: &dyn CaseProgress) -> Result<(), String> {
            self.0.post(dir, bar)
        }
    }

    #[test]
    fn an_interrupted_case_with_a_checkpoint_is_resumed_not_wiped() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        run(&study, &FakeEngine::new(), false);
        let dir = study.case_dir("res2");
        fs::write(layout::run_json(&dir), r#"{"status":"running","case":{}}"#).unwrap();
        fs::write(dir.join("checkpoint"), "state").unwrap();
        let engine = ResumingEngine(FakeEngine::new());
        let par = Parallelism::new(Some(1), 1, 3);
        let progress = crate::progress::Lines;
        let outcomes =
            run_cases(&study, &cases(), &engine, par, false, &progress, &|_| {}).unwrap();
        let summary = Summary::of(&outcomes);
        assert_eq!((summary.ran, summary.resumed, summary.skipped), (1, 1, 2));
        assert!(dir.join("checkpoint").is_file(), "the directory was wiped");
        assert_eq!(engine.0.runs.load(Ordering::SeqCst), 1);
    }

    #[test]
    fn failures_are_recorded_and_do_not_stop_the_others() {
        let tmp = tempfile::tempdir().unwrap();
        let study = StudyDir::new(tmp.path());
        let engine = FakeEngine {
            fail_run: "res1",
            panic_post: "res3",
            ..FakeEngine::new()
        };
        let first = run(&study, &engine, false);
        assert_eq!((first.ran, first.failed), (3, 2));
        let reasons: Vec<&str> = first.failures.iter().map(|f| f.reason.as_str()).collect();
        assert_eq!(reasons[0], "run: blew up at step 7");
        assert!(
            reasons[1].starts_with("post: panicked: index out of bounds"),
            "{reasons:?}"
        );
        // Not retried by default; retried (and now fine) on request.
        let engine = FakeEngine::new();
        let second = run(&study, &engine, false);
        assert_eq!((second.skipped, second.failed, second.ran), (1, 2, 0));
        let third = run(&study, &engine, true);
        assert_eq!((third.ran, third.posted, third.failed), (1, 1, 0));
    }
}
