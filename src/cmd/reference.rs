//! `wetbed reference`: list, show and verify reference data, and evaluate
//! the Stoker solution. All the work is in `wetbed-reference`; this module
//! parses the arguments and prints.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, Subcommand};
use serde::Serialize;
use wetbed_reference::{
    DEFAULT_FRONT_THRESHOLD, FrontFit, G, Profile, ProfileSource, ReferenceSet, Stoker, TANK_DEPTH,
    Verdict, fit_front_speed,
};

use crate::exit::bad_input;

/// Arguments of `wetbed reference`.
#[derive(Args)]
#[command(after_help = "Examples:
  wetbed reference list
  wetbed reference show spheric-d38 --json
  wetbed reference verify ~/SPHERIC_TestCase5/d18_*.dat
  wetbed reference stoker --hl 0.15 --hr 0.038 --t 0.3 --json")]
pub struct ReferenceArgs {
    #[command(subcommand)]
    command: ReferenceCommand,
}

#[derive(Subcommand)]
enum ReferenceCommand {
    /// List the built-in references (experimental sets and the Stoker solution).
    #[command(after_help = "Examples:\n  wetbed reference list\n  wetbed reference list --json")]
    List {
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Show a reference set: its profiles, their bore fronts and the front speed.
    #[command(
        after_help = "NAME is spheric-d38, stoker, stoker:T1,T2,... (s), or a folder or \
                       file(s) of SPHERIC archive profiles (comma-separated).\n\n\
                       Examples:\n  wetbed reference show spheric-d38\n  \
                       wetbed reference show stoker --depth 0.018\n  \
                       wetbed reference show ~/SPHERIC_TestCase5 --json"
    )]
    Show {
        /// The reference: a built-in name, stoker[:T1,...], or a path.
        name: String,
        /// Channel depth d, m: for stoker (default 0.038), or to check that a set has it.
        #[arg(long)]
        depth: Option<f64>,
        /// Front threshold, m above the channel depth.
        #[arg(long, default_value_t = DEFAULT_FRONT_THRESHOLD)]
        threshold: f64,
        /// Print JSON (with every point, in m) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Check files against the SPHERIC archive checksums: genuine, modified or unknown.
    #[command(
        after_help = "One line per file: `FILE: genuine (d38_3)`, `FILE: modified (d38_3)` \
                       (named like an archive file, other bytes) or `FILE: unknown`. A folder \
                       stands for the files in it. Line endings do not matter (CRLF is read as LF).\n\n\
                       Examples:\n  wetbed reference verify d38_3.dat\n  \
                       wetbed reference verify ~/SPHERIC_TestCase5/"
    )]
    Verify {
        /// Files or folders to check.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Evaluate the Stoker (1957) wet-bed dam-break solution at one time.
    #[command(after_help = "Positions are measured from the gate; SI units.\n\n\
                       Examples:\n  wetbed reference stoker --hr 0.038 --t 0.3\n  \
                       wetbed reference stoker --hl 0.15 --hr 0.018 --t 0.3 --json")]
    Stoker {
        /// Reservoir depth h_l, m.
        #[arg(long, default_value_t = TANK_DEPTH)]
        hl: f64,
        /// Channel depth h_r, m.
        #[arg(long)]
        hr: f64,
        /// Time after the dam break, s.
        #[arg(long, allow_negative_numbers = true)]
        t: f64,
        /// Gravity, m/s^2.
        #[arg(long, default_value_t = G)]
        g: f64,
        /// Print one JSON object (c_m, h_m, u_m, bore_speed, x_a, x_b, x_c).
        #[arg(long)]
        json: bool,
    },
}

/// Runs `wetbed reference`.
pub fn execute(args: ReferenceArgs) -> anyhow::Result<()> {
    match args.command {
        ReferenceCommand::List { json } => list(json),
        ReferenceCommand::Show {
            name,
            depth,
            threshold,
            json,
        } => show(&name, depth, threshold, json),
        ReferenceCommand::Verify { paths, json } => verify(&paths, json),
        ReferenceCommand::Stoker { hl, hr, t, g, json } => stoker(hl, hr, t, g, json),
    }
}

/// Writes text to stdout. A closed pipe (`wetbed reference show ... | head`)
/// ends the output quietly instead of failing.
fn emit(text: &str) -> anyhow::Result<()> {
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(err) if err.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(err).context("writing to stdout")
        }
        _ => Ok(()),
    }
}

