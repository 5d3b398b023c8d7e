//! Physical and geometric constants of the case (docs/model.md §1), SI units.

/// Gravitational acceleration g, m/s^2 (acting in -y).
pub use wetbed_io::dam_break::GRAVITY;
/// Reference density of water rho0, kg/m^3.
pub use wetbed_io::dam_break::WATER_DENSITY as RHO0;
/// Number of space dimensions.
pub const DIM: usize = 2;

/// Tank water depth L_TD = H, m.
pub use wetbed_io::dam_break::TANK_DEPTH;
/// Tank length L_TL, m: the gate stands at x = TANK_LENGTH.
pub use wetbed_io::dam_break::TANK_LENGTH;
/// Channel length L_CL behind the gate, m (shortened from the experiment's 9.55 m).
pub const CHANNEL_LENGTH: f64 = 1.62;
/// Domain length, m: the end wall stands at x = DOMAIN_LENGTH.
pub const DOMAIN_LENGTH: f64 = TANK_LENGTH + CHANNEL_LENGTH;
/// Height of the side walls and of the gate's upper edge, m.
pub const WALL_HEIGHT: f64 = 0.30;
/// Gate lifting speed, m/s (its lower edge is at y = GATE_SPEED t).
pub const GATE_SPEED: f64 = 1.5;
/// A particle above this height has left the domain, m (splashes stay far below).
pub const DOMAIN_TOP: f64 = 1.0;

/// Initial smoothing length over particle spacing, h0 = 1.2 d0 (paper section 2.1).
pub const H0_OVER_D0: f64 = 1.2;
/// Clamp of the dynamic smoothing length, in units of h0: [H_MIN, H_MAX] (paper section 2.1).
pub const H_MIN: f64 = 0.5;
/// Upper clamp of the dynamic smoothing length, in units of h0.
pub const H_MAX: f64 = 1.5;
