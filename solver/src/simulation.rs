//! The simulation: the particle state and the step that advances it.

pub mod checkpoint;
mod kicks;

use std::time::Instant;

use rayon::prelude::*;

use crate::config::{CaseConfig, DiffusionKind, KernelKind, MomentumForm, WallKind};
use crate::constants::{GRAVITY, H0_OVER_D0, RHO0};
use crate::counters::{Counters, lap};
use crate::diffusion::{DensityDiffusion, Fourtakas, Molteni, NoDiffusion};
use crate::eos::{self, EquationOfState};
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::integrator::{self, Integrator};
use crate::kernel::{CubicSpline, Kernel, WendlandC2};
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::{Particles, kind, permute_fields};
use crate::rates::{
    Continuity, ContinuityAndMomentum, DivergenceSums, ForceSums, Momentum, PairCache, PairData,
    PressureSplit, acceleration, density_rate, pair_sums,
};
use crate::shepard::{Shepard, ShepardSums, shepard_density};
use crate::smoothing::SmoothingLength;
use crate::tasks::{MODEL_MIN_LEN, STREAM_MIN_LEN};
use crate::timestep::{courant_step, fit_to_target, force_step, force_step_of_ratio, h_over_accel};
use crate::viscosity::ViscosityCoefficients;
use crate::walls::{DynamicBoundary, PenaltyContact, WallModel, wall_layers_for};

/// Runs `$body` with `$k` bound to the kernel value of `$kind`: the one
/// place where the kernel choice becomes a type, so that every pair loop
/// is monomorphised per kernel (a match per pass, never per pair).
macro_rules! with_kernel {
    ($kind:expr, $k:ident => $body:expr) => {
        match $kind {
            KernelKind::CubicSpline => {
                let $k = CubicSpline;
                $body
            }
            KernelKind::WendlandC2 => {
                let $k = WendlandC2;
                $body
            }
        }
    };
}

/// Runs `$body` with `$d` bound to the density diffusion of `$sim`'s case,
/// as a type (monomorphised like the kernel).
macro_rules! with_diffusion {
    ($sim:expr, $d:ident => $body:expr) => {
        match $sim.diffusion {
            DiffusionKind::None => {
                let $d = NoDiffusion;
                $body
            }
            DiffusionKind::Molteni => {
                let $d = Molteni {
                    delta_c0: $sim.delta_c0,
                };
                $body
            }
            DiffusionKind::Fourtakas => {
                let $d = Fourtakas {
                    delta_c0: $sim.delta_c0,
                    hydrostatic_gradient: RHO0 * GRAVITY / $sim.eos.sound_speed(RHO0).powi(2),
                };
                $body
            }
        }
    };
}

/// Skin of the neighbour list over the pair support 2 h0: list candidates
/// reach 10 % beyond the support (about 24 candidates per particle for 19
/// pairs on the lattice); the list is rebuilt when twice the largest
/// displacement since the build exceeds the skin (0.24 d0).
const SKIN_OVER_SUPPORT: f64 = 0.1;

/// The rates of change of every particle (sorted order, like [`Particles`]).
#[derive(Debug, Clone, Default)]
pub struct Rates {
    /// dvx/dt, m/s^2 (Eq. (15), walls and gravity).
    pub ax: Vec<f64>,
    /// dvy/dt, m/s^2.
    pub ay: Vec<f64>,
    /// drho/dt, Eq. (1), kg/(m^3 s).
    pub drho: Vec<f64>,
    /// dh/dt, Eq. (17), m/s.
    pub dh: Vec<f64>,
}

/// Saved fields of the state at a step's start, in the particles' order.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepStart {
    pub(crate) vx: Vec<f64>,
    pub(crate) vy: Vec<f64>,
    pub(crate) rho: Vec<f64>,
    pub(crate) h: Vec<f64>,
    scratch: Vec<Vec<f64>>,
}

impl StepStart {
    pub(crate) fn fields_mut(&mut self) -> [&mut Vec<f64>; 4] {
        [&mut self.vx, &mut self.vy, &mut self.rho, &mut self.h]
    }

    /// Forgets the saved state (used up by the corrector): a sort before the
    /// next step's start need not reorder it.
    pub(crate) fn clear(&mut self) {
        self.fields_mut().into_iter().for_each(Vec::clear);
    }

    /// Follows a sort of the particles (see [`Particles::permute`]); no
    /// saved state (cleared, or none yet) is left alone.
    fn permute(&mut self, order: &[u32]) {
        if self.vx.len() == order.len() {
            let mut scratch = std::mem::take(&mut self.scratch);
            scratch.resize_with(4, Vec::new);
            permute_fields(self.fields_mut(), order, &mut scratch);
            self.scratch = scratch;
        }
    }
}

