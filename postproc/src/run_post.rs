//! `post_run`: a whole run against a reference set, written to `post/`
//! (contract 4 of ARCHITECTURE.md).

use crate::metrics::{Metrics, ShiftPoint, TimeMetrics};
use crate::output;
use crate::overlap::{DEFAULT_PROFILE_OFFSET, error_band, offset_profile};
use crate::pressure::BoundaryPressures;
use crate::read::{RunSource, SourceOptions};
use crate::stages::{SnapshotPost, SurfaceParams, process_snapshot};
use crate::{
    FloorSampling, GridSpec, OverlapError, PostError, Snapshot, eta, free_surface_profile,
    overlap_error, reference_floor, streamlines,
};
use rayon::prelude::*;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use wetbed_reference::{Profile, ReferenceSet};

/// The paper's time shift, s (after Jánosi et al.).
pub const DEFAULT_SHIFT: f64 = 0.043;

/// Default of [`PostOptions::time_tolerance`] (`--time-tolerance`), s: a
/// dump this close to an asked time is used for it.
///
/// Codes that write at the first step past each output time land up to one
/// time step late: DualSPHysics' d38 fixture frames are 2.2e-5 to 7.1e-5 s
/// late (dp 6.3 mm, about 7e-5 s per step). No water of the dam break runs
/// faster than the free fall from the reservoir, sqrt(2 g H) = 1.7 m/s (the
/// fixture's fastest particle: 1.43 m/s), so in 1e-4 s it moves under
/// 0.2 mm, a fifth of the default 1 mm grid: the grid cannot tell the two
/// states apart.
pub const DEFAULT_TIME_TOLERANCE: f64 = 1e-4;

/// How the simulation clock is aligned with the experiment's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shift {
    /// Compare the state at t_exp - shift with the profile at t_exp, s.
    Fixed(f64),
    /// Scan shifts from `min` to `max` (s) by `step` and take the one with
    /// the smallest mean error.
    Auto {
        /// First shift, s.
        min: f64,
        /// Last shift, s.
        max: f64,
        /// Scan step, s.
        step: f64,
    },
}

impl Default for Shift {
    fn default() -> Self {
        Shift::Fixed(DEFAULT_SHIFT)
    }
}

impl Shift {
    /// The default scan of `--shift auto`: 0 to 0.1 s by 5 ms.
    pub const AUTO: Shift = Shift::Auto {
        min: 0.0,
        max: 0.1,
        step: 0.005,
    };

    fn candidates(&self) -> Result<Vec<f64>, PostError> {
        match *self {
            Shift::Fixed(s) if s.is_finite() => Ok(vec![s]),
            Shift::Auto { min, max, step }
                if step > 0.0 && max >= min && (max - min) / step < 10_000.0 =>
            {
                let n = ((max - min) / step + 1e-9).floor() as usize;
                Ok((0..=n).map(|k| min + k as f64 * step).collect())
            }
            other => Err(PostError::Invalid(format!("bad shift {other:?}"))),
        }
    }
}

/// Options of [`post_run`].
#[derive(Debug, Clone)]
pub struct PostOptions {
    /// Reference spec for `wetbed_reference::resolve` (`spheric-d38`, `stoker`, a path).
    pub reference: String,
    /// Time alignment.
    pub shift: Shift,
    /// Grid spacing, m.
    pub grid: f64,
    /// Grid window `[x0, x1, y0, y1]`, m; `None`: the reference's x window,
    /// y from 0 to above the highest fluid particle or profile point.
    pub window: Option<[f64; 4]>,
    /// ARC radius, m; `None`: [`crate::ARC_RADIUS_D0`] x d0.
    pub arc_radius: Option<f64>,
    /// Dummy spacing, m; `None`: [`crate::DUMMY_SPACING_D0`] x d0.
    pub dummy_spacing: Option<f64>,
    /// Particle spacing d0, m, for foreign dumps (else estimated from the particles).
    pub d0: Option<f64>,
    /// Streamlines per time.
    pub seeds: usize,
    /// Output directory; `None`: `RUN_DIR/post/`.
    pub out: Option<PathBuf>,
    /// Dump format and, for foreign dumps, times and tank walls.
    pub source: SourceOptions,
    /// Height above the still depth that marks the bore front, m.
    pub front_threshold: f64,
    /// Vertical offset of the experimental profile for the error band, m:
    /// the errors against the profile moved down and up by it are written
    /// beside the error against the profile as digitised.
    pub profile_offset: f64,
    /// A dump within this of an asked time is used for it (the nearest
    /// one), s; otherwise the two dumps around it are blended.
    pub time_tolerance: f64,
    /// Gauge positions x, m, for eta(t) (`gauges.csv`); surfaces-only
    /// posts ([`crate::post_surfaces`]) only.
    pub gauges: Vec<f64>,
}

