//! `wetbed study --matrix FILE --dry-run` on matrices with one defect each.

use super::*;

/// A valid one-axis matrix over a fixed table (the fixed keys on lines 2-3,
/// the axis values on line 7).
const MATRIX: &str =
    "[fixed]\nres = 4\nc0 = 12.1\n\n[[axis]]\nname = \"eos\"\nvalues = [\"morris\", \"tait\"]\n";

/// `wetbed study --matrix FILE --dry-run` on a matrix holding `text`.
fn dry_run(text: &str) -> (Output, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "m.toml", text);
    let out = wetbed()
        .args(["study", "--dry-run", "--matrix"])
        .arg(&file)
        .run();
    (out, file, dir)
}

fn assert_matrix_rejected(text: &str, place: Option<&str>) {
    let (out, file, _dir) = dry_run(text);
    assert_bad_input(&out, &file, place);
}

#[test]
fn matrix_valid_lists_its_cases() {
    let (out, _, _dir) = dry_run(MATRIX);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 2);
}

#[test]
fn matrix_truncated_file() {
    let text = &MATRIX[..MATRIX.len() - 10];
    assert_matrix_rejected(text, Some(":7:"));
}

#[test]
fn matrix_wrong_delimiter() {
    assert_matrix_rejected(&MATRIX.replace("res = 4", "res: 4"), Some(":2:"));
}

#[test]
fn matrix_missing_key() {
    assert_matrix_rejected(
        &MATRIX.replace("name = \"eos\"\n", ""),
        Some("missing field `name`"),
    );
}

#[test]
fn matrix_non_numeric_nan_and_inf_values() {
    for value in ["\"four\"", "nan", "inf"] {
        assert_matrix_rejected(&MATRIX.replace("res = 4", &format!("res = {value}")), None);
        assert_matrix_rejected(&MATRIX.replace("c0 = 12.1", &format!("c0 = {value}")), None);
    }
}

#[test]
fn matrix_non_numeric_value_names_its_line() {
    assert_matrix_rejected(&MATRIX.replace("res = 4", "res = \"four\""), Some(":2:"));
}

#[test]
fn matrix_nan_value_is_named() {
    assert_matrix_rejected(&MATRIX.replace("c0 = 12.1", "c0 = nan"), Some(":3:"));
    assert_matrix_rejected(&MATRIX.replace("c0 = 12.1", "c0 = inf"), Some("c0"));
}

/// The matrix's analogue of a duplicated id: two cases with one id.
#[test]
fn matrix_duplicated_case_id() {
    let (out, _, _dir) = dry_run(&MATRIX.replace("\"tait\"", "\"morris\""));
    let stderr = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("share the id `morris`"), "{stderr}");
}

#[test]
fn matrix_duplicated_case_id_names_the_file() {
    assert_matrix_rejected(&MATRIX.replace("\"tait\"", "\"morris\""), None);
}

#[test]
fn matrix_directory_instead_of_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("m.toml");
    std::fs::create_dir(&folder).unwrap();
    let out = wetbed()
        .args(["study", "--dry-run", "--matrix"])
        .arg(&folder)
        .run();
    assert_bad_input(&out, &folder, None);
}

/// A rejected matrix leaves no study directory behind.
#[test]
fn matrix_rejected_before_the_study_directory_is_touched() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(
        dir.path(),
        "m.toml",
        &MATRIX.replace("res = 4", "res = \"four\""),
    );
    let study = dir.path().join("study");
    let out = wetbed()
        .args(["study", "--out"])
        .arg(&study)
        .arg("--matrix")
        .arg(&file)
        .run();
    assert_bad_input(&out, &file, None);
    assert!(files_under(&study).is_empty(), "{:?}", files_under(&study));
}

#[test]
fn matrix_axis_values_not_a_list() {
    assert_matrix_rejected(
        &MATRIX.replace("[\"morris\", \"tait\"]", "\"morris\""),
        Some(":7:"),
    );
}

#[test]
fn matrix_unknown_case_key() {
    assert_matrix_rejected(&MATRIX.replace("c0 = 12.1", "q3 = 1.0"), Some("q3"));
}
