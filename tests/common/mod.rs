//! Helpers shared by the CLI test binaries (each `mod common;` uses a part).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Every file under `dir`, recursively, sorted (none when `dir` is missing).
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            files.extend(files_under(&path));
        } else {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// The study table of `out` with the wall times zeroed (the one column
/// that differs between a run and its rerun).
pub fn table_without_wall_time(out: &Path) -> Vec<wetbed_reports::StudyRow> {
    let mut rows = wetbed_reports::read_study_table(out).expect("the study table reads back");
    for row in &mut rows {
        row.wall_time_s = 0.0;
    }
    rows
}
