//! Stage timers and pair counters of a simulation (what `wetbed bench solver` prints).

use std::time::Instant;

use serde::Serialize;

/// Accumulated wall time per stage and work counts.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Counters {
    /// Sorting by cell and building the cell ranges, s.
    pub neighbour_search_s: f64,
    /// Equation of state and packing the pair data, s.
    pub eos_s: f64,
    /// The pair loop, s.
    pub pair_loop_s: f64,
    /// Walls, gravity and the rates of Eq. (1) and (17), s.
    pub walls_s: f64,
    /// Time-step choice, kicks and drifts, s.
    pub integration_s: f64,
    /// Blow-up checks, s.
    pub checks_s: f64,
    /// Rate evaluations (pair loops run).
    pub evaluations: u64,
    /// Ordered pair evaluations (i, j) with r_ij < 2 hbar.
    pub pairs: u64,
    /// Particle-evaluations (particles x evaluations), for the mean neighbour count.
    pub particle_evaluations: u64,
}

impl Counters {
    /// Sum of all stage timers, s.
    pub fn total_s(&self) -> f64 {
        self.neighbour_search_s
            + self.eos_s
            + self.pair_loop_s
            + self.walls_s
            + self.integration_s
            + self.checks_s
    }
}

/// Adds the time since `start` to `slot` and returns now (to chain stages).
#[inline]
pub(crate) fn lap(slot: &mut f64, start: Instant) -> Instant {
    let now = Instant::now();
    *slot += (now - start).as_secs_f64();
    now
}
