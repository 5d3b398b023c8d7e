//! Second-order symplectic predictor-corrector, DualSPHysics' default
//! ("Symplectic", Leimkuhler et al. 1996; Crespo et al. 2015).

use super::Integrator;
use crate::simulation::Simulation;

/// The predictor-corrector of DualSPHysics (docs/model.md §2.7): both rates
/// of a state come from ONE pass of the pair loop, so a step costs two
/// passes where [`super::Leapfrog`] costs four.
///
/// Predictor, with the rates of step n: x, v, rho and h advance by dt/2.
/// Corrector, with the rates of that midpoint: v and h advance by dt from
/// step n, rho by `symplectic_density` from step n, and x by dt/2 from the
/// midpoint with the new v (so x_{n+1} = x_n + dt (v_n + v_{n+1})/2).
#[derive(Debug, Clone, Copy, Default)]
pub struct PredictorCorrector;

impl Integrator for PredictorCorrector {
    fn advance(&self, sim: &mut Simulation, dt: f64) {
        let t = sim.time();
        let half = 0.5 * dt;
        sim.save_step_start();
        sim.all_rates(t);
        // The predictor's positions move with v_n: drift before the kicks.
        sim.drift_to(half, t + half, true);
        sim.kick_density(half);
        sim.kick_velocity(half);
        sim.kick_smoothing(half);
        sim.update_neighbours();
        sim.all_rates(t + half);
        sim.correct_from_step_start(dt);
        sim.drift_to(half, t + dt, false);
    }
}
