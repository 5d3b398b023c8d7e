//! Smoothing length: static h0 = 1.2 d0, or dynamic by Eq. (17) with the clamp.

use crate::config::{SmoothingFactor, SmoothingMode};
use crate::constants::{DIM, H_MAX, H_MIN};

/// How the smoothing length evolves.
#[derive(Debug, Clone, Copy)]
pub struct SmoothingLength {
    /// Static or dynamic.
    pub mode: SmoothingMode,
    /// The factor of Eq. (17) (1/dim or the printed 1/3).
    pub factor: f64,
    /// Initial smoothing length h0, m.
    pub h0: f64,
}

impl SmoothingLength {
    /// The model for a case: h0 = 1.2 d0 and the chosen factor.
    pub fn new(mode: SmoothingMode, factor: SmoothingFactor, h0: f64) -> SmoothingLength {
        let factor = match factor {
            SmoothingFactor::InverseDim => 1.0 / DIM as f64,
            SmoothingFactor::Printed => 1.0 / 3.0,
        };
        SmoothingLength { mode, factor, h0 }
    }

    /// dh_i/dt by Eq. (17): (factor) h_i div v_i, m/s; zero when static.
    /// `div_v` is div v_i = -(1/rho_i) sum_j m_j v_ij . grad_i W_ij, 1/s.
    #[inline]
    pub fn rate(&self, h: f64, div_v: f64) -> f64 {
        match self.mode {
            SmoothingMode::Static => 0.0,
            SmoothingMode::Dynamic => self.factor * h * div_v,
        }
    }

    /// The clamp of Eq. (17): h in [0.5 h0, 1.5 h0], m.
    #[inline]
    pub fn clamp(&self, h: f64) -> f64 {
        h.clamp(H_MIN * self.h0, H_MAX * self.h0)
    }

    /// The largest h this model can reach, m (sizes the neighbour cells).
    pub fn h_max(&self) -> f64 {
        match self.mode {
            SmoothingMode::Static => self.h0,
            SmoothingMode::Dynamic => H_MAX * self.h0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// h = 0.006, div v = -10 1/s: 1/2 * 0.006 * -10 = -0.03 m/s; printed 1/3: -0.02.
    #[test]
    fn rate_by_hand() {
        let dynamic =
            SmoothingLength::new(SmoothingMode::Dynamic, SmoothingFactor::InverseDim, 0.006);
        assert!((dynamic.rate(0.006, -10.0) + 0.03).abs() < 1e-15);
        let printed = SmoothingLength::new(SmoothingMode::Dynamic, SmoothingFactor::Printed, 0.006);
        assert!((printed.rate(0.006, -10.0) + 0.02).abs() < 1e-15);
        let fixed = SmoothingLength::new(SmoothingMode::Static, SmoothingFactor::InverseDim, 0.006);
        assert_eq!(fixed.rate(0.006, -10.0), 0.0);
    }

    #[test]
    fn clamp_is_half_to_one_and_a_half_h0() {
        let s = SmoothingLength::new(SmoothingMode::Dynamic, SmoothingFactor::InverseDim, 0.006);
        assert_eq!(s.clamp(0.001), 0.003);
        assert_eq!(s.clamp(0.1), 0.009000000000000001);
        assert_eq!(s.clamp(0.005), 0.005);
    }
}
