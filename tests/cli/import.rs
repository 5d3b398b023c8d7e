//! `wetbed study --import RUNS.csv`: a sweep of other codes' runs (the
//! DualSPHysics fixture and a copy with its front moved) as a study, and
//! the runs table under bad input.

use std::path::Path;
use std::process::Output;

use crate::support::{
    Run, assert_exit_2, assert_success, dualsphysics_csv_fixture as fixture_csv,
    fixture_with_the_front_moved, text, wetbed,
};

/// `wetbed study ARGS` (no folder after the arguments).
fn wetbed_study(args: &[&str]) -> Output {
    wetbed().arg("study").args(args).run()
}

/// The study table's rows as maps of column to cell.
fn study_csv(dir: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_owned))
                .collect()
        })
        .collect()
}

/// An imported two-run sweep: the fixture, and its copy with the front of
/// the last frame moved 2 cm, each with a made-up parameter `variant` (and
/// the same `dp`). Both are post-processed into the study (their own
/// folders only read), the table lists their parameters, particles and
/// errors (equal at the first two times, not at the third), a second run
/// does nothing, a changed row posts only its run again, and `wetbed
/// report` draws Figure 9 grouped by `variant`.
#[test]
fn an_imported_sweep_gives_a_study_table_and_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let moved = fixture_with_the_front_moved(dir.path());
    assert!(moved.ends_with("moved"));
    let runs = dir.path().join("runs.csv");
    let table = |variant: &str| {
        format!(
            "id,folder,format,tank,variant,dp\n\
             original,{},dualsphysics-csv,\"0,2\",as-written,0.0063\n\
             front-moved,moved,dualsphysics-csv,\"0,2\",{variant},0.0063\n",
            fixture_csv().display()
        )
    };
    std::fs::write(&runs, table("front+2cm")).unwrap();
    let sweep = dir.path().join("sweep");
    let args = [
        "--import",
        runs.to_str().unwrap(),
        "--reference",
        "stoker:0.143,0.243,0.343",
        "--out",
        sweep.to_str().unwrap(),
        "--json",
    ];
    let summary = |out: &Output| {
        assert_success(out);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (
            v["posted"].as_u64().unwrap(),
            v["skipped"].as_u64().unwrap(),
            v["failed"].as_u64().unwrap(),
        )
    };
    let clock = std::time::Instant::now();
    assert_eq!(summary(&wetbed_study(&args)), (2, 0, 0));
    eprintln!("import of 2 runs: {:.1} s", clock.elapsed().as_secs_f64());
    let rows = study_csv(&sweep);
    assert_eq!(rows.len(), 2);
    let (moved_row, original) = (&rows[0], &rows[1]);
    assert_eq!(
        (original["case_id"].as_str(), original["variant"].as_str()),
        ("original", "as-written")
    );
    assert_eq!(
        (moved_row["case_id"].as_str(), moved_row["variant"].as_str()),
        ("front-moved", "front+2cm")
    );
    for row in &rows {
        assert_eq!(
            (
                row["status"].as_str(),
                row["dp"].as_str(),
                row["particles"].as_str()
            ),
            ("ok", "0.0063", "2940")
        );
    }
    assert_eq!(original["error_00"], moved_row["error_00"]);
    assert_eq!(original["error_01"], moved_row["error_01"]);
    assert_ne!(original["error_02"], moved_row["error_02"]);
    assert!(sweep.join("cases/original/post/metrics.json").is_file());
    assert!(!fixture_csv().join("post").exists() && !moved.join("post").exists());

    assert_eq!(summary(&wetbed_study(&args)), (0, 2, 0));
    std::fs::write(&runs, table("front+20mm")).unwrap();
    assert_eq!(summary(&wetbed_study(&args)), (1, 1, 0));
    assert_eq!(study_csv(&sweep)[0]["variant"], "front+20mm");

    let report = wetbed().arg("report").arg(&sweep).run();
    assert_success(&report);
    assert!(sweep.join("report/index.html").is_file());
    let figures: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sweep.join("report/figures.json")).unwrap())
            .unwrap();
    assert_eq!(figures["figure9"][0]["axis"], "variant");
    assert!(sweep.join("report/figures/fig9_variant.png").is_file());
    assert_eq!(figures["warnings"], serde_json::json!([]));
}