impl PostOptions {
    /// Where the post-processing of `run_dir` goes: `out`, else the run's
    /// own post folder.
    pub fn out_dir(&self, run_dir: &Path) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| wetbed_io::layout::post_dir(run_dir))
    }
}

impl Default for PostOptions {
    fn default() -> Self {
        PostOptions {
            reference: wetbed_reference::SPHERIC_D38.to_string(),
            shift: Shift::default(),
            grid: 0.001,
            window: None,
            arc_radius: None,
            dummy_spacing: None,
            d0: None,
            seeds: 35,
            out: None,
            source: SourceOptions::default(),
            front_threshold: wetbed_reference::DEFAULT_FRONT_THRESHOLD,
            profile_offset: DEFAULT_PROFILE_OFFSET,
            time_tolerance: DEFAULT_TIME_TOLERANCE,
            gauges: Vec::new(),
        }
    }
}

/// The state of a run at an asked time.
#[derive(Debug, Clone)]
pub struct State {
    /// The fluid particles at that time.
    pub snapshot: Snapshot,
    /// The dump used (an index into [`RunSource::dumps`]); `None` when the
    /// two dumps around the time were blended.
    pub dump: Option<usize>,
}

/// The state of a run at time `t` (s): the dump nearest to `t` when it is
/// within `tolerance` (s), else the two dumps around `t` blended by id.
/// Neither (`t` outside the dumps by more than `tolerance`) is an error
/// naming the nearest dump, its distance and the tolerance that would take it.
pub fn state_at(source: &RunSource, t: f64, tolerance: f64) -> Result<State, PostError> {
    let dumps = &source.dumps;
    let nearest = (0..dumps.len())
        .min_by(|&a, &b| {
            (dumps[a].time - t)
                .abs()
                .total_cmp(&(dumps[b].time - t).abs())
        })
        .ok_or_else(|| PostError::input(&source.dir, "the run has no dumps"))?;
    if (dumps[nearest].time - t).abs() <= tolerance {
        return Ok(State {
            snapshot: source.load(nearest)?,
            dump: Some(nearest),
        });
    }
    match dumps.iter().position(|d| d.time > t) {
        Some(b) if b > 0 => {
            let (sa, sb) = (source.load(b - 1)?, source.load(b)?);
            Ok(State {
                snapshot: Snapshot::lerp_by_id(&sa, &sb, t)?,
                dump: None,
            })
        }
        _ => Err(no_dump_near(source, t, nearest, tolerance)),
    }
}

/// The error of [`state_at`] for a time `t` outside the dumps: the
/// nearest dump, how far it is, and the two ways out.
fn no_dump_near(source: &RunSource, t: f64, nearest: usize, tolerance: f64) -> PostError {
    let dumps = &source.dumps;
    let dump = &dumps[nearest];
    let distance = (dump.time - t).abs();
    let (side, shift_advice) = if t < dump.time {
        ("before", "lower the shift")
    } else {
        ("after", "raise the shift or extend the run")
    };
    // A dump farther off than this is another state, not a late write.
    const LARGEST_ADVISED_TOLERANCE: f64 = 1e-3;
    let advice = if distance <= LARGEST_ADVISED_TOLERANCE {
        format!(
            "use it with --time-tolerance {}, or {shift_advice}",
            round_up_to_two_digits(distance)
        )
    } else {
        shift_advice.to_string()
    };
    PostError::Invalid(format!(
        "{}: no dump within the time tolerance {tolerance:e} s of t = {t:.6} s, and none {side} it to interpolate from: \
         the nearest is {} at t = {:.6} s, {distance:.1e} s away (the run's {} dumps span {:.6} .. {:.6} s); {advice}",
        source.dir.display(),
        dump.path
            .strip_prefix(&source.dir)
            .unwrap_or(&dump.path)
            .display(),
        dump.time,
        dumps.len(),
        dumps[0].time,
        dumps[dumps.len() - 1].time,
    ))
}

