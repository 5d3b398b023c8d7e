//! What a case costs before it runs: fluid particles x time steps x a
//! measured CPU cost per particle and step, so that `wetbed study
//! --dry-run` can say what the physical-c0 cases cost before they start.
//!
//! The estimate covers the simulation only (not the dumps or the
//! post-processing, about a second per case). Its particles are the
//! solver's own initial set (`Simulation::new`), dynamic boundary particles
//! included: they take part in the pair loop.

use std::fmt::Write as _;

use serde::Serialize;
use serde_json::Value;
use wetbed_solver::constants::{GRAVITY, H0_OVER_D0, TANK_DEPTH};
use wetbed_solver::particles::kind;
use wetbed_solver::timestep::courant_step;
use wetbed_solver::{CaseConfig, Geometry, IntegratorKind, Simulation};

use super::matrix::Case;

/// CPU seconds per particle per step of the first-order scheme (two
/// passes of the pair loop per step). Measured on this project's 2-core
/// machine with `wetbed bench solver --threads 1 --steps 300 --json`
/// (res 10, depth 0.018 m, 26,513 particles, cubic spline, penalty walls):
/// `cpu_s` 2.25 s and 2.21 s for 26,513 x 300 particle-steps, i.e. 2.83e-7
/// and 2.78e-7 s; rounded to 2.8e-7 s. Rerun the bench on another machine
/// and scale.
pub const CPU_S_PER_PARTICLE_STEP: f64 = 2.8e-7;

/// Passes of the pair loop per step of the first-order scheme, the one
/// [`CPU_S_PER_PARTICLE_STEP`] was measured with.
const MEASURED_PASSES: f64 = 2.0;

/// What one case costs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CostEstimate {
    /// Particles of the initial state: fluid, wall and gate.
    pub particles: usize,
    /// Time steps to `t_end` at the estimated step.
    pub steps: u64,
    /// CPU time of the simulation, s (divide by the threads for wall time).
    pub cpu_s: f64,
}

/// The fastest flow speed of the dam break, m/s: the front speed of
/// Ritter's dry-bed solution, 2 sqrt(g H) with H = 0.15 m (2.43 m/s), an
/// upper bound for the wet-bed bore; it is the |v| of Eq. (16) here.
pub fn flow_speed_scale() -> f64 {
    2.0 * (GRAVITY * TANK_DEPTH).sqrt()
}

/// The time step of Eq. (16), s: C_CFL h / (c + |v|) with h = h0 = 1.2 d0,
/// c = c0 and |v| = [`flow_speed_scale`]. The solver's step also varies
/// with h, c and |v| of each particle; runs measured 10 to 15 % more steps
/// than this at reduced c0 (2,337 estimated against 2,084 taken by the
/// d = 38 mm res-4 run at c0 = 12.1 m/s).
pub fn estimated_time_step(case: &CaseConfig) -> f64 {
    courant_step(
        case.cfl,
        H0_OVER_D0 * case.d0(),
        case.c0,
        flow_speed_scale(),
    )
}

/// Passes of the pair loop per step of `integrator` (its doc says so).
fn pair_passes(integrator: IntegratorKind) -> f64 {
    match integrator {
        IntegratorKind::SymplecticEuler => 2.0,
        IntegratorKind::Leapfrog => 4.0,
    }
}

/// The cost of `case`: its particles (the solver's initial state of the
/// dam break, wall particles included), the steps to `t_end` at
/// [`estimated_time_step`], and the CPU time at [`CPU_S_PER_PARTICLE_STEP`]
/// scaled by the integrator's passes. Fails on a case the solver rejects.
pub fn estimate(case: &CaseConfig) -> Result<CostEstimate, String> {
    let sim = Simulation::new(case, &Geometry::of_case(case)).map_err(|e| e.to_string())?;
    let p = sim.particles();
    let particles = p.count(kind::FLUID) + p.count(kind::WALL) + p.count(kind::GATE);
    let steps = (case.t_end / estimated_time_step(case)).ceil() as u64;
    let passes = pair_passes(case.integrator) / MEASURED_PASSES;
    Ok(CostEstimate {
        particles,
        steps,
        cpu_s: particles as f64 * steps as f64 * CPU_S_PER_PARTICLE_STEP * passes,
    })
}

