//! End-to-end tests of `wetbed study` through the binary: dry runs of the
//! paper matrix (ids, filters, shards), input errors, and a study killed
//! with SIGKILL and run again.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant, SystemTime};

use crate::support::{Run, stderr, stdout, table_without_wall_time, tiny_matrix, wetbed};

fn stdout_lines(output: &Output) -> Vec<String> {
    assert!(output.status.success(), "wetbed failed: {}", stderr(output));
    String::from_utf8(output.stdout.clone())
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

fn dry_run(extra: &[&str]) -> Vec<String> {
    let mut args = vec!["study", "--matrix", "paper", "--dry-run"];
    args.extend_from_slice(extra);
    let output = wetbed().args(&args).run();
    // Nothing but the ids on stdout; the cost table goes to stderr.
    let ids = stdout_lines(&output);
    let costs = stderr(&output);
    assert!(
        costs.contains(&format!("\n{} cases, estimated CPU time ", ids.len())),
        "{costs}"
    );
    ids
}

#[test]
fn the_paper_matrix_has_144_unique_ids_and_res_4_has_36() {
    let all = dry_run(&[]);
    assert_eq!(all.len(), 144);
    assert_eq!(all.iter().collect::<BTreeSet<_>>().len(), 144);
    // A dry run prints ids and nothing else: each line is one safe name.
    for id in &all {
        assert!(
            id.chars()
                .all(|c| c.is_ascii_alphanumeric() || "._+-".contains(c)),
            "{id}"
        );
    }
    assert!(all.contains(&"gruneisen_q0.1-0_res10_wall1_hdyn".to_string()));
    let res4 = dry_run(&["--filter", "res=4"]);
    assert_eq!(res4.len(), 36);
    assert!(res4.iter().all(|id| id.contains("_res4_")));
}

/// 48 cases of the paper's model (walls x 4 viscosity pairs x 3
/// resolutions x 2 c0) and the modern preset at 3 resolutions; the cost
/// table on stderr has one line per case with its particles and steps
/// (res 10 at d = 0.038 m: 8,210 particles, the tank's water to half a
/// particle; physical c0: 597,613 steps).
#[test]
fn open_questions_lists_57_cases_with_their_costs() {
    let output = wetbed()
        .args(["study", "--matrix", "open-questions", "--dry-run"])
        .run();
    let ids = stdout_lines(&output);
    assert_eq!(ids.len(), 57);
    for id in [
        "penalty_q0.1-0_res4_c1484",
        "dbc_q0.01-0_res10_c12.1",
        "modern_res6",
        "dbc_q0.1-0_res6_c1484_shepard30",
    ] {
        assert!(ids.contains(&id.to_string()), "{id}");
    }
    let costs = stderr(&output);
    let line = costs
        .lines()
        .find(|l| l.starts_with("penalty_q1-1_res10_c1484 "))
        .unwrap_or_else(|| panic!("{costs}"));
    let fields: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(fields[1..3], ["8210", "597613"], "{line}");
    assert!(costs.contains("57 cases, estimated CPU time"), "{costs}");
    let modern = wetbed()
        .args([
            "study",
            "--matrix",
            "open-questions",
            "--filter",
            "model=modern",
            "--dry-run",
        ])
        .run();
    assert_eq!(
        stdout_lines(&modern),
        ["modern_res10", "modern_res4", "modern_res6"]
    );
}

#[test]
fn three_shards_cover_the_paper_matrix_exactly_once() {
    let all: BTreeSet<String> = dry_run(&[]).into_iter().collect();
    let mut seen = Vec::new();
    for k in 1..=3 {
        let part = dry_run(&["--shard", &format!("{k}/3")]);
        // 144 / 3 = 48 per shard.
        assert_eq!(part.len(), 48, "shard {k}/3");
        seen.extend(part);
    }
    assert_eq!(seen.len(), 144);
    assert_eq!(seen.into_iter().collect::<BTreeSet<_>>(), all);
}

#[test]
fn an_unknown_filter_key_is_bad_input_and_lists_the_axes() {
    let out = wetbed()
        .args([
            "study",
            "--matrix",
            "paper",
            "--filter",
            "colour=red",
            "--dry-run",
        ])
        .run();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("`colour` is not an axis of matrix `paper`; its axes are eos, q (q1, q2), res, wall_scale, h"),
        "{err}"
    );
}

#[test]
fn a_study_without_out_or_with_a_bad_shard_is_bad_input() {
    let out = wetbed().args(["study", "--matrix", "quick"]).run();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--out STUDY_DIR is needed"));
    let out = wetbed()
        .args(["study", "--matrix", "quick", "--shard", "4/3", "--dry-run"])
        .run();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("1 <= K <= N"));
}

#[test]
fn a_bad_matrix_file_names_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        "[fixed]\nres = 4\n\n[[axis]]\nname = \"eos\"\nvalues = [\"water\"]\n",
    )
    .unwrap();
    let out = wetbed()
        .args(["study", "--matrix", path.to_str().unwrap(), "--dry-run"])
        .run();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:6:", path.display())), "{err}");
    assert!(err.contains("water"), "{err}");
}

#[test]
fn list_names_the_built_in_matrices() {
    let text = stdout_lines(&wetbed().args(["study", "--list"]).run()).join("\n");
    for name in ["paper ", "paper-d38", "quick", "open-questions"] {
        assert!(text.contains(name), "{text}");
    }
    assert!(text.contains(" 144 cases"), "{text}");
}

fn study_command(matrix: &Path, out: &Path) -> Command {
    let mut cmd = wetbed();
    cmd.args(["study", "--jobs", "1", "--json", "--matrix"])
        .arg(matrix)
        .arg("--out")
        .arg(out);
    cmd
}

