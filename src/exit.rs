//! Error classes and the exit codes the command line promises.
//!
//! | code | meaning |
//! | --- | --- |
//! | 0 | success |
//! | 1 | internal error (a bug, an I/O failure that is not the user's input), or a check that found differences (`wetbed snapshot --check`) |
//! | 2 | bad input or usage: a file, flag or value the user gave is wrong |
//! | 3 | a simulation blew up (NaN, particle out of the domain, density bound) |

use std::fmt;
use std::process::ExitCode;

/// Exit code for bad input or usage (clap uses 2 for usage errors too).
pub const BAD_INPUT: u8 = 2;
/// Exit code for a simulation that blew up.
pub const BLOW_UP: u8 = 3;
/// Exit code for anything else.
pub const INTERNAL: u8 = 1;

/// Marks an error as the user's input being wrong (exit code 2).
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Marks an error as a simulation blow-up (exit code 3).
#[derive(Debug)]
pub struct BlowUp(pub String);

impl fmt::Display for BlowUp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BlowUp {}

/// Wraps any error as bad input: `reader(path).map_err(bad_input)?`.
pub fn bad_input(err: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(err.to_string()))
}

/// Wraps any error as a blow-up.
#[allow(dead_code)]
pub fn blow_up(err: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BlowUp(err.to_string()))
}

/// Prints the error on one line (with its causes) and picks the exit code.
pub fn report(err: &anyhow::Error) -> ExitCode {
    eprintln!("error: {err:#}");
    let user_input = |e: &(dyn std::error::Error + 'static)| {
        e.is::<BadInput>() || matches!(e.downcast_ref(), Some(wetbed_study::StudyError::Input(_)))
    };
    let code = if err.chain().any(user_input) {
        BAD_INPUT
    } else if err.chain().any(|e| e.is::<BlowUp>()) {
        BLOW_UP
    } else {
        INTERNAL
    };
    ExitCode::from(code)
}
