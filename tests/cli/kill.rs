//! Killed runs and studies: `wetbed run --checkpoint-every`
//! and `wetbed study` are killed with SIGKILL at 20 pseudo-random moments
//! each (a fixed seed, so a failure replays) and started again after every
//! kill. After each kill every file they left must be whole: each run.json,
//! study-case.json and metrics.json parses, each Parquet file (dumps, grids,
//! the study table) reads, each CSV reads and ends with a newline, a
//! checkpoint passes its checksum. At the end every file of the resumed
//! run (dumps, probe record) is byte for byte that of an uninterrupted run,
//! and its run.json lists the same dumps at the same times after the same
//! number of steps; and the
//! killed study's table equals an uninterrupted study's except for the
//! wall-time column.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use polars::prelude::*;

use crate::support::{D38_RES4, files_under, table_without_wall_time, tiny_matrix_of, wetbed};

/// Kills per scenario.
const KILLS: usize = 20;

/// The two scenarios run one after the other: on a small machine two
/// killers at once would only slow each other down.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

/// A small xorshift generator: reproducible kill moments without a dependency.
struct Moments(u64);

impl Moments {
    /// A moment in [0, span), uniformly.
    fn next(&mut self, span: Duration) -> Duration {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        span.mul_f64((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// The binary with its output thrown away (the killers run it often).
fn quiet_wetbed() -> Command {
    let mut cmd = wetbed();
    cmd.stdout(Stdio::null()).stderr(Stdio::null());
    cmd
}

/// Runs `cmd` to its end and returns how long it took; it must succeed.
fn run_to_end(cmd: &mut Command) -> Duration {
    let start = Instant::now();
    let out = cmd.stderr(Stdio::piped()).output().unwrap();
    assert!(
        out.status.success(),
        "{:?} failed: {}",
        cmd,
        String::from_utf8_lossy(&out.stderr)
    );
    start.elapsed()
}

/// Starts `cmd` and kills it with SIGKILL after `after` (or lets it end
/// first, which it must do successfully); true when it was killed.
fn kill_after(cmd: &mut Command, after: Duration) -> bool {
    let mut child = cmd.spawn().unwrap();
    let start = Instant::now();
    while start.elapsed() < after {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "{cmd:?} ended with {status}");
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    true
}

/// A temporary file of an atomic write (tempfile's `.tmpXXXXXX`), or the
/// trash of a study's wipe, under `dir`: not a result, never read by wetbed.
fn is_in_flight(dir: &Path, path: &Path) -> bool {
    let inside = path.strip_prefix(dir).expect("a file under the directory");
    inside.components().any(|c| {
        let name = c.as_os_str().to_string_lossy();
        name.starts_with(".tmp") || name.starts_with(".trash-")
    })
}

/// Asserts that every result file under `dir` is whole (see the module doc).
fn assert_all_whole(dir: &Path, after: &str) {
    for path in files_under(dir) {
        if is_in_flight(dir, &path) {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let broken = |why: String| panic!("{after}: {} is broken: {why}", path.display());
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => {
                if let Err(e) = serde_json::from_slice::<serde_json::Value>(&bytes) {
                    broken(e.to_string());
                }
            }
            Some("parquet") => {
                if let Err(e) = ParquetReader::new(std::io::Cursor::new(bytes)).finish() {
                    broken(e.to_string());
                }
            }
            Some("csv") => {
                if !bytes.is_empty() && !bytes.ends_with(b"\n") {
                    broken("does not end with a newline".into());
                }
                let read = CsvReadOptions::default()
                    .with_has_header(true)
                    .try_into_reader_with_file_path(Some(path.clone()))
                    .and_then(|r| r.finish());
                if let (false, Err(e)) = (bytes.is_empty(), read) {
                    broken(e.to_string());
                }
            }
            _ if name == wetbed_solver::run::CHECKPOINT_FILE => {
                if let Err(e) = wetbed_solver::run::Checkpoint::read(&path) {
                    broken(e.to_string());
                }
            }
            _ => {}
        }
    }
}

/// The leftovers of atomic writes under `dir`.
fn temporary_files(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_iter()
        .filter(|p| is_in_flight(dir, p))
        .collect()
}

/// The d = 38 mm res-4 case, leap-frog with a dynamic h (every state
/// field matters), 11 dumps, a checkpoint every 0.01 s: under a second
/// uninterrupted.
const RUN_FLAGS: &[&str] = &[
    "--integrator",
    "leapfrog",
    "--h",
    "dynamic",
    "--t-end",
    "0.2",
    "--dump-every",
    "0.02",
    "--checkpoint-every",
    "0.01",
];

fn fresh_run(out: &Path) -> Command {
    let mut cmd = quiet_wetbed();
    cmd.args(["run", "--quiet"])
        .args(D38_RES4)
        .args(RUN_FLAGS)
        .arg("--out")
        .arg(out);
    cmd
}

/// `--resume` once run.json exists (with or without a checkpoint), the
/// original command before that.
fn rerun(out: &Path) -> Command {
    if out.join("run.json").is_file() {
        let mut cmd = quiet_wetbed();
        cmd.args(["run", "--quiet", "--resume"]).arg(out);
        cmd
    } else {
        fresh_run(out)
    }
}

fn manifest(dir: &Path) -> wetbed_solver::RunManifest {
    serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap()
}

#[test]
fn a_run_killed_20_times_and_resumed_writes_the_dumps_of_an_uninterrupted_run() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let span = run_to_end(&mut fresh_run(&whole));
    let killed = tmp.path().join("killed");
    let mut moments = Moments(0x5eed_0001);
    let mut kills = 0;
    let mut attempts = 0;
    while kills < KILLS {
        attempts += 1;
        assert!(
            attempts < 10 * KILLS,
            "the run keeps ending before its kill"
        );
        if kill_after(&mut rerun(&killed), moments.next(span)) {
            kills += 1;
            assert_all_whole(&killed, &format!("kill {kills}"));
        }
        if manifest_finished(&killed) {
            // Finished between kills: start over so that every kill lands in a run.
            std::fs::remove_dir_all(&killed).unwrap();
        }
    }
    run_to_end(&mut rerun(&killed));
    assert_all_whole(&killed, "the end");

    let (a, b) = (manifest(&whole), manifest(&killed));
    assert_eq!(b.status, wetbed_solver::RunStatus::Finished);
    assert_eq!(a.dumps, b.dumps, "run.json lists other dumps");
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.case, b.case);
    // Every file but run.json (its wall time differs): the dumps, and
    // whatever else a run writes (the pressure probe's record).
    let results = |dir: &Path| -> Vec<PathBuf> {
        files_under(dir)
            .into_iter()
            .map(|p| p.strip_prefix(dir).unwrap().to_path_buf())
            .filter(|p| p != Path::new("run.json"))
            .collect()
    };
    assert_eq!(results(&killed), results(&whole));
    for file in results(&whole) {
        let left = std::fs::read(whole.join(&file)).unwrap();
        let right = std::fs::read(killed.join(&file)).unwrap();
        assert!(left == right, "{} differs after the kills", file.display());
    }
    assert!(
        !killed.join(wetbed_solver::run::CHECKPOINT_FILE).exists(),
        "a finished run keeps no checkpoint"
    );
    assert_eq!(temporary_files(&killed), Vec::<PathBuf>::new());
}

fn manifest_finished(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<wetbed_solver::RunManifest>(&t).ok())
        .is_some_and(|m| m.status == wetbed_solver::RunStatus::Finished)
}

/// The tiny matrix shortened to 0.12 s with a checkpoint every 0.01 s
/// (so that a rerun goes on with the case it was killed in), judged
/// against Stoker at one time: about 2 s for the whole study.
fn killable_matrix() -> String {
    tiny_matrix_of("0.156", 0.12, "checkpoint_every = 0.01\n")
}

fn study(matrix: &Path, out: &Path) -> Command {
    let mut cmd = quiet_wetbed();
    cmd.args(["study", "--jobs", "2", "--matrix"])
        .arg(matrix)
        .arg("--out")
        .arg(out);
    cmd
}

/// study.csv without its `wall_time_s` column.
fn csv_without_wall_time(out: &Path) -> DataFrame {
    CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(out.join("study.csv")))
        .and_then(|r| r.finish())
        .and_then(|frame| frame.drop("wall_time_s"))
        .expect("study.csv reads back with a wall_time_s column")
}

