//! End-to-end test of `wetbed run`: a tiny case from flags, its run.json and
//! dumps, the viscosity convention and tank fill flags, a bad flag value and
//! an unsupported wall model.

use crate::support::{Run, stderr, wetbed};

#[test]
fn run_writes_run_json_and_dumps_at_the_exact_times() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let status = wetbed()
        .args([
            "run", "--quiet", "--depth", "0.038", "--res", "2", "--eos", "morris", "--c0", "12.1",
        ])
        .args([
            "--t-end",
            "0.03",
            "--dump-every",
            "0",
            "--at",
            "0.013,0.02",
            "--vtk",
            "--out",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "finished");
    let times: Vec<f64> = run["dumps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["time"].as_f64().unwrap())
        .collect();
    assert_eq!(times, vec![0.0, 0.013, 0.02, 0.03]);
    assert!(out.join("dumps/00003.parquet").is_file() && out.join("dumps/00003.vtp").is_file());
    assert_eq!(run["case"]["eos"], "morris");
}

/// `--q-convention` and `--tank-fill` land in run.json's case; at d = 38 mm,
/// res 2 (d0 = 0.019 m) a 0.168 m tank holds 0.38 x 0.168 / 0.019^2 =
/// 176.8 -> 177 particles and the channel 1.62 x 0.038 / 0.019^2 = 170.5
/// -> 171: 348 fluid particles.
#[test]
fn q_convention_and_tank_fill_reach_the_case() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let status = wetbed()
        .args([
            "run", "--quiet", "--depth", "0.038", "--res", "2", "--eos", "morris",
        ])
        .args([
            "--c0",
            "12.1",
            "--q-convention",
            "ls-dyna",
            "--tank-fill",
            "0.168",
        ])
        .args(["--t-end", "0.001", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["case"]["q_convention"], "ls-dyna");
    assert_eq!(run["case"]["tank_fill"], 0.168);
    assert_eq!(run["particles"]["fluid"], 348);
    for (flag, value, named) in [
        ("--q-convention", "printed", "ls-dyna"),
        ("--tank-fill", "0.03", "tank_fill"),
    ] {
        let output = wetbed()
            .args(["run", "--quiet", "--depth", "0.038", flag, value, "--out"])
            .arg(dir.path().join("bad"))
            .run();
        assert_eq!(output.status.code(), Some(2), "{flag} {value}");
        let stderr = stderr(&output);
        assert!(stderr.contains(named), "{flag} {value}: {stderr}");
    }
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let output = wetbed()
        .args(["run", "--quiet", "--cfl", "3", "--out"])
        .arg(dir.path())
        .run();
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("cfl"));
    // An unknown model names the ones there are.
    let output = wetbed()
        .args(["run", "--quiet", "--kernel", "quintic", "--out"])
        .arg(dir.path())
        .run();
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("wendland-c2"));
}
