//! Snapshot tests of free surfaces for any code's CI: eta(x) per time on a
//! coarse x step, rounded, as a reviewable text file ([`SurfaceSnapshot`]),
//! and the comparison of two within a tolerance ([`SurfaceSnapshot::compare`]).
//!
//! The file (`wetbed snapshot --write`):
//!
//! ```text
//! # wetbed surface snapshot, format 1
//! # made by: wetbed 0.1.0, wetbed snapshot partvtk-csv --format dualsphysics-csv ...
//! # ... (what made it: the run, the reference, the grid, the step)
//! t 0.100022
//! 0.0000 0.1500
//! 0.0100 -
//! ...
//! end 3 603
//! ```
//!
//! `#` lines are the header; `t T` starts the points of time T (s); each
//! point is `x eta` (m, eta `-` where the column holds no water); the last
//! line counts the times and points, so a truncated file is told apart
//! from a shorter run.

use crate::read::{MAX_LINE_BYTES, read_lines};
use crate::{PostError, PostOptions, RunSurfaces, SurfaceTimes, eta_at, run_surfaces};
mod diff;

use diff::{Paired, merge};
pub use diff::{SnapshotDiff, SnapshotDifference};
use std::path::Path;

/// The first line of every snapshot file.
pub const SNAPSHOT_FORMAT_LINE: &str = "# wetbed surface snapshot, format 1";

/// Default x step of a snapshot, m: 1 cm, 201 points over the 2 m tank.
pub const DEFAULT_SNAPSHOT_STEP: f64 = 0.01;

/// x and eta are rounded to this, m: 0.1 mm, a tenth of the default grid
/// (eta itself is the height of a grid node, so finer digits are noise).
pub const SNAPSHOT_ROUNDING: f64 = 1e-4;

/// The smallest x step, m (x is written to 0.1 mm).
const MIN_STEP: f64 = 1e-3;

/// The most points per time: a snapshot is read by people.
const MAX_POINTS_PER_TIME: usize = 100_000;

/// The points of one time.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotTime {
    /// Time, s.
    pub t: f64,
    /// `(x, eta)`, m, by increasing x; eta `None` where no water.
    pub points: Vec<(f64, Option<f64>)>,
}

/// A free-surface snapshot: header lines (what made it) and eta(x) per time.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSnapshot {
    /// The header, one entry per `#` line after the format line (without `# `).
    pub header: Vec<String>,
    /// The times, by increasing t.
    pub times: Vec<SnapshotTime>,
}

fn rounded(v: f64) -> f64 {
    (v / SNAPSHOT_ROUNDING).round() * SNAPSHOT_ROUNDING
}

/// The free-surface snapshot of the run in `run_dir` with the post options
/// `opts`: every dump over the whole tank (`--reference none`) or the
/// reference times minus the shift over the post's window, sampled every
/// `step` m; `made_by` names what made it (written in the header).
///
/// Rust users keep such a snapshot with [insta](https://insta.rs), exactly,
/// or compare it within a tolerance with a snapshot file kept in their
/// repository:
///
/// ```no_run
/// use std::path::Path;
/// use wetbed_postproc::read::{DumpFormat, SourceOptions};
/// use wetbed_postproc::{NO_REFERENCE, PostOptions, SurfaceSnapshot, surface_snapshot};
///
/// let opts = PostOptions {
///     reference: NO_REFERENCE.into(),
///     source: SourceOptions {
///         format: DumpFormat::DualSphysicsCsv,
///         tank: Some((0.0, 2.0)),
///         ..SourceOptions::default()
///     },
///     ..PostOptions::default()
/// };
/// let snapshot = surface_snapshot(Path::new("out/partcsv"), &opts, 0.01, "my-code's tests")?;
/// // Exactly: insta keeps the text under tests/snapshots/ and shows any change as a diff.
/// insta::assert_snapshot!("dam_break_surface", snapshot.to_text());
/// // Within 2 mm, against a file written by `wetbed snapshot --write`:
/// let expected = SurfaceSnapshot::read(Path::new("tests/dam-break.snapshot"))?;
/// let diff = expected.compare(&snapshot, 0.002, opts.time_tolerance)?;
/// assert!(diff.is_empty(), "{diff}");
/// # Ok::<(), wetbed_postproc::PostError>(())
/// ```
pub fn surface_snapshot(
    run_dir: &Path,
    opts: &PostOptions,
    step: f64,
    made_by: &str,
) -> Result<SurfaceSnapshot, PostError> {
    check_step(step)?;
    let surfaces = run_surfaces(run_dir, opts, SurfaceTimes::Compared)?;
    SurfaceSnapshot::of(&surfaces, step, made_by)
}