#[test]
fn a_study_killed_20_times_finishes_with_the_table_of_an_uninterrupted_one() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let matrix = tmp.path().join("tiny.toml");
    std::fs::write(&matrix, killable_matrix()).unwrap();
    let whole = tmp.path().join("whole");
    let span = run_to_end(&mut study(&matrix, &whole));
    let killed = tmp.path().join("killed");
    let mut moments = Moments(0x5eed_0002);
    let mut kills = 0;
    let mut attempts = 0;
    while kills < KILLS {
        attempts += 1;
        assert!(
            attempts < 10 * KILLS,
            "the study keeps ending before its kill"
        );
        if kill_after(&mut study(&matrix, &killed), moments.next(span)) {
            kills += 1;
            assert_all_whole(&killed, &format!("kill {kills}"));
        } else {
            // Finished between kills: start over so that every kill lands in a study.
            std::fs::remove_dir_all(&killed).unwrap();
        }
    }
    run_to_end(&mut study(&matrix, &killed));
    assert_all_whole(&killed, "the end");
    assert_eq!(
        table_without_wall_time(&killed),
        table_without_wall_time(&whole)
    );
    assert_eq!(
        csv_without_wall_time(&killed),
        csv_without_wall_time(&whole)
    );
    assert_eq!(
        temporary_files(&killed.join("cases")),
        Vec::<PathBuf>::new()
    );
}

