//! Other codes' output on a real DualSPHysics 5.0 run, the
//! fixture `../shared/fixtures/dualsphysics-5.0-d38-dp0.0063/` (PartVTK CSV
//! frames at 0.100022, 0.200026 and 0.300044 s: the solver writes at the
//! first step past each output time):
//! round-off times taken without a `--times` file, surfaces without a
//! reference over the whole tank (eta files, elevation.csv, gauges, the
//! animation), and every new flag under bad input.

use std::path::Path;

use crate::support::{
    assert_exit_2, assert_success, dualsphysics_csv_fixture as fixture_csv, metrics, text,
    wetbed_on,
};

#[test]
fn frames_a_step_late_are_taken_for_the_asked_times() {
    let out = tempfile::tempdir().unwrap();
    let reference = ["--reference", "stoker:0.143,0.243,0.343", "--out"];
    let run = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[
            &reference[..],
            &[out.path().to_str().unwrap(), "--animation"],
        ]
        .concat(),
    );
    assert_success(&run);
    // The animation: every frame, the profiles drawn on the frames at their t_sim.
    assert_eq!(gif_frames(&out.path().join("surface.gif")), 3);
    let per_time = metrics(out.path())["per_time"].as_array().unwrap().clone();
    let dumps: Vec<f64> = per_time
        .iter()
        .map(|t| t["t_dump"].as_f64().unwrap())
        .collect();
    assert_eq!(dumps, [0.100022, 0.200026, 0.300044]);
    for (t, asked) in per_time.iter().zip([0.1, 0.2, 0.3]) {
        assert_eq!(t["interpolated"], false);
        assert!((t["t_sim"].as_f64().unwrap() - asked).abs() < 1e-12);
    }
    assert!(
        text(&run.stdout).contains("t_sim 0.1000 s (dump at 0.100022 s)"),
        "{}",
        text(&run.stdout)
    );

    let strict = tempfile::tempdir().unwrap();
    let run = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[
            &reference[..],
            &[strict.path().to_str().unwrap(), "--time-tolerance", "1e-5"],
        ]
        .concat(),
    );
    assert_exit_2(
        &run,
        "no dump within the time tolerance 1e-5 s of t = 0.100000 s",
        true,
    );
    let stderr = text(&run.stderr);
    for part in [
        "the nearest is PartAll_0002.csv at t = 0.100022 s, 2.2e-5 s away",
        "the run's 3 dumps span 0.100022 .. 0.300044 s",
        "use it with --time-tolerance 2.",
        "or lower the shift",
    ] {
        assert!(stderr.contains(part), "does not say {part:?}:\n{stderr}");
    }
    assert!(!strict.path().join("metrics.json").exists());
}

