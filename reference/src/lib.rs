//! `wetbed-reference`: what wetbed compares simulations with.
//!
//! It owns the SPHERIC Test 5 experimental free-surface profiles for the
//! wet-bed depth d = 38 mm (Jánosi et al. 2004, embedded byte for byte from
//! `reference/data/`, so the binary needs no data files), the checksum list
//! of the SPHERIC archive with the genuine/modified/unknown check and a
//! loader for a user's archive files (the paper's d = 18 mm profiles, which
//! cannot be shipped), the Stoker (1957) shallow-water solution for any
//! depth ratio (also as analytic "profiles"), and bore-front tracking with
//! a least-squares front speed.
//!
//! Everything is in SI units (archive files are in cm and converted when
//! read); x is measured from the upstream tank wall, y from the bed, except
//! the Stoker wave positions, which are measured from the gate.
//!
//! It never touches particles, dumps, grids or figures, and depends on no
//! other wetbed crate: the post-processing and the reports depend on it.
//!
//! Entry point: [`resolve`] turns what a user types after `--reference`
//! (`spheric-d38`, `stoker`, `stoker:0.2,0.3`, or a path) into a
//! [`ReferenceSet`].
//!
//! ```
//! use wetbed_reference::{DEFAULT_FRONT_THRESHOLD, fit_front_speed, resolve};
//!
//! let set = resolve("spheric-d38", 0.038).unwrap();
//! let first = &set.profiles[0];
//! assert_eq!((first.label.as_str(), first.time, first.len()), ("d38_1", 0.156, 43));
//! // The water: the points in file order, closed down to the bed.
//! assert_eq!(first.polygon().len(), 43 + 2);
//! let fit = fit_front_speed(&set.front_track(DEFAULT_FRONT_THRESHOLD)).unwrap();
//! assert!(fit.speed > 1.0 && fit.speed < 1.3, "{} m/s", fit.speed);
//! ```

#![warn(missing_docs)]

pub mod archive;
pub mod builtin;
pub mod error;
pub mod front;
pub mod profile;
pub mod stoker;

use std::path::PathBuf;

pub use archive::{Verdict, load_paths, verify_bytes, verify_file};
pub use builtin::{SPHERIC_D38, SPHERIC_D38_DEPTH, spheric_d38};
pub use error::ReferenceError;
pub use front::{DEFAULT_FRONT_THRESHOLD, FrontFit, fit_front_speed, front_position};
pub use profile::{Profile, ProfileSource, ReferenceSet};
pub use stoker::Stoker;

/// Tank (reservoir) water depth H of SPHERIC Test 5, m.
pub use wetbed_io::dam_break::TANK_DEPTH;

/// Gate (dam) position x0, m from the upstream tank wall.
pub use wetbed_io::dam_break::TANK_LENGTH as X_GATE;

/// Gravity, m/s^2.
pub use wetbed_io::dam_break::GRAVITY as G;

/// Name of the analytic reference set; `stoker:T1,T2,...` picks the times.
pub const STOKER: &str = "stoker";

/// Largest distance between the samples of a Stoker profile, m. Half a
/// millimetre keeps the chord error of the rarefaction curve below 1e-7 m
/// (h'' = 2 / (9 g t^2) < 1 /m for t > 0.15 s), far under any grid spacing.
pub const STOKER_SAMPLE_SPACING: f64 = 0.5e-3;

/// Depths closer than this are the same depth, m.
const DEPTH_TOLERANCE: f64 = 1e-6;

/// The reference set a spec names, for a run of channel depth `depth` (m).
///
/// `spec` is a built-in name (`spheric-d38`), `stoker` (the Stoker solution
/// for h_l = H = 0.15 m over h_r = `depth`, dam at x0 = 0.38 m, at the
/// SPHERIC times 0.156 ... 0.593 s, sampled over the x window of the d38
/// profiles so its overlap errors are counted over the same region),
/// `stoker:t1,t2,...` (the same at chosen times, s), or a path: a folder
/// of SPHERIC archive files, a file, or files separated by commas.
/// A set measured at another depth than `depth` is refused.
pub fn resolve(spec: &str, depth: f64) -> Result<ReferenceSet, ReferenceError> {
    resolve_spec(spec, Some(depth))
}