/// One case of the tiny matrix, killed as soon as it has a checkpoint: the
/// rerun says it resumed it, and its dumps, probe record and table row are
/// those of the uninterrupted study.
#[test]
fn a_study_case_killed_after_its_checkpoint_is_resumed() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let matrix = tmp.path().join("tiny.toml");
    std::fs::write(&matrix, killable_matrix()).unwrap();
    let one = |out: &Path| {
        let mut cmd = study(&matrix, out);
        cmd.args(["--filter", "eos=morris,q=q0.1-0", "--json"]);
        cmd
    };
    let whole = tmp.path().join("whole");
    run_to_end(&mut one(&whole));

    let killed = tmp.path().join("killed");
    let case = killed.join("cases/morris_q0.1-0");
    let mut child = one(&killed).spawn().unwrap();
    while !case.join(wetbed_solver::run::CHECKPOINT_FILE).exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before its first checkpoint"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let out = one(&killed).stdout(Stdio::piped()).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (summary["ran"].as_u64(), summary["resumed"].as_u64()),
        (Some(1), Some(1)),
        "{summary}"
    );

    let whole_case = whole.join("cases/morris_q0.1-0");
    for file in files_under(&whole_case) {
        let name = file.strip_prefix(&whole_case).unwrap();
        if name == Path::new("run.json") || name.starts_with("post") {
            continue;
        }
        let resumed = std::fs::read(case.join(name)).unwrap();
        assert!(
            std::fs::read(&file).unwrap() == resumed,
            "{} differs",
            name.display()
        );
    }
    assert_eq!(
        table_without_wall_time(&killed),
        table_without_wall_time(&whole)
    );
}

/// One case long enough (some 3 s, estimated over the one second asked
/// for by `--checkpoint-after 1`, and over the policy's shortest interval
/// of 2 s, so that a checkpoint comes before its end) to get checkpoints
/// from the study's default policy: the matrix sets no `checkpoint_every`.
const LONG_CASE: &str = r#"description = "one long case"
reference = "stoker:0.156"
shift = 0.043

[fixed]
depth = 0.038
res = 10
eos = "morris"
c0 = 12.1
t_end = 0.36
dump_every = 0.04
"#;

/// Checkpoints by default: a study case the matrix never asked to
/// checkpoint is killed once its first checkpoint is on the disk, the rerun
/// resumes it (`resumed 1`) and writes the uninterrupted run's dumps; a
/// rerun with checkpoints turned off re-runs nothing (the interval is not
/// part of the case).
#[test]
fn a_long_study_case_gets_checkpoints_by_default_and_resumes_from_them() {
    let _alone = one_at_a_time();
    let tmp = tempfile::tempdir().unwrap();
    let matrix = tmp.path().join("long.toml");
    std::fs::write(&matrix, LONG_CASE).unwrap();
    let long = |out: &Path, after: &str| {
        let mut cmd = study(&matrix, out);
        cmd.args(["--checkpoint-after", after, "--json"]);
        cmd
    };
    let summary_of = |cmd: &mut Command| -> serde_json::Value {
        let out = cmd.stdout(Stdio::piped()).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let whole = tmp.path().join("whole");
    summary_of(&mut long(&whole, "never"));

    let killed = tmp.path().join("killed");
    let case_dirs = |dir: &Path| -> Vec<PathBuf> {
        std::fs::read_dir(dir.join("cases"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect()
    };
    let mut child = long(&killed, "1").stdout(Stdio::null()).spawn().unwrap();
    let case = loop {
        let checkpointed = case_dirs(&killed)
            .into_iter()
            .find(|d| d.join(wetbed_solver::run::CHECKPOINT_FILE).exists());
        if let Some(case) = checkpointed {
            break case;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the case ended without a checkpoint: the default policy wrote none"
        );
        std::thread::sleep(Duration::from_millis(5));
    };
    child.kill().unwrap();
    child.wait().unwrap();

    let summary = summary_of(&mut long(&killed, "1"));
    assert_eq!(
        (summary["ran"].as_u64(), summary["resumed"].as_u64()),
        (Some(1), Some(1)),
        "{summary}"
    );
    let whole_case = whole.join("cases").join(case.file_name().unwrap());
    let dumps = |dir: &Path| files_under(&dir.join("dumps"));
    assert_eq!(dumps(&case).len(), dumps(&whole_case).len());
    for file in dumps(&whole_case) {
        let name = file.strip_prefix(&whole_case).unwrap();
        assert!(
            std::fs::read(&file).unwrap() == std::fs::read(case.join(name)).unwrap(),
            "{} differs from the uninterrupted run's",
            name.display()
        );
    }
    assert_eq!(
        table_without_wall_time(&killed),
        table_without_wall_time(&whole)
    );

    let again = summary_of(&mut long(&killed, "never"));
    assert_eq!(again["ran"].as_u64(), Some(0), "{again}");
    assert_eq!(again["skipped"].as_u64(), Some(1), "{again}");
}
