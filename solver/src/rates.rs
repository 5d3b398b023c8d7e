//! The pair loop: ONE walk over all neighbour pairs ([`pair_sums`]), run
//! with one of two interactions: [`Continuity`] (Eq. (1) and the velocity
//! divergence of Eq. (17)) and [`Momentum`] (Eq. (15) with the viscosity of
//! Eq. (13)-(14)). They are two passes because the integrators advance the
//! density before the velocity (see `integrator`): the forces of a step use
//! the pressure of the new density, which makes the density-velocity
//! (acoustic) coupling symplectic. Updating both from one pass is forward
//! Euler on that coupling and grows without strong viscosity (measured: the
//! d = 38 mm case with q1 = 0.1 blew up at 0.027 s). The predictor-corrector
//! is the exception: it takes both rates of a state in one pass
//! ([`ContinuityAndMomentum`]), twice per step (a midpoint rule, not
//! forward Euler).
//!
//! Each pair is evaluated once: an interaction splits a pair's terms into a
//! part both sides share ([`PairInteraction::shared`], computed from the
//! lower index, stored in the pair's slot) and what each side adds with its
//! own factors ([`PairInteraction::add`]). The shared parts are symmetric or
//! antisymmetric in i and j bit for bit (products and sums of the same
//! numbers, or their negations), so a sum gathered from them has the bits
//! of the same sum evaluated from both sides.
//!
//! Determinism: each particle then gathers over the candidates of its
//! [`NeighbourList`] row, in the list's fixed order (the cell walk order at
//! the list's build, which depends only on the particle state), reading the
//! shared part of a lower neighbour from its mate slot. Every sum of
//! particle i is therefore formed in one fixed order, and writes go only to
//! i's own slots: the results are bit-identical for any number of threads
//! and any rayon work split.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::constants::GRAVITY;
use crate::diffusion::{DensityDiffusion, NoDiffusion};
use crate::kernel::Kernel;
use crate::lanes::{self, Lanes, MAX_LANES};
use crate::neighbours::{BLOCK, NeighbourList, split_at_ends};
use crate::tasks::PAIR_BLOCKS_MAX_LEN;
use crate::viscosity::{ViscosityCoefficients, monaghan_viscosity};

/// What the pair loop reads of each particle, packed so that a neighbour's
/// data is one contiguous record (cache friendly in the inner loop). With
/// `L` other than f64 ([`crate::lanes`]), the records of several particles,
/// one per lane, as the vector pair loop reads them.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairData<L: Lanes = f64> {
    /// Position, m.
    pub x: L,
    /// Position, m.
    pub y: L,
    /// Velocity, m/s.
    pub vx: L,
    /// Velocity, m/s.
    pub vy: L,
    /// Smoothing length, m.
    pub h: L,
    /// 1/h, 1/m.
    pub inv_h: L,
    /// Mass, kg/m.
    pub m: L,
    /// Volume m/rho, m^2.
    pub vol: L,
    /// Density, kg/m^3.
    pub rho: L,
    /// Sound speed, m/s.
    pub c: L,
    /// Pressure term factors: the pressure part of Eq. (15) for the pair
    /// (i, j) is `own_1(i) mate_1(j) + own_2(i) mate_2(j)` (see
    /// [`PressureSplit`]).
    pub pressure_own_1: L,
    /// See `pressure_own_1`.
    pub pressure_mate_1: L,
    /// See `pressure_own_1`.
    pub pressure_own_2: L,
    /// See `pressure_own_1`.
    pub pressure_mate_2: L,
    /// True for a fluid particle, false for a wall or gate particle
    /// (dynamic boundary particles).
    pub fluid: L::Mask,
}

impl<L: Lanes> PairData<L> {
    /// Lane l holds the record `of(l)` (fields the pass does not read are
    /// loaded only if the compiler cannot see that).
    #[inline(always)]
    pub fn from_lanes<'a>(of: impl Fn(usize) -> &'a PairData) -> PairData<L> {
        let field = |get: fn(&PairData) -> f64| L::from_fn(|l| get(of(l)));
        PairData {
            x: field(|d| d.x),
            y: field(|d| d.y),
            vx: field(|d| d.vx),
            vy: field(|d| d.vy),
            h: field(|d| d.h),
            inv_h: field(|d| d.inv_h),
            m: field(|d| d.m),
            vol: field(|d| d.vol),
            rho: field(|d| d.rho),
            c: field(|d| d.c),
            pressure_own_1: field(|d| d.pressure_own_1),
            pressure_mate_1: field(|d| d.pressure_mate_1),
            pressure_own_2: field(|d| d.pressure_own_2),
            pressure_mate_2: field(|d| d.pressure_mate_2),
            fluid: L::mask_from_fn(|l| of(l).fluid),
        }
    }
}

/// How the pressure term of Eq. (15) splits into per-particle factors, so
/// that one pair loop serves both momentum forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureSplit {
    /// (P_i + P_j)/(rho_i rho_j) = (P_i/rho_i)(1/rho_j) + (1/rho_i)(P_j/rho_j).
    Paper,
    /// P_i/rho_i^2 + P_j/rho_j^2 = (P_i/rho_i^2)(1) + (1)(P_j/rho_j^2).
    SquaredDensity,
}

impl PressureSplit {
    /// (own_1, mate_1, own_2, mate_2) of a particle with pressure p and density rho.
    #[inline]
    pub fn factors(self, p: f64, rho: f64) -> [f64; 4] {
        let inv = 1.0 / rho;
        match self {
            PressureSplit::Paper => [p * inv, inv, inv, p * inv],
            PressureSplit::SquaredDensity => [p * inv * inv, 1.0, 1.0, p * inv * inv],
        }
    }
}

/// The geometry of one pair (i, j) within the support (of one pair per
/// lane with `L` other than f64).
#[derive(Debug, Clone, Copy)]
pub struct Pair<L: Lanes = f64> {
    /// x_i - x_j, m.
    pub dx: L,
    /// y_i - y_j, m.
    pub dy: L,
    /// |x_ij|^2, m^2.
    pub r2: L,
    /// hbar_ij, m.
    pub h: L,
    /// grad_i W_ij / x_ij, 1/m^4.
    pub f: L,
}

/// The part of a pair's terms that both sides share (see the module doc),
/// in the units of the interaction: two numbers for one equation's pass.
pub type Shared = [f64; 2];

/// What the pair cache keeps per slot for one interaction's shared parts:
/// each width has its own vector, so that a two-number pass streams two
/// numbers per pair and the fused pass three.
#[derive(Debug, Clone, Default)]
pub struct SharedSlots {
    two: Vec<[f64; 2]>,
    three: Vec<[f64; 3]>,
}

/// A shared part: fixed-size numbers the cache stores per slot.
pub trait SharedPart: Copy + Default + Send + Sync {
    /// The shared parts of one pair per lane ([`crate::lanes`]).
    type Of<L: Lanes>: Copy;
    /// This width's vector of the cache.
    fn slots(store: &mut SharedSlots) -> &mut Vec<Self>;
    /// The shared part of each lane (then zeros up to [`MAX_LANES`]).
    fn lanes<L: Lanes>(of: &Self::Of<L>) -> [Self; MAX_LANES];
}

