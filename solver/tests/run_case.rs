//! run_case end to end on small cases: dumps and run.json per contracts 2-3,
//! a blow-up that keeps its dumps, and thread-count independence.

use wetbed_solver::{
    CaseConfig, EosKind, Geometry, NoProgress, RunManifest, RunStatus, Simulation, SolverError,
    run_case,
};

/// The d = 38 mm case at res 2 (d0 = 19 mm, 320 particles), 0.05 s.
fn small_case() -> CaseConfig {
    CaseConfig {
        depth: 0.038,
        res: 2,
        eos: EosKind::Morris,
        c0: 12.1,
        t_end: 0.05,
        dump_every: 0.0,
        at: vec![0.013, 0.03],
        ..CaseConfig::default()
    }
}

fn manifest(dir: &std::path::Path) -> RunManifest {
    serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap()
}

#[test]
fn finished_run_lists_exact_dump_times_and_is_a_case_file() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case();
    let summary = run_case(&case, dir.path(), &mut NoProgress).unwrap();
    let m = manifest(dir.path());
    assert_eq!(m.status, RunStatus::Finished);
    let times: Vec<f64> = m.dumps.iter().map(|d| d.time).collect();
    assert_eq!(times, vec![0.0, 0.013, 0.03, 0.05]);
    assert_eq!(summary.dumps, m.dumps);
    assert_eq!(m.particles.fluid, summary.particles.fluid);
    for d in &m.dumps {
        assert!(dir.path().join(&d.file).is_file(), "{}", d.file);
    }
    assert_eq!(
        CaseConfig::from_path(&dir.path().join("run.json")).unwrap(),
        case
    );
}

#[test]
fn blow_up_names_step_and_particle_and_keeps_dumps() {
    let dir = tempfile::tempdir().unwrap();
    // A density bound of 1e-6 is crossed within the first steps of the collapse.
    let case = CaseConfig {
        density_bound: 1e-6,
        ..small_case()
    };
    let err = run_case(&case, dir.path(), &mut NoProgress).unwrap_err();
    let SolverError::BlowUp { step, cause, .. } = &err else {
        panic!("{err}")
    };
    assert!(*step >= 1 && cause.contains("density"), "{err}");
    let m = manifest(dir.path());
    assert_eq!(m.status, RunStatus::Failed);
    assert!(m.failure.unwrap().contains("blow-up at step"));
    assert_eq!(m.dumps.len(), 1);
    assert!(dir.path().join("dumps/00000.parquet").is_file());
}

/// Bit-identical state after 100 steps with 1 and 2 rayon threads, for the
/// paper's models, for the ones beyond it (DBC walls, Wendland C2,
/// Fourtakas delta-SPH, Shepard filter every 10 steps) and for the modern
/// preset (its predictor-corrector).
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let paper = CaseConfig {
        res: 4,
        ..small_case()
    };
    let beyond = CaseConfig {
        walls: wetbed_solver::WallKind::Dbc,
        kernel: wetbed_solver::KernelKind::WendlandC2,
        density_diffusion: wetbed_solver::DiffusionKind::Fourtakas,
        shepard: 10,
        ..paper.clone()
    };
    let mut modern = paper.clone();
    wetbed_solver::Preset::Modern.apply(&mut modern);
    for case in [paper, beyond, modern] {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut sim = Simulation::new(&case, &Geometry::of_case(&case)).unwrap();
                for _ in 0..100 {
                    sim.step(f64::INFINITY).unwrap();
                }
                let p = sim.particles();
                (
                    p.id.clone(),
                    p.x.clone(),
                    p.y.clone(),
                    p.vx.clone(),
                    p.rho.clone(),
                    sim.time(),
                )
            })
        };
        assert_eq!(run(1), run(2), "{case:?}");
    }
}

/// DBC walls end to end: the dump holds wall and gate particles with their
/// kinds (counts as in run.json), and the probe file and its run.json entry
/// are written.
#[test]
fn dbc_run_dumps_wall_particles_and_the_probe() {
    use polars::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let case = CaseConfig {
        walls: wetbed_solver::WallKind::Dbc,
        ..small_case()
    };
    run_case(&case, dir.path(), &mut NoProgress).unwrap();
    let m = manifest(dir.path());
    assert!(
        m.particles.wall > 0 && m.particles.gate > 0,
        "{:?}",
        m.particles
    );
    let frame = ParquetReader::new(std::fs::File::open(dir.path().join(&m.dumps[1].file)).unwrap())
        .finish()
        .unwrap();
    let kinds: Vec<Option<u8>> = frame.column("kind").unwrap().u8().unwrap().iter().collect();
    let count = |k: u8| kinds.iter().filter(|v| **v == Some(k)).count();
    assert_eq!(
        (count(0), count(1), count(2)),
        (m.particles.fluid, m.particles.wall, m.particles.gate)
    );
    let probe = m.probe.expect("probe entry");
    assert_eq!(
        (probe.file.as_str(), probe.x, probe.every),
        ("probe.csv", 0.5, 1e-4)
    );
    assert!((probe.y - 1.5 * 0.019).abs() < 1e-15);
    let text = std::fs::read_to_string(dir.path().join("probe.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time_s,pressure_pa"));
    let times: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times[0], 0.0);
    assert!(times.windows(2).all(|w| w[1] > w[0]) && *times.last().unwrap() <= 0.05);
    assert!(times.len() > 10, "{} samples", times.len());
}
