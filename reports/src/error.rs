//! The one error type of the crate: every failure names the file it is about.

use std::path::PathBuf;

/// Why a study table or a report could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file or directory could not be read, written or renamed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// polars could not read or write a table (Parquet or CSV).
    #[error("{}: {source}", path.display())]
    Table {
        /// The table file concerned.
        path: PathBuf,
        /// polars' own error.
        source: polars::error::PolarsError,
    },
    /// A JSON file (metrics.json, run.json, figures.json) is malformed.
    #[error("{}: line {line}, column {column}: {message}", path.display())]
    Json {
        /// The JSON file concerned.
        path: PathBuf,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What serde expected.
        message: String,
    },
    /// A file was readable but its content is not what the contract says.
    #[error("{}: {message}", path.display())]
    Content {
        /// The file concerned.
        path: PathBuf,
        /// What was expected and what was found.
        message: String,
    },
    /// plotters failed while drawing a figure.
    #[error("figure {figure}: {message}")]
    Draw {
        /// The figure's file stem.
        figure: String,
        /// The backend's message.
        message: String,
    },
}

impl ReportError {
    /// An I/O error about `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    /// A polars error about the table at `path`.
    pub(crate) fn table(path: impl Into<PathBuf>, source: polars::error::PolarsError) -> Self {
        Self::Table {
            path: path.into(),
            source,
        }
    }

    /// A content error about `path`.
    pub(crate) fn content(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Content {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl From<wetbed_io::ReadError> for ReportError {
    fn from(err: wetbed_io::ReadError) -> Self {
        ReportError::content(err.path(), err.message())
    }
}
