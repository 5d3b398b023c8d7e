//! What the integrators do between two rate evaluations: the kicks of
//! density, smoothing length and velocity, the drift of the positions, and
//! the checks after a step (domain, density bound, finite state).

use std::time::Instant;

use rayon::prelude::*;

use super::Simulation;
use crate::constants::RHO0;
use crate::error::SolverError;
use crate::particles::kind;
use crate::tasks::{MODEL_MIN_LEN, STREAM_MIN_LEN};

impl Simulation {
    /// Density advances by dt with the continuity rates.
    pub(crate) fn kick_density(&mut self, dt: f64) {
        let start = Instant::now();
        let (p, r) = (&mut self.particles, &self.rates);
        (&mut p.rho[..], &r.drho[..], &p.kind[..])
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .for_each(|(rho, drho, &which)| {
                *rho += dt * drho;
                if which != kind::FLUID {
                    // A wall particle below rho0 would pull the fluid in
                    // (negative pressure): DualSPHysics clamps it so too.
                    *rho = rho.max(RHO0);
                }
            });
        self.counters.integration_s += start.elapsed().as_secs_f64();
    }

    /// The smoothing length advances by dt with the rate of Eq. (17) from
    /// the last continuity pass, then is clamped (nothing when static).
    /// Integrators call it after the momentum pass of the same positions, so
    /// that both passes see one h and the second replays the first's pairs.
    pub(crate) fn kick_smoothing(&mut self, dt: f64) {
        if self.smoothing.mode == crate::config::SmoothingMode::Static {
            return;
        }
        let start = Instant::now();
        let (p, r, smoothing) = (&mut self.particles, &self.rates, self.smoothing);
        (&mut p.h[..], &r.dh[..], &p.kind[..])
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .filter(|(_, _, which)| **which == kind::FLUID)
            .for_each(|(h, dh, _)| *h = smoothing.clamp(*h + dt * dh));
        self.cache.invalidate();
        self.counters.integration_s += start.elapsed().as_secs_f64();
    }

    /// Velocity advances by dt with the momentum rates.
    pub(crate) fn kick_velocity(&mut self, dt: f64) {
        let start = Instant::now();
        let (p, r) = (&mut self.particles, &self.rates);
        (
            &mut p.vx[..],
            &mut p.vy[..],
            &r.ax[..],
            &r.ay[..],
            &p.kind[..],
        )
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .filter(|(.., which)| **which == kind::FLUID)
            .for_each(|(vx, vy, ax, ay, _)| {
                *vx += dt * ax;
                *vy += dt * ay;
            });
        self.counters.integration_s += start.elapsed().as_secs_f64();
    }

    /// Positions advance by dt with the current velocities (the old ones are
    /// kept for the wall-crossing check), from the step's start time to its
    /// end; particles with a prescribed motion (DBC gate) are then put where
    /// the walls prescribe them at the end time, so that the passes after
    /// the drift see the state the next step starts from and their pairs
    /// can be replayed by it.
    pub(crate) fn drift(&mut self, dt: f64) {
        self.drift_to(dt, self.time + dt, true);
    }

    /// [`Simulation::drift`] by dt to time `end` (prescribed particles are
    /// put where they are then); `from_step_start` false keeps the
    /// positions the step started from for the wall-crossing check (a
    /// step's second drift).
    pub(crate) fn drift_to(&mut self, dt: f64, end: f64, from_step_start: bool) {
        let start = Instant::now();
        self.cache.invalidate();
        let p = &mut self.particles;
        (
            &mut p.x[..],
            &mut p.y[..],
            &mut p.x_prev[..],
            &mut p.y_prev[..],
            &p.vx[..],
            &p.vy[..],
        )
            .into_par_iter()
            .with_min_len(STREAM_MIN_LEN)
            .for_each(|(x, y, xp, yp, vx, vy)| {
                if from_step_start {
                    (*xp, *yp) = (*x, *y);
                }
                *x += dt * vx;
                *y += dt * vy;
            });
        self.walls.prescribe(end, p);
        self.prescribed_at = end;
        self.counters.integration_s += start.elapsed().as_secs_f64();
    }

