//! What every command-line test shares: the `wetbed()` command builder and
//! running it, the bad-input promise as assertions, reading what a command
//! wrote, the fixtures (the DualSPHysics run beside the repository, the
//! tiny matrix, the d = 38 mm res-4 case) and file listings.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The wetbed binary under test; arguments are added with `.arg(s)`.
pub fn wetbed() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wetbed"))
}

/// Running a command to its end.
pub trait Run {
    /// Runs it and returns what it printed and its exit status.
    fn run(&mut self) -> Output;
    /// Runs it; it must succeed (its stderr is shown when it does not).
    fn run_ok(&mut self) -> Output;
}

impl Run for Command {
    fn run(&mut self) -> Output {
        self.output().expect("the wetbed binary runs")
    }

    fn run_ok(&mut self) -> Output {
        let out = self.run();
        assert_success_of(&out, &format!("{self:?}"));
        out
    }
}

/// Bytes printed by a command, as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// What a command printed on stderr.
pub fn stderr(out: &Output) -> String {
    text(&out.stderr)
}

/// What a command printed on stdout.
pub fn stdout(out: &Output) -> String {
    text(&out.stdout)
}

/// The command succeeded; else its exit code and output are shown.
#[track_caller]
pub fn assert_success(out: &Output) {
    assert_success_of(out, "the command");
}

#[track_caller]
fn assert_success_of(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed, exit {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status.code(),
        stdout(out),
        stderr(out)
    );
}

/// Exit 2 (bad input, `src/exit.rs`), no panic, and stderr says `what`;
/// `one_line` for the messages of wetbed itself (clap adds a usage hint
/// below its own).
#[track_caller]
pub fn assert_exit_2(out: &Output, what: &str, one_line: bool) {
    let stderr = stderr(out);
    assert!(!stderr.contains("panicked"), "a panic:\n{stderr}");
    assert_eq!(out.status.code(), Some(2), "exit code, stderr:\n{stderr}");
    assert!(stderr.contains(what), "does not say {what:?}:\n{stderr}");
    if one_line {
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "not one line:\n{stderr}"
        );
    }
}

/// The promise for bad input: exit code 2, no panic, one line on stderr
/// naming `file`, and `place` (a line/column marker) when given.
#[track_caller]
pub fn assert_bad_input(out: &Output, file: &Path, place: Option<&str>) {
    assert_exit_2(out, &file.display().to_string(), true);
    if let Some(place) = place {
        let stderr = stderr(out);
        assert!(stderr.contains(place), "does not say {place:?}:\n{stderr}");
    }
}

/// The core of the promise: exit code 2, no panic, `file` named on stderr.
#[track_caller]
pub fn assert_exit_2_naming(out: &Output, file: &Path) {
    assert_exit_2(out, &file.display().to_string(), false);
}

