//! `wetbed`: the command line. It parses arguments, wires the library crates
//! together and prints progress; it holds no physics and no geometry.
//!
//! Exit codes (see [`exit`]): 0 success, 1 internal error (or differences
//! found by `wetbed snapshot --check`), 2 bad input or usage, 3 a
//! simulation that blew up.

mod bars;
mod cmd;
mod exit;

use clap::{Parser, Subcommand};

/// How far a free-surface SPH simulation is from the SPHERIC wet-bed
/// dam-break experiment, and which parameters matter.
#[derive(Parser)]
#[command(name = "wetbed", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one SPH simulation of the dam break and write its dumps.
    Run(cmd::run::RunArgs),
    /// Post-process finished runs or foreign dumps: free surface, grids, overlap error.
    Post(cmd::post::PostArgs),
    /// The metric's own floor: the reference's water sampled as particles at d0 and scored against itself.
    Calibrate(cmd::calibrate::CalibrateArgs),
    /// A text snapshot of a run's free surfaces for CI: --write it, --check a run against it.
    Snapshot(cmd::snapshot::SnapshotArgs),
    /// Run and post-process a parameter matrix (resumable, shardable).
    Study(cmd::study::StudyArgs),
    /// Draw the figures and the HTML report of a study.
    Report(cmd::report::ReportArgs),
    /// List, show and verify reference data; evaluate the Stoker solution.
    Reference(cmd::reference::ReferenceArgs),
    /// The main job: a small study end to end, then its report.
    Demo(cmd::demo::DemoArgs),
    /// Measure the solver or the post-processing speed.
    Bench(cmd::bench::BenchArgs),
}

fn main() -> std::process::ExitCode {
    restore_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => cmd::run::execute(args),
        Command::Post(args) => cmd::post::execute(args),
        Command::Calibrate(args) => cmd::calibrate::execute(args),
        Command::Snapshot(args) => cmd::snapshot::execute(args),
        Command::Study(args) => cmd::study::execute(args),
        Command::Report(args) => cmd::report::execute(args),
        Command::Reference(args) => cmd::reference::execute(args),
        Command::Demo(args) => cmd::demo::execute(args),
        Command::Bench(args) => cmd::bench::execute(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => exit::report(&err),
    }
}

/// Rust starts programs with SIGPIPE ignored, so a closed pipe (`wetbed
/// reference show ... | head`) makes `println!` panic; a command-line tool
/// should end quietly instead, as the shell's own tools do.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; it sets
    // the disposition of one signal to its default.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
