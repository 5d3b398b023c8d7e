//! Bad input at the command line: every reader the CLI
//! exposes (`wetbed post` with `--format csv` and `dualsphysics-csv`,
//! `wetbed reference show`/`verify`, `wetbed run --case`, `wetbed study
//! --matrix --dry-run`) is fed an empty file, a truncated file, a wrong
//! delimiter, a missing column, a non-numeric cell, NaN and infinite values,
//! a duplicated particle id, zero fluid particles and a directory where a
//! file is expected.
//!
//! Each must exit with code 2 (bad input, `src/exit.rs`), never panic, print
//! one line that names the file (and the line and column where the format
//! has lines), and leave no output files behind. The inputs are the real
//! files (the DualSPHysics fixture, a SPHERIC archive profile) or a small
//! lattice, with one defect each. A test marked `#[ignore = "defect: ..."]`
//! would document a defect of a reader that is not fixed yet (CI skips it);
//! the eleven such defects found with this file are fixed, and their tests
//! now run as regression tests.
//!
//! One module per reader. Besides these: wetbed's own runs with a broken Parquet dump (empty,
//! truncated, a missing column, a non-numeric column) or run.json (dumps
//! out of time order, truncated, a wrong type), Stoker times out of order,
//! VTK dumps (empty, truncated, a missing array, a non-numeric value), CSV
//! dumps in mm (refused with the guess, read with `scale=0.001`) and with a
//! 2 MiB header line (a bounded read), more matrix and run.json case
//! defects, and `wetbed run --resume` with bad checkpoints.

mod case_file;
mod csv;
mod dualsphysics_csv;
mod dumps;
mod matrix;
mod profile;
mod resume;
mod vtk;

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::support::{
    Run, assert_bad_input, assert_exit_2_naming, files_under, repo_file, stderr, wetbed, write,
};

fn read_repo_file(rel: &str) -> String {
    std::fs::read_to_string(repo_file(rel)).expect("the repository file is readable")
}

/// Replaces line `line` (1-based) of `text` by `edit(line)`.
fn edit_line(text: &str, line: usize, edit: impl Fn(&str) -> String) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[line - 1] = edit(&lines[line - 1]);
    lines.join("\n") + "\n"
}

/// Splits a line into cells: at `sep`, or at whitespace when `None`.
fn cells(line: &str, sep: Option<char>) -> Vec<String> {
    match sep {
        Some(c) => line.split(c).map(str::to_owned).collect(),
        None => line.split_whitespace().map(str::to_owned).collect(),
    }
}

fn join(cells: &[String], sep: Option<char>) -> String {
    cells.join(&sep.unwrap_or(' ').to_string())
}

/// Sets cell `column` (1-based) of line `line` to `value`.
fn set_cell(text: &str, line: usize, column: usize, sep: Option<char>, value: &str) -> String {
    edit_line(text, line, |l| {
        let mut row = cells(l, sep);
        row[column - 1] = value.to_owned();
        join(&row, sep)
    })
}

/// Removes cell `column` (1-based) from every line from `first_line` on.
fn drop_column(text: &str, first_line: usize, column: usize, sep: Option<char>) -> String {
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 < first_line {
                return l.to_owned();
            }
            let mut row = cells(l, sep);
            row.remove(column - 1);
            join(&row, sep)
        })
        .collect();
    lines.join("\n") + "\n"
}

/// The first `lines` lines of `text` and the first `chars` characters of
/// the next one, as a file cut short by a full disk or a killed writer.
fn truncated(text: &str, lines: usize, chars: usize) -> String {
    let mut kept: String = text.lines().take(lines).map(|l| format!("{l}\n")).collect();
    kept.extend(text.lines().nth(lines).unwrap().chars().take(chars));
    kept
}

/// A 0.05 s run at res 2 (310 particles) with dumps at 0 and 0.05 s, also
/// as VTK; returns the run directory.
fn tiny_run(dir: &Path) -> PathBuf {
    small_run(dir, &["--vtk"])
}

/// `dir/run`: d = 38 mm at res 2 (310 particles), Morris, reduced c0, 0.05 s,
/// dumps at 0 and 0.05 s, with `extra` flags; it must succeed.
fn small_run(dir: &Path, extra: &[&str]) -> PathBuf {
    let run = dir.join("run");
    let out = wetbed()
        .args([
            "run",
            "--quiet",
            "--depth",
            "0.038",
            "--res",
            "2",
            "--eos",
            "morris",
            "--c0",
            "12.1",
            "--t-end",
            "0.05",
            "--dump-every",
            "0",
        ])
        .args(extra)
        .arg("--out")
        .arg(&run)
        .run();
    assert!(out.status.success(), "{}", stderr(&out));
    run
}