/// One SPH simulation: the state, the models, and the step.
pub struct Simulation {
    d0: f64,
    h0: f64,
    cfl: f64,
    density_bound: f64,
    domain: [f64; 4],
    kernel: KernelKind,
    /// The density diffusion of the continuity pass.
    diffusion: DiffusionKind,
    /// delta c0 of the density diffusion, m/s.
    delta_c0: f64,
    /// Shepard filter every this many steps (0 = off).
    shepard_every: u32,
    shepard: Vec<ShepardSums>,
    eos: Box<dyn EquationOfState>,
    walls: Box<dyn WallModel>,
    integrator: Box<dyn Integrator>,
    smoothing: SmoothingLength,
    split: PressureSplit,
    momentum: Momentum,
    particles: Particles,
    grid: CellGrid,
    cell_size: f64,
    /// Verlet list of the pair loop, rebuilt (with a cell sort) only when
    /// particles have moved or grown past its skin.
    neighbours: NeighbourList,
    /// Skin of the list, m.
    skin: f64,
    /// The pair loop's record of each particle ([`Simulation::pack`]). Its
    /// quotients always belong to its own fields (inv_h = 1/h, vol =
    /// m/rho), whichever particle last wrote it: pack recomputes them only
    /// where h, or m and rho, differ from the particle's.
    data: Vec<PairData>,
    /// The density each particle's EOS terms in `data` were computed for
    /// (NaN: none yet).
    eos_rho: Vec<f64>,
    divergence: Vec<DivergenceSums>,
    forces: Vec<ForceSums>,
    /// The sums of the fused pass (sized at its first use).
    both: Vec<(DivergenceSums, ForceSums)>,
    /// The velocities, densities and smoothing lengths at the start of
    /// the step (the predictor-corrector's corrector starts from them; the
    /// particles may be sorted again in between, and these with them).
    step_start: StepStart,
    /// The pairs and kernel factors recorded by the last walk of the list,
    /// replayed by every later pass at the same positions and h.
    cache: PairCache,
    rates: Rates,
    /// min_i 0.25 sqrt(h_i / |a_i|) of the last momentum pass, s.
    force_step: f64,
    /// The time the walls last prescribed the particles for (NaN: none
    /// yet): the step's end asks again only for another time.
    prescribed_at: f64,
    time: f64,
    steps: u64,
    counters: Counters,
}

