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
    force_step_of_ratio(h_over_accel(h, accel))
}

/// h_i / |a_i| of the force criterion, s^2 (infinite when a_i = 0). The
/// criterion grows with it, and a square root and a product by a positive
/// constant round monotonically, so the smallest step over the particles is
/// [`force_step_of_ratio`] of the smallest ratio, bit for bit: the solver
/// takes the minimum of the ratios and one square root a step, not one a
/// particle.
#[inline]
pub fn h_over_accel(h: f64, accel: f64) -> f64 {
    if accel > 0.0 {
        h / accel
    } else {
        f64::INFINITY
    }
}

/// The force criterion 0.25 sqrt(h / |a|) from the ratio h / |a| ([`h_over_accel`]), s.
#[inline]
pub fn force_step_of_ratio(h_over_accel: f64) -> f64 {
    FORCE_COEFF * h_over_accel.sqrt()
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

    /// The step of the smallest ratio is the smallest of the particles'
    /// steps, bit for bit, over ratios that differ in their last bits.
    #[test]
    fn force_step_of_the_smallest_ratio_is_the_smallest_step() {
        let mut next = crate::test_support::uniform(99);
        for _ in 0..200 {
            let h = 0.005 + 1e-3 * next();
            let accels: Vec<f64> = (0..50)
                .map(|k| match k % 3 {
                    0 => 9.81 * (1.0 + 1e-15 * next()),
                    1 => 0.0,
                    _ => 1e4 * next(),
                })
                .collect();
            let smallest_step = accels
                .iter()
                .map(|&a| force_step(h, a))
                .fold(f64::INFINITY, f64::min);
            let smallest_ratio = accels
                .iter()
                .map(|&a| h_over_accel(h, a))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(
                force_step_of_ratio(smallest_ratio).to_bits(),
                smallest_step.to_bits()
            );
        }
        assert_eq!(force_step_of_ratio(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn targets_are_hit_without_slivers() {
        assert_eq!(fit_to_target(1.0, 0.5), (0.5, true));
        assert_eq!(fit_to_target(0.3, 0.5), (0.25, false));
        assert_eq!(fit_to_target(0.2, 0.5), (0.2, false));
    }
}
