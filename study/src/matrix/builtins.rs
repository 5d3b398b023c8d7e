//! The built-in matrices: the paper's, a quick one for the demo, and the
//! open questions the paper leaves.

use wetbed_solver::constants::{GRAVITY, TANK_DEPTH};

use super::*;

/// 10 sqrt(g H) for the tank depth H = 0.15 m, g = 9.81 m/s^2: the usual
/// weakly compressible reduced speed of sound (docs/model.md §3), m/s.
pub fn reduced_c0() -> f64 {
    10.0 * (GRAVITY * TANK_DEPTH).sqrt()
}

/// The names of the built-in matrices, in `--list` order.
pub const BUILT_IN: [&str; 5] = [
    "paper",
    "paper-d38",
    "paper-reproduction",
    "quick",
    "open-questions",
];

/// A built-in matrix by name.
pub fn built_in(name: &str) -> Option<Matrix> {
    match name {
        "paper" => Some(paper(0.018, 0.488, None)),
        "paper-d38" => Some(paper(0.038, 0.55, Some("spheric-d38"))),
        "paper-reproduction" => Some(paper_reproduction()),
        "quick" => Some(quick()),
        "open-questions" => Some(open_questions()),
        _ => None,
    }
}

/// The paper's 144 cases: Table 2 (3 EOS x 2 viscosity pairs) times Table 3
/// (4 resolutions x 3 wall scalings x static/dynamic h), with penalty walls,
/// first-order integration and the physical c0 = 1484 m/s.
fn paper(depth: f64, t_end: f64, reference: Option<&str>) -> Matrix {
    let (title, ref_note) = match reference {
        Some(r) => (format!("depth {depth} m"), format!("reference {r}")),
        None => (
            format!("depth {depth} m (the paper's)"),
            "reference: pass --reference with the SPHERIC archive file, else stoker".to_string(),
        ),
    };
    let mut axes = vec![eos_axis(), viscosity_axis()];
    axes.push(Axis::scalar("res", "res", json_list(&[4, 5, 6, 10])));
    axes.push(Axis::scalar(
        "wall_scale",
        "wall",
        json_list(&[2.0, 1.0, 0.5]),
    ));
    axes.push(smoothing_axis());
    Matrix {
        name: if reference.is_some() {
            "paper-d38"
        } else {
            "paper"
        }
        .to_string(),
        description: format!(
            "the paper's Tables 2 x 3 (144 cases), {title}, c0 1484 m/s, end {t_end} s; {ref_note}"
        ),
        fixed: paper_fixed(depth, t_end),
        axes,
        reference: reference.map(str::to_string),
        shift: Some(0.043),
        parts: Vec::new(),
    }
}

/// The reproduction of the paper's claims at d = 38 mm against the shipped
/// experiment, physical c0, CFL 0.9: both readings of (q1, q2) x Table 2
/// (3 EOS x 2 pairs) x res 4, 5, 6 x static/dynamic h, wall scale 1 (the
/// segments are collinear, so the scale changes only the penalty
/// stiffness): 72 cases; plus res 10 for Morris, both pairs, both readings,
/// static h: 4 cases. Ids: `ls-dyna_morris_q1-1_res10_hstatic`.
fn paper_reproduction() -> Matrix {
    let mut fixed = paper_fixed(0.038, 0.55);
    fixed.insert("wall_scale".into(), Value::from(1.0));
    let convention = Axis::scalar("q_convention", "", vec!["eq13".into(), "ls-dyna".into()]);
    let axes = vec![
        convention,
        eos_axis(),
        viscosity_axis(),
        Axis::scalar("res", "res", json_list(&[4, 5, 6, 10])),
        smoothing_axis(),
    ];
    let coarse = Part(vec![
        vec![0, 1],
        vec![0, 1, 2],
        vec![0, 1],
        vec![0, 1, 2],
        vec![0, 1],
    ]);
    let fine_morris = Part(vec![vec![0, 1], vec![2], vec![0, 1], vec![3], vec![0]]);
    Matrix {
        name: "paper-reproduction".to_string(),
        description: "the paper's claims at depth 0.038 m: q_convention (eq13, ls-dyna) x EOS x \
             q (0.1-0, 1-1) x res (4, 5, 6) x h (static, dynamic), plus res 10 for Morris, \
             static h (76 cases); c0 1484 m/s, CFL 0.9, wall scale 1, end 0.55 s, reference \
             spheric-d38"
            .to_string(),
        fixed,
        axes,
        reference: Some("spheric-d38".to_string()),
        shift: Some(0.043),
        parts: vec![coarse, fine_morris],
    }
}

