//! Barycentric interpolation, Eq. (18), from the fluid triangles onto a
//! structured grid (docs/metric.md §5.4).
//!
//! Grid nodes are located by walking: every node starts spade's walk from a
//! corner of the triangle that held the previous node of its row, so a row
//! costs a few steps per node instead of a search from scratch.

use crate::triangulate::{FluidMesh, Node};
use crate::{PostError, Snapshot};
use rayon::prelude::*;
use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{Point2, PositionInTriangulation, Triangulation};

/// A structured grid: nodes at (x0 + i dx, y0 + j dy), i < nx, j < ny;
/// node (i, j) has index j nx + i (x fastest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// x of the first column, m.
    pub x0: f64,
    /// y of the first row, m.
    pub y0: f64,
    /// Column spacing, m.
    pub dx: f64,
    /// Row spacing, m.
    pub dy: f64,
    /// Number of columns.
    pub nx: usize,
    /// Number of rows.
    pub ny: usize,
}

impl GridSpec {
    /// Square cells of `spacing` (m) from (x0, y0) covering the window
    /// `[x0, x1, y0, y1]` (m): the last column and row are the first ones
    /// at or beyond x1 and y1, so the window is always covered.
    pub fn from_window(window: [f64; 4], spacing: f64) -> Result<Self, PostError> {
        let [x0, x1, y0, y1] = window;
        let ok = spacing > 0.0 && x1 > x0 && y1 > y0 && window.iter().all(|v| v.is_finite());
        if !ok {
            return Err(PostError::Invalid(format!(
                "grid: need a positive spacing and a window x0 < x1, y0 < y1, got spacing {spacing} m and window {window:?}"
            )));
        }
        let count = |len: f64| (len / spacing - 1e-9).ceil() as usize + 1;
        Self::checked(GridSpec {
            x0,
            y0,
            dx: spacing,
            dy: spacing,
            nx: count(x1 - x0),
            ny: count(y1 - y0),
        })
    }

    /// `nx` x `ny` nodes spread evenly over the window `[x0, x1, y0, y1]`
    /// (m), the first and last nodes on its edges.
    pub fn with_counts(window: [f64; 4], nx: usize, ny: usize) -> Result<Self, PostError> {
        let [x0, x1, y0, y1] = window;
        let ok = nx >= 2 && ny >= 2 && x1 > x0 && y1 > y0;
        if !ok {
            return Err(PostError::Invalid(format!(
                "grid: need at least 2 x 2 nodes over a window x0 < x1, y0 < y1, got {nx} x {ny} over {window:?}"
            )));
        }
        let (dx, dy) = ((x1 - x0) / (nx - 1) as f64, (y1 - y0) / (ny - 1) as f64);
        Self::checked(GridSpec {
            x0,
            y0,
            dx,
            dy,
            nx,
            ny,
        })
    }

    fn checked(spec: GridSpec) -> Result<Self, PostError> {
        const MAX_NODES: usize = 200_000_000;
        if spec.nx.saturating_mul(spec.ny) > MAX_NODES {
            return Err(PostError::Invalid(format!(
                "grid: {} x {} nodes is more than {MAX_NODES}; use a coarser --grid",
                spec.nx, spec.ny
            )));
        }
        Ok(spec)
    }

    /// x of column i, m.
    pub fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }

    /// y of row j, m.
    pub fn y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// True for a grid without nodes (never built by the constructors).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The window `[x0, x1, y0, y1]` spanned by the nodes, m.
    pub fn window(&self) -> [f64; 4] {
        [self.x0, self.x(self.nx - 1), self.y0, self.y(self.ny - 1)]
    }
}

/// Field values at the triangulation's vertices: `names.len()` values per
/// vertex, stored by spade's vertex index.
#[derive(Debug, Clone, Default)]
pub struct NodeValues {
    /// Field names, in storage order.
    pub names: Vec<String>,
    data: Vec<f64>,
}

