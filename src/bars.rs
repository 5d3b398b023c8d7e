//! A study's progress drawn as terminal bars: one for the study, one per
//! running case, and a line above them as each case ends (on stderr alone
//! when there is no terminal, so a batch job's log keeps every case).

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use wetbed_study::progress::{CaseProgress, StudyProgress};
use wetbed_study::runner::CaseOutcome;

/// The bars of one study run.
pub struct StudyBars {
    all: MultiProgress,
    study: ProgressBar,
}

impl StudyBars {
    /// Bars on stderr (hidden when it is not a terminal).
    pub fn new() -> Self {
        let all = MultiProgress::new();
        let study = all.add(ProgressBar::new(0));
        study.set_style(style(
            "{prefix:>12} [{bar:30}] {pos}/{len} cases {msg} ({elapsed})",
        ));
        study.set_prefix("study");
        StudyBars { all, study }
    }

    fn line(&self, text: &str) {
        if self.all.is_hidden() {
            eprintln!("{text}");
        } else {
            let _ = self.all.println(text);
        }
    }
}

impl StudyProgress for StudyBars {
    fn study_started(&self, cases: usize) {
        self.study.set_length(cases as u64);
    }

    fn case_started(&self, id: &str) -> Box<dyn CaseProgress + '_> {
        let bar = self.all.insert_before(&self.study, ProgressBar::new(1000));
        bar.set_style(style("{prefix:>12} [{bar:30}] {msg}"));
        bar.set_prefix(short(id));
        Box::new(CaseBar {
            all: &self.all,
            bar,
        })
    }

    fn case_ended(&self, _outcome: &CaseOutcome, line: &str, failed_so_far: usize) {
        self.study.inc(1);
        self.line(line);
        if failed_so_far > 0 {
            self.study.set_message(format!("({failed_so_far} failed)"));
        }
    }

    fn warn(&self, line: &str) {
        self.all.suspend(|| eprintln!("{line}"));
    }

    fn study_ended(&self) {
        self.study.finish();
    }
}

/// One running case's bar, removed when the case ends.
struct CaseBar<'a> {
    all: &'a MultiProgress,
    bar: ProgressBar,
}

impl CaseProgress for CaseBar<'_> {
    fn message(&self, text: &str) {
        self.bar.set_message(text.to_string());
    }

    fn fraction(&self, done: u64, total: u64) {
        self.bar.set_length(total);
        self.bar.set_position(done);
    }
}

impl Drop for CaseBar<'_> {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
        self.all.remove(&self.bar);
    }
}

/// A bar label that fits the terminal: the end of a long id.
fn short(id: &str) -> String {
    let chars: Vec<char> = id.chars().collect();
    match chars.len() {
        n if n > 32 => format!("…{}", chars[n - 31..].iter().collect::<String>()),
        _ => id.to_string(),
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("the bar templates are valid")
        .progress_chars("=> ")
}
