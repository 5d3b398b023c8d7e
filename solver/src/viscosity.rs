//! Monaghan (1992) artificial viscosity, Eq. (13)-(14).

/// eta^2 / hbar^2 of Eq. (14): keeps the denominator away from zero.
pub const ETA2_OVER_H2: f64 = 0.01;

/// Monaghan (1992) artificial viscosity Pi_ij, Eq. (13)-(14), m^5/(kg s^2)
/// (it enters Eq. (15) beside (P_i + P_j)/(rho_i rho_j)).
///
/// `vr` = v_ij . r_ij (m^2/s), `r2` = |r_ij|^2 (m^2), `h` = hbar_ij (m),
/// `c` = cbar_ij (m/s), `rho` = rhobar_ij (kg/m^3). Zero for separating
/// pairs (vr >= 0): the viscosity only resists approach.
#[inline(always)]
pub fn monaghan_viscosity(q1: f64, q2: f64, vr: f64, r2: f64, h: f64, c: f64, rho: f64) -> f64 {
    if vr >= 0.0 {
        return 0.0;
    }
    let phi = h * vr / (r2 + ETA2_OVER_H2 * h * h);
    (-q1 * c * phi + q2 * phi * phi) / rho
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_for_separating_pairs() {
        // r_ij = (0.004, 0), v_ij = (0.5, 0.1): v.r = 0.002 > 0.
        assert_eq!(
            monaghan_viscosity(1.0, 1.0, 0.002, 1.6e-5, 0.0054, 12.0, 1000.0),
            0.0
        );
        assert_eq!(
            monaghan_viscosity(1.0, 1.0, 0.0, 1.6e-5, 0.0054, 12.0, 1000.0),
            0.0
        );
    }

    /// Approaching pair: r_ij = (0.003, 0.004) (|r| = 0.005), v_ij = (-1, -0.5):
    /// v.r = -0.003 - 0.002 = -0.005 m^2/s; h = 0.006, eta^2 = 3.6e-7;
    /// phi = 0.006 * (-0.005) / (2.5e-5 + 3.6e-7) = -3e-5 / 2.536e-5 = -1.1829652996845426;
    /// with q1 = 1, q2 = 1, c = 12, rho = 1000 (evaluated in Python floats):
    /// Pi = (12 * 1.1829652996845426 + 1.1829652996845426^2) / 1000
    ///    = (14.195583596214512 + 1.3994069002577396) / 1000 = 0.015594990496472252.
    #[test]
    fn hand_value_for_an_approaching_pair() {
        let pi = monaghan_viscosity(1.0, 1.0, -0.005, 2.5e-5, 0.006, 12.0, 1000.0);
        assert!((pi - 0.015_594_990_496_472_252).abs() < 1e-15, "{pi}");
        // q1 = 0.1, q2 = 0: only the linear term, 0.1 * 14.195583596214512 / 1000.
        let pi = monaghan_viscosity(0.1, 0.0, -0.005, 2.5e-5, 0.006, 12.0, 1000.0);
        assert!((pi - 0.001_419_558_359_621_451_3).abs() < 1e-16, "{pi}");
    }
}
