//! Will the study fit on its disk? The bytes the cases not yet complete
//! will write (dumps, VTK files, the checkpoint, post-processing outputs),
//! checked against the free space of the output disk before anything
//! starts, with a 10 % margin.
//!
//! The sizes per row and per reference time are measured upper bounds (see
//! each constant); the estimate ignores what a rerun wipes first, so it
//! errs on the safe side.

use crate::StudyError;
use std::path::Path;

use serde_json::Value;
use wetbed_solver::{CaseConfig, Geometry, Simulation};

use super::Selection;
use super::engine::WetbedEngine;
use super::runner::{CaseEngine, plan};
use super::store::{CasePlan, StudyDir};

/// Bytes per particle and dump: the raw width of a dump row (`id` u32 4,
/// `kind` u8 1, eight f64 columns 64). Parquet writes less (measured 49.5 B
/// per row: 63,409 B for the 1,280 particles of d = 38 mm at res 4), so this
/// is an upper bound.
pub const DUMP_ROW_BYTES: u64 = 4 + 1 + 8 * 8;

/// Bytes per particle of a `.vtp` dump (base64 binary arrays: fixed width),
/// measured: 173,692 B for 1,280 particles, header included, is 135.7 B.
pub const VTK_ROW_BYTES: u64 = 136;

/// Bytes per particle of the checkpoint (the solver's format).
pub const CHECKPOINT_ROW_BYTES: u64 = wetbed_solver::cost::CHECKPOINT_BYTES_PER_PARTICLE;

/// Post-processing bytes per reference time at a 1 mm grid: the largest
/// measured (d = 38 mm, res 4, t_exp = 0.593 s: grid 1,747,122 B,
/// streamlines 684,532 B, surface, eta and metrics 27 kB: 2.46 MB), rounded
/// up. The grid and its streamlines scale with the number of grid nodes.
pub const POST_BYTES_PER_TIME_AT_1MM: f64 = 2.5e6;

/// run.json, study-case.json, metrics.json and the like, per case.
const SMALL_FILES_BYTES: u64 = 64 * 1024;

/// Room asked for beyond the estimate, as a fraction of it.
pub const MARGIN: f64 = 0.10;

/// Set to a number of bytes, replaces the free space the disk reports (for
/// tests, and to check a study against another disk's room).
pub const FAKE_FREE_BYTES_ENV: &str = "WETBED_FAKE_FREE_BYTES";

/// What the unfinished cases of a study will write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DiskEstimate {
    /// Cases to run or post-process.
    pub cases: usize,
    /// Dumps, VTK files, checkpoints and run.json, bytes.
    pub run_bytes: u64,
    /// Post-processing outputs, bytes.
    pub post_bytes: u64,
}

impl DiskEstimate {
    /// Everything, bytes.
    pub fn total(&self) -> u64 {
        self.run_bytes + self.post_bytes
    }

    /// The estimate with the [`MARGIN`], bytes.
    pub fn with_margin(&self) -> u64 {
        (self.total() as f64 * (1.0 + MARGIN)).ceil() as u64
    }

    /// One line: `disk: about 12.3 MB for 4 case(s) not yet complete: runs 2.10 MB, post-processing 10.2 MB`.
    pub fn describe(&self) -> String {
        format!(
            "disk: about {} for {}",
            human_bytes(self.total()),
            self.breakdown()
        )
    }

    /// `4 case(s) not yet complete: runs 2.10 MB, post-processing 10.2 MB`.
    fn breakdown(&self) -> String {
        format!(
            "{} case(s) not yet complete: runs {}, post-processing {}",
            self.cases,
            human_bytes(self.run_bytes),
            human_bytes(self.post_bytes)
        )
    }

    /// Adds a case that will be run (and post-processed) or only
    /// post-processed: `particles` (all kinds), and `reference_times`
    /// post-processed on a grid of `grid` m.
    pub fn add(
        &mut self,
        case: &CaseConfig,
        plan: &CasePlan,
        particles: usize,
        reference_times: usize,
        grid: f64,
    ) {
        let (run, post) = match plan {
            CasePlan::Run => (true, true),
            CasePlan::PostOnly => (false, true),
            CasePlan::Done | CasePlan::KnownFailure(_) => return,
        };
        self.cases += 1;
        if run {
            self.run_bytes += run_bytes(case, particles);
        }
        if post {
            self.post_bytes += post_bytes(reference_times, grid);
        }
    }
}

