//! First-order symplectic Euler, the paper's scheme.

use super::Integrator;
use crate::simulation::Simulation;

/// Symplectic Euler (docs/model.md §2): rho and h advanced with the rates at
/// step n, v with the forces of step n (evaluated with the new pressure),
/// then x with the new v. Two passes of the pair loop per step; the second
/// replays the pairs of the first (h is advanced after it).
#[derive(Debug, Clone, Copy, Default)]
pub struct SymplecticEuler;

impl Integrator for SymplecticEuler {
    fn advance(&self, sim: &mut Simulation, dt: f64) {
        let t = sim.time();
        sim.continuity_rates();
        sim.kick_density(dt);
        sim.momentum_rates(t);
        sim.kick_velocity(dt);
        sim.kick_smoothing(dt);
        sim.drift(dt);
    }
}