/// Like [`resolve`], but without a run: experimental sets keep their own
/// depth, and `stoker` uses `depth` if given, else the shipped profiles'
/// depth 0.038 m.
pub fn resolve_spec(spec: &str, depth: Option<f64>) -> Result<ReferenceSet, ReferenceError> {
    if let Some(times) = stoker_times(spec)? {
        return stoker_set(spec, depth.unwrap_or(SPHERIC_D38_DEPTH), &times);
    }
    let set = if spec == SPHERIC_D38 {
        spheric_d38()
    } else {
        load_paths(spec, &spec_paths(spec)?)?
    };
    match depth {
        Some(depth) if (set.depth - depth).abs() > DEPTH_TOLERANCE => {
            Err(ReferenceError::DepthMismatch {
                name: set.name,
                set_depth: set.depth,
                depth,
            })
        }
        _ => Ok(set),
    }
}

/// The times of a `stoker` or `stoker:t1,t2,...` spec, or `None` for any
/// other spec.
fn stoker_times(spec: &str) -> Result<Option<Vec<f64>>, ReferenceError> {
    if spec == STOKER {
        return Ok(Some(spheric_d38().times()));
    }
    let Some(list) = spec
        .strip_prefix(STOKER)
        .and_then(|rest| rest.strip_prefix(':'))
    else {
        return Ok(None);
    };
    let parse = |(index, item): (usize, &str)| match item.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(ReferenceError::BadTime {
            spec: spec.to_owned(),
            index: index + 1,
            item: item.to_owned(),
        }),
    };
    let times = list
        .split(',')
        .enumerate()
        .map(parse)
        .collect::<Result<Vec<_>, _>>()?;
    // Each time is one profile, in order: a time that does not increase is
    // a typo (the per-time outputs and the mean would count it twice).
    if let Some(k) = (1..times.len()).find(|&k| times[k] <= times[k - 1]) {
        return Err(ReferenceError::TimesOutOfOrder {
            spec: spec.to_owned(),
            index: k + 1,
            item: list.split(',').nth(k).unwrap_or("").to_owned(),
            previous: times[k - 1],
        });
    }
    Ok(Some(times))
}

/// The Stoker solution at `times` as a reference set.
fn stoker_set(name: &str, depth: f64, times: &[f64]) -> Result<ReferenceSet, ReferenceError> {
    let solution = Stoker::new(TANK_DEPTH, depth, G)?;
    let window = spheric_d38().x_window();
    let profiles = times
        .iter()
        .map(|&t| solution.profile(t, X_GATE, window, STOKER_SAMPLE_SPACING))
        .collect();
    Ok(ReferenceSet {
        name: name.to_owned(),
        description: format!(
            "Stoker (1957) shallow-water dam break, h_l = {TANK_DEPTH} m over h_r = {depth} m, \
             dam at x = {X_GATE} m (analytic; no gate, no vertical accelerations)"
        ),
        depth,
        tank_depth: TANK_DEPTH,
        profiles,
    })
}

/// The paths of a path spec: the spec itself if it exists, else its
/// comma-separated parts if they all exist.
fn spec_paths(spec: &str) -> Result<Vec<PathBuf>, ReferenceError> {
    let whole = PathBuf::from(spec);
    if whole.exists() {
        return Ok(vec![whole]);
    }
    let parts: Vec<PathBuf> = spec.split(',').map(PathBuf::from).collect();
    if spec.contains(',') && parts.iter().all(|p| p.exists()) {
        return Ok(parts);
    }
    Err(ReferenceError::UnknownReference {
        spec: spec.to_owned(),
        known: builtin::builtin_names().join(", "),
    })
}

/// One line of the catalogue of built-in references.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CatalogueEntry {
    /// The name to pass to [`resolve`].
    pub name: String,
    /// What it is.
    pub description: String,
    /// Channel depth, m; `None` when it follows the run (Stoker).
    pub depth: Option<f64>,
    /// Tank depth H, m.
    pub tank_depth: f64,
    /// Profile times, s.
    pub times: Vec<f64>,
}