/// The Courant number of the paper's matrices: the paper runs LS-DYNA with
/// C_CFL near 1 (docs/model.md §2); 0.9 keeps a margin for the first-order
/// scheme. Checked stable at res 4 with the physical c0 (q = (0.1, 0), wall
/// scale 2, dynamic h, to 0.1 s); at 0.3, the solver's default, the
/// physical-c0 cases take three times as many steps.
const PAPER_CFL: f64 = 0.9;

/// The fixed parameters of the paper's matrices: its c0 and Courant number.
fn paper_fixed(depth: f64, t_end: f64) -> Params {
    let mut fixed = fixed_params(depth, 1484.0, t_end);
    fixed.insert("cfl".into(), Value::from(PAPER_CFL));
    fixed
}

/// The demo's matrix: the six EOS x viscosity cases at the two coarsest
/// resolutions with the reduced c0, against the shipped d = 38 mm profiles.
/// About a minute on 2 cores (measured; see the README).
fn quick() -> Matrix {
    let c0 = reduced_c0_rounded();
    let mut fixed = fixed_params(0.038, c0, 0.55);
    fixed.insert("wall_scale".into(), Value::from(1.0));
    fixed.insert("h".into(), Value::from("static"));
    Matrix {
        name: "quick".to_string(),
        description: format!(
            "the six EOS x viscosity cases at res 4 and 5, c0 {c0} m/s (10 sqrt(g H)), \
             depth 0.038 m, end 0.55 s, reference spheric-d38; the demo's matrix"
        ),
        fixed,
        axes: vec![
            eos_axis(),
            viscosity_axis(),
            Axis::scalar("res", "res", json_list(&[4, 5])),
        ],
        reference: Some("spheric-d38".to_string()),
        shift: Some(0.043),
        parts: Vec::new(),
    }
}

/// The reduced speed of sound of the built-in matrices: 10 sqrt(g H)
/// rounded to 0.1 m/s (12.1 m/s), m/s.
fn reduced_c0_rounded() -> f64 {
    (reduced_c0() * 10.0).round() / 10.0
}

/// The paper's open questions at depth 0.038 m against the
/// shipped experiment, shift 0.043 s as `paper-d38`, end 0.55 s:
///
/// - the paper's model (Morris EOS, Eq. (12), which is the same relation
///   for both speeds of sound and adds no background pressure; first-order
///   integration) with walls (penalty, dbc) x viscosity ((0.1, 0), (1, 1)
///   and the smaller q1 = 0.03, 0.01) x res (4, 6, 10) x c0 (physical
///   1484 m/s, reduced 12.1 m/s): 48 cases;
/// - the `modern` preset (its own walls, viscosity and c0) at res 4, 6, 10:
///   3 cases, `modern_res4` ...
///
/// Ids: `penalty_q0.1-0_res4_c1484`, `dbc_q0.01-0_res10_c12.1`, `modern_res6`.
fn open_questions() -> Matrix {
    let c0 = reduced_c0_rounded();
    let model = Axis {
        name: "model".to_string(),
        prefix: String::new(),
        labels: Some(vec![String::new(), "modern".to_string()]),
        values: vec![
            Params::from_iter([
                ("eos".to_string(), Value::from("morris")),
                ("integrator".to_string(), Value::from("symplectic-euler")),
            ]),
            Params::from_iter([("preset".to_string(), Value::from("modern"))]),
        ],
    };
    let walls = Axis::scalar("walls", "", vec!["penalty".into(), "dbc".into()]);
    let mut viscosity = viscosity_axis();
    viscosity
        .values
        .extend([q_pair(0.03, 0.0), q_pair(0.01, 0.0)]);
    let axes = vec![
        model,
        walls.with_empty_value(),
        viscosity.with_empty_value(),
        Axis::scalar("res", "res", json_list(&[4, 6, 10])),
        Axis::scalar("c0", "c", json_list(&[1484.0, c0])).with_empty_value(),
        Axis::scalar(
            "density_diffusion",
            "",
            vec!["molteni".into(), "fourtakas".into()],
        )
        .with_empty_value(),
        Axis::scalar("shepard", "shepard", json_list(&[30])).with_empty_value(),
    ];
    // Indices into the axes above: the paper's model on every value but the
    // empty ones; the preset with the empty value of walls, q and c0; and,
    // for the pressure-noise question, the DBC q = (0.1, 0) res-6 case at
    // both c0 with one density filter added at a time (delta-SPH 0.1 of
    // either kind, or Shepard every 30 steps), each beside its unfiltered
    // case of the first part.
    let paper_model = Part(vec![
        vec![0],
        vec![0, 1],
        vec![0, 1, 2, 3],
        vec![0, 1, 2],
        vec![0, 1],
        vec![2],
        vec![1],
    ]);
    let modern = Part(vec![
        vec![1],
        vec![2],
        vec![4],
        vec![0, 1, 2],
        vec![2],
        vec![2],
        vec![1],
    ]);
    let filter = |diffusion: Vec<usize>, shepard: Vec<usize>| {
        Part(vec![
            vec![0],
            vec![1],
            vec![0],
            vec![1],
            vec![0, 1],
            diffusion,
            shepard,
        ])
    };
    let delta_sph = filter(vec![0, 1], vec![1]);
    let shepard = filter(vec![2], vec![0]);
    Matrix {
        name: "open-questions".to_string(),
        description: format!(
            "the paper's open questions: walls (penalty, dbc) x q (0.1-0, 1-1, 0.03-0, 0.01-0) x res (4, 6, 10) \
             x c0 (1484, {c0} m/s), Morris EOS, first order; plus the modern preset at res \
             4, 6, 10; plus density filters (delta-SPH Molteni or Fourtakas 0.1, Shepard every \
             30 steps) on dbc q 0.1-0 res 6 at both c0; depth 0.038 m, end 0.55 s, reference \
             spheric-d38"
        ),
        fixed: Params::from_iter([
            ("depth".to_string(), Value::from(0.038)),
            ("t_end".to_string(), Value::from(0.55)),
        ]),
        axes,
        reference: Some("spheric-d38".to_string()),
        shift: Some(0.043),
        parts: vec![paper_model, modern, delta_sph, shepard],
    }
}

