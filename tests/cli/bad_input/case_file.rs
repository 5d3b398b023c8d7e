//! `wetbed run --case FILE` on case files and run.json files with one
//! defect each.

use super::*;

/// `wetbed run --case FILE` with a case file named `name` holding `text`;
/// checked against the bad-input promise, and the run directory must not
/// hold any file.
fn assert_case_rejected(name: &str, text: &str, place: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), name, text);
    let run = dir.path().join("run");
    let out = run_case(&file, &run);
    assert_bad_input(&out, &file, place);
    assert!(files_under(&run).is_empty(), "partial output in {run:?}");
}

fn run_case(case: &Path, run: &Path) -> Output {
    wetbed()
        .args(["run", "--quiet", "--out"])
        .arg(run)
        .arg("--case")
        .arg(case)
        .run()
}

/// An empty case file is the default case (contract 1: every field has a
/// default), so it runs; here at the coarsest resolution for 1 ms.
#[test]
fn case_empty_file_is_the_default_case() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "case.toml", "");
    let run = dir.path().join("run");
    let args = ["run", "--quiet", "--res", "1", "--t-end", "0.001", "--out"];
    let out = wetbed().args(args).arg(&run).arg("--case").arg(&file).run();
    assert!(out.status.success(), "{}", stderr(&out));
    let manifest = std::fs::read_to_string(run.join("run.json")).unwrap();
    assert!(manifest.contains("\"depth\": 0.018"), "{manifest}");
}

#[test]
fn case_truncated_file() {
    assert_case_rejected(
        "case.toml",
        "depth = 0.038\nres = ",
        Some("line 2, column 7"),
    );
}

#[test]
fn case_wrong_delimiter() {
    assert_case_rejected("case.toml", "depth: 0.038\n", Some("line 1"));
}

/// A run.json is a case file through its `case` key; without it, a key is missing.
#[test]
fn case_missing_key_in_run_json() {
    let text = "{\n  \"format_version\": 1\n}\n";
    assert_case_rejected("run.json", text, Some("missing field `case`"));
}

#[test]
fn case_non_numeric_value() {
    let text = "res = 4\ndepth = \"abc\"\n";
    assert_case_rejected("case.toml", text, Some("line 2, column 9"));
}

#[test]
fn case_nan_and_inf_values() {
    for (text, key) in [
        ("depth = nan\n", "`depth`"),
        ("c0 = inf\n", "`c0`"),
        ("q1 = -inf\n", "`q1`"),
    ] {
        assert_case_rejected("case.toml", text, Some(key));
    }
}

/// The case's analogue of a duplicated id: a key given twice.
#[test]
fn case_duplicated_key() {
    let text = "depth = 0.038\ndepth = 0.018\n";
    assert_case_rejected("case.toml", text, Some("line 2, column 1"));
}

#[test]
fn case_directory_instead_of_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("case.toml");
    std::fs::create_dir(&folder).unwrap();
    let run = dir.path().join("run");
    assert_bad_input(&run_case(&folder, &run), &folder, None);
    assert!(files_under(&run).is_empty());
}

#[test]
fn case_run_json_truncated() {
    let text = "{\n  \"case\": {\n    \"res\": 4,\n";
    assert_case_rejected("run.json", text, Some("line 4"));
}

#[test]
fn case_run_json_wrong_type() {
    let text = "{\n  \"case\": {\n    \"res\": \"four\"\n  }\n}\n";
    assert_case_rejected("run.json", text, Some("line 3"));
}