/// Writes a value as pretty JSON (and a newline) to stdout.
fn emit_json(value: &impl Serialize) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(value).context("writing JSON")?;
    text.push('\n');
    emit(&text)
}

fn list(json: bool) -> anyhow::Result<()> {
    let catalogue = wetbed_reference::catalogue();
    if json {
        return emit_json(&catalogue);
    }
    let mut out = String::new();
    for entry in &catalogue {
        let depth = entry
            .depth
            .map_or("the run's".to_owned(), |d| format!("{d} m"));
        let (first, last) = (entry.times[0], entry.times[entry.times.len() - 1]);
        let count = entry.times.len();
        let (name, tank) = (&entry.name, entry.tank_depth);
        writeln!(
            out,
            "{name:<12} d = {depth}, H = {tank} m, {count} profiles at {first} .. {last} s"
        )?;
        writeln!(out, "{:<12} {}", "", entry.description)?;
    }
    writeln!(
        out,
        "\nA folder or file(s) of SPHERIC archive profiles (d18_1.dat .. d38_8.dat) is a \
         reference too; `wetbed reference verify` checks them."
    )?;
    emit(&out)
}

/// One profile as `show --json` prints it.
#[derive(Serialize)]
struct ShownProfile<'a> {
    #[serde(flatten)]
    profile: &'a Profile,
    points: usize,
    x_window: (f64, f64),
    y_max: f64,
    front: Option<f64>,
}

/// A set as `show --json` prints it.
#[derive(Serialize)]
struct ShownSet<'a> {
    name: &'a str,
    description: &'a str,
    depth: f64,
    tank_depth: f64,
    x_window: (f64, f64),
    front_threshold: f64,
    front_fit: Option<FrontFit>,
    profiles: Vec<ShownProfile<'a>>,
}

fn show(name: &str, depth: Option<f64>, threshold: f64, json: bool) -> anyhow::Result<()> {
    if !(threshold.is_finite() && threshold >= 0.0) {
        let message = format!("--threshold {threshold}: expected a length >= 0 in m");
        return Err(bad_input(message));
    }
    let set = wetbed_reference::resolve_spec(name, depth).map_err(bad_input)?;
    let profiles = set
        .profiles
        .iter()
        .map(|profile| ShownProfile {
            profile,
            points: profile.len(),
            x_window: profile.x_window(),
            y_max: profile.y_max(),
            front: profile.front(set.depth, threshold),
        })
        .collect();
    let shown = ShownSet {
        name: &set.name,
        description: &set.description,
        depth: set.depth,
        tank_depth: set.tank_depth,
        x_window: set.x_window(),
        front_threshold: threshold,
        front_fit: fit_front_speed(&set.front_track(threshold)),
        profiles,
    };
    if json {
        return emit_json(&shown);
    }
    emit(&set_text(&set, &shown)?)
}

/// The text form of `show`: a header, one line per profile, the front fit.
fn set_text(set: &ReferenceSet, shown: &ShownSet) -> Result<String, std::fmt::Error> {
    let mut out = String::new();
    let (x0, x1) = shown.x_window;
    writeln!(out, "{}: {}", set.name, set.description)?;
    writeln!(
        out,
        "channel depth d = {} m, tank depth H = {} m, x window {x0:.4} .. {x1:.4} m",
        set.depth, set.tank_depth
    )?;
    writeln!(
        out,
        "{:<14} {:>6} {:>6} {:>18} {:>7} {:>7}  source",
        "profile", "t [s]", "points", "x window [m]", "y max", "front"
    )?;
    for p in &shown.profiles {
        let front = p.front.map_or("-".to_owned(), |x| format!("{x:.4}"));
        let (a, b) = p.x_window;
        let (label, time, points) = (&p.profile.label, p.profile.time, p.points);
        let source = source_text(&p.profile.source);
        writeln!(
            out,
            "{label:<14} {time:>6.3} {points:>6} {a:>8.4} .. {b:<6.4} {:>7.4} {front:>7}  {source}",
            p.y_max
        )?;
    }
    let threshold = shown.front_threshold;
    match &shown.front_fit {
        Some(fit) => writeln!(
            out,
            "front speed {:.4} +- {:.4} m/s (least squares over {} fronts; front = most downstream \
             point above d + {threshold} m; residual sd {:.4} m; x = {:.4} m at t = 0 of the \
             data's clock)",
            fit.speed, fit.speed_se, fit.n, fit.residual_sd, fit.intercept
        )?,
        None => writeln!(
            out,
            "front speed: fewer than 3 profiles with a front above d + {threshold} m"
        )?,
    }
    Ok(out)
}

