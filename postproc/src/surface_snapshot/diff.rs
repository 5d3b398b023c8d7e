//! Where two surface snapshots differ: times matched within the time
//! tolerance, points by x, eta compared with a tolerance.

use std::fmt;

use super::*;

/// One element of the merge of two sorted lists.
pub(super) enum Paired<'a, T> {
    Both(&'a T, &'a T),
    Left(&'a T),
    Right(&'a T),
}

/// Walks two lists sorted by a key, pairing elements whose keys differ by
/// at most `slop` (`delta(l, r)` = key(l) - key(r)).
pub(super) fn merge<'a, T>(
    left: &'a [T],
    right: &'a [T],
    delta: impl Fn(&T, &T) -> f64,
    slop: f64,
    mut visit: impl FnMut(Paired<'a, T>),
) {
    let (mut i, mut j) = (0, 0);
    while i < left.len() || j < right.len() {
        match (left.get(i), right.get(j)) {
            (Some(l), Some(r)) if delta(l, r).abs() <= slop => {
                visit(Paired::Both(l, r));
                i += 1;
                j += 1;
            }
            (Some(l), Some(r)) if delta(l, r) < 0.0 => {
                visit(Paired::Left(l));
                i += 1;
            }
            (Some(l), None) => {
                visit(Paired::Left(l));
                i += 1;
            }
            (_, Some(r)) => {
                visit(Paired::Right(r));
                j += 1;
            }
            (None, None) => unreachable!("the loop runs while one list has elements"),
        }
    }
}

/// One place where two snapshots differ.
#[derive(Debug, Clone, PartialEq)]
pub enum SnapshotDifference {
    /// eta differs by more than the tolerance, or only one side has water.
    Eta {
        /// Time, s (the snapshot's).
        t: f64,
        /// x, m.
        x: f64,
        /// eta in the snapshot, m.
        expected: Option<f64>,
        /// eta of the run, m.
        actual: Option<f64>,
    },
    /// A point only one side has (another window or step).
    Point {
        /// Time, s.
        t: f64,
        /// x, m.
        x: f64,
        /// True when the snapshot has it, false when the run has it.
        in_snapshot: bool,
    },
    /// A time only one side has.
    Time {
        /// Time, s.
        t: f64,
        /// True when the snapshot has it, false when the run has it.
        in_snapshot: bool,
    },
}

impl SnapshotDifference {
    /// How far eta moved, m (`None` unless both sides have water).
    pub fn eta_change(&self) -> Option<f64> {
        match self {
            SnapshotDifference::Eta {
                expected: Some(e),
                actual: Some(a),
                ..
            } => Some(a - e),
            _ => None,
        }
    }
}

impl fmt::Display for SnapshotDifference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let side = |in_snapshot: bool| {
            if in_snapshot {
                "in the snapshot, not in the run"
            } else {
                "in the run, not in the snapshot"
            }
        };
        match *self {
            SnapshotDifference::Eta {
                t,
                x,
                expected,
                actual,
            } => {
                write!(f, "t = {t:.6} s, x = {x:.4} m: ")?;
                match (expected, actual) {
                    (Some(e), Some(a)) => write!(
                        f,
                        "eta {e:.4} m in the snapshot, {a:.4} m now ({:+.4} m)",
                        a - e
                    ),
                    (Some(e), None) => write!(f, "water (eta {e:.4} m) in the snapshot, none now"),
                    (None, Some(a)) => write!(f, "no water in the snapshot, eta {a:.4} m now"),
                    (None, None) => write!(f, "no water on either side"),
                }
            }
            SnapshotDifference::Point { t, x, in_snapshot } => {
                write!(f, "t = {t:.6} s, x = {x:.4} m: {}", side(in_snapshot))
            }
            SnapshotDifference::Time { t, in_snapshot } => {
                write!(f, "t = {t:.6} s: {}", side(in_snapshot))
            }
        }
    }
}

/// The outcome of [`SurfaceSnapshot::compare`].
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotDiff {
    /// Points compared (present on both sides).
    pub compared: usize,
    /// The tolerance, m.
    pub tolerance: f64,
    /// Every difference, by time and x.
    pub differences: Vec<SnapshotDifference>,
}

/// The most differences [`SnapshotDiff`]'s text lists one by one.
const LISTED_DIFFERENCES: usize = 40;

impl SnapshotDiff {
    /// True when the snapshots agree within the tolerance.
    pub fn is_empty(&self) -> bool {
        self.differences.is_empty()
    }

    /// The first line of the text: how many points differ, the largest change.
    pub fn summary(&self) -> String {
        let largest = self
            .differences
            .iter()
            .filter_map(|d| d.eta_change().map(|c| (c, d)))
            .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
        let count = |kind: fn(&SnapshotDifference) -> bool| {
            self.differences.iter().filter(|d| kind(d)).count()
        };
        let etas = count(|d| matches!(d, SnapshotDifference::Eta { .. }));
        let points = count(|d| matches!(d, SnapshotDifference::Point { .. }));
        let times = count(|d| matches!(d, SnapshotDifference::Time { .. }));
        let mut text = format!(
            "{etas} of {} points differ by more than {} m",
            self.compared, self.tolerance
        );
        if let Some((change, SnapshotDifference::Eta { t, x, .. })) = largest {
            text.push_str(&format!(
                " (largest {change:+.4} m at t = {t:.6} s, x = {x:.4} m)"
            ));
        }
        for (n, what) in [(points, "point"), (times, "time")] {
            if n > 0 {
                let plural = if n == 1 { "" } else { "s" };
                text.push_str(&format!("; {n} {what}{plural} on one side only"));
            }
        }
        text
    }

    pub(super) fn compare_points(&mut self, expected: &SnapshotTime, actual: &SnapshotTime) {
        let t = expected.t;
        let tolerance = self.tolerance;
        let mut found = Vec::new();
        let mut compared = 0;
        merge(
            &expected.points,
            &actual.points,
            |e, a| e.0 - a.0,
            0.5 * SNAPSHOT_ROUNDING,
            |pair| match pair {
                Paired::Both(&(x, e), &(_, a)) => {
                    compared += 1;
                    let differs = match (e, a) {
                        (Some(e), Some(a)) => (a - e).abs() > tolerance + 1e-9,
                        (None, None) => false,
                        _ => true,
                    };
                    if differs {
                        found.push(SnapshotDifference::Eta {
                            t,
                            x,
                            expected: e,
                            actual: a,
                        });
                    }
                }
                Paired::Left(&(x, _)) => found.push(SnapshotDifference::Point {
                    t,
                    x,
                    in_snapshot: true,
                }),
                Paired::Right(&(x, _)) => found.push(SnapshotDifference::Point {
                    t,
                    x,
                    in_snapshot: false,
                }),
            },
        );
        self.compared += compared;
        self.differences.extend(found);
    }
}

impl fmt::Display for SnapshotDiff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.summary())?;
        for d in self.differences.iter().take(LISTED_DIFFERENCES) {
            write!(f, "\n  {d}")?;
        }
        if self.differences.len() > LISTED_DIFFERENCES {
            write!(
                f,
                "\n  ... and {} more",
                self.differences.len() - LISTED_DIFFERENCES
            )?;
        }
        Ok(())
    }
}
