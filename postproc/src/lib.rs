//! `wetbed-postproc`: from particle dumps to the free surface, grids and
//! the overlap error against the experiment (docs/metric.md §5, the paper's
//! section 2.4).
//!
//! It owns reading dumps (wetbed's own Parquet dumps with `run.json`, and
//! foreign CSV and VTK dumps), ARC free-surface detection ([`detect_boundary`]),
//! dummy seeding ([`seed_dummies`]), the spade Delaunay triangulation and the
//! rule that drops triangles spanning air ([`triangulate`], figure below),
//! barycentric interpolation, Eq. (18), onto structured grids
//! ([`interpolate_to_grid`]), the free-surface profile
//! ([`free_surface_profile`], [`eta`]), streamlines ([`streamlines`]), the
//! overlap error ([`overlap_error`]) and the `post/` directory of a run
//! ([`post_run`], contract 4 of ARCHITECTURE.md; [`post_surfaces`] for the
//! surfaces alone, without a reference), and the free-surface snapshots
//! other codes' CI checks against ([`surface_snapshot`], contract 6).
//!
//! It never touches the solver (`wetbed-solver` is not a dependency: the
//! dump file and `run.json` are the interface, read with this crate's own
//! tolerant structs), never draws figures (that is `wetbed-reports`), and
//! takes the experimental profiles from `wetbed-reference` without
//! knowing their files.
//!
//! The stages work on one [`Snapshot`] in memory, so the bench and the
//! reports can call them directly:
//!
//! ```text
//! Snapshot + Walls --detect_boundary--> Boundary --seed_dummies--> Dummies
//!        --triangulate--> FluidMesh --interpolate_to_grid--> GridFields
//!        --> eta / streamlines / overlap_error
//! ```
//!
//! The fluid-triangle rule (a triangle is fluid when its centroid lies
//! within 1.15 ARC radii of the particle behind one of its corners):
//!
#![doc = include_str!("../docs/fluid-triangle-rule.svg")]
//!
//! (`docs/fluid-triangle-rule.svg`, drawn from a real triangulation by
//! `cargo run --release -p wetbed-postproc --example triangle_rule_figure`.)

#![warn(missing_docs)]

mod arc;
pub mod bench;
mod dummies;
mod error;
mod floor;
mod grid;
mod metrics;
mod neighbours;
pub mod noise;
mod output;
mod overlap;
pub mod pressure;
pub mod read;
mod run_post;
mod snapshot;
mod stages;
mod streamlines;
mod surface;
mod surface_snapshot;
mod surfaces;
mod triangulate;
mod walls;

pub use arc::{Boundary, FreeArc, covered_half_angle, detect_boundary, uncovered_arcs};
pub use dummies::{Dummies, dummies_on_arc, seed_dummies, seed_wall_nodes};
pub use error::PostError;
pub use floor::{
    Floor, FloorSampling, Staircase, floor_walls, reference_floor, reference_particles,
    write_floor_dumps,
};
pub use grid::{
    FLOW_FIELDS, GridFields, GridSpec, NodeValues, barycentric_value, interpolate_to_grid,
};
pub use metrics::{METRIC_VERSION, Metrics, ShiftPoint, TimeMetrics};
pub use overlap::{DEFAULT_PROFILE_OFFSET, OverlapError, overlap_error, point_in_polygon};
pub use run_post::{
    DEFAULT_SHIFT, DEFAULT_TIME_TOLERANCE, PostOptions, Shift, State, grid_window, post_run,
    state_at,
};
pub use snapshot::Snapshot;
pub use stages::{
    ARC_RADIUS_D0, DUMMY_SPACING_D0, SnapshotPost, StageTimes, SurfaceParams,
    lattice_surface_radius, process_snapshot,
};
pub use streamlines::{STREAMLINE_SEED, rk4_step, streamlines, velocity_at};
pub use surface::{eta, free_surface_profile};
pub use surface_snapshot::{
    DEFAULT_SNAPSHOT_STEP, SNAPSHOT_ROUNDING, SnapshotDiff, SnapshotDifference, SnapshotTime,
    SurfaceSnapshot, surface_snapshot,
};
pub use surfaces::{
    ELEVATION_FILE, GAUGES_FILE, GaugeFile, Gauges, NO_REFERENCE, RunSurfaces, SurfaceFrame,
    SurfaceMetrics, SurfacePost, SurfaceTime, SurfaceTimes, eta_at, post_surfaces, run_surfaces,
};
pub use triangulate::{
    FLUID_RULE_SLACK, FluidMesh, Node, NodeKind, RuleLimits, is_fluid_triangle, triangulate,
};
pub use walls::{Segment, Walls};