impl Simulation {
    /// Sets up a case on a geometry: the lattice ([`Geometry::lattice`]: each
    /// block's water, to half a particle), hydrostatic densities (each
    /// particle's density is the one whose pressure is rho0 g times its
    /// depth below the top of its lattice column, so the run starts at rest in
    /// equilibrium whatever the EOS), masses rho_i d0^2 (every particle owns
    /// one lattice cell), h = h0 = 1.2 d0. With DBC walls the gate becomes a
    /// plate of the wall layers' thickness and the wall and gate particles
    /// (ids after the fluid's) start at the density of the hydrostatic
    /// pressure of the water they face ([`Geometry::depth_at_rest`]).
    pub fn new(case: &CaseConfig, geometry: &Geometry) -> Result<Simulation, SolverError> {
        case.validate().map_err(SolverError::Unsupported)?;
        let d0 = case.d0();
        let h0 = H0_OVER_D0 * d0;
        let eos = eos::from_case(case);
        let smoothing = SmoothingLength::new(case.h, case.h_factor, h0);
        let support = with_kernel!(case.kernel, k => k.support_factor());
        let layers = wall_layers_for(support, smoothing.h_max(), d0);
        // DBC walls need room for the gate's layers (see `with_gate_plate`).
        let geometry = match case.walls {
            WallKind::Penalty => geometry.clone(),
            WallKind::Dbc => geometry.with_gate_plate(layers as f64 * d0),
        };
        // Every particle starts at the density whose pressure is hydrostatic
        // at its depth, with the mass of its lattice cell.
        let mut particles = Particles::default();
        let add = |particles: &mut Particles, which: u8, p: [f64; 2], depth: f64| {
            let rho = eos.density_for_pressure(RHO0 * GRAVITY * depth);
            particles.push(which, p, rho, h0, rho * d0 * d0);
        };
        for point in geometry.lattice(d0) {
            add(&mut particles, kind::FLUID, point.p, point.depth);
        }
        let walls: Box<dyn WallModel> = match case.walls {
            WallKind::Penalty => Box::new(PenaltyContact::new(
                geometry.walls.clone(),
                geometry.gate,
                d0,
                h0,
                eos.sound_speed(RHO0),
                case.wall_scale,
            )),
            WallKind::Dbc => {
                for p in geometry.wall_particles(d0, layers) {
                    add(&mut particles, kind::WALL, p, geometry.depth_at_rest(p, d0));
                }
                let first_gate_id = particles.len() as u32;
                let gate = geometry.gate_particles(d0);
                for &p in &gate {
                    add(&mut particles, kind::GATE, p, geometry.depth_at_rest(p, d0));
                }
                let model = DynamicBoundary::new(
                    geometry.walls.clone(),
                    geometry.gate,
                    first_gate_id,
                    gate,
                );
                model.prescribe(0.0, &mut particles);
                Box::new(model)
            }
        };
        let n = particles.len();
        let skin = SKIN_OVER_SUPPORT * support * h0;
        Ok(Simulation {
            d0,
            h0,
            cfl: case.cfl,
            density_bound: case.density_bound,
            domain: geometry.domain,
            kernel: case.kernel,
            diffusion: case.density_diffusion,
            delta_c0: case.delta * eos.sound_speed(RHO0),
            shepard_every: case.shepard,
            shepard: vec![ShepardSums::default(); if case.shepard > 0 { n } else { 0 }],
            eos,
            walls,
            integrator: integrator::from_kind(case.integrator),
            smoothing,
            split: match case.momentum {
                MomentumForm::Paper => PressureSplit::Paper,
                MomentumForm::SquaredDensity => PressureSplit::SquaredDensity,
            },
            momentum: Momentum {
                viscosity: ViscosityCoefficients::from_case(case),
            },
            particles,
            grid: CellGrid::default(),
            // Cells of the largest support h can ever reach plus the skin, so
            // that the list build finds every candidate whatever h is.
            cell_size: support * smoothing.h_max() + skin,
            neighbours: NeighbourList::default(),
            skin,
            // No particle's operands (NaN h, m, rho): the first pack
            // computes every quotient.
            data: vec![
                PairData {
                    h: f64::NAN,
                    m: f64::NAN,
                    rho: f64::NAN,
                    ..PairData::default()
                };
                n
            ],
            eos_rho: vec![f64::NAN; n],
            divergence: vec![DivergenceSums::default(); n],
            forces: vec![ForceSums::default(); n],
            both: Vec::new(),
            step_start: StepStart::default(),
            cache: PairCache::default(),
            rates: Rates {
                ax: vec![0.0; n],
                ay: vec![0.0; n],
                drho: vec![0.0; n],
                dh: vec![0.0; n],
            },
            // Before the first momentum pass the only acceleration is gravity.
            force_step: force_step(h0, GRAVITY),
            prescribed_at: f64::NAN,
            time: 0.0,
            steps: 0,
            counters: Counters::default(),
        })
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// The particle state (sorted by cell; use `id` for identity).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }
    /// The rates of the last evaluation (same order as [`Simulation::particles`]).
    pub fn rates(&self) -> &Rates {
        &self.rates
    }
    /// Stage timers and pair counts so far.
    pub fn counters(&self) -> &Counters {
        &self.counters
    }
    /// Particle spacing d0, m.
    pub fn d0(&self) -> f64 {
        self.d0
    }
    /// Initial smoothing length h0, m.
    pub fn h0(&self) -> f64 {
        self.h0
    }
    /// The equation of state.
    pub fn eos(&self) -> &dyn EquationOfState {
        self.eos.as_ref()
    }
    /// The wall model.
    pub fn walls(&self) -> &dyn WallModel {
        self.walls.as_ref()
    }

    /// Advances by one step towards `target` (never past it) and returns
    /// true when the step landed exactly on `target`. Checks the new state
    /// and returns a blow-up error naming the step, time and particle.
    ///
    /// The step is chosen by Eq. (16) from the state at its start and by the
    /// force criterion from the accelerations of the previous step's
    /// momentum pass (gravity before the first).
    pub fn step(&mut self, target: f64) -> Result<bool, SolverError> {
        self.update_neighbours();
        if self.shepard_every > 0
            && self.steps > 0
            && self.steps.is_multiple_of(u64::from(self.shepard_every))
        {
            self.shepard_filter();
        }
        let start = Instant::now();
        let (dt, lands) =
            fit_to_target(self.courant_step().min(self.force_step), target - self.time);
        self.counters.integration_s += start.elapsed().as_secs_f64();
        // The integrator drives `self`; take it out for the call (a Box of a
        // zero-sized scheme, so the swap does not allocate).
        let integrator =
            std::mem::replace(&mut self.integrator, Box::new(integrator::SymplecticEuler));
        integrator.advance(self, dt);
        self.integrator = integrator;
        self.time = if lands { target } else { self.time + dt };
        self.steps += 1;
        // The drift put the prescribed particles where they are at the
        // step's end; a landing step's end is `target`, which may differ
        // from time + dt by round-off.
        if self.time.to_bits() != self.prescribed_at.to_bits()
            && self.walls.prescribe(self.time, &mut self.particles)
        {
            self.cache.invalidate();
        }
        self.check()?;
        Ok(lands)
    }

    /// Steps until `target` is reached exactly.
    pub fn advance_to(&mut self, target: f64) -> Result<(), SolverError> {
        while self.time < target {
            if self.step(target)? {
                break;
            }
        }
        Ok(())
    }

    /// The neighbour list's build state for a checkpoint (see
    /// [`NeighbourList::reference`]).
    pub(crate) fn neighbour_reference(&self) -> Option<[&[f64]; 3]> {
        self.neighbours.reference()
    }

    /// Builds again the neighbour list whose build state a checkpoint
    /// recorded: the grid of those positions sorts nothing (they are in
    /// cell order already), so the list is the one of the uninterrupted
    /// run, candidate for candidate. Fails when the order is not theirs.
    pub(crate) fn restore_neighbours(&mut self, [x, y, h]: [Vec<f64>; 3]) -> Result<(), String> {
        let mut at_build = self.particles.clone();
        (at_build.x, at_build.y, at_build.h) = (x, y, h);
        self.grid.rebuild(&mut at_build, self.cell_size);
        if at_build.id != self.particles.id {
            return Err("the neighbour-list positions are not in the particles' cell order".into());
        }
        let support = self.support();
        self.neighbours
            .build(&self.grid, &at_build, support, self.skin);
        Ok(())
    }

    /// Makes the next step sort the particles and build the neighbour list
    /// whether or not it is stale (the benchmark uses it to include the
    /// rebuild cost at the rate of a flowing run).
    pub fn invalidate_neighbours(&mut self) {
        self.neighbours.invalidate();
        self.cache.invalidate();
    }

    /// Eq. (16) over all particles at the current state, s.
    fn courant_step(&self) -> f64 {
        let (p, cfl) = (&self.particles, self.cfl);
        (0..p.len())
            .into_par_iter()
            .with_min_len(MODEL_MIN_LEN)
            .map(|i| {
                courant_step(
                    cfl,
                    p.h[i],
                    self.sound_speed(i),
                    (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]).sqrt(),
                )
            })
            .reduce(|| f64::INFINITY, f64::min)
    }

