//! The Stoker (1957) shallow-water solution of a dam break over a wet bed
//! (docs/reference.md §6): a rarefaction into the reservoir, a uniform middle
//! state, and a bore running into the still channel water.
//!
//! Positions are measured from the gate (x_rel = x - x0), times from the
//! instantaneous removal of the dam. The solution ignores the gate's finite
//! lifting speed and vertical accelerations (no mushroom jet), and holds in
//! the 0.38 m tank only until the rarefaction head reflects from the back
//! wall (x0 / c_l, about 0.31 s for H = 0.15 m).

use crate::error::ReferenceError;
use crate::profile::{Profile, ProfileSource};

/// The middle-state equation of docs/reference.md §6 (Stoker 1957), with
/// c_r^2 = g h_r:
///
/// F(c_m) = -8 c_r^2 c_m^2 (c_l - c_m)^2 + (c_m^2 - c_r^2)^2 (c_m^2 + c_r^2),
///
/// in m^6/s^6; its root in (c_r, c_l) is the middle-state celerity c_m
/// (m/s). Public code often prints (g h_l - c_m^2)^2 in place of
/// (c_m^2 - g h_r)^2; that form is wrong (it does not satisfy the bore's
/// momentum jump).
pub fn middle_state_equation(c_m: f64, c_l: f64, c_r: f64) -> f64 {
    let c_r2 = c_r * c_r;
    let c_m2 = c_m * c_m;
    -8.0 * c_r2 * c_m2 * (c_l - c_m).powi(2) + (c_m2 - c_r2).powi(2) * (c_m2 + c_r2)
}

