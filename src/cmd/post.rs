//! `wetbed post`: post-process finished runs or foreign dumps.

use crate::exit::bad_input;
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use wetbed_io::layout;
use wetbed_postproc::read::{FORMATS, SourceOptions, parse_number_list, parse_tank};
use wetbed_postproc::{
    Gauges, Metrics, NO_REFERENCE, PostError, PostOptions, RunSurfaces, Shift, SurfacePost,
    SurfaceTimes, post_run, post_surfaces, run_surfaces,
};

/// Arguments of `wetbed post`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed post runs/d38 --reference spheric-d38 --shift 0.043
  wetbed post runs/d38 --shift auto
  wetbed post partcsv/ --format dualsphysics-csv --tank 0,2 --reference spheric-d38
  wetbed post case_out/data --format dualsphysics-bi4 --tank 0,2 --reference stoker:0.15,0.25
  wetbed post partcsv/ --format dualsphysics-csv --tank 0,2 --reference none --gauges 0.5,1.0,1.5
  wetbed post mycode/ --format csv --columns x=X,y=Y,vx=U,vy=V,p=P,rho=RHO --times times.txt --tank 0,2

Writes RUN_DIR/post/ (or --out): metrics.json, surface_KK.csv, eta_KK.csv,
grid_KK.parquet, streamlines_KK.csv per reference time, and shift_scan.csv
with --shift auto. With --reference none: surface_KK.csv, eta_KK.csv and
grid_KK.parquet per dump over the whole tank, elevation.csv (t,x,eta),
gauges.csv and gauges.png with --gauges, surface.gif, and a metrics.json that
lists them.")]
pub struct PostArgs {
    /// Run directories (with run.json) or folders of foreign snapshot files.
    #[arg(required = true)]
    runs: Vec<PathBuf>,
    #[command(flatten)]
    flags: PostFlags,
    /// The error band's vertical offset, m: the errors against the
    /// experimental profile moved down and up by it bracket the mean error
    /// (0.007: the digitising scatter of the SPHERIC profiles; 0 for no band).
    #[arg(long, default_value_t = wetbed_postproc::DEFAULT_PROFILE_OFFSET, value_name = "M")]
    profile_offset: f64,
    /// The fronts (front_sim, front_exp in metrics.json) are where the surface
    /// stands this high above the undisturbed depth, m (0.01; a slowly
    /// rising bed ahead of a viscous flow is better read at 0.02).
    #[arg(long, default_value_t = wetbed_reference::DEFAULT_FRONT_THRESHOLD, value_name = "M")]
    front_threshold: f64,
    /// Streamlines per reference time.
    #[arg(long, default_value_t = 35)]
    seeds: usize,
    /// Gauge positions X1,X2,... in m for eta(t) (gauges.csv and gauges.png; with --reference none).
    #[arg(long, value_delimiter = ',', value_parser = parse_position, value_name = "X1,X2,...", allow_negative_numbers = true)]
    gauges: Vec<f64>,
    /// Also draw surface.gif, the free surface of every dump with the reference
    /// profiles at their times (always drawn with --reference none).
    #[arg(long)]
    animation: bool,
    /// Output directory (default RUN_DIR/post/; only with one run).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The flags that say how a run's free surfaces are taken: shared by
/// `wetbed post` and `wetbed snapshot`.
#[derive(Args)]
pub struct PostFlags {
    /// Reference profiles: spheric-d38, stoker, stoker:T1,T2,..., SPHERIC archive files/folder,
    /// or `none` (surfaces only: every dump over the whole tank, no errors).
    #[arg(long, default_value = wetbed_reference::SPHERIC_D38)]
    reference: String,
    /// Time shift S in s (the state at t_exp - S is compared with the profile at t_exp),
    /// or `auto` to scan 0..0.1 s by 5 ms, or `auto:MIN,MAX,STEP` (not used with --reference none).
    #[arg(long, default_value = "0.043", value_parser = parse_shift)]
    shift: Shift,
    /// A dump within S seconds of an asked time is used for it (codes that write at the
    /// first step past each output time land up to a step late); farther ones are interpolated.
    #[arg(long, default_value_t = wetbed_postproc::DEFAULT_TIME_TOLERANCE, value_parser = parse_duration, value_name = "S", allow_negative_numbers = true)]
    time_tolerance: f64,
    /// Grid spacing, m.
    #[arg(long, default_value_t = 0.001)]
    grid: f64,
    /// Grid window X0,X1,Y0,Y1 in m (default: the reference's x window, y from 0 up over the
    /// fluid; with --reference none the whole tank).
    #[arg(long, value_parser = parse_window)]
    window: Option<[f64; 4]>,
    /// ARC radius in m (default 1.0 d0).
    #[arg(long)]
    arc_radius: Option<f64>,
    /// Dummy-node spacing along the free arcs in m (default 0.5 d0).
    #[arg(long)]
    dummy_spacing: Option<f64>,
    /// Particle spacing d0 in m for foreign dumps (default: Dp of a dualsphysics-bi4 folder, else
    /// estimated from the particles).
    #[arg(long)]
    dp: Option<f64>,
    /// Format of the dumps: wetbed's run directory, csv or vtk with --columns, DualSPHysics'
    /// PartVTK CSV (dualsphysics-csv), or DualSPHysics' own output folder (dualsphysics-bi4:
    /// Part_Head.ibi4 and Part_NNNN.bi4; times, d0 and Tait pressure from the files).
    #[arg(long, default_value = "wetbed", value_parser = FORMATS)]
    format: String,
    /// Column mapping for csv/vtk: x=NAME,y=NAME,vx=NAME,vy=NAME,p=NAME,rho=NAME[,id=NAME,kind=NAME,fluid=V,scale=FACTOR], or a .toml file (scale converts lengths and velocities to m and m/s, e.g. 0.001 for mm).
    #[arg(long)]
    columns: Option<String>,
    /// A file listing `file time` per line (csv and vtk dumps carry no time).
    #[arg(long)]
    times: Option<PathBuf>,
    /// Walls for foreign dumps: bed y = 0 between walls at x = X0 and x = X1 (m).
    #[arg(long, value_parser = parse_tank)]
    tank: Option<(f64, f64)>,
}

fn parse_shift(s: &str) -> Result<Shift, String> {
    if s == "auto" {
        return Ok(Shift::AUTO);
    }
    if let Some(range) = s.strip_prefix("auto:") {
        let v = parse_number_list(range, 3)?;
        return Ok(Shift::Auto {
            min: v[0],
            max: v[1],
            step: v[2],
        });
    }
    let v =
        parse_number_list(s, 1).map_err(|_| format!("expected seconds or `auto`, found {s:?}"))?;
    Ok(Shift::Fixed(v[0]))
}

fn parse_window(s: &str) -> Result<[f64; 4], String> {
    let v = parse_number_list(s, 4)?;
    Ok([v[0], v[1], v[2], v[3]])
}

/// One position in m (a finite number).
fn parse_position(s: &str) -> Result<f64, String> {
    parse_number_list(s, 1)
        .map(|v| v[0])
        .map_err(|_| format!("expected a position in m, found {s:?}"))
}

/// A duration >= 0 s.
fn parse_duration(s: &str) -> Result<f64, String> {
    parse_number_list(s, 1)
        .ok()
        .map(|v| v[0])
        .filter(|t| *t >= 0.0)
        .ok_or_else(|| format!("expected a duration >= 0 in s, found {s:?}"))
}

impl PostFlags {
    fn source(&self) -> anyhow::Result<SourceOptions> {
        SourceOptions::named(
            &self.format,
            self.columns.as_deref(),
            self.times.clone(),
            self.tank,
        )
        .map_err(bad_input)
    }

