//! `wetbed post` and `wetbed bench post` from the command line.

use std::path::PathBuf;

use crate::support::{Run, repo_file, stderr, wetbed};

fn fixture(rel: &str) -> PathBuf {
    repo_file("postproc/tests/fixtures").join(rel)
}

/// A wetbed run against Stoker profiles at its two dump times (+ 0.043 s).
#[test]
fn post_writes_metrics_for_a_wetbed_run() {
    let out = tempfile::tempdir().unwrap();
    let status = wetbed()
        .args([
            "post",
            "--reference",
            "stoker:0.156,0.219",
            "--shift",
            "0.043",
            "--out",
        ])
        .arg(out.path())
        .arg(fixture("wetbed-d38-res4"))
        .run();
    assert!(status.status.success(), "{}", stderr(&status));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("metrics.json")).unwrap())
            .unwrap();
    assert_eq!(metrics["per_time"].as_array().unwrap().len(), 2);
    for key in [
        "mean_error",
        "shift",
        "grid_spacing",
        "reference",
        "arc_radius",
        "dummy_spacing",
        "wetbed_version",
        "window",
    ] {
        assert!(!metrics[key].is_null(), "metrics.json lacks {key}");
    }
}

/// A folder of DualSPHysics CSVs with --tank walls: the time comes from the file.
#[test]
fn post_reads_a_foreign_folder() {
    let out = tempfile::tempdir().unwrap();
    let status = wetbed()
        .args([
            "post",
            "--format",
            "dualsphysics-csv",
            "--tank",
            "0,2",
            "--reference",
            "stoker:0.219",
            "--out",
        ])
        .arg(out.path())
        .arg(fixture("dualsphysics"))
        .run();
    assert!(status.status.success(), "{}", stderr(&status));
    let text = std::fs::read_to_string(out.path().join("metrics.json")).unwrap();
    assert!(text.contains("\"t_sim\": 0.176"), "{text}");
}

/// Bad input exits with 2 and a one-line message naming the file, line and column.
#[test]
fn malformed_input_exits_2_with_the_place() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("a.csv"),
        "x,y,vx,vy,p,rho\n0.1,zz,0,0,0,1000\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("times.txt"), "a.csv 0.1\n").unwrap();
    let output = wetbed()
        .args([
            "post",
            "--format",
            "csv",
            "--reference",
            "stoker:0.15",
            "--times",
        ])
        .arg(dir.path().join("times.txt"))
        .arg(dir.path())
        .run();
    assert_eq!(output.status.code(), Some(2));
    let stderr = stderr(&output);
    assert!(
        stderr.contains("a.csv") && stderr.contains("line 2, column 2"),
        "{stderr}"
    );
    let missing = wetbed().args(["post", "/nonexistent/run"]).run();
    assert_eq!(missing.status.code(), Some(2));
}

/// The bench prints one JSON object with the promised keys.
#[test]
fn bench_post_prints_json() {
    let output = wetbed()
        .args([
            "bench",
            "post",
            "--threads",
            "1",
            "--json",
            "--repetitions",
            "1",
        ])
        .run();
    assert!(output.status.success(), "{}", stderr(&output));
    let v: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    for key in [
        "ms_per_snapshot",
        "particles",
        "grid_nodes",
        "threads",
        "stages",
    ] {
        assert!(!v[key].is_null(), "no {key} in {v}");
    }
    assert_eq!(v["grid_nodes"], 100_000);
    assert!(v["particles"].as_u64().unwrap() > 25_000);
}
