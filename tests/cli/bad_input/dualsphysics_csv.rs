//! `wetbed post --format dualsphysics-csv` on the PartVTK fixture with
//! one defect each.

use super::*;

/// The DualSPHysics fixture: time on line 2, header on line 4, boundary
/// rows on lines 5-6, fluid rows (Type 3) from line 7; `;`-separated,
/// Pos.x is column 1, Idp column 4, Press column 9.
fn dualsphysics_csv() -> String {
    read_repo_file("postproc/tests/fixtures/dualsphysics/partfluid_0005.csv")
}

/// Feeds `csv` as a folder's one DualSPHysics file and checks the
/// bad-input promise, including no output files.
fn assert_dualsphysics_rejected(csv: &str, place: Option<&str>) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "partfluid_0005.csv", csv);
    let out = post_dualsphysics(dir.path());
    assert_bad_input(&out, &file, place);
    assert_eq!(files_under(dir.path()), vec![file], "partial output left");
}

fn post_dualsphysics(dir: &Path) -> Output {
    let args = [
        "post",
        "--format",
        "dualsphysics-csv",
        "--tank",
        "0,2",
        "--reference",
        "stoker:0.219",
    ];
    wetbed().args(args).arg(dir).run()
}

#[test]
fn dualsphysics_empty_file() {
    assert_dualsphysics_rejected("", Some("line 1"));
}

#[test]
fn dualsphysics_truncated_row() {
    let text = truncated(&dualsphysics_csv(), 20, 30);
    assert_dualsphysics_rejected(&text, Some("line 21"));
}

#[test]
fn dualsphysics_wrong_delimiter() {
    let text = dualsphysics_csv().replace(';', ",");
    assert_dualsphysics_rejected(&text, Some("line 2, column 1"));
}

#[test]
fn dualsphysics_missing_column() {
    let text = drop_column(&dualsphysics_csv(), 4, 9, Some(';'));
    assert_dualsphysics_rejected(&text, Some("no column \"Press [Pa]\""));
}

#[test]
fn dualsphysics_non_numeric_cell() {
    let text = set_cell(&dualsphysics_csv(), 7, 1, Some(';'), "abc");
    assert_dualsphysics_rejected(&text, Some("line 7, column 1"));
}

#[test]
fn dualsphysics_nan_and_inf_cells() {
    for value in ["NaN", "inf"] {
        let text = set_cell(&dualsphysics_csv(), 7, 1, Some(';'), value);
        assert_dualsphysics_rejected(&text, None);
    }
}

#[test]
fn dualsphysics_nan_cell_names_line_and_column() {
    let text = set_cell(&dualsphysics_csv(), 7, 1, Some(';'), "NaN");
    assert_dualsphysics_rejected(&text, Some("line 7, column 1"));
}

#[test]
fn dualsphysics_duplicated_particle_id() {
    let text = set_cell(&dualsphysics_csv(), 8, 4, Some(';'), "0");
    assert_dualsphysics_rejected(&text, Some("line 8"));
}

#[test]
fn dualsphysics_zero_fluid_particles() {
    let text = dualsphysics_csv().replace(";3;\n", ";0;\n");
    assert_dualsphysics_rejected(&text, None);
}

#[test]
fn dualsphysics_directory_instead_of_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("partfluid_0005.csv");
    std::fs::create_dir(&file).unwrap();
    assert_bad_input(&post_dualsphysics(dir.path()), &file, None);
}