    /// Keeps the velocities, densities and smoothing lengths of the step's
    /// start for [`Simulation::correct_from_step_start`], in the particles'
    /// order (a sort in between reorders them too, see
    /// [`Simulation::update_neighbours`]).
    pub(crate) fn save_step_start(&mut self) {
        let start = Instant::now();
        let (p, saved) = (&self.particles, &mut self.step_start);
        saved
            .fields_mut()
            .into_par_iter()
            .zip([&p.vx, &p.vy, &p.rho, &p.h])
            .for_each(|(to, from)| to.clone_from(from));
        self.counters.integration_s += start.elapsed().as_secs_f64();
    }

    /// The corrector of the symplectic predictor-corrector (docs/model.md
    /// §2.7) from the rates of the step's midpoint: v and h start again from
    /// the step's start and advance by dt, rho by
    /// [`symplectic_density`].
    pub(crate) fn correct_from_step_start(&mut self, dt: f64) {
        let start = Instant::now();
        let (p, r, saved) = (&mut self.particles, &self.rates, &self.step_start);
        let fields = (&mut p.vx[..], &mut p.vy[..], &mut p.rho[..], &mut p.h[..]);
        fields
            .into_par_iter()
            .zip(&p.kind[..])
            .enumerate()
            .with_min_len(STREAM_MIN_LEN)
            .for_each(|(i, ((vx, vy, rho, h), &which))| {
                *rho = symplectic_density(saved.rho[i], *rho, r.drho[i], dt);
                if which != kind::FLUID {
                    // As in the density kick: walls never pull the fluid in.
                    *rho = rho.max(RHO0);
                    return;
                }
                *vx = saved.vx[i] + dt * r.ax[i];
                *vy = saved.vy[i] + dt * r.ay[i];
                *h = saved.h[i];
            });
        self.step_start.clear();
        self.counters.integration_s += start.elapsed().as_secs_f64();
        self.kick_smoothing(dt);
    }

    /// The blow-up checks: finite state, inside the domain, density within
    /// the bound, no particle through the gate. The first failing particle
    /// in memory order is reported.
    pub(super) fn check(&mut self) -> Result<(), SolverError> {
        let start = Instant::now();
        let n = self.particles.len();
        // find_map_first over chunks, a plain search within each: the
        // lowest failing index whatever the thread split, without rayon's
        // per-item test of whether an earlier item has already failed. A
        // chunk is searched only when a screen without branches flags one
        // of its particles: nearly every step none is (the search's tests
        // branch on every value, and the walls' crossing test is a virtual
        // call a particle).
        let gate_x = self.walls.gate().map(|g| g.x);
        let failure = (0..n.div_ceil(MODEL_MIN_LEN))
            .into_par_iter()
            .find_map_first(|chunk| {
                let particles = chunk * MODEL_MIN_LEN..((chunk + 1) * MODEL_MIN_LEN).min(n);
                let flagged = particles
                    .clone()
                    .fold(false, |any, i| any | self.may_fail(i, gate_x));
                if !flagged {
                    return None;
                }
                particles
                    .into_iter()
                    .find_map(|i| self.failure_of(i, gate_x).map(|why| (i, why)))
            });
        self.counters.checks_s += start.elapsed().as_secs_f64();
        match failure {
            None => Ok(()),
            Some((i, cause)) => Err(SolverError::BlowUp {
                step: self.steps,
                time: self.time,
                particle: self.particles.id[i],
                cause,
            }),
        }
    }

    /// The blow-up tests of particle i, each without a branch; for the
    /// walls' crossing only its necessary part, a path that changes sides
    /// of the gate's plane at `gate_x` (`WallModel::crossing` reports only
    /// such paths).
    #[inline(always)]
    fn screen(&self, i: usize, gate_x: Option<f64>) -> Screen {
        let p = &self.particles;
        let [x0, x1, y0, y1] = self.domain;
        let (x, y) = (p.x[i], p.y[i]);
        let state = [x, y, p.vx[i], p.vy[i], p.rho[i], p.h[i]];
        let fluid = p.kind[i] == kind::FLUID;
        let plane = gate_x.unwrap_or(f64::NAN);
        Screen {
            non_finite: !state.iter().fold(true, |all, v| all & v.is_finite()),
            left_domain: fluid & ((x < x0) | (x > x1) | (y < y0) | (y > y1)),
            off_density: (p.rho[i] / RHO0 - 1.0).abs() > self.density_bound,
            // With no gate the product is NaN and the compare false.
            changes_side: fluid & ((p.x_prev[i] - plane) * (x - plane) < 0.0),
        }
    }

