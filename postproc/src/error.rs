//! The one error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong while post-processing.
///
/// [`PostError::is_user_input`] tells the command line whether the user's
/// input (a file, a flag) is at fault, so it can pick the exit code.
#[derive(Debug, thiserror::Error)]
pub enum PostError {
    /// A file the user gave is malformed; `message` says where (line,
    /// column) and what was expected.
    #[error("{}: {message}", path.display())]
    Input {
        /// The offending file.
        path: PathBuf,
        /// Where in the file and what is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A parameter or an option is out of range or inconsistent.
    #[error("{0}")]
    Invalid(String),
    /// The reference profiles could not be resolved.
    #[error("reference: {0}")]
    Reference(String),
    /// spade refused the points (should not happen with finite input).
    #[error("triangulation failed: {0}")]
    Triangulation(String),
    /// Writing an output table failed.
    #[error("{}: {message}", path.display())]
    Output {
        /// The file being written.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

impl PostError {
    /// Builds an [`PostError::Input`] for `path`.
    pub fn input(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        PostError::Input {
            path: path.into(),
            message: message.into(),
        }
    }

    /// Builds an [`PostError::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PostError::Io {
            path: path.into(),
            source,
        }
    }

    /// True when the user's input (a file or an option) is at fault: a
    /// malformed file, a bad option, or a path that is missing, a directory
    /// where a file is expected or a file where a directory is expected.
    pub fn is_user_input(&self) -> bool {
        use std::io::ErrorKind::{IsADirectory, NotADirectory, NotFound};
        matches!(
            self,
            PostError::Input { .. } | PostError::Invalid(_) | PostError::Reference(_)
        ) || matches!(self, PostError::Io { source, .. } if matches!(source.kind(), NotFound | IsADirectory | NotADirectory))
    }
}

impl From<wetbed_io::ReadError> for PostError {
    fn from(err: wetbed_io::ReadError) -> Self {
        match err {
            wetbed_io::ReadError::Io { path, source } => PostError::Io { path, source },
            wetbed_io::ReadError::Invalid { path, message } => PostError::Input { path, message },
        }
    }
}
