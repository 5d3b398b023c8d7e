//! Equations of state P(rho) (docs/model.md §3): one trait, one file per law.
//!
//! All laws are written in mu_D = rho/rho0 - 1 and return the pressure in Pa
//! and the sound speed c = sqrt(dP/drho) in m/s.

pub mod gruneisen;
pub mod linear_polynomial;
pub mod morris;
pub mod tait;

pub use gruneisen::Gruneisen;
pub use linear_polynomial::LinearPolynomial;
pub use morris::Morris;
pub use tait::Tait;

use crate::config::{CaseConfig, EosKind};

/// An equation of state.
pub trait EquationOfState: Send + Sync {
    /// Pressure P(rho), Pa.
    fn pressure(&self, rho: f64) -> f64;
    /// Sound speed c(rho) = sqrt(dP/drho), m/s (used by Eq. (13) and Eq. (16)).
    fn sound_speed(&self, rho: f64) -> f64;
    /// Reference density rho0, kg/m^3.
    fn rho0(&self) -> f64;

    /// The density whose pressure is `p`, kg/m^3: used to start the fluid in
    /// hydrostatic equilibrium. Bisection on [0.5 rho0, 2 rho0] to machine
    /// precision (every law here is monotonic there).
    fn density_for_pressure(&self, p: f64) -> f64 {
        let (mut lo, mut hi) = (0.5 * self.rho0(), 2.0 * self.rho0());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.pressure(mid) < p {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// The equation of state a case asks for, with its c0 (and E0 for Gruneisen).
pub fn from_case(case: &CaseConfig) -> Box<dyn EquationOfState> {
    let rho0 = crate::constants::RHO0;
    match case.eos {
        EosKind::Gruneisen => Box::new(Gruneisen::table1(rho0, case.c0, case.e0)),
        EosKind::LinearPolynomial => Box::new(LinearPolynomial::paper(rho0, case.c0)),
        EosKind::Morris => Box::new(Morris { rho0, c0: case.c0 }),
        EosKind::Tait => Box::new(Tait::monaghan(rho0, case.c0)),
    }
}

/// mu_D = rho/rho0 - 1, the compression of Eq. (8)-(11).
#[inline]
pub fn compression(rho: f64, rho0: f64) -> f64 {
    rho / rho0 - 1.0
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::EquationOfState;

    /// The densities of the hand-value tests: mu_D = -1e-2, -1e-4, 1e-4, 1e-2.
    pub const MUS: [f64; 4] = [-1e-2, -1e-4, 1e-4, 1e-2];

    /// Checks P at the four mu_D against hand values (relative 1e-12), the
    /// sound speed against a central difference of P, and the inversion.
    pub fn check(eos: &dyn EquationOfState, expected: [f64; 4]) {
        let rho0 = eos.rho0();
        for (mu, want) in MUS.iter().zip(expected) {
            let rho = rho0 * (1.0 + mu);
            let p = eos.pressure(rho);
            assert!(
                (p - want).abs() <= 1e-12 * want.abs().max(1.0),
                "mu = {mu}: P = {p:.15e}, hand value {want:.15e}"
            );
            let e = 1e-7 * rho0;
            let c2_fd = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2.0 * e);
            let c = eos.sound_speed(rho);
            assert!(
                (c * c - c2_fd).abs() <= 1e-5 * c2_fd,
                "mu = {mu}: c^2 = {}, dP/drho by finite difference {c2_fd}",
                c * c
            );
            let back = eos.density_for_pressure(p);
            assert!(
                (back - rho).abs() <= 1e-9 * rho0,
                "inversion {back} vs {rho}"
            );
        }
    }
}
