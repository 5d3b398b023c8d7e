//! The per-snapshot pipeline: ARC, dummies, triangulation, grid, timed.

use crate::{
    Boundary, Dummies, FluidMesh, GridFields, GridSpec, NodeValues, PostError, Snapshot, Walls,
    detect_boundary, dummies_on_arc, interpolate_to_grid, seed_dummies, seed_wall_nodes,
    triangulate,
};
use std::time::Instant;

/// Default ARC radius in units of d0: 1.0. It must exceed 1/sqrt(2) = 0.707
/// (docs/metric.md §5.1); at 1.0 a neighbour at d0 covers +-60 degrees, so a lattice
/// jittered by 0.1 d0 per axis (neighbours up to 1.2 d0 away, still +-53
/// degrees) keeps its interior covered. The radius decides which particles
/// are on the surface and which directions face air; it does not decide
/// where the surface stands (that is [`SurfaceParams::surface_radius`]).
pub const ARC_RADIUS_D0: f64 = 1.0;

/// Default dummy spacing along the arcs in units of d0: 0.5 (docs/metric.md §5.2 asks
/// for <= d0/2).
pub const DUMMY_SPACING_D0: f64 = 0.5;

/// The free-surface parameters, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParams {
    /// ARC radius r: who is on the surface, and which arcs face air.
    pub radius: f64,
    /// Dummy spacing along the arcs.
    pub dummy_spacing: f64,
    /// Distance s from a surface particle to its dummies: where the
    /// surface stands. The water a particle stands for ends d0/2 beyond its
    /// centre on a lattice, so s is about d0/2 whatever r is; see
    /// [`lattice_surface_radius`].
    pub surface_radius: f64,
    /// How far inside the liquid the fluid-triangle rule lets a triangle's
    /// centroid lie from a corner particle: the particle spacing d0,
    /// whatever r (a smaller r must not open holes between particles that
    /// stand a little more than 2 r apart).
    pub particle_reach: f64,
}

impl SurfaceParams {
    /// The defaults for particle spacing `d0` (m), each overridable (m);
    /// the surface radius follows from them ([`lattice_surface_radius`]).
    pub fn for_spacing(
        d0: f64,
        radius: Option<f64>,
        dummy_spacing: Option<f64>,
    ) -> Result<Self, PostError> {
        let radius = radius.unwrap_or(ARC_RADIUS_D0 * d0);
        let dummy_spacing = dummy_spacing.unwrap_or(DUMMY_SPACING_D0 * d0);
        if !(radius > 0.0 && dummy_spacing > 0.0 && d0 > 0.0) {
            return Err(PostError::Invalid(format!(
                "ARC radius {radius} m, dummy spacing {dummy_spacing} m and particle spacing {d0} m must be positive"
            )));
        }
        Ok(SurfaceParams {
            radius,
            dummy_spacing,
            surface_radius: d0 * lattice_surface_radius(radius / d0, dummy_spacing / d0),
            particle_reach: d0,
        })
    }
}

/// The dummy distance s (in units of d0) that puts the free surface of a
/// square lattice where its water ends, d0/2 above the top row's centres,
/// for ARC radius `radius_d0` and dummy spacing `spacing_d0` (both in d0).
///
/// A top-row particle's free arc spans the directions its neighbours'
/// circles leave open (found by [`detect_boundary`] itself on a small
/// lattice block); its dummies sit on that arc at distance s, and the
/// surface between two particles is the straight chord from one's last
/// dummy to the next one's first, a little lower. s is chosen by bisection
/// so that the mean height of that chain over one spacing is exactly 1/2:
/// about 0.53 at r = 0.8 d0, 0.52 at 1.0 and 0.50 at 1.2 (one dummy per
/// particle, a flat chain). Falls back to 1/2 when the lattice leaves the
/// top particle no free arc (never for r < 2 d0).
pub fn lattice_surface_radius(radius_d0: f64, spacing_d0: f64) -> f64 {
    let Some((start, width)) = flat_top_free_arc(radius_d0) else {
        return 0.5;
    };
    let (mut lo, mut hi) = (0.25, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if flat_chain_mean_height(start, width, mid, spacing_d0) < 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The free arc `(start, width)` (radians) of the middle top particle of
/// a 7 x 3 unit lattice at ARC radius `radius` (d0 = 1).
fn flat_top_free_arc(radius: f64) -> Option<(f64, f64)> {
    let (x, y): (Vec<f64>, Vec<f64>) = (0..21).map(|k| ((k % 7) as f64, (k / 7) as f64)).unzip();
    let snap = Snapshot::at_rest(0.0, x, y);
    let top_middle = 2 * 7 + 3;
    let boundary = detect_boundary(&snap, &Walls::none(), radius);
    let arcs: Vec<_> = boundary
        .arcs
        .iter()
        .filter(|a| a.particle as usize == top_middle)
        .collect();
    (arcs.len() == 1).then(|| (arcs[0].start, arcs[0].width))
}

/// Mean height (d0 = 1) over one lattice spacing of the polyline through
/// the dummies that [`crate::seed_dummies`] puts on the free arc
/// `(start, width)` of every top particle, at distance `s`.
fn flat_chain_mean_height(start: f64, width: f64, s: f64, spacing: f64) -> f64 {
    let n = dummies_on_arc(width, s, spacing);
    let step = width / n as f64;
    let one_particle: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let angle = start + (k as f64 + 0.5) * step;
            [s * angle.cos(), s * angle.sin()]
        })
        .collect();
    // The chain over [0, 1): this particle's dummies right of its centre,
    // the next particle's left of it, joined by straight pieces.
    let mut chain: Vec<[f64; 2]> = [-1.0, 0.0, 1.0, 2.0]
        .iter()
        .flat_map(|&dx| one_particle.iter().map(move |p| [p[0] + dx, p[1]]))
        .collect();
    chain.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let area: f64 = chain
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (lo, hi) = (a[0].max(0.0), b[0].min(1.0));
            if hi <= lo {
                return 0.0;
            }
            let at = |x: f64| a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
            0.5 * (at(lo) + at(hi)) * (hi - lo)
        })
        .sum();
    area
}

