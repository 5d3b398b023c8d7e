//! `wetbed reference`: the command line as scripts see it (output formats,
//! exit codes), run from a directory without any data files.

use std::path::PathBuf;
use std::process::Output;

use crate::support::{Run, json_stdout, repo_file, stderr, stdout, wetbed};

/// Runs `wetbed reference ARGS` in an empty temporary directory.
fn reference(args: &[&str]) -> Output {
    let cwd = tempfile::tempdir().unwrap();
    wetbed()
        .arg("reference")
        .args(args)
        .current_dir(cwd.path())
        .run()
}

/// The shipped archive files, d38_1.dat .. d38_8.dat.
fn shipped_files() -> Vec<PathBuf> {
    let folder = repo_file("reference/data/spheric-test5");
    (1..=8)
        .map(|k| folder.join(format!("d38_{k}.dat")))
        .collect()
}

#[test]
fn stoker_json_is_one_object_with_the_contract_keys() {
    let out = reference(&[
        "stoker", "--hl", "0.15", "--hr", "0.018", "--t", "0.3", "--json",
    ]);
    let value = json_stdout(&out);
    let object = value.as_object().unwrap();
    let keys: Vec<&str> = object.keys().map(String::as_str).collect();
    let mut expected = ["c_m", "h_m", "u_m", "bore_speed", "x_a", "x_b", "x_c"];
    expected.sort();
    let mut sorted = keys.clone();
    sorted.sort();
    assert_eq!(sorted, expected);
    let get = |key: &str| object[key].as_f64().unwrap();
    // c_m from a 40-digit mpmath solve of the equation of docs/reference.md §6.3; the other
    // values follow from it: h_m = c_m^2/g, u_m = 2 (c_l - c_m), x_a = -c_l t.
    assert!((get("c_m") - 0.788_563_703_145_549_8).abs() < 1e-12);
    assert!((get("h_m") - get("c_m").powi(2) / 9.81).abs() < 1e-15);
    let c_l = (9.81f64 * 0.15).sqrt();
    assert!((get("u_m") - 2.0 * (c_l - get("c_m"))).abs() < 1e-15);
    assert!((get("x_a") + c_l * 0.3).abs() < 1e-15);
    assert!((get("x_c") - get("bore_speed") * 0.3).abs() < 1e-15);
}

