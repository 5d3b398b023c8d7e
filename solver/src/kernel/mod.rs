//! Smoothing kernels: one trait, one file per kernel.
//!
//! The pair loop is generic over [`Kernel`] and monomorphised per kernel:
//! the simulation matches on [`crate::config::KernelKind`] once per pass,
//! outside the loop, never per pair.

mod cubic_spline;
mod wendland_c2;

use crate::lanes::Lanes;

pub use cubic_spline::CubicSpline;
pub use wendland_c2::WendlandC2;

/// A radial 2D smoothing kernel W(r, h) with compact support `support_factor() * h`.
///
/// Implementors give the scalar value and its radial derivative; the pair
/// loop uses [`Kernel::gradient_factor`], so that grad_i W_ij = x_ij * factor.
pub trait Kernel: Send + Sync {
    /// Support radius over h (2 for the cubic spline and Wendland C2).
    fn support_factor(&self) -> f64;
    /// W(r, h), 1/m^2 in 2D.
    fn value(&self, r: f64, h: f64) -> f64;
    /// dW/dr (r, h), 1/m^3 in 2D.
    fn derivative(&self, r: f64, h: f64) -> f64;
    /// (dW/dr) / r, 1/m^4: grad_i W_ij = (x_i - x_j) * this. Finite at r = 0.
    fn gradient_factor(&self, r: f64, h: f64) -> f64 {
        self.gradient_factor_of_inverse(r, 1.0 / h)
    }
    /// [`Kernel::gradient_factor`] from 1/h (`inv_h`, 1/m): the pair loop
    /// reuses a particle's 1/h when both of a pair share h (always with a
    /// static h), saving a division per pair.
    fn gradient_factor_of_inverse(&self, r: f64, inv_h: f64) -> f64;
    /// [`Kernel::value`] lane by lane ([`crate::lanes`]): the one formula
    /// of W, which `value` evaluates with one lane.
    fn value_lanes<L: Lanes>(&self, r: L, h: L) -> L
    where
        Self: Sized;
    /// [`Kernel::gradient_factor_of_inverse`] lane by lane: the one formula
    /// of the gradient factor.
    fn gradient_factor_lanes<L: Lanes>(&self, r: L, inv_h: L) -> L
    where
        Self: Sized;
    /// grad_i W_ij for x_ij = x_i - x_j, 1/m^3.
    fn gradient(&self, dx: f64, dy: f64, h: f64) -> [f64; 2] {
        let f = self.gradient_factor(dx.hypot(dy), h);
        [dx * f, dy * f]
    }
}

/// The checks every kernel must pass, shared by the kernels' tests.
#[cfg(test)]
pub(crate) mod test_support {
    use super::Kernel;
    use std::f64::consts::PI;

    /// Integral of W over the plane, 2 pi int_0^{2h} W(r) r dr, by composite
    /// Simpson with 20,000 intervals split at the knot r = h (both kernels
    /// here are polynomials on [0, h] and [h, 2h], so Simpson's error is
    /// only that of the degree-5 and -6 terms, far below 1e-6), must be 1
    /// within 1e-6 for several h.
    pub fn integrates_to_one(k: &dyn Kernel) {
        for h in [0.0054, 1.0, 3.7] {
            let simpson = |a: f64, b: f64, n: usize| {
                let dr = (b - a) / n as f64;
                let f = |r: f64| 2.0 * PI * r * k.value(r, h);
                let mut s = f(a) + f(b);
                for i in 1..n {
                    s += f(a + i as f64 * dr) * if i % 2 == 1 { 4.0 } else { 2.0 };
                }
                s * dr / 3.0
            };
            let total = simpson(0.0, h, 10_000) + simpson(h, 2.0 * h, 10_000);
            assert!((total - 1.0).abs() < 1e-6, "h = {h}: integral {total}");
        }
    }

    /// dW/dr against the central difference (W(r+e) - W(r-e)) / (2e), the
    /// gradient factor times r against dW/dr, and the vector gradient, at
    /// q = r/h on both sides of the knot; W and the factor vanish at 2h.
    pub fn gradient_is_the_derivative(k: &dyn Kernel, scale: f64) {
        let h = 0.0054;
        for q in [0.05, 0.3, 0.9, 1.2, 1.7, 1.99] {
            let r = q * h;
            let e = 1e-6 * h;
            let fd = (k.value(r + e, h) - k.value(r - e, h)) / (2.0 * e);
            let exact = k.derivative(r, h);
            assert!(
                (fd - exact).abs() <= 1e-6 * exact.abs().max(1.0),
                "q = {q}: {fd} vs {exact}"
            );
            assert!((k.gradient_factor(r, h) * r - exact).abs() <= 1e-9 * exact.abs());
            let g = k.gradient(0.6 * r, 0.8 * r, h);
            assert!((g[0] - 0.6 * exact).abs() <= 1e-9 * exact.abs());
            assert!((g[1] - 0.8 * exact).abs() <= 1e-9 * exact.abs());
        }
        assert_eq!(k.value(2.0 * h, h), 0.0);
        // 2h * (1/h) may round to just below 2: zero up to round-off.
        assert!(k.gradient_factor(2.0 * h, h).abs() < 1e-12 * scale / h.powi(4));
        assert_eq!(k.gradient_factor(2.0001 * h, h), 0.0);
    }
}