    /// Makes the neighbour list valid for the current state: when it is
    /// stale, sorts the particles by cell and builds it again, which
    /// invalidates the recorded pairs (another order, other candidates).
    /// A list that is still valid keeps them: only a drift or a change of h
    /// (which invalidate them themselves) move the pairs.
    pub(crate) fn update_neighbours(&mut self) {
        let now = Instant::now();
        let support = self.support();
        if self.neighbours.is_stale(&self.particles, support) {
            self.grid.rebuild(&mut self.particles, self.cell_size);
            // The predictor-corrector sorts within a step, between saving
            // its start and correcting from it.
            self.step_start.permute(self.grid.order());
            self.neighbours
                .build(&self.grid, &self.particles, support, self.skin);
            self.counters.neighbour_builds += 1;
            self.cache.invalidate();
        }
        lap(&mut self.counters.neighbour_search_s, now);
    }

    /// The sound speed of particle i at its density, m/s: the packed one
    /// when the pair data's EOS terms are of that density.
    fn sound_speed(&self, i: usize) -> f64 {
        let rho = self.particles.rho[i];
        if self.eos_rho[i].to_bits() == rho.to_bits() {
            self.data[i].c
        } else {
            self.eos.sound_speed(rho)
        }
    }

    /// Packs the pair data from the current state; the EOS terms (pressure
    /// factors, sound speed) only when `with_pressure` (the momentum pass:
    /// the continuity pass reads positions, velocities, h, m and volumes),
    /// and only for the particles whose density changed since they were
    /// last computed (the EOS is a function of the density alone, so the
    /// terms are the same bits; leap-frog's two momentum passes of a step
    /// share one density).
    fn pack(&mut self, with_pressure: bool) {
        let now = Instant::now();
        let (p, eos, split) = (&self.particles, self.eos.as_ref(), self.split);
        self.data
            .par_iter_mut()
            .zip(self.eos_rho.par_iter_mut())
            .enumerate()
            .with_min_len(MODEL_MIN_LEN)
            .for_each(|(i, (d, eos_rho))| {
                let (rho, h, m) = (p.rho[i], p.h[i], p.m[i]);
                (d.x, d.y, d.vx, d.vy) = (p.x[i], p.y[i], p.vx[i], p.vy[i]);
                // The quotients again only where their operands changed
                // (the same bits; h is static in most cases, and rho
                // changes once a step while the record is packed twice).
                if d.h.to_bits() != h.to_bits() {
                    (d.h, d.inv_h) = (h, 1.0 / h);
                }
                if (d.m.to_bits(), d.rho.to_bits()) != (m.to_bits(), rho.to_bits()) {
                    (d.m, d.vol, d.rho) = (m, m / rho, rho);
                }
                d.fluid = p.kind[i] == kind::FLUID;
                if with_pressure && eos_rho.to_bits() != rho.to_bits() {
                    d.c = eos.sound_speed(rho);
                    [
                        d.pressure_own_1,
                        d.pressure_mate_1,
                        d.pressure_own_2,
                        d.pressure_mate_2,
                    ] = split.factors(eos.pressure(rho), rho);
                    *eos_rho = rho;
                }
            });
        lap(&mut self.counters.eos_s, now);
    }

