//! The metric's own floor (docs/metric.md §5.9): the reference's water region sampled
//! as particles on a d0 lattice and post-processed against the same
//! reference, through the same stages as any dump.
//!
//! A perfect simulation at spacing d0 could do no better than this: what
//! it scores is the instrument's share of every error at that d0 (the
//! particles stand for d0 x d0 squares, so a smooth surface is sampled as
//! a staircase, and the free surface the stages draw through them is a
//! model of that staircase).

use crate::output;
use crate::overlap::point_in_polygon;
use crate::stages::{SurfaceParams, process_snapshot};
use crate::{GridSpec, PostError, Segment, Snapshot, Walls, grid_window, overlap_error};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use wetbed_reference::{Profile, ReferenceSet};

/// How far the sampled water runs on beyond the profile's x window, in
/// particle spacings: far enough that the region's cut ends lie outside
/// the window the error is counted in, whatever the ARC radius.
const RUN_ON_D0: f64 = 4.0;

/// The floor of one reference at one particle spacing (`metrics.json`
/// `floor`, `wetbed calibrate`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Floor {
    /// Particle spacing of the lattice, m.
    pub d0: f64,
    /// Random displacement of each particle, per axis, in units of d0
    /// (uniform in [-jitter, jitter] d0; 0 for the plain lattice).
    pub jitter: f64,
    /// Seed of the jitter (ChaCha8; profile k uses seed + k).
    pub seed: u64,
    /// Mean of the per-time floors, a fraction.
    pub mean_error: f64,
    /// The floor at each reference time, in the reference's order.
    pub per_time: Vec<f64>,
    /// The sampling limit of the plain lattice (jitter 0): the error of the
    /// union of the particles' d0 x d0 cells, a staircase, on the same grid;
    /// a surface smoother than a staircase can beat it. `None` when jittered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub staircase: Option<Staircase>,
}

/// The error of the particles' cells themselves (the sampling limit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Staircase {
    /// Mean over the reference times, a fraction.
    pub mean_error: f64,
    /// Per reference time.
    pub per_time: Vec<f64>,
}

/// The reference's water at one profile time as particles: the points
/// ((i + 1/2) d0, (j + 1/2) d0) of the lattice the solver lays out (from
/// the tank wall and the bed) that lie in the profile's water, the
/// [`Profile::polygon`] by the even-odd rule, continued level beyond the
/// profile's x window for [`RUN_ON_D0`] spacings (so the cut ends stay
/// outside the window), each moved by `jitter` x d0 at most per axis.
pub fn reference_particles(profile: &Profile, d0: f64, jitter: f64, seed: u64) -> Snapshot {
    let polygon = profile.polygon();
    let (x_lo, x_hi) = profile.x_window();
    // Upstream of the window the water stands at the first point's height,
    // downstream at the furthest point's, where the polygon meets the bed.
    let upstream_level = profile.y()[0];
    let downstream_level = profile.furthest_downstream_point()[1];
    let wet = |x: f64, y: f64| {
        if x < x_lo {
            y < upstream_level
        } else if x > x_hi {
            y < downstream_level
        } else {
            point_in_polygon(&polygon, x, y)
        }
    };
    let margin = RUN_ON_D0 * d0;
    // Columns whose centres lie within the run-on range.
    let i0 = ((x_lo - margin) / d0 - 0.5).ceil().max(0.0) as i64;
    let i1 = ((x_hi + margin) / d0 - 0.5).floor() as i64;
    let top = profile.y_max().max(0.0);
    let j1 = (top / d0).ceil() as i64;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..=j1 {
        for i in i0..=i1 {
            let (px, py) = ((i as f64 + 0.5) * d0, (j as f64 + 0.5) * d0);
            if wet(px, py) {
                let (dx, dy) = if jitter > 0.0 {
                    let a = jitter * d0;
                    (rng.random_range(-a..=a), rng.random_range(-a..=a))
                } else {
                    (0.0, 0.0)
                };
                x.push(px + dx);
                y.push(py + dy);
            }
        }
    }
    Snapshot::at_rest(profile.time, x, y)
}

/// The bed under the sampled water of `reference`, m: the only wall the
/// floor's particles meet.
pub fn floor_walls(reference: &ReferenceSet, d0: f64) -> Walls {
    let (x_lo, x_hi) = reference.x_window();
    let margin = (RUN_ON_D0 + 2.0) * d0;
    Walls {
        segments: vec![Segment {
            a: [(x_lo - margin).max(0.0), 0.0],
            b: [x_hi + margin, 0.0],
        }],
    }
}

/// The floor of `reference` at particle spacing `d0` (m): every profile's
/// water as particles ([`reference_particles`], `jitter` in d0, `seed`),
/// through [`process_snapshot`] with `params` onto `spec`, and its overlap
/// error against the same profile. `spec` should be the grid of the post
/// whose floor this is (the count depends on it); `None` takes the grid a
/// post of these particles would take ([`crate::grid_window`] at spacing
/// `grid`, m).
pub fn reference_floor(
    reference: &ReferenceSet,
    sampling: FloorSampling,
    params: SurfaceParams,
    spec: Option<&GridSpec>,
    grid: f64,
) -> Result<Floor, PostError> {
    let FloorSampling { d0, jitter, seed } = sampling;
    if !(d0 > 0.0 && d0.is_finite() && (0.0..0.5).contains(&jitter)) {
        return Err(PostError::Invalid(format!(
            "the floor needs a particle spacing > 0 m and a jitter in [0, 0.5) d0, got d0 = {d0} m, jitter = {jitter}"
        )));
    }
    let walls = floor_walls(reference, d0);
    let snaps = sampling.particles(reference);
    let own;
    let spec = match spec {
        Some(spec) => spec,
        None => {
            let top = snaps
                .iter()
                .flat_map(|s| s.y.iter().copied())
                .fold(0.0, f64::max);
            own = GridSpec::from_window(grid_window(reference, top, params.radius, grid), grid)?;
            &own
        }
    };
    let staircase = (jitter == 0.0)
        .then(|| staircase_errors(reference, &snaps, d0, spec))
        .transpose()?;
    let per_time = reference
        .profiles
        .par_iter()
        .zip(&snaps)
        .map(|(profile, snap)| {
            let post = process_snapshot(snap, &walls, params, spec, false)?;
            Ok(overlap_error(
                spec,
                &post.grid.fluid,
                &profile.polygon(),
                profile.x_window(),
            )?
            .error)
        })
        .collect::<Result<Vec<f64>, PostError>>()?;
    let mean_error = per_time.iter().sum::<f64>() / per_time.len() as f64;
    Ok(Floor {
        d0,
        jitter,
        seed,
        mean_error,
        per_time,
        staircase,
    })
}