fn check_step(step: f64) -> Result<(), PostError> {
    if step.is_finite() && step >= MIN_STEP {
        Ok(())
    } else {
        Err(PostError::Invalid(format!(
            "--step must be a length of at least {MIN_STEP} m, got {step}"
        )))
    }
}

impl SurfaceSnapshot {
    /// The snapshot of `surfaces`: eta ([`eta_at`]) at the multiples of
    /// `step` (m) within the grid's columns, x and eta rounded to
    /// [`SNAPSHOT_ROUNDING`].
    pub fn of(surfaces: &RunSurfaces, step: f64, made_by: &str) -> Result<Self, PostError> {
        check_step(step)?;
        let spec = &surfaces.spec;
        let (x0, x1) = (spec.x(0), spec.x(spec.nx - 1));
        let first = (x0 / step - 1e-9).ceil() as i64;
        let last = (x1 / step + 1e-9).floor() as i64;
        let count = (last - first + 1).max(0) as usize;
        if count == 0 || count > MAX_POINTS_PER_TIME {
            return Err(PostError::Invalid(format!(
                "--step {step} m gives {count} points over x = {x0} .. {x1} m: expected 1 to {MAX_POINTS_PER_TIME}"
            )));
        }
        let xs: Vec<f64> = (first..=last).map(|m| m as f64 * step).collect();
        let times = surfaces
            .frames
            .iter()
            .map(|frame| SnapshotTime {
                t: frame.t,
                points: xs
                    .iter()
                    .map(|&x| (rounded(x), eta_at(spec, &frame.eta, x).map(rounded)))
                    .collect(),
            })
            .collect();
        let window = spec.window();
        let reference = match (&surfaces.reference, surfaces.shift) {
            (Some(r), Some(shift)) => format!("reference {}, shift {shift} s", r.name),
            _ => format!("reference {}", crate::NO_REFERENCE),
        };
        let header = vec![
            format!("made by: {made_by}"),
            format!("{} times; {reference}", surfaces.frames.len()),
            format!(
                "grid {} m over x {} .. {} m, y {} .. {} m; d0 {} m, ARC radius {} m",
                spec.dx,
                window[0],
                window[1],
                window[2],
                window[3],
                surfaces.d0,
                surfaces.params.radius
            ),
            format!(
                "eta(x) in m every {step} m, rounded to {SNAPSHOT_ROUNDING} m (\"-\": no water in the column); t in s"
            ),
        ];
        Ok(SurfaceSnapshot { header, times })
    }

    /// The number of points over all times.
    pub fn point_count(&self) -> usize {
        self.times.iter().map(|t| t.points.len()).sum()
    }

    /// The snapshot as text (the file format of the module doc).
    pub fn to_text(&self) -> String {
        let mut text = format!("{SNAPSHOT_FORMAT_LINE}\n");
        for line in &self.header {
            text.push_str(&format!("# {line}\n"));
        }
        for time in &self.times {
            text.push_str(&format!("t {:.6}\n", time.t));
            for (x, eta) in &time.points {
                match eta {
                    Some(eta) => text.push_str(&format!("{x:.4} {eta:.4}\n")),
                    None => text.push_str(&format!("{x:.4} -\n")),
                }
            }
        }
        text.push_str(&format!(
            "end {} {}\n",
            self.times.len(),
            self.point_count()
        ));
        text
    }

    /// Writes [`Self::to_text`] to `path` (atomically).
    pub fn write(&self, path: &Path) -> Result<(), PostError> {
        crate::output::write_text(path, &self.to_text())
    }

    /// Reads a snapshot file; a malformed one is an error naming the file
    /// and the line.
    pub fn read(path: &Path) -> Result<Self, PostError> {
        let lines = read_lines(path, MAX_LINE_BYTES, usize::MAX)?;
        Self::parse(path, &lines)
    }

