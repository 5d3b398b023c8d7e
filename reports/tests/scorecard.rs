//! The paper scorecard and the boundary pressures of the report, on small
//! studies whose verdicts are known by construction: each
//! case has a chosen mean error, a chosen front lead at every time, and,
//! when asked, chosen particle pressures; only the files the scorecard
//! reads (table, metrics, run.json) are written.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use serde_json::{Value, json};
use wetbed_reports::{StudyRow, write_study_table};

/// One case: its parameters and the numbers the scorecard reads.
pub struct ScoredCase {
    /// The parameters (a JSON object); the case id is made from them.
    pub params: Value,
    /// Mean error (fraction); `None`: the case failed.
    pub error: Option<f64>,
    /// Simulated minus experimental front at every time, m.
    pub lead: f64,
    /// The largest pressure near the walls at every time, Pa (none: the
    /// metrics predate the particle pressures).
    pub wall_pa: Option<f64>,
}

impl ScoredCase {
    /// `key-value_key-value` of the parameters.
    pub fn id(&self) -> String {
        let params = self.params.as_object().unwrap();
        let parts: Vec<String> = params
            .iter()
            .map(|(k, v)| format!("{k}-{}", v.to_string().trim_matches('"')))
            .collect();
        parts.join("_")
    }
}

/// The experiment's front at `t`, m (any increasing track will do).
fn experiment_front(t: f64) -> f64 {
    0.6 + t
}

/// The particle pressures of one time: near the walls from -p/2 to p with
/// rms p/4; on the surface from -100 to 1000 Pa, rms 50 Pa.
fn pressures(wall_pa: f64) -> Value {
    json!({
        "wall": {"particles": 10, "min_pa": -0.5 * wall_pa, "max_pa": wall_pa,
                 "rms_about_hydrostatic_pa": 0.25 * wall_pa},
        "surface": {"particles": 5, "min_pa": -100.0, "max_pa": 1000.0,
                    "rms_about_hydrostatic_pa": 50.0}
    })
}

/// Writes the study of `cases` into `dir` (d = 38 mm, spheric-d38).
pub fn write_scored_study(dir: &Path, cases: &[ScoredCase]) {
    let times = wetbed_reference::spheric_d38().times();
    let rows: Vec<StudyRow> = cases.iter().map(|c| write_case(dir, c, &times)).collect();
    write_study_table(dir, &rows).unwrap();
}

fn write_case(dir: &Path, case: &ScoredCase, times: &[f64]) -> StudyRow {
    let case_dir = dir.join("cases").join(case.id());
    fs::create_dir_all(case_dir.join("post")).unwrap();
    let mut params: BTreeMap<String, Value> = serde_json::from_value(case.params.clone()).unwrap();
    params.insert("depth".to_owned(), json!(0.038));
    let run = json!({"format_version": 1, "case": params, "status": "finished"});
    fs::write(case_dir.join("run.json"), run.to_string()).unwrap();
    let fronts: Vec<f64> = times
        .iter()
        .map(|&t| experiment_front(t) + case.lead)
        .collect();
    let row = StudyRow {
        case_id: case.id(),
        status: if case.error.is_some() { "ok" } else { "failed" }.into(),
        failure: case.error.is_none().then(|| "density out of bounds".into()),
        params,
        particles: 1000,
        steps: 100,
        wall_time_s: 1.0,
        mean_error: case.error,
        mean_error_low: None,
        mean_error_high: None,
        mean_error_floor: None,
        pressure_noise_pa: None,
        errors: vec![],
        fronts: vec![],
        t_exp: vec![],
    };
    let Some(error) = case.error else {
        return row;
    };
    let per_time: Vec<Value> = times
        .iter()
        .zip(&fronts)
        .map(|(&t, &x)| {
            let mut time = json!({
                "t_exp": t, "t_sim": t - 0.043, "error": error, "exp_nodes": 100,
                "mismatch_nodes": 10, "interpolated": false,
                "front_sim": x, "front_exp": experiment_front(t)
            });
            if let Some(p) = case.wall_pa {
                time["pressure"] = pressures(p);
            }
            time
        })
        .collect();
    let metrics = json!({
        "mean_error": error, "per_time": per_time, "shift": 0.043, "grid_spacing": 0.002,
        "reference": "spheric-d38", "arc_radius": 0.01, "dummy_spacing": 0.003,
        "d0": 0.0095, "wetbed_version": "0.1.0", "window": [0.3, 1.6, 0.0, 0.3]
    });
    fs::write(case_dir.join("post/metrics.json"), metrics.to_string()).unwrap();
    StudyRow {
        errors: vec![error; times.len()],
        fronts,
        t_exp: times.to_vec(),
        ..row
    }
}

/// The case with `convention`, `eos`, (q1, q2), `res` and `c0`.
fn params(convention: &str, eos: &str, q: (f64, f64), res: i64, c0: f64) -> Value {
    json!({"q_convention": convention, "eos": eos, "q1": q.0, "q2": q.1, "res": res, "c0": c0})
}

const THIN: (f64, f64) = (0.1, 0.0);
const UNIT: (f64, f64) = (1.0, 1.0);

