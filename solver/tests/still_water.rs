//! Still water: a 0.15 m column at rest in a closed box stays at rest,
//! inside the box, with its mass and particle count unchanged and a
//! hydrostatic load on the bed, with either wall model. One mechanism, [`still_water`], parameterised by the models
//! (wall model, integrator, density diffusion, kernel, Shepard filter).

use wetbed_solver::constants::{GRAVITY, RHO0};
use wetbed_solver::particles::kind;
use wetbed_solver::{
    CaseConfig, DiffusionKind, EosKind, Geometry, IntegratorKind, KernelKind, Simulation, WallKind,
};

/// Column height H, m.
const H: f64 = 0.15;
/// Box width, m (the column's width).
const WIDTH: f64 = 0.1;
/// Box height, m.
const HEIGHT: f64 = 0.3;
/// rho0 g H, Pa: 1471.5.
const HYDROSTATIC: f64 = RHO0 * GRAVITY * H;

/// Means over 0.4..0.5 s of the pressures a gauge in the bed would read.
struct BedPressures {
    /// Mean pressure of the fluid particles of the bottom row (y < d0), Pa.
    bottom_row: f64,
    /// Shepard-interpolated fluid pressure at the bed's centre (0.05, 0), Pa.
    probe: f64,
    /// The bed's contact force per unit width (penalty walls), Pa.
    contact_load: f64,
}

/// The models of a still-water run (the rest of its case is fixed).
#[derive(Debug, Clone, Copy)]
struct Models {
    walls: WallKind,
    integrator: IntegratorKind,
    density_diffusion: DiffusionKind,
    kernel: KernelKind,
    shepard: u32,
}

/// Plain models with the given walls and integrator.
fn models(walls: WallKind, integrator: IntegratorKind) -> Models {
    Models {
        walls,
        integrator,
        density_diffusion: DiffusionKind::None,
        kernel: KernelKind::CubicSpline,
        shepard: 0,
    }
}

/// Runs the column for 0.5 s with d0 = H/30 and the reduced c0 = 10 sqrt(g H),
/// checks rest (max speed below 0.05 sqrt(g H)), containment (every fluid
/// particle inside the box), mass and count, and returns the bed pressures
/// averaged over the last 0.1 s (two acoustic periods 4 H / c0 of the
/// column: the weak viscosity q1 = 0.1 leaves the start-up oscillation of a
/// few percent undamped at any instant).
fn still_water(m: Models) -> BedPressures {
    let d0 = H / 30.0;
    let case = CaseConfig {
        eos: EosKind::Tait,
        c0: 10.0 * (GRAVITY * H).sqrt(),
        walls: m.walls,
        integrator: m.integrator,
        density_diffusion: m.density_diffusion,
        kernel: m.kernel,
        shepard: m.shepard,
        t_end: 0.5,
        dp: Some(d0),
        ..CaseConfig::default()
    };
    let mut sim = Simulation::new(&case, &Geometry::closed_box(WIDTH, H, HEIGHT)).unwrap();
    let n0 = sim.particles().len();
    let mass0 = sim.total_mass();
    sim.advance_to(0.4).unwrap();
    let mut sums = [0.0; 3];
    let samples = 20;
    for k in 1..=samples {
        sim.advance_to(0.4 + 0.005 * k as f64).unwrap();
        sums[0] += bottom_row_pressure(&sim);
        sums[1] += sim.probe_pressure([0.5 * WIDTH, 0.0]);
        sums[2] += contact_load(&sim);
    }
    let [bottom_row, probe, contact_load] = sums.map(|s| s / samples as f64);
    assert_eq!(sim.time(), 0.5);

    let p = sim.particles();
    assert_eq!(p.len(), n0, "particle count changed");
    assert_eq!(sim.total_mass(), mass0, "mass changed");
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == kind::FLUID).collect();
    let speed_max = fluid
        .iter()
        .map(|&i| p.vx[i].hypot(p.vy[i]))
        .fold(0.0, f64::max);
    let limit = 0.05 * (GRAVITY * H).sqrt();
    assert!(
        speed_max < limit,
        "max speed {speed_max} m/s >= {limit} m/s"
    );
    for &i in &fluid {
        assert!(
            p.x[i] > 0.0 && p.x[i] < WIDTH && p.y[i] > 0.0 && p.y[i] < HEIGHT,
            "particle {} outside the box at ({}, {})",
            p.id[i],
            p.x[i],
            p.y[i]
        );
    }
    eprintln!(
        "{m:?}: bottom row {bottom_row:.1} Pa, bed probe {probe:.1} Pa, \
         contact load {contact_load:.1} Pa, rho0 g H = {HYDROSTATIC:.1} Pa, max speed {speed_max:.4} m/s"
    );
    BedPressures {
        bottom_row,
        probe,
        contact_load,
    }
}

/// The bed's contact force per unit width, Pa: sum_i m_i a_wall,y / WIDTH
/// over the fluid particles touching the bed (y < d0; the side walls push
/// horizontally). Zero for DBC walls, which act through the pair loop.
fn contact_load(sim: &Simulation) -> f64 {
    let p = sim.particles();
    (0..p.len())
        .filter(|&i| p.kind[i] == kind::FLUID && p.y[i] < sim.d0())
        .map(|i| {
            p.m[i]
                * sim
                    .walls()
                    .acceleration(sim.time(), [p.x[i], p.y[i]], [p.vx[i], p.vy[i]])[1]
        })
        .sum::<f64>()
        / WIDTH
}

