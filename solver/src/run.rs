//! `run_case`: a case from t = 0 to t_end, with its dumps and run.json.

use std::path::Path;
use std::time::Instant;

use crate::config::CaseConfig;
use crate::counters::Counters;
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::output::dump::write_parquet;
use crate::output::manifest::{
    DumpEntry, FORMAT_VERSION, ParticleCounts, ProbeEntry, RunManifest, RunStatus, write_manifest,
};
use crate::output::vtk::write_vtp;
use crate::output::{DumpSnapshot, TEMPORARY_PREFIX};
use crate::particles::kind;
use crate::probe::{Probe, probe_point};
use crate::simulation::Simulation;
use wetbed_io::run_json::dump_file;

/// Where a run is, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time, s.
    pub time: f64,
    /// End time, s.
    pub t_end: f64,
    /// Steps taken.
    pub steps: u64,
    /// Mean steps per wall-clock second so far.
    pub steps_per_s: f64,
    /// Wall-clock time so far, s.
    pub wall_time_s: f64,
}

/// Receives progress about ten times a second and after every dump.
pub trait ProgressSink {
    /// Called with the current progress.
    fn update(&mut self, progress: &Progress);
}

/// A sink that ignores progress.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl ProgressSink for NoProgress {
    fn update(&mut self, _progress: &Progress) {}
}

/// What a finished run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Particle counts.
    pub particles: ParticleCounts,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time, s.
    pub wall_time_s: f64,
    /// The dumps written, with their exact times.
    pub dumps: Vec<DumpEntry>,
    /// Stage timers and counts of the simulation (of this process only, on
    /// resume), with the output's time (`output_s`).
    pub counters: Counters,
}

/// Interval between progress updates, s of wall time.
const PROGRESS_INTERVAL_S: f64 = 0.1;

pub use crate::simulation::checkpoint::{CHECKPOINT_FILE, Checkpoint};

/// Runs the dam-break case of `case` and writes `out_dir/run.json` and
/// `out_dir/dumps/<index:05>.parquet` (and `.vtp` when `case.vtk`). The run
/// starts from scratch (no resume). run.json is rewritten atomically after
/// every dump; on a blow-up it is left with status `failed` and the
/// failure, the dumps written so far are kept, and the error is returned.
/// With `case.checkpoint_every > 0`, `out_dir/checkpoint` is replaced every
/// that many simulated seconds (see [`resume_run`]); it is removed when the
/// run finishes.
pub fn run_case(
    case: &CaseConfig,
    out_dir: &Path,
    progress: &mut dyn ProgressSink,
) -> Result<RunSummary, SolverError> {
    case.validate().map_err(SolverError::Unsupported)?;
    let sim = Simulation::new(case, &Geometry::of_case(case))?;
    drive(case, sim, 0, 0.0, out_dir, progress)
}

/// Continues the run in `out_dir` from its checkpoint (`out_dir/checkpoint`,
/// written by a run with `checkpoint_every > 0`). The dumps and run.json's
/// dump list come out bit for bit those of an uninterrupted run; dumps the
/// killed run wrote after the checkpoint are written again, identically.
/// A missing, corrupted or foreign checkpoint is a [`SolverError::Case`]
/// naming the file.
pub fn resume_run(
    out_dir: &Path,
    progress: &mut dyn ProgressSink,
) -> Result<RunSummary, SolverError> {
    let path = out_dir.join(CHECKPOINT_FILE);
    let checkpoint = Checkpoint::read(&path)?;
    let case = &checkpoint.case;
    let sim = checkpoint.restore(&Geometry::of_case(case), &path)?;
    if checkpoint.dumps_written > dump_times(case).len() {
        return Err(SolverError::Case {
            path: path.display().to_string(),
            message: format!(
                "it counts {} dumps written, the case has only {}",
                checkpoint.dumps_written,
                dump_times(case).len()
            ),
        });
    }
    drive(
        case,
        sim,
        checkpoint.dumps_written,
        checkpoint.wall_time_s,
        out_dir,
        progress,
    )
}