/// [`SharedPart`] for `N` numbers, stored in the cache's vector `$slots`.
macro_rules! shared_part {
    ($n:literal, $slots:ident) => {
        impl SharedPart for [f64; $n] {
            type Of<L: Lanes> = [L; $n];
            fn slots(store: &mut SharedSlots) -> &mut Vec<Self> {
                &mut store.$slots
            }
            #[inline(always)]
            fn lanes<L: Lanes>(of: &[L; $n]) -> [Self; MAX_LANES] {
                let columns = of.map(|x| x.to_array());
                std::array::from_fn(|l| columns.map(|c| c[l]))
            }
        }
    };
}
shared_part!(2, two);
shared_part!(3, three);

/// What one pass of the pair loop adds up for each pair: the loop (cell
/// walk, cut-off, kernel gradient) is written once in [`pair_sums`]; an
/// interaction only says what a pair contributes.
pub trait PairInteraction: Sync {
    /// The per-particle sums.
    type Sum: Default + Copy + Send;
    /// What a pair's two sides share ([`Shared`] for one equation).
    type Shared: SharedPart;
    /// The part of pair (i, j) that (j, i) shares, from i's side: `me` is
    /// i, `o` is j. Computed once per pair, lane by lane
    /// ([`crate::lanes`]): the one formula of the pass.
    fn shared_lanes<L: Lanes>(
        &self,
        me: &PairData<L>,
        o: &PairData<L>,
        pair: &Pair<L>,
    ) -> <Self::Shared as SharedPart>::Of<L>;
    /// [`PairInteraction::shared_lanes`] of one pair.
    #[inline(always)]
    fn shared(&self, me: &PairData, o: &PairData, pair: &Pair) -> Self::Shared {
        Self::Shared::lanes(&self.shared_lanes(me, o, pair))[0]
    }
    /// `shared` of (i, j) as (j, i) has it: its antisymmetric entries
    /// negated (none by default).
    #[inline(always)]
    fn mirror(&self, shared: Self::Shared) -> Self::Shared {
        shared
    }
    /// Adds pair (i, j) to i's sum from its shared part: `me` is i, `o` is j.
    fn add(
        &self,
        me: &PairData,
        o: &PairData,
        pair: &Pair,
        shared: Self::Shared,
        sum: &mut Self::Sum,
    );
    /// Adds pair (i, j) to i's sum evaluated from i's side alone (what the
    /// pair loop's sums equal bit for bit).
    #[inline(always)]
    fn add_pair(&self, me: &PairData, o: &PairData, pair: &Pair, sum: &mut Self::Sum) {
        self.add(me, o, pair, self.shared(me, o, pair), sum);
    }
    /// True when particle `me` gets no sum from this interaction (its sum
    /// stays the default): decided once per particle, never per pair.
    #[inline(always)]
    fn skips(&self, _me: &PairData) -> bool {
        false
    }
}

/// Continuity, Eq. (1), the velocity divergence of Eq. (17) and the
/// density diffusion `D` (delta-SPH, [`crate::diffusion`]; [`NoDiffusion`]
/// for Eq. (1) alone). A wall particle's sums run over its fluid
/// neighbours only (DBC: its density follows the fluid, Crespo et al.
/// 2007); the diffusion acts between fluid particles only.
#[derive(Debug, Clone, Copy, Default)]
pub struct Continuity<D = NoDiffusion> {
    /// The density-diffusion model.
    pub diffusion: D,
}

/// The sums of [`Continuity`] for one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DivergenceSums {
    /// sum_j (m_j/rho_j) v_ij . grad_i W_ij, 1/s (times rho_i: drho_i/dt of Eq. (1)).
    pub vol_div: f64,
    /// sum_j m_j v_ij . grad_i W_ij, kg/(m^2 s) (times -1/rho_i: div v_i of Eq. (17)).
    pub mass_div: f64,
    /// The density-diffusion part of drho_i/dt, kg/(m^3 s).
    pub diffusion: f64,
}

/// v_ij . grad_i W_ij of one pair, 1/s: the pair term of Eq. (1) (times
/// m_j / rho_j) and of the velocity divergence of Eq. (17) (times m_j).
/// `me` is i, `o` is j; `pair.f` = (dW/dr)/r, so grad_i W_ij = x_ij f.
#[inline(always)]
pub fn velocity_divergence_term<L: Lanes>(me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> L {
    ((me.vx - o.vx) * pair.dx + (me.vy - o.vy) * pair.dy) * pair.f
}

/// Eq. (1), the SPH continuity equation: drho_i/dt = rho_i sum_j (m_j /
/// rho_j) v_ij . grad_i W_ij, kg/(m^3 s), from the pair sum
/// `sums.vol_div` (1/s), plus the density-diffusion part `sums.diffusion`
/// (zero without delta-SPH). `rho` is rho_i, kg/m^3.
#[inline(always)]
pub fn density_rate(rho: f64, sums: &DivergenceSums) -> f64 {
    rho * sums.vol_div + sums.diffusion
}

impl<D: DensityDiffusion> PairInteraction for Continuity<D> {
    type Sum = DivergenceSums;
    type Shared = Shared;
    /// v_ij . grad_i W_ij (symmetric: both factors change sign) and the
    /// diffusion's part (antisymmetric).
    #[inline(always)]
    fn shared_lanes<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> [L; 2] {
        let fluid_pair = me.fluid & o.fluid;
        let diffusion = L::select(fluid_pair, self.diffusion.part(me, o, pair), L::splat(0.0));
        [velocity_divergence_term(me, o, pair), diffusion]
    }
    #[inline(always)]
    fn mirror(&self, [v_grad, diffusion]: Shared) -> Shared {
        [v_grad, -diffusion]
    }
    /// Wall-wall pairs are not in the neighbour list (they add nothing), so
    /// every pair here has a fluid particle.
    #[inline(always)]
    fn add(&self, me: &PairData, o: &PairData, _: &Pair, shared: Shared, s: &mut DivergenceSums) {
        let [v_grad, diffusion] = shared;
        s.vol_div += o.vol * v_grad;
        s.mass_div += o.m * v_grad;
        if me.fluid && o.fluid {
            s.diffusion += self.diffusion.rate_of_part(diffusion, o.vol);
        }
    }
}

/// Momentum, Eq. (15), with the Monaghan viscosity of Eq. (13)-(14).
#[derive(Debug, Clone, Copy)]
pub struct Momentum {
    /// The coefficients of Eq. (13), the case's (q1, q2) already read by
    /// its convention.
    pub viscosity: ViscosityCoefficients,
}

/// The sums of [`Momentum`] for one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceSums {
    /// Acceleration from pressure and viscosity (Eq. (15) without gravity), m/s^2.
    pub ax: f64,
    /// See `ax`.
    pub ay: f64,
    /// Ordered pairs (i, j) with r_ij < 2 hbar evaluated for i.
    pub pairs: u32,
}

