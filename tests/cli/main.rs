//! The command line end to end: one test binary, one module per command or
//! concern, the shared helpers and fixtures in [`support`].
//!
//! Tests that run long simulations at once share the machine with the
//! others: a module that needs its runs alone (the kill tests) takes its
//! own lock.

mod bad_input;
mod bi4;
mod blowup;
mod calibrate;
mod determinism;
mod disk;
mod foreign;
mod import;
mod kill;
mod open_questions;
mod post;
mod readings;
mod reference;
mod report_escaping;
mod run;
mod snapshot;
mod study;
mod support;
mod uncertainty;
