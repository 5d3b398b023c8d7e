//! The tank of SPHERIC Test 5 that every wetbed file is laid out in: the
//! solver builds its walls and water from these numbers, the reference
//! profiles are given in the same coordinates, and a run's files state
//! positions in them. One definition, so the two sides cannot drift apart.

/// Gravitational acceleration g, m/s^2 (acting in -y).
pub const GRAVITY: f64 = 9.81;

/// Tank length L_TL, m: the gate stands at x = TANK_LENGTH from the
/// upstream wall.
pub const TANK_LENGTH: f64 = 0.38;

/// Water depth in the tank at rest, H, m.
pub const TANK_DEPTH: f64 = 0.15;

/// Density of the water at rest, rho0, kg/m^3.
pub const WATER_DENSITY: f64 = 1000.0;
