//! Second-order leap-frog (Strang composition of symplectic Euler and its adjoint).

use super::Integrator;
use crate::simulation::Simulation;

/// Leap-frog: rho(dt/2), v(dt/2), x(dt), v(dt/2), rho(dt/2), a symmetric
/// composition of symplectic Euler with its adjoint, hence second order
/// (velocity Verlet with the density as a second "position"). Four passes
/// of the pair loop per step, twice the cost of [`super::SymplecticEuler`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Leapfrog;

impl Integrator for Leapfrog {
    fn advance(&self, sim: &mut Simulation, dt: f64) {
        let t = sim.time();
        let half = 0.5 * dt;
        sim.continuity_rates();
        sim.kick_density(half);
        sim.momentum_rates(t);
        sim.kick_velocity(half);
        sim.kick_smoothing(half);
        sim.drift(dt);
        sim.update_neighbours();
        sim.momentum_rates(t + dt);
        sim.kick_velocity(half);
        sim.continuity_rates();
        sim.kick_density(half);
        sim.kick_smoothing(half);
    }
}
