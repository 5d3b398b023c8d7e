//! Morris (1997) equation of state, Eq. (12).

use super::EquationOfState;

/// Morris EOS, Eq. (12): P = c0^2 (rho - rho0).
#[derive(Debug, Clone, Copy)]
pub struct Morris {
    /// Reference density, kg/m^3.
    pub rho0: f64,
    /// Speed of sound, m/s.
    pub c0: f64,
}

impl EquationOfState for Morris {
    /// Eq. (12), Pa.
    fn pressure(&self, rho: f64) -> f64 {
        self.c0 * self.c0 * (rho - self.rho0)
    }
    /// dP/drho = c0^2: c = c0 at every density.
    fn sound_speed(&self, _rho: f64) -> f64 {
        self.c0
    }
    fn rho0(&self) -> f64 {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P = c0^2 rho0 mu = 1.21 * 1e5 * mu for c0 = 11, rho0 = 1000 (121 * 1000 = 121,000 Pa per unit mu).
    #[test]
    fn hand_values() {
        let eos = Morris {
            rho0: 1000.0,
            c0: 11.0,
        };
        super::super::test_support::check(&eos, [-1210.0, -12.1, 12.1, 1210.0]);
    }
}