/// The overlap error, per profile, of the union of the lattice particles'
/// cells ((i + 1/2) d0, (j + 1/2) d0 stands for [i d0, (i + 1) d0) x
/// [j d0, (j + 1) d0)) on `spec`.
fn staircase_errors(
    reference: &ReferenceSet,
    snaps: &[Snapshot],
    d0: f64,
    spec: &GridSpec,
) -> Result<Staircase, PostError> {
    let cell = |v: f64| (v / d0).floor() as i64;
    let per_time = reference
        .profiles
        .iter()
        .zip(snaps)
        .map(|(profile, snap)| {
            let cells: std::collections::HashSet<(i64, i64)> = snap
                .x
                .iter()
                .zip(&snap.y)
                .map(|(&x, &y)| (cell(x), cell(y)))
                .collect();
            let fluid: Vec<bool> = (0..spec.len())
                .map(|n| cells.contains(&(cell(spec.x(n % spec.nx)), cell(spec.y(n / spec.nx)))))
                .collect();
            Ok(overlap_error(spec, &fluid, &profile.polygon(), profile.x_window())?.error)
        })
        .collect::<Result<Vec<f64>, PostError>>()?;
    Ok(Staircase {
        mean_error: per_time.iter().sum::<f64>() / per_time.len() as f64,
        per_time,
    })
}

/// How the reference's water is sampled as particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorSampling {
    /// Particle spacing, m.
    pub d0: f64,
    /// Largest displacement per axis, in units of d0.
    pub jitter: f64,
    /// Seed of the displacements (profile k uses seed + k).
    pub seed: u64,
}

impl FloorSampling {
    /// The plain lattice at spacing `d0` (m).
    pub fn lattice(d0: f64) -> Self {
        FloorSampling {
            d0,
            jitter: 0.0,
            seed: 0,
        }
    }

    /// Every profile's water as particles, in the reference's order.
    pub fn particles(&self, reference: &ReferenceSet) -> Vec<Snapshot> {
        reference
            .profiles
            .iter()
            .enumerate()
            .map(|(k, p)| {
                reference_particles(p, self.d0, self.jitter, self.seed.wrapping_add(k as u64))
            })
            .collect()
    }
}

/// Writes the sampled water of every profile as a foreign CSV dump
/// (`water_KK.csv`, columns `x,y,vx,vy,p,rho`, at rest) into `dir`, with
/// `times.txt` giving each the time `t_exp - shift` (s), so that
/// `wetbed post DIR --format csv --times DIR/times.txt --shift SHIFT`
/// scores the same particles by the route any foreign dump takes.
pub fn write_floor_dumps(
    dir: &Path,
    reference: &ReferenceSet,
    sampling: FloorSampling,
    shift: f64,
) -> Result<(), PostError> {
    std::fs::create_dir_all(dir).map_err(|e| PostError::io(dir, e))?;
    let mut times = String::new();
    for (k, (snap, profile)) in sampling
        .particles(reference)
        .iter()
        .zip(&reference.profiles)
        .enumerate()
    {
        let name = format!("water_{k:02}.csv");
        let mut text = String::from("x,y,vx,vy,p,rho\n");
        for (x, y) in snap.x.iter().zip(&snap.y) {
            text.push_str(&format!("{x},{y},0,0,0,1000\n"));
        }
        output::write_text(&dir.join(&name), &text)?;
        times.push_str(&format!("{name} {:.9}\n", profile.time - shift));
    }
    output::write_text(&dir.join("times.txt"), &times)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_reference::ProfileSource;

    /// A level profile 0.1 m to 0.3 m at height 0.05 m, d0 = 0.01 m: the
    /// lattice rows at 0.005 .. 0.045 (5 rows) from x = 0.065 to 0.335
    /// (4 spacings of run-on each side: 28 columns), 140 particles.
    #[test]
    fn a_level_profile_is_sampled_with_its_run_on() {
        let profile = Profile::new(
            "level".into(),
            0.2,
            vec![0.1, 0.3],
            vec![0.05, 0.05],
            ProfileSource::Stoker,
        );
        let snap = reference_particles(&profile, 0.01, 0.0, 1);
        assert_eq!(snap.len(), 28 * 5);
        let min_x = snap.x.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((min_x - 0.065).abs() < 1e-12, "{min_x}");
        let jittered = reference_particles(&profile, 0.01, 0.2, 1);
        assert_eq!(jittered.len(), snap.len());
        let moved = jittered
            .x
            .iter()
            .zip(&snap.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(moved > 0.0 && moved <= 0.002 + 1e-15);
    }
}
