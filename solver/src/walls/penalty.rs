//! The paper's wall model: penalty node-to-surface contact, frictionless.

use super::{WallModel, fill_accelerations, through_gate};
use crate::geometry::{Gate, WallLine};
use crate::particles::Particles;

/// Penalty node-to-surface contact between the fluid particles (slave
/// nodes) and rigid wall segments (master surface), docs/model.md §4.
///
/// Each wall is a straight line of segments of length `wall_scale * d0`. A
/// particle closer to a wall than the contact distance d0/2 feels a spring
/// force k * penetration along the normal from its closest point on the
/// wall, nothing tangential (free slip). The segments of one wall are
/// collinear, so the closest point on the closest segment is the closest
/// point on the line; each wall (and the gate, both of its faces) acts once.
///
/// Stiffness: per unit mass, k/m = omega^2 with omega = sqrt(wall_scale) c / h0,
/// c the sound speed at rho0. Why: (1) with the time step of Eq. (16),
/// omega dt <= C_CFL sqrt(wall_scale) < 2, so the explicit spring is stable
/// and never limits dt below Eq. (16); (2) a particle arriving at speed v
/// penetrates v / omega = v h0 / c, i.e. 0.2 d0 at 2 m/s with c = 12 m/s and
/// 3e-4 d0 with c = 1484 m/s; (3) LS-DYNA's penalty stiffness is proportional
/// to the segment's size (k = f K A / diagonal for shells), so a finer wall
/// mesh is a softer wall: that is how `wall_scale` enters.
#[derive(Debug, Clone)]
pub struct PenaltyContact {
    walls: Vec<WallLine>,
    /// The fixed walls as segments with their contact boxes (computed once:
    /// every fluid particle asks every wall at every step).
    segments: Vec<Segment>,
    gate: Option<Gate>,
    /// Contact distance d0/2, m.
    contact: f64,
    /// omega^2 = k/m, 1/s^2.
    stiffness: f64,
}

impl PenaltyContact {
    /// The contact for particle spacing d0, smoothing length h0, sound speed
    /// c at rho0 and segment length `wall_scale * d0`.
    pub fn new(
        walls: Vec<WallLine>,
        gate: Option<Gate>,
        d0: f64,
        h0: f64,
        c: f64,
        wall_scale: f64,
    ) -> Self {
        let omega = wall_scale.sqrt() * c / h0;
        let contact = 0.5 * d0;
        PenaltyContact {
            segments: walls
                .iter()
                .map(|w| Segment::new(w.a, w.b, contact))
                .collect(),
            walls,
            gate,
            contact,
            stiffness: omega * omega,
        }
    }

    /// Penalty acceleration from one wall segment, m/s^2 (Hooke's law on the penetration).
    #[inline]
    fn push_from(&self, segment: &Segment, p: [f64; 2]) -> [f64; 2] {
        // Most particles are far from most walls: reject them on the
        // segment's bounding box grown by the contact distance.
        let [x0, x1, y0, y1] = segment.contact_box;
        if p[0] < x0 || p[0] > x1 || p[1] < y0 || p[1] > y1 {
            return [0.0, 0.0];
        }
        let (a, b) = (segment.a, segment.b);
        let q = closest_point(a, b, p);
        let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
        let d2 = dx * dx + dy * dy;
        if d2 >= self.contact * self.contact || d2 == 0.0 {
            return [0.0, 0.0];
        }
        let d = d2.sqrt();
        let f = self.stiffness * (self.contact - d) / d;
        [f * dx, f * dy]
    }

    /// Penalty acceleration from the fixed walls and then the gate's
    /// segment `gate` (where it is at the time asked), m/s^2.
    #[inline]
    fn push_from_all(&self, gate: Option<&Segment>, p: [f64; 2]) -> [f64; 2] {
        let mut acc = [0.0, 0.0];
        for segment in self.segments.iter().chain(gate) {
            let f = self.push_from(segment, p);
            acc[0] += f[0];
            acc[1] += f[1];
        }
        acc
    }

    /// The gate's segment at time t, if it still reaches below its top.
    fn gate_segment(&self, t: f64) -> Option<Segment> {
        let g = self.gate.as_ref()?;
        let bottom = g.bottom(t);
        (bottom < g.y_top).then(|| Segment::new([g.x, bottom], [g.x, g.y_top], self.contact))
    }
}

/// A wall segment a-b and its bounding box grown by the contact distance
/// (`[x0, x1, y0, y1]`, m): outside it a particle feels nothing.
#[derive(Debug, Clone, Copy)]
struct Segment {
    a: [f64; 2],
    b: [f64; 2],
    contact_box: [f64; 4],
}

impl Segment {
    fn new(a: [f64; 2], b: [f64; 2], contact: f64) -> Segment {
        let contact_box = [
            a[0].min(b[0]) - contact,
            a[0].max(b[0]) + contact,
            a[1].min(b[1]) - contact,
            a[1].max(b[1]) + contact,
        ];
        Segment { a, b, contact_box }
    }
}

