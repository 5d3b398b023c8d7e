//! Wall models (docs/model.md §4): one trait, one file per model.
//!
//! The first model is the paper's penalty node-to-surface contact
//! ([`PenaltyContact`]); the second, dynamic boundary particles
//! ([`DynamicBoundary`], Crespo et al. 2007), adds wall particles to the
//! pair loop and prescribes their motion instead of pushing fluid particles.

mod dbc;
mod penalty;

pub use dbc::{DynamicBoundary, wall_layers_for};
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

    /// [`WallModel::acceleration`] at time t of the `ax.len()` particles of
    /// `p` from index `first` on, into `ax` and `ay` (the same bits as one
    /// call per particle). A model overrides it to do once per call what
    /// does not depend on the particle (the gate's position at t).
    fn accelerations(&self, t: f64, p: &Particles, first: usize, ax: &mut [f64], ay: &mut [f64]) {
        fill_accelerations(first, ax, ay, |i| {
            self.acceleration(t, [p.x[i], p.y[i]], [p.vx[i], p.vy[i]])
        });
    }

    /// Why a particle that moved from `from` to `to` during the step ending
    /// at time t went through a wall, or `None`. Only a path that changes
    /// sides of the gate's plane can have (both models: [`through_gate`]):
    /// the blow-up check asks only for those.
    fn crossing(&self, t: f64, from: [f64; 2], to: [f64; 2]) -> Option<String>;

    /// Sets the prescribed state of wall particles at time t (models
    /// without wall particles do nothing) and returns true when that moved
    /// a particle (the pairs recorded for the old positions are then stale).
    fn prescribe(&self, _t: f64, _particles: &mut Particles) -> bool {
        false
    }

    /// The fixed walls (run.json `walls`).
    fn fixed_walls(&self) -> &[WallLine];

    /// The gate (run.json `gate`).
    fn gate(&self) -> Option<&Gate>;
}

/// Writes `acceleration(i)` into `ax` and `ay` for the `ax.len()`
/// particles from index `first` on: the loop of every
/// [`WallModel::accelerations`].
#[inline]
pub(crate) fn fill_accelerations(
    first: usize,
    ax: &mut [f64],
    ay: &mut [f64],
    acceleration: impl Fn(usize) -> [f64; 2],
) {
    for (k, (ax, ay)) in ax.iter_mut().zip(ay).enumerate() {
        [*ax, *ay] = acceleration(first + k);
    }
}

/// Why a particle that moved from `from` to `to` in the step ending at time
/// t went through the gate's plane `x` below its upper edge and above its
/// lower edge, or `None`: both wall models catch a leak through the gate so.
pub fn through_gate(g: &Gate, t: f64, from: [f64; 2], to: [f64; 2]) -> Option<String> {
    let (s0, s1) = (from[0] - g.x, to[0] - g.x);
    if s0 * s1 >= 0.0 || s0 == s1 {
        return None;
    }
    // Height where the path crosses the plate's plane.
    let y = from[1] + (to[1] - from[1]) * s0 / (s0 - s1);
    (y > g.bottom(t) && y < g.y_top).then(|| {
        format!(
            "went through the gate at y = {y:.4} m (its lower edge is at {:.4} m)",
            g.bottom(t)
        )
    })
}
