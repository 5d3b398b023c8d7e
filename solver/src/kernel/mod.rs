//! Smoothing kernels: one trait, one file per kernel.

mod cubic_spline;

pub use cubic_spline::CubicSpline;

/// A radial 2D smoothing kernel W(r, h) with compact support `support_factor() * h`.
///
/// Implementors give the scalar value and its radial derivative; the pair
/// loop uses [`Kernel::gradient_factor`], so that grad_i W_ij = x_ij * factor.
pub trait Kernel: Send + Sync {
    /// Support radius over h (2 for the cubic spline).
    fn support_factor(&self) -> f64;
    /// W(r, h), 1/m^2 in 2D.
    fn value(&self, r: f64, h: f64) -> f64;
    /// dW/dr (r, h), 1/m^3 in 2D.
    fn derivative(&self, r: f64, h: f64) -> f64;
    /// (dW/dr) / r, 1/m^4: grad_i W_ij = (x_i - x_j) * this. Finite at r = 0.
    fn gradient_factor(&self, r: f64, h: f64) -> f64;
    /// grad_i W_ij for x_ij = x_i - x_j, 1/m^3.
    fn gradient(&self, dx: f64, dy: f64, h: f64) -> [f64; 2] {
        let f = self.gradient_factor(dx.hypot(dy), h);
        [dx * f, dy * f]
    }
}
