//! `wetbed run`: one simulation of the dam break, from a case file and/or flags.

use std::path::{Path, PathBuf};

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use wetbed_solver::{
    CaseConfig, DiffusionKind, EosKind, IntegratorKind, KernelKind, Preset, Progress, ProgressSink,
    QConvention, SmoothingMode, SolverError, WallKind,
};

use wetbed_solver::resume::ResumePlan;

use crate::exit::{bad_input, blow_up};

/// Arguments of `wetbed run`. Flags override the case file; both default to
/// the paper's case (depth 0.018 m, res 4, Gruneisen, c0 = 1484 m/s).
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed run --out runs/default
  wetbed run --depth 0.038 --res 4 --eos morris --q1 0.1 --q2 0 --c0 12.1 --t-end 0.55 \\
             --at 0.113,0.176,0.238,0.3,0.363,0.425,0.488,0.55 --out runs/d38
  wetbed run --case runs/d38/run.json --res 6 --out runs/d38-res6
  wetbed run --depth 0.038 --eos morris --q1 0.1 --q2 0 --q-convention ls-dyna --cfl 0.9 \\
             --t-end 0.55 --out runs/d38-lsdyna
  wetbed run --tank-fill 0.168 --t-end 0.001 --out runs/fill168
  wetbed run --preset modern --depth 0.038 --res 6 --t-end 0.55 --out runs/modern6
  wetbed run --walls dbc --density-diffusion fourtakas --shepard 30 --probe 0.5,0.01 --out runs/dbc
  wetbed run --res 10 --checkpoint-every 0.01 --out runs/res10   (killed? then:)
  wetbed run --resume runs/res10")]