fn fixed_params(depth: f64, c0: f64, t_end: f64) -> Params {
    Params::from_iter([
        ("depth".to_string(), Value::from(depth)),
        ("c0".to_string(), Value::from(c0)),
        ("walls".to_string(), Value::from("penalty")),
        ("integrator".to_string(), Value::from("symplectic-euler")),
        ("t_end".to_string(), Value::from(t_end)),
    ])
}

/// Table 2's equations of state.
fn eos_axis() -> Axis {
    let names = ["gruneisen", "linear-polynomial", "morris"];
    Axis::scalar("eos", "", names.iter().map(|&n| Value::from(n)).collect())
}

/// Table 2's artificial-viscosity pairs (q1, q2) = (0.1, 0) and (1, 1).
fn viscosity_axis() -> Axis {
    Axis {
        name: "q".to_string(),
        prefix: "q".to_string(),
        labels: None,
        values: vec![q_pair(0.1, 0.0), q_pair(1.0, 1.0)],
    }
}

/// One value of the viscosity axis: (q1, q2) of Eq. (13).
fn q_pair(q1: f64, q2: f64) -> Params {
    Params::from_iter([("q1".to_string(), q1.into()), ("q2".to_string(), q2.into())])
}

/// Table 3's static and dynamic smoothing length.
fn smoothing_axis() -> Axis {
    let mut axis = Axis::scalar("h", "h", vec!["static".into(), "dynamic".into()]);
    axis.labels = Some(vec!["hstatic".to_string(), "hdyn".to_string()]);
    axis
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::tests::any_case;

    #[test]
    fn the_reproduction_matrix_has_76_cases_of_both_readings() {
        let cases = built_in("paper-reproduction")
            .unwrap()
            .cases(any_case)
            .unwrap();
        assert_eq!(cases.len(), 2 * 3 * 2 * 3 * 2 + 4);
        let mut ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 76);
        let fine: Vec<&str> = ids
            .iter()
            .copied()
            .filter(|id| id.contains("res10"))
            .collect();
        assert_eq!(
            fine,
            [
                "eq13_morris_q0.1-0_res10_hstatic",
                "eq13_morris_q1-1_res10_hstatic",
                "ls-dyna_morris_q0.1-0_res10_hstatic",
                "ls-dyna_morris_q1-1_res10_hstatic"
            ]
        );
        let case = cases
            .iter()
            .find(|c| c.id == "ls-dyna_gruneisen_q1-1_res5_hdyn")
            .unwrap();
        assert_eq!(case.params["q_convention"], "ls-dyna");
        assert_eq!(
            (case.params["c0"].as_f64(), case.params["cfl"].as_f64()),
            (Some(1484.0), Some(0.9))
        );
        assert_eq!(case.params["wall_scale"], 1.0);
    }

    #[test]
    fn paper_matrix_has_144_unique_ids_of_the_documented_form() {
        let cases = built_in("paper").unwrap().cases(any_case).unwrap();
        assert_eq!(cases.len(), 3 * 2 * 4 * 3 * 2);
        let mut ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 144);
        assert!(ids.contains(&"gruneisen_q0.1-0_res10_wall1_hdyn"));
        assert!(ids.contains(&"linear-polynomial_q1-1_res4_wall0.5_hstatic"));
        assert!(ids.contains(&"morris_q1-1_res6_wall2_hdyn"));
    }

    #[test]
    fn a_case_merges_its_axis_values_over_the_fixed_parameters() {
        let cases = built_in("paper").unwrap().cases(any_case).unwrap();
        let case = cases
            .iter()
            .find(|c| c.id == "morris_q1-1_res5_wall0.5_hdyn")
            .unwrap();
        assert_eq!(case.params["eos"], "morris");
        assert_eq!(case.params["q1"], 1.0);
        assert_eq!(case.params["q2"], 1.0);
        assert_eq!(case.params["res"], 5);
        assert_eq!(case.params["wall_scale"], 0.5);
        assert_eq!(case.params["h"], "dynamic");
        assert_eq!(case.params["depth"], 0.018);
        assert_eq!(case.params["c0"], 1484.0);
    }

    #[test]
    fn quick_matrix_ids_carry_only_the_axes_that_vary() {
        let quick = built_in("quick").unwrap();
        let ids: Vec<String> = quick
            .cases(any_case)
            .unwrap()
            .into_iter()
            .map(|c| c.id)
            .collect();
        // 3 EOS x 2 viscosity pairs x 2 resolutions; depth, c0, walls, h are fixed.
        assert_eq!(ids.len(), 12);
        assert_eq!(ids[0], "gruneisen_q0.1-0_res4");
        // 10 sqrt(9.81 * 0.15) = 12.128 m/s, rounded to 0.1 m/s.
        assert_eq!(quick.fixed["c0"], 12.1);
    }

    #[test]
    fn open_questions_is_48_paper_model_cases_plus_3_modern_ones_and_6_filtered() {
        let m = built_in("open-questions").unwrap();
        let cases = m.cases(any_case).unwrap();
        // 2 walls x 4 viscosity pairs x 3 resolutions x 2 c0 = 48, + 3
        // presets, + (2 delta-SPH + 1 Shepard) x 2 c0 filtered cases.
        assert_eq!((cases.len(), m.len()), (57, 57));
        let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids[0], "penalty_q0.1-0_res4_c1484");
        assert!(ids.contains(&"dbc_q0.01-0_res10_c12.1"));
        assert_eq!(ids[48..51], ["modern_res4", "modern_res6", "modern_res10"]);
        assert_eq!(
            ids[51..],
            [
                "dbc_q0.1-0_res6_c1484_molteni",
                "dbc_q0.1-0_res6_c1484_fourtakas",
                "dbc_q0.1-0_res6_c12.1_molteni",
                "dbc_q0.1-0_res6_c12.1_fourtakas",
                "dbc_q0.1-0_res6_c1484_shepard30",
                "dbc_q0.1-0_res6_c12.1_shepard30",
            ]
        );
        let paper = &cases[0].params;
        assert_eq!(
            (
                &paper["eos"],
                &paper["walls"],
                &paper["c0"],
                &paper["depth"]
            ),
            (
                &Value::from("morris"),
                &Value::from("penalty"),
                &Value::from(1484.0),
                &Value::from(0.038)
            )
        );
        // The preset's case gives only the preset, the resolution and the
        // fixed keys: keys beside a preset would override it.
        let modern: Vec<&str> = cases[49].params.keys().map(String::as_str).collect();
        assert_eq!(modern, ["depth", "preset", "res", "t_end"]);
        assert_eq!(
            m.axes_summary(),
            "walls (2) x q (4) x res (3) x c0 (2) + modern: res (3) + dbc_q0.1-0_res6: c0 (2) \
             x density_diffusion (2) + dbc_q0.1-0_res6_shepard30: c0 (2)"
        );
    }
}
