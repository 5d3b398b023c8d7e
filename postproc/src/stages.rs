//! The per-snapshot pipeline: ARC, dummies, triangulation, grid, timed.

use crate::{
    Boundary, Dummies, FluidMesh, GridFields, GridSpec, NodeValues, PostError, Snapshot, Walls,
    detect_boundary, interpolate_to_grid, seed_dummies, seed_wall_nodes, triangulate,
};
use std::time::Instant;

/// Default ARC radius in units of d0: 1.0. It must exceed 1/sqrt(2) = 0.707
/// (SPEC 5.1); at 1.0 a neighbour at d0 covers +-60 degrees, so a lattice
/// jittered by 0.1 d0 per axis (neighbours up to 1.2 d0 away, still +-53
/// degrees) keeps its interior covered, and the fluid region (the union of
/// the disks) is the particle lattice grown by r. A lattice's physical
/// surface lies d0/2 beyond its outer particle centres, so the region
/// stands r - d0/2 = d0/2 proud of it (4.75 mm at res 4 of d = 38 mm);
/// smaller radii shrink that but cover a disordered interior less surely
/// (the d38 res-4 run: mean error 0.121 at r = d0, 0.137 at 0.75 d0).
pub const ARC_RADIUS_D0: f64 = 1.0;

/// Default dummy spacing along the arcs in units of d0: 0.5 (SPEC 5.2 asks
/// for <= d0/2).
pub const DUMMY_SPACING_D0: f64 = 0.5;

/// The two free-surface parameters, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParams {
    /// ARC radius r, m.
    pub radius: f64,
    /// Dummy spacing along the arcs, m.
    pub dummy_spacing: f64,
}

impl SurfaceParams {
    /// The defaults for particle spacing `d0` (m), each overridable (m).
    pub fn for_spacing(
        d0: f64,
        radius: Option<f64>,
        dummy_spacing: Option<f64>,
    ) -> Result<Self, PostError> {
        let params = SurfaceParams {
            radius: radius.unwrap_or(ARC_RADIUS_D0 * d0),
            dummy_spacing: dummy_spacing.unwrap_or(DUMMY_SPACING_D0 * d0),
        };
        if !(params.radius > 0.0 && params.dummy_spacing > 0.0) {
            return Err(PostError::Invalid(format!(
                "ARC radius {} m and dummy spacing {} m must be positive (d0 = {d0} m)",
                params.radius, params.dummy_spacing
            )));
        }
        Ok(params)
    }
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
    let dummies = seed_dummies(snap, &boundary, params.dummy_spacing);
    let wall_nodes = seed_wall_nodes(snap, walls, params.radius);
    times.dummies = ms_since(clock);
    let clock = Instant::now();
    let mesh = triangulate(snap, &dummies, &wall_nodes, params.radius)?;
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
