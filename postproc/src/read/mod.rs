//! Reading dumps: wetbed's own (Parquet + `run.json`, contracts 2 and 3) and
//! foreign ones (CSV with a column mapping, DualSPHysics PartVTK CSV,
//! DualSPHysics' own `.bi4` output folder, VTK).
//!
//! Every reader returns only the fluid particles as a [`Snapshot`] and
//! names the file, the line and column, and what was expected when the
//! input is malformed.

mod bi4;
mod columns;
mod delimited;
mod named;
mod parquet;
mod vtk;

pub use bi4::{
    Bi4Case, HEAD_FILE as BI4_HEAD_FILE, bi4_time, is_bi4_part_file, read_bi4_head, read_bi4_part,
    tait_pressure,
};
pub use columns::{ColumnMap, Preset};
pub use delimited::{read_csv_dump, read_dualsphysics_csv};
pub use named::{FORMATS, parse_number_list, parse_tank};
pub use parquet::read_wetbed_dump;
pub use vtk::read_vtk_dump;
pub use wetbed_io::run_json::Gate;

use crate::{PostError, Segment, Snapshot, Walls};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use wetbed_io::run_json::RunManifest;

/// The longest line the text readers accept, bytes. A dump row or header
/// is well under 1 kB; a longer line (a binary file, a 2 GB header) is
/// refused after this many bytes instead of being read into memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The first `max_lines` lines of a text file (without their `\n` or
/// `\r\n`), each read with a bound of `max_line` bytes: a longer line is an
/// error naming its line number, and no more than `max_line + 2` bytes of
/// it are ever held.
pub(crate) fn read_lines(
    path: &Path,
    max_line: usize,
    max_lines: usize,
) -> Result<Vec<String>, PostError> {
    let file = std::fs::File::open(path).map_err(|e| PostError::io(path, e))?;
    let mut reader = std::io::BufReader::new(file);
    let mut lines = Vec::new();
    let mut buf = Vec::new();
    while lines.len() < max_lines {
        buf.clear();
        // Room for the line, its `\r\n` and one byte that tells it is longer.
        let n = std::io::Read::take(&mut reader, max_line as u64 + 2)
            .read_until(b'\n', &mut buf)
            .map_err(|e| PostError::io(path, e))?;
        if n == 0 {
            break;
        }
        if buf.last() == Some(&b'\n') {
            buf.pop();
            if buf.last() == Some(&b'\r') {
                buf.pop();
            }
        }
        let number = lines.len() + 1;
        if buf.len() > max_line {
            return Err(PostError::input(
                path,
                format!(
                    "line {number}: longer than {max_line} bytes: expected a text table (is this a binary file?)"
                ),
            ));
        }
        let line = String::from_utf8(std::mem::take(&mut buf))
            .map_err(|e| PostError::input(path, format!("line {number}: not UTF-8 text: {e}")))?;
        lines.push(line);
    }
    Ok(lines)
}

/// The format of the dumps of a run directory.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum DumpFormat {
    /// wetbed's own: `run.json` + `dumps/*.parquet`.
    #[default]
    Wetbed,
    /// CSV files with a column mapping.
    Csv(ColumnMap),
    /// The CSV DualSPHysics' PartVTK writes with `-savecsv` (carries its time).
    DualSphysicsCsv,
    /// DualSPHysics' own output folder: `Part_Head.ibi4` (constants, particle
    /// blocks, d0) and `Part_NNNN.bi4` frames (each carries its time).
    DualSphysicsBi4,
    /// VTK PolyData (`.vtp`) or legacy (`.vtk`) files, with a column mapping
    /// for the point-data arrays.
    Vtk(ColumnMap),
}

impl DumpFormat {
    /// The column mapping of a foreign format that has one.
    fn columns(&self) -> Option<&ColumnMap> {
        match self {
            DumpFormat::Csv(map) | DumpFormat::Vtk(map) => Some(map),
            DumpFormat::Wetbed | DumpFormat::DualSphysicsCsv | DumpFormat::DualSphysicsBi4 => None,
        }
    }

