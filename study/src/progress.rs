//! What a study shows while it runs. The library only reports; the command
//! line draws it (progress bars), and a test or a batch job can print
//! plain lines instead ([`Lines`]).

use crate::runner::CaseOutcome;

/// The progress of a whole study.
pub trait StudyProgress: Sync {
    /// The study starts with `cases` cases to bring to completion.
    fn study_started(&self, cases: usize);
    /// Case `id` starts; what it returns shows that case's own progress
    /// until it is dropped.
    fn case_started(&self, id: &str) -> Box<dyn CaseProgress + '_>;
    /// A case ended: its outcome, the one-line account of it, and how many
    /// cases have failed so far (this one included).
    fn case_ended(&self, outcome: &CaseOutcome, line: &str, failed_so_far: usize);
    /// A warning that must not be lost among the bars.
    fn warn(&self, line: &str);
    /// Every case has ended.
    fn study_ended(&self);
}

/// The progress of one case: a message and how far it is.
pub trait CaseProgress: Sync {
    /// What the case is doing (`running`, `post 3/8`, ...).
    fn message(&self, text: &str);
    /// `done` of `total` units of the current stage.
    fn fraction(&self, done: u64, total: u64);
}

/// Progress as plain lines on stderr: one per finished case and warning.
#[derive(Debug, Default, Clone, Copy)]
pub struct Lines;

impl StudyProgress for Lines {
    fn study_started(&self, _cases: usize) {}

    fn case_started(&self, _id: &str) -> Box<dyn CaseProgress + '_> {
        Box::new(Lines)
    }

    fn case_ended(&self, _outcome: &CaseOutcome, line: &str, _failed_so_far: usize) {
        eprintln!("{line}");
    }

    fn warn(&self, line: &str) {
        eprintln!("{line}");
    }

    fn study_ended(&self) {}
}

impl CaseProgress for Lines {
    fn message(&self, _text: &str) {}

    fn fraction(&self, _done: u64, _total: u64) {}
}