/// Wall-clock time of each stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTimes {
    /// ARC boundary detection.
    pub arc: f64,
    /// Dummy and wall-node seeding.
    pub dummies: f64,
    /// Delaunay triangulation and the fluid-triangle rule.
    pub triangulation: f64,
    /// Barycentric interpolation onto the grid.
    pub interpolation: f64,
}

impl StageTimes {
    /// Sum of the stages, ms.
    pub fn total(&self) -> f64 {
        self.arc + self.dummies + self.triangulation + self.interpolation
    }
}

/// Everything one snapshot yields.
pub struct SnapshotPost {
    /// ARC result.
    pub boundary: Boundary,
    /// Surface dummies.
    pub dummies: Dummies,
    /// Wall nodes.
    pub wall_nodes: Dummies,
    /// Triangulation with its fluid triangles.
    pub mesh: FluidMesh,
    /// The grid: mask, and the flow fields when asked for.
    pub grid: GridFields,
    /// Time per stage.
    pub times: StageTimes,
}

/// Runs the stages on one snapshot: ARC (with `walls`), dummies, wall
/// nodes, triangulation, and interpolation onto `spec` of the five flow
/// fields (`with_fields`) or of the mask only.
pub fn process_snapshot(
    snap: &Snapshot,
    walls: &Walls,
    params: SurfaceParams,
    spec: &GridSpec,
    with_fields: bool,
) -> Result<SnapshotPost, PostError> {
    let mut times = StageTimes::default();
    let clock = Instant::now();
    let boundary = detect_boundary(snap, walls, params.radius);
    times.arc = ms_since(clock);
    let clock = Instant::now();
    let dummies = seed_dummies(snap, &boundary, &params);
    let wall_nodes = seed_wall_nodes(snap, walls, params.particle_reach);
    times.dummies = ms_since(clock);
    let clock = Instant::now();
    let mesh = triangulate(snap, &dummies, &wall_nodes, &params)?;
    times.triangulation = ms_since(clock);
    let clock = Instant::now();
    let values = if with_fields {
        NodeValues::flow(&mesh, snap)
    } else {
        NodeValues::none()
    };
    let grid = interpolate_to_grid(&mesh, spec, &values);
    times.interpolation = ms_since(clock);
    Ok(SnapshotPost {
        boundary,
        dummies,
        wall_nodes,
        mesh,
        grid,
        times,
    })
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At r = 1.2 d0 a neighbour at d0 covers +-acos(1 / 2.4) = +-65.4
    /// degrees, leaving the top particle a 49.2-degree arc; at s = 1/2 its
    /// length 0.43 needs one dummy, at the top (0, 1/2): the chain is flat
    /// at 1/2, so s = 1/2.
    #[test]
    fn one_dummy_per_particle_puts_s_at_half_a_spacing() {
        let (start, width) = flat_top_free_arc(1.2).unwrap();
        let half = (1.0f64 / 2.4).acos();
        assert!((start - half).abs() < 1e-9 && (width - (PI - 2.0 * half)).abs() < 1e-9);
        assert!((lattice_surface_radius(1.2, 0.5) - 0.5).abs() < 1e-9);
    }

    /// At r = d0 the arc is 60 to 120 degrees; at s near 1/2 its length
    /// 0.52 needs two dummies, at 75 and 105 degrees, both at height
    /// s sin 75: every particle's pair is at that height, so the chain is
    /// flat there and s = 0.5 / sin 75 = 0.5176.
    #[test]
    fn at_one_spacing_the_chain_is_flat_at_s_sin_75_degrees() {
        let s = lattice_surface_radius(1.0, 0.5);
        assert!((s - 0.5 / 75f64.to_radians().sin()).abs() < 1e-9, "{s}");
    }

    /// Whatever r in 0.75 .. 1.5 d0, the chain's mean height is 1/2 and s
    /// stays within a few per cent of 1/2.
    #[test]
    fn the_surface_radius_stays_near_half_a_spacing() {
        for r in [0.75, 0.8, 0.9, 1.0, 1.1, 1.2, 1.5] {
            let s = lattice_surface_radius(r, 0.5);
            let (start, width) = flat_top_free_arc(r).unwrap();
            assert!((flat_chain_mean_height(start, width, s, 0.5) - 0.5).abs() < 1e-6);
            assert!((0.49..0.56).contains(&s), "r = {r}: s = {s}");
        }
    }

    use std::f64::consts::PI;
}
