//! Reading dumps: wetbed's own (Parquet + `run.json`, contracts 2 and 3) and
//! foreign ones (CSV with a column mapping, DualSPHysics PartVTK CSV, VTK).
//!
//! Every reader returns only the fluid particles as a [`Snapshot`] and
//! names the file, the line and column, and what was expected when the
//! input is malformed.

mod columns;
mod parquet;
mod run_json;
mod table;
mod vtk;

pub use columns::{ColumnMap, Preset};
pub use parquet::read_wetbed_dump;
pub use run_json::{GateJson, RunJson, WallJson, read_run_json};
pub use table::{read_csv_dump, read_dualsphysics_csv};
pub use vtk::read_vtk_dump;

use crate::{PostError, Segment, Snapshot, Walls};
use std::path::{Path, PathBuf};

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
    /// VTK PolyData (`.vtp`) or legacy (`.vtk`) files, with a column mapping
    /// for the point-data arrays.
    Vtk(ColumnMap),
}

impl DumpFormat {
    /// The file extensions of a foreign run's snapshot files.
    fn extensions(&self) -> &'static [&'static str] {
        match self {
            DumpFormat::Wetbed => &["parquet"],
            DumpFormat::Csv(_) | DumpFormat::DualSphysicsCsv => &["csv"],
            DumpFormat::Vtk(_) => &["vtp", "vtk"],
        }
    }
}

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
    pub gate: Option<GateJson>,
    format: DumpFormat,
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

/// Height of the walls `--tank` builds, m (SPEC 1: wall height >= 0.30 m).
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
        Ok(source)
    }

    fn open_wetbed(dir: &Path) -> Result<Self, PostError> {
        let run = read_run_json(&dir.join("run.json"))?;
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
            .filter(|p| {
                p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
                    format
                        .extensions()
                        .contains(&e.to_ascii_lowercase().as_str())
                })
            })
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(PostError::input(
                dir,
                format!(
                    "no snapshot files (*.{}) in the folder",
                    format.extensions().join(", *.")
                ),
            ));
        }
        let dumps = match (times, format) {
            (Some(list), _) => read_times_file(list, dir, &files)?,
            (None, DumpFormat::DualSphysicsCsv) => files
                .into_iter()
                .map(|path| {
                    Ok(DumpRef {
                        time: table::dualsphysics_time(&path)?,
                        path,
                    })
                })
                .collect::<Result<_, PostError>>()?,
            (None, _) => {
                return Err(PostError::Invalid(format!(
                    "{}: these dumps carry no time; give --times FILE with `file time` per line",
                    dir.display()
                )));
            }
        };
        Ok(RunSource {
            dir: dir.to_path_buf(),
            dumps,
            d0: None,
            depth: None,
            walls: Walls::none(),
            gate: None,
            format: format.clone(),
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
            DumpFormat::Vtk(map) => read_vtk_dump(&dump.path, map)?,
        };
        snap.time = dump.time;
        snap.validate(&dump.path)?;
        Ok(snap)
    }
}

/// Reads a `--times` file: one `file time` pair per line (whitespace or a
/// comma between them, `#` comments), the file relative to `dir`.
pub fn read_times_file(
    list: &Path,
    dir: &Path,
    files: &[PathBuf],
) -> Result<Vec<DumpRef>, PostError> {
    let text = std::fs::read_to_string(list).map_err(|e| PostError::io(list, e))?;
    let mut dumps = Vec::new();
    for (n, line) in text.lines().enumerate() {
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