/// The pair term of Eq. (15) with the viscosity of Eq. (13)-(14):
/// m_j ((P_i + P_j)/(rho_i rho_j) + Pi_ij) grad_i W_ij / x_ij, 1/s^2 (the
/// pressure part as split by [`PressureSplit`]); pair (i, j) adds minus this
/// times x_ij to dv_i/dt. `me` is i, `o` is j.
#[inline(always)]
pub fn momentum_term(
    viscosity: ViscosityCoefficients,
    me: &PairData,
    o: &PairData,
    pair: &Pair,
) -> f64 {
    o.m * pressure_and_viscosity(viscosity, me, o, pair) * pair.f
}

/// (P_i + P_j)/(rho_i rho_j) + Pi_ij of Eq. (15), m^5/(kg s^2): the part of
/// [`momentum_term`] that pairs (i, j) and (j, i) share bit for bit (the same
/// products summed in the other order; v_ij . x_ij and the means are
/// symmetric).
#[inline(always)]
pub fn pressure_and_viscosity<L: Lanes>(
    viscosity: ViscosityCoefficients,
    me: &PairData<L>,
    o: &PairData<L>,
    pair: &Pair<L>,
) -> L {
    let Pair { dx, dy, r2, h, .. } = *pair;
    let vr = (me.vx - o.vx) * dx + (me.vy - o.vy) * dy;
    let half = L::splat(0.5);
    let pi = monaghan_viscosity(
        viscosity,
        vr,
        r2,
        h,
        half * (me.c + o.c),
        half * (me.rho + o.rho),
    );
    let pressure = me.pressure_own_1 * o.pressure_mate_1 + me.pressure_own_2 * o.pressure_mate_2;
    pressure + pi
}

/// Eq. (15), the momentum equation: dv_i/dt = -sum_j m_j ((P_i +
/// P_j)/(rho_i rho_j) + Pi_ij) grad_i W_ij + g, m/s^2, from the pair sum
/// `sums` (the sum with its minus sign, m/s^2), plus the acceleration the
/// walls exert (`wall`, m/s^2; zero for dynamic boundary particles, which
/// act through the pair sum). g points down: -9.81 m/s^2 in y.
#[inline(always)]
pub fn acceleration(sums: &ForceSums, wall: [f64; 2]) -> [f64; 2] {
    [sums.ax + wall[0], sums.ay + wall[1] - GRAVITY]
}

impl PairInteraction for Momentum {
    type Sum = ForceSums;
    type Shared = Shared;
    #[inline(always)]
    fn shared_lanes<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> [L; 2] {
        [
            pressure_and_viscosity(self.viscosity, me, o, pair),
            L::splat(0.0),
        ]
    }
    #[inline(always)]
    fn add(&self, _: &PairData, o: &PairData, pair: &Pair, shared: Shared, s: &mut ForceSums) {
        // momentum_term from the shared part, in the same order of operations.
        let coef = o.m * shared[0] * pair.f;
        s.ax -= coef * pair.dx;
        s.ay -= coef * pair.dy;
        s.pairs += 1;
    }
    /// Wall particles are never accelerated: they get no sums.
    #[inline(always)]
    fn skips(&self, me: &PairData) -> bool {
        !me.fluid
    }
}

/// [`Continuity`] and [`Momentum`] of one state in one pass, for the
/// integrators that take both rates from the same state (the symplectic
/// predictor-corrector): each pair's geometry, kernel factor and neighbour
/// data are read once for both. The sums are bit-identical to the two
/// passes' (the same terms in the same order of operations).
#[derive(Debug, Clone, Copy)]
pub struct ContinuityAndMomentum<D = NoDiffusion> {
    /// The continuity part.
    pub continuity: Continuity<D>,
    /// The momentum part.
    pub momentum: Momentum,
}

impl<D: DensityDiffusion> PairInteraction for ContinuityAndMomentum<D> {
    type Sum = (DivergenceSums, ForceSums);
    /// v_ij . grad_i W_ij, the diffusion's part and the pressure and
    /// viscosity of Eq. (15).
    type Shared = [f64; 3];
    #[inline(always)]
    fn shared_lanes<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> [L; 3] {
        let [v_grad, diffusion] = self.continuity.shared_lanes(me, o, pair);
        let [pressure_and_viscosity, _] = self.momentum.shared_lanes(me, o, pair);
        [v_grad, diffusion, pressure_and_viscosity]
    }
    #[inline(always)]
    fn mirror(&self, [v_grad, diffusion, pv]: [f64; 3]) -> [f64; 3] {
        let [v_grad, diffusion] = self.continuity.mirror([v_grad, diffusion]);
        [v_grad, diffusion, pv]
    }
    /// A wall particle gets the continuity sums only (its density follows
    /// the fluid; it is never accelerated).
    #[inline(always)]
    fn add(&self, me: &PairData, o: &PairData, pair: &Pair, shared: [f64; 3], s: &mut Self::Sum) {
        let [v_grad, diffusion, pv] = shared;
        self.continuity
            .add(me, o, pair, [v_grad, diffusion], &mut s.0);
        if me.fluid {
            self.momentum.add(me, o, pair, [pv, 0.0], &mut s.1);
        }
    }
}

/// How many pairs the loop evaluates at once ([`crate::lanes`]); the
/// default is the widest this machine runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Width {
    /// One pair at a time (f64).
    One,
    /// Four at a time in AVX registers (a particle's last group padded).
    Avx4,
}

impl Width {
    /// Pairs per group of the pair loop.
    fn lanes(self) -> usize {
        match self {
            Width::One => 1,
            Width::Avx4 => 4,
        }
    }
}

impl Default for Width {
    fn default() -> Width {
        match lanes::avx_available() {
            true => Width::Avx4,
            false => Width::One,
        }
    }
}

/// The pairs of the last evaluating pass, kept for the later passes over
/// the same positions and smoothing lengths, which replay the pairs and
/// their kernel factors instead of testing every candidate and evaluating
/// the kernel again (same pairs, same factors: the sums are bit-identical to
/// an evaluation).
///
/// Per candidate slot of the [`NeighbourList`], for the slots (i, j) with
/// i < j (each pair once): whether the pair is within the support, its
/// kernel factor and the shared part of the current pass. Per particle i,
/// in the first `count[i]` slots of its candidate range (a particle has at
/// most as many pairs as candidates): its pairs in candidate order, as the
/// neighbour j and the slot that holds the pair (i's own for j > i, the
/// mate slot in j's row for j < i).
#[derive(Debug, Default)]
pub struct PairCache {
    /// True when the slot's pair is within the support.
    inside: Vec<bool>,
    /// grad_i W_ij / x_ij of the slot's pair, 1/m^4.
    f: Vec<f64>,
    /// The slot pair's [`PairInteraction::shared`] of the current pass.
    shared: SharedSlots,
    /// Neighbour j of each of i's pairs.
    pair_j: Vec<u32>,
    /// The slot holding each of i's pairs.
    pair_slot: Vec<u32>,
    /// Pairs per particle.
    count: Vec<u32>,
    /// The list's upper pairs in groups of [`Width::lanes`], for the list
    /// build the pairs were recorded for.
    groups: Groups,
    /// The list build the pairs were recorded for.
    recorded_for: Option<u64>,
    /// Particles whose pairs changed at this evaluation (a pair entered or
    /// left the support): only they are recorded again.
    changed: Vec<AtomicBool>,
    valid: bool,
    /// Pairs evaluated at once (the same bits at every width).
    width: Width,
}

