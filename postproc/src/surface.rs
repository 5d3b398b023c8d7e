//! The free-surface profile: the dummy polyline along the surface and eta(x).

use crate::{FluidMesh, GridFields};
use spade::Triangulation;
use std::collections::HashMap;

/// The free surface as polylines of dummy nodes (m), each ordered along the
/// surface, longest first: the dummies on the outline of the fluid region.
/// (Where kept triangles bridge the shallow scallop between two surface
/// particles' arcs, the dummies inside that sliver are not on the outline
/// and are left out.)
///
/// The boundary of the fluid triangles is walked edge by edge (fluid on the
/// left, so every loop runs counter-clockwise round the liquid); each loop
/// is cut where it runs along particles (at walls) and the runs of dummy
/// nodes are the polylines. No sorting by x, so an overturning jet stays
/// one line.
pub fn free_surface_profile(mesh: &FluidMesh) -> Vec<Vec<[f64; 2]>> {
    let tri = &mesh.tri;
    // Boundary edges: fluid face on the left, air (or the outside) on the right.
    let mut next: HashMap<usize, Vec<usize>> = HashMap::new();
    for face in tri.inner_faces().filter(|f| mesh.is_fluid(f.fix())) {
        for edge in face.adjacent_edges() {
            let across = edge
                .rev()
                .face()
                .as_inner()
                .is_some_and(|f| mesh.is_fluid(f.fix()));
            if !across {
                next.entry(edge.from().fix().index())
                    .or_default()
                    .push(edge.to().fix().index());
            }
        }
    }
    let position = |v: usize| {
        let p = tri
            .vertex(spade::handles::FixedVertexHandle::from_index(v))
            .position();
        [p.x, p.y]
    };
    let is_dummy = |v: usize| {
        tri.vertex(spade::handles::FixedVertexHandle::from_index(v))
            .data()
            .kind
            == crate::NodeKind::Dummy
    };
    let mut lines = Vec::new();
    let mut starts: Vec<usize> = next.keys().copied().collect();
    starts.sort_unstable();
    for start in starts {
        while let Some(cycle) = take_cycle(&mut next, start) {
            lines.extend(
                dummy_runs(&cycle, &is_dummy)
                    .into_iter()
                    .map(|run| run.into_iter().map(position).collect::<Vec<_>>()),
            );
        }
    }
    lines.sort_by_key(|l: &Vec<[f64; 2]>| std::cmp::Reverse(l.len()));
    lines
}

/// Follows boundary edges from `start` until it returns, consuming them.
fn take_cycle(next: &mut HashMap<usize, Vec<usize>>, start: usize) -> Option<Vec<usize>> {
    let mut cycle = vec![start];
    let mut at = start;
    loop {
        let to = next.get_mut(&at).and_then(|v| v.pop())?;
        if to == start {
            return Some(cycle);
        }
        cycle.push(to);
        at = to;
        if cycle.len() > 10_000_000 {
            return Some(cycle);
        }
    }
}

/// The maximal runs of dummy vertices of a closed cycle, in walking order;
/// a cycle of only dummies (a drop, a loop round a free blob) is one run.
fn dummy_runs(cycle: &[usize], is_dummy: &impl Fn(usize) -> bool) -> Vec<Vec<usize>> {
    let n = cycle.len();
    let Some(first_solid) = (0..n).find(|&k| !is_dummy(cycle[k])) else {
        return vec![cycle.to_vec()];
    };
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for k in 1..=n {
        let v = cycle[(first_solid + k) % n];
        if is_dummy(v) {
            run.push(v);
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    runs
}

/// eta(x): per grid column, the y of the highest fluid node (m), `None`
/// for a column without fluid. The x of column i is `grid.spec.x(i)`.
pub fn eta(grid: &GridFields) -> Vec<Option<f64>> {
    let spec = &grid.spec;
    (0..spec.nx)
        .map(|i| {
            (0..spec.ny)
                .rev()
                .find(|&j| grid.fluid[j * spec.nx + i])
                .map(|j| spec.y(j))
        })
        .collect()
}