/// Bytes a run of `case` with `particles` particles writes: every dump (and
/// its `.vtp`), the checkpoint when it writes one, the small files.
pub fn run_bytes(case: &CaseConfig, particles: usize) -> u64 {
    let dumps = wetbed_solver::run::dump_times(case).len() as u64;
    let vtk = if case.vtk { VTK_ROW_BYTES } else { 0 };
    let checkpoint = if case.checkpoint_every > 0.0 {
        CHECKPOINT_ROW_BYTES
    } else {
        0
    };
    let n = particles as u64;
    dumps * n * (DUMP_ROW_BYTES + vtk) + n * checkpoint + SMALL_FILES_BYTES
}

/// Bytes the post-processing of `reference_times` times on a `grid` m grid
/// writes: [`POST_BYTES_PER_TIME_AT_1MM`] scaled by the node count.
pub fn post_bytes(reference_times: usize, grid: f64) -> u64 {
    let nodes_per_1mm_node = (1e-3 / grid).powi(2);
    (reference_times as f64 * POST_BYTES_PER_TIME_AT_1MM * nodes_per_1mm_node).ceil() as u64
}

/// Particles of a case, wall particles included (the solver's own set-up).
pub fn particles(case: &CaseConfig) -> Result<usize, String> {
    Simulation::new(case, &Geometry::of_case(case))
        .map(|sim| sim.particles().len())
        .map_err(|e| e.to_string())
}

/// Free bytes for an unprivileged writer on the disk that holds `dir` (its
/// nearest existing ancestor when it does not exist yet), or the value of
/// [`FAKE_FREE_BYTES_ENV`] when set.
pub fn free_bytes(dir: &Path) -> Result<u64, String> {
    if let Ok(text) = std::env::var(FAKE_FREE_BYTES_ENV) {
        return text.trim().parse().map_err(|_| {
            format!("{FAKE_FREE_BYTES_ENV} = {text:?}: expected a whole number of bytes")
        });
    }
    let existing = dir
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .unwrap_or(Path::new("."));
    let stat = rustix::fs::statvfs(existing)
        .map_err(|e| format!("cannot read the free space of {}: {e}", existing.display()))?;
    Ok(stat.f_bavail.saturating_mul(stat.f_frsize))
}

/// Refuses (with the estimate) when the disk of `dir` has less room than
/// the estimate plus the margin.
pub fn ensure_room(dir: &Path, estimate: &DiskEstimate) -> Result<(), String> {
    let free = free_bytes(dir)?;
    let need = estimate.with_margin();
    if free >= need {
        return Ok(());
    }
    Err(format!(
        "{}: not enough free disk space: the study needs about {} ({}) plus a {:.0} % margin, {} in all, and the disk has {} free; free some space or narrow the study with --filter or --shard",
        dir.display(),
        human_bytes(estimate.total()),
        estimate.breakdown(),
        MARGIN * 100.0,
        human_bytes(need),
        human_bytes(free)
    ))
}

/// The estimate for the cases of `selection` that `study` has not
/// completed (all of them without a study directory).
pub fn estimate_study(
    study: Option<&StudyDir>,
    selection: &Selection,
    engine: &dyn CaseEngine,
    retry_failed: bool,
) -> crate::Result<DiskEstimate> {
    let grid = selection
        .post
        .grid
        .unwrap_or(wetbed_postproc::PostOptions::default().grid);
    let mut times_by_depth: Vec<(f64, usize)> = Vec::new();
    let mut estimate = DiskEstimate::default();
    for case in &selection.cases {
        let todo = match study {
            Some(study) => plan(study, case, engine, retry_failed)?.plan,
            None => CasePlan::Run,
        };
        if matches!(todo, CasePlan::Done | CasePlan::KnownFailure(_)) {
            continue;
        }
        let mut config: CaseConfig = serde_json::from_value(Value::Object(case.params.clone()))
            .map_err(|e| StudyError::internal(format!("case {}: {e}", case.id)))?;
        config.checkpoint_every = selection.checkpoints.interval(&config);
        let times = match times_by_depth.iter().find(|(d, _)| *d == config.depth) {
            Some(&(_, n)) => n,
            None => {
                let n = wetbed_reference::resolve(&selection.post.reference, config.depth)
                    .map_err(|e| {
                        StudyError::internal(format!(
                            "--reference {}: {e}",
                            selection.post.reference
                        ))
                    })?
                    .times()
                    .len();
                times_by_depth.push((config.depth, n));
                n
            }
        };
        let particles = match todo {
            CasePlan::Run => particles(&config)
                .map_err(|e| StudyError::internal(format!("case {}: {e}", case.id)))?,
            _ => 0,
        };
        estimate.add(&config, &todo, particles, times, grid);
    }
    Ok(estimate)
}