impl Clone for PairCache {
    /// The same pairs; the copy records all of them again at its next
    /// evaluation (the same records: a recording depends on the state only).
    fn clone(&self) -> Self {
        PairCache {
            inside: self.inside.clone(),
            f: self.f.clone(),
            shared: self.shared.clone(),
            pair_j: self.pair_j.clone(),
            pair_slot: self.pair_slot.clone(),
            count: self.count.clone(),
            groups: self.groups.clone(),
            recorded_for: None,
            changed: Vec::new(),
            // Records again means evaluates again: a replay needs this build's records.
            valid: false,
            width: self.width,
        }
    }
}

impl PairCache {
    /// Forgets the pairs (after a drift, a change of h or a new list).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }
    /// True when a replay is possible.
    pub fn is_valid(&self) -> bool {
        self.valid
    }
}

/// `LANES` upper pairs (i, j > i) of one particle i, evaluated together:
/// their neighbours j and their slots in the block's per-slot arrays, the
/// last pair repeated in the lanes beyond i's last (see [`lane_slots`]).
/// Checked in range when the groups are built ([`Groups::build`]), so that
/// the pass reads and writes them unchecked.
#[derive(Debug, Clone, Copy, Default)]
struct Group {
    i: u32,
    j: [u32; MAX_LANES],
    /// Slots counted from the block's first.
    k: [u32; MAX_LANES],
}

/// Every particle's upper pairs in groups, block after block: one flat loop
/// over a block's groups rather than a loop over each particle's, whose
/// exit (after two or three groups) mispredicted about once a particle
/// (cachegrind: 3.3 M of the physical case's 9.1 M) and kept the
/// processor from overlapping one particle's divisions with the next's.
#[derive(Debug, Clone, Default)]
struct Groups {
    groups: Vec<Group>,
    /// Block b's groups are `groups[start[b]..start[b + 1]]`.
    start: Vec<u32>,
}

impl Groups {
    /// The groups of `list`'s upper pairs for `lanes` pairs at a time.
    fn build(&mut self, list: &NeighbourList, lanes: usize) {
        let n = list.particles();
        let particles = |b: usize| b * BLOCK..((b + 1) * BLOCK).min(n);
        // Each block's count first, so that the blocks fill their own part
        // of one array in parallel.
        let counts: Vec<u32> = (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let groups = particles(b).map(|i| list.upper(i).len().div_ceil(lanes));
                groups.sum::<usize>() as u32
            })
            .collect();
        self.start.clear();
        self.start.push(0);
        let mut total = 0;
        for count in counts {
            total += count;
            self.start.push(total);
        }
        self.groups.resize(total as usize, Group::default());
        let ends = self.start[1..].iter().map(|&end| end as usize);
        split_at_ends(&mut self.groups, ends)
            .into_par_iter()
            .enumerate()
            .for_each(|(b, groups)| {
                let base = list.offset(b * BLOCK);
                let mut groups = groups.iter_mut();
                for i in particles(b) {
                    let row = list.offset(i)..list.offset(i + 1);
                    for (ks, group) in list.upper(i).chunks(lanes).zip(&mut groups) {
                        let slots = lane_slots(ks).map(|k| row.start + k);
                        // What the pass's unchecked accesses rely on (once per
                        // list build): each slot in i's row, so in block b's
                        // slots, and each neighbour a particle of the list.
                        assert!(
                            slots
                                .iter()
                                .all(|&s| row.contains(&s) && list.candidate(s) < n),
                            "an upper candidate outside the list"
                        );
                        *group = Group {
                            i: i as u32,
                            j: slots.map(|s| list.candidate(s) as u32),
                            k: slots.map(|s| (s - base) as u32),
                        };
                    }
                }
                debug_assert!(groups.next().is_none(), "a block's groups miscounted");
            });
    }

    /// Block b's groups.
    fn of_block(&self, b: usize) -> &[Group] {
        &self.groups[self.start[b] as usize..self.start[b + 1] as usize]
    }
}

/// Runs one pass of the pair loop over all particles (in parallel on the
/// current rayon pool, in blocks of [`BLOCK`] particles) and writes each
/// particle's sum into `out`. First every pair's shared part is computed
/// once, from its lower index; then each particle gathers its sum over its
/// pairs in candidate order. With a valid `cache` the pairs and their kernel
/// factors are replayed from it; otherwise the candidates are tested and the
/// pairs within the support recorded.
pub fn pair_sums<K: Kernel, I: PairInteraction>(
    kernel: &K,
    list: &NeighbourList,
    data: &[PairData],
    interaction: &I,
    out: &mut [I::Sum],
    cache: &mut PairCache,
) {
    let width = cache.width;
    let replay = cache.valid;
    let n = data.len();
    let slots = list.slots();
    cache.inside.resize(slots, false);
    cache.f.resize(slots, 0.0);
    I::Shared::slots(&mut cache.shared).resize(slots, I::Shared::default());
    cache.pair_j.resize(slots, 0);
    cache.pair_slot.resize(slots, 0);
    cache.count.resize(n, 0);
    cache.changed.resize_with(n, AtomicBool::default);
    // Records are for one list build: a new build records every particle.
    let all_new = cache.recorded_for != Some(list.generation());
    // The gather trusts the recorded slots (see `gather`): they must be
    // this build's, over these particles.
    assert!(!(replay && all_new), "a replay over another list's pairs");
    assert_eq!(
        n,
        list.particles(),
        "pair data for another list's particles"
    );
    if !replay {
        cache.recorded_for = Some(list.generation());
    }
    if all_new {
        cache.groups.build(list, width.lanes());
    }
    let PairCache {
        inside,
        f,
        shared,
        pair_j,
        pair_slot,
        count,
        changed,
        valid,
        groups,
        ..
    } = cache;
    let shared = I::Shared::slots(shared);
    let changed = &changed[..];
    // Each pair's shared part, from its lower index.
    let pass = Pass {
        kernel,
        data,
        interaction,
        changed,
        groups,
    };
    list.split_at_blocks(inside)
        .into_par_iter()
        .zip(list.split_at_blocks(f))
        .zip(list.split_at_blocks(shared))
        .enumerate()
        .with_max_len(PAIR_BLOCKS_MAX_LEN)
        .for_each(|(b, ((inside, f), shared))| {
            pass.shared_of_block(width, replay, b, (inside, f, shared));
        });
    // Each particle's sum over its pairs, recorded first when evaluating
    // (one pass: a particle's records are its block's own).
    let (inside, f, shared) = (&inside[..], &f[..], &shared[..]);
    list.split_at_blocks(pair_j)
        .into_par_iter()
        .zip(list.split_at_blocks(pair_slot))
        .zip(count.par_chunks_mut(BLOCK))
        .zip(out.par_chunks_mut(BLOCK))
        .enumerate()
        .with_max_len(PAIR_BLOCKS_MAX_LEN)
        .for_each(|(b, (((js, slots), counts), sums))| {
            let base = list.offset(b * BLOCK);
            for (k, (count, sum)) in counts.iter_mut().zip(sums).enumerate() {
                let i = b * BLOCK + k;
                let own = list.offset(i) - base..list.offset(i + 1) - base;
                let (js, slots) = (&mut js[own.clone()], &mut slots[own]);
                // At a new list every particle is recorded; else only those
                // whose pairs changed (their records are what a new
                // recording would write).
                if !replay && (take_flag(&changed[i]) || all_new) {
                    *count = record_pairs(list, inside, i, js, slots);
                }
                let pairs = recorded(js, slots, *count);
                *sum = gather(data, interaction, i, pairs, f, shared);
            }
        });
    *valid = true;
}