    /// Parses the lines of a snapshot file; `path` names it in errors.
    pub fn parse(path: &Path, lines: &[String]) -> Result<Self, PostError> {
        let fail =
            |n: usize, message: String| PostError::input(path, format!("line {n}: {message}"));
        let Some(first) = lines.first() else {
            return Err(PostError::input(
                path,
                "empty file: expected a snapshot written by `wetbed snapshot --write`",
            ));
        };
        if first.trim_end() != SNAPSHOT_FORMAT_LINE {
            return Err(fail(
                1,
                format!(
                    "expected `{SNAPSHOT_FORMAT_LINE}` (a file written by `wetbed snapshot --write`), found {:?}",
                    first.chars().take(60).collect::<String>()
                ),
            ));
        }
        let mut snapshot = SurfaceSnapshot {
            header: Vec::new(),
            times: Vec::new(),
        };
        let mut end = None;
        for (index, raw) in lines.iter().enumerate().skip(1) {
            let n = index + 1;
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            if end.is_some() {
                return Err(fail(n, format!("found {line:?} after the `end` line")));
            }
            if let Some(comment) = line.strip_prefix('#') {
                snapshot.header.push(comment.trim().to_string());
                continue;
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            match fields[..] {
                ["t", t] => snapshot
                    .push_time(number(t).ok_or_else(|| {
                        fail(
                            n,
                            format!("expected `t TIME` with the time in s, found {line:?}"),
                        )
                    })?)
                    .map_err(|m| fail(n, m))?,
                ["end", times, points] => {
                    let counts = (times.parse::<usize>(), points.parse::<usize>());
                    let (Ok(times), Ok(points)) = counts else {
                        return Err(fail(
                            n,
                            format!("expected `end TIMES POINTS`, found {line:?}"),
                        ));
                    };
                    end = Some((n, times, points));
                }
                [x, eta] => {
                    let x = number(x).ok_or_else(|| {
                        fail(n, format!("column 1: expected x in m, found {x:?}"))
                    })?;
                    let eta = match eta {
                        "-" => None,
                        _ => Some(number(eta).ok_or_else(|| {
                            fail(
                                n,
                                format!("column 2: expected eta in m or `-`, found {eta:?}"),
                            )
                        })?),
                    };
                    snapshot.push_point(x, eta).map_err(|m| fail(n, m))?;
                }
                _ => {
                    return Err(fail(
                        n,
                        format!("expected `t TIME`, `x eta` or `end TIMES POINTS`, found {line:?}"),
                    ));
                }
            }
        }
        snapshot.check_end(path, lines.len(), end)?;
        Ok(snapshot)
    }

    fn push_time(&mut self, t: f64) -> Result<(), String> {
        if let Some(last) = self.times.last() {
            if last.points.is_empty() {
                return Err(format!("time {} has no points", last.t));
            }
            if t <= last.t {
                return Err(format!(
                    "time {t} s does not follow {} s: expected increasing times",
                    last.t
                ));
            }
        }
        self.times.push(SnapshotTime {
            t,
            points: Vec::new(),
        });
        Ok(())
    }

    fn push_point(&mut self, x: f64, eta: Option<f64>) -> Result<(), String> {
        let Some(time) = self.times.last_mut() else {
            return Err("a point before the first `t TIME` line".into());
        };
        if let Some(&(last, _)) = time.points.last()
            && x <= last
        {
            return Err(format!(
                "x = {x} m does not follow {last} m: expected increasing x"
            ));
        }
        time.points.push((x, eta));
        Ok(())
    }

    fn check_end(
        &self,
        path: &Path,
        line_count: usize,
        end: Option<(usize, usize, usize)>,
    ) -> Result<(), PostError> {
        let Some((n, times, points)) = end else {
            return Err(PostError::input(
                path,
                format!(
                    "truncated: no `end TIMES POINTS` line after line {line_count} (expected as the last line)"
                ),
            ));
        };
        if let Some(last) = self.times.last().filter(|t| t.points.is_empty()) {
            return Err(PostError::input(
                path,
                format!("line {n}: time {} has no points", last.t),
            ));
        }
        if (times, points) != (self.times.len(), self.point_count()) || times == 0 {
            return Err(PostError::input(
                path,
                format!(
                    "line {n}: `end` counts {times} times and {points} points, the file has {} and {} (truncated or edited?)",
                    self.times.len(),
                    self.point_count()
                ),
            ));
        }
        Ok(())
    }

    /// Compares `actual` with this snapshot (the expected one): times
    /// matched within `time_tolerance` (s), points by x; a point differs
    /// when its eta differs by more than `tolerance` (m) or only one side
    /// has water there.
    pub fn compare(
        &self,
        actual: &SurfaceSnapshot,
        tolerance: f64,
        time_tolerance: f64,
    ) -> Result<SnapshotDiff, PostError> {
        for (name, value) in [
            ("--tolerance", tolerance),
            ("time tolerance", time_tolerance),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PostError::Invalid(format!(
                    "{name} must be >= 0 and finite, got {value}"
                )));
            }
        }
        let mut diff = SnapshotDiff {
            compared: 0,
            tolerance,
            differences: Vec::new(),
        };
        let time_slop = time_tolerance + 0.5e-6; // times are written to 1e-6 s
        merge(
            &self.times,
            &actual.times,
            |e, a| e.t - a.t,
            time_slop,
            |pair| match pair {
                Paired::Both(e, a) => diff.compare_points(e, a),
                Paired::Left(e) => diff.differences.push(SnapshotDifference::Time {
                    t: e.t,
                    in_snapshot: true,
                }),
                Paired::Right(a) => diff.differences.push(SnapshotDifference::Time {
                    t: a.t,
                    in_snapshot: false,
                }),
            },
        );
        Ok(diff)
    }
}

