//! The solver benchmarks: the pair rate of the res-10 case for a fixed
//! number of steps ([`bench`], `wetbed bench solver`), and the time to
//! solution of whole cases to a short end time, output included
//! ([`bench_case`], `wetbed bench case`).

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use crate::config::{CaseConfig, EosKind, IntegratorKind, Preset, WallKind};
use crate::counters::Counters;
use crate::error::SolverError;
use crate::geometry::Geometry;
use crate::run::{NoProgress, run_case};
use crate::simulation::Simulation;

/// What to measure.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// The case (default: depth 0.018 m, res 10, the paper's Gruneisen with c0 = 1484).
    pub case: CaseConfig,
    /// Steps not timed (first sort, caches).
    pub warmup_steps: u64,
    /// Steps timed.
    pub steps: u64,
    /// Rayon threads.
    pub threads: usize,
    /// A neighbour-list rebuild (cell sort and list) is forced every this
    /// many timed steps. The bench starts at rest, where the list would
    /// never go stale; in the flowing dam break at the physical c0 and CFL
    /// 0.3 a particle at 2 m/s moves 0.3 h v / c0 = 5e-4 d0 per step, so
    /// the skin of 0.24 d0 lasts about 245 steps: 100 overstates the cost.
    pub rebuild_every: u64,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            case: CaseConfig {
                res: 10,
                ..CaseConfig::default()
            },
            warmup_steps: 5,
            steps: 200,
            threads: 1,
            rebuild_every: 100,
        }
    }
}

/// The figures of one benchmark run.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Rayon threads used.
    pub threads: usize,
    /// Particles.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Wall time of the timed steps, s.
    pub wall_s: f64,
    /// Steps per second.
    pub steps_per_s: f64,
    /// Ordered pair interactions (i, j) with r_ij < 2h per second of wall
    /// time, counted once per step (the momentum pass, where (i, j) and
    /// (j, i) count as two though their shared part is computed once; the
    /// continuity pass over the same pairs is not counted again).
    pub pairs_per_s: f64,
    /// Mean neighbours per particle (ordered pairs / particles / evaluations).
    pub neighbours_mean: f64,
    /// CPU time (user + system, all threads) of the timed steps, s, from
    /// /proc/self/stat (Linux; 10 ms resolution); `None` elsewhere. On a
    /// shared machine wall time includes waiting for a core, CPU time does not.
    pub cpu_s: Option<f64>,
    /// Ordered pairs per CPU second (pairs / cpu_s): the loaded-machine figure.
    pub pairs_per_cpu_s: Option<f64>,
    /// Stage timers and counts of the timed steps.
    pub counters: Counters,
}

/// Linux USER_HZ: the unit of utime and stime in /proc/self/stat.
const USER_HZ: f64 = 100.0;

/// User + system CPU time of this process so far, s (Linux only).
fn process_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are
    // fields 14 and 15 of the line, i.e. 12 and 13 after ") ".
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / USER_HZ)
}

/// A rayon pool of `threads` threads.
fn pool(threads: usize) -> Result<rayon::ThreadPool, SolverError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SolverError::Unsupported(format!("cannot start {threads} threads: {e}")))
}

/// Runs the benchmark on its own rayon pool of `threads` threads.
pub fn bench(config: &BenchConfig) -> Result<BenchReport, SolverError> {
    pool(config.threads)?.install(|| {
        let mut sim = Simulation::new(&config.case, &Geometry::of_case(&config.case))?;
        for _ in 0..config.warmup_steps {
            sim.step(f64::INFINITY)?;
        }
        let before = *sim.counters();
        let cpu_before = process_cpu_s();
        let start = Instant::now();
        for step in 0..config.steps {
            if step % config.rebuild_every.max(1) == 0 {
                sim.invalidate_neighbours();
            }
            sim.step(f64::INFINITY)?;
        }
        let wall_s = start.elapsed().as_secs_f64();
        let cpu_s = process_cpu_s()
            .zip(cpu_before)
            .map(|(after, before)| after - before);
        let counters = *sim.counters() - before;
        let particles = sim.particles().len();
        Ok(BenchReport {
            threads: config.threads,
            particles,
            steps: config.steps,
            wall_s,
            steps_per_s: config.steps as f64 / wall_s,
            pairs_per_s: counters.pairs as f64 / wall_s,
            neighbours_mean: counters.pairs as f64 / counters.particle_evaluations.max(1) as f64,
            cpu_s,
            pairs_per_cpu_s: cpu_s
                .filter(|&c| c > 0.0)
                .map(|c| counters.pairs as f64 / c),
            counters,
        })
    })
}

