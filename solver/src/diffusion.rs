//! Density diffusion in the continuity equation (delta-SPH), beyond the
//! paper: the paper blames its pressure noise on the lack of a density
//! filter; these terms are the usual cure in weakly compressible SPH.
//!
//! drho_i/dt = (Eq. (1)) + delta h c0 sum_j psi_ij . grad_i W_ij V_j, with
//! psi_ij = 2 (rho_j - rho_i) x_ji / |x_ji|^2 and x_ji = x_j - x_i
//! (Molteni and Colagrossi 2009, Comput. Phys. Commun. 180, 861-872).
//! The direction matters: with
//! x_ij = x_i - x_j in place of x_ji the term would sharpen density jumps
//! instead of smoothing them (the test `a_density_bump_is_smoothed` proves
//! the sign). With grad_i W_ij = x_ij F (F = (dW/dr)/r < 0) the pair term is
//! psi_ij . grad_i W_ij = -2 (rho_j - rho_i) F.
//!
//! Applied to fluid-fluid pairs only (as DualSPHysics does with dynamic
//! boundary particles, whose densities are not a smooth continuation of the
//! fluid's); h is the pair's hbar, c0 the sound speed at rho0.

use crate::lanes::Lanes;
use crate::rates::{Pair, PairData};

/// The density-diffusion term of one pair, added to drho_i/dt.
/// Implementors are small `Copy` values so that the continuity pass is
/// monomorphised per model ([`NoDiffusion`] compiles to nothing).
///
/// Every model here is `part_ij V_j` with `part_ij = -part_ji` bit for bit
/// (it is a density difference times factors symmetric in i and j): the pair
/// loop computes `part` once per pair and gives j its negation.
pub trait DensityDiffusion: Copy + Send + Sync {
    /// The antisymmetric part of pair (i, j), kg/m^5 (times V_j: the
    /// rate), lane by lane ([`crate::lanes`]).
    fn part<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> L;
    /// The rate of pair (i, j) from its part and V_j = m_j / rho_j (m^2),
    /// kg/(m^3 s).
    #[inline(always)]
    fn rate_of_part(&self, part: f64, vol_j: f64) -> f64 {
        part * vol_j
    }
    /// Contribution of pair (i, j) to drho_i/dt, kg/(m^3 s).
    #[inline(always)]
    fn rate(&self, me: &PairData, o: &PairData, pair: &Pair) -> f64 {
        self.rate_of_part(self.part(me, o, pair), o.vol)
    }
}

/// No density diffusion: Eq. (1) alone.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoDiffusion;

impl DensityDiffusion for NoDiffusion {
    #[inline(always)]
    fn part<L: Lanes>(&self, _me: &PairData<L>, _o: &PairData<L>, _pair: &Pair<L>) -> L {
        L::splat(0.0)
    }
    #[inline(always)]
    fn rate_of_part(&self, _part: f64, _vol_j: f64) -> f64 {
        0.0
    }
}

/// Molteni and Colagrossi (2009) delta-SPH: delta h c0 psi_ij . grad_i W_ij V_j.
#[derive(Debug, Clone, Copy)]
pub struct Molteni {
    /// delta c0, m/s.
    pub delta_c0: f64,
}

/// Molteni and Colagrossi (2009), for one pair:
/// delta h c0 psi_ij . grad_i W_ij V_j = 2 delta h c0 (rho_i - rho_j) F V_j,
/// kg/(m^3 s). `delta_c0` in m/s, `h` (hbar) in m, densities in kg/m^3,
/// `f` = (dW/dr)/r in 1/m^4, `vol_j` = m_j/rho_j in m^2.
#[inline(always)]
pub fn molteni_rate(delta_c0: f64, h: f64, rho_i: f64, rho_j: f64, f: f64, vol_j: f64) -> f64 {
    molteni_part(delta_c0, h, rho_i, rho_j, f) * vol_j
}

/// [`molteni_rate`] without its V_j, kg/m^5: antisymmetric in i and j.
#[inline(always)]
fn molteni_part<L: Lanes>(delta_c0: f64, h: L, rho_i: L, rho_j: L, f: L) -> L {
    L::splat(2.0 * delta_c0) * h * (rho_i - rho_j) * f
}

impl DensityDiffusion for Molteni {
    #[inline(always)]
    fn part<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> L {
        molteni_part(self.delta_c0, pair.h, me.rho, o.rho, pair.f)
    }
}

/// Fourtakas et al. (2019) density diffusion: Molteni's term with the
/// hydrostatic density difference removed, so that a fluid at hydrostatic
/// rest is left unchanged even where its kernel support is truncated (the
/// free surface, the walls), where Molteni's term is not zero.
#[derive(Debug, Clone, Copy)]
pub struct Fourtakas {
    /// delta c0, m/s.
    pub delta_c0: f64,
    /// rho0 g / c0^2, kg/m^4: the hydrostatic density gradient (see
    /// [`hydrostatic_density_difference`]).
    pub hydrostatic_gradient: f64,
}