pub struct RunArgs {
    /// Case file: TOML with the flag names as keys, or a run.json (its `case`).
    #[arg(long, value_name = "FILE")]
    case: Option<PathBuf>,
    #[command(flatten)]
    flags: CaseFlags,
    /// Continue the run in RUN_DIR from its checkpoint, bit for bit as if never stopped
    /// (the case comes from the checkpoint; without one the run starts again from its run.json).
    #[arg(long, value_name = "RUN_DIR", conflicts_with_all = ["case", "out"])]
    resume: Option<PathBuf>,
    /// Run directory (run.json and dumps/).
    #[arg(long, value_name = "RUN_DIR", required_unless_present = "resume")]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

/// The flags that set case keys: each is named as its key (with `-` for
/// `_`) and laid over the case through the case's own key table
/// ([`CaseConfig::with_keys`]), so a flag and a case-file key never differ.
#[derive(Args, Serialize)]
struct CaseFlags {
    /// Channel water depth d, m.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    depth: Option<f64>,
    /// Resolution N: particle spacing d0 = depth / N.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    res: Option<u32>,
    /// Particle spacing d0, m (overrides --res).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    dp: Option<f64>,
    /// Equation of state.
    #[arg(long, value_name = "gruneisen|linear-polynomial|morris|tait", value_parser = kebab::<EosKind>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    eos: Option<EosKind>,
    /// First artificial-viscosity coefficient q1, Eq. (13): linear under
    /// --q-convention eq13, quadratic under ls-dyna.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    q1: Option<f64>,
    /// Second artificial-viscosity coefficient q2, Eq. (13): quadratic under
    /// --q-convention eq13, linear under ls-dyna.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    q2: Option<f64>,
    /// Which term of Eq. (13) q1 and q2 multiply: eq13 (as printed: q1 the
    /// linear c term) or ls-dyna (LS-DYNA's Q1 quadratic, Q2 linear).
    #[arg(long, value_name = "eq13|ls-dyna", value_parser = kebab::<QConvention>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    q_convention: Option<QConvention>,
    /// Water height in the tank at rest, m (0.15; 0.168 fits the paper's particle counts).
    #[arg(long, value_name = "METRES")]
    #[serde(skip_serializing_if = "Option::is_none")]
    tank_fill: Option<f64>,
    /// Smoothing length: static h0 = 1.2 d0, or dynamic by Eq. (17).
    #[arg(long, value_name = "static|dynamic", value_parser = kebab::<SmoothingMode>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    h: Option<SmoothingMode>,
    /// Wall model.
    #[arg(long, value_name = "penalty|dbc", value_parser = kebab::<WallKind>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    walls: Option<WallKind>,
    /// Wall segment length / d0 (penalty stiffness scales with it).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    wall_scale: Option<f64>,
    /// Speed of sound c0, m/s (physical 1484; 10 sqrt(gH) = 12.1 is the usual reduced one).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    c0: Option<f64>,
    /// Courant number of Eq. (16).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    cfl: Option<f64>,
    /// Time integration.
    #[arg(long, value_name = "symplectic-euler|leapfrog|predictor-corrector", value_parser = kebab::<IntegratorKind>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    integrator: Option<IntegratorKind>,
    /// End time, s.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    t_end: Option<f64>,
    /// Regular dump interval, s (0 = only t = 0, --at and t_end).
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    dump_every: Option<f64>,
    /// Extra dump times hit exactly, s, comma separated.
    #[arg(long, value_delimiter = ',', value_name = "T1,T2,...")]
    #[serde(skip_serializing_if = "Option::is_none")]
    at: Option<Vec<f64>>,
    /// Also write each dump as VTK PolyData (.vtp) for ParaView.
    #[arg(long)]
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    vtk: bool,
    /// A named configuration, applied after --case and before the other flags:
    /// modern = Tait, c0 = 20 sqrt(gH), DBC walls, Fourtakas delta-SPH 0.1, leapfrog, CFL 0.2.
    #[arg(long, value_name = "modern", value_parser = kebab::<Preset>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    preset: Option<Preset>,
    /// Smoothing kernel: cubic-spline (the paper's) or wendland-c2.
    #[arg(long, value_name = "KERNEL", value_parser = kebab::<KernelKind>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    kernel: Option<KernelKind>,
    /// Density diffusion (delta-SPH) in the continuity equation: none, molteni or fourtakas.
    #[arg(long, value_name = "MODEL", value_parser = kebab::<DiffusionKind>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    density_diffusion: Option<DiffusionKind>,
    /// The delta coefficient of --density-diffusion.
    #[arg(long)]
    #[serde(skip_serializing_if = "Option::is_none")]
    delta: Option<f64>,
    /// Shepard density filter every N steps (0 = off).
    #[arg(long, value_name = "N")]
    #[serde(skip_serializing_if = "Option::is_none")]
    shepard: Option<u32>,
    /// Pressure probe position, m (default x = 0.5, 1.5 d0 above the bed); writes RUN_DIR/probe.csv.
    #[arg(long, value_name = "X,Y", value_parser = point)]
    #[serde(skip_serializing_if = "Option::is_none")]
    probe: Option<[f64; 2]>,
    /// Probe sampling interval, s (0 = no probe).
    #[arg(long, value_name = "SECONDS")]
    #[serde(skip_serializing_if = "Option::is_none")]
    probe_every: Option<f64>,
    /// Write RUN_DIR/checkpoint every SECONDS of simulated time (0 = never), for --resume.
    #[arg(long, value_name = "SECONDS")]
    #[serde(skip_serializing_if = "Option::is_none")]
    checkpoint_every: Option<f64>,
}

impl RunArgs {
    /// The case: the file (or the defaults), then every flag given on top.
    fn case(&self) -> anyhow::Result<CaseConfig> {
        let base = match &self.case {
            Some(path) => CaseConfig::from_path(path).map_err(bad_input)?,
            None => CaseConfig::default(),
        };
        self.with_flags(base)
    }