/// `--reference none` on the fixture: every frame's eta, surface and grid
/// over the whole 2 m tank, elevation.csv with every frame's 2,001 columns,
/// gauges.csv, gauges.png and the animation. Checked against the physics
/// of the frames: the undisturbed channel at x = 1.5 m reads its 38 mm
/// depth plus the half spacing where the particles' water ends (the 1 mm
/// grid node at or below 38 + 3.15 mm, so 40 or 41 mm), and the bore has
/// passed the gauge at 0.5 m by 0.2 s (over 80 mm).
#[test]
fn surfaces_only_cover_the_whole_tank_with_elevation_and_gauges() {
    let out = tempfile::tempdir().unwrap();
    let clock = std::time::Instant::now();
    let run = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[
            "--reference",
            "none",
            "--gauges",
            "0.5,1.0,1.5",
            "--out",
            out.path().to_str().unwrap(),
        ],
    );
    assert_success(&run);
    eprintln!(
        "post --reference none of 3 frames: {:.2} s",
        clock.elapsed().as_secs_f64()
    );
    let m = metrics(out.path());
    assert_eq!(m["reference"], "none");
    assert_eq!(m["window"][0], 0.0);
    assert_eq!(m["window"][1], 2.0);
    let times = m["times"].as_array().unwrap();
    let t_dumps: Vec<f64> = times
        .iter()
        .map(|t| t["t_dump"].as_f64().unwrap())
        .collect();
    assert_eq!(t_dumps, [0.100022, 0.200026, 0.300044]);
    assert_eq!(times[2]["dump"], "PartAll_0006.csv");
    for (k, t) in times.iter().enumerate() {
        for (key, name) in [("eta", "eta"), ("surface", "surface")] {
            assert_eq!(t[key], format!("{name}_{k:02}.csv"));
        }
        assert_eq!(t["grid"], format!("grid_{k:02}.parquet"));
        for key in ["eta", "surface", "grid"] {
            assert!(
                out.path().join(t[key].as_str().unwrap()).is_file(),
                "{key} {k}"
            );
        }
        let eta = std::fs::read_to_string(out.path().join(format!("eta_{k:02}.csv"))).unwrap();
        let xs: Vec<f64> = eta
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(xs.len(), 2001);
        assert!(xs[0] == 0.0 && (xs[2000] - 2.0).abs() < 1e-9);
    }
    let elevation = std::fs::read_to_string(out.path().join("elevation.csv")).unwrap();
    let mut rows = elevation.lines();
    assert_eq!(rows.next(), Some("t,x,eta"));
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3 * 2001);
    let at = |t: &str, x: &str| {
        rows.iter()
            .find(|r| r[0] == t && r[1] == x)
            .map(|r| r[2].parse::<f64>().unwrap())
            .unwrap()
    };
    for t in ["0.100022", "0.200026", "0.300044"] {
        assert!(
            (0.040..=0.041).contains(&at(t, "1.5")),
            "eta at 1.5 m, t = {t}"
        );
    }
    let gauges = std::fs::read_to_string(out.path().join("gauges.csv")).unwrap();
    let lines: Vec<&str> = gauges.lines().collect();
    assert_eq!(lines[0], "t,eta_x0.5,eta_x1,eta_x1.5");
    assert_eq!(lines.len(), 4);
    let row: Vec<f64> = lines[2].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(row[0], 0.200026);
    assert!(row[1] > 0.08, "the bore at the 0.5 m gauge: {row:?}");
    assert_eq!(row[3], at("0.200026", "1.5"));
    assert_eq!(m["gauges"]["x"], serde_json::json!([0.5, 1.0, 1.5]));
    let png = std::fs::read(out.path().join("gauges.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    assert_eq!(gif_frames(&out.path().join("surface.gif")), 3);
}

/// The frames of a whole GIF: one graphic control extension (the frame's
/// delay, `21 f9 04`) per frame.
fn gif_frames(path: &Path) -> usize {
    let gif = std::fs::read(path).unwrap();
    assert!(
        gif.starts_with(b"GIF89a") && gif.ends_with(b";"),
        "a whole GIF"
    );
    gif.windows(3).filter(|w| w == b"\x21\xf9\x04").count()
}

/// With a `--times` list, only the dumps it names are taken, at its times.
#[test]
fn surfaces_only_take_the_times_list() {
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("times.txt");
    std::fs::write(&list, "PartAll_0004.csv 0.2\nPartAll_0006.csv 0.3\n").unwrap();
    let out = dir.path().join("post");
    let run = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[
            "--reference",
            "none",
            "--times",
            list.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_success(&run);
    let m = metrics(&out);
    let times: Vec<(f64, &str)> = m["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| (t["t_dump"].as_f64().unwrap(), t["dump"].as_str().unwrap()))
        .collect();
    assert_eq!(
        times,
        [(0.2, "PartAll_0004.csv"), (0.3, "PartAll_0006.csv")]
    );
    assert!(!out.join("eta_02.csv").exists());
    let elevation = std::fs::read_to_string(out.join("elevation.csv")).unwrap();
    assert_eq!(elevation.lines().count(), 1 + 2 * 2001);
}

/// Every new flag with an empty, a non-numeric, a NaN and a wrong value:
/// exit 2 with a message that names the flag.
#[test]
fn bad_flag_values_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = ["--out", dir.path().to_str().unwrap()];
    for value in ["", "abc", "NaN", "-1"] {
        let run = wetbed_on(
            &["post"],
            &fixture_csv(),
            &[&out[..], &["--time-tolerance", value]].concat(),
        );
        assert_exit_2(&run, "--time-tolerance", false);
    }
    for value in ["", "0.5,,1", "NaN", "x"] {
        let run = wetbed_on(
            &["post"],
            &fixture_csv(),
            &[&out[..], &["--reference", "none", "--gauges", value]].concat(),
        );
        assert_exit_2(&run, "--gauges", false);
    }
    let outside = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[&out[..], &["--reference", "none", "--gauges", "0.5,2.5"]].concat(),
    );
    assert_exit_2(
        &outside,
        "--gauges: x = 2.5 m is outside the grid window 0 .. 2 m",
        true,
    );
    let with_reference = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[&out[..], &["--gauges", "0.5"]].concat(),
    );
    assert_exit_2(&with_reference, "--gauges takes --reference none", true);
    let auto = wetbed_on(
        &["post"],
        &fixture_csv(),
        &[&out[..], &["--reference", "none", "--shift", "auto"]].concat(),
    );
    assert_exit_2(
        &auto,
        "--shift auto scans the shift against a reference: --reference none takes no shift",
        true,
    );
    let scan = wetbed_on(
        &["snapshot"],
        &fixture_csv(),
        &[
            "--reference",
            "stoker:0.143",
            "--shift",
            "auto",
            "--write",
            "s",
        ],
    );
    assert_exit_2(
        &scan,
        "surfaces are taken at a fixed --shift, not a scan",
        true,
    );
    assert!(!dir.path().join("metrics.json").exists());

    let file = dir.path().join("s.snapshot");
    let snapshot = |more: &[&str]| {
        wetbed_on(
            &["snapshot"],
            &fixture_csv(),
            &[&["--reference", "none"][..], more].concat(),
        )
    };
    for value in ["", "abc", "NaN", "-0.1"] {
        let run = snapshot(&["--check", file.to_str().unwrap(), "--tolerance", value]);
        assert_exit_2(&run, "--tolerance", false);
        let run = snapshot(&["--write", file.to_str().unwrap(), "--step", value]);
        assert_exit_2(&run, "--step", false);
    }
    let tiny = snapshot(&["--write", file.to_str().unwrap(), "--step", "0.0001"]);
    assert_exit_2(&tiny, "--step must be a length of at least 0.001 m", true);
    assert_exit_2(&snapshot(&[]), "--write", false);
    let both = snapshot(&["--write", "a", "--check", "b"]);
    assert_exit_2(&both, "cannot be used with", false);
    let alone = snapshot(&["--write", file.to_str().unwrap(), "--tolerance", "0.1"]);
    assert_exit_2(&alone, "--tolerance is the tolerance of --check FILE", true);
    let no_run = wetbed_on(
        &["snapshot"],
        Path::new("/nonexistent/run"),
        &["--write", file.to_str().unwrap()],
    );
    assert_exit_2(&no_run, "/nonexistent/run", true);
    assert!(!file.exists());
}
