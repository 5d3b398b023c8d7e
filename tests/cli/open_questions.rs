//! A tiny open-questions study end to end (`wetbed study` then `wetbed
//! report`): penalty and DBC walls at res 3 and 4, reduced c0, 0.18 s,
//! judged against Stoker at the first two SPHERIC times (about 10 s). The
//! study table carries post's error band and the probe's noise; the report
//! has its convergence, pressure and open-questions sections with numbers.

use crate::support::{Run, json_file, wetbed};

const MATRIX: &str = r#"
description = "tiny open questions"
reference = "stoker:0.156,0.219"
shift = 0.043

[fixed]
depth = 0.038
c0 = 12.1
t_end = 0.18
dump_every = 0.0
eos = "morris"

[[axis]]
name = "walls"
values = ["penalty", "dbc"]

[[axis]]
name = "res"
prefix = "res"
values = [3, 4]
"#;

#[test]
fn a_tiny_study_reports_bands_convergence_noise_and_answers() {
    let tmp = tempfile::tempdir().unwrap();
    let matrix = tmp.path().join("tiny.toml");
    std::fs::write(&matrix, MATRIX).unwrap();
    let study = tmp.path().join("study");
    wetbed()
        .args([
            "study",
            "--jobs",
            "2",
            "--matrix",
            matrix.to_str().unwrap(),
            "--out",
        ])
        .args([&study])
        .run_ok();
    wetbed().args(["report"]).args([&study]).run_ok();

    // The table's band is post's band, case by case; every case has a noise.
    let rows = wetbed_reports::read_study_table(&study).unwrap();
    assert_eq!(rows.len(), 4);
    for row in &rows {
        let metrics = json_file(
            &study
                .join("cases")
                .join(&row.case_id)
                .join("post/metrics.json"),
        );
        assert_eq!(
            row.mean_error_low,
            metrics["mean_error_low"].as_f64(),
            "{}",
            row.case_id
        );
        assert_eq!(
            row.mean_error_high,
            metrics["mean_error_high"].as_f64(),
            "{}",
            row.case_id
        );
        assert!(row.mean_error_low.unwrap() <= row.mean_error.unwrap());
        let noise = row.pressure_noise_pa.unwrap_or(f64::NAN);
        assert!(noise.is_finite() && noise > 0.0, "{}: {noise}", row.case_id);
    }

    let html = std::fs::read_to_string(study.join("report/index.html")).unwrap();
    for anchor in ["id=\"convergence\"", "id=\"pressure\"", "id=\"questions\""] {
        assert!(html.contains(anchor), "{anchor}");
    }
    let listing = json_file(&study.join("report/figures.json"));
    // Two configurations (penalty, dbc), each at res 3 and 4: d0 = 38/3 and
    // 38/4 mm, coarsest first; two resolutions give no order.
    let series = listing["convergence"]["series"].as_array().unwrap();
    assert_eq!(series.len(), 2);
    for s in series {
        let d0: Vec<f64> = serde_json::from_value(s["d0"].clone()).unwrap();
        assert!((d0[0] - 0.038 / 3.0).abs() < 1e-12 && (d0[1] - 0.0095).abs() < 1e-12);
        assert_eq!(s["error_order"]["kind"], "too-few-resolutions");
    }
    // The wall question is answered from the two matched pairs; the other
    // questions lack the cases and say so.
    let answers = &listing["open_questions"];
    let fronts = answers["fronts"][0].as_str().unwrap();
    assert!(
        fronts.starts_with("Over 2 pairs of cases that differ only in the wall model"),
        "{fronts}"
    );
    assert!(
        answers["modern"][0]
            .as_str()
            .unwrap()
            .contains("not enough cases")
    );
    assert!(
        answers["noise"][0]
            .as_str()
            .unwrap()
            .contains("not enough cases")
    );
    let stems: Vec<&str> = listing["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["stem"].as_str().unwrap())
        .collect();
    for stem in [
        "convergence",
        "pressure_probe",
        "pressure_noise",
        "fig9_walls",
    ] {
        assert!(stems.contains(&stem), "{stem} missing from {stems:?}");
        assert!(study.join(format!("report/figures/{stem}.png")).is_file());
    }
}