/// The root of `f` in `[lo, hi]` by bisection, halving until no f64 lies
/// strictly between the ends (machine precision, at most about 64 halvings
/// for positive ends), so no iteration count is guessed. `f(lo)` and
/// `f(hi)` must differ in sign (checked by the caller).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let lo_negative = f(lo) < 0.0;
    loop {
        let mid = lo + 0.5 * (hi - lo);
        if mid <= lo || mid >= hi {
            return mid;
        }
        let value = f(mid);
        if value == 0.0 {
            return mid;
        }
        if (value < 0.0) == lo_negative {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// The Stoker solution for reservoir depth h_l over channel depth h_r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stoker {
    h_l: f64,
    h_r: f64,
    g: f64,
    c_l: f64,
    c_r: f64,
    c_m: f64,
}

impl Stoker {
    /// Solves the middle state for h_l > h_r > 0 (m) and gravity g (m/s^2)
    /// by bisection of [`middle_state_equation`] on (c_r, c_l).
    pub fn new(h_l: f64, h_r: f64, g: f64) -> Result<Self, ReferenceError> {
        let all_finite = h_l.is_finite() && h_r.is_finite() && g.is_finite();
        if !(all_finite && g > 0.0 && h_r > 0.0 && h_l > h_r) {
            return Err(ReferenceError::Stoker(format!(
                "needs h_l > h_r > 0 and g > 0 (got h_l = {h_l} m, h_r = {h_r} m, g = {g} m/s^2); \
                 a dry bed (h_r = 0) is Ritter's solution, not Stoker's"
            )));
        }
        let c_l = (g * h_l).sqrt();
        let c_r = (g * h_r).sqrt();
        let equation = |c: f64| middle_state_equation(c, c_l, c_r);
        // F(c_r) = -8 c_r^4 (c_l - c_r)^2 < 0 and F(c_l) = (c_l^2 - c_r^2)^2 (c_l^2 + c_r^2) > 0
        // in exact arithmetic; check it in floating point all the same.
        let (at_r, at_l) = (equation(c_r), equation(c_l));
        if !(at_r < 0.0 && at_l > 0.0) {
            return Err(ReferenceError::Stoker(format!(
                "the middle-state equation has no sign change on (c_r, c_l) = ({c_r}, {c_l}) m/s \
                 (F = {at_r:e}, {at_l:e}); h_l and h_r are too close to resolve"
            )));
        }
        let c_m = bisect(equation, c_r, c_l);
        Ok(Self {
            h_l,
            h_r,
            g,
            c_l,
            c_r,
            c_m,
        })
    }

    /// Reservoir depth h_l, m.
    pub fn h_l(&self) -> f64 {
        self.h_l
    }

    /// Channel depth h_r, m.
    pub fn h_r(&self) -> f64 {
        self.h_r
    }

    /// Gravity, m/s^2.
    pub fn g(&self) -> f64 {
        self.g
    }

    /// Reservoir celerity c_l = sqrt(g h_l), m/s.
    pub fn c_l(&self) -> f64 {
        self.c_l
    }

    /// Channel celerity c_r = sqrt(g h_r), m/s.
    pub fn c_r(&self) -> f64 {
        self.c_r
    }

    /// Middle-state celerity c_m, m/s.
    pub fn c_m(&self) -> f64 {
        self.c_m
    }

    /// Middle-state depth h_m = c_m^2 / g, m.
    pub fn h_m(&self) -> f64 {
        self.c_m * self.c_m / self.g
    }

    /// Middle-state velocity u_m = 2 (c_l - c_m), m/s.
    pub fn u_m(&self) -> f64 {
        2.0 * (self.c_l - self.c_m)
    }

    /// Bore speed S = 2 c_m^2 (c_l - c_m) / (c_m^2 - g h_r), m/s.
    pub fn bore_speed(&self) -> f64 {
        let c_m2 = self.c_m * self.c_m;
        2.0 * c_m2 * (self.c_l - self.c_m) / (c_m2 - self.c_r * self.c_r)
    }

    /// Rarefaction head x_A - x0 = -c_l t, m from the gate.
    pub fn x_a(&self, t: f64) -> f64 {
        -self.c_l * t
    }

    /// Rarefaction tail x_B - x0 = (2 c_l - 3 c_m) t, m from the gate.
    pub fn x_b(&self, t: f64) -> f64 {
        (2.0 * self.c_l - 3.0 * self.c_m) * t
    }

    /// Bore x_C - x0 = S t, m from the gate.
    pub fn x_c(&self, t: f64) -> f64 {
        self.bore_speed() * t
    }

    /// Depth in the rarefaction fan, (4 / (9 g)) (c_l - x_rel / (2 t))^2, m.
    fn fan_depth(&self, x_rel: f64, t: f64) -> f64 {
        4.0 / (9.0 * self.g) * (self.c_l - x_rel / (2.0 * t)).powi(2)
    }

    /// Velocity in the rarefaction fan, (2/3) (c_l + x_rel / t), m/s.
    fn fan_velocity(&self, x_rel: f64, t: f64) -> f64 {
        2.0 / 3.0 * (self.c_l + x_rel / t)
    }

    /// Water depth h(x, t), m, at x_rel m from the gate and time t s:
    /// h_l for x <= x_A, the fan on (x_A, x_B], h_m on (x_B, x_C], h_r beyond.
    /// For t <= 0, the initial step (h_l for x_rel <= 0).
    pub fn depth(&self, x_rel: f64, t: f64) -> f64 {
        self.by_region(x_rel, t, [self.h_l, self.h_m(), self.h_r], Self::fan_depth)
    }

    /// Depth-averaged velocity u(x, t), m/s: 0 in the still reservoir and
    /// channel, (2/3)(c_l + x_rel/t) in the fan, u_m in the middle state.
    pub fn velocity(&self, x_rel: f64, t: f64) -> f64 {
        self.by_region(x_rel, t, [0.0, self.u_m(), 0.0], Self::fan_velocity)
    }

    /// The value of the region x_rel lies in at time t: `uniform` holds the
    /// reservoir, middle-state and channel values, `fan` gives the
    /// rarefaction's. One place decides the region boundaries, so depth and
    /// velocity cannot disagree about them.
    fn by_region(
        &self,
        x_rel: f64,
        t: f64,
        uniform: [f64; 3],
        fan: fn(&Self, f64, f64) -> f64,
    ) -> f64 {
        let [reservoir, middle, channel] = uniform;
        if t <= 0.0 {
            return if x_rel <= 0.0 { reservoir } else { channel };
        }
        if x_rel <= self.x_a(t) {
            reservoir
        } else if x_rel <= self.x_b(t) {
            fan(self, x_rel, t)
        } else if x_rel <= self.x_c(t) {
            middle
        } else {
            channel
        }
    }

    /// The solution at time t as a profile (m, x from the upstream wall):
    /// h(x, t) sampled over `window` at most `spacing` m apart, plus the
    /// points where the solution has kinks (x_A, x_B) and a vertical step
    /// at the bore (two points at x_C: h_m, then h_r). Points run
    /// downstream, so [`Profile::polygon`] is the region under h(x, t).
    /// `x_gate` is the dam position x0, m.
    ///
    /// # Panics
    /// If the window is empty or `spacing` is not positive (a caller's bug:
    /// these are constants, not user input).
    pub fn profile(&self, t: f64, x_gate: f64, window: (f64, f64), spacing: f64) -> Profile {
        let (lo, hi) = window;
        assert!(
            hi > lo && spacing > 0.0,
            "Stoker profile over {window:?} every {spacing} m"
        );
        let intervals = ((hi - lo) / spacing).ceil().max(1.0) as usize;
        let mut xs: Vec<f64> = (0..=intervals)
            .map(|i| lo + (hi - lo) * i as f64 / intervals as f64)
            .collect();
        let bore = x_gate + self.x_c(t);
        let kinks = [self.x_a(t), self.x_b(t)].map(|x_rel| x_gate + x_rel);
        xs.extend(
            kinks
                .into_iter()
                .chain([bore])
                .filter(|&x| x > lo && x < hi),
        );
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let mut x = Vec::with_capacity(xs.len() + 1);
        let mut y = Vec::with_capacity(xs.len() + 1);
        for point in xs {
            if point == bore {
                // Evaluate at the bore's own x_rel so rounding of x_gate + S t
                // cannot put the upper point on the wrong side.
                x.extend([bore, bore]);
                y.extend([self.depth(self.x_c(t), t), self.h_r]);
            } else {
                x.push(point);
                y.push(self.depth(point - x_gate, t));
            }
        }
        Profile::new(format!("stoker@{t}"), t, x, y, ProfileSource::Stoker)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// Mass and momentum jump residuals across the bore (m^2/s, m^3/s^2):
    /// S (h_m - h_r) - h_m u_m and S h_m u_m - h_m u_m^2 - g/2 (h_m^2 - h_r^2),
    /// the Rankine-Hugoniot conditions of the shallow-water equations for a
    /// bore into still water.
    fn jump_residuals(s: &Stoker) -> (f64, f64) {
        let (h_m, u_m, h_r, speed) = (s.h_m(), s.u_m(), s.h_r(), s.bore_speed());
        let mass = speed * (h_m - h_r) - h_m * u_m;
        let momentum = speed * h_m * u_m - (h_m * u_m * u_m + G / 2.0 * (h_m * h_m - h_r * h_r));
        (mass, momentum)
    }

    #[test]
    fn middle_state_satisfies_both_bore_jump_conditions() {
        for h_r in [0.018, 0.038] {
            let s = Stoker::new(0.15, h_r, G).unwrap();
            let (mass, momentum) = jump_residuals(&s);
            assert!(mass.abs() < 1e-10, "h_r = {h_r}: mass residual {mass:e}");
            assert!(
                momentum.abs() < 1e-10,
                "h_r = {h_r}: momentum residual {momentum:e}"
            );
            assert!(s.c_r() < s.c_m() && s.c_m() < s.c_l());
        }
    }

    #[test]
    fn middle_state_matches_a_40_digit_solve() {
        // mpmath.findroot on the same equation at 40 digits, h_l = 0.15, g = 9.81:
        // h_r = 0.018: c_m = 0.78856370314554981, S = 1.1856725104689047;
        // h_r = 0.038: c_m = 0.90330239110216452, S = 1.1406027734257000.
        let cases = [
            (0.018, 0.788_563_703_145_549_8, 1.185_672_510_468_904_7),
            (0.038, 0.903_302_391_102_164_5, 1.140_602_773_425_7),
        ];
        for (h_r, c_m, speed) in cases {
            let s = Stoker::new(0.15, h_r, G).unwrap();
            assert!((s.c_m() - c_m).abs() < 1e-14, "c_m {} vs {c_m}", s.c_m());
            assert!((s.bore_speed() - speed).abs() < 1e-12);
        }
    }

    #[test]
    fn the_misprinted_cubic_does_not_give_a_bore() {
        // With (g h_l - c_m^2)^2 in place of (c_m^2 - g h_r)^2 the root differs
        // and the momentum jump fails by orders of magnitude more than 1e-10.
        let (h_l, h_r) = (0.15, 0.018);
        let (c_l, c_r) = ((G * h_l).sqrt(), (G * h_r).sqrt());
        let wrong = |c: f64| {
            -8.0 * c_r * c_r * c * c * (c_l - c).powi(2)
                + (c_l * c_l - c * c).powi(2) * (c * c + c_r * c_r)
        };
        let c_wrong = bisect(wrong, c_r, c_l);
        let mut s = Stoker::new(h_l, h_r, G).unwrap();
        s.c_m = c_wrong;
        assert!(jump_residuals(&s).1.abs() > 1e-4);
    }

    #[test]
    fn depth_and_velocity_are_continuous_at_the_rarefaction_ends() {
        for h_r in [0.018, 0.038] {
            let s = Stoker::new(0.15, h_r, G).unwrap();
            let t = 0.3;
            // At x_A the fan gives (4/(9g)) (3 c_l / 2)^2 = c_l^2 / g = h_l; at
            // x_B it gives (4/(9g)) (3 c_m / 2)^2 = h_m.
            assert!((s.fan_depth(s.x_a(t), t) - s.h_l()).abs() < 1e-12);
            assert!((s.fan_depth(s.x_b(t), t) - s.h_m()).abs() < 1e-12);
            assert!(s.fan_velocity(s.x_a(t), t).abs() < 1e-12);
            assert!((s.fan_velocity(s.x_b(t), t) - s.u_m()).abs() < 1e-12);
            // And through the public function, a hair either side.
            for x in [s.x_a(t), s.x_b(t)] {
                let jump = s.depth(x - 1e-9, t) - s.depth(x + 1e-9, t);
                assert!(jump.abs() < 1e-8, "h jumps by {jump:e} at {x}");
            }
            // The bore is the one discontinuity: h_m behind, h_r ahead.
            assert_eq!(s.depth(s.x_c(t), t), s.h_m());
            assert_eq!(s.depth(s.x_c(t) + 1e-9, t), h_r);
            assert_eq!(s.velocity(s.x_c(t) + 1e-9, t), 0.0);
        }
    }

    #[test]
    fn initial_state_is_the_dam() {
        let s = Stoker::new(0.15, 0.038, G).unwrap();
        assert_eq!(s.depth(-0.1, 0.0), 0.15);
        assert_eq!(s.depth(0.1, 0.0), 0.038);
        assert_eq!(s.velocity(-0.1, 0.0), 0.0);
    }

    #[test]
    fn impossible_depths_are_refused_with_a_reason() {
        for (h_l, h_r) in [(0.1, 0.2), (0.1, 0.0), (0.1, 0.1), (f64::NAN, 0.01)] {
            let err = Stoker::new(h_l, h_r, G).unwrap_err().to_string();
            assert!(err.contains("needs h_l > h_r > 0"), "{err}");
        }
        // One bit apart: h_l > h_r, but sqrt(g h_l) and sqrt(g h_r) round to
        // the same f64 (checked in Python, whose floats are the same IEEE
        // doubles), so the equation shows no sign change and the solver says so.
        let h_r = 0.1f64;
        let h_l = f64::from_bits(h_r.to_bits() + 1);
        let err = Stoker::new(h_l, h_r, G).unwrap_err().to_string();
        assert!(err.contains("no sign change"), "{err}");
    }

    #[test]
    fn profile_is_the_region_under_h_with_a_vertical_bore() {
        let s = Stoker::new(0.15, 0.038, G).unwrap();
        let (t, x0) = (0.2, 0.38);
        let p = s.profile(t, x0, (0.3, 1.0), 0.01);
        let bore = x0 + s.x_c(t);
        let at_bore: Vec<usize> = (0..p.len()).filter(|&i| p.x()[i] == bore).collect();
        assert_eq!(at_bore.len(), 2);
        assert_eq!((p.y()[at_bore[0]], p.y()[at_bore[1]]), (s.h_m(), 0.038));
        assert!(p.x().windows(2).all(|w| w[0] <= w[1]), "x runs downstream");
        assert!(
            p.x().windows(2).all(|w| w[1] - w[0] <= 0.01 + 1e-12),
            "spacing kept"
        );
        assert_eq!(p.x_window(), (0.3, 1.0));
        assert_eq!(p.y()[p.len() - 1], 0.038);
        // x = 0.3 is 0.08 m upstream of the gate, inside the fan at t = 0.2 s
        // (x_A = -0.243 m, x_B = -0.057 m): h = (4/(9g)) (c_l + 0.08/0.4)^2
        // = 0.090462 m with c_l = sqrt(9.81 * 0.15) = 1.213054 m/s.
        assert!((p.y()[0] - 0.090462).abs() < 1e-6, "{}", p.y()[0]);
    }
}
