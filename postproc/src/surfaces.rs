//! Free surfaces on their own, without a reference to score them against
//! (`--reference none`): every dump's surface over the whole tank, the
//! elevation eta(t, x) of all dumps, and eta(t) at gauge positions; and the
//! surfaces at chosen times in memory, for snapshots and animations.

use crate::output;
use crate::read::RunSource;
use crate::run_post::{
    check_time_tolerance, default_window, resolve_reference, state_at, surface_params,
};
use crate::stages::{SnapshotPost, SurfaceParams, process_snapshot};
use crate::{GridSpec, PostError, PostOptions, Shift, eta, free_surface_profile};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use wetbed_reference::ReferenceSet;

/// The `--reference` value that asks for surfaces only: no reference, no
/// errors ([`post_surfaces`]).
pub const NO_REFERENCE: &str = "none";

/// The free surface of one state of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceFrame {
    /// The time asked for, s.
    pub t: f64,
    /// The dump used (an index into the run's dumps, by time); `None` when
    /// the two dumps around `t` were blended.
    pub dump: Option<usize>,
    /// That dump's own time, s.
    pub t_dump: Option<f64>,
    /// eta per grid column, m (`None`: no water in the column).
    pub eta: Vec<Option<f64>>,
    /// The free surface as polylines of dummy nodes, m ([`free_surface_profile`]).
    pub surface: Vec<Vec<[f64; 2]>>,
}

/// Which states of a run [`run_surfaces`] takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceTimes {
    /// Each reference time minus the (fixed) shift, over the post's grid
    /// window; every dump over the whole tank when the reference is
    /// [`NO_REFERENCE`]. What `wetbed snapshot` records.
    Compared,
    /// Every dump, over the whole tank (or the window asked for), the
    /// reference still resolved (for animations that draw it).
    EveryDump,
}

/// The free surfaces of a run and how they were taken.
#[derive(Debug, Clone)]
pub struct RunSurfaces {
    /// The grid eta is taken on.
    pub spec: GridSpec,
    /// The particle spacing d0, m.
    pub d0: f64,
    /// The surface parameters at d0.
    pub params: SurfaceParams,
    /// The reference, unless [`NO_REFERENCE`].
    pub reference: Option<ReferenceSet>,
    /// The shift between the experiment's clock and the run's, s (with a reference).
    pub shift: Option<f64>,
    /// The run's dump files, by time (relative to the run directory where they are in it).
    pub dump_files: Vec<String>,
    /// One frame per time, by time.
    pub frames: Vec<SurfaceFrame>,
}

/// What is taken of a run: the times, the grid and the parameters.
struct Plan {
    times: Vec<f64>,
    spec: GridSpec,
    d0: f64,
    params: SurfaceParams,
    reference: Option<ReferenceSet>,
    shift: Option<f64>,
}

/// The free surfaces of the run in `run_dir` at `times`, with the post
/// options `opts` (format, grid, window, time tolerance, ARC radius, ...),
/// in memory: nothing is written.
pub fn run_surfaces(
    run_dir: &Path,
    opts: &PostOptions,
    times: SurfaceTimes,
) -> Result<RunSurfaces, PostError> {
    check_time_tolerance(opts.time_tolerance)?;
    let source = RunSource::open(run_dir, &opts.source)?;
    let plan = plan(&source, opts, times)?;
    let frames = frames_at(&source, &plan, opts, false, &|_, _, _| Ok(()), &|| {})?;
    Ok(surfaces_of(&source, plan, frames))
}

fn surfaces_of(source: &RunSource, plan: Plan, frames: Vec<SurfaceFrame>) -> RunSurfaces {
    RunSurfaces {
        spec: plan.spec,
        d0: plan.d0,
        params: plan.params,
        reference: plan.reference,
        shift: plan.shift,
        dump_files: source
            .dumps
            .iter()
            .map(|d| {
                let path = d.path.strip_prefix(&source.dir).unwrap_or(&d.path);
                path.display().to_string()
            })
            .collect(),
        frames,
    }
}

