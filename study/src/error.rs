//! The study library's one error type: what went wrong, and whose fault it
//! is (the command line turns [`StudyError::Input`] into exit code 2).

use std::fmt;

/// Why a study could not be selected, run, tabulated or imported.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The user's input is wrong: a matrix, filter, shard, flag value,
    /// imported table or a damaged file in the study folder. The message
    /// names the file or flag and what was expected.
    #[error("{0}")]
    Input(String),
    /// Anything else: a file the study could not write, a case that could
    /// not be scheduled.
    #[error("{0}")]
    Internal(String),
}

impl StudyError {
    /// The user's input is wrong (exit code 2).
    pub fn input(message: impl fmt::Display) -> Self {
        Self::Input(message.to_string())
    }

    /// Something that is not the user's input failed.
    pub fn internal(message: impl fmt::Display) -> Self {
        Self::Internal(message.to_string())
    }
}

/// The study library's result.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

/// Failures of the machinery around the cases (the file system, the thread
/// pool, writing the table) are not the user's input.
macro_rules! internal_from {
    ($($source:ty),*) => {$(
        impl From<$source> for StudyError {
            fn from(err: $source) -> Self {
                Self::Internal(err.to_string())
            }
        }
    )*};
}

internal_from!(
    std::io::Error,
    rayon::ThreadPoolBuildError,
    wetbed_reports::ReportError
);