/// Closest point to p on the segment a-b.
#[inline]
fn closest_point(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> [f64; 2] {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let len2 = ex * ex + ey * ey;
    let s = (((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2).clamp(0.0, 1.0);
    [a[0] + s * ex, a[1] + s * ey]
}

impl WallModel for PenaltyContact {
    fn name(&self) -> &'static str {
        "penalty"
    }

    fn acceleration(&self, t: f64, p: [f64; 2], _v: [f64; 2]) -> [f64; 2] {
        self.push_from_all(self.gate_segment(t).as_ref(), p)
    }

    /// The gate's segment once per call, not once per particle.
    fn accelerations(&self, t: f64, p: &Particles, first: usize, ax: &mut [f64], ay: &mut [f64]) {
        let gate = self.gate_segment(t);
        fill_accelerations(first, ax, ay, |i| {
            self.push_from_all(gate.as_ref(), [p.x[i], p.y[i]])
        });
    }

    fn crossing(&self, t: f64, from: [f64; 2], to: [f64; 2]) -> Option<String> {
        through_gate(self.gate.as_ref()?, t, from, to)
    }

    fn fixed_walls(&self) -> &[WallLine] {
        &self.walls
    }

    fn gate(&self) -> Option<&Gate> {
        self.gate.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::TANK_DEPTH;
    use crate::geometry::Geometry;

    fn contact() -> PenaltyContact {
        let g = Geometry::dam_break(0.018, TANK_DEPTH);
        // d0 = 0.004, h0 = 0.0048, c = 12: omega^2 = 12^2 / 0.0048^2 = 6.25e6 1/s^2.
        PenaltyContact::new(g.walls, g.gate, 0.004, 0.0048, 12.0, 1.0)
    }

    /// 0.5 mm into the bed's contact zone (y = 1.5 mm, contact 2 mm):
    /// a = 6.25e6 * 5e-4 = 3125 m/s^2, straight up.
    #[test]
    fn spring_force_by_hand() {
        let a = contact().acceleration(0.0, [1.0, 0.0015], [0.0, 0.0]);
        assert!((a[1] - 3125.0).abs() < 1e-6, "{a:?}");
        assert_eq!(a[0], 0.0);
        assert_eq!(
            contact().acceleration(0.0, [1.0, 0.0021], [0.0, 0.0]),
            [0.0, 0.0]
        );
    }

    /// wall_scale 2 doubles the stiffness: 6250 m/s^2.
    #[test]
    fn scale_changes_stiffness() {
        let g = Geometry::dam_break(0.018, TANK_DEPTH);
        let c = PenaltyContact::new(g.walls, g.gate, 0.004, 0.0048, 12.0, 2.0);
        assert!((c.acceleration(0.0, [1.0, 0.0015], [0.0, 0.0])[1] - 6250.0).abs() < 1e-6);
    }

    /// Both faces of the gate push outward; once lifted past a particle it is free.
    #[test]
    fn gate_pushes_both_ways_then_lifts() {
        let c = contact();
        let left = c.acceleration(0.0, [0.38 - 0.001, 0.05], [0.0, 0.0]);
        let right = c.acceleration(0.0, [0.38 + 0.001, 0.05], [0.0, 0.0]);
        assert!((left[0] + 6250.0).abs() < 1e-6 && (right[0] - 6250.0).abs() < 1e-6);
        // At t = 0.05 s the lower edge is at 0.075 m: a particle at 0.05 m is below it.
        assert_eq!(
            c.acceleration(0.05, [0.38 - 0.001, 0.05], [0.0, 0.0]),
            [0.0, 0.0]
        );
    }

    /// The batch gives each particle the bits of its own call, at the walls,
    /// at both faces of the gate and under it, at two times of the lift.
    #[test]
    fn accelerations_are_the_per_particle_ones() {
        let c = contact();
        let mut p = Particles::default();
        for k in 0..60 {
            let s = f64::from(k) / 60.0;
            for pos in [
                [0.001 + s, 0.0015],
                [0.3785 + 0.003 * s, 0.1 * s],
                [0.0015, 0.15 * s],
            ] {
                p.push(0, pos, 1000.0, 0.0048, 0.016);
            }
        }
        for t in [0.0, 0.05] {
            let (mut ax, mut ay) = (vec![f64::NAN; p.len() - 7], vec![f64::NAN; p.len() - 7]);
            c.accelerations(t, &p, 7, &mut ax, &mut ay);
            for (k, (ax, ay)) in ax.iter().zip(&ay).enumerate() {
                let i = 7 + k;
                let one = c.acceleration(t, [p.x[i], p.y[i]], [0.0, 0.0]);
                assert_eq!(
                    [ax.to_bits(), ay.to_bits()],
                    one.map(f64::to_bits),
                    "particle {i}"
                );
            }
            assert!(
                ax.iter().any(|&a| a != 0.0),
                "no particle felt a wall at t = {t}"
            );
        }
    }

    #[test]
    fn crossing_the_gate_is_caught_but_passing_under_is_not() {
        let c = contact();
        assert!(c.crossing(0.01, [0.379, 0.1], [0.381, 0.1]).is_some());
        assert!(c.crossing(0.1, [0.379, 0.1], [0.381, 0.1]).is_none());
    }
}