    /// The file extensions of a foreign run's snapshot files.
    fn extensions(&self) -> &'static [&'static str] {
        match self {
            DumpFormat::Wetbed => &["parquet"],
            DumpFormat::Csv(_) | DumpFormat::DualSphysicsCsv => &["csv"],
            DumpFormat::Vtk(_) => &["vtp", "vtk"],
            DumpFormat::DualSphysicsBi4 => &["bi4"],
        }
    }

    /// How to read a snapshot file's own time, for the formats whose files
    /// carry it.
    fn time_reader(&self) -> Option<TimeReader> {
        match self {
            DumpFormat::DualSphysicsCsv => Some(delimited::dualsphysics_time),
            DumpFormat::DualSphysicsBi4 => Some(bi4_time),
            DumpFormat::Wetbed | DumpFormat::Csv(_) | DumpFormat::Vtk(_) => None,
        }
    }

    /// True for a snapshot file of this format: by extension, and for bi4
    /// only the frames `Part_NNNN.bi4`.
    fn is_snapshot_file(&self, path: &Path) -> bool {
        let by_extension = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| self.extensions().contains(&e.to_ascii_lowercase().as_str()));
        by_extension && (*self != DumpFormat::DualSphysicsBi4 || is_bi4_part_file(path))
    }
}

/// Reads the time a snapshot file carries, s.
type TimeReader = fn(&Path) -> Result<f64, PostError>;

/// One dump of a run: where it is and at which time.
#[derive(Debug, Clone, PartialEq)]
pub struct DumpRef {
    /// Simulation time, s (from run.json, `--times`, or the DualSPHysics CSV itself).
    pub time: f64,
    /// The file.
    pub path: PathBuf,
}

/// A run to post-process: its dumps by time, its walls, its particle spacing.
#[derive(Debug, Clone)]
pub struct RunSource {
    /// The run directory.
    pub dir: PathBuf,
    /// The dumps, by increasing time.
    pub dumps: Vec<DumpRef>,
    /// Particle spacing d0, m, when the run states it.
    pub d0: Option<f64>,
    /// Channel water depth, m, when the run states it.
    pub depth: Option<f64>,
    /// Fixed walls.
    pub walls: Walls,
    /// The gate, when the run has one.
    pub gate: Option<Gate>,
    format: DumpFormat,
    /// The case header of a DualSPHysics bi4 folder.
    bi4_case: Option<Bi4Case>,
}

/// How to open a run directory.
#[derive(Debug, Clone, Default)]
pub struct SourceOptions {
    /// The dump format.
    pub format: DumpFormat,
    /// A file listing `file time` per line (foreign CSV and VTK dumps).
    pub times: Option<PathBuf>,
    /// Walls for foreign dumps: bed y = 0 between walls at x = X0 and X1.
    pub tank: Option<(f64, f64)>,
}

/// Height of the walls `--tank` builds, m (docs/model.md §1: wall height >= 0.30 m).
pub const TANK_WALL_HEIGHT: f64 = 0.5;

