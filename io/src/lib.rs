//! `wetbed-io`: the files wetbed writes and reads, each in one home.
//!
//! - [`atomic`]: the one durable writer every result file goes through.
//! - [`layout`]: the names of the files and folders of a run, its
//!   post-processing and a study.
//! - [`run_json`]: the run manifest (`run.json`), one type for the solver
//!   that writes it and every reader.
//! - [`probe_csv`]: the pressure probe's time series.
//! - [`locate`]: line and column of a byte offset, for error messages.
//! - [`dam_break`]: the tank every file is laid out in (g, gate, water).
//!
//! It depends on no other wetbed crate, so every crate (the solver and the
//! post-processor included, which must not depend on each other) can use
//! it without a new arrow between them. The metrics file is the
//! post-processor's (`wetbed_postproc::metrics`), which every reader of it
//! already depends on.

#![warn(missing_docs)]

pub mod atomic;
pub mod dam_break;
pub mod layout;
pub mod locate;
pub mod probe_csv;
pub mod read_error;
pub mod run_json;

pub use atomic::{
    Pending, TEMPORARY_PREFIX, WriteError, sync_directory, write_atomically, write_bytes_atomically,
};
pub use locate::line_column;
pub use read_error::{Found, ReadError, parse_json, read_text};
