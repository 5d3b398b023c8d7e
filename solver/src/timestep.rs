//! The time step: Eq. (16) with the force criterion.

/// Coefficient of the force criterion dt_f = FORCE_COEFF min_i sqrt(h_i / |a_i|)
/// (Monaghan 1992; docs/model.md §2).
pub const FORCE_COEFF: f64 = 0.25;

/// Eq. (16) for one particle: C_CFL h_i / (c_i + |v_i|), s.
#[inline]
pub fn courant_step(cfl: f64, h: f64, c: f64, speed: f64) -> f64 {
    cfl * h / (c + speed)
}

/// The force criterion for one particle: 0.25 sqrt(h_i / |a_i|), s
/// (infinite when a_i = 0).
#[inline]
pub fn force_step(h: f64, accel: f64) -> f64 {
    if accel > 0.0 {
        FORCE_COEFF * (h / accel).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Shortens a step so that the next output time is hit exactly and without
/// leaving a sliver: a step that would pass `remaining` becomes `remaining`;
/// one that would leave less than itself is split in two halves. Returns
/// (dt, lands_on_target).
#[inline]
pub fn fit_to_target(dt: f64, remaining: f64) -> (f64, bool) {
    if dt >= remaining {
        (remaining, true)
    } else if 2.0 * dt > remaining {
        (0.5 * remaining, false)
    } else {
        (dt, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 0.3 * 0.0054 / (12 + 2) = 1.1571428571428572e-4 s.
    #[test]
    fn courant_by_hand() {
        assert!((courant_step(0.3, 0.0054, 12.0, 2.0) - 1.157_142_857_142_857_2e-4).abs() < 1e-18);
    }

    /// 0.25 sqrt(0.0054 / 9.81) = 0.25 * 0.0234619 = 5.865464e-3 s.
    #[test]
    fn force_by_hand() {
        assert!((force_step(0.0054, 9.81) - 0.25 * (0.0054f64 / 9.81).sqrt()).abs() < 1e-18);
        assert!((force_step(0.0054, 9.81) - 5.865_464e-3).abs() < 1e-9);
        assert_eq!(force_step(0.0054, 0.0), f64::INFINITY);
    }

    #[test]
    fn targets_are_hit_without_slivers() {
        assert_eq!(fit_to_target(1.0, 0.5), (0.5, true));
        assert_eq!(fit_to_target(0.3, 0.5), (0.25, false));
        assert_eq!(fit_to_target(0.2, 0.5), (0.2, false));
    }
}
