//! What a case costs before it runs: the solver's own cost model, so that
//! `wetbed study --dry-run` can say what a matrix costs before it starts.
//!
//! CPU time = steps x particles x the cost of one particle in one step of
//! the case's integrator (one walk of the neighbour candidates and the
//! replays of its pairs by the step's other passes). The steps follow from
//! Eq. (16) at the case's c0 and the flow's speed scale; the costs were
//! measured (see [`CPU_S_PER_PARTICLE_REPLAY`]). The estimate covers the simulation and its output, not
//! the post-processing (about a second per case).

use serde::Serialize;

use crate::config::{CaseConfig, IntegratorKind};
use crate::constants::{GRAVITY, H0_OVER_D0, TANK_DEPTH};
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::simulation::Simulation;
use crate::timestep::courant_step;

/// Passes of the pair loop per step of `integrator`: symplectic Euler
/// runs continuity then momentum (2), leap-frog both twice (4), the
/// predictor-corrector both at once twice (2).
pub fn passes_per_step(integrator: IntegratorKind) -> u32 {
    match integrator {
        IntegratorKind::SymplecticEuler => 2,
        IntegratorKind::Leapfrog => 4,
        IntegratorKind::PredictorCorrector => 2,
    }
}

/// Walks of the neighbour candidates per step of `integrator`: one per set
/// of positions a step evaluates (the predictor-corrector evaluates two,
/// the others one); the other passes replay the pairs of the walk.
pub fn walks_per_step(integrator: IntegratorKind) -> u32 {
    match integrator {
        IntegratorKind::PredictorCorrector => 2,
        IntegratorKind::SymplecticEuler | IntegratorKind::Leapfrog => 1,
    }
}

/// CPU seconds per particle of the step's first pass, the one that walks
/// the neighbour list's candidates and evaluates the kernel, with the rest
/// of the step's work (EOS, walls, kicks, checks, list checks and rebuilds,
/// output).
pub const CPU_S_PER_PARTICLE_WALK: f64 = 2.9e-7;

/// CPU seconds per particle of each further pass, which replays the pairs
/// of the first.
///
/// Both constants fit `wetbed run --threads 1` CPU times (user + system)
/// on this project's 2-core machine (while loaded by another build), d =
/// 38 mm: the paper's model at c0 = 1484 m/s, CFL 0.9, to 0.02 s
/// (symplectic Euler, 2 passes: 0.392, 0.430 and 0.425 us per
/// particle-step at res 4, 6 and 10, 1,314 to 8,210 particles) and the
/// modern preset to 0.1 s (leap-frog, 4 passes: 0.635, 0.673 and 0.729 us,
/// 2,250 to 10,496 particles): walk + replay = 0.42 us, walk + 3 replays =
/// 0.68 us. A fixed cost per step fitted beside them came out at -52 us,
/// i.e. none that the data can see.
pub const CPU_S_PER_PARTICLE_REPLAY: f64 = 1.3e-7;

/// CPU seconds per particle and step of `integrator`: its
/// [`walks_per_step`] walks and the rest of its [`passes_per_step`] as
/// replays (a fused walk of both rates costs a walk: measured 0.30 us
/// against 0.29).
pub fn cpu_s_per_particle_step(integrator: IntegratorKind) -> f64 {
    let walks = walks_per_step(integrator);
    let replays = passes_per_step(integrator) - walks;
    f64::from(walks) * CPU_S_PER_PARTICLE_WALK + f64::from(replays) * CPU_S_PER_PARTICLE_REPLAY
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
/// 15,593 steps to 0.55 s against 16,096 estimated (3 % fewer).
pub fn estimated_time_step(case: &CaseConfig) -> f64 {
    courant_step(
        case.cfl,
        H0_OVER_D0 * case.d0(),
        case.c0,
        flow_speed_scale(),
    )
}

/// CPU seconds of `steps` steps of `particles` particles with `integrator`.
pub fn cpu_s(particles: usize, steps: u64, integrator: IntegratorKind) -> f64 {
    steps as f64 * particles as f64 * cpu_s_per_particle_step(integrator)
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
        cpu_s: cpu_s(particles, steps, case.integrator),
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
        // Symplectic Euler: a walk and a replay, 2.9e-7 + 1.3e-7 = 4.2e-7 s.
        assert!(
            (e.cpu_s - 1314.0 * 2337.0 * 4.2e-7).abs() < 1e-9,
            "{}",
            e.cpu_s
        );
    }

    /// The physical c0 takes (1484 + 2.43) / (12.1 + 2.43) = 102 times the
    /// steps; leap-frog's step is a walk and three replays, 2.9e-7 + 3 x
    /// 1.3e-7 = 6.8e-7 s per particle.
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
        assert!((leapfrog.cpu_s - 1314.0 * 2337.0 * 6.8e-7).abs() < 1e-9);
        // The predictor-corrector walks twice: 2 x 2.9e-7 = 5.8e-7 s.
        let predictor_corrector = estimate(&CaseConfig {
            integrator: IntegratorKind::PredictorCorrector,
            ..d38(4, 12.1)
        })
        .unwrap();
        assert!((predictor_corrector.cpu_s - 1314.0 * 2337.0 * 5.8e-7).abs() < 1e-9);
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
