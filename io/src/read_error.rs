//! Why a file of one of wetbed's contracts could not be read.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// A contract file that could not be read: the file system, or its content
/// (the message names the line or the key, and what was expected).
#[derive(Debug)]
pub enum ReadError {
    /// Opening or reading the file failed.
    Io {
        /// The file.
        path: PathBuf,
        /// What the file system said.
        source: io::Error,
    },
    /// The file is there but is not what the contract says.
    Invalid {
        /// The file.
        path: PathBuf,
        /// Where and what was expected.
        message: String,
    },
}

impl ReadError {
    /// A file-system error reading `path`.
    pub fn io(path: &Path, source: io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// `path`'s content is wrong: `message` says where and what was expected.
    pub fn invalid(path: &Path, message: impl fmt::Display) -> Self {
        Self::Invalid {
            path: path.to_path_buf(),
            message: message.to_string(),
        }
    }

    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. } | Self::Invalid { path, .. } => path,
        }
    }

    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, Self::Io { source, .. } if source.kind() == io::ErrorKind::NotFound)
    }

    /// What went wrong, without the file's name.
    pub fn message(&self) -> String {
        match self {
            Self::Io { source, .. } => source.to_string(),
            Self::Invalid { message, .. } => message.clone(),
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path().display(), self.message())
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Invalid { .. } => None,
        }
    }
}

/// Reads `path` as text, refusing a file larger than `max_bytes` (a file
/// that big is not this contract's and is not read into memory).
pub fn read_text(path: &Path, max_bytes: u64, what: &str) -> Result<String, ReadError> {
    let size = std::fs::metadata(path)
        .map_err(|e| ReadError::io(path, e))?
        .len();
    if size > max_bytes {
        return Err(ReadError::invalid(
            path,
            format!("{size} bytes: too large for a {what} (at most {max_bytes} bytes expected)"),
        ));
    }
    std::fs::read_to_string(path).map_err(|e| ReadError::io(path, e))
}

/// Parses `text`, read from `path`, as JSON; a syntax or type error names
/// the line and the column.
pub fn parse_json<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, ReadError> {
    serde_json::from_str(text).map_err(|e| {
        ReadError::invalid(
            path,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })
}

/// A read whose file may rightly be absent: `Ok(None)` when it does not
/// exist, every other error kept.
pub trait Found<T> {
    /// The value, `None` for a missing file.
    fn found(self) -> Result<Option<T>, ReadError>;
}

impl<T> Found<T> for Result<T, ReadError> {
    fn found(self) -> Result<Option<T>, ReadError> {
        match self {
            Ok(value) => Ok(Some(value)),
            Err(e) if e.is_not_found() => Ok(None),
            Err(e) => Err(e),
        }
    }
}