    /// The post options these flags give (the rest at their defaults).
    pub fn options(&self) -> anyhow::Result<PostOptions> {
        Ok(PostOptions {
            reference: self.reference.clone(),
            shift: self.shift,
            time_tolerance: self.time_tolerance,
            grid: self.grid,
            window: self.window,
            arc_radius: self.arc_radius,
            dummy_spacing: self.dummy_spacing,
            d0: self.dp,
            source: self.source()?,
            ..PostOptions::default()
        })
    }
}

/// A post-processing error as the command line reports it: exit 2 when
/// the user's input is at fault.
pub fn post_error(e: PostError) -> anyhow::Error {
    if e.is_user_input() {
        bad_input(e)
    } else {
        anyhow::Error::new(e)
    }
}

pub fn execute(args: PostArgs) -> anyhow::Result<()> {
    if args.out.is_some() && args.runs.len() > 1 {
        return Err(bad_input(
            "--out takes one run; give one run directory or drop --out",
        ));
    }
    let surfaces_only = args.flags.reference == NO_REFERENCE;
    if !args.gauges.is_empty() && !surfaces_only {
        return Err(bad_input(
            "--gauges takes --reference none (eta(t) over every dump)",
        ));
    }
    let opts = PostOptions {
        profile_offset: args.profile_offset,
        front_threshold: args.front_threshold,
        seeds: args.seeds,
        out: args.out.clone(),
        gauges: args.gauges.clone(),
        ..args.flags.options()?
    };
    for run in &args.runs {
        let out = args.out.clone().unwrap_or_else(|| layout::post_dir(run));
        let context = || format!("post-processing {}", run.display());
        if surfaces_only {
            let post = with_progress(run, |progress| post_surfaces(run, &opts, progress))
                .map_err(post_error)
                .with_context(context)?;
            draw_surfaces(&post.surfaces, post.gauges.as_ref(), run, &out).with_context(context)?;
            print_surfaces(run, &out, &post);
        } else {
            let metrics = with_progress(run, |progress| post_run(run, &opts, progress))
                .map_err(post_error)
                .with_context(context)?;
            if args.animation {
                animate_with_reference(run, &opts, metrics.shift, &out).with_context(context)?;
            }
            print_metrics(run, &out, &metrics);
        }
    }
    Ok(())
}

/// Runs `work` with a progress bar for `run`, cleared when it returns.
fn with_progress<T>(run: &Path, work: impl FnOnce(&(dyn Fn(usize, usize) + Sync)) -> T) -> T {
    let bar = ProgressBar::new(0).with_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} {elapsed}")
            .expect("valid template"),
    );
    bar.set_message(run.display().to_string());
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let result = work(&progress);
    bar.finish_and_clear();
    result
}