/// The five flow fields put on grids, in this order.
pub const FLOW_FIELDS: [&str; 5] = ["vmag", "vx", "vy", "p", "rho"];

impl NodeValues {
    /// Fields given by `fill(node, values)` for every vertex; `values` has
    /// one slot per name.
    pub fn from_nodes(mesh: &FluidMesh, names: &[&str], fill: impl Fn(&Node, &mut [f64])) -> Self {
        let k = names.len();
        let mut data = vec![0.0; mesh.tri.num_vertices() * k];
        if k > 0 {
            for (v, slot) in mesh.tri.vertices().zip(data.chunks_mut(k)) {
                fill(v.data(), slot);
            }
        }
        NodeValues {
            names: names.iter().map(|s| s.to_string()).collect(),
            data,
        }
    }

    /// The [`FLOW_FIELDS`] of `snap`: a particle carries its own values, a
    /// dummy its parent's (docs/metric.md §5.2).
    pub fn flow(mesh: &FluidMesh, snap: &Snapshot) -> Self {
        Self::from_nodes(mesh, &FLOW_FIELDS, |node, out| {
            let p = node.parent as usize;
            out.copy_from_slice(&[
                snap.vx[p].hypot(snap.vy[p]),
                snap.vx[p],
                snap.vy[p],
                snap.p[p],
                snap.rho[p],
            ]);
        })
    }

    /// No fields: only the fluid mask is wanted (the overlap error).
    pub fn none() -> Self {
        NodeValues::default()
    }

    fn at(&self, vertex: usize) -> &[f64] {
        let k = self.names.len();
        &self.data[vertex * k..(vertex + 1) * k]
    }
}

/// The gridded result: the fluid mask and the fields (NaN where no fluid).
#[derive(Debug, Clone)]
pub struct GridFields {
    /// The grid.
    pub spec: GridSpec,
    /// Per node: inside a fluid triangle.
    pub fluid: Vec<bool>,
    /// Field names, as in the [`NodeValues`] interpolated.
    pub names: Vec<String>,
    /// Node-major values: node n, field f at `n * names.len() + f`.
    values: Vec<f64>,
}

impl GridFields {
    /// Value of field `f` at node `n` (NaN where no fluid).
    pub fn value(&self, n: usize, f: usize) -> f64 {
        self.values[n * self.names.len() + f]
    }

    /// One field over all nodes (x fastest), or `None` for an unknown name.
    pub fn field(&self, name: &str) -> Option<Vec<f64>> {
        let f = self.names.iter().position(|n| n == name)?;
        Some((0..self.spec.len()).map(|n| self.value(n, f)).collect())
    }

    /// Number of fluid nodes.
    pub fn fluid_nodes(&self) -> usize {
        self.fluid.iter().filter(|&&f| f).count()
    }
}

/// Barycentric interpolation, Eq. (18): f = b1 f1 + b2 f2 + b3 f3, with the
/// barycentric coordinates `b` (dimensionless, summing to 1) and the
/// corner values `f` (any unit; the result has the same unit).
pub fn barycentric_value(b: [f64; 3], f: [f64; 3]) -> f64 {
    b[0] * f[0] + b[1] * f[1] + b[2] * f[2]
}

/// Interpolates `values` from the fluid triangles of `mesh` onto every
/// node of `spec` by Eq. (18); nodes in no fluid triangle are "no fluid"
/// (mask false, values NaN). Rows run in parallel.
pub fn interpolate_to_grid(mesh: &FluidMesh, spec: &GridSpec, values: &NodeValues) -> GridFields {
    let k = values.names.len();
    let mut fluid = vec![false; spec.len()];
    let mut out = vec![f64::NAN; spec.len() * k];
    if mesh.tri.num_inner_faces() > 0 {
        let rows = fluid.par_chunks_mut(spec.nx).enumerate();
        if k == 0 {
            rows.for_each(|(j, mask)| interpolate_row(mesh, spec, values, j, mask, &mut []));
        } else {
            rows.zip(out.par_chunks_mut(spec.nx * k))
                .for_each(|((j, mask), row)| interpolate_row(mesh, spec, values, j, mask, row));
        }
    }
    GridFields {
        spec: *spec,
        fluid,
        names: values.names.clone(),
        values: out,
    }
}