fn source_text(source: &ProfileSource) -> String {
    match source {
        ProfileSource::Shipped => "shipped (genuine)".to_owned(),
        ProfileSource::Stoker => "Stoker (analytic)".to_owned(),
        ProfileSource::File { path, verdict } => format!("{}: {verdict}", path.display()),
    }
}

/// One line of `verify --json`.
#[derive(Serialize)]
struct Checked {
    file: String,
    #[serde(flatten)]
    verdict: Verdict,
}

/// Checks every file; a file that cannot be read makes the exit code 2,
/// after the others have been checked. One unreadable file is the error
/// itself (one line); several are listed on stderr before a count.
fn verify(paths: &[PathBuf], json: bool) -> anyhow::Result<()> {
    let mut checked = Vec::new();
    let mut unreadable: Vec<String> = Vec::new();
    for file in expand_folders(paths).map_err(bad_input)? {
        match wetbed_reference::verify_file(&file) {
            Ok(verdict) => {
                let shown = file.display().to_string();
                if !json {
                    emit(&format!("{shown}: {verdict}\n"))?;
                }
                checked.push(Checked {
                    file: shown,
                    verdict,
                });
            }
            Err(err) => unreadable.push(err.to_string()),
        }
    }
    if json {
        emit_json(&checked)?;
    }
    let total = unreadable.len() + checked.len();
    match unreadable.as_slice() {
        [] => Ok(()),
        [only] if total == 1 => Err(bad_input(only)),
        [only] => Err(bad_input(format!(
            "{only} (1 of {total} files could not be read)"
        ))),
        several => {
            for err in several {
                eprintln!("error: {err}");
            }
            let n = several.len();
            Err(bad_input(format!("{n} of {total} files could not be read")))
        }
    }
}

/// The paths with every folder replaced by its files, sorted by name.
fn expand_folders(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let found = files_in(path).map_err(|e| format!("{}: {e}", path.display()))?;
            if found.is_empty() {
                return Err(format!(
                    "{}: the folder holds no profile files",
                    path.display()
                ));
            }
            files.extend(found);
        } else {
            files.push(path.clone());
        }
    }
    Ok(files)
}

fn files_in(folder: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(folder)? {
        let path = entry?.path();
        if path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// `stoker --json` output: the middle state and the wave positions.
#[derive(Serialize)]
struct StokerReport {
    c_m: f64,
    h_m: f64,
    u_m: f64,
    bore_speed: f64,
    x_a: f64,
    x_b: f64,
    x_c: f64,
}

fn stoker(h_l: f64, h_r: f64, t: f64, g: f64, json: bool) -> anyhow::Result<()> {
    if !(t.is_finite() && t >= 0.0) {
        return Err(bad_input(format!("--t {t}: expected a time >= 0 in s")));
    }
    let solution = Stoker::new(h_l, h_r, g).map_err(bad_input)?;
    let report = StokerReport {
        c_m: solution.c_m(),
        h_m: solution.h_m(),
        u_m: solution.u_m(),
        bore_speed: solution.bore_speed(),
        x_a: solution.x_a(t),
        x_b: solution.x_b(t),
        x_c: solution.x_c(t),
    };
    if json {
        return emit_json(&report);
    }
    let rows = [
        (
            "c_l",
            solution.c_l(),
            "m/s",
            "reservoir celerity sqrt(g h_l)",
        ),
        ("c_r", solution.c_r(), "m/s", "channel celerity sqrt(g h_r)"),
        ("c_m", report.c_m, "m/s", "middle-state celerity"),
        ("h_m", report.h_m, "m", "middle-state depth"),
        ("u_m", report.u_m, "m/s", "middle-state velocity"),
        ("bore_speed", report.bore_speed, "m/s", "bore speed S"),
        ("x_a", report.x_a, "m", "rarefaction head, from the gate"),
        ("x_b", report.x_b, "m", "rarefaction tail, from the gate"),
        ("x_c", report.x_c, "m", "bore, from the gate"),
    ];
    let mut out = format!(
        "Stoker dam break, h_l = {h_l} m over h_r = {h_r} m, g = {g} m/s^2, at t = {t} s\n"
    );
    for (name, value, unit, meaning) in rows {
        writeln!(out, "{name:<10} = {value:>10.6} {unit:<4} {meaning}")?;
    }
    emit(&out)
}