/// rho^H_ji = rho^H_j - rho^H_i, kg/m^3: the density difference of
/// hydrostatic rest between j and i, i.e. the EOS's density change for the
/// hydrostatic pressure difference rho0 g (y_i - y_j) (Fourtakas et al.
/// 2019), to first order: rho0 g (y_i - y_j) / c0^2, c0 the
/// sound speed at rho0. First order is exact for the linear (Morris) EOS;
/// for Tait the neglected relative term is (gamma - 1)/(2 gamma) rho0 g
/// |y_ij| / B, below 1e-2 of a term that is itself a fraction 1e-3 of rho0
/// over a kernel support (|y_ij| < 2h, B = rho0 c0^2 / 7). `gradient` is
/// rho0 g / c0^2 in kg/m^4, `dy` = y_i - y_j in m.
#[inline(always)]
pub fn hydrostatic_density_difference<L: Lanes>(gradient: f64, dy: L) -> L {
    L::splat(gradient) * dy
}

/// Fourtakas et al. (2019, Comput. Fluids 190, 346-361), for one pair:
/// delta h c0 psi_ij . grad_i W_ij V_j with psi_ij = 2 rho^T_ji x_ji / |x_ji|^2,
/// rho^T_ji = (rho_j - rho_i) - rho^H_ji; that is
/// -2 delta h c0 rho^T_ji F V_j, kg/(m^3 s). Units as [`molteni_rate`];
/// `rho_h_ji` from [`hydrostatic_density_difference`].
#[inline(always)]
pub fn fourtakas_rate(
    delta_c0: f64,
    h: f64,
    rho_i: f64,
    rho_j: f64,
    rho_h_ji: f64,
    f: f64,
    vol_j: f64,
) -> f64 {
    fourtakas_part(delta_c0, h, rho_i, rho_j, rho_h_ji, f) * vol_j
}

/// [`fourtakas_rate`] without its V_j, kg/m^5: antisymmetric in i and j
/// (rho_h_ji changes sign with y_i - y_j).
#[inline(always)]
fn fourtakas_part<L: Lanes>(delta_c0: f64, h: L, rho_i: L, rho_j: L, rho_h_ji: L, f: L) -> L {
    L::splat(-2.0 * delta_c0) * h * ((rho_j - rho_i) - rho_h_ji) * f
}

impl DensityDiffusion for Fourtakas {
    #[inline(always)]
    fn part<L: Lanes>(&self, me: &PairData<L>, o: &PairData<L>, pair: &Pair<L>) -> L {
        let rho_h = hydrostatic_density_difference(self.hydrostatic_gradient, pair.dy);
        fourtakas_part(self.delta_c0, pair.h, me.rho, o.rho, rho_h, pair.f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::{GRAVITY, RHO0};
    use crate::kernel::{CubicSpline, Kernel};

    const D0: f64 = 0.01;
    const H: f64 = 1.2 * D0;
    const C0: f64 = 12.0;

    /// A square lattice nx x ny of spacing D0 with density rho(y) and mass
    /// rho d0^2 (the solver's initial state).
    fn lattice(nx: usize, ny: usize, rho: impl Fn(f64) -> f64) -> Vec<PairData> {
        let mut out = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = ((i as f64 + 0.5) * D0, (j as f64 + 0.5) * D0);
                let r = rho(y);
                out.push(PairData {
                    x,
                    y,
                    h: H,
                    m: r * D0 * D0,
                    vol: D0 * D0,
                    rho: r,
                    ..PairData::default()
                });
            }
        }
        out
    }

    /// The diffusion rate of particle k, summed over every other particle
    /// within the support by brute force.
    fn rate_of(model: &impl DensityDiffusion, data: &[PairData], k: usize) -> f64 {
        let me = &data[k];
        let mut sum = 0.0;
        for (j, o) in data.iter().enumerate() {
            let (dx, dy) = (me.x - o.x, me.y - o.y);
            let r2 = dx * dx + dy * dy;
            if j == k || r2 >= (2.0 * H) * (2.0 * H) {
                continue;
            }
            let f = CubicSpline.gradient_factor(r2.sqrt(), H);
            sum += model.rate(
                me,
                o,
                &Pair {
                    dx,
                    dy,
                    r2,
                    h: H,
                    f,
                },
            );
        }
        sum
    }

    fn models() -> (Molteni, Fourtakas) {
        let delta_c0 = 0.1 * C0;
        (
            Molteni { delta_c0 },
            Fourtakas {
                delta_c0,
                hydrostatic_gradient: RHO0 * GRAVITY / (C0 * C0),
            },
        )
    }