/// Barycentric coordinates may be this much below 0 and still count as
/// inside: nodes on an edge then belong to a face on either side.
const INSIDE_TOLERANCE: f64 = 1e-12;

/// Steps of the short walk tried before asking spade.
const SHORT_WALK_STEPS: usize = 6;

/// Where the short walk ended.
enum Walk {
    /// Inside this face (index), with its barycentric coordinates.
    Face(usize, [f64; 3]),
    /// Beyond a convex-hull edge: outside the triangulation.
    Outside,
    /// Not found within [`SHORT_WALK_STEPS`] (or a degenerate face): ask spade.
    Unknown,
}

/// Barycentric coordinates of `p` in the triangle `abc` (dimensionless,
/// summing to 1): the weights b of Eq. (18).
pub fn barycentric_coordinates(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 3] {
    let det = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    let l1 = ((b[1] - c[1]) * (p[0] - c[0]) + (c[0] - b[0]) * (p[1] - c[1])) / det;
    let l2 = ((c[1] - a[1]) * (p[0] - c[0]) + (a[0] - c[0]) * (p[1] - c[1])) / det;
    [l1, l2, 1.0 - l1 - l2]
}

/// The short walk: from the previous node's face, step across the edge
/// opposite the most negative barycentric coordinate until the node is
/// inside. Grid nodes are a spacing apart, so this mostly ends in the
/// same face or a neighbour; a node beyond a hull edge is outside
/// (the hull is convex).
fn short_walk(mesh: &FluidMesh, start: usize, p: [f64; 2]) -> Walk {
    let mut face = start;
    for _ in 0..SHORT_WALK_STEPS {
        let [a, b, c] = mesh.corners[face].map(|v| mesh.positions[v as usize]);
        let w = barycentric_coordinates(p, a, b, c);
        if !w.iter().all(|v| v.is_finite()) {
            return Walk::Unknown;
        }
        let (worst, &lowest) = w
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))
            .expect("three weights");
        if lowest >= -INSIDE_TOLERANCE {
            return Walk::Face(face, w);
        }
        match mesh.across[face][worst] {
            crate::triangulate::OUTER_FACE => return Walk::Outside,
            next => face = next as usize,
        }
    }
    Walk::Unknown
}

/// One grid row, walking from node to node: first the short walk from the
/// previous node's face, and where that does not settle it, spade's
/// `locate_with_hint` from a corner of that face.
fn interpolate_row(
    mesh: &FluidMesh,
    spec: &GridSpec,
    values: &NodeValues,
    j: usize,
    mask: &mut [bool],
    row: &mut [f64],
) {
    let k = values.names.len();
    let y = spec.y(j);
    let [bx0, bx1, by0, by1] = mesh.bbox;
    if y < by0 || y > by1 {
        return; // the whole row is outside the triangulation
    }
    let mut last_face: Option<usize> = None;
    for i in 0..spec.nx {
        let point = Point2::new(spec.x(i), y);
        if point.x < bx0 || point.x > bx1 {
            continue;
        }
        let slot = &mut row[i * k..(i + 1) * k];
        let walk = last_face.map_or(Walk::Unknown, |f| short_walk(mesh, f, [point.x, point.y]));
        let inside = match walk {
            Walk::Face(face, b) => {
                last_face = Some(face);
                let inside = mesh.fluid[face];
                if inside {
                    fill_from_face(values, mesh.corners[face].map(|v| v as usize), b, slot);
                }
                inside
            }
            Walk::Outside => false,
            Walk::Unknown => {
                let hint = last_face.map_or(FixedVertexHandle::from_index(0), |f| {
                    FixedVertexHandle::from_index(mesh.corners[f][0] as usize)
                });
                let (face, inside) = locate_with_spade(mesh, values, point, hint, slot);
                if let Some(f) = face {
                    last_face = Some(f.index());
                }
                inside
            }
        };
        mask[i] = inside;
    }
}

