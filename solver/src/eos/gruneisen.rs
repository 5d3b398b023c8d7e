//! Mie-Gruneisen equation of state, Eq. (8)-(9), with the constants of Table 1.

use super::{EquationOfState, compression};

/// Slope S1 of the u_s-u_p curve for water (Table 1).
///
/// Misprint fix (docs/model.md §3): Table 1 prints S1 = 1979; that is 1.979
/// (with 1979 the denominator of Eq. (8) vanishes at 0.05 % compression).
pub const TABLE1_S1: f64 = 1.979;
/// S2 of Table 1.
pub const TABLE1_S2: f64 = 0.0;
/// S3 of Table 1.
pub const TABLE1_S3: f64 = 0.0;
/// Gruneisen gamma gamma0 of Table 1.
pub const TABLE1_GAMMA0: f64 = 0.11;
/// First-order volume correction a of Table 1.
pub const TABLE1_A: f64 = 3.0;
/// Initial internal energy E0 of Table 1, read as energy per unit initial
/// volume (Pa), LS-DYNA's convention: Table 1's unit "J/kg" would make the
/// term (gamma0 + a mu) E0 not a pressure. No energy equation is solved, so
/// E0 stays constant and adds gamma0 E0 = 33.8 kPa of background pressure at
/// rest. The case field `e0` overrides it (0 removes the background).
pub const TABLE1_E0: f64 = 3.072e5;
/// Intercept c0 of Table 1's u_s-u_p fit, the physical sound speed of
/// water, m/s: the c0 at which E0 is given.
pub const TABLE1_C0: f64 = 1484.0;

/// E0 at the case's c0: `e0` (given at the physical [`TABLE1_C0`]) times
/// (c0 / 1484)^2, Pa.
///
/// Why: E0 adds a E0 / rho0 to c^2 at rho0 (the derivative of Eq. (9)),
/// 921.6 m^2/s^2 with Table 1's E0. Beside 1484^2 that is 0.04 % (c(rho0)
/// = 1484.31 m/s), but at a reduced c0 = 12.1 m/s it is 6.3 times c0^2 and
/// lifts c(rho0) to 32.7 m/s, so a "c0 = 12.1" Gruneisen case would not
/// run at the c0 of the other laws (and its surface would start 3 %
/// expanded, to cancel gamma0 E0 = 33.8 kPa against a bulk modulus of
/// 146 kPa). Scaling E0 with c0^2 scales the whole Eq. (8)-(9) by
/// (c0 / 1484)^2: the reduced-c0 EOS is Table 1's water made softer, the
/// same law in mu_D, and its sound speed at rho0 is c0 sqrt(1 + a E0 /
/// (rho0 1484^2)) = 1.000209 c0 at every c0 (as it is at the physical
/// one). E0 = 0 below some threshold would do the same at the reduced c0
/// but jump at the threshold; the scaling is continuous and leaves the
/// physical-c0 runs as they were.
pub fn energy_at(e0: f64, c0: f64) -> f64 {
    e0 * (c0 / TABLE1_C0).powi(2)
}

/// Mie-Gruneisen EOS with a cubic u_s-u_p fit.
#[derive(Debug, Clone, Copy)]
pub struct Gruneisen {
    /// Reference density rho0, kg/m^3.
    pub rho0: f64,
    /// Intercept of the u_s-u_p curve c0, m/s.
    pub c0: f64,
    /// Slope coefficients S1, S2, S3.
    pub s: [f64; 3],
    /// Gruneisen gamma gamma0.
    pub gamma0: f64,
    /// Volume correction a.
    pub a: f64,
    /// Internal energy per unit volume E0, Pa.
    pub e0: f64,
}

impl Gruneisen {
    /// Table 1's water with the given c0, and E0 given at the physical c0
    /// (scaled to this c0 by [`energy_at`]).
    pub fn table1(rho0: f64, c0: f64, e0: f64) -> Gruneisen {
        Gruneisen {
            rho0,
            c0,
            s: [TABLE1_S1, TABLE1_S2, TABLE1_S3],
            gamma0: TABLE1_GAMMA0,
            a: TABLE1_A,
            e0: energy_at(e0, c0),
        }
    }

    /// Denominator root of Eq. (8), D = 1 - (S1-1) mu - S2 mu^2/(mu+1) - S3 mu^3/(mu+1)^2,
    /// and its derivative dD/dmu.
    fn denominator(&self, mu: f64) -> (f64, f64) {
        let [s1, s2, s3] = self.s;
        let m1 = mu + 1.0;
        let d = 1.0 - (s1 - 1.0) * mu - s2 * mu * mu / m1 - s3 * mu * mu * mu / (m1 * m1);
        let dd = -(s1 - 1.0)
            - s2 * mu * (mu + 2.0) / (m1 * m1)
            - s3 * mu * mu * (mu + 3.0) / (m1 * m1 * m1);
        (d, dd)
    }
}