    /// The continuity pass at the current state: drho/dt by Eq. (1) and
    /// dh/dt by Eq. (17). Needs [`Simulation::update_neighbours`] since the last drift.
    pub(crate) fn continuity_rates(&mut self) {
        with_diffusion!(self, diffusion => self.continuity_pass(diffusion));
    }

    /// The continuity pass with the density diffusion `diffusion`
    /// (monomorphised per kernel and per diffusion model).
    fn continuity_pass<D: DensityDiffusion>(&mut self, diffusion: D) {
        self.pack(false);
        let now = Instant::now();
        let continuity = Continuity { diffusion };
        with_kernel!(self.kernel, k => pair_sums(
            &k,
            &self.neighbours,
            &self.data,
            &continuity,
            &mut self.divergence,
            &mut self.cache,
        ));
        self.finish_continuity();
        lap(&mut self.counters.pair_loop_s, now);
        self.counters.evaluations += 1;
    }

    /// Both rates of the current state for time t from one pass of the pair
    /// loop: what [`Simulation::continuity_rates`] and then
    /// [`Simulation::momentum_rates`] give when the density does not change
    /// between them (the same bits). Needs
    /// [`Simulation::update_neighbours`] since the last drift.
    pub(crate) fn all_rates(&mut self, t: f64) {
        with_diffusion!(self, diffusion => self.fused_pass(t, diffusion));
    }

    /// [`Simulation::all_rates`] with the density diffusion `diffusion`.
    fn fused_pass<D: DensityDiffusion>(&mut self, t: f64, diffusion: D) {
        self.pack(true);
        let mut now = Instant::now();
        let both = ContinuityAndMomentum {
            continuity: Continuity { diffusion },
            momentum: self.momentum,
        };
        self.both.resize(self.data.len(), Default::default());
        with_kernel!(self.kernel, k => pair_sums(
            &k,
            &self.neighbours,
            &self.data,
            &both,
            &mut self.both,
            &mut self.cache,
        ));
        now = lap(&mut self.counters.pair_loop_s, now);
        // Both rates in one pass over the particles, straight from the
        // fused sums (a copy into the two passes' sums was one more pass).
        let (p, smoothing, walls, sums) = (
            &self.particles,
            self.smoothing,
            self.walls.as_ref(),
            &self.both,
        );
        let r = &mut self.rates;
        let ratio_and_pairs = in_chunks(&mut r.drho, &mut r.dh)
            .zip(in_chunks(&mut r.ax, &mut r.ay))
            .map(|((first, (drho, dh)), (_, (ax, ay)))| {
                continuity_rates(p, smoothing, first, drho, dh, |i| sums[i].0);
                accelerations(p, walls, t, first, ax, ay, |i| sums[i].1)
            })
            .reduce(|| (f64::INFINITY, 0), smaller_ratio_and_sum);
        self.note_momentum(ratio_and_pairs);
        lap(&mut self.counters.walls_s, now);
        self.counters.evaluations += 1;
    }

    /// drho/dt (Eq. (1)) and dh/dt (Eq. (17)) from the continuity sums.
    fn finish_continuity(&mut self) {
        let (p, smoothing, sums) = (&self.particles, self.smoothing, &self.divergence);
        let r = &mut self.rates;
        in_chunks(&mut r.drho, &mut r.dh).for_each(|(first, (drho, dh))| {
            continuity_rates(p, smoothing, first, drho, dh, |i| sums[i]);
        });
    }

    /// The zeroth-order Shepard filter on the fluid densities at the current
    /// state (see [`crate::shepard`]); wall particles keep theirs.
    fn shepard_filter(&mut self) {
        self.pack(false);
        let now = Instant::now();
        let (list, data, cache) = (&self.neighbours, &self.data, &mut self.cache);
        let (sums, rho) = (&mut self.shepard, &mut self.particles.rho);
        with_kernel!(self.kernel, k => {
            pair_sums(&k, list, data, &Shepard { kernel: k }, sums, cache);
            rho.par_iter_mut()
                .enumerate()
                .with_min_len(MODEL_MIN_LEN)
                .filter(|(i, _)| data[*i].fluid)
                .for_each(|(i, rho)| {
                    let w0 = k.value(0.0, data[i].h);
                    *rho = shepard_density(&sums[i], data[i].m, data[i].vol, w0);
                });
        });
        lap(&mut self.counters.pair_loop_s, now);
    }