/// RUNS.csv under bad input: exit 2, one line naming the file, the line
/// and (for a cell) the column; nothing is post-processed.
#[test]
fn bad_import_tables_exit_2_naming_the_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = fixture_csv().display().to_string();
    let good_row = format!("a,{fixture},dualsphysics-csv,\"0,2\",1");
    let cases: Vec<(&str, String, String)> = vec![
        (
            "empty",
            String::new(),
            "empty file: expected a header".into(),
        ),
        (
            "no-folder",
            "id,format\na,csv\n".into(),
            "line 1: no `folder` column".into(),
        ),
        (
            "header-only",
            "id,folder,format,tank,p\n".into(),
            "no runs".into(),
        ),
        (
            "truncated",
            format!("id,folder,format,tank,p\n{good_row}\nb,{fixture},dualsphysics-csv\n"),
            "line 3: 3 cells, the header has 5 columns".into(),
        ),
        (
            "open-quote",
            format!("id,folder,format,tank,p\nb,{fixture},dualsphysics-csv,\"0,2,1\n"),
            "line 2: a quote is left open".into(),
        ),
        (
            "missing-folder",
            "id,folder,format,tank,p\nb,nowhere,dualsphysics-csv,\"0,2\",1\n".into(),
            "line 2: column 2 (folder):".into(),
        ),
        (
            "format",
            format!("id,folder,format,tank,p\nb,{fixture},bi5,\"0,2\",1\n"),
            "line 2: column 3 (format): unknown format \"bi5\"".into(),
        ),
        (
            "tank",
            format!("id,folder,format,tank,p\nb,{fixture},dualsphysics-csv,\"0,x\",1\n"),
            "line 2: column 4 (tank): \"x\" is not a number".into(),
        ),
        (
            "nan",
            format!("id,folder,format,tank,p\nb,{fixture},dualsphysics-csv,\"0,2\",NaN\n"),
            "line 2: column 5 (p): expected a finite number or text, found \"NaN\"".into(),
        ),
        (
            "kinds",
            format!(
                "id,folder,format,tank,p\n{good_row}\nb,{fixture},dualsphysics-csv,\"0,2\",1.o\n"
            ),
            "line 3: column p: expected a number like line 2's, found \"1.o\"".into(),
        ),
        (
            "duplicate",
            format!("id,folder,format,tank,p\n{good_row}\n{good_row}\n"),
            "line 3: case id \"a\" repeats line 2's".into(),
        ),
        (
            "bad-id",
            format!("id,folder,format,tank,p\n.a,{fixture},dualsphysics-csv,\"0,2\",1\n"),
            "line 2: column 1 (id): case id \".a\" cannot be a folder name".into(),
        ),
        (
            "repeated-column",
            format!("id,folder,format,tank,p,p\n{good_row},2\n"),
            "line 1: column name \"p\" is empty or repeated".into(),
        ),
        (
            "unnamed-column",
            format!("id,folder,format,tank,,p\n{good_row},2\n"),
            "line 1: column name \"\" is empty or repeated".into(),
        ),
        (
            "fixed-name",
            format!("id,folder,format,tank,particles\n{good_row}\n"),
            "line 1: parameter \"particles\" has the name of a study-table column".into(),
        ),
    ];
    for (name, content, place) in cases {
        let path = dir.path().join(format!("{name}.csv"));
        std::fs::write(&path, content).unwrap();
        let out = dir.path().join(format!("{name}-study"));
        let run = wetbed_study(&[
            "--import",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_exit_2(&run, &path.display().to_string(), true);
        assert!(
            text(&run.stderr).contains(&place),
            "{name}: does not say {place:?}:\n{}",
            text(&run.stderr)
        );
        assert!(!out.join("cases").exists(), "{name}: something was written");
    }
    let binary = dir.path().join("binary.csv");
    std::fs::write(&binary, b"id,folder\n\xff\xfe,x\n").unwrap();
    let run = wetbed_study(&["--import", binary.to_str().unwrap(), "--out", "x"]);
    assert_exit_2(&run, &binary.display().to_string(), true);
    let missing = dir.path().join("missing.csv");
    let run = wetbed_study(&["--import", missing.to_str().unwrap(), "--out", "x"]);
    assert_exit_2(&run, &missing.display().to_string(), true);
    let with_matrix = wetbed_study(&[
        "--import",
        missing.to_str().unwrap(),
        "--matrix",
        "quick",
        "--out",
        "x",
    ]);
    assert_exit_2(&with_matrix, "cannot be used with", false);
}

/// A RUNS.csv saved with a byte-order mark reads as without it (its `id`
/// column is the ids, not a parameter), and a run whose dump is malformed
/// is a failed case whose reason names the dump, beside the others.
#[test]
fn a_byte_order_mark_is_skipped_and_a_bad_run_fails_naming_its_dump() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken");
    std::fs::create_dir(&broken).unwrap();
    let dump = broken.join("PartAll_0002.csv");
    std::fs::write(&dump, "junk\n").unwrap();
    let runs = dir.path().join("runs.csv");
    std::fs::write(
        &runs,
        format!(
            "\u{feff}id,folder,format,tank,p\n\
             good,{},dualsphysics-csv,\"0,2\",1\n\
             bad,broken,dualsphysics-csv,\"0,2\",2\n",
            fixture_csv().display()
        ),
    )
    .unwrap();
    let sweep = dir.path().join("sweep");
    let run = wetbed_study(&[
        "--import",
        runs.to_str().unwrap(),
        "--reference",
        "stoker:0.143",
        "--out",
        sweep.to_str().unwrap(),
    ]);
    assert_success(&run);
    let rows = wetbed_reports::read_study_table(&sweep).unwrap();
    let ids: Vec<&str> = rows.iter().map(|r| r.case_id.as_str()).collect();
    assert_eq!(ids, ["bad", "good"]);
    let params: Vec<&String> = rows[1].params.keys().collect();
    assert_eq!(params, ["p"]);
    assert_eq!(rows[0].status, "failed");
    let failure = rows[0].failure.clone().unwrap_or_default();
    assert!(failure.contains(&dump.display().to_string()), "{failure}");
    assert_eq!(rows[1].status, "ok");
}
