//! `wetbed calibrate`: the metric's floor, by its own route and by the
//! route of any foreign dump (`wetbed post --format csv`), and its bad input.

use crate::support::{Run, assert_bad_input, json_stdout, repo_file, stderr, wetbed, write};

/// The floor of spheric-d38 at the coarse d0 = 9.5 mm (res 4) stays under
/// the 4 % sampling limit of a staircase of d0 x d0 cells (the surface is
/// smoother than the staircase, and the staircase itself is reported
/// beside it), and the same particles written as CSV dumps and scored by
/// `wetbed post --format csv` give the same floor to 0.3 points.
#[test]
fn the_floor_is_below_the_staircase_and_the_same_by_the_foreign_route() {
    let dir = tempfile::tempdir().unwrap();
    let dumps = dir.path().join("floor");
    let floors = json_stdout(
        &wetbed()
            .args([
                "calibrate",
                "--d0",
                "0.0095",
                "--jitter",
                "0",
                "--json",
                "--write-dumps",
                dumps.to_str().unwrap(),
            ])
            .run(),
    );
    let floor = &floors[0];
    let mean = floor["mean_error"].as_f64().unwrap();
    let staircase = floor["staircase"]["mean_error"].as_f64().unwrap();
    assert_eq!(floor["per_time"].as_array().unwrap().len(), 8);
    assert!(mean < 0.04, "floor {mean}");
    assert!(mean < staircase, "floor {mean} vs staircase {staircase}");

    let lattice = dumps.join("d0-0.0095-jitter-0");
    let times = lattice.join("times.txt");
    let post = dir.path().join("post");
    let out = wetbed()
        .args([
            "post",
            lattice.to_str().unwrap(),
            "--format",
            "csv",
            "--times",
            times.to_str().unwrap(),
            "--tank",
            "0,2",
            "--dp",
            "0.0095",
            "--shift",
            "0.043",
            "--out",
            post.to_str().unwrap(),
        ])
        .run();
    assert!(out.status.success(), "{}", stderr(&out));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(post.join("metrics.json")).unwrap()).unwrap();
    let foreign = metrics["mean_error"].as_f64().unwrap();
    assert!((foreign - mean).abs() < 0.003, "{foreign} vs {mean}");
    // The post's own floor is that of its lattice too.
    let own = metrics["floor"]["mean_error"].as_f64().unwrap();
    assert!((own - mean).abs() < 0.003, "{own} vs {mean}");
}

/// A jittered lattice scores a little more than the plain one, and the
/// seed makes it repeatable.
#[test]
fn a_jittered_floor_is_repeatable() {
    let run = || {
        json_stdout(
            &wetbed()
                .args([
                    "calibrate",
                    "--d0",
                    "0.0095",
                    "--jitter",
                    "0.2",
                    "--seed",
                    "7",
                    "--json",
                ])
                .run(),
        )
    };
    let (a, b) = (run(), run());
    assert_eq!(a, b);
    assert!(a[0]["staircase"].is_null());
    assert!(a[0]["mean_error"].as_f64().unwrap() < 0.06);
}

/// Bad values are one-line errors with exit code 2.
#[test]
fn bad_spacings_and_jitters_are_refused() {
    for args in [
        ["calibrate", "--d0", "0", "--jitter", "0"],
        ["calibrate", "--d0", "-0.01", "--jitter", "0"],
        ["calibrate", "--d0", "0.0095", "--jitter", "0.7"],
        ["calibrate", "--d0", "NaN", "--jitter", "0"],
    ] {
        let out = wetbed().args(args).run();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
    let out = wetbed()
        .args([
            "calibrate",
            "--d0",
            "0.0095",
            "--reference",
            "/no/such/file.dat",
        ])
        .run();
    assert_eq!(out.status.code(), Some(2));
}

/// A reader that closes the pipe at once (`wetbed ... | true`) ends the
/// command quietly by SIGPIPE, as the shell's own tools end, not with a
/// panic about a broken pipe.
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let mut child = wetbed()
        .args(["calibrate", "--d0", "0.0095", "--jitter", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        out.status.signal(),
        Some(libc_sigpipe()),
        "{:?}",
        out.status
    );
}

/// SIGPIPE's number (13 on Linux and the BSDs).
#[cfg(unix)]
fn libc_sigpipe() -> i32 {
    13
}

/// `calibrate --d0 0.0095 --jitter 0` with `more` arguments.
fn calibrate(more: &[&std::ffi::OsStr]) -> std::process::Output {
    wetbed()
        .args(["calibrate", "--d0", "0.0095", "--jitter", "0"])
        .args(more)
        .run()
}

/// A SPHERIC profile given with `--reference` that is empty, cut in a
/// line, holds NaN or a third column, a folder without profiles, and
/// `--write-dumps` onto a file: exit 2, one line naming the file.
#[test]
fn bad_reference_files_and_dump_folders_exit_2_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let good =
        std::fs::read_to_string(repo_file("reference/data/spheric-test5/d38_3.dat")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let cut = format!("{}\n{}\n{}", lines[0], lines[1], &lines[2][..6]);
    let nan = good.replacen(lines[4].split_whitespace().next().unwrap(), "NaN", 1);
    let third: String = good.lines().map(|l| format!("{l} 7\n")).collect();
    let cases = [
        ("empty", String::new(), ":1:1: no points"),
        ("cut", cut, ":3:"),
        ("nan", nan, "x: expected a number in cm, found 'NaN'"),
        ("third", third, "expected two columns (x y in cm), found 3"),
    ];
    for (name, text, says) in cases {
        // The reader knows a SPHERIC profile by its name.
        let folder = dir.path().join(name);
        std::fs::create_dir(&folder).unwrap();
        let file = write(&folder, "d38_3.dat", &text);
        let out = calibrate(&["--reference".as_ref(), file.as_os_str()]);
        assert_bad_input(&out, &file, Some(says));
    }
    let empty = dir.path().join("no-profiles");
    std::fs::create_dir(&empty).unwrap();
    let out = calibrate(&["--reference".as_ref(), empty.as_os_str()]);
    assert_bad_input(&out, &empty, Some("no SPHERIC profile files"));
    let file = write(dir.path(), "a-file", "");
    let out = calibrate(&["--write-dumps".as_ref(), file.as_os_str()]);
    assert_bad_input(&out, &file, None);
}