/// spade's exact point location from `hint`; returns a face to continue
/// the walk from and whether the node is fluid (filling `slot` if so).
fn locate_with_spade(
    mesh: &FluidMesh,
    values: &NodeValues,
    point: Point2<f64>,
    hint: FixedVertexHandle,
    slot: &mut [f64],
) -> (Option<FixedFaceHandle<InnerTag>>, bool) {
    let tri = &mesh.tri;
    match tri.locate_with_hint(point, hint) {
        PositionInTriangulation::OnFace(face) => {
            let f = tri.face(face);
            let inside = mesh.is_fluid(face);
            if inside {
                fill_from_face(
                    values,
                    f.vertices().map(|v| v.fix().index()),
                    f.barycentric_interpolation(point),
                    slot,
                );
            }
            (Some(face), inside)
        }
        PositionInTriangulation::OnEdge(edge) => {
            let e = tri.directed_edge(edge);
            let faces: Vec<_> = [e.face(), e.rev().face()]
                .into_iter()
                .filter_map(|f| f.as_inner())
                .collect();
            let kept = faces.iter().find(|f| mesh.is_fluid(f.fix()));
            if let Some(f) = kept {
                fill_from_face(
                    values,
                    f.vertices().map(|v| v.fix().index()),
                    f.barycentric_interpolation(point),
                    slot,
                );
            }
            (faces.first().map(|f| f.fix()), kept.is_some())
        }
        PositionInTriangulation::OnVertex(v) => {
            let vertex = tri.vertex(v);
            let faces: Vec<_> = vertex
                .out_edges()
                .filter_map(|e| e.face().as_inner())
                .collect();
            let inside = faces.iter().any(|f| mesh.is_fluid(f.fix()));
            if inside {
                slot.copy_from_slice(values.at(v.index()));
            }
            (faces.first().map(|f| f.fix()), inside)
        }
        PositionInTriangulation::OutsideOfConvexHull(edge) => (
            tri.directed_edge(edge)
                .rev()
                .face()
                .as_inner()
                .map(|f| f.fix()),
            false,
        ),
        PositionInTriangulation::NoTriangulation => (None, false),
    }
}

/// Eq. (18) for every field at one node inside face `corners`.
fn fill_from_face(values: &NodeValues, corners: [usize; 3], b: [f64; 3], slot: &mut [f64]) {
    let [a, bb, c] = corners.map(|v| values.at(v));
    for (f, s) in slot.iter_mut().enumerate() {
        *s = barycentric_value(b, [a[f], bb[f], c[f]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With b = (0.2, 0.3, 0.5) and f = (10, 20, 40): 2 + 6 + 20 = 28.
    #[test]
    fn eq18_weights_the_corner_values() {
        assert!((barycentric_value([0.2, 0.3, 0.5], [10.0, 20.0, 40.0]) - 28.0).abs() < 1e-12);
    }

    /// A window 0..0.01 by 0..0.005 at 1 mm has 11 x 6 nodes; the last
    /// node lies on the far corner.
    #[test]
    fn a_window_at_one_millimetre() {
        let g = GridSpec::from_window([0.0, 0.01, 0.0, 0.005], 0.001).unwrap();
        assert_eq!((g.nx, g.ny), (11, 6));
        assert!((g.x(10) - 0.01).abs() < 1e-15);
        let h = GridSpec::with_counts([0.0, 2.0, 0.0, 0.2], 1000, 100).unwrap();
        assert!((h.x(999) - 2.0).abs() < 1e-12 && (h.y(99) - 0.2).abs() < 1e-12);
        assert!(GridSpec::from_window([0.0, -1.0, 0.0, 1.0], 0.001).is_err());
    }
}