impl RunSource {
    /// Opens a run directory: wetbed's `run.json`, or a folder of foreign
    /// snapshot files with their times.
    pub fn open(dir: &Path, opts: &SourceOptions) -> Result<Self, PostError> {
        let mut source = match &opts.format {
            DumpFormat::Wetbed => Self::open_wetbed(dir)?,
            format => Self::open_foreign(dir, format, opts.times.as_deref())?,
        };
        if let Some((x0, x1)) = opts.tank {
            if x1 <= x0 || x1.is_nan() || x0.is_nan() {
                return Err(PostError::Invalid(format!(
                    "--tank {x0},{x1}: need X0 < X1"
                )));
            }
            source.walls = Walls::tank(x0, x1, TANK_WALL_HEIGHT);
        }
        source.dumps.sort_by(|a, b| a.time.total_cmp(&b.time));
        if source.dumps.is_empty() {
            return Err(PostError::input(dir, "the run has no dumps"));
        }
        if let Some(pair) = source.dumps.windows(2).find(|w| w[0].time == w[1].time) {
            // Two states at one time: which one to compare is a guess.
            let listed_in = opts.times.as_deref().unwrap_or(dir);
            return Err(PostError::input(
                listed_in,
                format!(
                    "{} and {} are both at t = {} s: expected one dump per time",
                    pair[0].path.display(),
                    pair[1].path.display(),
                    pair[0].time
                ),
            ));
        }
        Ok(source)
    }

    fn open_wetbed(dir: &Path) -> Result<Self, PostError> {
        let run: RunManifest = RunManifest::read(dir).map_err(PostError::from)?;
        let dumps = run
            .dumps
            .iter()
            .map(|d| DumpRef {
                time: d.time,
                path: dir.join(&d.file),
            })
            .collect();
        let walls = Walls {
            segments: run
                .walls
                .iter()
                .map(|w| Segment { a: w.a, b: w.b })
                .collect(),
        };
        Ok(RunSource {
            dir: dir.to_path_buf(),
            dumps,
            d0: run.d0,
            depth: run.depth(),
            walls,
            gate: run.gate,
            format: DumpFormat::Wetbed,
            bi4_case: None,
        })
    }

    fn open_foreign(
        dir: &Path,
        format: &DumpFormat,
        times: Option<&Path>,
    ) -> Result<Self, PostError> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| PostError::io(dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| format.is_snapshot_file(p))
            .collect();
        files.sort();
        if files.is_empty() {
            let pattern = match format {
                DumpFormat::DualSphysicsBi4 => "Part_NNNN.bi4".to_string(),
                _ => format!("*.{}", format.extensions().join(", *.")),
            };
            return Err(PostError::input(
                dir,
                format!("no snapshot files ({pattern}) in the folder"),
            ));
        }
        let bi4_case = match format {
            DumpFormat::DualSphysicsBi4 => Some(read_bi4_head(&bi4_head_path(dir)?)?),
            _ => None,
        };
        let dumps = match (times, format.time_reader()) {
            (Some(list), _) => read_times_file(list, dir, &files)?,
            (None, Some(time_of)) => files
                .into_iter()
                .map(|path| {
                    Ok(DumpRef {
                        time: time_of(&path)?,
                        path,
                    })
                })
                .collect::<Result<_, PostError>>()?,
            (None, None) => {
                return Err(PostError::Invalid(format!(
                    "{}: these dumps carry no time; give --times FILE with `file time` per line",
                    dir.display()
                )));
            }
        };
        Ok(RunSource {
            dir: dir.to_path_buf(),
            dumps,
            d0: bi4_case.as_ref().map(|case| case.dp),
            depth: None,
            walls: Walls::none(),
            gate: None,
            format: format.clone(),
            bi4_case,
        })
    }

    /// The walls at time `t`, s: the fixed ones plus the gate, whose lower
    /// edge is at `y_bottom_at_t0 + speed t` (contract 2).
    pub fn walls_at(&self, t: f64) -> Walls {
        let mut walls = self.walls.clone();
        if let Some(g) = &self.gate {
            let bottom = g.y_bottom_at_t0 + g.speed * t;
            if bottom < g.y_top {
                walls.segments.push(Segment {
                    a: [g.x, bottom],
                    b: [g.x, g.y_top],
                });
            }
        }
        walls
    }

    /// Reads dump `k` (fluid particles only), checked for finite positions.
    pub fn load(&self, k: usize) -> Result<Snapshot, PostError> {
        let dump = &self.dumps[k];
        let mut snap = match &self.format {
            DumpFormat::Wetbed => read_wetbed_dump(&dump.path)?,
            DumpFormat::Csv(map) => read_csv_dump(&dump.path, map)?,
            DumpFormat::DualSphysicsCsv => read_dualsphysics_csv(&dump.path)?.1,
            DumpFormat::DualSphysicsBi4 => {
                let case = self.bi4_case.as_ref().expect("opened with its head");
                read_bi4_part(&dump.path, case)?
            }
            DumpFormat::Vtk(map) => read_vtk_dump(&dump.path, map)?,
        };
        snap.time = dump.time;
        if let Some(factor) = self.format.columns().and_then(|m| m.scale) {
            for v in [&mut snap.x, &mut snap.y, &mut snap.vx, &mut snap.vy] {
                v.iter_mut().for_each(|v| *v *= factor);
            }
        }
        snap.validate(&dump.path)?;
        check_unique_ids(&snap, &dump.path)?;
        check_length_unit(&snap, &dump.path)?;
        Ok(snap)
    }
}

