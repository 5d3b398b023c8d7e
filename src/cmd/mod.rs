//! One module per subcommand: its clap arguments and its `execute`.

pub mod bench;
pub mod bench_case;
pub mod bench_post;
pub mod bench_solver;
pub mod calibrate;
pub mod demo;
pub mod post;
pub mod reference;
pub mod report;
pub mod run;
pub mod snapshot;
pub mod study;