/// The built-in references: the shipped experimental set and the Stoker
/// solution.
pub fn catalogue() -> Vec<CatalogueEntry> {
    let d38 = spheric_d38();
    let stoker = CatalogueEntry {
        name: STOKER.to_owned(),
        description: format!(
            "Stoker (1957) shallow-water dam break over the run's channel depth, h_l = {TANK_DEPTH} m, \
             dam at x = {X_GATE} m; `stoker:T1,T2,...` for other times (s)"
        ),
        depth: None,
        tank_depth: TANK_DEPTH,
        times: d38.times(),
    };
    let experiment = CatalogueEntry {
        name: d38.name.clone(),
        description: d38.description.clone(),
        depth: Some(d38.depth),
        tank_depth: d38.tank_depth,
        times: d38.times(),
    };
    vec![experiment, stoker]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_name_resolves_and_refuses_another_depth() {
        assert_eq!(resolve("spheric-d38", 0.038).unwrap().profiles.len(), 8);
        let err = resolve("spheric-d38", 0.018).unwrap_err().to_string();
        assert_eq!(
            err,
            "reference 'spheric-d38' is for channel depth d = 0.038 m, not d = 0.018 m"
        );
    }

    #[test]
    fn stoker_follows_the_run_depth_at_the_spheric_or_chosen_times() {
        let set = resolve("stoker", 0.018).unwrap();
        assert_eq!(set.depth, 0.018);
        assert_eq!(set.times(), spheric_d38().times());
        assert_eq!(set.x_window(), spheric_d38().x_window());
        let set = resolve("stoker:0.1, 0.25", 0.038).unwrap();
        assert_eq!(set.times(), [0.1, 0.25]);
        assert_eq!(set.profiles[1].label, "stoker@0.25");
        // Far downstream the channel is still at rest.
        assert_eq!(*set.profiles[0].y().last().unwrap(), 0.038);
    }

    #[test]
    fn stoker_fronts_move_at_the_bore_speed_from_the_gate() {
        // The Stoker profiles carry a vertical bore at x0 + S t, so front
        // tracking must find it exactly; the last SPHERIC time (0.593 s)
        // puts the bore past the d38 window (0.38 + 1.1406 * 0.593 = 1.056 m
        // > 1.037 m) and is left out.
        for depth in [0.018, 0.038] {
            let set = resolve(STOKER, depth).unwrap();
            let track = set.front_track(DEFAULT_FRONT_THRESHOLD);
            assert_eq!(track.len(), 7);
            let fit = fit_front_speed(&track).unwrap();
            let bore_speed = Stoker::new(TANK_DEPTH, depth, G).unwrap().bore_speed();
            assert!(
                (fit.speed - bore_speed).abs() < 1e-12,
                "{} vs {bore_speed}",
                fit.speed
            );
            assert!((fit.intercept - X_GATE).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_specs_say_what_was_expected() {
        let err = resolve("stoker:0.1,-2", 0.038).unwrap_err().to_string();
        assert_eq!(
            err,
            "'stoker:0.1,-2': item 2 '-2' is not a positive time in seconds"
        );
        let err = resolve("stoker:0.156,0.281,0.219", 0.038)
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            "'stoker:0.156,0.281,0.219': item 3 '0.219' is not after item 2 (0.281 s): list the times in increasing order"
        );
        assert!(matches!(
            resolve("stoker:0.2,0.2", 0.038),
            Err(ReferenceError::TimesOutOfOrder { index: 2, .. })
        ));
        let err = resolve("spheric-d18", 0.018).unwrap_err().to_string();
        assert!(
            err.starts_with("unknown reference 'spheric-d18': expected one of spheric-d38, stoker"),
            "{err}"
        );
        assert!(
            resolve("stoker", 0.2)
                .unwrap_err()
                .to_string()
                .contains("needs h_l > h_r")
        );
    }

    #[test]
    fn catalogue_lists_the_experiment_and_stoker() {
        let names: Vec<String> = catalogue().into_iter().map(|e| e.name).collect();
        assert_eq!(names, ["spheric-d38", "stoker"]);
    }
}
