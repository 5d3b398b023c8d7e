//! `wetbed post --format csv`: a lattice of 160 particles with one defect
//! each, CSV dumps in mm (refused with the guess, read with `scale=0.001`),
//! a 2 MiB header line (a bounded read) and two dumps at one time.

use super::*;

/// 160 fluid particles on a 5 mm lattice at the gate (40 x 4), one row each:
/// header on line 1, particle `id` on line `id + 2`, columns
/// `id,x,y,vx,vy,p,rho,kind` (y is column 3).
fn lattice_csv() -> String {
    let d = 0.005;
    let mut text = String::from("id,x,y,vx,vy,p,rho,kind\n");
    for id in 0..160 {
        let (i, j) = (id / 4, id % 4);
        let x = 0.4 + d * (f64::from(i) + 0.5);
        let y = d * (f64::from(j) + 0.5);
        text.push_str(&format!("{id},{x},{y},0,0,0,1000,0\n"));
    }
    text
}

/// `wetbed post --format csv` on a folder holding `a.csv` = `csv`; returns
/// the output, the csv's path and the files the command left in the folder.
fn post_csv(csv: &str) -> (Output, PathBuf, Vec<PathBuf>) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "a.csv", csv);
    let times = write(dir.path(), "times.txt", "a.csv 0.15\n");
    let out = post_csv_at(dir.path(), &times);
    let mut left = files_under(dir.path());
    left.retain(|f| f != &file && f != &times);
    (out, file, left)
}

fn post_csv_at(dir: &Path, times: &Path) -> Output {
    let args = [
        "post",
        "--format",
        "csv",
        "--columns",
        "x=x,y=y,id=id,kind=kind,fluid=0",
        "--shift",
        "0",
        "--reference",
        "stoker:0.15",
        "--tank",
        "0,2",
        "--times",
    ];
    wetbed().args(args).arg(times).arg(dir).run()
}

/// Feeds `csv` and checks the bad-input promise, including no output files.
fn assert_csv_rejected(csv: &str, place: Option<&str>) {
    let (out, file, left) = post_csv(csv);
    assert_bad_input(&out, &file, place);
    assert!(left.is_empty(), "partial output left: {left:?}");
}

#[test]
fn csv_lattice_is_read() {
    let (out, _, left) = post_csv(&lattice_csv());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        left.iter().any(|f| f.ends_with("post/metrics.json")),
        "{left:?}"
    );
}

#[test]
fn csv_empty_file() {
    assert_csv_rejected("", None);
}

#[test]
fn csv_truncated_row() {
    assert_csv_rejected(&truncated(&lattice_csv(), 100, 12), Some("line 101"));
}

#[test]
fn csv_wrong_delimiter() {
    assert_csv_rejected(&lattice_csv().replace(',', "|"), Some("line 1"));
}

#[test]
fn csv_missing_column() {
    let text = drop_column(&lattice_csv(), 1, 3, Some(','));
    assert_csv_rejected(&text, Some("no column \"y\""));
}

#[test]
fn csv_non_numeric_cell() {
    let text = set_cell(&lattice_csv(), 5, 3, Some(','), "abc");
    assert_csv_rejected(&text, Some("line 5, column 3"));
}

#[test]
fn csv_nan_and_inf_cells() {
    for value in ["NaN", "inf", "-inf"] {
        assert_csv_rejected(&set_cell(&lattice_csv(), 5, 3, Some(','), value), None);
    }
}

#[test]
fn csv_nan_cell_names_line_and_column() {
    let text = set_cell(&lattice_csv(), 5, 3, Some(','), "NaN");
    assert_csv_rejected(&text, Some("line 5, column 3"));
}

#[test]
fn csv_duplicated_particle_id() {
    let text = set_cell(&lattice_csv(), 6, 1, Some(','), "3");
    assert_csv_rejected(&text, Some("line 6"));
}

#[test]
fn csv_zero_fluid_particles() {
    let text = lattice_csv().replace(",1000,0\n", ",1000,1\n");
    assert_csv_rejected(&text, None);
}

#[test]
fn csv_directory_instead_of_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.csv");
    std::fs::create_dir(&file).unwrap();
    let times = write(dir.path(), "times.txt", "a.csv 0.15\n");
    assert_bad_input(&post_csv_at(dir.path(), &times), &file, None);
}

/// The lattice of `lattice_csv` with x and y in mm.
fn lattice_csv_in_mm() -> String {
    let mut text = String::from("id,x,y,vx,vy,p,rho,kind\n");
    for line in lattice_csv().lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let mm = |v: &str| v.parse::<f64>().unwrap() * 1000.0;
        text.push_str(&format!(
            "{},{},{},0,0,0,1000,0\n",
            c[0],
            mm(c[1]),
            mm(c[2])
        ));
    }
    text
}

#[test]
fn csv_in_mm_is_refused_with_the_guess() {
    // The lattice spans x 0.4025..0.5975 m, y 0.0025..0.0175 m: in mm its
    // extent is 195, below sqrt(2000 x 200) = 632, so the guess must come
    // from a wider spread: add one particle at x = 1610 mm.
    let mut csv = lattice_csv_in_mm();
    csv.push_str("160,1610,2.5,0,0,0,1000,0\n");
    assert_csv_rejected(&csv, Some("looks like mm: pass --columns ...,scale=0.001"));
}

#[test]
fn csv_in_mm_with_the_scale_is_read() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.csv", &lattice_csv_in_mm());
    let times = write(dir.path(), "times.txt", "a.csv 0.15\n");
    let args = [
        "post",
        "--format",
        "csv",
        "--columns",
        "x=x,y=y,id=id,kind=kind,fluid=0,scale=0.001",
        "--shift",
        "0",
        "--reference",
        "stoker:0.15",
        "--tank",
        "0,2",
        "--times",
    ];
    let out = wetbed().args(args).arg(&times).arg(dir.path()).run();
    assert!(out.status.success(), "{}", stderr(&out));
}

/// A 2 MiB header line: refused at the 1 MiB bound, without reading it all.
#[test]
fn csv_huge_header_line_is_a_bounded_read() {
    let mut csv = "x".repeat(2 << 20);
    csv.push('\n');
    csv.push_str(&lattice_csv());
    assert_csv_rejected(&csv, Some("line 1: longer than 1048576 bytes"));
}

/// Two snapshot files given the same time in `--times`.
#[test]
fn csv_two_dumps_at_one_time() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.csv", &lattice_csv());
    write(dir.path(), "b.csv", &lattice_csv());
    let times = write(dir.path(), "times.txt", "a.csv 0.15\nb.csv 0.15\n");
    let out = post_csv_at(dir.path(), &times);
    assert_bad_input(
        &out,
        &times,
        Some("are both at t = 0.15 s: expected one dump per time"),
    );
}
