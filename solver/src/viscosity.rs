//! Monaghan (1992) artificial viscosity, Eq. (13)-(14), and the reading of
//! the case's (q1, q2) as its two coefficients.

use crate::config::{CaseConfig, QConvention};
use crate::lanes::Lanes;

/// eta^2 / hbar^2 of Eq. (14): keeps the denominator away from zero.
pub const ETA2_OVER_H2: f64 = 0.01;

/// The two coefficients of Eq. (13): `linear` multiplies the c-scaled term
/// -cbar phi, `quadratic` the phi^2 term (both dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscosityCoefficients {
    /// Coefficient of -cbar_ij phi_ij.
    pub linear: f64,
    /// Coefficient of phi_ij^2.
    pub quadratic: f64,
}

impl ViscosityCoefficients {
    /// (q1, q2) read by `convention` (docs/model.md §2: which is which is open).
    ///
    /// - `eq13`: Eq. (13) as the paper prints it, q1 linear, q2 quadratic.
    /// - `ls-dyna`: the paper ran LS-DYNA, whose cards name the coefficients
    ///   the other way round. `*CONTROL_BULK_VISCOSITY` has Q1 "default
    ///   quadratic viscosity coefficient (default = 1.5)" and Q2 "default
    ///   linear viscosity coefficient (default = 0.06)" (Ansys's keyword
    ///   reference as shipped in `ansys/pydyna`,
    ///   `keyword_classes/auto/control_bulk_viscosity.py`; the same in
    ///   d3VIEW's note "Bulk viscosity for shells and solids in LS-DYNA":
    ///   "Q1 is called as the quadratic term"). `*SECTION_SPH` carries no
    ///   viscosity field (CSLH, HMIN, HMAX, SPHINI, DEATH, START, SPHKERN),
    ///   and `*CONTROL_SPH` IAVIS = 0 (the default) selects "Monaghan type
    ///   artificial viscosity" (the only one in 2D), so the SPH particles'
    ///   Monaghan term takes its coefficients from those Q1/Q2 fields: a
    ///   paper "q1 = 0.1, q2 = 0" typed into them is a quadratic 0.1 and no
    ///   linear term. Radioss's Monaghan SPH viscosity (Altair theory
    ///   manual) also lists the quadratic qa before the linear qb. The
    ///   LS-DYNA theory manual's own SPH formula was not among the sources
    ///   we could read: the mapping is inferred from the card names.
    ///
    /// Applied once, when the case is set up: the pair loop sees only
    /// (linear, quadratic).
    pub fn read(convention: QConvention, q1: f64, q2: f64) -> ViscosityCoefficients {
        let (linear, quadratic) = match convention {
            QConvention::Eq13 => (q1, q2),
            QConvention::LsDyna => (q2, q1),
        };
        ViscosityCoefficients { linear, quadratic }
    }

    /// The coefficients of a case: its (q1, q2) read by its `q_convention`.
    pub fn from_case(case: &CaseConfig) -> ViscosityCoefficients {
        ViscosityCoefficients::read(case.q_convention, case.q1, case.q2)
    }
}