/// The flag's value, cleared: a load, and a store only when it was set
/// (nearly never), where a swap is a locked exchange for every particle of
/// every evaluation. Each particle's flag is taken by the one thread that
/// records it, after the evaluation that set it has joined.
#[inline(always)]
fn take_flag(flag: &AtomicBool) -> bool {
    let set = flag.load(Ordering::Relaxed);
    if set {
        flag.store(false, Ordering::Relaxed);
    }
    set
}

/// A particle's recorded pairs, the first `count` of its row's records
/// `js` and `slots`: (neighbour j, slot holding the pair).
#[inline(always)]
fn recorded<'a>(
    js: &'a [u32],
    slots: &'a [u32],
    count: u32,
) -> impl Iterator<Item = (usize, usize)> + 'a {
    let count = count as usize;
    js[..count]
        .iter()
        .zip(&slots[..count])
        .map(|(&j, &slot)| (j as usize, slot as usize))
}

/// The geometry of pair (i, j) from i's side, with kernel factor `f`.
#[inline(always)]
fn pair_of<L: Lanes>(me: &PairData<L>, o: &PairData<L>, f: L) -> Pair<L> {
    let dx = me.x - o.x;
    let dy = me.y - o.y;
    Pair {
        dx,
        dy,
        r2: dx * dx + dy * dy,
        h: L::splat(0.5) * (me.h + o.h),
        f,
    }
}

/// Particle i's slots (its candidate range) of the per-slot arrays: whether
/// within the support, kernel factor, shared part.
type OwnSlots<'a, S> = (&'a mut [bool], &'a mut [f64], &'a mut [S]);

/// What the shared-part step of one pass reads.
struct Pass<'a, K, I> {
    kernel: &'a K,
    data: &'a [PairData],
    interaction: &'a I,
    /// Particles whose pairs changed (see [`PairCache`]).
    changed: &'a [AtomicBool],
    /// The list's upper pairs in groups of the pass's width.
    groups: &'a Groups,
}

impl<K: Kernel, I: PairInteraction> Pass<'_, K, I> {
    /// The shared parts of block b's pairs with `width` pairs at a time,
    /// replayed or evaluated; `slots` are the block's candidate slots.
    fn shared_of_block(&self, width: Width, replay: bool, b: usize, slots: OwnSlots<I::Shared>) {
        match width {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the guard checks that this machine has AVX (the
            // standard library caches the answer: one load a block).
            Width::Avx4 if lanes::avx_available() => unsafe {
                self.shared_of_block_avx(replay, b, slots)
            },
            // Width::default() never picks AVX lanes where they are absent,
            // and the tests ask for them only where they are present.
            Width::Avx4 => unreachable!("AVX lanes on a machine without AVX"),
            Width::One => self.shared_of_block_in::<f64>(replay, b, slots),
        }
    }

    /// [`Pass::shared_of_block_in`] in AVX lanes.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn shared_of_block_avx(&self, replay: bool, b: usize, slots: OwnSlots<I::Shared>) {
        self.shared_of_block_in::<lanes::F64x4>(replay, b, slots);
    }

    /// [`Pass::shared_of_block`] in lanes `L` (inlined into its caller, so
    /// that the AVX one is compiled with the feature): the block's groups
    /// of `L::COUNT` upper pairs.
    #[inline(always)]
    fn shared_of_block_in<L: Lanes>(
        &self,
        replay: bool,
        b: usize,
        (inside, f, shared): OwnSlots<I::Shared>,
    ) {
        let groups = self.groups.of_block(b);
        // i's record in every lane, loaded again for each group: a branch
        // on a new i would mispredict as the particle loop's exit did.
        let me = |g: &Group| PairData::<L>::from_lanes(|_| &self.data[g.i as usize]);
        match replay {
            true => groups.iter().for_each(|g| {
                self.replay_group(&me(g), g, f, &mut *shared);
            }),
            false => groups.iter().for_each(|g| {
                let slots = (&mut *inside, &mut *f, &mut *shared);
                self.evaluate_group(&me(g), g, slots);
            }),
        }
    }

    /// Group g's neighbours, one per lane.
    #[inline(always)]
    fn neighbours_of<L: Lanes>(&self, g: &Group) -> PairData<L> {
        // SAFETY: g.j[l] < list.particles() (checked at `Groups::build` for
        // this list build) == data.len() (asserted by `pair_sums`).
        PairData::<L>::from_lanes(|l| unsafe { self.data.get_unchecked(g.j[l] as usize) })
    }

    /// Tests group g's pairs (i, j > i) (the lower ones are j's to test)
    /// against the support and records, for every one, whether it is
    /// within, its kernel factor and its shared part (those of a candidate
    /// outside are never gathered) in the block's slots; `me` is i in every
    /// lane. A pair that entered or left the support marks both its
    /// particles `changed`.
    #[inline(always)]
    fn evaluate_group<L: Lanes>(
        &self,
        me: &PairData<L>,
        g: &Group,
        (inside, f, shared): OwnSlots<I::Shared>,
    ) {
        let o = self.neighbours_of::<L>(g);
        let mut pair = pair_of(me, &o, L::splat(0.0));
        let reach = L::splat(self.kernel.support_factor()) * pair.h;
        let within = L::mask_bits(pair.r2.lt(reach * reach));
        // hbar = h_i exactly when h_j = h_i: then 1/hbar is i's 1/h, and
        // when every lane's is (always with a static h) there is no division
        // (and, counted, a quarter fewer mispredicts than the bare select).
        let same_h = o.h.equals(me.h);
        let inv_h = match L::mask_bits(same_h) == L::ALL {
            true => me.inv_h,
            false => L::select(same_h, me.inv_h, L::splat(1.0) / pair.h),
        };
        pair.f = self.kernel.gradient_factor_lanes(pair.r2.sqrt(), inv_h);
        let parts = I::Shared::lanes(&self.interaction.shared_lanes(me, &o, &pair));
        let factors = pair.f.to_array();
        for l in 0..L::COUNT {
            let k = g.k[l] as usize;
            let within = within >> l & 1 == 1;
            // SAFETY: k is in the block's slots (checked at `Groups::build`;
            // the block's slices are its slots, `NeighbourList::split_at_blocks`).
            let inside = unsafe { inside.get_unchecked_mut(k) };
            if within != *inside {
                *inside = within;
                self.changed[g.i as usize].store(true, Ordering::Relaxed);
                self.changed[g.j[l] as usize].store(true, Ordering::Relaxed);
            }
            // SAFETY: as for `inside`.
            unsafe {
                (*f.get_unchecked_mut(k), *shared.get_unchecked_mut(k)) = (factors[l], parts[l])
            };
        }
    }

    /// The shared parts of group g's pairs from their recorded kernel
    /// factors, into the block's slots. Candidates outside the support are
    /// computed with the factor of their evaluation (their shared parts are
    /// never gathered): nearly every candidate is inside, and a fixed
    /// grouping keeps the loop free of data-dependent branches.
    #[inline(always)]
    fn replay_group<L: Lanes>(
        &self,
        me: &PairData<L>,
        g: &Group,
        f: &[f64],
        shared: &mut [I::Shared],
    ) {
        let o = self.neighbours_of::<L>(g);
        // SAFETY (here and below): g.k[l] is in the block's slots (checked
        // at `Groups::build`; the block's slices are its slots).
        let factor = L::from_fn(|l| unsafe { *f.get_unchecked(g.k[l] as usize) });
        let parts = self
            .interaction
            .shared_lanes(me, &o, &pair_of(me, &o, factor));
        let parts = I::Shared::lanes(&parts);
        for (l, part) in parts.into_iter().enumerate().take(L::COUNT) {
            unsafe { *shared.get_unchecked_mut(g.k[l] as usize) = part };
        }
    }
}