impl EquationOfState for Gruneisen {
    /// Eq. (8) for mu_D > 0 (compression), Eq. (9) otherwise, Pa.
    fn pressure(&self, rho: f64) -> f64 {
        let mu = compression(rho, self.rho0);
        let k = self.rho0 * self.c0 * self.c0;
        let energy = (self.gamma0 + self.a * mu) * self.e0;
        if mu > 0.0 {
            let numerator =
                k * mu * (1.0 + (1.0 - 0.5 * self.gamma0) * mu - 0.5 * self.a * mu * mu);
            let (d, _) = self.denominator(mu);
            numerator / (d * d) + energy
        } else {
            k * mu + energy
        }
    }

    /// c^2 = dP/drho = (dP/dmu) / rho0, the derivative of Eq. (8) or (9).
    fn sound_speed(&self, rho: f64) -> f64 {
        let mu = compression(rho, self.rho0);
        let k = self.rho0 * self.c0 * self.c0;
        let dp_dmu = if mu > 0.0 {
            let b = 1.0 - 0.5 * self.gamma0;
            let n = k * mu * (1.0 + b * mu - 0.5 * self.a * mu * mu);
            let dn = k * (1.0 + 2.0 * b * mu - 1.5 * self.a * mu * mu);
            let (d, dd) = self.denominator(mu);
            dn / (d * d) - 2.0 * n * dd / (d * d * d) + self.a * self.e0
        } else {
            k + self.a * self.e0
        };
        (dp_dmu / self.rho0).sqrt()
    }

    fn rho0(&self) -> f64 {
        self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 1 water (c0 = 1484, E0 = 3.072e5 Pa), by hand in exact rationals
    /// (Python `fractions.Fraction`), rho0 c0^2 = 2.202256e9 Pa:
    /// mu = -1e-2 (Eq. 9): -2.202256e7 + (0.11 - 0.03) 3.072e5 = -21,997,984
    /// mu = -1e-4 (Eq. 9): -220,225.6 + (0.11 - 3e-4) 3.072e5 = -186,525.76
    /// mu = +1e-4 (Eq. 8): 2.202256e5 (1 + 0.945e-4 - 1.5e-8) / (1 - 0.979e-4)^2
    ///                     + 33,792.0 + 92.16 = 254,173.698596128
    /// mu = +1e-2 (Eq. 8): 2.202256e7 (1 + 0.00945 - 1.5e-4) / (0.99021)^2
    ///                     + (0.11 + 0.03) 3.072e5 = 22,712,065.2536359
    #[test]
    fn hand_values() {
        let eos = Gruneisen::table1(1000.0, 1484.0, TABLE1_E0);
        super::super::test_support::check(
            &eos,
            [
                -21_997_984.0,
                -186_525.76,
                254_173.698_596_127_86,
                22_712_065.253_635_87,
            ],
        );
    }

    /// E0 is the background pressure at rest: P(rho0) = gamma0 E0 = 33,792 Pa.
    #[test]
    fn background_pressure_at_rest() {
        let eos = Gruneisen::table1(1000.0, 1484.0, TABLE1_E0);
        assert!((eos.pressure(1000.0) - 33_792.0).abs() < 1e-9);
    }

    /// The sound speed at rho0 is c0 sqrt(1 + a E0 / (rho0 1484^2)) =
    /// c0 sqrt(1 + 921,600 / 2,202,256,000) = 1.000209218 c0 (Python floats)
    /// at every c0, E0 scaled with c0^2: 1484.310480 m/s at c0 = 1484 and
    /// 12.102532 m/s at c0 = 12.1 (it was sqrt(12.1^2 + 921.6) = 32.68 m/s
    /// with E0 unscaled). Within 0.021 % of c0 at both.
    #[test]
    fn sound_speed_at_rest_is_c0_at_any_c0() {
        for (c0, hand) in [(1484.0, 1_484.310_480), (12.1, 12.102_532)] {
            let c = Gruneisen::table1(1000.0, c0, TABLE1_E0).sound_speed(1000.0);
            assert!((c - hand).abs() < 1e-6 * c0, "c0 = {c0}: {c}");
            assert!((c / c0 - 1.0).abs() < 2.1e-4, "c0 = {c0}: {c}");
        }
    }

    /// At c0 = 12.1, E0 = 3.072e5 (12.1 / 1484)^2 = 20.4232 Pa, so the
    /// background gamma0 E0 at rest is 2.2466 Pa (33,792 Pa times
    /// (12.1/1484)^2 = 6.6482e-5).
    #[test]
    fn energy_scales_with_c0_squared() {
        assert_eq!(energy_at(TABLE1_E0, TABLE1_C0), TABLE1_E0);
        let eos = Gruneisen::table1(1000.0, 12.1, TABLE1_E0);
        assert!((eos.e0 - 20.4232).abs() < 1e-4, "{}", eos.e0);
        assert!((eos.pressure(1000.0) - 2.2466).abs() < 1e-4);
    }

    /// With the general S2, S3 the sound speed is still dP/drho.
    #[test]
    fn sound_speed_with_all_slopes() {
        let eos = Gruneisen {
            s: [1.9, 0.3, 0.1],
            ..Gruneisen::table1(1000.0, 1484.0, TABLE1_E0)
        };
        for mu in [1e-3, 2e-2] {
            let rho = 1000.0 * (1.0 + mu);
            let e = 1e-4;
            let fd = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2.0 * e);
            let c = eos.sound_speed(rho);
            assert!((c * c - fd).abs() < 1e-6 * fd);
        }
    }
}