fn number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().filter(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(x, eta)` points of one time.
    type Points<'a> = &'a [(f64, Option<f64>)];

    fn snapshot(times: &[(f64, Points)]) -> SurfaceSnapshot {
        SurfaceSnapshot {
            header: vec!["made by: a test".into()],
            times: times
                .iter()
                .map(|(t, p)| SnapshotTime {
                    t: *t,
                    points: p.to_vec(),
                })
                .collect(),
        }
    }

    fn lines(text: &str) -> Vec<String> {
        text.lines().map(str::to_string).collect()
    }

    #[test]
    fn the_text_reads_back_as_itself() {
        let s = snapshot(&[
            (0.1, &[(0.0, Some(0.15)), (0.01, None)]),
            (0.200026, &[(0.0, Some(0.1234)), (0.01, Some(0.038))]),
        ]);
        let text = s.to_text();
        assert!(text.starts_with(SNAPSHOT_FORMAT_LINE), "{text}");
        assert!(
            text.contains("t 0.200026\n0.0000 0.1234\n0.0100 0.0380\nend 2 4\n"),
            "{text}"
        );
        let back = SurfaceSnapshot::parse(Path::new("s"), &lines(&text)).unwrap();
        assert_eq!(back, s);
    }

    /// eta 0.0380 against 0.0400 is 2 mm: within a 2 mm tolerance, not
    /// within 1.9 mm; water against none always differs; a time only one
    /// side has is named.
    #[test]
    fn differences_name_time_and_x_and_the_change() {
        let expected = snapshot(&[
            (0.1, &[(1.0, Some(0.038)), (1.01, Some(0.05))]),
            (0.2, &[(1.0, Some(0.04))]),
        ]);
        let actual = snapshot(&[(0.10002, &[(1.0, Some(0.040)), (1.01, None)])]);
        let diff = expected.compare(&actual, 0.002, 1e-4).unwrap();
        assert_eq!(diff.compared, 2);
        assert_eq!(
            diff.differences,
            [
                SnapshotDifference::Eta {
                    t: 0.1,
                    x: 1.01,
                    expected: Some(0.05),
                    actual: None
                },
                SnapshotDifference::Time {
                    t: 0.2,
                    in_snapshot: true
                }
            ]
        );
        let diff = expected.compare(&actual, 0.0019, 1e-4).unwrap();
        let text = diff.to_string();
        assert!(
            text.starts_with("2 of 2 points differ by more than 0.0019 m (largest +0.0020 m at t = 0.100000 s, x = 1.0000 m); 1 time on one side only"),
            "{text}"
        );
        assert!(text.contains("\n  t = 0.100000 s, x = 1.0000 m: eta 0.0380 m in the snapshot, 0.0400 m now (+0.0020 m)"), "{text}");
        assert!(
            text.contains("\n  t = 0.200000 s: in the snapshot, not in the run"),
            "{text}"
        );
        assert!(expected.compare(&actual, f64::NAN, 1e-4).is_err());
    }

    #[test]
    fn malformed_files_are_refused_with_the_line() {
        let good = snapshot(&[(0.1, &[(0.0, Some(0.15)), (0.01, None)])]).to_text();
        let err = |text: &str| {
            SurfaceSnapshot::parse(Path::new("snap.txt"), &lines(text))
                .unwrap_err()
                .to_string()
        };
        assert!(err("").contains("snap.txt: empty file"), "{}", err(""));
        assert!(err("x y\n").contains("snap.txt: line 1: expected `# wetbed surface snapshot"));
        let truncated = good.replace("end 1 2\n", "");
        assert!(
            err(&truncated).contains("truncated: no `end TIMES POINTS` line"),
            "{}",
            err(&truncated)
        );
        let cut = good.replace("0.0100 -\nend 1 2\n", "0.0100\n");
        assert!(
            err(&cut).contains("line 5: expected `t TIME`, `x eta`"),
            "{}",
            err(&cut)
        );
        let nan = good.replace("0.0000 0.1500", "0.0000 NaN");
        assert!(
            err(&nan).contains("line 4: column 2: expected eta in m or `-`, found \"NaN\""),
            "{}",
            err(&nan)
        );
        let counts = good.replace("end 1 2", "end 1 3");
        assert!(err(&counts).contains("`end` counts 1 times and 3 points, the file has 1 and 2"));
        let order = good.replace("0.0100 -", "0.0000 -");
        assert!(
            err(&order).contains("line 5: x = 0 m does not follow 0 m"),
            "{}",
            err(&order)
        );
        let early = good.replace("t 0.100000\n", "");
        assert!(err(&early).contains("a point before the first `t TIME` line"));
        let after = format!("{good}0.5 0.1\n");
        assert!(err(&after).contains("after the `end` line"));
    }
}