/// The slots of a group of `ks.len()` (1 to `MAX_LANES`) candidates one per
/// lane, the last one repeated in the lanes beyond them: a full group of
/// lanes whose extra lanes compute and store the last candidate's values
/// again (the same bits), so that the lane loops have one trip count and
/// no branch on the group's size.
#[inline(always)]
fn lane_slots(ks: &[u32]) -> [usize; MAX_LANES] {
    debug_assert!(!ks.is_empty(), "an empty group of candidates");
    let last = ks.len() - 1;
    std::array::from_fn(|l| ks[l.min(last)] as usize)
}

/// Records particle i's pairs within the support, in candidate order, in
/// the first slots of `js` and `slots` (i's candidate range); returns how
/// many.
#[inline]
fn record_pairs(
    list: &NeighbourList,
    inside: &[bool],
    i: usize,
    js: &mut [u32],
    slots: &mut [u32],
) -> u32 {
    let first = list.offset(i);
    let mut n = 0;
    for (k, &j) in list.candidates(i).iter().enumerate() {
        let slot = if j as usize > i {
            first + k
        } else {
            list.mate(first + k)
        };
        if inside[slot] {
            // What the gather's unchecked reads rely on: checked here, where
            // a pair is recorded (rarely), not at every read.
            assert!(
                (j as usize) < list.particles() && slot < list.slots(),
                "a candidate outside the list"
            );
            (js[n], slots[n]) = (j, slot as u32);
            n += 1;
        }
    }
    n as u32
}