fn plan(source: &RunSource, opts: &PostOptions, times: SurfaceTimes) -> Result<Plan, PostError> {
    let (d0, params) = surface_params(source, opts)?;
    let reference = (opts.reference != NO_REFERENCE)
        .then(|| resolve_reference(source, &opts.reference))
        .transpose()?;
    let shift = match (&reference, opts.shift) {
        (None, Shift::Fixed(_)) => None,
        (Some(_), Shift::Fixed(s)) if s.is_finite() => Some(s),
        (None, Shift::Auto { .. }) => {
            return Err(PostError::Invalid(
                "--shift auto scans the shift against a reference: --reference none takes no shift"
                    .into(),
            ));
        }
        (Some(_), Shift::Fixed(s)) => {
            return Err(PostError::Invalid(format!(
                "--shift must be finite, got {s}"
            )));
        }
        (Some(_), Shift::Auto { .. }) => {
            return Err(PostError::Invalid(
                "surfaces are taken at a fixed --shift, not a scan: `wetbed post --shift auto` finds the shift, then give it"
                    .into(),
            ));
        }
    };
    let (times, window) = match (&reference, shift, times) {
        (Some(reference), Some(shift), SurfaceTimes::Compared) => {
            let window = match opts.window {
                Some(w) => w,
                None => default_window(source, reference, &[shift], params.radius, opts)?,
            };
            (
                reference.times().iter().map(|t| t - shift).collect(),
                window,
            )
        }
        _ => {
            let window = match opts.window {
                Some(w) => w,
                None => whole_tank_window(source, params.radius, opts.grid)?,
            };
            (source.dumps.iter().map(|d| d.time).collect(), window)
        }
    };
    Ok(Plan {
        times,
        spec: GridSpec::from_window(window, opts.grid)?,
        d0,
        params,
        reference,
        shift,
    })
}

/// The grid window of the whole tank, m: x between the run's walls
/// (wetbed's tank, `--tank` for foreign dumps; a run without walls: the
/// fluid's extent over every dump, widened by the ARC `radius`), y from the
/// bed (0) to the highest fluid particle of any dump plus `radius`, rounded
/// up to a whole centimetre and at least one grid `spacing`.
fn whole_tank_window(source: &RunSource, radius: f64, spacing: f64) -> Result<[f64; 4], PostError> {
    let extents = (0..source.dumps.len())
        .into_par_iter()
        .map(|k| {
            source.load(k).map(|s| {
                let (x0, x1) = crate::snapshot::min_max(&s.x);
                let (_, y1) = crate::snapshot::min_max(&s.y);
                [x0, x1, y1]
            })
        })
        .try_reduce(
            || [f64::INFINITY, f64::NEG_INFINITY, 0.0],
            |a, b| Ok([a[0].min(b[0]), a[1].max(b[1]), a[2].max(b[2])]),
        )?;
    let walls_x = source
        .walls
        .segments
        .iter()
        .flat_map(|s| [s.a[0], s.b[0]])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let (x0, x1) = if walls_x.0 < walls_x.1 {
        walls_x
    } else {
        (extents[0] - radius, extents[1] + radius)
    };
    let top = ((extents[2] + radius) / 0.01).ceil() * 0.01;
    Ok([x0, x1, 0.0, top.max(spacing)])
}

