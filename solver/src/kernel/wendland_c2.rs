//! The Wendland C2 kernel in 2D (Wendland 1995; Dehnen and Aly 2012), beyond the paper.

use super::Kernel;
use crate::lanes::Lanes;
use std::f64::consts::PI;

/// Normalisation of the 2D Wendland C2 kernel, alpha_D h^2 = 7 / (4 pi):
/// 2 pi int_0^2 (1 - q/2)^4 (2q + 1) q dq = 4 pi / 7 (the test
/// `integrates_to_one_over_the_plane` checks it numerically).
pub const ALPHA_2D: f64 = 7.0 / (4.0 * PI);

/// Wendland C2: W = alpha_D (1 - q/2)^4 (2q + 1), q = r/h, alpha_D =
/// 7/(4 pi h^2), support 2h. Positive Fourier transform, so it does not
/// suffer the pairing instability of the B-splines (Dehnen and Aly 2012).
#[derive(Debug, Clone, Copy, Default)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    fn support_factor(&self) -> f64 {
        2.0
    }

    /// W(r, h) = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h; 1/m^2.
    #[inline(always)]
    fn value(&self, r: f64, h: f64) -> f64 {
        self.value_lanes(r, h)
    }

    /// dW/dr = -5 alpha_D q (1 - q/2)^3 / h (d/dq of (1 - q/2)^4 (2q + 1)
    /// is (1 - q/2)^3 (-2 (2q + 1) + 2 (1 - q/2)) = -5 q (1 - q/2)^3); 1/m^3.
    #[inline(always)]
    fn derivative(&self, r: f64, h: f64) -> f64 {
        self.gradient_factor(r, h) * r
    }

    /// (dW/dr)/r = -5 alpha_D (1 - q/2)^3 / h^2 = -35/(4 pi h^4) (1 - q/2)^3;
    /// 1/m^4. Finite at r = 0 with no division by r.
    #[inline(always)]
    fn gradient_factor_of_inverse(&self, r: f64, inv_h: f64) -> f64 {
        self.gradient_factor_lanes(r, inv_h)
    }

    #[inline(always)]
    fn value_lanes<L: Lanes>(&self, r: L, h: L) -> L {
        let s = L::splat;
        let q = r / h;
        let t = s(1.0) - s(0.5) * q;
        let t2 = t * t;
        let w = s(ALPHA_2D) / (h * h) * t2 * t2 * (s(2.0) * q + s(1.0));
        L::select(q.ge(s(2.0)), s(0.0), w)
    }

    #[inline(always)]
    fn gradient_factor_lanes<L: Lanes>(&self, r: L, inv_h: L) -> L {
        let s = L::splat;
        let q = r * inv_h;
        let t = s(1.0) - s(0.5) * q;
        let inv_h2 = inv_h * inv_h;
        let f = s(-5.0 * ALPHA_2D) * inv_h2 * inv_h2 * t * t * t;
        L::select(q.ge(s(2.0)), s(0.0), f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::test_support;

    #[test]
    fn integrates_to_one_over_the_plane() {
        test_support::integrates_to_one(&WendlandC2);
    }

    #[test]
    fn gradient_is_the_derivative() {
        test_support::gradient_is_the_derivative(&WendlandC2, ALPHA_2D);
    }

    /// W(0, 1) = 7/(4 pi) = 0.5570423008216337; W(h, h) = alpha_D (1/2)^4 * 3
    /// = 3/16 * 7/(4 pi h^2), at h = 2: 0.026111357851014086;
    /// dW/dr at q = 1, h = 1: -5 * 7/(4 pi) * (1/8) = -0.3481514380135211.
    #[test]
    fn values_by_hand() {
        assert!((WendlandC2.value(0.0, 1.0) - 0.557_042_300_821_633_7).abs() < 1e-15);
        assert!((WendlandC2.value(2.0, 2.0) - 0.026_111_357_851_014_086).abs() < 1e-15);
        assert!((WendlandC2.derivative(1.0, 1.0) + 0.348_151_438_013_521_1).abs() < 1e-15);
    }
}
