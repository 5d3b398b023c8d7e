//! `wetbed reference show` and `verify` on a SPHERIC archive profile with
//! one defect each.

use super::*;

/// A real SPHERIC archive profile (CRLF, two columns x y in cm, 71 lines).
fn spheric_profile() -> String {
    read_repo_file("reference/data/spheric-test5/d38_3.dat")
}

/// `wetbed reference show` on a `d38_3.dat` holding `text`, checked
/// against the bad-input promise (`place` as `:LINE:COLUMN`).
fn assert_profile_rejected(text: &str, place: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "d38_3.dat", text);
    let out = wetbed().args(["reference", "show"]).arg(&file).run();
    assert_bad_input(&out, &file, place);
    assert_eq!(files_under(dir.path()), vec![file], "output left");
}

#[test]
fn profile_empty_file() {
    assert_profile_rejected("", Some(":1:1:"));
}

#[test]
fn profile_truncated_line() {
    let text = truncated(&spheric_profile(), 2, 6);
    assert_profile_rejected(&text, Some(":3:1:"));
}

#[test]
fn profile_wrong_delimiter() {
    let text = spheric_profile().replace("    ", ";");
    assert_profile_rejected(&text, Some(":1:"));
}

#[test]
fn profile_missing_column() {
    let text = drop_column(&spheric_profile(), 1, 2, None);
    assert_profile_rejected(&text, Some(":1:1:"));
}

#[test]
fn profile_non_numeric_nan_and_inf_cells() {
    for value in ["abc", "NaN", "inf"] {
        let text = set_cell(&spheric_profile(), 3, 1, None, value);
        assert_profile_rejected(&text, Some(":3:1:"));
    }
}

/// The profile's analogue of a duplicated id: the same label twice.
#[test]
fn profile_given_twice() {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["a", "b"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
        write(&dir.path().join(sub), "d38_3.dat", &spheric_profile());
    }
    let list = format!("{0}/a/d38_3.dat,{0}/b/d38_3.dat", dir.path().display());
    let out = &mut wetbed().args(["reference", "show", &list]).run();
    assert_bad_input(out, &dir.path().join("b/d38_3.dat"), None);
}

#[test]
fn profile_folder_without_profiles() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("d38_3.dat");
    std::fs::create_dir(&folder).unwrap();
    let out = wetbed().args(["reference", "show"]).arg(&folder).run();
    assert_bad_input(&out, &folder, None);
}

#[test]
fn verify_missing_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("d38_3.dat");
    let out = wetbed().args(["reference", "verify"]).arg(&file).run();
    assert_exit_2_naming(&out, &file);
}

#[test]
fn verify_missing_file_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("d38_3.dat");
    let out = wetbed().args(["reference", "verify"]).arg(&file).run();
    assert_bad_input(&out, &file, None);
}

/// `verify` judges bytes, so an empty or cut file is a verdict, not an error.
#[test]
fn verify_calls_empty_and_truncated_files_modified() {
    let dir = tempfile::tempdir().unwrap();
    for text in [String::new(), truncated(&spheric_profile(), 2, 6)] {
        let file = write(dir.path(), "d38_3.dat", &text);
        let out = wetbed().args(["reference", "verify"]).arg(&file).run();
        assert!(out.status.success(), "{}", stderr(&out));
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("modified (d38_3)"), "{stdout}");
    }
}

#[test]
fn verify_folder_without_profiles() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("d38_3.dat");
    std::fs::create_dir(&folder).unwrap();
    let out = wetbed().args(["reference", "verify"]).arg(&folder).run();
    assert_bad_input(&out, &folder, None);
}
