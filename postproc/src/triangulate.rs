//! Delaunay triangulation of particles and dummies (spade) and the rule
//! that drops the triangles spanning air (SPEC 5.3).
//!
//! The rule: **a triangle is fluid when its centroid lies within
//! 1.15 r (r the ARC radius) of the particle behind at least one of its
//! corners** (the particle itself, or a dummy's or wall node's parent). The fluid region is thereby the
//! triangulated union of the particles' ARC disks: a triangle inside the
//! liquid or along its surface has its centroid in a corner's disk, while a
//! triangle bridging air (across a gap between blobs, over a cavity, along
//! the convex hull) has its centroid farther than r from all three. The
//! 15 % slack ([`FLUID_RULE_SLACK`]) keeps the thin triangles that bridge
//! the notch where two surface particles' circles meet: with dummies at
//! most d0/2 apart their centroid lies up to about 0.06 r outside both
//! circles, while a triangle bridging air has its centroid at least a third
//! of the air gap out (0.33 r for the 1 d0 of air between two blobs 3 d0
//! apart). See
//! `docs/fluid-triangle-rule.svg` and the tests in `tests/fluid_region.rs`.

use crate::{Dummies, PostError, Snapshot};
use spade::handles::{FixedFaceHandle, FixedVertexHandle};
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// A vertex of the triangulation: a fluid particle or a dummy node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Position, m.
    pub position: Point2<f64>,
    /// The particle whose fields this node carries: itself, or a dummy's parent.
    pub parent: u32,
    /// What the node is.
    pub kind: NodeKind,
}

/// The three kinds of triangulation vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeKind {
    /// A fluid particle.
    Particle,
    /// A dummy node on an uncovered ARC arc: the free surface (SPEC 5.2).
    Dummy,
    /// A particle's foot on a wall within its ARC circle: it extends the
    /// fluid region from the particles (which sit about d0/2 off a wall) to
    /// the wall itself, as the experiment's water does.
    Wall,
}

impl HasPosition for Node {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// A hint generator that remembers nothing: every lookup passes its own
/// hint (the walk from the previous grid node), and a shared "last used
/// vertex" would only make the threads fight over one cache line.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoHint;

impl spade::HintGenerator<f64> for NoHint {
    fn get_hint(&self, _: Point2<f64>) -> FixedVertexHandle {
        FixedVertexHandle::from_index(0)
    }
    fn notify_vertex_lookup(&self, _: FixedVertexHandle) {}
    fn notify_vertex_inserted(&mut self, _: FixedVertexHandle, _: Point2<f64>) {}
    fn notify_vertex_removed(
        &mut self,
        _: Option<Point2<f64>>,
        _: FixedVertexHandle,
        _: Point2<f64>,
    ) {
    }
    fn initialize_from_triangulation<TR, V>(_: &TR) -> Self
    where
        TR: Triangulation<Vertex = V>,
        V: HasPosition<Scalar = f64>,
    {
        NoHint
    }
}

/// spade's Delaunay triangulation of the particles, dummies and wall nodes.
pub type MeshTriangulation = DelaunayTriangulation<Node, (), (), (), NoHint>;

/// The triangulation with its fluid triangles marked.
pub struct FluidMesh {
    /// spade's Delaunay triangulation of particles and dummies.
    pub tri: MeshTriangulation,
    /// Per face index (spade's, the outer face 0 included): kept as fluid.
    pub fluid: Vec<bool>,
    /// ARC radius the rule used, m.
    pub radius: f64,
    /// Per face index: its corners' vertex indices, counter-clockwise.
    pub(crate) corners: Vec<[u32; 3]>,
    /// Per face index: the face across the edge opposite corner k (0 = outside).
    pub(crate) across: Vec<[u32; 3]>,
    /// Per vertex index: its position, m.
    pub(crate) positions: Vec<[f64; 2]>,
    /// Bounding box of the vertices `[x0, x1, y0, y1]`, m: nothing outside is fluid.
    pub(crate) bbox: [f64; 4],
}

/// spade's index of the outer face.
pub(crate) const OUTER_FACE: u32 = 0;

/// How far beyond the ARC radius a fluid triangle's centroid may lie, as a
/// factor of r (see the module doc).
pub const FLUID_RULE_SLACK: f64 = 1.15;

/// The fluid-triangle rule (SPEC 5.3): true when the centroid of the
/// triangle `corners` lies within [`FLUID_RULE_SLACK`] x `radius` of at
/// least one of the `parents` (the particles behind the corners), all in m.
pub fn is_fluid_triangle(corners: [[f64; 2]; 3], parents: [[f64; 2]; 3], radius: f64) -> bool {
    let cx = (corners[0][0] + corners[1][0] + corners[2][0]) / 3.0;
    let cy = (corners[0][1] + corners[1][1] + corners[2][1]) / 3.0;
    let r2 = (FLUID_RULE_SLACK * radius).powi(2);
    parents
        .iter()
        .any(|p| (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy) <= r2)
}

/// Triangulates the fluid particles of `snap`, the surface `dummies` and
/// the `wall_nodes` (see [`crate::seed_wall_nodes`]) with spade's bulk
/// loader and marks the fluid triangles by [`is_fluid_triangle`] with the
/// ARC `radius` (m).
pub fn triangulate(
    snap: &Snapshot,
    dummies: &Dummies,
    wall_nodes: &Dummies,
    radius: f64,
) -> Result<FluidMesh, PostError> {
    let particles = (0..snap.len()).map(|i| Node {
        position: Point2::new(snap.x[i], snap.y[i]),
        parent: i as u32,
        kind: NodeKind::Particle,
    });
    let seeded = |set: &Dummies, kind: NodeKind| {
        (0..set.len())
            .map(|k| Node {
                position: Point2::new(set.x[k], set.y[k]),
                parent: set.parent[k],
                kind,
            })
            .collect::<Vec<_>>()
    };
    let nodes: Vec<Node> = particles
        .chain(seeded(dummies, NodeKind::Dummy))
        .chain(seeded(wall_nodes, NodeKind::Wall))
        .collect();
    let tri = MeshTriangulation::bulk_load(nodes)
        .map_err(|e| PostError::Triangulation(format!("{e:?}")))?;
    // Flat copies of the topology: the grid walk reads these arrays
    // instead of chasing spade's half-edges for every node.
    let positions: Vec<[f64; 2]> = tri
        .vertices()
        .map(|v| [v.position().x, v.position().y])
        .collect();
    let mut corners = vec![[0u32; 3]; tri.num_all_faces()];
    let mut across = vec![[OUTER_FACE; 3]; tri.num_all_faces()];
    let mut fluid = vec![false; tri.num_all_faces()];
    for face in tri.inner_faces() {
        let f = face.fix().index();
        let vs = face.vertices().map(|v| v.fix().index());
        let edges = face.adjacent_edges();
        corners[f] = vs.map(|v| v as u32);
        // adjacent_edges()[k] runs from corner k to corner k + 1: the edge
        // opposite corner k is number k + 1.
        across[f] = [1, 2, 0].map(|e| edges[e].rev().face().fix().index() as u32);
        let parents = vs.map(|v| {
            let p = tri.vertex(FixedVertexHandle::from_index(v)).data().parent as usize;
            [snap.x[p], snap.y[p]]
        });
        fluid[f] = is_fluid_triangle(vs.map(|v| positions[v]), parents, radius);
    }
    let bbox = positions.iter().fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].max(p[0]),
                b[2].min(p[1]),
                b[3].max(p[1]),
            ]
        },
    );
    Ok(FluidMesh {
        tri,
        fluid,
        radius,
        corners,
        across,
        positions,
        bbox,
    })
}