/// The sum of particle i over its pairs, in candidate order, each from its
/// slot's shared part (mirrored for a lower neighbour, whose slot it is).
#[inline]
fn gather<I: PairInteraction>(
    data: &[PairData],
    interaction: &I,
    i: usize,
    pairs: impl Iterator<Item = (usize, usize)>,
    f: &[f64],
    shared: &[I::Shared],
) -> I::Sum {
    let me = &data[i];
    let mut s = I::Sum::default();
    if interaction.skips(me) {
        return s;
    }
    for (j, slot) in pairs {
        // SAFETY: `pairs` are i's recorded pairs, each checked at its
        // recording (`record_pairs`) to have j < list.particles() and slot
        // < list.slots(); `pair_sums` records for the list build it is given
        // (a replay over another build panics; build numbers are unique),
        // asserts data.len() == list.particles() and sizes `f` and `shared`
        // to list.slots(). Three bounds checks a pair were a quarter of the
        // gather's instructions. One index for both sides: with two, the
        // compiler keeps a (mispredicted) branch on j > i even where the
        // mirror is the identity.
        let (o, part, factor) = unsafe {
            (
                data.get_unchecked(j),
                *shared.get_unchecked(slot),
                *f.get_unchecked(slot),
            )
        };
        let part = match j > i {
            true => part,
            false => interaction.mirror(part),
        };
        interaction.add(me, o, &pair_of(me, o, factor), part, &mut s);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicSpline;
    use crate::neighbours::CellGrid;
    use crate::particles::{Particles, kind};

    const D0: f64 = 0.01;
    const H: f64 = 1.2 * D0;

    /// Two particles d0 apart along x: i at (d0, 0) at rest, j at (0, 0)
    /// moving towards it at 1 m/s, both rho = 1000 kg/m^3, m = rho d0^2 =
    /// 0.1 kg/m (V = 1e-4 m^2), P = 1000 Pa, c = 10 m/s, Paper split.
    fn pair_by_hand() -> (PairData, PairData, Pair) {
        let particle = |x: f64, vx: f64| {
            let [
                pressure_own_1,
                pressure_mate_1,
                pressure_own_2,
                pressure_mate_2,
            ] = PressureSplit::Paper.factors(1000.0, 1000.0);
            PairData {
                x,
                vx,
                h: H,
                inv_h: 1.0 / H,
                m: 0.1,
                vol: 1e-4,
                rho: 1000.0,
                c: 10.0,
                pressure_own_1,
                pressure_mate_1,
                pressure_own_2,
                pressure_mate_2,
                fluid: true,
                ..PairData::default()
            }
        };
        let (me, o) = (particle(D0, 0.0), particle(0.0, 1.0));
        // q = r / h = 1 / 1.2 < 1, so theta'(q)/q = -3 + 2.25 q = -1.125 and
        // f = C_2D / h^4 (-1.125) = 0.454728408833987 / 2.0736e-8 (-1.125)
        // = -2.4670595097330004e7 1/m^4 (Python floats).
        let f = CubicSpline.gradient_factor(D0, H);
        assert!((f / -2.467_059_509_733_000_4e7 - 1.0).abs() < 1e-14, "{f}");
        let pair = Pair {
            dx: D0,
            dy: 0.0,
            r2: D0 * D0,
            h: H,
            f,
        };
        (me, o, pair)
    }

    /// v_ij = (-1, 0), x_ij = (0.01, 0): v_ij . x_ij = -0.01 m^2/s, so
    /// v_ij . grad_i W_ij = -0.01 f = 246,705.95097330003 1/(m^2 s);
    /// Eq. (1): drho_i/dt = rho_i V_j (that) = 1000 (1e-4) 246,705.95 =
    /// 24,670.595097330002 kg/(m^3 s) > 0: the pair closes, i is compressed.
    #[test]
    fn continuity_of_one_approaching_pair_by_hand() {
        let (me, o, pair) = pair_by_hand();
        let v_grad = velocity_divergence_term(&me, &o, &pair);
        assert!(
            (v_grad / 246_705.950_973_300_03 - 1.0).abs() < 1e-14,
            "{v_grad}"
        );
        let mut sums = DivergenceSums::default();
        Continuity::<NoDiffusion>::default().add_pair(&me, &o, &pair, &mut sums);
        assert!((sums.vol_div / 24.670_595_097_330_004 - 1.0).abs() < 1e-14);
        // m_j (v_ij . grad W) = 0.1 (246,705.95) = 24,670.595 kg/(m^2 s).
        assert!((sums.mass_div / 24_670.595_097_330_006 - 1.0).abs() < 1e-14);
        assert_eq!(sums.diffusion, 0.0);
        let drho = density_rate(me.rho, &sums);
        assert!(
            (drho / 24_670.595_097_330_002 - 1.0).abs() < 1e-14,
            "{drho}"
        );
    }

    /// Eq. (15) without viscosity: (P_i + P_j) / (rho_i rho_j) = 2000 / 1e6
    /// = 2e-3 m^5/(kg s^2); dv_i/dt = -m_j (2e-3) f x_ij = -0.1 (2e-3)
    /// (-2.4670595e7) (0.01) = +49.341190194660015 m/s^2 along x (i is pushed
    /// away from j), and -g along y.
    ///
    /// With the Monaghan viscosity, linear coefficient 0.1: phi = h v.r /
    /// (r^2 + 0.01 h^2) = 0.012 (-0.01) / (1e-4 + 1.44e-6) =
    /// -1.1829652996845426, Pi = -0.1 c phi / rho = 1.1829652996845426e-3,
    /// so dv_i/dt = 0.1 (2e-3 + Pi) 2.4670595e7 (0.01) = 78.52564811736902 m/s^2.
    #[test]
    fn momentum_of_one_approaching_pair_by_hand() {
        let (me, o, pair) = pair_by_hand();
        let momentum = |linear| Momentum {
            viscosity: ViscosityCoefficients {
                linear,
                quadratic: 0.0,
            },
        };
        for (linear, want) in [(0.0, 49.341_190_194_660_015), (0.1, 78.525_648_117_369_02)] {
            let mut sums = ForceSums::default();
            momentum(linear).add_pair(&me, &o, &pair, &mut sums);
            let [ax, ay] = acceleration(&sums, [0.0, 0.0]);
            assert!((ax / want - 1.0).abs() < 1e-14, "q1 = {linear}: {ax}");
            assert_eq!(ay, -GRAVITY);
            assert_eq!(sums.pairs, 1);
        }
        // A wall particle i gets no sum; a wall's push adds to the pair's.
        assert!(momentum(0.0).skips(&PairData { fluid: false, ..me }));
        let sums = ForceSums {
            ax: 1.0,
            ay: 2.0,
            pairs: 1,
        };
        assert_eq!(acceleration(&sums, [0.5, 20.0]), [1.5, 22.0 - GRAVITY]);
    }

    /// Particle i's sum evaluated from its own side over every candidate
    /// within the support: what each pair computed once must give bit for bit.
    fn from_both_sides<I: PairInteraction>(
        list: &NeighbourList,
        data: &[PairData],
        interaction: &I,
    ) -> Vec<I::Sum> {
        (0..data.len())
            .map(|i| {
                let me = &data[i];
                let mut s = I::Sum::default();
                for &j in list.candidates(i).iter().filter(|_| !interaction.skips(me)) {
                    let o = &data[j as usize];
                    let mut pair = pair_of(me, o, 0.0);
                    if pair.r2 >= (2.0 * pair.h).powi(2) {
                        continue;
                    }
                    let inv_h = if o.h == me.h { me.inv_h } else { 1.0 / pair.h };
                    pair.f = CubicSpline.gradient_factor_of_inverse(pair.r2.sqrt(), inv_h);
                    interaction.add_pair(me, o, &pair, &mut s);
                }
                s
            })
            .collect()
    }

    /// A jittered lattice of fluid with three rows of wall particles below
    /// it, velocities and densities jittered; with `varied_h` every third
    /// particle has a 10 % larger h (pairs of unequal h). Returns its
    /// neighbour list and pair data.
    fn jittered_lattice(varied_h: bool) -> (NeighbourList, Vec<PairData>) {
        let mut p = Particles::default();
        let mut uniform = crate::test_support::uniform(99);
        let mut jitter = || (uniform() - 0.5) * 0.2 * D0;
        for row in -3..10 {
            for col in 0..12 {
                let which = if row < 0 { kind::WALL } else { kind::FLUID };
                let at = [
                    (col as f64 + 0.5) * D0 + jitter(),
                    (row as f64 + 0.5) * D0 + jitter(),
                ];
                let h = if varied_h && (row + col) % 3 == 0 {
                    1.1 * H
                } else {
                    H
                };
                p.push(which, at, 1000.0 + jitter(), h, 0.1);
            }
        }
        let mut grid = CellGrid::default();
        grid.rebuild(&mut p, 2.2 * H + 0.1 * D0);
        let mut list = NeighbourList::default();
        list.build(&grid, &p, 2.0, 0.1 * D0);
        let data: Vec<PairData> = (0..p.len())
            .map(|i| PairData {
                x: p.x[i],
                y: p.y[i],
                vx: jitter() * 100.0,
                vy: jitter() * 100.0,
                h: p.h[i],
                inv_h: 1.0 / p.h[i],
                m: p.m[i],
                vol: p.m[i] / p.rho[i],
                rho: p.rho[i],
                c: 10.0,
                pressure_own_1: 1.0,
                pressure_mate_1: 1e-3,
                pressure_own_2: 1e-3,
                pressure_mate_2: 1.0,
                fluid: p.kind[i] == kind::FLUID,
            })
            .collect();
        (list, data)
    }

    /// The AVX pass (four pairs at a time) gives the bits of the one-lane
    /// pass, evaluating and replaying, for both kernels, every interaction
    /// and diffusion model, pairs of unequal h and wall particles.
    #[test]
    fn four_lanes_give_the_bits_of_one() {
        if Width::default() != Width::Avx4 {
            eprintln!("no AVX on this machine: only the one-lane pass runs");
            return;
        }
        fn same<K: Kernel, I: PairInteraction>(kernel: &K, interaction: &I)
        where
            I::Sum: std::fmt::Debug,
        {
            let (list, data) = jittered_lattice(true);
            let mut sums = [vec![I::Sum::default(); data.len()], vec![]];
            sums[1] = sums[0].clone();
            for (sums, width) in sums.iter_mut().zip([Width::One, Width::Avx4]) {
                let mut cache = PairCache {
                    width,
                    ..PairCache::default()
                };
                pair_sums(kernel, &list, &data, interaction, sums, &mut cache);
                let evaluated = format!("{sums:?}");
                pair_sums(kernel, &list, &data, interaction, sums, &mut cache);
                assert_eq!(evaluated, format!("{sums:?}"), "replay at {width:?}");
            }
            // Debug prints every f64 exactly (and -0.0 apart from 0.0).
            assert_eq!(format!("{:?}", sums[0]), format!("{:?}", sums[1]));
        }
        fn every_interaction<K: Kernel + Copy>(kernel: K) {
            let momentum = Momentum {
                viscosity: ViscosityCoefficients {
                    linear: 0.1,
                    quadratic: 1.0,
                },
            };
            let fourtakas = crate::diffusion::Fourtakas {
                delta_c0: 1.2,
                hydrostatic_gradient: 0.68,
            };
            let molteni = crate::diffusion::Molteni { delta_c0: 1.2 };
            same(&kernel, &momentum);
            same(&kernel, &Continuity::<NoDiffusion>::default());
            same(
                &kernel,
                &Continuity {
                    diffusion: fourtakas,
                },
            );
            let both = ContinuityAndMomentum {
                continuity: Continuity { diffusion: molteni },
                momentum,
            };
            same(&kernel, &both);
            same(&kernel, &crate::shepard::Shepard { kernel });
        }
        every_interaction(CubicSpline);
        every_interaction(crate::kernel::WendlandC2);
    }

    /// Replaying the recorded pairs gives the bits of an evaluation for both
    /// interactions, on a jittered lattice with wall particles below it; and
    /// either gives the bits of every pair evaluated from both sides (the
    /// shared parts, the mirrored diffusion included, lose nothing).
    /// The groups hold each particle's upper pairs in row order, four to a
    /// group, block by block, a short group padded with its last pair, and
    /// every slot counted from its block's first.
    #[test]
    fn groups_hold_every_upper_pair_once_in_row_order() {
        let (list, data) = jittered_lattice(true);
        let mut groups = Groups::default();
        groups.build(&list, 4);
        for b in 0..data.len().div_ceil(BLOCK) {
            let base = list.offset(b * BLOCK);
            let mut seen: Vec<Vec<(u32, u32)>> = vec![vec![]; data.len()];
            for g in groups.of_block(b) {
                let i = g.i as usize;
                assert_eq!(i / BLOCK, b, "particle {i} in block {b}");
                let lanes: Vec<_> = g.j.iter().zip(&g.k).map(|(&j, &k)| (j, k)).collect();
                let last = lanes.iter().position(|p| *p == lanes[3]).expect("a lane");
                let real = last + 1;
                assert!(lanes[real..].iter().all(|p| *p == lanes[3]), "{lanes:?}");
                seen[i].extend(&lanes[..real]);
            }
            for (i, seen) in seen.iter().enumerate().skip(b * BLOCK).take(BLOCK) {
                let want: Vec<(u32, u32)> = list
                    .upper(i)
                    .iter()
                    .map(|&k| {
                        let slot = list.offset(i) + k as usize;
                        (list.candidate(slot) as u32, (slot - base) as u32)
                    })
                    .collect();
                assert_eq!(*seen, want, "particle {i}");
            }
        }
    }

    /// A cache trusts the slots it recorded for a list build (the pass reads
    /// them unchecked): another list built as often, over other particles,
    /// must not pass for that build. Two lists built once each shared build
    /// number 1 before builds were numbered across lists.
    #[test]
    #[should_panic(expected = "a replay over another list's pairs")]
    fn a_cache_never_replays_over_another_lists_build() {
        let (list, data) = jittered_lattice(false);
        let (other, other_data) = jittered_lattice(true);
        assert_ne!(list.generation(), other.generation());
        let continuity = Continuity::<NoDiffusion>::default();
        let mut sums = vec![DivergenceSums::default(); data.len()];
        let mut cache = PairCache::default();
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &continuity,
            &mut sums,
            &mut cache,
        );
        assert!(cache.is_valid());
        pair_sums(
            &CubicSpline,
            &other,
            &other_data,
            &continuity,
            &mut sums,
            &mut cache,
        );
    }

    #[test]
    fn a_replay_gives_the_bits_of_an_evaluation() {
        let (list, data) = jittered_lattice(false);
        let n = data.len();
        let momentum = Momentum {
            viscosity: ViscosityCoefficients {
                linear: 0.1,
                quadratic: 1.0,
            },
        };
        let continuity = Continuity::<NoDiffusion>::default();
        let (mut evaluated, mut replayed) = (vec![ForceSums::default(); n], vec![]);
        let mut cache = PairCache::default();
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &momentum,
            &mut evaluated,
            &mut cache,
        );
        assert!(cache.is_valid());
        replayed.resize(n, ForceSums::default());
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &momentum,
            &mut replayed,
            &mut cache,
        );
        assert_eq!(evaluated, replayed);
        let mut from_replay = vec![DivergenceSums::default(); n];
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &continuity,
            &mut from_replay,
            &mut cache,
        );
        cache.invalidate();
        let mut from_evaluation = vec![DivergenceSums::default(); n];
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &continuity,
            &mut from_evaluation,
            &mut cache,
        );
        assert_eq!(from_replay, from_evaluation);
        assert!(evaluated.iter().any(|s| s.pairs > 10));
        assert_eq!(evaluated, from_both_sides(&list, &data, &momentum));
        assert_eq!(from_evaluation, from_both_sides(&list, &data, &continuity));
        let diffusive = Continuity {
            diffusion: crate::diffusion::Fourtakas {
                delta_c0: 1.2,
                hydrostatic_gradient: 0.68,
            },
        };
        let mut with_diffusion = vec![DivergenceSums::default(); n];
        pair_sums(
            &CubicSpline,
            &list,
            &data,
            &diffusive,
            &mut with_diffusion,
            &mut cache,
        );
        assert_eq!(with_diffusion, from_both_sides(&list, &data, &diffusive));
        assert!(with_diffusion.iter().any(|s| s.diffusion != 0.0));
        // Both in one pass, evaluated and replayed: the two passes' bits.
        let both = ContinuityAndMomentum {
            continuity: diffusive,
            momentum,
        };
        for evaluate in [true, false] {
            if evaluate {
                cache.invalidate();
            }
            let mut fused = vec![Default::default(); n];
            pair_sums(&CubicSpline, &list, &data, &both, &mut fused, &mut cache);
            let (divergence, forces): (Vec<_>, Vec<_>) = fused.into_iter().unzip();
            assert_eq!(
                (divergence, forces),
                (with_diffusion.clone(), evaluated.clone())
            );
        }

        // A drift within the skin: pairs enter and leave the support; the
        // cache re-records only the particles they belong to, and gives
        // what a fresh cache gives.
        let mut moved = data.clone();
        for (k, d) in moved.iter_mut().enumerate() {
            let a = k as f64 * 2.399;
            d.x += 0.049 * D0 * a.cos();
            d.y += 0.049 * D0 * a.sin();
        }
        cache.invalidate();
        let mut kept = vec![ForceSums::default(); n];
        pair_sums(
            &CubicSpline,
            &list,
            &moved,
            &momentum,
            &mut kept,
            &mut cache,
        );
        let mut fresh = vec![ForceSums::default(); n];
        let mut new_cache = PairCache::default();
        pair_sums(
            &CubicSpline,
            &list,
            &moved,
            &momentum,
            &mut fresh,
            &mut new_cache,
        );
        assert_eq!(kept, fresh);
        assert_eq!(kept, from_both_sides(&list, &moved, &momentum));
        let pairs = |sums: &[ForceSums]| sums.iter().map(|s| s.pairs).collect::<Vec<_>>();
        assert_ne!(
            pairs(&kept),
            pairs(&evaluated),
            "no pair crossed the support"
        );
        // And the replay of the moved positions, which computes the
        // candidates outside with the factors their evaluation stored.
        let mut replayed = vec![ForceSums::default(); n];
        pair_sums(
            &CubicSpline,
            &list,
            &moved,
            &momentum,
            &mut replayed,
            &mut cache,
        );
        assert_eq!(replayed, fresh);
    }
}