/// `value` (> 0) rounded up to two significant digits, as text: 1.21e-5
/// gives `1.3e-5`, so a tolerance of it takes a dump 1.21e-5 s away.
fn round_up_to_two_digits(value: f64) -> String {
    let exponent = value.log10().floor() as i32;
    let digits = (value / 10f64.powi(exponent - 1)).ceil() as u32;
    match digits {
        100.. => format!("1e{}", exponent + 1),
        _ if digits.is_multiple_of(10) => format!("{}e{exponent}", digits / 10),
        _ => format!("{}.{}e{exponent}", digits / 10, digits % 10),
    }
}

/// Refuses a time tolerance that is not a duration >= 0 s.
pub(crate) fn check_time_tolerance(tolerance: f64) -> Result<(), PostError> {
    if tolerance.is_finite() && tolerance >= 0.0 {
        Ok(())
    } else {
        Err(PostError::Invalid(format!(
            "--time-tolerance must be a duration >= 0 s, got {tolerance}"
        )))
    }
}

/// Post-processes the run in `run_dir` against `opts.reference` and writes
/// `post/` (contract 4); `progress(done, total)` is called as work finishes.
pub fn post_run(
    run_dir: &Path,
    opts: &PostOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Metrics, PostError> {
    if !(opts.profile_offset.is_finite() && opts.profile_offset >= 0.0) {
        return Err(PostError::Invalid(format!(
            "the profile offset of the error band must be a length >= 0 m, got {}",
            opts.profile_offset
        )));
    }
    check_time_tolerance(opts.time_tolerance)?;
    if !(opts.front_threshold.is_finite() && opts.front_threshold > 0.0) {
        return Err(PostError::Invalid(format!(
            "the front threshold must be a height > 0 m, got {}",
            opts.front_threshold
        )));
    }
    if opts.reference == crate::NO_REFERENCE {
        return Err(PostError::Invalid(
            "--reference none has no errors to compute: post_surfaces writes the surfaces alone"
                .into(),
        ));
    }
    let source = RunSource::open(run_dir, &opts.source)?;
    let reference = resolve_reference(&source, &opts.reference)?;
    let times: Vec<f64> = reference.times();
    let shifts = feasible_shifts(&opts.shift, &source, &times, opts.time_tolerance)?;
    let total = shifts.len() * times.len() * usize::from(shifts.len() > 1) + times.len();
    let done = AtomicUsize::new(0);
    let tick = || progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);

    let (d0, params) = surface_params(&source, opts)?;
    let window = match opts.window {
        Some(w) => w,
        None => default_window(&source, &reference, &shifts, params.radius, opts)?,
    };
    let spec = GridSpec::from_window(window, opts.grid)?;

    let (shift, shift_scan) = if shifts.len() == 1 {
        (shifts[0], None)
    } else {
        let scan = scan_shifts(
            &source,
            &reference,
            &shifts,
            params,
            &spec,
            opts.time_tolerance,
            &tick,
        )?;
        let best = scan
            .iter()
            .min_by(|a, b| a.mean_error.total_cmp(&b.mean_error))
            .expect("non-empty scan");
        (best.shift, Some(scan))
    };

    let out_dir = opts.out_dir(run_dir);
    // Everything is written into a staging directory first and published
    // only when every time succeeded: a post that fails half way (a dump
    // missing for one time, a corrupt file) leaves `out_dir` as it was.
    let staging = output::Staging::new(&out_dir)?;
    let stage_dir = staging.path();
    let per_time = reference
        .profiles
        .par_iter()
        .enumerate()
        .map(|(k, profile)| {
            let result = post_one_time(
                &source, &reference, profile, shift, params, &spec, opts, k, stage_dir,
            );
            tick();
            result
        })
        .collect::<Result<Vec<TimeMetrics>, PostError>>()?;
    let mean_error = per_time.iter().map(|t| t.error).sum::<f64>() / per_time.len() as f64;
    let floor = reference_floor(
        &reference,
        FloorSampling::lattice(d0),
        params,
        Some(&spec),
        opts.grid,
    )?;
    let mean_error_down = mean_of_all(per_time.iter().map(|t| t.error_down));
    let mean_error_up = mean_of_all(per_time.iter().map(|t| t.error_up));
    let band = error_band(mean_error, mean_error_down, mean_error_up);
    let metrics = Metrics {
        mean_error,
        per_time,
        shift,
        grid_spacing: opts.grid,
        reference: reference.name.clone(),
        arc_radius: params.radius,
        dummy_spacing: params.dummy_spacing,
        d0,
        wetbed_version: env!("CARGO_PKG_VERSION").to_string(),
        window: spec.window(),
        shift_scan,
        profile_offset: opts.profile_offset,
        mean_error_down,
        mean_error_up,
        mean_error_low: band.map(|b| b.0),
        mean_error_high: band.map(|b| b.1),
        surface_radius: Some(params.surface_radius),
        floor: Some(floor),
        pressure_noise_pa: crate::noise::probe_noise(&source.dir)?,
        front_threshold: Some(opts.front_threshold),
    };
    if let Some(scan) = &metrics.shift_scan {
        output::write_shift_scan(&stage_dir.join("shift_scan.csv"), scan)?;
    }
    output::write_json(&wetbed_io::layout::metrics_json(stage_dir), &metrics)?;
    staging.publish()?;
    Ok(metrics)
}

