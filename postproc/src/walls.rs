//! Solid walls as line segments: they cover the ARC arcs that face them.

use serde::{Deserialize, Serialize};

/// A straight wall segment from `a` to `b`, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// One end, m.
    pub a: [f64; 2],
    /// The other end, m.
    pub b: [f64; 2],
}

/// The solid walls of one snapshot (fixed walls plus the gate at that time).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Walls {
    /// The segments; their side does not matter.
    pub segments: Vec<Segment>,
}

impl Walls {
    /// No walls at all: every unpaired arc is free surface.
    pub fn none() -> Self {
        Walls::default()
    }

    /// A tank: the bed y = 0 from `x0` to `x1` and vertical walls at both
    /// ends up to `height`, m (what `--tank X0,X1` means for foreign dumps).
    pub fn tank(x0: f64, x1: f64, height: f64) -> Self {
        Walls {
            segments: vec![
                Segment {
                    a: [x0, 0.0],
                    b: [x1, 0.0],
                },
                Segment {
                    a: [x0, 0.0],
                    b: [x0, height],
                },
                Segment {
                    a: [x1, 0.0],
                    b: [x1, height],
                },
            ],
        }
    }

    /// The directions, seen from the centre `c`, in which a ray of length
    /// `r` hits `seg`: an angular interval `(start, width)` in radians, or
    /// `None` when the segment does not enter the circle.
    ///
    /// The segment is clipped to the disk of radius `r`; the directions to
    /// the clipped piece form one interval narrower than pi (a centre on
    /// the segment's line sees nothing and is skipped).
    pub fn facing_interval(seg: &Segment, c: [f64; 2], r: f64) -> Option<(f64, f64)> {
        let (ax, ay) = (seg.a[0] - c[0], seg.a[1] - c[1]);
        let (dx, dy) = (seg.b[0] - seg.a[0], seg.b[1] - seg.a[1]);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            return None;
        }
        // |a + t d|^2 = r^2: the parameters where the line crosses the circle.
        let half_b = ax * dx + ay * dy;
        let cc = ax * ax + ay * ay - r * r;
        let disc = half_b * half_b - len2 * cc;
        if disc <= 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let t0 = ((-half_b - root) / len2).max(0.0);
        let t1 = ((-half_b + root) / len2).min(1.0);
        if t0 >= t1 {
            return None;
        }
        let p0 = (ax + t0 * dx, ay + t0 * dy);
        let p1 = (ax + t1 * dx, ay + t1 * dy);
        let cross = p0.0 * p1.1 - p0.1 * p1.0;
        if cross.abs() <= 1e-14 * r * r {
            return None;
        }
        let (from, to) = if cross > 0.0 { (p0, p1) } else { (p1, p0) };
        let start = from.1.atan2(from.0);
        let width = cross.abs().atan2(from.0 * to.0 + from.1 * to.1);
        Some((start, width))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A bed at distance r/2 below the centre is seen over +-60 degrees
    /// about straight down (cos 60 = 1/2), i.e. from 210 to 330 degrees.
    #[test]
    fn bed_below_is_seen_over_120_degrees() {
        let bed = Segment {
            a: [-5.0, 0.0],
            b: [5.0, 0.0],
        };
        let (start, width) = Walls::facing_interval(&bed, [0.0, 0.5], 1.0).unwrap();
        assert!((start.rem_euclid(2.0 * PI) - 210f64.to_radians()).abs() < 1e-12);
        assert!((width - 120f64.to_radians()).abs() < 1e-12);
    }

    /// A segment that ends under the centre is seen from its end (270
    /// degrees) to where it leaves the circle (210 degrees).
    #[test]
    fn a_segment_ending_inside_is_clipped_at_its_end() {
        let bed = Segment {
            a: [-5.0, 0.0],
            b: [0.0, 0.0],
        };
        let (start, width) = Walls::facing_interval(&bed, [0.0, 0.5], 1.0).unwrap();
        assert!((start.rem_euclid(2.0 * PI) - 210f64.to_radians()).abs() < 1e-12);
        assert!((width - 60f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn a_far_wall_is_not_seen() {
        let bed = Segment {
            a: [-5.0, 0.0],
            b: [5.0, 0.0],
        };
        assert!(Walls::facing_interval(&bed, [0.0, 1.5], 1.0).is_none());
    }
}