/// The cases of `wetbed bench case`: the two whose time to solution
/// matters most, at d = 38 mm (the shipped experiment's depth).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchCase {
    /// `wetbed run --preset modern --depth 0.038 --res 10`: Tait, c0 =
    /// 20 sqrt(g H), DBC walls, Fourtakas delta-SPH, predictor-corrector,
    /// CFL 0.4 (about 10,400 particles with the wall layers).
    ModernDbc,
    /// The same with the preset's integration before: leap-frog at CFL 0.2
    /// (the CFL of the DualSPHysics comparison), for the ratio in one run.
    ModernLeapfrog,
    /// The paper's model at the physical c0, res 4: Morris EOS, q = (0.1,
    /// 0), penalty walls, c0 = 1484 m/s, CFL 0.9 (the paper matrices'),
    /// symplectic Euler (1,314 particles).
    PhysicalC0,
}

impl BenchCase {
    /// Both, in the order the bench runs them.
    pub const ALL: [BenchCase; 3] = [
        BenchCase::ModernDbc,
        BenchCase::ModernLeapfrog,
        BenchCase::PhysicalC0,
    ];

    /// The name the bench reports.
    pub fn name(self) -> &'static str {
        match self {
            BenchCase::ModernDbc => "modern-dbc-d38-res10",
            BenchCase::ModernLeapfrog => "modern-leapfrog-cfl0.2-d38-res10",
            BenchCase::PhysicalC0 => "physical-c0-d38-res4",
        }
    }

    /// The case, run to `t_end` (s).
    pub fn case(self, t_end: f64) -> CaseConfig {
        let mut case = CaseConfig {
            depth: 0.038,
            t_end,
            ..CaseConfig::default()
        };
        match self {
            BenchCase::ModernDbc | BenchCase::ModernLeapfrog => {
                Preset::Modern.apply(&mut case);
                case.res = 10;
                if self == BenchCase::ModernLeapfrog {
                    (case.integrator, case.cfl) = (IntegratorKind::Leapfrog, 0.2);
                }
            }
            BenchCase::PhysicalC0 => {
                case.res = 4;
                case.eos = EosKind::Morris;
                (case.q1, case.q2) = (0.1, 0.0);
                case.walls = WallKind::Penalty;
                case.c0 = 1484.0;
                case.cfl = 0.9;
            }
        }
        case
    }
}

/// The figures of one case run by [`bench_case`].
#[derive(Debug, Clone, Serialize)]
pub struct CaseBenchReport {
    /// [`BenchCase::name`].
    pub case: String,
    /// Rayon threads used.
    pub threads: usize,
    /// Particles (fluid, wall and gate).
    pub particles: usize,
    /// End time, s.
    pub t_end: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall time of the run (set-up, steps and output), s.
    pub wall_s: f64,
    /// Steps per second of wall time.
    pub steps_per_s: f64,
    /// Wall time per particle and step, microseconds.
    pub us_per_particle_step: f64,
    /// CPU time (user + system, all threads) of the run, s (Linux; see
    /// [`BenchReport::cpu_s`]).
    pub cpu_s: Option<f64>,
    /// Where the time went (output included).
    pub counters: Counters,
}

/// Runs `case` from t = 0 to its end time with [`run_case`] (dumps,
/// probe and run.json into `out_dir`, as a real run) on its own rayon pool
/// of `threads` threads, and reports its speed and stage timers.
pub fn bench_case(
    case: BenchCase,
    t_end: f64,
    threads: usize,
    out_dir: &Path,
) -> Result<CaseBenchReport, SolverError> {
    pool(threads)?.install(|| {
        let cpu_before = process_cpu_s();
        let start = Instant::now();
        let summary = run_case(&case.case(t_end), out_dir, &mut NoProgress)?;
        let wall_s = start.elapsed().as_secs_f64();
        let cpu_s = process_cpu_s()
            .zip(cpu_before)
            .map(|(after, before)| after - before);
        let c = summary.particles;
        let particles = c.fluid + c.wall + c.gate;
        let particle_steps = (particles as u64 * summary.steps).max(1) as f64;
        Ok(CaseBenchReport {
            case: case.name().to_string(),
            threads,
            particles,
            t_end,
            steps: summary.steps,
            wall_s,
            steps_per_s: summary.steps as f64 / wall_s,
            us_per_particle_step: 1e6 * wall_s / particle_steps,
            cpu_s,
            counters: summary.counters,
        })
    })
}