/// The `Part_Head.ibi4` of a DualSPHysics folder, which must be there.
fn bi4_head_path(dir: &Path) -> Result<PathBuf, PostError> {
    let path = dir.join(bi4::HEAD_FILE);
    if !path.is_file() {
        return Err(PostError::input(
            dir,
            format!(
                "no {}: expected DualSPHysics' output folder (Part_Head.ibi4 and Part_NNNN.bi4)",
                bi4::HEAD_FILE
            ),
        ));
    }
    Ok(path)
}

/// Refuses a dump in which two fluid particles share an id (interpolation
/// in time pairs particles by id), naming both rows (1-based, fluid rows
/// in file order; the CSV reader names file lines itself).
fn check_unique_ids(snap: &Snapshot, path: &Path) -> Result<(), PostError> {
    let mut row_of = std::collections::HashMap::with_capacity(snap.id.len());
    for (row, &id) in snap.id.iter().enumerate() {
        if let Some(first) = row_of.insert(id, row) {
            return Err(PostError::input(
                path,
                format!(
                    "fluid row {}: particle id {id} repeats the id of fluid row {}: expected one row per particle",
                    row + 1,
                    first + 1
                ),
            ));
        }
    }
    Ok(())
}

/// The largest extent of fluid a dump of this dam break can have, m: the
/// experiment's channel is 9.55 m long and its tank 0.15 m deep, so
/// positions spread over more than this are in another unit.
pub const MAX_PLAUSIBLE_EXTENT_M: f64 = 20.0;

/// The usual extent of the fluid, m: the channel water fills the 2 m domain.
const USUAL_EXTENT_M: f64 = 2.0;

/// Refuses a dump whose fluid spreads over more than
/// [`MAX_PLAUSIBLE_EXTENT_M`], with the likely unit (mm or cm) and the
/// `--columns` factor that converts it.
fn check_length_unit(snap: &Snapshot, path: &Path) -> Result<(), PostError> {
    let span = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let ((x0, x1), (y0, y1)) = (span(&snap.x), span(&snap.y));
    let extent = (x1 - x0).max(y1 - y0);
    if extent.is_nan() || extent <= MAX_PLAUSIBLE_EXTENT_M {
        return Ok(());
    }
    // The unit that brings the extent nearest (in ratio) to the usual 2 m:
    // mm above the geometric mean of 2 m in mm and in cm, sqrt(2000 x 200).
    let usual_mm = USUAL_EXTENT_M * 1000.0;
    let usual_cm = USUAL_EXTENT_M * 100.0;
    let (unit, factor) = if extent > (usual_mm * usual_cm).sqrt() {
        ("mm", "0.001")
    } else {
        ("cm", "0.01")
    };
    Err(PostError::input(
        path,
        format!(
            "x spans {x0:.4}..{x1:.4} and y {y0:.4}..{y1:.4}: expected metres (the dam break is a few m across); \
             this looks like {unit}: pass --columns ...,scale={factor}"
        ),
    ))
}

