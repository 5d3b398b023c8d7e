//! What a case costs before it runs: the solver's own cost model, so that
//! `wetbed study --dry-run` can say what a matrix costs before it starts.
//!
//! CPU time = steps x particles x the cost of one particle in one step of
//! the case's integrator. The steps follow from Eq. (16) at the case's c0
//! and the flow's speed scale; the costs were measured (see
//! [`cpu_s_per_particle_step`]). The estimate covers the simulation and its
//! output, not the post-processing (about a second per case).

use serde::Serialize;

use crate::config::{CaseConfig, EosKind, IntegratorKind};
use crate::constants::{GRAVITY, H0_OVER_D0, TANK_DEPTH};
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::simulation::Simulation;
use crate::timestep::courant_step;

/// CPU seconds per particle and step of `integrator` with the equation of
/// state `eos`: the simulation's wall time over its particle-steps in whole
/// runs (to t = 0.55 s, the eight SPHERIC times) on one thread each, under
/// a study's default load (one case per core) on this project's 2-core
/// machine, d = 38 mm, on the cases that use each scheme. Measured at
/// 0c2149a (2026-12-24, the pair loop's flat groups; the figures before
/// were 2.5-2.9 times these, at e2ea2d0), `wetbed study` with the cases'
/// own steps and particles:
///
/// - symplectic Euler, the paper's model at c0 = 1484 m/s, CFL 0.9 (a walk
///   of the candidates and a replay a step; `paper-reproduction`): the
///   ls-dyna Morris (0.1, 0) static-h cases 0.095, 0.097, 0.101 and 0.103
///   us at res 4, 5, 6 and 10 (1,314 to 8,210 particles; res 10 ran
///   alone for its last two minutes), eq13 Morris (1, 1) dynamic h 0.095
///   us: 0.10 us. The other laws cost little more: Gruneisen 0.103 (ls-dyna
///   (0.1, 0), static h) and 0.100 us (eq13 (1, 1), dynamic h), the linear
///   polynomial 0.097 us, all at res 4: 0.005 us more for Gruneisen,
///   nothing for the polynomial;
/// - the predictor-corrector, the modern preset (two fused walks;
///   `open-questions --filter preset=modern`): 0.197, 0.199 and 0.260 us at
///   res 4, 6 and 10 (2,250 to 10,496 particles, wall particles counted;
///   res 10 alone for most of its run): 0.215 us, which puts the three
///   cases' estimates (at the steps Eq. (16) predicts, 3 % more than they
///   took) 13 % and 12 % over and 14 % under (the preset's Tait is in this
///   figure);
/// - leap-frog, the modern models at CFL 0.2 (a walk and three replays):
///   0.196 us at res 6 (two runs side by side): the predictor-corrector's
///   0.215 us.
///
/// One case alone (`--jobs 1`) runs up to some 15 % under the estimate.
pub fn cpu_s_per_particle_step(integrator: IntegratorKind, eos: EosKind) -> f64 {
    let scheme = match integrator {
        IntegratorKind::SymplecticEuler => 1.0e-7,
        IntegratorKind::Leapfrog | IntegratorKind::PredictorCorrector => 2.15e-7,
    };
    let equation_of_state = match eos {
        EosKind::Gruneisen => 0.05e-7,
        EosKind::LinearPolynomial | EosKind::Morris | EosKind::Tait => 0.0,
    };
    scheme + equation_of_state
}

/// Bytes per particle of the checkpoint (its format's own constant, tested
/// against a written checkpoint).
pub use crate::simulation::checkpoint::BYTES_PER_PARTICLE as CHECKPOINT_BYTES_PER_PARTICLE;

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
/// with h, c and |v| of each particle: the modern d = 38 mm res-10 run took
/// 7,798 steps to 0.55 s against 8,048 estimated (3 % fewer; at the preset's CFL 0.4).
pub fn estimated_time_step(case: &CaseConfig) -> f64 {
    courant_step(
        case.cfl,
        H0_OVER_D0 * case.d0(),
        case.c0,
        flow_speed_scale(),
    )
}

/// CPU seconds of `steps` steps of `particles` particles with `integrator`
/// and `eos`.
pub fn cpu_s(particles: usize, steps: u64, integrator: IntegratorKind, eos: EosKind) -> f64 {
    steps as f64 * particles as f64 * cpu_s_per_particle_step(integrator, eos)
}

/// The cost of `case` on the dam break: its particles (the solver's
/// initial state, wall particles included: they take part in the pair
/// loop), the steps to `t_end` at [`estimated_time_step`], and the CPU
/// time by [`cpu_s`]. Fails on a case the solver rejects.
pub fn estimate(case: &CaseConfig) -> Result<CostEstimate, SolverError> {
    let sim = Simulation::new(case, &Geometry::of_case(case))?;
    let particles = sim.particles().len();
    let steps = (case.t_end / estimated_time_step(case)).ceil() as u64;
    Ok(CostEstimate {
        particles,
        steps,
        cpu_s: cpu_s(particles, steps, case.integrator, case.eos),
    })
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
    /// ceil(2336.1) = 2,337 steps.
    #[test]
    fn the_d38_res4_case_costs_what_the_hand_count_says() {
        let e = estimate(&d38(4, 12.1)).unwrap();
        assert_eq!((e.particles, e.steps), (1314, 2337));
        // Symplectic Euler with Gruneisen (the default): 1.0e-7 + 0.05e-7 s
        // per particle-step.
        assert!(
            (e.cpu_s - 1314.0 * 2337.0 * 1.05e-7).abs() < 1e-9,
            "{}",
            e.cpu_s
        );
    }

    /// The physical c0 takes (1484 + 2.43) / (12.1 + 2.43) = 102 times the
    /// steps; a particle-step with Gruneisen costs 2.2e-7 s with leap-frog
    /// and with the predictor-corrector, and 0.05e-7 s less with Morris.
    #[test]
    fn physical_c0_costs_a_hundred_times_more_steps() {
        let reduced = estimate(&d38(4, 12.1)).unwrap();
        let physical = estimate(&d38(4, 1484.0)).unwrap();
        let ratio = physical.steps as f64 / reduced.steps as f64;
        assert!((ratio - 102.3).abs() < 0.1, "{ratio}");
        let leapfrog = estimate(&CaseConfig {
            integrator: IntegratorKind::Leapfrog,
            ..d38(4, 12.1)
        })
        .unwrap();
        assert!((leapfrog.cpu_s - 1314.0 * 2337.0 * 2.2e-7).abs() < 1e-9);
        let predictor_corrector = estimate(&CaseConfig {
            integrator: IntegratorKind::PredictorCorrector,
            ..d38(4, 12.1)
        })
        .unwrap();
        assert!((predictor_corrector.cpu_s - 1314.0 * 2337.0 * 2.2e-7).abs() < 1e-9);
        let morris = estimate(&CaseConfig {
            eos: EosKind::Morris,
            ..d38(4, 12.1)
        })
        .unwrap();
        assert!((morris.cpu_s - 1314.0 * 2337.0 * 1.0e-7).abs() < 1e-9);
    }

    /// DBC walls add their particles: the fluid is the tank's 632 and the
    /// 1.5915 m channel behind the 3 d0 plate, 1.5915 x 0.038 / 0.0095^2 =
    /// 670.1 -> 670, with 855 wall and 93 gate particles: 2,250.
    #[test]
    fn dynamic_boundary_particles_count() {
        let dbc = CaseConfig {
            walls: crate::WallKind::Dbc,
            ..d38(4, 12.1)
        };
        assert_eq!(estimate(&dbc).unwrap().particles, 1302 + 855 + 93);
    }
}
