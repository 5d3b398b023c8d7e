//! Stage timers and pair counters of a simulation (what `wetbed bench solver` prints).

use std::time::Instant;

use serde::Serialize;

/// Accumulated wall time per stage and work counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Counters {
    /// Staleness checks of the neighbour list, and its rebuilds (cell sort and list), s.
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
    /// Output: probe samples, dumps, run.json and checkpoints, s (timed by
    /// [`crate::run_case`] only; 0 for a bare [`crate::Simulation`]).
    pub output_s: f64,
    /// Neighbour-list builds (each with a cell sort).
    pub neighbour_builds: u64,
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
            + self.output_s
    }
}

/// The counters accumulated between two snapshots (`after - before`).
impl std::ops::Sub for Counters {
    type Output = Counters;
    fn sub(self, before: Counters) -> Counters {
        Counters {
            neighbour_search_s: self.neighbour_search_s - before.neighbour_search_s,
            eos_s: self.eos_s - before.eos_s,
            pair_loop_s: self.pair_loop_s - before.pair_loop_s,
            walls_s: self.walls_s - before.walls_s,
            integration_s: self.integration_s - before.integration_s,
            checks_s: self.checks_s - before.checks_s,
            output_s: self.output_s - before.output_s,
            neighbour_builds: self.neighbour_builds - before.neighbour_builds,
            evaluations: self.evaluations - before.evaluations,
            pairs: self.pairs - before.pairs,
            particle_evaluations: self.particle_evaluations - before.particle_evaluations,
        }
    }
}

/// Adds the time since `start` to `slot` and returns now (to chain stages).
#[inline]
pub(crate) fn lap(slot: &mut f64, start: Instant) -> Instant {
    let now = Instant::now();
    *slot += (now - start).as_secs_f64();
    now
}