    /// `case` with every flag given on top, range-checked.
    fn with_flags(&self, case: CaseConfig) -> anyhow::Result<CaseConfig> {
        let keys = serde_json::to_value(&self.flags).map_err(anyhow::Error::new)?;
        let mut case = case
            .with_keys(keys)
            .map_err(|m| bad_input(format!("invalid case: {m}")))?;
        if self.flags.res.is_some() && self.flags.dp.is_none() {
            // --res on the command line wins over a dp in the case file.
            case.dp = None;
        }
        case.validate()
            .map_err(|m| bad_input(format!("invalid case: {m}")))?;
        Ok(case)
    }
}

/// A flag value in the case file's spelling (kebab-case, e.g. `wendland-c2`),
/// read by the case's own serde names so that flag and key never differ.
fn kebab<T: serde::de::DeserializeOwned>(value: &str) -> Result<T, String> {
    serde_json::from_value(serde_json::Value::String(value.to_string())).map_err(|e| e.to_string())
}

/// `X,Y` in metres.
fn point(value: &str) -> Result<[f64; 2], String> {
    let parsed: Vec<Option<f64>> = value
        .split(',')
        .map(|v| v.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match parsed[..] {
        [Some(x), Some(y)] => Ok([x, y]),
        _ => Err(format!("expected two numbers X,Y in metres, got {value:?}")),
    }
}

/// An indicatif bar over simulated time: time, steps/s and ETA.
struct Bar(ProgressBar);

impl ProgressSink for Bar {
    fn update(&mut self, p: &Progress) {
        // Position in microseconds of simulated time.
        self.0.set_position((p.time * 1e6).round() as u64);
        self.0.set_message(format!(
            "t = {:.4} s, {} steps, {:.0} steps/s",
            p.time, p.steps, p.steps_per_s
        ));
    }
}

/// How a run starts: at t = 0, or from the checkpoint of its directory.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Start {
    Fresh,
    Resume,
}

/// Runs the case (or resumes a run), showing a progress bar; a blow-up
/// exits through `exit::blow_up` (code 3).
pub fn execute(args: RunArgs) -> anyhow::Result<()> {
    let (case, out, start) = match &args.resume {
        Some(dir) => match resumed_case(&args, dir)? {
            Some((case, start)) => (case, dir.clone(), start),
            None => return Ok(()),
        },
        None => {
            let out = args
                .out
                .clone()
                .expect("clap requires --out without --resume");
            (args.case()?, out, Start::Fresh)
        }
    };
    let d0 = case.d0();
    eprintln!(
        "case: depth {} m, d0 = {:.5} m, {:?} EOS, c0 = {} m/s, {:?} walls, t_end = {} s",
        case.depth, d0, case.eos, case.c0, case.walls, case.t_end
    );
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((case.t_end * 1e6).round() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} (elapsed {elapsed}, ETA {eta})")
            .expect("static progress template"),
    );
    let mut sink = Bar(bar);
    // The run goes on a worker of its own pool (RAYON_NUM_THREADS or one
    // thread per core): every parallel loop of a step then starts on a
    // worker instead of being handed from the main thread to the pool and
    // waited for, a thread wake-up per loop (measured: 18 % of a 1-thread
    // physical-c0 res-4 run in scheduler calls).
    let pool = rayon::ThreadPoolBuilder::new().build()?;
    let result = pool.install(|| match start {
        Start::Fresh => wetbed_solver::run_case(&case, &out, &mut sink),
        Start::Resume => wetbed_solver::run::resume_run(&out, &mut sink),
    });
    sink.0.finish_and_clear();
    match result {
        Ok(summary) => {
            println!(
                "finished: {} fluid, {} wall, {} gate particles; {} steps in {:.1} s; {} dumps in {}",
                summary.particles.fluid,
                summary.particles.wall,
                summary.particles.gate,
                summary.steps,
                summary.wall_time_s,
                summary.dumps.len(),
                out.join(wetbed_io::layout::DUMPS_DIR).display()
            );
            Ok(())
        }
        Err(err @ SolverError::BlowUp { .. }) => Err(blow_up(format!(
            "{err} (dumps so far kept; {} has status \"failed\")",
            wetbed_io::layout::run_json(&out).display()
        ))),
        Err(err @ (SolverError::Unsupported(_) | SolverError::Case { .. })) => Err(bad_input(err)),
        Err(err) => Err(anyhow::Error::new(err)),
    }
}

/// The case of `--resume DIR` and how to start it: from the checkpoint;
/// from t = 0 with run.json's case when the run was stopped before its
/// first checkpoint; `None` when run.json says the run is finished. Flags
/// that would change the case are refused (the result would not be the
/// run's any more).
fn resumed_case(args: &RunArgs, dir: &Path) -> anyhow::Result<Option<(CaseConfig, Start)>> {
    let (case, start, note) = match ResumePlan::of(dir).map_err(bad_input)? {
        ResumePlan::FromCheckpoint(saved) => {
            let note = format!(
                "resuming {} from its checkpoint at t = {} s ({} dumps written)",
                dir.display(),
                saved.time,
                saved.dumps_written
            );
            (saved.case, Start::Resume, note)
        }
        ResumePlan::Finished(_) => {
            println!("{}: the run is finished; nothing to resume", dir.display());
            return Ok(None);
        }
        ResumePlan::Restart(case) => {
            let note = format!(
                "{}: no checkpoint (yet); the run starts again from t = 0",
                dir.display()
            );
            (*case, Start::Fresh, note)
        }
        ResumePlan::Nothing => {
            return Err(bad_input(format!(
                "{}: no checkpoint and no run manifest: nothing to resume (start runs with --checkpoint-every to make them resumable)",
                dir.display()
            )));
        }
    };
    let run_json = wetbed_io::layout::run_json(dir);
    if args.with_flags(case.clone())? != case {
        return Err(bad_input(format!(
            "--resume continues the case of {} as it is: drop the flags that change it \
             (to change parameters, start a new run with --case {})",
            dir.display(),
            run_json.display()
        )));
    }
    eprintln!("{note}");
    Ok(Some((case, start)))
}
