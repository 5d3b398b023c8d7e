//! Delaunay triangulation of particles and dummies (spade) and the rule
//! that drops the triangles spanning air (docs/metric.md §5.3).
//!
//! The rule: **a triangle is fluid when its centroid lies within 1.15
//! reaches of the parent of one of its corners**, the reach being the
//! particle spacing d0 for a particle or wall-node corner (whatever the
//! ARC radius r, so that a smaller r opens no holes) and the surface radius s
//! (about d0/2, see [`crate::lattice_surface_radius`]) for a dummy corner.
//! Inside the liquid every triangle has particle corners close to its
//! centroid, and a disordered interior with gaps up to 2 d0 stays whole. The
//! dummies sit at s beyond the surface particles, so the triangles outside
//! the surface particles have dummy corners only (or particles across a
//! gap, hidden behind their own dummies): they are judged by s, and the
//! region ends at the dummy chain, where the particles' water ends. No
//! side may be longer than 2.3 d0 (two particle reaches, with the slack):
//! the flat slivers along the convex hull are air. A triangle whose
//! corners' particles are pairwise closer than 2 d0 lies between
//! neighbours whose water joins and is water (a small r opens notches
//! between surface particles a little more than 2 r apart). A
//! triangle bridging air (across a gap between blobs, over a cavity, along
//! the convex hull) has its centroid farther than 1.15 s from every
//! dummy's parent. Enclosed pockets of air narrower than 0.75 d0 on average
//! are filled: gaps of a disordered particle set, not cavities. The 15 % slack ([`FLUID_RULE_SLACK`]) keeps the thin
//! triangles that bridge the shallow notch between two surface particles'
//! dummies. See `docs/fluid-triangle-rule.svg` and the tests in
//! `tests/fluid_region.rs`.

use crate::{Dummies, PostError, Snapshot, SurfaceParams};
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
    /// A dummy node on an uncovered ARC arc: the free surface (docs/metric.md §5.2).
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
    /// The free-surface parameters the rule used.
    pub params: SurfaceParams,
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

/// How far beyond its reach a fluid triangle's centroid may lie from a
/// corner's parent, as a factor (see the module doc).
pub const FLUID_RULE_SLACK: f64 = 1.15;

/// The fluid-triangle rule (docs/metric.md §5.3), all lengths in m: a triangle
/// `corners` is fluid when no side is longer than `limits.longest_side`
/// and either its centroid lies within [`FLUID_RULE_SLACK`] x `reaches[k]`
/// of `parents[k]` (the particle behind corner k) for some k, or the three
/// parents are pairwise closer than `limits.neighbours` (the triangle then
/// lies between particles whose water joins: a notch between two surface
/// particles a little more than 2 r apart, which a small ARC radius r
/// leaves open, is water). The side bound drops the flat slivers along the
/// convex hull, whose centroids lie on the surface they span.
pub fn is_fluid_triangle(
    corners: [[f64; 2]; 3],
    parents: [[f64; 2]; 3],
    reaches: [f64; 3],
    limits: RuleLimits,
) -> bool {
    let dist2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    let sides_below = |p: [[f64; 2]; 3], bound: f64| {
        let b2 = bound * bound;
        dist2(p[0], p[1]) < b2 && dist2(p[1], p[2]) < b2 && dist2(p[2], p[0]) < b2
    };
    if !sides_below(corners, limits.longest_side) {
        return false;
    }
    if sides_below(parents, limits.neighbours) {
        return true;
    }
    let [a, b, c] = corners;
    let centroid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
    parents
        .iter()
        .zip(reaches)
        .any(|(&p, reach)| dist2(p, centroid) <= (FLUID_RULE_SLACK * reach).powi(2))
}

/// The two lengths of the fluid-triangle rule, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RuleLimits {
    /// Every side of a fluid triangle is shorter than this.
    pub longest_side: f64,
    /// Parents pairwise closer than this are neighbours whose water joins.
    pub neighbours: f64,
}

impl RuleLimits {
    /// The limits for `params`: sides under two particle reaches with the
    /// rule's slack (2.3 d0), neighbours closer than two reaches (2 d0, the
    /// particles whose ARC circles overlap at the default r = d0).
    pub fn of(params: &SurfaceParams) -> Self {
        RuleLimits {
            longest_side: 2.0 * FLUID_RULE_SLACK * params.particle_reach,
            neighbours: 2.0 * params.particle_reach,
        }
    }
}

/// The reach of a corner in the fluid-triangle rule: the surface radius
/// for a dummy, the particle reach (d0) for a particle or a wall node.
fn reach(kind: NodeKind, params: &SurfaceParams) -> f64 {
    match kind {
        NodeKind::Dummy => params.surface_radius,
        NodeKind::Particle | NodeKind::Wall => params.particle_reach,
    }
}

/// Triangulates the fluid particles of `snap`, the surface `dummies` and
/// the `wall_nodes` (see [`crate::seed_wall_nodes`]) with spade's bulk
/// loader and marks the fluid triangles by [`is_fluid_triangle`], each
/// corner with its reach from `params`.
pub fn triangulate(
    snap: &Snapshot,
    dummies: &Dummies,
    wall_nodes: &Dummies,
    params: &SurfaceParams,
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
    let limits = RuleLimits::of(params);
    for face in tri.inner_faces() {
        let f = face.fix().index();
        let vs = face.vertices().map(|v| v.fix().index());
        let edges = face.adjacent_edges();
        corners[f] = vs.map(|v| v as u32);
        // adjacent_edges()[k] runs from corner k to corner k + 1: the edge
        // opposite corner k is number k + 1.
        across[f] = [1, 2, 0].map(|e| edges[e].rev().face().fix().index() as u32);
        let nodes = vs.map(|v| *tri.vertex(FixedVertexHandle::from_index(v)).data());
        let parents = nodes.map(|n| [snap.x[n.parent as usize], snap.y[n.parent as usize]]);
        let reaches = nodes.map(|n| reach(n.kind, params));
        fluid[f] = is_fluid_triangle(vs.map(|v| positions[v]), parents, reaches, limits);
    }
    fill_narrow_pockets(
        &mut fluid,
        &across,
        &positions,
        &corners,
        narrowest_cavity(params),
    );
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
        params: *params,
        corners,
        across,
        positions,
        bbox,
    })
}