/// Every frame of `plan`, in parallel, in time order; `write(k, post,
/// frame)` is called for each (the files of a post), `tick` as each ends.
fn frames_at(
    source: &RunSource,
    plan: &Plan,
    opts: &PostOptions,
    with_fields: bool,
    write: &(dyn Fn(usize, &SnapshotPost, &SurfaceFrame) -> Result<(), PostError> + Sync),
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<SurfaceFrame>, PostError> {
    plan.times
        .par_iter()
        .enumerate()
        .map(|(k, &t)| {
            let state = state_at(source, t, opts.time_tolerance)?;
            let post = process_snapshot(
                &state.snapshot,
                &source.walls_at(t),
                plan.params,
                &plan.spec,
                with_fields,
            )?;
            let frame = SurfaceFrame {
                t,
                dump: state.dump,
                t_dump: state.dump.map(|d| source.dumps[d].time),
                eta: eta(&post.grid),
                surface: free_surface_profile(&post.mesh),
            };
            write(k, &post, &frame)?;
            tick();
            Ok(frame)
        })
        .collect()
}

/// eta at `x` (m) from eta per grid column (`eta`, on `spec`): between
/// the columns i and i + 1 around x, the linear interpolation
/// eta_i + w (eta_i+1 - eta_i), w = (x - x_i) / dx, when both hold water;
/// the nearer column's eta when only that one does; `None` otherwise and
/// outside the grid.
pub fn eta_at(spec: &GridSpec, eta: &[Option<f64>], x: f64) -> Option<f64> {
    let last = spec.nx.checked_sub(1)?;
    let at = (x - spec.x0) / spec.dx;
    if !(at >= -1e-9 && at <= last as f64 + 1e-9) {
        return None;
    }
    let i = (at.floor() as usize).min(last);
    let w = (at - i as f64).clamp(0.0, 1.0);
    let right = eta.get((i + 1).min(last)).copied().flatten();
    match (eta.get(i).copied().flatten(), right) {
        (Some(a), Some(b)) => Some(a + w * (b - a)),
        (Some(a), None) if w <= 0.5 => Some(a),
        (None, Some(b)) if w >= 0.5 => Some(b),
        _ => None,
    }
}

/// eta(t) at gauge positions.
#[derive(Debug, Clone, PartialEq)]
pub struct Gauges {
    /// Gauge positions, m.
    pub x: Vec<f64>,
    /// Times, s (the frames').
    pub t: Vec<f64>,
    /// eta per time, per gauge, m (`None`: no water at the gauge).
    pub eta: Vec<Vec<Option<f64>>>,
}

impl Gauges {
    /// eta at each of `x` (m) in every frame of `surfaces` ([`eta_at`]).
    pub fn measure(surfaces: &RunSurfaces, x: &[f64]) -> Gauges {
        Gauges {
            x: x.to_vec(),
            t: surfaces.frames.iter().map(|f| f.t).collect(),
            eta: surfaces
                .frames
                .iter()
                .map(|f| {
                    x.iter()
                        .map(|&x| eta_at(&surfaces.spec, &f.eta, x))
                        .collect()
                })
                .collect(),
        }
    }
}

/// Refuses gauges that are not finite or lie outside the grid's columns.
fn check_gauges(gauges: &[f64], spec: &GridSpec) -> Result<(), PostError> {
    let (x0, x1) = (spec.x(0), spec.x(spec.nx - 1));
    match gauges.iter().find(|x| !(**x >= x0 && **x <= x1)) {
        Some(x) => Err(PostError::Invalid(format!(
            "--gauges: x = {x} m is outside the grid window {x0} .. {x1} m"
        ))),
        None => Ok(()),
    }
}

/// One dump of a surfaces-only post in `metrics.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceTime {
    /// The dump's own time, s.
    pub t_dump: f64,
    /// The dump file (relative to the run directory where it is in it).
    pub dump: String,
    /// Its `eta_KK.csv`.
    pub eta: String,
    /// Its `surface_KK.csv`.
    pub surface: String,
    /// Its `grid_KK.parquet`.
    pub grid: String,
}

/// The gauges of a surfaces-only post in `metrics.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaugeFile {
    /// Gauge positions, m.
    pub x: Vec<f64>,
    /// `gauges.csv`.
    pub file: String,
}

/// `post/metrics.json` of a surfaces-only post (`--reference none`): the
/// dumps and the files written for them, no errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceMetrics {
    /// Always [`NO_REFERENCE`].
    pub reference: String,
    /// One entry per dump, by time (the `KK` of the file names).
    pub times: Vec<SurfaceTime>,
    /// `elevation.csv`: `t,x,eta` of every dump.
    pub elevation: String,
    /// The gauges, when asked for.
    pub gauges: Option<GaugeFile>,
    /// Grid spacing, m.
    pub grid_spacing: f64,
    /// Grid window `[x0, x1, y0, y1]`, m.
    pub window: [f64; 4],
    /// Particle spacing d0, m.
    pub d0: f64,
    /// ARC radius, m.
    pub arc_radius: f64,
    /// Dummy spacing, m.
    pub dummy_spacing: f64,
    /// Distance of the dummies from their particle, m.
    pub surface_radius: f64,
    /// Version of wetbed that post-processed.
    pub wetbed_version: String,
}

/// What [`post_surfaces`] wrote and measured.
#[derive(Debug, Clone)]
pub struct SurfacePost {
    /// The `metrics.json` written.
    pub metrics: SurfaceMetrics,
    /// Every dump's surface.
    pub surfaces: RunSurfaces,
    /// eta(t) at the gauges, when asked for.
    pub gauges: Option<Gauges>,
}

