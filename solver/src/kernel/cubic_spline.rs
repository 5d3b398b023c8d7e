//! The cubic B-spline kernel, Eq. (4)-(5), normalised in 2D.

use super::Kernel;
use crate::lanes::Lanes;
use std::f64::consts::PI;

/// Normalisation of the 2D cubic spline, C_2D = 10 / (7 pi).
///
/// Misprint fix (docs/model.md §2.1, M1): the paper prints C_2D = 45/(14 pi), which
/// with theta of Eq. (5) does not integrate to 1; 10/(7 pi) does (the test
/// `integrates_to_one_over_the_plane` proves it). The 1D and 3D constants
/// that normalise are 2/3 and 1/pi.
pub const C_2D: f64 = 10.0 / (7.0 * PI);

/// Cubic B-spline, Eq. (4)-(5): W = C_2D / h^2 theta(r/h), support 2h.
#[derive(Debug, Clone, Copy, Default)]
pub struct CubicSpline;

/// The piece of a function of q on [0, 1), on [1, 2) and beyond (zero).
#[inline(always)]
fn piecewise<L: Lanes>(q: L, inner: L, outer: L) -> L {
    let zero = L::splat(0.0);
    L::select(
        q.lt(L::splat(1.0)),
        inner,
        L::select(q.lt(L::splat(2.0)), outer, zero),
    )
}

/// theta(R) of Eq. (5) without the constant C.
#[inline(always)]
fn theta<L: Lanes>(q: L) -> L {
    let s = L::splat;
    let t = s(2.0) - q;
    piecewise(
        q,
        s(1.0) - s(1.5) * q * q + s(0.75) * q * q * q,
        s(0.25) * t * t * t,
    )
}

/// theta'(R) / R, finite at R = 0 (it tends to -3).
#[inline(always)]
fn theta_prime_over_q<L: Lanes>(q: L) -> L {
    let s = L::splat;
    let t = s(2.0) - q;
    piecewise(q, s(-3.0) + s(2.25) * q, s(-0.75) * t * t / q)
}

impl Kernel for CubicSpline {
    fn support_factor(&self) -> f64 {
        2.0
    }

    /// W(r, h) = C_2D / h^2 theta(r/h), Eq. (4)-(5); 1/m^2.
    #[inline(always)]
    fn value(&self, r: f64, h: f64) -> f64 {
        self.value_lanes(r, h)
    }

    /// dW/dr = C_2D / h^3 theta'(r/h), the A_ij of Eq. (3); 1/m^3.
    #[inline(always)]
    fn derivative(&self, r: f64, h: f64) -> f64 {
        let q = r / h;
        C_2D / (h * h * h) * theta_prime_over_q(q) * q
    }

    /// (dW/dr)/r = C_2D / h^4 theta'(q)/q; 1/m^4, from 1/h: the pair
    /// loop's hot spot (both pieces are computed and one selected, so the
    /// outer piece's division is done for every pair).
    #[inline(always)]
    fn gradient_factor_of_inverse(&self, r: f64, inv_h: f64) -> f64 {
        self.gradient_factor_lanes(r, inv_h)
    }

    #[inline(always)]
    fn value_lanes<L: Lanes>(&self, r: L, h: L) -> L {
        L::splat(C_2D) / (h * h) * theta(r / h)
    }

    #[inline(always)]
    fn gradient_factor_lanes<L: Lanes>(&self, r: L, inv_h: L) -> L {
        let inv_h2 = inv_h * inv_h;
        L::splat(C_2D) * inv_h2 * inv_h2 * theta_prime_over_q(r * inv_h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::test_support;

    #[test]
    fn integrates_to_one_over_the_plane() {
        test_support::integrates_to_one(&CubicSpline);
    }

    /// The printed constant 45/(14 pi) integrates to 45/(14 pi) / (10/(7 pi)) = 2.25.
    #[test]
    fn printed_constant_would_not_normalise() {
        let printed = 45.0 / (14.0 * PI);
        assert!((printed / C_2D - 2.25).abs() < 1e-12);
    }

    #[test]
    fn gradient_is_the_derivative() {
        test_support::gradient_is_the_derivative(&CubicSpline, C_2D);
    }

    /// W(0, h) = C_2D / h^2 (theta(0) = 1); at h = 1: 10/(7 pi) = 0.454728...
    #[test]
    fn centre_value_by_hand() {
        assert!((CubicSpline.value(0.0, 1.0) - 0.454_728_408_833_987).abs() < 1e-14);
        // theta(1) = 1 - 1.5 + 0.75 = 0.25, so W(h, h) = C_2D / (4 h^2).
        assert!((CubicSpline.value(2.0, 2.0) - C_2D / 16.0).abs() < 1e-15);
    }
}
