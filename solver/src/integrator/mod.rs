//! Time integration (docs/model.md §2): one trait, one file per scheme.
//!
//! The schemes are built from the simulation's stages: the continuity pass
//! and the density kick (rho, h), the momentum pass and the velocity kick
//! (v), and the drift (x). The density is always kicked before the
//! velocity that uses its pressure: that makes the acoustic (rho, v)
//! coupling symplectic, as the (x, v) one is, and is the order of an
//! explicit FE/SPH cycle such as LS-DYNA's (density rate, pressure, forces).

mod leapfrog;
mod predictor_corrector;
mod symplectic_euler;

pub use leapfrog::Leapfrog;
pub use predictor_corrector::PredictorCorrector;
pub use symplectic_euler::SymplecticEuler;

use crate::config::IntegratorKind;
use crate::simulation::Simulation;

/// A time-integration scheme: advances a simulation by one step of dt.
pub trait Integrator: Send + Sync {
    /// Advances positions, velocities, densities and smoothing lengths by
    /// dt from the simulation's time. On entry the particles are sorted for
    /// the current positions.
    fn advance(&self, sim: &mut Simulation, dt: f64);
}

/// The integrator a case asks for.
pub fn from_kind(kind: IntegratorKind) -> Box<dyn Integrator> {
    match kind {
        IntegratorKind::SymplecticEuler => Box::new(SymplecticEuler),
        IntegratorKind::Leapfrog => Box::new(Leapfrog),
        IntegratorKind::PredictorCorrector => Box::new(PredictorCorrector),
    }
}
