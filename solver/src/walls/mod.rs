//! Wall models (SPEC section 4): one trait, one file per model.
//!
//! The first model is the paper's penalty node-to-surface contact
//! ([`PenaltyContact`]); dynamic boundary particles (issue 6) will be a
//! second implementation that adds wall particles to the pair loop and
//! prescribes their motion instead of pushing fluid particles.

mod penalty;

pub use penalty::PenaltyContact;

use crate::geometry::{Gate, WallLine};
use crate::particles::Particles;

/// A wall model: how the walls and the gate act on the fluid.
pub trait WallModel: Send + Sync {
    /// The model's name as in the case (`penalty`, `dbc`).
    fn name(&self) -> &'static str;

    /// Acceleration the walls exert at time t on a fluid particle at
    /// position `x` moving with velocity `v`, m/s^2.
    fn acceleration(&self, t: f64, x: [f64; 2], v: [f64; 2]) -> [f64; 2];

    /// Why a particle that moved from `from` to `to` during the step ending
    /// at time t went through a wall, or `None`.
    fn crossing(&self, t: f64, from: [f64; 2], to: [f64; 2]) -> Option<String>;

    /// Sets the prescribed state of wall particles at time t (models
    /// without wall particles do nothing).
    fn prescribe(&self, _t: f64, _particles: &mut Particles) {}

    /// The fixed walls (run.json `walls`).
    fn fixed_walls(&self) -> &[WallLine];

    /// The gate (run.json `gate`).
    fn gate(&self) -> Option<&Gate>;
}
