//! Dummy seeding on the uncovered arcs (docs/metric.md §5.2): the dummy nodes are the
//! free surface.

use crate::{Boundary, Snapshot, SurfaceParams, Walls};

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

/// Seeds every uncovered arc of `boundary` with dummy nodes (docs/metric.md §5.2):
/// in the arc's directions, at the surface radius s of `params` from the
/// particle (where its water ends, not on the ARC circle of radius r),
/// at most the dummy spacing apart along the arc (m, docs/metric.md §5.2 asks for
/// <= d0/2). The arc is cut into equal pieces and a dummy sits at the
/// middle of each, so no dummy lands on an arc's end, where it would
/// coincide with the neighbouring particle's first dummy.
pub fn seed_dummies(snap: &Snapshot, boundary: &Boundary, params: &SurfaceParams) -> Dummies {
    let s = params.surface_radius;
    let mut out = Dummies::default();
    for arc in &boundary.arcs {
        let n = dummies_on_arc(arc.width, s, params.dummy_spacing);
        let step = arc.width / n as f64;
        let (cx, cy) = (snap.x[arc.particle as usize], snap.y[arc.particle as usize]);
        for k in 0..n {
            let angle = arc.start + (k as f64 + 0.5) * step;
            out.x.push(cx + s * angle.cos());
            out.y.push(cy + s * angle.sin());
            out.parent.push(arc.particle);
        }
    }
    out
}

/// The wall nodes (docs/metric.md §5.3, our addition): for every particle closer than
/// `radius` (m) to a wall segment, the foot of the perpendicular on it when
/// that lies on the segment, carrying the particle's fields. Walls cover
/// the arcs facing them, so no dummy is seeded there; these nodes let the
/// fluid region reach the wall instead of stopping at the particle centres
/// about d0/2 off it, where it would count as missing water.
pub fn seed_wall_nodes(snap: &Snapshot, walls: &Walls, radius: f64) -> Dummies {
    let mut out = Dummies::default();
    for seg in &walls.segments {
        let (dx, dy) = (seg.b[0] - seg.a[0], seg.b[1] - seg.a[1]);
        let len2 = dx * dx + dy * dy;
        if len2 == 0.0 {
            continue;
        }
        for i in 0..snap.len() {
            let t = ((snap.x[i] - seg.a[0]) * dx + (snap.y[i] - seg.a[1]) * dy) / len2;
            if !(0.0..=1.0).contains(&t) {
                continue;
            }
            let (fx, fy) = (seg.a[0] + t * dx, seg.a[1] + t * dy);
            if (fx - snap.x[i]).hypot(fy - snap.y[i]) < radius {
                out.x.push(fx);
                out.y.push(fy);
                out.parent.push(i as u32);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FreeArc;
    use std::f64::consts::PI;

    /// A quarter arc at surface radius 1 (length pi/2 = 1.571; the ARC
    /// radius 2 plays no part) at spacing 0.5 needs ceil(3.14) = 4
    /// dummies, at 11.25, 33.75, 56.25 and 78.75 degrees.
    #[test]
    fn a_quarter_arc_gets_four_dummies_at_the_piece_middles() {
        let snap = Snapshot::at_rest(0.0, vec![2.0], vec![3.0]);
        let boundary = Boundary {
            radius: 2.0,
            arcs: vec![FreeArc {
                particle: 0,
                start: 0.0,
                width: PI / 2.0,
            }],
        };
        let params = SurfaceParams {
            radius: 2.0,
            dummy_spacing: 0.5,
            surface_radius: 1.0,
            particle_reach: 2.0,
        };
        let d = seed_dummies(&snap, &boundary, &params);
        assert_eq!(d.len(), 4);
        for (k, deg) in [11.25f64, 33.75, 56.25, 78.75].iter().enumerate() {
            let a = deg.to_radians();
            assert!((d.x[k] - (2.0 + a.cos())).abs() < 1e-12);
            assert!((d.y[k] - (3.0 + a.sin())).abs() < 1e-12);
            assert_eq!(d.parent[k], 0);
        }
    }
}

#[cfg(test)]
mod wall_tests {
    use super::*;
    use crate::Segment;

    /// A bed at y = 0 under particles at heights 0.5 and 1.5 with r = 1:
    /// only the lower one (0.5 < 1) gets a wall node, straight below it.
    #[test]
    fn only_particles_within_the_radius_get_a_wall_node() {
        let snap = Snapshot::at_rest(0.0, vec![2.0, 3.0], vec![0.5, 1.5]);
        let bed = Walls {
            segments: vec![Segment {
                a: [0.0, 0.0],
                b: [5.0, 0.0],
            }],
        };
        let w = seed_wall_nodes(&snap, &bed, 1.0);
        assert_eq!(
            (w.x.clone(), w.y.clone(), w.parent.clone()),
            (vec![2.0], vec![0.0], vec![0])
        );
    }
}