    /// The momentum pass at the current state for time t: Eq. (15), the
    /// walls and gravity. Needs [`Simulation::update_neighbours`] since the last drift.
    pub(crate) fn momentum_rates(&mut self, t: f64) {
        self.pack(true);
        let mut now = Instant::now();
        with_kernel!(self.kernel, k => pair_sums(
            &k,
            &self.neighbours,
            &self.data,
            &self.momentum,
            &mut self.forces,
            &mut self.cache,
        ));
        now = lap(&mut self.counters.pair_loop_s, now);
        self.finish_momentum(t);
        lap(&mut self.counters.walls_s, now);
        self.counters.evaluations += 1;
    }

    /// The accelerations (Eq. (15), the walls, gravity) and the force step
    /// from the momentum sums, for time t.
    fn finish_momentum(&mut self, t: f64) {
        let (p, walls, sums) = (&self.particles, self.walls.as_ref(), &self.forces);
        let r = &mut self.rates;
        let ratio_and_pairs = in_chunks(&mut r.ax, &mut r.ay)
            .map(|(first, (ax, ay))| accelerations(p, walls, t, first, ax, ay, |i| sums[i]))
            .reduce(|| (f64::INFINITY, 0), smaller_ratio_and_sum);
        self.note_momentum(ratio_and_pairs);
    }

    /// The force step of the smallest h/|a| ratio of a momentum pass, and
    /// its counts (the pairs it evaluated).
    fn note_momentum(&mut self, (smallest_ratio, pairs): (f64, u64)) {
        self.force_step = force_step_of_ratio(smallest_ratio);
        self.counters.particle_evaluations += self.particles.len() as u64;
        self.counters.pairs += pairs;
    }

    /// Support radius over h of the case's kernel.
    fn support(&self) -> f64 {
        with_kernel!(self.kernel, k => k.support_factor())
    }

    /// The fluid pressure at `point`, Pa: the Shepard-normalised kernel
    /// interpolation sum_j P_j W(x - x_j, h_j) V_j / sum_j W(x - x_j, h_j) V_j
    /// over the fluid particles (V_j = m_j / rho_j), NaN where no fluid
    /// particle reaches the point. Brute force over the particles (one call
    /// per probe sample, far cheaper than a step).
    pub fn probe_pressure(&self, point: [f64; 2]) -> f64 {
        let p = &self.particles;
        let (mut weighted, mut weights) = (0.0, 0.0);
        with_kernel!(self.kernel, k => {
            let support = k.support_factor();
            // The few particles within reach found in parallel, in index
            // order (rayon's collect keeps it), then summed in that order:
            // the bits of a serial scan, which was 2 % of a 2-thread run
            // (sampled every 0.1 ms).
            let near: Vec<usize> = (0..p.len())
                .into_par_iter()
                .with_min_len(STREAM_MIN_LEN)
                .filter(|&i| {
                    let reach = support * p.h[i];
                    let (dx, dy) = (point[0] - p.x[i], point[1] - p.y[i]);
                    // Negated as the serial scan tested it (a NaN is near).
                    p.kind[i] == kind::FLUID && !(dx.abs() >= reach || dy.abs() >= reach)
                })
                .collect();
            for i in near {
                let (dx, dy) = (point[0] - p.x[i], point[1] - p.y[i]);
                let w = k.value(dx.hypot(dy), p.h[i]) * p.m[i] / p.rho[i];
                weighted += w * self.eos.pressure(p.rho[i]);
                weights += w;
            }
        });
        if weights > 0.0 {
            weighted / weights
        } else {
            f64::NAN
        }
    }

    /// Pressure of particle i (sorted order), Pa.
    pub fn pressure(&self, i: usize) -> f64 {
        self.eos.pressure(self.particles.rho[i])
    }

    /// Total mass, kg/m (summed in id order so that it does not depend on sorting).
    pub fn total_mass(&self) -> f64 {
        let mut by_id = vec![0.0; self.particles.len()];
        for (&id, &m) in self.particles.id.iter().zip(&self.particles.m) {
            by_id[id as usize] = m;
        }
        by_id.iter().sum()
    }
}