/// The run loop from the state `sim`, which has written the first
/// `dumps_written` dumps of the case in `wall_before` seconds.
fn drive(
    case: &CaseConfig,
    mut sim: Simulation,
    dumps_written: usize,
    wall_before: f64,
    out_dir: &Path,
    progress: &mut dyn ProgressSink,
) -> Result<RunSummary, SolverError> {
    let dump_dir = out_dir.join(wetbed_io::layout::DUMPS_DIR);
    std::fs::create_dir_all(&dump_dir).map_err(|e| SolverError::output(&dump_dir, e))?;
    for dir in [out_dir, &dump_dir] {
        remove_temporaries(dir)?;
    }
    let times = dump_times(case);
    let mut manifest = new_manifest(case, &sim);
    manifest.dumps = (0..dumps_written)
        .map(|index| DumpEntry::numbered(index, times[index]))
        .collect();
    manifest.steps = sim.steps();
    manifest.wall_time_s = wall_before;
    let start = Instant::now();
    let wall = || wall_before + start.elapsed().as_secs_f64();
    let mut checkpoints = Checkpoints::new(case, sim.time(), out_dir);
    let mut probe = start_probe(case, &sim, out_dir)?;
    let mut last_report = start;
    // Wall time of the output (probe samples, dumps, run.json, checkpoints), s.
    let output_s = std::cell::Cell::new(0.0);
    let timed = |f: &mut dyn FnMut() -> Result<(), SolverError>| {
        let now = Instant::now();
        let result = f();
        output_s.set(output_s.get() + now.elapsed().as_secs_f64());
        result
    };
    let report = |sim: &Simulation, progress: &mut dyn ProgressSink| {
        let wall = wall();
        progress.update(&Progress {
            time: sim.time(),
            t_end: case.t_end,
            steps: sim.steps(),
            steps_per_s: if wall > 0.0 {
                sim.steps() as f64 / wall
            } else {
                0.0
            },
            wall_time_s: wall,
        });
    };

    for (index, &target) in times.iter().enumerate().skip(dumps_written) {
        let stepped = step_to(&mut sim, target, &mut last_report, &mut |s, due| {
            if due {
                report(s, progress);
            }
            timed(&mut || {
                if let Some(p) = probe.as_mut() {
                    p.sample_if_due(s);
                }
                if checkpoints.due(s) {
                    // The probe record first: a resumed run takes back its
                    // samples up to the checkpoint's time, so the record must
                    // never be older than the checkpoint (a kill between the
                    // two writes would lose samples).
                    write_probe(probe.as_ref(), out_dir)?;
                    checkpoints.write(s, index, wall())?;
                }
                Ok(())
            })
        });
        if let Err(err) = stepped {
            write_probe(probe.as_ref(), out_dir)?;
            manifest.status = RunStatus::Failed;
            manifest.failure = Some(err.to_string());
            manifest.steps = sim.steps();
            manifest.wall_time_s = wall();
            write_manifest(&manifest, out_dir)?;
            return Err(err);
        }
        timed(&mut || {
            let entry = DumpEntry::numbered(index, sim.time());
            let snapshot = DumpSnapshot::of(&sim);
            write_parquet(&out_dir.join(&entry.file), &snapshot)?;
            if case.vtk {
                write_vtp(&out_dir.join(dump_file(index, "vtp")), &snapshot)?;
            }
            write_probe(probe.as_ref(), out_dir)?;
            manifest.dumps.push(entry);
            manifest.steps = sim.steps();
            manifest.wall_time_s = wall();
            write_manifest(&manifest, out_dir)
        })?;
        report(&sim, progress);
    }
    manifest.status = RunStatus::Finished;
    manifest.wall_time_s = wall();
    write_manifest(&manifest, out_dir)?;
    checkpoints.remove()?;
    Ok(RunSummary {
        particles: manifest.particles,
        steps: manifest.steps,
        wall_time_s: manifest.wall_time_s,
        dumps: manifest.dumps,
        counters: Counters {
            output_s: output_s.get(),
            ..*sim.counters()
        },
    })
}

/// Removes the temporary files of atomic writes ([`TEMPORARY_PREFIX`]) that
/// a killed run left in `dir`: one run writes a run directory at a time, so
/// none of them is being written now.
fn remove_temporaries(dir: &Path) -> Result<(), SolverError> {
    let entries = std::fs::read_dir(dir).map_err(|e| SolverError::output(dir, e))?;
    for entry in entries.flatten() {
        let stale = entry
            .file_name()
            .to_string_lossy()
            .starts_with(TEMPORARY_PREFIX)
            && entry.file_type().is_ok_and(|t| t.is_file());
        if stale {
            std::fs::remove_file(entry.path())
                .map_err(|e| SolverError::output(&entry.path(), e))?;
        }
    }
    Ok(())
}

/// run.json of a case at its start: no dumps yet, status running.
fn new_manifest(case: &CaseConfig, sim: &Simulation) -> RunManifest {
    let p = sim.particles();
    RunManifest {
        format_version: FORMAT_VERSION,
        wetbed_version: env!("CARGO_PKG_VERSION").to_string(),
        case: case.clone(),
        d0: Some(sim.d0()),
        h0: Some(sim.h0()),
        particles: ParticleCounts {
            fluid: p.count(kind::FLUID),
            wall: p.count(kind::WALL),
            gate: p.count(kind::GATE),
        },
        walls: sim.walls().fixed_walls().to_vec(),
        gate: sim.walls().gate().copied(),
        dumps: Vec::new(),
        status: RunStatus::Running,
        failure: None,
        steps: 0,
        wall_time_s: 0.0,
        probe: (case.probe_every > 0.0).then(|| {
            let [x, y] = probe_point(case);
            ProbeEntry {
                file: wetbed_io::layout::PROBE_CSV.into(),
                x,
                y,
                every: case.probe_every,
            }
        }),
    }
}

