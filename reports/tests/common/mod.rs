//! A synthetic study directory with plausible files of every kind the
//! report reads (contracts 2, 4 and 5), built from the shipped d = 38 mm
//! experimental profiles so the figures have something real to compare.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use polars::prelude::*;
use serde_json::json;
use wetbed_reports::{StudyRow, write_study_table};

/// The time shift of the synthetic study, s.
pub const SHIFT: f64 = 0.043;

/// One synthetic case: its parameters and its mean error.
pub struct FakeCase {
    pub eos: &'static str,
    pub q: (f64, f64),
    pub res: i64,
    pub h: &'static str,
    /// Scales the fake surface height (1 = the experiment).
    pub lift: f64,
    pub failed: bool,
}

impl FakeCase {
    pub fn id(&self) -> String {
        format!(
            "{}_q{}-{}_res{}_h{}",
            self.eos, self.q.0, self.q.1, self.res, self.h
        )
    }
}

/// The cases: 3 EOS x 2 viscosity pairs x 2 resolutions with static h,
/// two dynamic-h cases, and one failed case.
pub fn fake_cases() -> Vec<FakeCase> {
    let mut cases = Vec::new();
    for (i, eos) in ["gruneisen", "linear-polynomial", "morris"]
        .into_iter()
        .enumerate()
    {
        for (j, q) in [(0.1, 0.0), (1.0, 1.0)].into_iter().enumerate() {
            for res in [4, 5] {
                let lift = 1.0 + 0.04 * i as f64 + 0.08 * j as f64 - 0.03 * (res - 4) as f64;
                cases.push(FakeCase {
                    eos,
                    q,
                    res,
                    h: "static",
                    lift,
                    failed: false,
                });
            }
        }
    }
    cases.push(FakeCase {
        eos: "gruneisen",
        q: (0.1, 0.0),
        res: 4,
        h: "dynamic",
        lift: 1.2,
        failed: false,
    });
    cases.push(FakeCase {
        eos: "morris",
        q: (1.0, 1.0),
        res: 4,
        h: "dynamic",
        lift: 1.0,
        failed: true,
    });
    cases
}

/// How far below and above its mean error a fake case's error band
/// reaches (fractions): known, so tests can check the Figure 9 whiskers.
pub fn fake_band(case: &FakeCase) -> (f64, f64) {
    (0.01 * case.res as f64, 0.02 + 0.01 * case.lift)
}

/// The metric's floor of a fake case: known from its resolution (a finer
/// d0 has a lower floor), so tests can check the Figure 9 marks.
pub fn fake_floor(case: &FakeCase) -> f64 {
    0.2 / case.res as f64
}

/// Mean error of a fake case: known from its id, so tests can check Figure 9.
pub fn fake_error(case: &FakeCase, k: usize) -> f64 {
    0.1 + 0.5 * (case.lift - 1.0).abs() + 0.01 * k as f64
}

fn write_csv(path: &Path, header: &str, rows: impl Iterator<Item = String>) {
    let mut text = format!("{header}\n");
    for row in rows {
        text.push_str(&row);
        text.push('\n');
    }
    fs::write(path, text).unwrap();
}

/// Writes the |v| grid of a fake case: fluid under a bump, |v| growing
/// with x.
fn write_grid(path: &Path, lift: f64) {
    let (nx, ny, dx) = (131, 25, 0.01);
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut fluid = Vec::new();
    let mut vmag = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (px, py) = (0.3 + i as f64 * dx, j as f64 * dx);
            let surface = 0.038 + lift * 0.1 * (-((px - 0.6) / 0.25f64).powi(2)).exp();
            let wet = py <= surface;
            x.push(px);
            y.push(py);
            fluid.push(wet);
            vmag.push(if wet { 1.5 * (px - 0.3) } else { f64::NAN });
        }
    }
    // The other fields are not drawn: 0 in the fluid, NaN outside, as post writes them.
    let zeros: Vec<f64> = vmag
        .iter()
        .map(|v| if v.is_nan() { f64::NAN } else { 0.0 })
        .collect();
    let vx = vmag.clone();
    let mut frame = DataFrame::new(
        x.len(),
        vec![
            Column::new("x".into(), x),
            Column::new("y".into(), y),
            Column::new("fluid".into(), fluid),
            Column::new("vmag".into(), vmag),
            Column::new("vx".into(), vx),
            Column::new("vy".into(), zeros.clone()),
            Column::new("p".into(), zeros.clone()),
            Column::new("rho".into(), zeros),
        ],
    )
    .unwrap();
    ParquetWriter::new(fs::File::create(path).unwrap())
        .finish(&mut frame)
        .unwrap();
}