/// Two readings, each EOS {morris, tait} x (q1, q2) {(0.1, 0), (1, 1)} x
/// res {4, 6} at c0 = 1484, and one eq13 case at c0 = 24.26 that failed
/// (the twin of eq13 morris (0.1, 0) res 4). Mean errors:
/// - eq13: 0.30 for (0.1, 0), 0.36 for (1, 1); tait +0.01; res 6 -0.02.
///   Pair means 0.295 and 0.355: 6.0 points; EOS 1.0 point (below 2 and
///   below half of 6): barely matters, the pair dominates. Finer is better
///   (-2 points): not reproduced. (1, 1) scores higher: not reproduced.
///   Fronts 10 cm behind everywhere: not ahead. Wall pressures 2e4 Pa
///   (|p| largest 2e4: 1.7 decades below 1e6): not reproduced. The failed
///   reduced-c0 twin: 1 of 1 collapsed, reproduced.
/// - ls-dyna: 0.12 for (0.1, 0), 0.10 for (1, 1); tait +0.005; res 6
///   -0.01. Pair means 0.1175 and 0.0975: 2.0 points; EOS 0.5 (below 1.0):
///   barely, dominated. Finer better: not reproduced. (1, 1) lower, and at
///   res 4 its front 5 cm behind: reproduced. Fronts: (0.1, 0) 15 cm
///   ahead, (1, 1) -5 cm at res 4 and +9 cm at res 6: mean 2 cm ahead;
///   both pairs ahead: reproduced. Wall pressures 1.2e6
///   Pa: order 1e6, reproduced. One c0 only: not judged.
/// - h and wall_scale are not varied: not judged under both.
fn two_reading_cases() -> Vec<ScoredCase> {
    let mut cases = Vec::new();
    for (convention, base, tait, fine, wall_pa) in [
        ("eq13", [0.30, 0.36], 0.01, -0.02, 2e4),
        ("ls-dyna", [0.12, 0.10], 0.005, -0.01, 1.2e6),
    ] {
        for (eos, eos_offset) in [("morris", 0.0), ("tait", tait)] {
            for (q, q_base) in [THIN, UNIT].into_iter().zip(base) {
                for (res, res_offset) in [(4, 0.0), (6, fine)] {
                    let lead = match (convention, q == UNIT, res) {
                        ("eq13", _, _) => -0.10,
                        (_, false, _) => 0.15,
                        (_, true, 4) => -0.05,
                        (_, true, _) => 0.09,
                    };
                    cases.push(ScoredCase {
                        params: params(convention, eos, q, res, 1484.0),
                        error: Some(q_base + eos_offset + res_offset),
                        lead,
                        wall_pa: Some(wall_pa),
                    });
                }
            }
        }
    }
    cases.push(ScoredCase {
        params: params("eq13", "morris", THIN, 4, 24.26),
        error: None,
        lead: 0.0,
        wall_pa: None,
    });
    cases
}

/// The report's figures.json for `cases`, and its page.
fn report_of(cases: &[ScoredCase]) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    write_scored_study(dir.path(), cases);
    let summary = wetbed_reports::write_report(dir.path()).unwrap();
    let listing =
        serde_json::from_str(&fs::read_to_string(&summary.figures_json).unwrap()).unwrap();
    (listing, fs::read_to_string(&summary.index).unwrap())
}

/// Each row's verdict, then each reading's, in scorecard order.
fn verdicts(listing: &Value) -> Vec<(String, Vec<String>)> {
    let text = |v: &Value| v.as_str().unwrap().to_owned();
    listing["paper_scorecard"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            let readings = row["readings"].as_array().unwrap();
            (
                text(&row["verdict"]),
                readings.iter().map(|r| text(&r["verdict"])).collect(),
            )
        })
        .collect()
}