/// The probe of a case (none when `probe_every` is 0), sampled at the
/// simulation's current state: at t = 0 that is the first sample; a resumed
/// run first takes back the samples of `out_dir/probe.csv` up to its time
/// (written with every checkpoint), so its record is the uninterrupted one.
fn start_probe(
    case: &CaseConfig,
    sim: &Simulation,
    out_dir: &Path,
) -> Result<Option<Probe>, SolverError> {
    if case.probe_every <= 0.0 {
        return Ok(None);
    }
    let mut probe = Probe::new(probe_point(case), case.probe_every);
    let path = wetbed_io::layout::probe_csv(out_dir);
    if sim.time() > 0.0 && path.is_file() {
        probe.read_samples_until(&path, sim.time())?;
    }
    probe.sample_if_due(sim);
    Ok(Some(probe))
}

/// Writes the probe record (if any) to `out_dir/probe.csv`, atomically.
fn write_probe(probe: Option<&Probe>, out_dir: &Path) -> Result<(), SolverError> {
    probe.map_or(Ok(()), |p| {
        p.write_csv(&wetbed_io::layout::probe_csv(out_dir))
    })
}

/// When the next checkpoint is due, and where it goes.
struct Checkpoints<'a> {
    case: &'a CaseConfig,
    path: std::path::PathBuf,
    /// Simulated time of the next checkpoint, s (infinite when off).
    next: f64,
}

impl<'a> Checkpoints<'a> {
    /// The schedule of a run at simulated time `time`: every
    /// `case.checkpoint_every` seconds, on the multiples of it (so a resumed
    /// run checkpoints at the same times as an uninterrupted one).
    fn new(case: &'a CaseConfig, time: f64, out_dir: &Path) -> Self {
        let mut schedule = Checkpoints {
            case,
            path: out_dir.join(CHECKPOINT_FILE),
            next: f64::INFINITY,
        };
        schedule.plan_after(time);
        schedule
    }

    /// The first multiple of the interval after `time`.
    fn plan_after(&mut self, time: f64) {
        let every = self.case.checkpoint_every;
        if every > 0.0 {
            self.next = ((time / every).floor() + 1.0) * every;
        }
    }

    /// True when a checkpoint is due after the step that reached `sim`'s time.
    fn due(&self, sim: &Simulation) -> bool {
        sim.time() >= self.next
    }

    /// Writes the checkpoint of `sim` and plans the next one;
    /// `pending_dump` is the number of the dump the run is stepping towards.
    fn write(
        &mut self,
        sim: &Simulation,
        pending_dump: usize,
        wall_time_s: f64,
    ) -> Result<(), SolverError> {
        sim.checkpoint(self.case, pending_dump, wall_time_s)
            .write(&self.path)?;
        self.plan_after(sim.time());
        Ok(())
    }

    /// Removes the checkpoint of a finished run (nothing is left to resume).
    fn remove(&self) -> Result<(), SolverError> {
        match std::fs::remove_file(&self.path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(SolverError::output(&self.path, e))
            }
            _ => Ok(()),
        }
    }
}

/// Steps to `target`, calling `report` at most every [`PROGRESS_INTERVAL_S`]
/// and `after_step` after every step.
fn step_to(
    sim: &mut Simulation,
    target: f64,
    last_report: &mut Instant,
    after_step: &mut dyn FnMut(&Simulation, bool) -> Result<(), SolverError>,
) -> Result<(), SolverError> {
    while sim.time() < target {
        let landed = sim.step(target)?;
        let due = last_report.elapsed().as_secs_f64() >= PROGRESS_INTERVAL_S;
        if due {
            *last_report = Instant::now();
        }
        after_step(sim, due)?;
        if landed {
            break;
        }
    }
    Ok(())
}

/// Two dump times closer than this are one dump, s.
const SAME_TIME: f64 = 1e-9;

/// The dump times of a case, ascending: t = 0, every `dump_every` (when > 0),
/// every `at` time and t_end. The `at` times and t_end are kept exactly as
/// given; a regular time within 1e-9 s of one of them is merged into it.
pub fn dump_times(case: &CaseConfig) -> Vec<f64> {
    let mut times: Vec<f64> = case.at.iter().copied().chain([0.0, case.t_end]).collect();
    if case.dump_every > 0.0 {
        let count = (case.t_end / case.dump_every + SAME_TIME).floor() as usize;
        for k in 1..=count {
            // Rounded to 1e-12 s so that 3 x 0.05 is listed as 0.15.
            let t = (k as f64 * case.dump_every * 1e12).round() / 1e12;
            if times.iter().all(|&u| (u - t).abs() > SAME_TIME) {
                times.push(t);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() <= SAME_TIME);
    times
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dump_times_merge_regular_and_exact() {
        let case = CaseConfig {
            t_end: 0.3,
            dump_every: 0.1,
            at: vec![0.2, 0.113],
            ..CaseConfig::default()
        };
        assert_eq!(dump_times(&case), vec![0.0, 0.1, 0.113, 0.2, 0.3]);
        let case = CaseConfig {
            dump_every: 0.0,
            ..case
        };
        assert_eq!(dump_times(&case), vec![0.0, 0.113, 0.2, 0.3]);
    }
}