/// The reference set `spec` names, at the run's depth when it states one.
pub(crate) fn resolve_reference(source: &RunSource, spec: &str) -> Result<ReferenceSet, PostError> {
    match source.depth {
        Some(depth) => wetbed_reference::resolve(spec, depth),
        None => wetbed_reference::resolve_spec(spec, None),
    }
    .map_err(|e| PostError::Reference(e.to_string()))
}

/// The particle spacing d0 (m: `opts.d0`, the run's, or estimated from
/// its first dump) and the surface parameters at it.
pub(crate) fn surface_params(
    source: &RunSource,
    opts: &PostOptions,
) -> Result<(f64, SurfaceParams), PostError> {
    let d0 = match opts.d0.or(source.d0) {
        Some(d0) => d0,
        None => source.load(0)?.estimate_spacing(),
    };
    let params = SurfaceParams::for_spacing(d0, opts.arc_radius, opts.dummy_spacing)?;
    Ok((d0, params))
}

/// The mean of values that are all known; `None` when one is not.
fn mean_of_all(values: impl ExactSizeIterator<Item = Option<f64>>) -> Option<f64> {
    let n = values.len();
    let sum = values.sum::<Option<f64>>()?;
    (n > 0).then(|| sum / n as f64)
}

/// The candidate shifts; for a scan, only those that keep every compared
/// time t_exp - shift within the run's dumps (a fixed shift is checked
/// later, with a message naming the time).
fn feasible_shifts(
    shift: &Shift,
    source: &RunSource,
    times: &[f64],
    tolerance: f64,
) -> Result<Vec<f64>, PostError> {
    let all = shift.candidates()?;
    if matches!(shift, Shift::Fixed(_)) {
        return Ok(all);
    }
    let (first, last) = (
        source.dumps[0].time,
        source.dumps[source.dumps.len() - 1].time,
    );
    let fits = |s: &f64| {
        times
            .iter()
            .all(|t| t - s >= first - tolerance && t - s <= last + tolerance)
    };
    let feasible: Vec<f64> = all.iter().copied().filter(fits).collect();
    if feasible.is_empty() {
        return Err(PostError::Invalid(format!(
            "--shift auto: no shift in {:.3} .. {:.3} s keeps every t_exp - shift within the run's dumps ({first:.3} .. {last:.3} s)",
            all[0],
            all[all.len() - 1]
        )));
    }
    Ok(feasible)
}