/// Marks as fluid every pocket of air triangles (joined across shared
/// sides) that the outside cannot reach and whose mean width, twice its
/// area over its perimeter, is below `narrowest_cavity` (m). Such a pocket
/// is the rule's noise, not air: a gap in a disordered particle set where
/// ARC found free arcs (more so at a small r: two particle layers 1.7 d0
/// apart leave a sliver 0.6 d0 wide between their dummies), or a flat
/// sliver among the surface dummies. A cavity that particles at spacing
/// d0 resolve is at least one missing particle wide.
fn fill_narrow_pockets(
    fluid: &mut [bool],
    across: &[[u32; 3]],
    positions: &[[f64; 2]],
    corners: &[[u32; 3]],
    narrowest_cavity: f64,
) {
    let point = |f: usize, k: usize| positions[corners[f][k % 3] as usize];
    let area = |f: usize| {
        let [a, b, c] = [0, 1, 2].map(|k| point(f, k));
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
    };
    // The side opposite corner k runs from corner k + 1 to corner k + 2.
    let side = |f: usize, k: usize| {
        let (a, b) = (point(f, k + 1), point(f, k + 2));
        (a[0] - b[0]).hypot(a[1] - b[1])
    };
    let mut seen = vec![false; fluid.len()];
    let mut pocket = Vec::new();
    for start in 1..fluid.len() {
        if fluid[start] || seen[start] {
            continue;
        }
        pocket.clear();
        pocket.push(start);
        seen[start] = true;
        let (mut open, mut total_area, mut perimeter, mut next) = (false, 0.0, 0.0, 0);
        while next < pocket.len() {
            let f = pocket[next];
            next += 1;
            total_area += area(f);
            for (k, &g) in across[f].iter().enumerate() {
                let g = g as usize;
                if g == OUTER_FACE as usize {
                    open = true;
                } else if fluid[g] {
                    perimeter += side(f, k);
                } else if !seen[g] {
                    seen[g] = true;
                    pocket.push(g);
                }
            }
        }
        if !open && 2.0 * total_area < narrowest_cavity * perimeter {
            pocket.iter().for_each(|&f| fluid[f] = true);
        }
    }
}

/// The mean width below which an enclosed air pocket is noise, m: 0.75 d0
/// (a 2 d0 x 2 d0 cavity comes out about 0.95 d0 wide and stays air).
fn narrowest_cavity(params: &SurfaceParams) -> f64 {
    0.75 * params.particle_reach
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

    fn limits(longest_side: f64, neighbours: f64) -> RuleLimits {
        RuleLimits {
            longest_side,
            neighbours,
        }
    }

    /// Centroid of (0,0), (3,0), (0,3) is (1,1): at distance sqrt(2) =
    /// 1.414 from (0,0), so it is fluid for a reach of 1.25 (1.15 x 1.25 =
    /// 1.438) at that corner and not for 1.2 (1.380); the far parents'
    /// reaches do not help.
    #[test]
    fn the_rule_compares_the_centroid_with_each_corners_reach() {
        let corners = [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]];
        let parents = [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0]];
        let wide = limits(5.0, 1.0);
        assert!(is_fluid_triangle(corners, parents, [1.25, 1.0, 1.0], wide));
        assert!(!is_fluid_triangle(corners, parents, [1.2, 5.0, 5.0], wide));
        assert!(is_fluid_triangle(corners, parents, [1.2, 12.0, 1.0], wide));
    }

    /// The same triangle has a side of 3 sqrt(2) = 4.243: refused when the
    /// longest side allowed is 4.2, kept at 4.25.
    #[test]
    fn a_triangle_with_a_long_side_is_air() {
        let corners = [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]];
        let parents = [[0.0, 0.0]; 3];
        assert!(!is_fluid_triangle(
            corners,
            parents,
            [2.0; 3],
            limits(4.2, 1.0)
        ));
        assert!(is_fluid_triangle(
            corners,
            parents,
            [2.0; 3],
            limits(4.25, 1.0)
        ));
    }

    /// Parents at (0,0), (1.8,0), (0.9,1): pairwise 1.8, 1.345 and 1.345
    /// apart. With neighbours under 2 the triangle is water although its
    /// centroid (at y = 5.1) is out of every reach; under 1.5 it is not.
    #[test]
    fn a_triangle_between_neighbours_is_water() {
        let corners = [[0.0, 5.0], [1.8, 5.0], [0.9, 5.3]];
        let parents = [[0.0, 0.0], [1.8, 0.0], [0.9, 1.0]];
        assert!(is_fluid_triangle(
            corners,
            parents,
            [0.5; 3],
            limits(5.0, 2.0)
        ));
        assert!(!is_fluid_triangle(
            corners,
            parents,
            [0.5; 3],
            limits(5.0, 1.5)
        ));
    }
}
