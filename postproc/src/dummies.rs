//! Dummy seeding on the uncovered arcs (SPEC 5.2): the dummy nodes are the
//! free surface.

use crate::{Boundary, Snapshot};

/// Dummy nodes: points on the uncovered ARC arcs, each carrying its parent
/// particle's field values (looked up through `parent`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dummies {
    /// Horizontal position, m.
    pub x: Vec<f64>,
    /// Vertical position, m.
    pub y: Vec<f64>,
    /// Index of the parent particle in the snapshot.
    pub parent: Vec<u32>,
}

impl Dummies {
    /// Number of dummy nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// Number of dummies on an arc of `width` radians of a circle of radius
/// `radius`, so that their spacing along the arc is at most `spacing`.
pub fn dummies_on_arc(width: f64, radius: f64, spacing: f64) -> usize {
    ((width * radius / spacing).ceil() as usize).max(1)
}

/// Seeds every uncovered arc of `boundary` with dummy nodes on the ARC
/// circle (SPEC 5.2), at most `spacing` apart along the arc (m, the SPEC
/// asks for <= d0/2). The arc is cut into equal pieces and a dummy sits at
/// the middle of each, so no dummy lands on an arc's end, where it would
/// coincide with the neighbouring particle's first dummy.
pub fn seed_dummies(snap: &Snapshot, boundary: &Boundary, spacing: f64) -> Dummies {
    let r = boundary.radius;
    let mut out = Dummies::default();
    for arc in &boundary.arcs {
        let n = dummies_on_arc(arc.width, r, spacing);
        let step = arc.width / n as f64;
        let (cx, cy) = (snap.x[arc.particle as usize], snap.y[arc.particle as usize]);
        for k in 0..n {
            let angle = arc.start + (k as f64 + 0.5) * step;
            out.x.push(cx + r * angle.cos());
            out.y.push(cy + r * angle.sin());
            out.parent.push(arc.particle);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FreeArc;
    use std::f64::consts::PI;

    /// A quarter arc of radius 1 (length pi/2 = 1.571) at spacing 0.5 needs
    /// ceil(3.14) = 4 dummies, at 11.25, 33.75, 56.25 and 78.75 degrees.
    #[test]
    fn a_quarter_arc_gets_four_dummies_at_the_piece_middles() {
        let snap = Snapshot::at_rest(0.0, vec![2.0], vec![3.0]);
        let boundary = Boundary {
            radius: 1.0,
            arcs: vec![FreeArc {
                particle: 0,
                start: 0.0,
                width: PI / 2.0,
            }],
        };
        let d = seed_dummies(&snap, &boundary, 0.5);
        assert_eq!(d.len(), 4);
        for (k, deg) in [11.25f64, 33.75, 56.25, 78.75].iter().enumerate() {
            let a = deg.to_radians();
            assert!((d.x[k] - (2.0 + a.cos())).abs() < 1e-12);
            assert!((d.y[k] - (3.0 + a.sin())).abs() < 1e-12);
            assert_eq!(d.parent[k], 0);
        }
    }
}