    /// A uniform density has rate 0 for every particle, including the
    /// truncated edges: Molteni's term is exactly 0 (every rho_i - rho_j is
    /// 0); Fourtakas's is the hydrostatic correction alone, so it is tested
    /// in a column at rest instead.
    #[test]
    fn uniform_density_is_unchanged() {
        let data = lattice(8, 8, |_| 1003.0);
        let (molteni, _) = models();
        for k in 0..data.len() {
            assert_eq!(rate_of(&molteni, &data, k), 0.0);
        }
    }

    /// One pair at r = d0 along x: q = 1/1.2, theta'(q)/q = -3 + 2.25 q =
    /// -1.125, so F = C_2D / h^4 (-1.125) = 0.454728 / 2.0736e-8 (-1.125) =
    /// -2.4670595e7 1/m^4. Molteni: 2 (1.2) (0.012) (1000 - 1010) F (1e-4) =
    /// 2 (0.0144) (-10) (-2467.0595) = +710.51 kg/(m^3 s): i, the lighter,
    /// gains density. Fourtakas with j 1 cm below i: rho^H_ji = 1000 (9.81)
    /// (0.01) / 144 = 0.68125, rho^T_ji = 10 - 0.68125 = 9.31875, and the
    /// rate is (-2) (0.0144) (9.31875) F (1e-4) = 662.11 kg/(m^3 s).
    #[test]
    fn one_pair_by_hand() {
        let f = CubicSpline.gradient_factor(D0, H);
        let by_hand_f = 10.0 / (7.0 * std::f64::consts::PI) / H.powi(4) * -1.125;
        assert!((f / by_hand_f - 1.0).abs() < 1e-12);
        let m = molteni_rate(1.2, H, 1000.0, 1010.0, f, 1e-4);
        assert!((m - 2.0 * 0.0144 * 10.0 * 2467.0595).abs() < 1e-3, "{m}");
        let rho_h = hydrostatic_density_difference(RHO0 * GRAVITY / 144.0, 0.01);
        assert!((rho_h - 0.68125).abs() < 1e-12);
        let t = fourtakas_rate(1.2, H, 1000.0, 1010.0, rho_h, f, 1e-4);
        assert!((t - 2.0 * 0.0144 * 9.31875 * 2467.0595).abs() < 1e-3, "{t}");
    }

    /// A single dense particle in a uniform lattice loses density and its
    /// neighbours gain it: the term diffuses (the sign check of x_ji).
    #[test]
    fn a_density_bump_is_smoothed() {
        let mut data = lattice(7, 7, |_| 1000.0);
        let centre = 3 * 7 + 3;
        data[centre].rho = 1010.0;
        let (molteni, fourtakas) = models();
        assert!(rate_of(&molteni, &data, centre) < 0.0);
        assert!(rate_of(&molteni, &data, centre + 1) > 0.0);
        assert!(rate_of(&fourtakas, &data, centre) < 0.0);
        assert!(rate_of(&fourtakas, &data, centre + 1) > 0.0);
    }

    /// A column at hydrostatic rest with the linear (Morris) EOS, rho(y) =
    /// rho0 + rho0 g (top - y) / c0^2: Fourtakas's rate is 0 for every
    /// particle (round-off: below 1e-9 kg/(m^3 s), against terms of order
    /// 1e2), the free-surface rows and the bottom rows included. Molteni's
    /// is 0 only in the interior (the field is linear and the lattice
    /// symmetric) but not at the truncated top row, where the missing
    /// neighbours above leave it above 1 kg/(m^3 s) (asserted).
    #[test]
    fn fourtakas_leaves_a_hydrostatic_column_unchanged_where_molteni_does_not() {
        let (nx, ny) = (8, 12);
        let top = ny as f64 * D0;
        let data = lattice(nx, ny, |y| RHO0 + RHO0 * GRAVITY * (top - y) / (C0 * C0));
        let (molteni, fourtakas) = models();
        let mut molteni_max: f64 = 0.0;
        for k in 0..data.len() {
            let t = rate_of(&fourtakas, &data, k);
            assert!(t.abs() < 1e-9, "Fourtakas rate {t} at particle {k}");
            molteni_max = molteni_max.max(rate_of(&molteni, &data, k).abs());
        }
        let surface = (ny - 1) * nx + nx / 2;
        let at_surface = rate_of(&molteni, &data, surface);
        assert!(at_surface > 1.0, "Molteni at the surface: {at_surface}");
        let interior = (ny / 2) * nx + nx / 2;
        assert!(rate_of(&molteni, &data, interior).abs() < 1e-9);
        assert!(molteni_max >= at_surface);
    }
}
