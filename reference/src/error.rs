//! The one error type of the crate: every message names what was wrong and
//! where (file, line, column), so the binary can print it as is.

use std::path::PathBuf;

/// Everything that can go wrong when reference data are named, read or
/// evaluated. All variants are caused by the user's input (a path, a name,
/// a number), except [`ReferenceError::Io`] which may also be the machine's.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// A file or folder could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },

    /// A profile file does not hold two columns of numbers.
    #[error("{file}:{line}:{column}: {message}")]
    Parse {
        /// The file, as the user named it (or the built-in label).
        file: String,
        /// 1-based line number.
        line: usize,
        /// 1-based character column of the offending token (1 for whole-line
        /// problems).
        column: usize,
        /// What was expected and what was found.
        message: String,
    },

    /// The checksum list itself is malformed (only possible for a damaged
    /// build or a user-supplied list).
    #[error("checksum list line {line}: {message}")]
    ChecksumList {
        /// 1-based line number in the list.
        line: usize,
        /// What was expected.
        message: String,
    },

    /// A reference spec is neither a built-in name, `stoker[:t,...]`, nor an
    /// existing path.
    #[error(
        "unknown reference '{spec}': expected one of {known}, stoker, stoker:T1,T2,... \
         (times in s), or a path to SPHERIC archive files (no such file or folder)"
    )]
    UnknownReference {
        /// The spec as given.
        spec: String,
        /// The built-in names, comma-separated.
        known: String,
    },

    /// A file is neither a genuine archive file nor named like one, so its
    /// time is unknown.
    #[error(
        "{}: cannot tell which SPHERIC profile this is: its checksum is not in the \
         archive list and its name is not one of d18_1.dat..d18_7.dat, d38_1.dat..d38_8.dat",
        path.display()
    )]
    UnnamedProfile {
        /// The file.
        path: PathBuf,
    },

    /// A folder holds no file named like an archive profile.
    #[error(
        "{}: no SPHERIC profile files in this folder (expected names d18_1.dat..d18_7.dat \
         or d38_1.dat..d38_8.dat)",
        path.display()
    )]
    EmptyFolder {
        /// The folder.
        path: PathBuf,
    },

    /// Two files were given for the same archive profile.
    #[error("{} and {}: both are profile {label}; give each profile once", first.display(), second.display())]
    DuplicateProfile {
        /// The archive label (`d38_3`).
        label: String,
        /// The first file.
        first: PathBuf,
        /// The second file.
        second: PathBuf,
    },

    /// Files of both channel depths (d18 and d38) were mixed in one set.
    #[error("the files mix channel depths {first} m and {second} m; a reference set has one depth")]
    MixedDepths {
        /// The depth of the first file, m.
        first: f64,
        /// The other depth, m.
        second: f64,
    },

    /// The reference set is for another channel depth than the run.
    #[error("reference '{name}' is for channel depth d = {set_depth} m, not d = {depth} m")]
    DepthMismatch {
        /// The set's name.
        name: String,
        /// The set's depth, m.
        set_depth: f64,
        /// The depth asked for, m.
        depth: f64,
    },

    /// A time in `stoker:t1,t2,...` is not a positive number of seconds.
    #[error("'{spec}': item {index} '{item}' is not a positive time in seconds")]
    BadTime {
        /// The whole spec.
        spec: String,
        /// 1-based item number.
        index: usize,
        /// The item as written.
        item: String,
    },

    /// A time in `stoker:t1,t2,...` is not after the one before it.
    #[error(
        "'{spec}': item {index} '{item}' is not after item {} ({previous} s): list the times in increasing order", index - 1
    )]
    TimesOutOfOrder {
        /// The whole spec.
        spec: String,
        /// 1-based item number.
        index: usize,
        /// The item as written.
        item: String,
        /// The time of the item before, s.
        previous: f64,
    },

    /// The Stoker solution was asked for impossible depths.
    #[error("Stoker solution: {0}")]
    Stoker(String),
}