/// Writes a whole synthetic study into `dir` and returns its table rows.
pub fn write_synthetic_study(dir: &Path) -> Vec<StudyRow> {
    let reference = wetbed_reference::spheric_d38();
    let mut rows = Vec::new();
    for case in fake_cases() {
        let case_dir = dir.join("cases").join(case.id());
        let post = case_dir.join("post");
        fs::create_dir_all(&post).unwrap();
        let params = BTreeMap::from([
            ("depth".to_owned(), json!(0.038)),
            ("eos".to_owned(), json!(case.eos)),
            ("q1".to_owned(), json!(case.q.0)),
            ("q2".to_owned(), json!(case.q.1)),
            ("res".to_owned(), json!(case.res)),
            ("h".to_owned(), json!(case.h)),
            ("c0".to_owned(), json!(20.0)),
        ]);
        let run = json!({
            "format_version": 1, "wetbed_version": "0.1.0",
            "case": params, "d0": 0.038 / case.res as f64, "h0": 1.2 * 0.038 / case.res as f64,
            "particles": {"fluid": 1000 * case.res, "wall": 0, "gate": 0},
            "status": if case.failed { "failed" } else { "finished" },
            "failure": if case.failed { json!("density out of bounds at t = 0.21 s") } else { json!(null) },
            "steps": 5000, "wall_time_s": 12.5
        });
        fs::write(case_dir.join("run.json"), run.to_string()).unwrap();
        if case.failed {
            rows.push(StudyRow {
                case_id: case.id(),
                status: "failed".into(),
                failure: Some("density out of bounds at t = 0.21 s".into()),
                params,
                particles: 1000 * case.res as u64,
                steps: 4100,
                wall_time_s: 9.0,
                mean_error: None,
                mean_error_low: None,
                mean_error_high: None,
                mean_error_floor: None,
                pressure_noise_pa: None,
                errors: vec![],
                fronts: vec![],
                t_exp: vec![],
            });
            continue;
        }
        let mut per_time = Vec::new();
        let mut errors = Vec::new();
        let mut fronts = Vec::new();
        for (k, profile) in reference.profiles.iter().enumerate() {
            let surface: Vec<(f64, f64)> = profile
                .points()
                .map(|[x, y]| {
                    (
                        x + 0.02 * (case.lift - 1.0),
                        0.038 + case.lift * (y - 0.038),
                    )
                })
                .collect();
            write_csv(
                &post.join(format!("surface_{k:02}.csv")),
                "x,y",
                surface.iter().map(|(x, y)| format!("{x},{y}")),
            );
            write_csv(
                &post.join(format!("eta_{k:02}.csv")),
                "x,eta",
                surface.iter().map(|(x, y)| format!("{x},{y}")),
            );
            write_csv(
                &post.join(format!("streamlines_{k:02}.csv")),
                "line,x,y",
                (0..5).flat_map(|l| {
                    (0..20).map(move |s| {
                        format!(
                            "{l},{},{}",
                            0.35 + 0.05 * s as f64,
                            0.005 + 0.006 * l as f64
                        )
                    })
                }),
            );
            write_grid(&post.join(format!("grid_{k:02}.parquet")), case.lift);
            let front = surface.iter().map(|p| p.0).fold(0.0, f64::max);
            let error = fake_error(&case, k);
            errors.push(error);
            fronts.push(front);
            per_time.push(json!({
                "t_exp": profile.time, "t_sim": profile.time - SHIFT, "error": error,
                "exp_nodes": 1200, "mismatch_nodes": (error * 1200.0).round() as u64,
                "interpolated": false, "front_sim": front, "front_exp": null
            }));
        }
        let mean_error = errors.iter().sum::<f64>() / errors.len() as f64;
        let metrics = json!({
            "mean_error": mean_error, "per_time": per_time, "shift": SHIFT, "grid_spacing": 0.002,
            "reference": "spheric-d38", "arc_radius": 0.01, "dummy_spacing": 0.003,
            "d0": 0.038 / case.res as f64, "wetbed_version": "0.1.0",
            "window": [0.3, 1.6, 0.0, 0.3]
        });
        fs::write(post.join("metrics.json"), metrics.to_string()).unwrap();
        rows.push(StudyRow {
            case_id: case.id(),
            status: "ok".into(),
            failure: None,
            params,
            particles: 1000 * case.res as u64,
            steps: 5000,
            wall_time_s: 12.5,
            mean_error: Some(mean_error),
            mean_error_low: Some(mean_error - fake_band(&case).0),
            mean_error_high: Some(mean_error + fake_band(&case).1),
            mean_error_floor: Some(fake_floor(&case)),
            pressure_noise_pa: None,
            errors,
            fronts,
            t_exp: reference.times(),
        });
    }
    write_study_table(dir, &rows).unwrap();
    rows
}
