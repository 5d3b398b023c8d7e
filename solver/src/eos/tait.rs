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
    // Whole by a round trip through an integer (exact within +-16), not
    // by `trunc`: without SSE4.1 that is a libm call (1 % of the modern
    // case).
    if e.abs() <= 16.0 && f64::from(e as i32) == e {
        let n = whole_power(x, e.abs() as u32);
        if e < 0.0 { 1.0 / n } else { n }
    } else {
        x.powf(e)
    }
}

/// x^n for n <= 31 by square-and-multiply over n's five low bits, the
/// products of `f64::powi` (the compiler's `__powidf2`: the factors x^(2^k)
/// of n's set bits, lowest first, each multiplied in as it is squared) with
/// a select in place of its branch on each bit: those mispredicted, the
/// exponents 7 and 3 alternating particle by particle (counted: 1.7 of the
/// modern case's 12 M mispredicts).
#[inline]
fn whole_power(x: f64, n: u32) -> f64 {
    debug_assert!(n < 32, "x^{n}: five bits only");
    let (mut product, mut factor) = (1.0, x);
    for bit in 0..5 {
        let times = product * factor;
        product = if n >> bit & 1 == 1 { times } else { product };
        factor *= factor;
    }
    product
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

    /// The square-and-multiply gives `powi`'s bits for every whole exponent
    /// the EOS takes (the run-time `__powidf2`), over densities near rho0
    /// and far from it.
    #[test]
    fn whole_powers_are_the_bits_of_powi() {
        let mut next = crate::test_support::uniform(2026);
        for _ in 0..2000 {
            let x = 0.5 + 1.5 * next();
            for e in -16..=16 {
                // An exponent the compiler cannot see, as the EOS's (the
                // run-time __powidf2, not a constant's expansion).
                let expected = x.powi(std::hint::black_box(e));
                let got = power(x, f64::from(e));
                assert_eq!(
                    got.to_bits(),
                    expected.to_bits(),
                    "{x}^{e}: {got} != {expected}"
                );
            }
        }
    }

    /// Exponents that are not small whole numbers take `powf`'s bits.
    #[test]
    fn other_powers_are_the_bits_of_powf() {
        for e in [0.5, 2.75, -3.25, 16.5, 17.0, -17.0, 40.0, f64::NAN] {
            for x in [0.9, 1.0, 1.1, 2.0] {
                let (got, expected) = (power(x, e), x.powf(e));
                assert_eq!(got.to_bits(), expected.to_bits(), "{x}^{e}");
            }
        }
    }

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