    /// False only when particle i passes the blow-up checks
    /// ([`Simulation::failure_of`] is `None`), without a branch.
    #[inline(always)]
    pub(super) fn may_fail(&self, i: usize, gate_x: Option<f64>) -> bool {
        let t = self.screen(i, gate_x);
        t.non_finite | t.left_domain | t.off_density | t.changes_side
    }

    /// Why particle i fails the blow-up checks, or `None`: the first of
    /// its [`Screen`]'s tests that holds, and for a path through the gate's
    /// plane the walls' own crossing test.
    pub(super) fn failure_of(&self, i: usize, gate_x: Option<f64>) -> Option<String> {
        let p = &self.particles;
        let t = self.screen(i, gate_x);
        let [x0, x1, y0, y1] = self.domain;
        if t.non_finite {
            let state = [p.x[i], p.y[i], p.vx[i], p.vy[i], p.rho[i], p.h[i]];
            return Some(format!(
                "non-finite state (x, y, vx, vy, rho, h) = {state:?}"
            ));
        }
        if t.left_domain {
            return Some(format!(
                "left the domain [{x0}, {x1}] x [{y0}, {y1}] m at ({:.5}, {:.5})",
                p.x[i], p.y[i]
            ));
        }
        if t.off_density {
            return Some(format!(
                "density {:.2} kg/m^3 is off rho0 by more than the bound {} ({:+.3})",
                p.rho[i],
                self.density_bound,
                p.rho[i] / RHO0 - 1.0
            ));
        }
        if !t.changes_side {
            return None;
        }
        self.walls
            .crossing(self.time, [p.x_prev[i], p.y_prev[i]], [p.x[i], p.y[i]])
    }
}

/// The blow-up tests of one particle ([`Simulation::check`]): one
/// computation for the check's screen and for its messages.
#[derive(Debug, Clone, Copy)]
struct Screen {
    /// A position, velocity, density or h is NaN or infinite.
    non_finite: bool,
    /// A fluid particle outside the domain.
    left_domain: bool,
    /// |rho / rho0 - 1| over the case's bound.
    off_density: bool,
    /// A fluid particle's step changed sides of the gate's plane.
    changes_side: bool,
}

/// The corrector's density of the symplectic scheme (DualSPHysics'
/// `ComputeSymplecticCorr`; docs/model.md §2.7): rho_{n+1} = rho_n (2 -
/// eps) / (2 + eps) with eps = -(drho/dt / rho)_{n+1/2} dt, kg/m^3, from the
/// step's start density `rho_start`, the midpoint density `rho_half` and
/// its rate `drho_half`. To second order in dt it is the midpoint rule
/// rho_n + dt (drho/dt)_{n+1/2} (rho_n / rho_{n+1/2} = 1 + eps/2 + O(dt^2)).
#[inline]
pub fn symplectic_density(rho_start: f64, rho_half: f64, drho_half: f64, dt: f64) -> f64 {
    let eps = -(drho_half / rho_half) * dt;
    rho_start * (2.0 - eps) / (2.0 + eps)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rho_n = 1000, rho_half = 1001, drho = 2002 kg/(m^3 s), dt = 1e-3 s:
    /// eps = -(2002 / 1001) 1e-3 = -0.002, so rho = 1000 (2.002 / 1.998)
    /// = 1002.002002002002 kg/m^3 (midpoint rule: 1000 + 2.002 = 1002.002).
    #[test]
    fn symplectic_density_by_hand() {
        let rho = symplectic_density(1000.0, 1001.0, 2002.0, 1e-3);
        assert!((rho - 1_002.002_002_002_002).abs() < 1e-9, "{rho}");
        assert_eq!(symplectic_density(1000.0, 1001.0, 0.0, 1e-3), 1000.0);
    }
}