fn summary(output: &Output) -> serde_json::Value {
    assert!(output.status.success(), "study failed: {}", stderr(output));
    serde_json::from_slice(&output.stdout).expect("--json prints JSON")
}

/// The cases the study has recorded as finished, with the modification
/// times of their run.json and metrics.json.
fn finished_cases(out: &Path) -> Vec<(String, SystemTime, SystemTime)> {
    let mut done = Vec::new();
    let Ok(entries) = std::fs::read_dir(out.join("cases")) else {
        return done;
    };
    for entry in entries.flatten() {
        let dir: PathBuf = entry.path();
        let record = std::fs::read_to_string(dir.join("study-case.json")).unwrap_or_default();
        if !record.contains("\"status\": \"ok\"") {
            continue;
        }
        let mtime = |p: &Path| std::fs::metadata(p).unwrap().modified().unwrap();
        let name = entry.file_name().to_string_lossy().into_owned();
        done.push((
            name,
            mtime(&dir.join("run.json")),
            mtime(&dir.join("post/metrics.json")),
        ));
    }
    done.sort();
    done
}

#[test]
fn a_killed_study_resumes_without_recomputing_and_gives_the_same_table() {
    let dir = tempfile::tempdir().unwrap();
    let matrix = dir.path().join("tiny.toml");
    std::fs::write(&matrix, tiny_matrix()).unwrap();

    // Uninterrupted.
    let whole = dir.path().join("whole");
    let first = summary(&study_command(&matrix, &whole).output().unwrap());
    assert_eq!(
        (first["cases"].as_u64(), first["ran"].as_u64()),
        (Some(4), Some(4))
    );
    assert_eq!(first["failed"].as_u64(), Some(0), "{first}");

    // Killed as soon as the first case is complete and in the table.
    let killed = dir.path().join("killed");
    let mut child = study_command(&matrix, &killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !killed.join("study.parquet").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no case finished"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let before = finished_cases(&killed);
    assert!(
        (1..4).contains(&before.len()),
        "{} cases finished",
        before.len()
    );
    // The table is rewritten as each case ends, so the killed study left one
    // with the cases it finished (a case may end between the two reads).
    let rows = wetbed_reports::read_study_table(&killed).unwrap().len();
    assert!((1..=before.len()).contains(&rows), "{rows} rows");

    // Run again: the finished cases are skipped and their files untouched.
    let second = summary(&study_command(&matrix, &killed).output().unwrap());
    assert_eq!(
        second["skipped"].as_u64(),
        Some(before.len() as u64),
        "{second}"
    );
    assert_eq!(
        second["ran"].as_u64(),
        Some(4 - before.len() as u64),
        "{second}"
    );
    let after = finished_cases(&killed);
    assert_eq!(after.len(), 4);
    for case in &before {
        assert!(after.contains(case), "{} was recomputed", case.0);
    }
    assert_eq!(
        table_without_wall_time(&killed),
        table_without_wall_time(&whole)
    );
}

/// An axis with the prefix `.` would make every case folder hidden (and
/// skipped by the study table): the study refuses it before running
/// anything, naming the axis and value.
#[test]
fn a_dot_prefixed_matrix_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let matrix = dir.path().join("dot.toml");
    let text = tiny_matrix().replace("name = \"eos\"\n", "name = \"eos\"\nprefix = \".\"\n");
    std::fs::write(&matrix, text).unwrap();
    let out = dir.path().join("study");
    let run = study_command(&matrix, &out).output().unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = stderr(&run);
    assert!(
        err.contains(
            "matrix `dot`: the case id `.morris_q0.1-0` cannot be a folder name \
             (it starts with a dot: a hidden folder): axis `eos` value `morris` gives \
             the token `.morris`"
        ),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(!out.exists(), "nothing may be written before the refusal");
}

/// Every folder under `cases/` is in the table or listed with the reason
/// it is not; a malformed metrics.json of a finished case is an error
/// (exit 2) naming the file, not a silently empty row.
#[test]
fn no_case_folder_is_dropped_silently() {
    let dir = tempfile::tempdir().unwrap();
    let matrix = dir.path().join("tiny.toml");
    std::fs::write(&matrix, tiny_matrix()).unwrap();
    let out = dir.path().join("study");
    let one_case = |json: bool| {
        let mut cmd = wetbed();
        cmd.args([
            "study",
            "--jobs",
            "1",
            "--filter",
            "eos=morris,q=0.1-0",
            "--matrix",
        ])
        .arg(&matrix)
        .arg("--out")
        .arg(&out);
        if json {
            cmd.arg("--json");
        }
        cmd.output().unwrap()
    };
    let first = summary(&one_case(true));
    assert_eq!(first["table_rows"].as_u64(), Some(1), "{first}");
    assert_eq!(first["left_out"], serde_json::json!([]), "{first}");

    // A folder without a record (a case another shard is running, or one
    // killed half way) is named with its reason.
    std::fs::create_dir_all(out.join("cases/morris_q1-1")).unwrap();
    let second = one_case(false);
    assert!(second.status.success());
    let text = stdout(&second);
    assert!(text.contains("study table (1 cases)"), "{text}");
    assert!(
        text.contains(
            "left out of the table: 1 case folder\n  morris_q1-1: unfinished: no study-case.json yet"
        ),
        "{text}"
    );

    // The finished case's metrics.json, broken: the table refuses it.
    let metrics = out.join("cases/morris_q0.1-0/post/metrics.json");
    std::fs::write(&metrics, "{\"mean_error\": 0.25,\n").unwrap();
    let third = one_case(false);
    assert_eq!(third.status.code(), Some(2));
    let err = stderr(&third);
    let last = err.lines().last().unwrap_or_default();
    assert!(
        last.starts_with(&format!("error: {}: line 2", metrics.display())),
        "{err}"
    );
}
