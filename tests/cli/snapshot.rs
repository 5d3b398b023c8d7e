//! `wetbed snapshot --write`/`--check` on the DualSPHysics fixture's
//! PartVTK CSV frames, and the snapshot file under bad input.

use crate::support::{
    assert_exit_2, assert_success, dualsphysics_csv_fixture as fixture_csv,
    fixture_with_the_front_moved, text, wetbed_on,
};

/// `--write` then `--check` of the same frames passes; after the front
/// particles of the last frame moved 2 cm, `--check` exits 1 with a diff
/// that names the last frame's time and the x where eta changed, and
/// nothing at the other frames.
#[test]
fn a_snapshot_passes_its_own_check_and_fails_when_the_front_moves() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("fixture.snapshot");
    let file_arg = file.to_str().unwrap();
    let none = ["--reference", "none"];
    let write = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &[&none[..], &["--write", file_arg]].concat(),
    );
    assert_success(&write);
    let snapshot = std::fs::read_to_string(&file).unwrap();
    assert!(
        snapshot.starts_with("# wetbed surface snapshot, format 1\n# made by: wetbed "),
        "{snapshot}"
    );
    assert!(snapshot.contains("\nt 0.300044\n") && snapshot.ends_with("end 3 603\n"));

    let check = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &[&none[..], &["--check", file_arg]].concat(),
    );
    assert_success(&check);
    assert!(
        text(&check.stdout).contains("603 points at 3 times within 0.002 m"),
        "{}",
        text(&check.stdout)
    );

    let moved = fixture_with_the_front_moved(dir.path());
    let check = wetbed_on(
        &["snapshot"],
        &moved,
        &[&none[..], &["--check", file_arg]].concat(),
    );
    let stdout = text(&check.stdout);
    assert_eq!(
        check.status.code(),
        Some(1),
        "stdout:\n{stdout}\nstderr:\n{}",
        text(&check.stderr)
    );
    assert!(
        stdout.contains("points differ by more than 0.002 m (largest +0.0"),
        "{stdout}"
    );
    assert!(stdout.contains("\n  t = 0.300044 s, x = 0.6"), "{stdout}");
    assert!(
        !stdout.contains("t = 0.100022") && !stdout.contains("t = 0.200026"),
        "{stdout}"
    );
    assert!(text(&check.stderr).contains("the run differs from the snapshot"));
    eprintln!("{stdout}");
    // A wider tolerance than the change lets it pass.
    let lenient = wetbed_on(
        &["snapshot"],
        &moved,
        &[&none[..], &["--check", file_arg, "--tolerance", "0.1"]].concat(),
    );
    assert_success(&lenient);
}

/// The snapshot text cut in its last point line (`2.0000 ...` becomes `2.0`).
fn cut_in_the_last_point(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let last_point = lines[lines.len() - 2];
    assert!(last_point.starts_with("2.0000 "), "{last_point}");
    let kept = lines[..lines.len() - 2].join("\n");
    format!("{kept}\n{}", &last_point[..3])
}

/// A snapshot file that is missing, empty, another file, truncated (at a
/// line boundary or in a line), or holds NaN, x out of order or wrong
/// counts: exit 2, one line naming the file and the line.
#[test]
fn bad_snapshot_files_exit_2_naming_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.snapshot");
    let write = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &[
            "--reference",
            "none",
            "--step",
            "0.5",
            "--write",
            good.to_str().unwrap(),
        ],
    );
    assert_success(&write);
    let text_of_good = std::fs::read_to_string(&good).unwrap();
    // The 3 times x 5 points (x = 0, 0.5, ..., 2 m) after the 5 header lines.
    assert_eq!(
        text_of_good.lines().count(),
        5 + 3 * 6 + 1,
        "{text_of_good}"
    );
    let first_point = text_of_good.lines().nth(6).unwrap().to_owned();
    let cases: Vec<(&str, String, &str)> = vec![
        ("empty", String::new(), "empty file"),
        (
            "other",
            "x,y\n0.1,0.2\n".into(),
            "line 1: expected `# wetbed surface snapshot, format 1`",
        ),
        (
            "truncated",
            text_of_good.replace("end 3 15\n", ""),
            "truncated: no `end TIMES POINTS` line",
        ),
        (
            "cut",
            cut_in_the_last_point(&text_of_good),
            "expected `t TIME`, `x eta` or `end TIMES POINTS`, found \"2.0\"",
        ),
        (
            "nan",
            text_of_good.replacen(&first_point, "0.0000 NaN", 1),
            "line 7: column 2: expected eta in m or `-`, found \"NaN\"",
        ),
        (
            "order",
            text_of_good.replacen("0.5000 ", "-1.0000 ", 1),
            "line 8: x = -1 m does not follow 0 m",
        ),
        (
            "counts",
            text_of_good.replace("end 3 15", "end 3 16"),
            "`end` counts 3 times and 16 points, the file has 3 and 15",
        ),
        (
            "format",
            text_of_good.replace("format 1", "format 2"),
            "line 1: expected `# wetbed surface snapshot, format 1`",
        ),
        (
            "column",
            text_of_good.replacen(&first_point, &format!("{first_point} 5"), 1),
            "line 7: expected `t TIME`, `x eta` or `end TIMES POINTS`",
        ),
        (
            "time",
            text_of_good.replacen("t 0.100022", "t NaN", 1),
            "line 6: expected `t TIME` with the time in s, found \"t NaN\"",
        ),
    ];
    for (name, content, place) in cases {
        let path = dir.path().join(format!("{name}.snapshot"));
        std::fs::write(&path, content).unwrap();
        let run = wetbed_on(
            &["snapshot"],
            &fixture_csv(),
            &["--reference", "none", "--check", path.to_str().unwrap()],
        );
        assert_exit_2(&run, &path.display().to_string(), true);
        assert!(
            text(&run.stderr).contains(place),
            "{name}: does not say {place:?}:\n{}",
            text(&run.stderr)
        );
    }
    let missing = dir.path().join("missing.snapshot");
    let run = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &["--reference", "none", "--check", missing.to_str().unwrap()],
    );
    assert_exit_2(&run, &missing.display().to_string(), true);
    let binary = dir.path().join("binary.snapshot");
    std::fs::write(&binary, b"\xff\xfe\x00 not text").unwrap();
    let folder = dir.path().join("folder.snapshot");
    std::fs::create_dir(&folder).unwrap();
    for (file, says) in [(&binary, "not UTF-8 text"), (&folder, "")] {
        let run = wetbed_on(
            &["snapshot"],
            &fixture_csv(),
            &["--reference", "none", "--check", file.to_str().unwrap()],
        );
        assert_exit_2(&run, &file.display().to_string(), true);
        assert!(text(&run.stderr).contains(says), "{}", text(&run.stderr));
    }
    // --write into a folder that does not exist.
    let nowhere = dir.path().join("no/such/folder/s.snapshot");
    let run = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &["--reference", "none", "--write", nowhere.to_str().unwrap()],
    );
    assert_exit_2(&run, &nowhere.display().to_string(), true);
}