/// The `--dry-run` line: the estimate for what is not complete in `out`
/// (everything without `--out`), and the room on its disk.
pub fn dry_run_line(selection: &Selection, out: Option<&Path>) -> crate::Result<String> {
    let engine = WetbedEngine::new(
        selection.post.clone(),
        selection.checkpoints,
        &selection.matrix,
    )
    .map_err(StudyError::input)?;
    let study = out.map(StudyDir::new);
    let estimate = estimate_study(study.as_ref(), selection, &engine, false)?;
    let mut line = estimate.describe();
    if let Some(dir) = out {
        let free = free_bytes(dir).map_err(StudyError::input)?;
        line += &format!(
            "; {} has {} free, {} needed with the {:.0} % margin",
            dir.display(),
            human_bytes(free),
            human_bytes(estimate.with_margin()),
            MARGIN * 100.0
        );
    }
    Ok(line + "\n")
}

/// Bytes in decimal units with three significant digits (`2.46 MB`).
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "kB", "MB", "GB", "TB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    match unit {
        0 => format!("{bytes} B"),
        _ if value < 10.0 => format!("{value:.2} {}", UNITS[unit]),
        _ if value < 100.0 => format!("{value:.1} {}", UNITS[unit]),
        _ => format!("{value:.0} {}", UNITS[unit]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three dumps (t = 0, 0.05, 0.1) of 1,000 particles at 69 B, plus the
    /// 64 KiB of small files: 3 x 1000 x 69 + 65,536 = 272,536 B; with VTK
    /// (136 B) and a checkpoint (133 B) 3 x 1000 x 205 + 133,000 + 65,536 =
    /// 813,536 B.
    #[test]
    fn run_bytes_by_hand() {
        let case = CaseConfig {
            t_end: 0.1,
            dump_every: 0.05,
            ..CaseConfig::default()
        };
        assert_eq!(run_bytes(&case, 1000), 272_536);
        let case = CaseConfig {
            vtk: true,
            checkpoint_every: 0.01,
            ..case
        };
        assert_eq!(run_bytes(&case, 1000), 813_536);
    }

    /// 8 times at 1 mm: 8 x 2.5 MB = 20 MB; at 2 mm a quarter of the nodes: 5 MB.
    #[test]
    fn post_bytes_scale_with_the_grid_nodes() {
        assert_eq!(post_bytes(8, 1e-3), 20_000_000);
        assert_eq!(post_bytes(8, 2e-3), 5_000_000);
    }

    #[test]
    fn finished_cases_need_nothing_and_post_only_needs_post() {
        let case = CaseConfig::default();
        let mut e = DiskEstimate::default();
        e.add(&case, &CasePlan::Done, 1000, 8, 1e-3);
        e.add(&case, &CasePlan::KnownFailure("x".into()), 1000, 8, 1e-3);
        assert_eq!(e, DiskEstimate::default());
        e.add(&case, &CasePlan::PostOnly, 1000, 8, 1e-3);
        assert_eq!((e.cases, e.run_bytes, e.post_bytes), (1, 0, 20_000_000));
        // 10 % margin: 22 MB.
        assert_eq!(e.with_margin(), 22_000_000);
    }

    #[test]
    fn human_bytes_keeps_three_digits() {
        assert_eq!(human_bytes(999), "999 B");
        assert_eq!(human_bytes(2_460_000), "2.46 MB");
        assert_eq!(human_bytes(12_345_678), "12.3 MB");
        assert_eq!(human_bytes(123_456_789_000), "123 GB");
    }

    #[test]
    fn the_real_disk_reports_some_free_space() {
        let dir = tempfile::tempdir().unwrap();
        assert!(free_bytes(&dir.path().join("not/yet/there")).unwrap() > 0);
    }
}