/// Per-particle arrays `a` and `b` in parallel chunks of [`MODEL_MIN_LEN`]
/// particles, each with its first particle's index.
fn in_chunks<'a>(
    a: &'a mut [f64],
    b: &'a mut [f64],
) -> impl IndexedParallelIterator<Item = (usize, (&'a mut [f64], &'a mut [f64]))> {
    let chunks = a
        .par_chunks_mut(MODEL_MIN_LEN)
        .zip(b.par_chunks_mut(MODEL_MIN_LEN));
    chunks
        .enumerate()
        .map(|(c, chunk)| (c * MODEL_MIN_LEN, chunk))
}

/// drho/dt (Eq. (1)) and dh/dt (Eq. (17)) of the particles from `first`
/// on (as many as `drho` holds), from their continuity sums `sums(i)`.
fn continuity_rates(
    p: &Particles,
    smoothing: SmoothingLength,
    first: usize,
    drho: &mut [f64],
    dh: &mut [f64],
    sums: impl Fn(usize) -> DivergenceSums,
) {
    for (k, (drho, dh)) in drho.iter_mut().zip(dh).enumerate() {
        let (i, sums) = (first + k, sums(first + k));
        *drho = density_rate(p.rho[i], &sums);
        *dh = smoothing.rate(p.h[i], -sums.mass_div / p.rho[i]);
    }
}

/// The accelerations of the particles from `first` on (Eq. (15) from their
/// momentum sums `sums(i)`, the walls, gravity; zero for wall particles),
/// with their smallest ratio h/|a| (for the force step) and the pairs
/// their sums counted.
fn accelerations(
    p: &Particles,
    walls: &dyn WallModel,
    t: f64,
    first: usize,
    ax: &mut [f64],
    ay: &mut [f64],
    sums: impl Fn(usize) -> ForceSums,
) -> (f64, u64) {
    walls.accelerations(t, p, first, ax, ay);
    let mut smallest = f64::INFINITY;
    let mut pairs = 0;
    for (k, (ax, ay)) in ax.iter_mut().zip(ay).enumerate() {
        let (i, sums) = (first + k, sums(first + k));
        pairs += u64::from(sums.pairs);
        if p.kind[i] != kind::FLUID {
            // Wall particles are never integrated (DBC).
            (*ax, *ay) = (0.0, 0.0);
            continue;
        }
        [*ax, *ay] = acceleration(&sums, [*ax, *ay]);
        smallest = smallest.min(h_over_accel(p.h[i], (*ax * *ax + *ay * *ay).sqrt()));
    }
    (smallest, pairs)
}

