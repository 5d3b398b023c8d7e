//! Linear polynomial equation of state, Eq. (10)-(11).

use super::{EquationOfState, compression};

/// Exponent k of Eq. (11) used by the paper's reference \[20\].
pub const PAPER_K: f64 = 2.0;

/// Linear polynomial EOS, Eq. (10), with C5 = C6 = C7 = 0 (no energy term):
/// P = C1 + C2 mu + C3 mu^2 + C4 mu^3.
///
/// Misprint fix (docs/model.md §3): Eq. (11) prints C3 = C1 (2k - 1) and
/// C4 = C1 (k - 1)(3k - 1), which vanish with C1 = 0; the paper's indices
/// are shifted by one from LS-DYNA's C0..C6, and the intended constants are
/// C3 = C2 (2k - 1), C4 = C2 (k - 1)(3k - 1).
///
/// In tension (mu < 0) the quadratic term is dropped, as LS-DYNA does for
/// expanded elements ("C2 = 0 if mu < 0" in its own indexing).
#[derive(Debug, Clone, Copy)]
pub struct LinearPolynomial {
    /// Reference density, kg/m^3.
    pub rho0: f64,
    /// C1 .. C4 of Eq. (10), Pa.
    pub c: [f64; 4],
}

impl LinearPolynomial {
    /// Eq. (11) with the fix above: C1 = 0, C2 = rho0 c0^2, k = 2.
    pub fn paper(rho0: f64, c0: f64) -> LinearPolynomial {
        let c2 = rho0 * c0 * c0;
        let k = PAPER_K;
        LinearPolynomial {
            rho0,
            c: [
                0.0,
                c2,
                c2 * (2.0 * k - 1.0),
                c2 * (k - 1.0) * (3.0 * k - 1.0),
            ],
        }
    }

    /// C3, or 0 in tension.
    fn quadratic(&self, mu: f64) -> f64 {
        if mu > 0.0 { self.c[2] } else { 0.0 }
    }
}

impl EquationOfState for LinearPolynomial {
    /// Eq. (10), Pa.
    fn pressure(&self, rho: f64) -> f64 {
        let mu = compression(rho, self.rho0);
        let [c1, c2, _, c4] = self.c;
        c1 + mu * (c2 + mu * (self.quadratic(mu) + mu * c4))
    }
    /// c^2 = (C2 + 2 C3 mu + 3 C4 mu^2) / rho0.
    fn sound_speed(&self, rho: f64) -> f64 {
        let mu = compression(rho, self.rho0);
        let [_, c2, _, c4] = self.c;
        ((c2 + mu * (2.0 * self.quadratic(mu) + 3.0 * mu * c4)) / self.rho0).sqrt()
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// c0 = 1484: C2 = 2.202256e9, C3 = 3 C2 = 6.606768e9, C4 = 5 C2 = 1.101128e10 Pa.
    /// By hand in exact rationals (Python `fractions.Fraction`):
    /// mu = -1e-2: C2 mu + C4 mu^3 = -2.202256e7 - 11,011.28 = -22,033,571.28
    /// mu = -1e-4: -220,225.6 - 0.01101128 = -220,225.61101128
    /// mu = +1e-4: 220,225.6 + 66.06768 + 0.01101128 = 220,291.67869128
    /// mu = +1e-2: 2.202256e7 + 660,676.8 + 11,011.28 = 22,694,248.08
    #[test]
    fn hand_values() {
        let eos = LinearPolynomial::paper(1000.0, 1484.0);
        super::super::test_support::check(
            &eos,
            [
                -22_033_571.28,
                -220_225.611_011_28,
                220_291.678_691_28,
                22_694_248.08,
            ],
        );
    }
}