/// Reads a `--times` file: one `file time` pair per line (whitespace or a
/// comma between them, `#` comments), the file relative to `dir`.
pub fn read_times_file(
    list: &Path,
    dir: &Path,
    files: &[PathBuf],
) -> Result<Vec<DumpRef>, PostError> {
    let text = read_lines(list, MAX_LINE_BYTES, usize::MAX)?;
    let mut dumps = Vec::new();
    for (n, line) in text.iter().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let [file, time] = fields[..] else {
            return Err(PostError::input(
                list,
                format!("line {}: expected `file time`, found {line:?}", n + 1),
            ));
        };
        let time: f64 = time
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| {
                PostError::input(
                    list,
                    format!(
                        "line {}, column 2: expected a time in s, found {time:?}",
                        n + 1
                    ),
                )
            })?;
        let path = dir.join(file);
        if !files.contains(&path) {
            return Err(PostError::input(
                list,
                format!(
                    "line {}: {file} is not a snapshot file in {}",
                    n + 1,
                    dir.display()
                ),
            ));
        }
        dumps.push(DumpRef { time, path });
    }
    if dumps.is_empty() {
        return Err(PostError::input(list, "no `file time` lines"));
    }
    Ok(dumps)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file_with(bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("dump.csv");
        std::fs::write(&path, bytes).unwrap();
        (dir, path)
    }

    /// With a bound of 8 bytes: `12345678\n` (8 + newline) is a whole line,
    /// `123456789` on line 2 is one byte too long.
    #[test]
    fn a_line_over_the_bound_is_refused_with_its_number() {
        let (_dir, path) = file_with(b"12345678\r\n123456789\nx\n");
        let err = read_lines(&path, 8, usize::MAX).unwrap_err().to_string();
        assert!(err.contains("line 2: longer than 8 bytes"), "{err}");
        let (_dir, path) = file_with(b"12345678\r\n12345678");
        assert_eq!(
            read_lines(&path, 8, usize::MAX).unwrap(),
            ["12345678", "12345678"]
        );
    }

    fn snapshot(x: Vec<f64>, y: Vec<f64>) -> Snapshot {
        let n = x.len();
        Snapshot {
            time: 0.0,
            id: (0..n as u32).collect(),
            x,
            y,
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            p: vec![0.0; n],
            rho: vec![1000.0; n],
        }
    }

    /// 0..1610 is 1.61 m in mm (above sqrt(2000 x 200) = 632); 0..161 is
    /// 1.61 m in cm; 0..9.55 m (the experiment's channel) is metres.
    #[test]
    fn lengths_in_mm_or_cm_are_named_with_the_factor() {
        let path = Path::new("d.csv");
        let err = check_length_unit(&snapshot(vec![0.0, 1610.0], vec![0.0, 150.0]), path)
            .unwrap_err()
            .to_string();
        assert!(err.contains("x spans 0.0000..1610.0000"), "{err}");
        assert!(
            err.contains("looks like mm: pass --columns ...,scale=0.001"),
            "{err}"
        );
        let err = check_length_unit(&snapshot(vec![0.0, 161.0], vec![0.0, 15.0]), path)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("looks like cm: pass --columns ...,scale=0.01"),
            "{err}"
        );
        assert!(check_length_unit(&snapshot(vec![0.0, 9.55], vec![0.0, 0.15]), path).is_ok());
    }

    #[test]
    fn only_the_lines_asked_for_are_read() {
        let (_dir, path) = file_with(b"a\nb\n\xff\xfe binary\n");
        assert_eq!(read_lines(&path, 8, 2).unwrap(), ["a", "b"]);
        let err = read_lines(&path, 64, usize::MAX).unwrap_err().to_string();
        assert!(err.contains("line 3: not UTF-8"), "{err}");
    }
}