/// The `--dry-run` cost table: one line per case (id, particles, steps,
/// estimated CPU time), then the count and the total. Fails on a case the
/// solver does not accept (the matrix check has already caught those).
pub fn cost_table(cases: &[Case]) -> Result<String, String> {
    let width = cases.iter().map(|c| c.id.len()).max().unwrap_or(4).max(4);
    let mut text = format!(
        "{:<width$} {:>9} {:>10} {:>11}\n",
        "case", "particles", "steps", "CPU (est.)"
    );
    let mut total = 0.0;
    for case in cases {
        let config: CaseConfig = serde_json::from_value(Value::Object(case.params.clone()))
            .map_err(|e| format!("case {}: {e}", case.id))?;
        let cost = estimate(&config).map_err(|e| format!("case {}: {e}", case.id))?;
        total += cost.cpu_s;
        let _ = writeln!(
            text,
            "{:<width$} {:>9} {:>10} {:>11}",
            case.id,
            cost.particles,
            cost.steps,
            human_duration(cost.cpu_s)
        );
    }
    let _ = writeln!(
        text,
        "{} cases, estimated CPU time {} in all (the simulations alone, from \
         particles x steps of Eq. (16) x {CPU_S_PER_PARTICLE_STEP:e} CPU s per particle-step \
         measured with `wetbed bench solver`; the wall time is about this divided by the cores)",
        cases.len(),
        human_duration(total)
    );
    Ok(text)
}

/// A duration for people: `45 s`, `12.5 min`, `3.2 h`.
pub fn human_duration(seconds: f64) -> String {
    const MINUTE: f64 = 60.0;
    const HOUR: f64 = 3600.0;
    if seconds < MINUTE {
        format!("{seconds:.0} s")
    } else if seconds < HOUR {
        format!("{:.1} min", seconds / MINUTE)
    } else {
        format!("{:.1} h", seconds / HOUR)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d38(res: u32, c0: f64) -> CaseConfig {
        CaseConfig {
            depth: 0.038,
            res,
            c0,
            t_end: 0.55,
            ..CaseConfig::default()
        }
    }

    /// Res 4 at d = 0.038 m: d0 = 9.5 mm, so the tank holds its water,
    /// 0.38 x 0.15 / 0.0095^2 = 631.6 -> 632 particles, and the channel
    /// 1.62 x 0.038 / 0.0095^2 = 682.1 -> 682: 1,314. dt = 0.3 x 1.2 x
    /// 0.0095 / (12.1 + 2.4261) = 2.3544e-4 s, so 0.55 s takes
    /// ceil(2336.1) = 2,337 steps; CPU 1314 x 2337 x 2.8e-7 = 0.8598 s.
    #[test]
    fn the_d38_res4_case_costs_what_the_hand_count_says() {
        let e = estimate(&d38(4, 12.1)).unwrap();
        assert_eq!((e.particles, e.steps), (1314, 2337));
        assert!((e.cpu_s - 1314.0 * 2337.0 * 2.8e-7).abs() < 1e-12);
    }

    /// The physical c0 takes (1484 + 2.43) / (12.1 + 2.43) = 102 times the
    /// steps; leap-frog doubles the CPU time per step.
    #[test]
    fn physical_c0_costs_a_hundred_times_more_and_leapfrog_twice() {
        let reduced = estimate(&d38(4, 12.1)).unwrap();
        let physical = estimate(&d38(4, 1484.0)).unwrap();
        let ratio = physical.steps as f64 / reduced.steps as f64;
        assert!((ratio - 102.3).abs() < 0.1, "{ratio}");
        let leapfrog = estimate(&CaseConfig {
            integrator: IntegratorKind::Leapfrog,
            ..d38(4, 12.1)
        })
        .unwrap();
        assert!((leapfrog.cpu_s - 2.0 * reduced.cpu_s).abs() < 1e-12);
    }

    /// DBC walls add their particles: the res-4 run of the open-questions
    /// matrix recorded 855 wall and 93 gate particles beside 1,268 fluid
    /// ones, whole rows; the fluid is now the tank's 632 and the 1.5915 m
    /// channel behind the 3 d0 plate, 1.5915 x 0.038 / 0.0095^2 = 670.1 ->
    /// 670: 1,302 + 855 + 93 = 2,250.
    #[test]
    fn dynamic_boundary_particles_count() {
        let dbc = CaseConfig {
            walls: wetbed_solver::WallKind::Dbc,
            ..d38(4, 12.1)
        };
        assert_eq!(estimate(&dbc).unwrap().particles, 1302 + 855 + 93);
    }

    #[test]
    fn durations_read_naturally() {
        assert_eq!(human_duration(42.0), "42 s");
        assert_eq!(human_duration(750.0), "12.5 min");
        assert_eq!(human_duration(3.0 * 3600.0), "3.0 h");
    }
}