/// A JSON file, parsed.
pub fn json_file(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// What a successful command printed on stdout, as JSON.
#[track_caller]
pub fn json_stdout(out: &Output) -> serde_json::Value {
    assert_success(out);
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// `dir/metrics.json` (a `post/` folder), parsed.
pub fn metrics(dir: &Path) -> serde_json::Value {
    json_file(&dir.join("metrics.json"))
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A file of the repository, by its path from the repository's root.
pub fn repo_file(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A file of the shared DualSPHysics 5.0 run at d = 38 mm, dp = 6.3 mm
/// beside the repository (`../shared/fixtures/dualsphysics-5.0-d38-dp0.0063/`:
/// frames at 0.100022, 0.200026 and 0.300044 s, the solver writes at the
/// first step past each output time).
fn dualsphysics_fixture(rel: &str) -> PathBuf {
    let path = repo_file("../shared/fixtures/dualsphysics-5.0-d38-dp0.0063").join(rel);
    assert!(
        path.exists(),
        "{}: the shared fixtures must be beside the repository (../shared/fixtures/)",
        path.display()
    );
    path
}

/// The fixture's PartVTK CSV folder (`--format dualsphysics-csv`).
pub fn dualsphysics_csv_fixture() -> PathBuf {
    dualsphysics_fixture("partvtk-csv")
}

/// The fixture's own output folder (`--format dualsphysics-bi4`).
pub fn bi4_fixture() -> PathBuf {
    dualsphysics_fixture("bi4")
}

/// `wetbed ARGS DIR --format dualsphysics-csv --tank 0,2 MORE`.
pub fn wetbed_on(args: &[&str], dir: &Path, more: &[&str]) -> Output {
    wetbed()
        .args(args)
        .arg(dir)
        .args(["--format", "dualsphysics-csv", "--tank", "0,2"])
        .args(more)
        .output()
        .expect("the wetbed binary runs")
}

/// A copy of the fixture whose last frame has the bore's front moved 2 cm
/// downstream: the fluid above the still water (y > 45 mm) within 10 cm of
/// its furthest particle is stretched, x + 2 cm (x - (front - 10 cm)) / 10 cm,
/// so the furthest particles move 2 cm and no gap opens behind them.
pub fn fixture_with_the_front_moved(dir: &Path) -> PathBuf {
    let copy = dir.join("moved");
    std::fs::create_dir(&copy).unwrap();
    for name in ["PartAll_0002.csv", "PartAll_0004.csv", "PartAll_0006.csv"] {
        std::fs::copy(dualsphysics_csv_fixture().join(name), copy.join(name)).unwrap();
    }
    let path = copy.join("PartAll_0006.csv");
    let original = std::fs::read_to_string(&path).unwrap();
    let fluid_xz = |l: &str| {
        let c: Vec<&str> = l.split(';').collect();
        (c.len() > 9 && c[9].trim() == "3").then(|| {
            (
                c[0].trim().parse::<f64>().unwrap(),
                c[2].trim().parse::<f64>().unwrap(),
            )
        })
    };
    let front = original
        .lines()
        .filter_map(fluid_xz)
        .filter(|&(_, z)| z > 0.045)
        .map(|(x, _)| x)
        .fold(f64::NEG_INFINITY, f64::max);
    let start = front - 0.1;
    let mut moved = 0;
    let lines: Vec<String> = original
        .lines()
        .map(|l| match fluid_xz(l) {
            Some((x, z)) if z > 0.045 && x > start => {
                moved += 1;
                let mut c: Vec<String> = l.split(';').map(str::to_owned).collect();
                c[0] = format!("{:.7E}", x + 0.02 * (x - start) / 0.1);
                c.join(";")
            }
            _ => l.to_owned(),
        })
        .collect();
    assert!(moved > 20, "{moved} particles moved");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    copy
}

/// The d = 38 mm channel at res 4 (1,314 particles) with the Morris EOS
/// and the reduced c0: the `wetbed run` flags of the cases that take a
/// second or two.
pub const D38_RES4: &[&str] = &[
    "--depth", "0.038", "--res", "4", "--eos", "morris", "--c0", "12.1",
];

/// The eight SPHERIC reference times minus the 0.043 s shift (`--at`).
pub const SPHERIC_TIMES_SHIFTED: &str = "0.113,0.176,0.238,0.3,0.363,0.425,0.488,0.55";

/// Four very coarse, short cases (a few seconds each): two EOS x two
/// viscosity pairs at res 3 of d = 38 mm, reduced c0, run for `t_end`
/// seconds and judged against Stoker at `stoker_times`; `more_fixed` are
/// further `[fixed]` lines.
pub fn tiny_matrix_of(stoker_times: &str, t_end: f64, more_fixed: &str) -> String {
    format!(
        r#"description = "tiny"
reference = "stoker:{stoker_times}"
shift = 0.043

[fixed]
depth = 0.038
res = 3
c0 = 12.1
t_end = {t_end}
dump_every = 0.0
{more_fixed}
[[axis]]
name = "eos"
values = ["morris", "linear-polynomial"]

[[axis]]
name = "q"
prefix = "q"
values = [{{ q1 = 0.1, q2 = 0.0 }}, {{ q1 = 1.0, q2 = 1.0 }}]
"#
    )
}

/// The tiny matrix of most tests: 0.18 s, judged at the first two SPHERIC
/// times (0.156 and 0.219 s).
pub fn tiny_matrix() -> String {
    tiny_matrix_of("0.156,0.219", 0.18, "")
}

/// Every file under `dir`, recursively, sorted (none when `dir` is missing).
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// The study table of `out` with the wall times zeroed (the one column
/// that differs between a run and its rerun).
pub fn table_without_wall_time(out: &Path) -> Vec<wetbed_reports::StudyRow> {
    let mut rows = wetbed_reports::read_study_table(out).expect("the study table reads back");
    for row in &mut rows {
        row.wall_time_s = 0.0;
    }
    rows
}