impl FluidMesh {
    /// True when inner face `face` is a fluid triangle.
    pub fn is_fluid(&self, face: FixedFaceHandle<spade::handles::InnerTag>) -> bool {
        self.fluid[face.index()]
    }

    /// Total area of the fluid triangles, m^2.
    pub fn fluid_area(&self) -> f64 {
        self.tri
            .inner_faces()
            .filter(|f| self.fluid[f.fix().index()])
            .map(|f| f.area())
            .sum()
    }

    /// Number of connected fluid regions (fluid triangles joined across
    /// shared edges): two separate blobs give 2.
    pub fn region_count(&self) -> usize {
        let mut parent: Vec<usize> = (0..self.fluid.len()).collect();
        fn root(parent: &mut [usize], mut k: usize) -> usize {
            while parent[k] != k {
                parent[k] = parent[parent[k]];
                k = parent[k];
            }
            k
        }
        for face in self
            .tri
            .inner_faces()
            .filter(|f| self.fluid[f.fix().index()])
        {
            for edge in face.adjacent_edges() {
                if let Some(other) = edge.rev().face().as_inner()
                    && self.fluid[other.fix().index()]
                {
                    let (a, b) = (
                        root(&mut parent, face.fix().index()),
                        root(&mut parent, other.fix().index()),
                    );
                    parent[a] = b;
                }
            }
        }
        let fluid_faces: Vec<usize> = (0..self.fluid.len()).filter(|&k| self.fluid[k]).collect();
        let mut roots: Vec<usize> = fluid_faces.iter().map(|&k| root(&mut parent, k)).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Centroid of (0,0), (3,0), (0,3) is (1,1): at distance sqrt(2) =
    /// 1.414 from (0,0), so it is fluid for 1.15 r = 1.438 (r = 1.25) and
    /// not for 1.15 r = 1.380 (r = 1.2).
    #[test]
    fn the_rule_compares_the_centroid_with_the_radius() {
        let corners = [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]];
        let parents = [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0]];
        assert!(is_fluid_triangle(corners, parents, 1.25));
        assert!(!is_fluid_triangle(corners, parents, 1.2));
    }
}
