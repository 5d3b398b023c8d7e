//! The zeroth-order Shepard density filter (beyond the paper, which names
//! density filters as the cure LS-DYNA lacked for its pressure noise):
//! every N steps each fluid particle's density is replaced by
//! rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij, self included
//! (Colagrossi and Landrini 2003; Panizzo 2004; Gomez-Gesteira et al.).

use crate::kernel::Kernel;
use crate::lanes::Lanes;
use crate::rates::{Pair, PairData, PairInteraction, Shared};

/// The two kernel sums of the Shepard filter, over the neighbours j != i.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ShepardSums {
    /// sum_j m_j W_ij, kg/m^3 (kg/m per m^2 in 2D).
    pub mass_w: f64,
    /// sum_j (m_j / rho_j) W_ij, dimensionless.
    pub vol_w: f64,
}

/// The pair-loop interaction that gathers [`ShepardSums`]; it needs the
/// kernel value, so it holds the (statically dispatched) kernel.
#[derive(Debug, Clone, Copy)]
pub struct Shepard<K> {
    /// The simulation's kernel.
    pub kernel: K,
}

impl<K: Kernel> PairInteraction for Shepard<K> {
    type Sum = ShepardSums;
    type Shared = Shared;
    /// W_ij (symmetric).
    #[inline(always)]
    fn shared_lanes<L: Lanes>(&self, _: &PairData<L>, _: &PairData<L>, pair: &Pair<L>) -> [L; 2] {
        [
            self.kernel.value_lanes(pair.r2.sqrt(), pair.h),
            L::splat(0.0),
        ]
    }
    #[inline(always)]
    fn add(&self, _: &PairData, o: &PairData, _: &Pair, [w, _]: Shared, s: &mut ShepardSums) {
        s.mass_w += o.m * w;
        s.vol_w += o.vol * w;
    }
}

/// The filtered density of particle i, kg/m^3: (m_i W(0, h_i) + sum_j m_j
/// W_ij) / (V_i W(0, h_i) + sum_j V_j W_ij), the self term added here
/// because the pair loop skips j = i. `w0` = W(0, h_i) in 1/m^2, `m` in
/// kg/m, `vol` = m/rho in m^2.
#[inline]
pub fn shepard_density(sums: &ShepardSums, m: f64, vol: f64, w0: f64) -> f64 {
    (sums.mass_w + m * w0) / (sums.vol_w + vol * w0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, WendlandC2};

    const D0: f64 = 0.01;
    const H: f64 = 1.2 * D0;

    /// The filtered density of the centre particle of an 11 x 11 lattice
    /// with density rho(x, y) and masses m(rho), by brute force over the
    /// kernel support.
    fn filtered_centre(
        kernel: impl Kernel + Copy,
        rho: impl Fn(f64, f64) -> f64,
        mass: impl Fn(f64) -> f64,
    ) -> (f64, f64) {
        let mut data = Vec::new();
        for j in 0..11 {
            for i in 0..11 {
                let (x, y) = (i as f64 * D0, j as f64 * D0);
                let r = rho(x, y);
                let m = mass(r);
                data.push(PairData {
                    x,
                    y,
                    h: H,
                    m,
                    vol: m / r,
                    rho: r,
                    ..PairData::default()
                });
            }
        }
        let shepard = Shepard { kernel };
        let me = data[5 * 11 + 5];
        let mut sums = ShepardSums::default();
        for (k, o) in data.iter().enumerate() {
            let (dx, dy) = (me.x - o.x, me.y - o.y);
            let r2 = dx * dx + dy * dy;
            if k == 5 * 11 + 5 || r2 >= 4.0 * H * H {
                continue;
            }
            let f = kernel.gradient_factor(r2.sqrt(), H);
            shepard.add_pair(
                &me,
                o,
                &Pair {
                    dx,
                    dy,
                    r2,
                    h: H,
                    f,
                },
                &mut sums,
            );
        }
        (
            shepard_density(&sums, me.m, me.vol, kernel.value(0.0, H)),
            me.rho,
        )
    }

    /// A constant density is reproduced exactly (up to round-off): the
    /// ratio of two sums with the same factor rho.
    #[test]
    fn constant_density_is_reproduced() {
        for kernel in [0, 1] {
            let (got, want) = match kernel {
                0 => filtered_centre(CubicSpline, |_, _| 1012.5, |r| r * D0 * D0),
                _ => filtered_centre(WendlandC2, |_, _| 1012.5, |_| 0.1),
            };
            assert!((got / want - 1.0).abs() < 1e-14, "{got} vs {want}");
        }
    }

    /// A linear density rho = 1000 (1 + 0.5 x + 0.3 y) (x, y in m; 0.7 % over
    /// the 2h = 2.4 cm support) on a regular lattice, interior particle:
    /// (a) with masses rho_j d0^2 (the solver's initial state) every V_j is
    ///     d0^2, so the filter is sum rho_j W_ij / sum W_ij, and the lattice's
    ///     point symmetry about i cancels the linear part exactly: tested to
    ///     1e-14 relative (round-off);
    /// (b) with equal masses V_j = m / rho_j, the filter is the W-weighted
    ///     harmonic mean of rho_j, which differs from rho_i by -<delta^2>/rho_i
    ///     to second order (delta_j = rho_j - rho_i): at most
    ///     (max_j |delta_j| / rho_i)^2 = ((0.5 + 0.3) * 0.024)^2 = 3.7e-4
    ///     relative, as |x_ij|, |y_ij| < 2h = 0.024 m; tested below 4e-4,
    ///     and below rho_i (a harmonic mean is below the arithmetic one).
    #[test]
    fn linear_density_is_reproduced_in_the_interior() {
        let rho = |x: f64, y: f64| 1000.0 * (1.0 + 0.5 * x + 0.3 * y);
        let (got, want) = filtered_centre(CubicSpline, rho, |r| r * D0 * D0);
        assert!((got / want - 1.0).abs() < 1e-14, "{got} vs {want}");
        let (got, want) = filtered_centre(WendlandC2, rho, |_| 0.1);
        let rel = (got / want - 1.0).abs();
        assert!(rel < 4e-4, "{got} vs {want}: {rel}");
        assert!(got < want, "the harmonic mean lies below rho_i");
    }
}