/// The figures of a surfaces-only post, beside its files: `surface.gif`
/// and, with gauges, `gauges.png` and `gauges.svg`.
fn draw_surfaces(
    surfaces: &RunSurfaces,
    gauges: Option<&Gauges>,
    run: &Path,
    out: &Path,
) -> anyhow::Result<()> {
    let name = run_name(run);
    wetbed_reports::surfaces::write_surface_animation(
        &out.join(wetbed_reports::surfaces::ANIMATION_FILE),
        surfaces,
        &name,
    )?;
    if let Some(gauges) = gauges {
        wetbed_reports::plot::render(&wetbed_reports::surfaces::gauge_figure(gauges, &name), out)?;
    }
    Ok(())
}

/// `--animation` with a reference: every dump's surface over the whole
/// tank, the profiles drawn at t_exp - shift.
fn animate_with_reference(
    run: &Path,
    opts: &PostOptions,
    shift: f64,
    out: &Path,
) -> anyhow::Result<()> {
    let every_dump = PostOptions {
        shift: Shift::Fixed(shift),
        window: None,
        ..opts.clone()
    };
    let surfaces = run_surfaces(run, &every_dump, SurfaceTimes::EveryDump).map_err(post_error)?;
    draw_surfaces(&surfaces, None, run, out)
}

fn run_name(run: &Path) -> String {
    run.file_name()
        .unwrap_or(run.as_os_str())
        .to_string_lossy()
        .into_owned()
}

fn print_surfaces(run: &Path, out: &Path, post: &SurfacePost) {
    let m = &post.metrics;
    let (first, last) = (&m.times[0], &m.times[m.times.len() - 1]);
    println!(
        "{}: surfaces of {} dumps ({} .. {} s) over x = {} .. {} m (grid {} m) -> {}",
        run.display(),
        m.times.len(),
        first.t_dump,
        last.t_dump,
        m.window[0],
        m.window[1],
        m.grid_spacing,
        layout::metrics_json(out).display()
    );
    println!(
        "  {}, {}{}",
        out.join(&m.elevation).display(),
        out.join(wetbed_reports::surfaces::ANIMATION_FILE).display(),
        match &m.gauges {
            Some(g) => format!(
                ", {} ({} gauges) and gauges.png",
                out.join(&g.file).display(),
                g.x.len()
            ),
            None => String::new(),
        }
    );
}

fn print_metrics(run: &Path, out: &Path, metrics: &Metrics) {
    println!(
        "{}: mean error {:.4} over {} times (shift {:.3} s, grid {} m) -> {}",
        run.display(),
        metrics.mean_error,
        metrics.per_time.len(),
        metrics.shift,
        metrics.grid_spacing,
        layout::metrics_json(out).display()
    );
    if let Some(floor) = &metrics.floor {
        println!(
            "  floor at d0 = {} m: {:.4} (the reference's own water sampled at d0; `wetbed calibrate`)",
            floor.d0, floor.mean_error
        );
    }
    for t in &metrics.per_time {
        let state = match t.t_dump {
            Some(t_dump) if t_dump != t.t_sim => format!(" (dump at {t_dump:.6} s)"),
            Some(_) => String::new(),
            None => " (interpolated)".to_string(),
        };
        println!(
            "  t_exp {:.3} s  t_sim {:.4} s{state}  error {:.4}  ({} of {} nodes)",
            t.t_exp, t.t_sim, t.error, t.mismatch_nodes, t.exp_nodes
        );
    }
}
