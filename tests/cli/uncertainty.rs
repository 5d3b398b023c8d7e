//! The d = 38 mm reference run through `wetbed run` and `wetbed post`: its
//! mean error stays what it was before the error band was added, and the
//! band (errors against the profile moved by -0.7 cm and +0.7 cm) brackets it.

use crate::support::{D38_RES4, Run, SPHERIC_TIMES_SHIFTED, metrics, stderr, wetbed};

#[test]
fn the_d38_mean_error_is_unchanged_and_its_band_brackets_it() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("d38");
    wetbed()
        .arg("run")
        .args(D38_RES4)
        .args(["--q1", "0.1", "--q2", "0", "--t-end", "0.55"])
        .args(["--at", SPHERIC_TIMES_SHIFTED, "--out"])
        .arg(&run)
        .run_ok();
    let post = run.join("post");
    wetbed()
        .args([
            "post",
            "--reference",
            "spheric-d38",
            "--shift",
            "0.043",
            "--out",
        ])
        .args([&post, &run])
        .run_ok();
    let text = std::fs::read_to_string(post.join("metrics.json")).expect("post wrote metrics.json");
    let m: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The value of the calibrated metric on the tank filled to H (bit for
    // bit: the solver is deterministic and the band reuses the same fluid
    // mask). Before the calibration it was 0.12131623245273741: the surface
    // stood d0/2 proud while the tank lacked 5 % of its head.
    // Compared as text: serde_json's default float parser may be one ulp off.
    assert!(
        text.contains("\"mean_error\": 0.12139849748259841,"),
        "{text}"
    );
    assert_eq!(m["profile_offset"].as_f64(), Some(0.007));
    let f = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} missing"));
    let (mean, down, up) = (f("mean_error"), f("mean_error_down"), f("mean_error_up"));
    assert_eq!(f("mean_error_low"), mean.min(down).min(up));
    assert_eq!(f("mean_error_high"), mean.max(down).max(up));
    assert!(f("mean_error_low") < f("mean_error_high"));
    // Each per-time offset error is there, and their mean is the band's input.
    let per_time = m["per_time"].as_array().unwrap();
    assert_eq!(per_time.len(), 8);
    let mean_down: f64 = per_time
        .iter()
        .map(|t| t["error_down"].as_f64().unwrap())
        .sum::<f64>()
        / 8.0;
    assert!((mean_down - down).abs() < 1e-15);

    // --profile-offset: the mean error does not depend on it; a wider
    // offset widens the band, 0 closes it; a negative one is bad input.
    let post_with = |offset: &str| {
        let out = tmp.path().join(format!("post-{offset}"));
        wetbed()
            .args(["post", "--profile-offset", offset, "--out"])
            .args([&out, &run])
            .run_ok();
        metrics(&out)
    };
    let wide = post_with("0.014");
    assert_eq!(wide["profile_offset"].as_f64(), Some(0.014));
    assert_eq!(wide["mean_error"].as_f64(), Some(mean));
    assert!(wide["mean_error_high"].as_f64().unwrap() > f("mean_error_high"));
    let none = post_with("0");
    assert_eq!(none["mean_error_low"].as_f64(), Some(mean));
    assert_eq!(none["mean_error_high"].as_f64(), Some(mean));
    let bad = wetbed()
        .args(["post", "--profile-offset=-0.01", "--out"])
        .args([&tmp.path().join("bad"), &run])
        .run();
    assert_eq!(bad.status.code(), Some(2));
    let stderr = stderr(&bad);
    assert!(stderr.contains("profile offset"), "{stderr}");

    // --front-threshold: recorded; a higher level finds each front at or
    // behind the 1 cm one, and leaves the error alone; 0 is bad input.
    assert_eq!(m["front_threshold"].as_f64(), Some(0.01));
    let high = tmp.path().join("post-front");
    wetbed()
        .args(["post", "--front-threshold", "0.02", "--out"])
        .args([&high, &run])
        .run_ok();
    let high = metrics(&high);
    assert_eq!(high["front_threshold"].as_f64(), Some(0.02));
    assert_eq!(high["mean_error"].as_f64(), Some(mean));
    let fronts = |m: &serde_json::Value, key: &str| -> Vec<Option<f64>> {
        let times = m["per_time"].as_array().unwrap();
        times.iter().map(|t| t[key].as_f64()).collect()
    };
    for key in ["front_sim", "front_exp"] {
        let pairs = fronts(&high, key).into_iter().zip(fronts(&m, key));
        let mut moved = 0;
        for (at_2cm, at_1cm) in pairs {
            if let (Some(a), Some(b)) = (at_2cm, at_1cm) {
                assert!(a <= b, "{key}: {a} at 2 cm is ahead of {b} at 1 cm");
                moved += usize::from(a < b);
            }
        }
        assert!(moved > 0, "{key}: no front moved back at 2 cm");
    }
    let bad = wetbed()
        .args(["post", "--front-threshold", "0", "--out"])
        .args([&tmp.path().join("bad-front"), &run])
        .run();
    assert_eq!(bad.status.code(), Some(2));
    let stderr = crate::support::stderr(&bad);
    assert!(stderr.contains("front threshold"), "{stderr}");
}
