//! The solver's errors: a bad case, a blow-up, an output failure.

use thiserror::Error;

/// Everything that can stop a case or a run.
#[derive(Debug, Error)]
pub enum SolverError {
    /// A case file could not be read or has a wrong key or value.
    #[error("{path}: {message}")]
    Case {
        /// The case file.
        path: String,
        /// What is wrong, with line and column when known.
        message: String,
    },
    /// A parameter combination the solver does not (yet) support.
    #[error("{0}")]
    Unsupported(String),
    /// The simulation blew up; the dumps written so far are kept.
    #[error("blow-up at step {step}, t = {time:.6} s, particle {particle}: {cause}")]
    BlowUp {
        /// Step number (1-based) at which the check failed.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Stable particle id.
        particle: u32,
        /// What went wrong.
        cause: String,
    },
    /// Writing a dump, run.json or a VTK file failed.
    #[error("cannot write {path}: {message}")]
    Output {
        /// The file being written.
        path: String,
        /// The underlying error.
        message: String,
    },
}

impl SolverError {
    /// An output error for `path`.
    pub(crate) fn output(path: &std::path::Path, err: impl std::fmt::Display) -> SolverError {
        SolverError::Output {
            path: path.display().to_string(),
            message: err.to_string(),
        }
    }
}