/// The grid window: the reference's x window; y from 0 to the highest
/// profile point or fluid particle (plus r) at the compared times, rounded
/// up to a whole centimetre.
pub(crate) fn default_window(
    source: &RunSource,
    reference: &ReferenceSet,
    shifts: &[f64],
    radius: f64,
    opts: &PostOptions,
) -> Result<[f64; 4], PostError> {
    let (t_lo, t_hi) = times_span(reference, shifts);
    let tolerance = opts.time_tolerance;
    let fluid_top = source
        .dumps
        .par_iter()
        .enumerate()
        .filter(|(k, d)| {
            // The dumps compared, and the ones just outside that interpolation may use.
            let next = source.dumps.get(k + 1).map(|n| n.time);
            let prev = k.checked_sub(1).map(|j| source.dumps[j].time);
            let t = d.time;
            (t >= t_lo - tolerance && t <= t_hi + tolerance)
                || (t < t_lo && next.is_some_and(|n| n > t_lo))
                || (t > t_hi && prev.is_some_and(|p| p < t_hi))
        })
        .map(|(k, _)| {
            source
                .load(k)
                .map(|s| s.y.iter().copied().fold(0.0, f64::max))
        })
        .try_reduce(|| 0.0, |a, b| Ok(f64::max(a, b)))?;
    Ok(grid_window(reference, fluid_top, radius, opts.grid))
}

/// The default grid window for `reference` over fluid whose highest
/// particle is at `fluid_top` (m): the reference's x window; y from 0 to
/// the highest profile point or `fluid_top` plus the ARC `radius` (m),
/// rounded up to a whole centimetre, and at least one grid `spacing`.
pub fn grid_window(
    reference: &ReferenceSet,
    fluid_top: f64,
    radius: f64,
    spacing: f64,
) -> [f64; 4] {
    let (x0, x1) = reference.x_window();
    let profile_top = reference
        .profiles
        .iter()
        .map(Profile::y_max)
        .fold(0.0, f64::max);
    let top = (profile_top.max(fluid_top + radius) / 0.01).ceil() * 0.01;
    [x0, x1, 0.0, top.max(spacing)]
}

/// The smallest and largest simulation time compared, s.
fn times_span(reference: &ReferenceSet, shifts: &[f64]) -> (f64, f64) {
    let times = reference.times();
    let lo = times.iter().copied().fold(f64::INFINITY, f64::min)
        - shifts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let hi = times.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - shifts.iter().copied().fold(f64::INFINITY, f64::min);
    (lo, hi)
}

/// The run's state at `profile.time - shift`, post-processed (fields only
/// when `with_fields`), and its overlap error against the profile: the one
/// comparison that both the shift scan and the per-time output make.
struct Compared {
    t_sim: f64,
    t_dump: Option<f64>,
    post: SnapshotPost,
    error: OverlapError,
    /// With the flow fields only (the final pass, not the shift scan).
    pressure: Option<BoundaryPressures>,
}

fn compare_with_profile(
    source: &RunSource,
    profile: &Profile,
    shift: f64,
    params: SurfaceParams,
    spec: &GridSpec,
    with_fields: bool,
    tolerance: f64,
) -> Result<Compared, PostError> {
    let t_sim = profile.time - shift;
    let state = state_at(source, t_sim, tolerance)?;
    let walls = source.walls_at(t_sim);
    let post = process_snapshot(&state.snapshot, &walls, params, spec, with_fields)?;
    let pressure = with_fields.then(|| {
        BoundaryPressures::of(
            &state.snapshot,
            &post.boundary,
            &walls,
            params.particle_reach,
        )
    });
    let error = overlap_error(
        spec,
        &post.grid.fluid,
        &profile.polygon(),
        profile.x_window(),
    )?;
    Ok(Compared {
        t_sim,
        t_dump: state.dump.map(|k| source.dumps[k].time),
        post,
        error,
        pressure,
    })
}

