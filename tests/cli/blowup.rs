//! A blow-up inside a study: a deliberately unstable
//! case is recorded as failed with its reason (step, time, particle,
//! cause) in the study table and in its study-case.json, keeps its dumps,
//! does not stop the other case, and the report shows it as failed: a
//! failed row on index.html and, in Figure 9, a missing bar (no number),
//! not a zero.
//!
//! The unstable case: c0 = 3 m/s with the Morris EOS, P = c0^2 (rho - rho0).
//! Holding a dynamic pressure rho0 v^2 / 2 takes a compression
//! v^2 / (2 c0^2), which passes the solver's density bound 0.3 at
//! v = 3 sqrt(0.6) = 2.3 m/s, a speed the collapsing column reaches: the
//! run stops at step 67, t = 0.087 s (measured). A CFL of 5 would be the
//! other classic, but the case check refuses CFL > 1 as bad input.

use crate::support::{Run, json_file, wetbed};

const MATRIX: &str = r#"
description = "one stable case, one that blows up"
reference = "stoker:0.156"
shift = 0.043

[fixed]
depth = 0.038
res = 3
eos = "morris"
t_end = 0.12
dump_every = 0.0

[[axis]]
name = "c0"
prefix = "c"
values = [12.1, 3.0]
"#;

/// The reason names the step, the time, the particle and the cause.
fn assert_names_step_time_particle_cause(reason: &str) {
    for part in [
        "run: blow-up at step ",
        ", t = ",
        " s, particle ",
        ": density ",
    ] {
        assert!(reason.contains(part), "{part:?} missing from {reason:?}");
    }
}

#[test]
fn a_blown_up_case_is_failed_in_table_record_and_report_and_the_other_finishes() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("matrix.toml"), MATRIX).unwrap();
    let out = wetbed()
        .args([
            "study",
            "--jobs",
            "1",
            "--json",
            "--matrix",
            "matrix.toml",
            "--out",
            "s",
        ])
        .current_dir(tmp.path())
        .run_ok();
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["ran"], 2, "{summary}");
    assert_eq!(summary["failed"], 1, "{summary}");
    assert_eq!(summary["failures"][0]["id"], "c3");
    let study = tmp.path().join("s");

    // The record and the run directory of the failed case.
    let record = json_file(&study.join("cases/c3/study-case.json"));
    assert_eq!(record["status"], "failed");
    assert_names_step_time_particle_cause(record["failure"].as_str().unwrap());
    let run = json_file(&study.join("cases/c3/run.json"));
    assert_eq!(run["status"], "failed");
    assert!(study.join("cases/c3/dumps/00000.parquet").is_file());

    // The table: one failed row with the reason and no error, one ok row.
    let rows = wetbed_reports::read_study_table(&study).unwrap();
    let row = |id: &str| rows.iter().find(|r| r.case_id == id).unwrap().clone();
    let (bad, good) = (row("c3"), row("c12.1"));
    assert_eq!(bad.status, "failed");
    assert_names_step_time_particle_cause(bad.failure.as_deref().unwrap());
    assert_eq!(bad.failure.as_deref(), record["failure"].as_str());
    assert_eq!(bad.mean_error, None);
    assert!(bad.steps > 0, "the steps taken before the blow-up are kept");
    assert_eq!(good.status, "ok");
    assert!(good.mean_error.is_some_and(|e| e > 0.0 && e < 1.0));

    // The report: a failed row and section, and a missing bar in Figure 9.
    wetbed()
        .args(["report", "s"])
        .current_dir(tmp.path())
        .run_ok();
    let html = std::fs::read_to_string(study.join("report/index.html")).unwrap();
    assert!(html.contains("1 failed"), "the summary counts it");
    assert!(html.contains("<tr class=\"failed\">"), "no failed row");
    assert!(html.contains("Failed: run: blow-up at step "), "no reason");
    let figures = json_file(&study.join("report/figures.json"));
    let by_c0 = figures["figure9"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["axis"] == "c0")
        .expect("Figure 9 grouped by c0");
    let bar = |value: &str| {
        by_c0["groups"]
            .as_array()
            .unwrap()
            .iter()
            .find(|g| g["value"] == value)
            .unwrap()["bars"][0]
            .clone()
    };
    assert!(bar("3.0")["mean_error"].is_null(), "{}", bar("3.0"));
    assert_eq!(bar("3.0")["failed"], serde_json::json!(["c3"]));
    assert_eq!(bar("12.1")["mean_error"].as_f64(), good.mean_error);
    assert!(study.join("report/figures/fig9_c0.svg").is_file());
}