#[test]
fn each_reading_is_judged_on_its_own_and_the_rows_combine_them() {
    let (listing, html) = report_of(&two_reading_cases());
    if std::env::var_os("SCORECARD_PRINT").is_some() {
        println!(
            "{}",
            serde_json::to_string_pretty(&listing["paper_scorecard"]).unwrap()
        );
    }
    let (r, n, j) = ("reproduced", "not reproduced", "not judged");
    let expected = [
        (r, [n, r]), // fronts ahead
        (r, [r, r]), // viscosity dominates
        (r, [r, r]), // EOS barely matters
        (j, [j, j]), // h mode
        (j, [j, j]), // wall scaling
        (n, [n, n]), // finer is worse
        (r, [n, r]), // (1, 1) viscous
        (r, [n, r]), // pressure of order 1e6 Pa
        (r, [r, j]), // reduced c0 collapses
    ];
    let got = verdicts(&listing);
    let want: Vec<(String, Vec<String>)> = expected
        .iter()
        .map(|(row, per)| (row.to_string(), per.iter().map(|v| v.to_string()).collect()))
        .collect();
    assert_eq!(got, want);
    let rows = listing["paper_scorecard"].as_array().unwrap();
    let ours = |k: usize| rows[k]["ours"].as_str().unwrap();
    assert!(
        ours(1).contains("(q1, q2) 6.0 points, against eos 1.0 points"),
        "{}",
        ours(1)
    );
    assert!(
        ours(1).contains("(q1, q2) 2.0 points, against eos 0.5 points"),
        "{}",
        ours(1)
    );
    assert!(
        ours(0).contains(
            "(0.1, 0) 15.0 cm ahead of the experiment over 4 cases; \
             (1, 1) 2.0 cm ahead of the experiment over 4 cases"
        ),
        "{}",
        ours(0)
    );
    assert!(
        ours(3).contains("Not judged: h takes one value only"),
        "{}",
        ours(3)
    );
    assert!(
        ours(8).contains("1 of 1 cases at a reduced c0 failed"),
        "{}",
        ours(8)
    );
    assert!(ours(7).contains("largest |p| 1.20e6 Pa"), "{}", ours(7));
    for row in rows {
        for key in ["claim", "paper", "ours"] {
            assert!(!row[key].as_str().unwrap().is_empty(), "{row}");
        }
    }
    assert!(html.contains("id=\"scorecard\""));
    assert!(html.contains("<td class=\"text\">not judged</td>"));
    let stems: Vec<&str> = listing["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["stem"].as_str().unwrap())
        .collect();
    for stem in [
        "front_vs_time",
        "front_vs_time_eq13",
        "front_vs_time_ls-dyna",
    ] {
        assert!(stems.contains(&stem), "{stems:?}");
    }
}

#[test]
fn boundary_pressures_are_listed_per_case_and_time() {
    let (listing, html) = report_of(&two_reading_cases());
    let cases = listing["boundary_pressure"].as_array().unwrap();
    // 16 finished cases with pressures; the failed one has none.
    assert_eq!(cases.len(), 16);
    let case = cases
        .iter()
        .find(|c| c["id"] == "c0-1484.0_eos-tait_q1-1.0_q2-1.0_q_convention-ls-dyna_res-6")
        .unwrap();
    let times = case["times"].as_array().unwrap();
    assert_eq!(times.len(), 8);
    assert_eq!(times[0]["wall"]["max_pa"], 1.2e6);
    assert_eq!(times[0]["surface"]["rms_about_hydrostatic_pa"], 50.0);
    assert!(times[0]["t_exp"].as_f64().unwrap() > 0.0);
    // Over the times: |p| largest 1.2e6 Pa, rms 1.2e6 / 4.
    assert_eq!(case["wall"]["largest_abs_pa"], 1.2e6);
    assert_eq!(case["wall"]["largest_rms_pa"], 3e5);
    assert!(html.contains("Particle pressures near walls and on the free surface"));
    assert!(
        html.contains("<td>1200000</td><td>300000</td>"),
        "the case's row"
    );
}

/// `wetbed demo`'s `quick` matrix: EOS x (q1, q2) x res {4, 5} at one
/// reduced c0, no q_convention, metrics without particle pressures. What
/// it lacks (h, wall scaling, a second c0, a case at the physical c0 for
/// the fronts, the (1, 1) flow and the pressures) is not judged and says
/// why; the rest is judged under the one reading, eq13.
#[test]
fn the_quick_matrix_says_what_it_cannot_judge() {
    let mut cases = Vec::new();
    for (i, eos) in ["gruneisen", "linear-polynomial", "morris"]
        .into_iter()
        .enumerate()
    {
        for (q, base) in [(THIN, 0.3), (UNIT, 0.35)] {
            for res in [4, 5] {
                cases.push(ScoredCase {
                    params: json!({"eos": eos, "q1": q.0, "q2": q.1, "res": res, "c0": 12.13}),
                    error: Some(base + 0.015 * i as f64 + 0.01 * (res - 4) as f64),
                    lead: 0.02,
                    wall_pa: None,
                });
            }
        }
    }
    let (listing, html) = report_of(&cases);
    let rows = listing["paper_scorecard"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    let judged: Vec<bool> = rows.iter().map(|r| r["verdict"] != "not judged").collect();
    assert_eq!(
        judged,
        [false, true, true, false, false, true, false, false, false]
    );
    for row in rows.iter().filter(|r| r["verdict"] == "not judged") {
        assert!(
            row["ours"].as_str().unwrap().starts_with("Not judged: "),
            "{row}"
        );
        assert_eq!(row["readings"][0]["reading"], "eq13");
    }
    for k in [0, 6, 7] {
        let ours = rows[k]["ours"].as_str().unwrap();
        assert!(ours.contains("physical c0 = 1484 m/s"), "{ours}");
    }
    assert!(
        rows[8]["ours"]
            .as_str()
            .unwrap()
            .contains("no two cases of this reading differ only in c0")
    );
    // EOS spread: group means 0.33, 0.345, 0.36: 3.0 points, not below 2.
    assert_eq!(rows[2]["verdict"], "not reproduced");
    assert_eq!(listing["boundary_pressure"], json!([]));
    assert!(html.contains("No finished case has particle pressures"));
    let stems: Vec<&str> = listing["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["stem"].as_str().unwrap())
        .collect();
    assert!(
        !stems.iter().any(|s| s.starts_with("front_vs_time_")),
        "one reading: one front figure"
    );
}