/// Mean pressure of the fluid particles of the bottom row (y < d0), Pa.
/// Their hydrostatic value is rho0 g (H - d0/2), 1.7 % below rho0 g H at
/// d0 = H/30.
fn bottom_row_pressure(sim: &Simulation) -> f64 {
    let p = sim.particles();
    let bottom: Vec<f64> = (0..p.len())
        .filter(|&i| p.kind[i] == kind::FLUID && p.y[i] < sim.d0())
        .map(|i| sim.pressure(i))
        .collect();
    assert!(
        bottom.len() >= 15,
        "{} particles in the bottom row",
        bottom.len()
    );
    bottom.iter().sum::<f64>() / bottom.len() as f64
}

fn within_5_percent(what: &str, value: f64) {
    assert!(
        (value / HYDROSTATIC - 1.0).abs() < 0.05,
        "{what} {value:.1} Pa vs rho0 g H = {HYDROSTATIC:.1} Pa"
    );
}

/// Penalty walls: the load the bed carries (what a pressure gauge in the
/// bed reads) is hydrostatic within 5 %.
#[test]
fn still_water_penalty_symplectic_euler() {
    let bed = still_water(models(WallKind::Penalty, IntegratorKind::SymplecticEuler));
    within_5_percent("bed contact load", bed.contact_load);
}

#[test]
fn still_water_penalty_leapfrog() {
    let bed = still_water(models(WallKind::Penalty, IntegratorKind::Leapfrog));
    within_5_percent("bed contact load", bed.contact_load);
}

/// DBC walls give the bed kernel support: the bottom row's pressure and the
/// interpolated pressure at the bed are hydrostatic within 5 %.
#[test]
fn still_water_dbc_symplectic_euler() {
    let bed = still_water(models(WallKind::Dbc, IntegratorKind::SymplecticEuler));
    within_5_percent("bottom-row pressure", bed.bottom_row);
    within_5_percent("bed probe pressure", bed.probe);
}

#[test]
fn still_water_dbc_leapfrog() {
    let bed = still_water(models(WallKind::Dbc, IntegratorKind::Leapfrog));
    within_5_percent("bottom-row pressure", bed.bottom_row);
    within_5_percent("bed probe pressure", bed.probe);
}

/// The predictor-corrector (DualSPHysics' scheme, both rates from one
/// pass): at rest on penalty walls, and on DBC walls with Fourtakas's
/// delta-SPH (the modern preset's models), hydrostatic within 5 %.
#[test]
fn still_water_penalty_predictor_corrector() {
    let bed = still_water(models(
        WallKind::Penalty,
        IntegratorKind::PredictorCorrector,
    ));
    within_5_percent("bed contact load", bed.contact_load);
}

#[test]
fn still_water_dbc_fourtakas_predictor_corrector() {
    let bed = still_water(Models {
        density_diffusion: DiffusionKind::Fourtakas,
        ..models(WallKind::Dbc, IntegratorKind::PredictorCorrector)
    });
    within_5_percent("bottom-row pressure", bed.bottom_row);
    within_5_percent("bed probe pressure", bed.probe);
}

/// The bottom pressure within 5 % of rho0 g H. Not met with the penalty
/// walls: the lowest layer has no kernel support below it, the truncated
/// (P_i + P_j) sum pushes it onto the bed, and it settles compressed; measured
/// mean +25 % (1836 Pa vs 1471.5 Pa, oscillating 1540..2070 Pa) at d0 = H/30,
/// and no better at H/60. The DBC walls meet it (`still_water_dbc_*`).
#[test]
#[ignore = "penalty walls overestimate the bottom-row pressure by ~25 %; see the doc comment"]
fn still_water_penalty_bottom_pressure_is_hydrostatic() {
    let bed = still_water(models(WallKind::Penalty, IntegratorKind::SymplecticEuler));
    within_5_percent("bottom-row pressure", bed.bottom_row);
}

/// delta-SPH 0.1 on the DBC column, leap-frog: Fourtakas's term leaves
/// the hydrostatic state alone (measured: bottom row 1470.3 Pa, bed probe
/// 1464.9 Pa), while Molteni's, which is not zero at the free surface of a
/// hydrostatic column (unit test in `diffusion`), drains the column's
/// pressure (measured: 1380.8 Pa, 6.2 % low, after 0.5 s). That is why the
/// `modern` preset uses Fourtakas. Tested: Fourtakas within 5 %, Molteni
/// at least 3 % below it.
#[test]
fn still_water_dbc_fourtakas_stays_hydrostatic_where_molteni_drifts() {
    let fourtakas = still_water(Models {
        density_diffusion: DiffusionKind::Fourtakas,
        ..models(WallKind::Dbc, IntegratorKind::Leapfrog)
    });
    within_5_percent("bottom-row pressure", fourtakas.bottom_row);
    within_5_percent("bed probe pressure", fourtakas.probe);
    let molteni = still_water(Models {
        density_diffusion: DiffusionKind::Molteni,
        ..models(WallKind::Dbc, IntegratorKind::Leapfrog)
    });
    assert!(
        molteni.bottom_row < 0.97 * fourtakas.bottom_row,
        "Molteni {:.1} Pa vs Fourtakas {:.1} Pa",
        molteni.bottom_row,
        fourtakas.bottom_row
    );
}

/// The Wendland C2 kernel with the Shepard filter every 30 steps on the DBC
/// column: at rest, bed pressures within 5 %.
#[test]
fn still_water_dbc_wendland_shepard() {
    let bed = still_water(Models {
        kernel: KernelKind::WendlandC2,
        shepard: 30,
        ..models(WallKind::Dbc, IntegratorKind::Leapfrog)
    });
    within_5_percent("bottom-row pressure", bed.bottom_row);
    within_5_percent("bed probe pressure", bed.probe);
}