/// Mean error at every candidate shift (fluid masks only).
fn scan_shifts(
    source: &RunSource,
    reference: &ReferenceSet,
    shifts: &[f64],
    params: SurfaceParams,
    spec: &GridSpec,
    tolerance: f64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<ShiftPoint>, PostError> {
    let pairs: Vec<(f64, &Profile)> = shifts
        .iter()
        .flat_map(|&s| reference.profiles.iter().map(move |p| (s, p)))
        .collect();
    let errors = pairs
        .par_iter()
        .map(|&(shift, profile)| {
            let compared =
                compare_with_profile(source, profile, shift, params, spec, false, tolerance)?;
            tick();
            Ok(compared.error.error)
        })
        .collect::<Result<Vec<f64>, PostError>>()?;
    let per_shift = reference.profiles.len();
    Ok(shifts
        .iter()
        .zip(errors.chunks(per_shift))
        .map(|(&shift, e)| ShiftPoint {
            shift,
            mean_error: e.iter().sum::<f64>() / e.len() as f64,
        })
        .collect())
}

/// Everything for profile `k`: error, fronts, and the output files.
#[allow(clippy::too_many_arguments)]
fn post_one_time(
    source: &RunSource,
    reference: &ReferenceSet,
    profile: &Profile,
    shift: f64,
    params: SurfaceParams,
    spec: &GridSpec,
    opts: &PostOptions,
    k: usize,
    out_dir: &Path,
) -> Result<TimeMetrics, PostError> {
    let Compared {
        t_sim,
        t_dump,
        post,
        error: e,
        pressure,
    } = compare_with_profile(
        source,
        profile,
        shift,
        params,
        spec,
        true,
        opts.time_tolerance,
    )?;
    let eta = eta(&post.grid);
    let (ex, ey): (Vec<f64>, Vec<f64>) = eta
        .iter()
        .enumerate()
        .filter_map(|(i, h)| h.map(|h| (spec.x(i), h)))
        .unzip();
    // A front at the window's last column has left the window: unknown, as
    // wetbed_reference does for profiles.
    let front_sim =
        wetbed_reference::front_position(&ex, &ey, reference.depth, opts.front_threshold)
            .filter(|&x| x < spec.x(spec.nx - 1) - 0.5 * spec.dx);
    let front_exp = profile.front(reference.depth, opts.front_threshold);
    // The same fluid mask against the profile moved by the digitising
    // scatter; a lowered profile with no water left in the window has no error.
    let offset_error = |dy: f64| {
        let moved = offset_profile(profile, dy).polygon();
        overlap_error(spec, &post.grid.fluid, &moved, profile.x_window())
            .ok()
            .map(|e| e.error)
    };
    output::write_surface(
        &out_dir.join(format!("surface_{k:02}.csv")),
        &free_surface_profile(&post.mesh),
    )?;
    output::write_eta(&out_dir.join(format!("eta_{k:02}.csv")), spec, &eta)?;
    output::write_grid(&out_dir.join(format!("grid_{k:02}.parquet")), &post.grid)?;
    let lines = streamlines(&post.grid, opts.seeds, crate::STREAMLINE_SEED);
    output::write_streamlines(&out_dir.join(format!("streamlines_{k:02}.csv")), &lines)?;
    Ok(TimeMetrics {
        t_exp: profile.time,
        t_sim,
        t_dump,
        error: e.error,
        exp_nodes: e.exp_nodes,
        mismatch_nodes: e.mismatch_nodes,
        interpolated: t_dump.is_none(),
        front_sim,
        front_exp,
        error_down: offset_error(-opts.profile_offset),
        error_up: offset_error(opts.profile_offset),
        pressure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1.21e-5 has two digits 12.1 (units of 1e-6), up to 13: 1.3e-5;
    /// 0.100022 - 0.1 is 21.99999999999 units of 1e-6 in floating point, up to 22;
    /// 9.95e-4 is 99.5 units of 1e-5, up to 100: 1e-3; 0.05 is 50 units, 5e-2.
    #[test]
    fn suggested_tolerances_are_rounded_up_to_two_digits() {
        assert_eq!(round_up_to_two_digits(1.21e-5), "1.3e-5");
        assert_eq!(round_up_to_two_digits(0.100022 - 0.1), "2.2e-5");
        assert_eq!(round_up_to_two_digits(9.95e-4), "1e-3");
        assert_eq!(round_up_to_two_digits(0.05), "5e-2");
    }
}