#[test]
fn stoker_text_names_every_quantity_and_bad_depths_exit_2() {
    let out = reference(&["stoker", "--hr", "0.038", "--t", "0.3"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for name in ["c_m", "h_m", "u_m", "bore_speed", "x_a", "x_b", "x_c"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} missing in\n{text}"
        );
    }
    assert!(text.contains("bore_speed =   1.140603 m/s"), "{text}");
    let out = reference(&["stoker", "--hl", "0.1", "--hr", "0.2", "--t", "0.3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("needs h_l > h_r > 0"));
    let out = reference(&["stoker", "--hr", "0.02", "--t", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--t -1: expected a time >= 0 in s"));
}

#[test]
fn verify_says_genuine_for_every_shipped_file() {
    let files = shipped_files();
    let args: Vec<&str> = files.iter().map(|p| p.to_str().unwrap()).collect();
    let out = reference(&[&["verify"], &args[..]].concat());
    assert!(out.status.success(), "{}", stderr(&out));
    let expected: Vec<String> = files
        .iter()
        .enumerate()
        .map(|(k, p)| format!("{}: genuine (d38_{})", p.display(), k + 1))
        .collect();
    assert_eq!(stdout(&out).lines().collect::<Vec<_>>(), expected);
}

#[test]
fn verify_says_modified_after_one_digit_and_unknown_for_other_files() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("d38_3.dat");
    let bytes = std::fs::read(&shipped_files()[2]).unwrap();
    // The first line is "  37.9431    9.608\r\n": change its last digit.
    let mut changed = bytes.clone();
    let digit = changed.iter().position(|&b| b == b'\r').unwrap() - 1;
    changed[digit] = b'9';
    assert_ne!(changed, bytes);
    std::fs::write(&copy, &changed).unwrap();
    let other = dir.path().join("notes.txt");
    std::fs::write(&other, "x y\n").unwrap();
    let out = reference(&["verify", copy.to_str().unwrap(), other.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let expected = format!(
        "{}: modified (d38_3)\n{}: unknown\n",
        copy.display(),
        other.display()
    );
    assert_eq!(stdout(&out), expected);
    // A folder stands for its files, in name order; --json gives the same.
    let value = json_stdout(&reference(&[
        "verify",
        "--json",
        dir.path().to_str().unwrap(),
    ]));
    let verdicts: Vec<(&str, &str)> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| {
            (
                v["verdict"].as_str().unwrap(),
                v["label"].as_str().unwrap_or("-"),
            )
        })
        .collect();
    assert_eq!(verdicts, [("modified", "d38_3"), ("unknown", "-")]);
}

#[test]
fn verify_reports_unreadable_files_and_exits_2_after_the_others() {
    let missing = "/nonexistent/d38_1.dat";
    let good = shipped_files()[0].clone();
    let out = reference(&["verify", missing, good.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stdout(&out),
        format!("{}: genuine (d38_1)\n", good.display())
    );
    let err = stderr(&out);
    assert!(
        err.contains("/nonexistent/d38_1.dat: No such file"),
        "{err}"
    );
    assert!(err.contains("1 of 2 files could not be read"), "{err}");
}

#[test]
fn show_d38_works_from_any_directory_with_the_archive_point_counts() {
    let value = json_stdout(&reference(&["show", "spheric-d38", "--json"]));
    assert_eq!(value["depth"], 0.038);
    assert_eq!(value["tank_depth"], 0.15);
    let profiles = value["profiles"].as_array().unwrap();
    let counts: Vec<u64> = profiles
        .iter()
        .map(|p| p["points"].as_u64().unwrap())
        .collect();
    assert_eq!(counts, [43, 69, 71, 52, 56, 73, 65, 66]);
    let times: Vec<f64> = profiles
        .iter()
        .map(|p| p["time"].as_f64().unwrap())
        .collect();
    assert_eq!(
        times,
        [0.156, 0.219, 0.281, 0.343, 0.406, 0.468, 0.531, 0.593]
    );
    assert_eq!(profiles[0]["x"].as_array().unwrap().len(), 43);
    assert_eq!(profiles[0]["label"], "d38_1");
    assert_eq!(value["front_fit"]["n"], 8);
}

#[test]
fn show_text_has_a_line_per_profile_and_the_front_speed() {
    let out = reference(&["show", "spheric-d38"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(text.lines().filter(|l| l.starts_with("d38_")).count(), 8);
    assert!(
        text.lines()
            .any(|l| l.starts_with("front speed ") && l.contains("m/s")),
        "{text}"
    );
}

#[test]
fn show_stoker_takes_times_and_a_depth() {
    let value = json_stdout(&reference(&[
        "show",
        "stoker:0.2,0.3",
        "--depth",
        "0.018",
        "--json",
    ]));
    assert_eq!(value["depth"], 0.018);
    let labels: Vec<&str> = value["profiles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["stoker@0.2", "stoker@0.3"]);
}

#[test]
fn unknown_names_and_wrong_depths_exit_2_with_what_was_expected() {
    let out = reference(&["show", "spheric-d18"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("unknown reference 'spheric-d18': expected one of spheric-d38"));
    let out = reference(&["show", "spheric-d38", "--depth", "0.018"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("is for channel depth d = 0.038 m, not d = 0.018 m"));
}

#[test]
fn list_names_the_built_in_references() {
    let value = json_stdout(&reference(&["list", "--json"]));
    let names: Vec<&str> = value
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["spheric-d38", "stoker"]);
    let text = stdout(&reference(&["list"]));
    assert!(text.starts_with("spheric-d38"), "{text}");
}