/// Post-processes every dump of the run in `run_dir` without a reference
/// (`opts.reference` is [`NO_REFERENCE`]) and writes `post/` (or
/// `opts.out`): per dump `eta_KK.csv`, `surface_KK.csv`,
/// `grid_KK.parquet` over the whole tank (or `opts.window`),
/// `elevation.csv` (`t,x,eta`), `gauges.csv` for `opts.gauges`, and
/// `metrics.json` ([`SurfaceMetrics`]) last. `progress(done, total)` is
/// called as dumps finish.
pub fn post_surfaces(
    run_dir: &Path,
    opts: &PostOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<SurfacePost, PostError> {
    if opts.reference != NO_REFERENCE {
        return Err(PostError::Invalid(format!(
            "post_surfaces takes --reference {NO_REFERENCE}, got {:?}",
            opts.reference
        )));
    }
    check_time_tolerance(opts.time_tolerance)?;
    let source = RunSource::open(run_dir, &opts.source)?;
    let plan = plan(&source, opts, SurfaceTimes::EveryDump)?;
    check_gauges(&opts.gauges, &plan.spec)?;
    let out_dir = opts.out_dir(run_dir);
    let staging = output::Staging::new(&out_dir)?;
    let stage_dir = staging.path();
    let total = plan.times.len();
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    let write = |k: usize, post: &SnapshotPost, frame: &SurfaceFrame| {
        let [eta, surface, grid] = file_names(k);
        output::write_surface(&stage_dir.join(surface), &frame.surface)?;
        output::write_eta(&stage_dir.join(eta), &plan.spec, &frame.eta)?;
        output::write_grid(&stage_dir.join(grid), &post.grid)
    };
    let frames = frames_at(&source, &plan, opts, true, &write, &tick)?;
    let surfaces = surfaces_of(&source, plan, frames);
    output::write_elevation(&stage_dir.join(ELEVATION_FILE), &surfaces)?;
    let gauges = (!opts.gauges.is_empty()).then(|| Gauges::measure(&surfaces, &opts.gauges));
    if let Some(g) = &gauges {
        output::write_gauges(&stage_dir.join(GAUGES_FILE), g)?;
    }
    let metrics = SurfaceMetrics {
        reference: NO_REFERENCE.to_string(),
        times: surfaces
            .frames
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let [eta, surface, grid] = file_names(k);
                let dump = f.dump.expect("every dump's own time takes that dump");
                SurfaceTime {
                    t_dump: f.t,
                    dump: surfaces.dump_files[dump].clone(),
                    eta,
                    surface,
                    grid,
                }
            })
            .collect(),
        elevation: ELEVATION_FILE.to_string(),
        gauges: gauges.as_ref().map(|g| GaugeFile {
            x: g.x.clone(),
            file: GAUGES_FILE.to_string(),
        }),
        grid_spacing: opts.grid,
        window: surfaces.spec.window(),
        d0: surfaces.d0,
        arc_radius: surfaces.params.radius,
        dummy_spacing: surfaces.params.dummy_spacing,
        surface_radius: surfaces.params.surface_radius,
        wetbed_version: env!("CARGO_PKG_VERSION").to_string(),
    };
    output::write_json(&wetbed_io::layout::metrics_json(stage_dir), &metrics)?;
    staging.publish()?;
    Ok(SurfacePost {
        metrics,
        surfaces,
        gauges,
    })
}

/// `elevation.csv`: eta of every dump at every grid column.
pub const ELEVATION_FILE: &str = "elevation.csv";

/// `gauges.csv`: eta(t) at the gauges.
pub const GAUGES_FILE: &str = "gauges.csv";

/// The per-time files of time `k`: eta, surface, grid.
fn file_names(k: usize) -> [String; 3] {
    [
        format!("eta_{k:02}.csv"),
        format!("surface_{k:02}.csv"),
        format!("grid_{k:02}.parquet"),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> GridSpec {
        GridSpec::from_window([0.0, 0.004, 0.0, 0.1], 0.001).unwrap()
    }

    /// Columns at x = 0, 1, 2, 3, 4 mm with eta 10, 20, -, 40, 40 mm:
    /// x = 0.25 mm is a quarter of the way from 10 to 20 mm, 12.5 mm;
    /// x = 1.4 mm is nearer column 1 (20 mm) with column 2 dry; x = 1.6 mm
    /// is nearer the dry column: none; x = 4 mm is the last column.
    #[test]
    fn eta_at_interpolates_between_wet_columns_and_takes_the_nearer_one_at_an_edge() {
        let eta = [Some(0.010), Some(0.020), None, Some(0.040), Some(0.040)];
        let s = spec();
        assert!((eta_at(&s, &eta, 0.00025).unwrap() - 0.0125).abs() < 1e-12);
        assert_eq!(eta_at(&s, &eta, 0.0014), Some(0.020));
        assert_eq!(eta_at(&s, &eta, 0.0016), None);
        assert_eq!(eta_at(&s, &eta, 0.0026), Some(0.040));
        assert_eq!(eta_at(&s, &eta, 0.004), Some(0.040));
        assert_eq!(eta_at(&s, &eta, 0.0041), None);
        assert_eq!(eta_at(&s, &eta, -0.0001), None);
        assert_eq!(eta_at(&s, &eta, f64::NAN), None);
    }
}
