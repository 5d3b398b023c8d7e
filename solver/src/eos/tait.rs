//! Tait equation of state (Monaghan 1994), beyond the paper.

use super::{EquationOfState, compression};

/// Tait exponent gamma for water (Monaghan 1994; Batchelor 1967).
pub const TAIT_GAMMA: f64 = 7.0;

/// Tait EOS: P = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma.
#[derive(Debug, Clone, Copy)]
pub struct Tait {
    /// Reference density, kg/m^3.
    pub rho0: f64,
    /// Speed of sound at rho0, m/s.
    pub c0: f64,
    /// Exponent gamma.
    pub gamma: f64,
}

impl Tait {
    /// Monaghan's water: gamma = 7.
    pub fn monaghan(rho0: f64, c0: f64) -> Tait {
        Tait {
            rho0,
            c0,
            gamma: TAIT_GAMMA,
        }
    }
    fn stiffness(&self) -> f64 {
        self.rho0 * self.c0 * self.c0 / self.gamma
    }
}

/// x^e, by multiplications when e is a small whole number (gamma = 7 gives
/// the exponents 7 and 3: every particle needs both at every step, and
/// libm's pow costs several times more; the result differs from pow's by
/// at most a few units in the last place), else by `powf`.
#[inline]
fn power(x: f64, e: f64) -> f64 {
    if e == e.trunc() && e.abs() <= 16.0 {
        x.powi(e as i32)
    } else {
        x.powf(e)
    }
}

impl EquationOfState for Tait {
    /// P = B ((1 + mu)^gamma - 1), Pa.
    fn pressure(&self, rho: f64) -> f64 {
        let mu = compression(rho, self.rho0);
        self.stiffness() * (power(1.0 + mu, self.gamma) - 1.0)
    }
    /// c^2 = dP/drho = c0^2 (rho/rho0)^(gamma - 1).
    fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * power(rho / self.rho0, 0.5 * (self.gamma - 1.0))
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// rho0 = 1000, c0 = 10: B = 1000 * 100 / 7 = 14285.714285714286 Pa.
    /// P = B ((1 + mu)^7 - 1), evaluated in exact rationals
    /// (Python `fractions.Fraction`) and rounded to 16 digits:
    /// mu = -1e-2: (0.99)^7 - 1 = -0.067934652093010 -> P = -970.4950299001
    /// mu = -1e-4: (0.9999)^7 - 1 = -6.997900349965e-4 -> P = -9.99700049995
    /// mu = +1e-4: (1.0001)^7 - 1 = 7.002100350035e-4 -> P = 10.00300050005
    /// mu = +1e-2: (1.01)^7 - 1 = 0.072135352107010 -> P = 1030.5050301001
    #[test]
    fn hand_values() {
        let eos = Tait::monaghan(1000.0, 10.0);
        super::super::test_support::check(
            &eos,
            [
                -970.495_029_900_143,
                -9.997_000_499_950_003,
                10.003_000_500_050_003,
                1_030.505_030_100_143,
            ],
        );
    }
}