/// The reduction of [`accelerations`]' results over chunks.
fn smaller_ratio_and_sum(a: (f64, u64), b: (f64, u64)) -> (f64, u64) {
    (a.0.min(b.0), a.1 + b.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::EosKind;
    use crate::constants::{CHANNEL_LENGTH, TANK_DEPTH, TANK_LENGTH};

    fn dam_break(depth: f64, res: u32) -> Simulation {
        let case = CaseConfig {
            depth,
            res,
            eos: EosKind::Morris,
            ..CaseConfig::default()
        };
        Simulation::new(&case, &Geometry::of_case(&case)).unwrap()
    }

    /// The step's saved start follows a sort within the step (the
    /// predictor-corrector's second list update may sort): each saved
    /// value stays with its particle.
    #[test]
    fn the_saved_step_start_follows_a_sort() {
        let mut sim = dam_break(0.038, 4);
        let n = sim.particles.len();
        for i in 0..n {
            // Distinct values, and a state whose sort is far from the identity.
            let id = f64::from(sim.particles.id[i]);
            (sim.particles.vx[i], sim.particles.vy[i]) = (id, -id);
            (sim.particles.rho[i], sim.particles.h[i]) = (RHO0 + id, 1.0 + id);
        }
        sim.save_step_start();
        for x in &mut sim.particles.x {
            *x = -*x;
        }
        sim.invalidate_neighbours();
        sim.update_neighbours();
        assert_ne!(sim.grid.order(), (0..n as u32).collect::<Vec<_>>());
        let saved = &sim.step_start;
        for (i, &id) in sim.particles.id.iter().enumerate() {
            let id = f64::from(id);
            assert_eq!([saved.vx[i], saved.vy[i]], [id, -id], "particle {i}");
            assert_eq!(
                [saved.rho[i], saved.h[i]],
                [RHO0 + id, 1.0 + id],
                "particle {i}"
            );
        }
    }

    /// Of two failing particles in different chunks of the check, the one
    /// first in memory order is reported, on one thread and on two.
    #[test]
    fn the_check_reports_the_first_failing_particle() {
        let mut sim = dam_break(0.038, 4);
        let (late, early) = (3 * MODEL_MIN_LEN + 5, MODEL_MIN_LEN + 3);
        sim.particles.rho[late] = f64::NAN;
        sim.particles.vx[early] = f64::INFINITY;
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            match pool.install(|| sim.check()) {
                Err(SolverError::BlowUp {
                    particle, cause, ..
                }) => {
                    assert_eq!(particle, sim.particles.id[early], "{threads} threads");
                    assert!(cause.starts_with("non-finite state"), "{cause}");
                }
                other => panic!("{threads} threads: {other:?}"),
            }
        }
        sim.particles.vx[early] = 0.0;
        let Err(SolverError::BlowUp { particle, .. }) = sim.check() else {
            panic!("the NaN density went unseen");
        };
        assert_eq!(particle, sim.particles.id[late]);
        sim.particles.rho[late] = RHO0;
        assert!(sim.check().is_ok());
    }

    /// The check's screen flags every particle the full tests fail (a
    /// non-finite value, a fluid particle out of the domain or through the
    /// gate, a density off the bound) and none of the state at rest.
    #[test]
    fn the_checks_screen_flags_every_failure() {
        let mut sim = dam_break(0.038, 4);
        let gate_x = sim.walls.gate().map(|g| g.x);
        let n = sim.particles.len();
        let flagged = |sim: &Simulation| (0..n).filter(|&i| sim.may_fail(i, gate_x)).count();
        assert_eq!(flagged(&sim), 0);
        let fluid = (0..n)
            .find(|&i| sim.particles.kind[i] == kind::FLUID)
            .unwrap();
        let gate = *sim.walls.gate().unwrap();
        let below_the_gate_top = 0.5 * gate.y_top;
        let failures: [&dyn Fn(&mut Simulation); 5] = [
            &|s| s.particles.h[fluid] = f64::NAN,
            &|s| s.particles.x[fluid] = -1.0,
            &|s| s.particles.rho[fluid] = RHO0 * (1.0 + 2.0 * s.density_bound),
            &|s| s.particles.rho[fluid] = RHO0 * (1.0 - 2.0 * s.density_bound),
            &|s| {
                (s.particles.x_prev[fluid], s.particles.x[fluid]) =
                    (gate.x - 0.001, gate.x + 0.001);
                (s.particles.y_prev[fluid], s.particles.y[fluid]) =
                    (below_the_gate_top, below_the_gate_top);
            },
        ];
        for (k, fail) in failures.iter().enumerate() {
            let mut broken = dam_break(0.038, 4);
            fail(&mut broken);
            assert!(
                broken.failure_of(fluid, gate_x).is_some(),
                "failure {k} is one"
            );
            assert!(broken.may_fail(fluid, gate_x), "failure {k} unflagged");
            assert!(broken.check().is_err(), "failure {k} unseen");
        }
        sim.particles.x[fluid] += 1e-4;
        assert_eq!(flagged(&sim), 0, "a small move is no failure");
    }

    /// What `wetbed run ... --t-end 0.001` writes in its first dump: the
    /// fluid's sum of m / rho0 is 0.38 H + 1.62 d to 0.5 % at res 4, 5, 6,
    /// 10 for both depths (c0 = 1484: the hydrostatic compression, at most
    /// 1471.5 Pa / 1484^2 = 6.7e-4 kg/m^3, is negligible).
    #[test]
    fn fluid_mass_over_rho0_is_the_tanks_water() {
        for depth in [0.018, 0.038] {
            let want = TANK_LENGTH * TANK_DEPTH + CHANNEL_LENGTH * depth;
            for res in [4, 5, 6, 10] {
                let sim = dam_break(depth, res);
                let area: f64 = sim.particles.m.iter().map(|m| m / RHO0).sum();
                assert!(
                    (area / want - 1.0).abs() < 5e-3,
                    "d = {depth}, res {res}: {area} m^2 vs {want}"
                );
            }
        }
    }

    /// Morris, d = 38 mm, res 4: the deepest particle of the tank (column
    /// 0, 16 rows, 15.5 d0 = 0.14725 m below its top) starts at
    /// rho0 g 0.14725 = 1444.5225 Pa; the top particle of column 39 (15
    /// rows) at rho0 g d0/2 = 46.5975 Pa.
    #[test]
    fn the_start_is_hydrostatic_below_the_column_tops() {
        let sim = dam_break(0.038, 4);
        let d0 = 0.0095;
        let p = &sim.particles;
        let at = |x: f64, y: f64| {
            (0..p.len())
                .find(|&i| (p.x[i] - x).abs() < 1e-9 && (p.y[i] - y).abs() < 1e-9)
                .map(|i| sim.pressure(i))
                .unwrap()
        };
        assert!((at(0.5 * d0, 0.5 * d0) - 1444.5225).abs() < 1e-6);
        assert!((at(39.5 * d0, 14.5 * d0) - 46.5975).abs() < 1e-6);
    }
}