/// Monaghan (1992) artificial viscosity Pi_ij, Eq. (13)-(14), m^5/(kg s^2)
/// (it enters Eq. (15) beside (P_i + P_j)/(rho_i rho_j)):
/// Pi = (-linear cbar phi + quadratic phi^2) / rhobar,
/// phi = hbar v.r / (r^2 + eta^2).
///
/// `vr` = v_ij . r_ij (m^2/s), `r2` = |r_ij|^2 (m^2), `h` = hbar_ij (m),
/// `c` = cbar_ij (m/s), `rho` = rhobar_ij (kg/m^3). Zero for separating
/// pairs (vr >= 0): the viscosity only resists approach. Lane by lane
/// ([`crate::lanes`]; `f64` for one pair).
#[inline(always)]
pub fn monaghan_viscosity<L: Lanes>(
    k: ViscosityCoefficients,
    vr: L,
    r2: L,
    h: L,
    c: L,
    rho: L,
) -> L {
    let s = L::splat;
    let phi = h * vr / (r2 + s(ETA2_OVER_H2) * h * h);
    let pi = (s(-k.linear) * c * phi + s(k.quadratic) * phi * phi) / rho;
    L::select(vr.ge(s(0.0)), s(0.0), pi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coefficients(linear: f64, quadratic: f64) -> ViscosityCoefficients {
        ViscosityCoefficients { linear, quadratic }
    }

    #[test]
    fn zero_for_separating_pairs() {
        // r_ij = (0.004, 0), v_ij = (0.5, 0.1): v.r = 0.002 > 0.
        let k = coefficients(1.0, 1.0);
        assert_eq!(
            monaghan_viscosity(k, 0.002, 1.6e-5, 0.0054, 12.0, 1000.0),
            0.0
        );
        assert_eq!(
            monaghan_viscosity(k, 0.0, 1.6e-5, 0.0054, 12.0, 1000.0),
            0.0
        );
    }

    /// Approaching pair: r_ij = (0.003, 0.004) (|r| = 0.005), v_ij = (-1, -0.5):
    /// v.r = -0.003 - 0.002 = -0.005 m^2/s; h = 0.006, eta^2 = 3.6e-7;
    /// phi = 0.006 * (-0.005) / (2.5e-5 + 3.6e-7) = -3e-5 / 2.536e-5 = -1.1829652996845426;
    /// with linear = quadratic = 1, c = 12, rho = 1000 (evaluated in Python floats):
    /// Pi = (12 * 1.1829652996845426 + 1.1829652996845426^2) / 1000
    ///    = (14.195583596214512 + 1.3994069002577396) / 1000 = 0.015594990496472252.
    #[test]
    fn hand_value_for_an_approaching_pair() {
        let pi = monaghan_viscosity(coefficients(1.0, 1.0), -0.005, 2.5e-5, 0.006, 12.0, 1000.0);
        assert!((pi - 0.015_594_990_496_472_252).abs() < 1e-15, "{pi}");
    }

    #[test]
    fn conventions_swap_q1_and_q2() {
        assert_eq!(
            ViscosityCoefficients::read(QConvention::Eq13, 0.3, 0.7),
            coefficients(0.3, 0.7)
        );
        assert_eq!(
            ViscosityCoefficients::read(QConvention::LsDyna, 0.3, 0.7),
            coefficients(0.7, 0.3)
        );
        let case = CaseConfig {
            q_convention: QConvention::LsDyna,
            q1: 1.5,
            q2: 0.06,
            ..CaseConfig::default()
        };
        assert_eq!(
            ViscosityCoefficients::from_case(&case),
            coefficients(0.06, 1.5)
        );
    }

    /// The pair above read both ways (Python floats, phi as above, c phi =
    /// 14.195583596214512, phi^2 = 1.3994069002577396):
    ///
    /// (q1, q2) = (0.1, 0): eq13 0.1 c phi / 1000 = 0.0014195583596214513;
    /// ls-dyna 0.1 phi^2 / 1000 = 0.00013994069002577398 (ten times
    /// smaller: phi is about 1 here while c = 12).
    ///
    /// (q1, q2) = (0.3, 0.7): eq13 (0.3 c phi + 0.7 phi^2) / 1000 =
    /// 0.00523825990904477; ls-dyna (0.7 c phi + 0.3 phi^2) / 1000 =
    /// 0.010356730587427478.
    #[test]
    fn hand_values_under_both_conventions() {
        let pi = |convention, q1, q2| {
            let k = ViscosityCoefficients::read(convention, q1, q2);
            monaghan_viscosity(k, -0.005, 2.5e-5, 0.006, 12.0, 1000.0)
        };
        let cases = [
            (QConvention::Eq13, 0.1, 0.0, 0.001_419_558_359_621_451_3),
            (QConvention::LsDyna, 0.1, 0.0, 0.000_139_940_690_025_773_98),
            (QConvention::Eq13, 0.3, 0.7, 0.005_238_259_909_044_77),
            (QConvention::LsDyna, 0.3, 0.7, 0.010_356_730_587_427_478),
        ];
        for (convention, q1, q2, want) in cases {
            let got = pi(convention, q1, q2);
            assert!(
                (got - want).abs() < 1e-15,
                "{convention:?} ({q1}, {q2}): {got} vs {want}"
            );
        }
    }
}
