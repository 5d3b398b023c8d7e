//! Writing `post/` atomically and durably: a temporary file in the same
//! directory, synced, then a rename and a sync of the directory, so a killed
//! run or a crashed machine never leaves half a file.

use crate::{GridFields, GridSpec, PostError};
use polars::prelude::*;
use std::io::Write;
use std::path::Path;
use wetbed_io::layout::METRICS_JSON;

/// Writes `path` through `fill` with the one atomic, durable writer of the
/// workspace ([`wetbed_io::write_atomically`]: a temporary sibling, removed
/// on error, synced, renamed over `path`, the directory synced).
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<(), PostError>,
) -> Result<(), PostError> {
    wetbed_io::write_atomically(path, fill).map_err(|e| e.into_error(|io| PostError::io(path, io)))
}

/// A hidden staging directory inside an output directory: a pass writes
/// all its files there, then [`Staging::publish`] moves them into place
/// (each move an atomic rename on one file system; `metrics.json`, the
/// completion mark, last). Dropped unpublished (an error), it is removed
/// with its files and the output directory is untouched.
pub struct Staging {
    dir: tempfile::TempDir,
    out_dir: std::path::PathBuf,
}

impl Staging {
    /// Creates `out_dir` if needed and a fresh staging directory in it.
    pub fn new(out_dir: &Path) -> Result<Staging, PostError> {
        std::fs::create_dir_all(out_dir).map_err(|e| PostError::io(out_dir, e))?;
        let dir = tempfile::Builder::new()
            .prefix(".staging-")
            .tempdir_in(out_dir)
            .map_err(|e| PostError::io(out_dir, e))?;
        Ok(Staging {
            dir,
            out_dir: out_dir.to_path_buf(),
        })
    }

    /// Where to write.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Moves every staged file (each already synced) into the output
    /// directory, `metrics.json` last, syncing the directory before it (the
    /// completion mark never reaches the disk before the files it vouches
    /// for) and after it.
    pub fn publish(self) -> Result<(), PostError> {
        let read = |e| PostError::io(self.dir.path(), e);
        let mut names = std::fs::read_dir(self.dir.path())
            .map_err(read)?
            .map(|entry| entry.map(|e| e.file_name()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(read)?;
        names.sort_by_key(|name| (name == METRICS_JSON, name.clone()));
        let sync = || {
            wetbed_io::sync_directory(&self.out_dir).map_err(|e| PostError::io(&self.out_dir, e))
        };
        for name in names {
            if name == METRICS_JSON {
                sync()?;
            }
            let target = self.out_dir.join(&name);
            std::fs::rename(self.dir.path().join(&name), &target)
                .map_err(|e| PostError::io(&target, e))?;
        }
        sync()
    }
}

pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), PostError> {
    write_atomic(path, |f| {
        f.write_all(text.as_bytes())
            .map_err(|e| PostError::io(path, e))
    })
}

/// Pretty JSON.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), PostError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| PostError::Output {
        path: path.into(),
        message: e.to_string(),
    })?;
    write_text(path, &(text + "\n"))
}

/// `surface_KK.csv`: `x,y`, the dummy polylines one after the other.
pub fn write_surface(path: &Path, lines: &[Vec<[f64; 2]>]) -> Result<(), PostError> {
    let mut text = String::from("x,y\n");
    for p in lines.iter().flatten() {
        text.push_str(&format!("{},{}\n", p[0], p[1]));
    }
    write_text(path, &text)
}

/// `eta_KK.csv`: `x,eta`, an empty cell where a column has no fluid.
pub fn write_eta(path: &Path, spec: &GridSpec, eta: &[Option<f64>]) -> Result<(), PostError> {
    let mut text = String::from("x,eta\n");
    for (i, h) in eta.iter().enumerate() {
        match h {
            Some(h) => text.push_str(&format!("{},{}\n", spec.x(i), h)),
            None => text.push_str(&format!("{},\n", spec.x(i))),
        }
    }
    write_text(path, &text)
}

/// `elevation.csv`: `t,x,eta`, every frame's eta at every grid column,
/// frame by frame; an empty cell where a column has no fluid.
pub fn write_elevation(path: &Path, surfaces: &crate::RunSurfaces) -> Result<(), PostError> {
    let mut text = String::from("t,x,eta\n");
    for frame in &surfaces.frames {
        for (i, h) in frame.eta.iter().enumerate() {
            let x = surfaces.spec.x(i);
            match h {
                Some(h) => text.push_str(&format!("{},{x},{h}\n", frame.t)),
                None => text.push_str(&format!("{},{x},\n", frame.t)),
            }
        }
    }
    write_text(path, &text)
}

/// `gauges.csv`: `t,eta_xX1,eta_xX2,...`, eta(t) at each gauge, an empty
/// cell where a gauge is dry.
pub fn write_gauges(path: &Path, gauges: &crate::Gauges) -> Result<(), PostError> {
    let mut text = String::from("t");
    for x in &gauges.x {
        text.push_str(&format!(",eta_x{x}"));
    }
    text.push('\n');
    for (t, row) in gauges.t.iter().zip(&gauges.eta) {
        text.push_str(&t.to_string());
        for h in row {
            text.push(',');
            if let Some(h) = h {
                text.push_str(&h.to_string());
            }
        }
        text.push('\n');
    }
    write_text(path, &text)
}

/// `streamlines_KK.csv`: `line,x,y`.
pub fn write_streamlines(path: &Path, lines: &[Vec<[f64; 2]>]) -> Result<(), PostError> {
    let mut text = String::from("line,x,y\n");
    for (k, line) in lines.iter().enumerate() {
        for p in line {
            text.push_str(&format!("{k},{},{}\n", p[0], p[1]));
        }
    }
    write_text(path, &text)
}

/// `shift_scan.csv`: `shift,mean_error`.
pub fn write_shift_scan(path: &Path, scan: &[crate::ShiftPoint]) -> Result<(), PostError> {
    let mut text = String::from("shift,mean_error\n");
    for p in scan {
        text.push_str(&format!("{},{}\n", p.shift, p.mean_error));
    }
    write_text(path, &text)
}

/// `grid_KK.parquet`: `x, y, fluid, vmag, vx, vy, p, rho`, one row per
/// node, x fastest, NaN where no fluid.
pub fn write_grid(path: &Path, grid: &GridFields) -> Result<(), PostError> {
    let s = &grid.spec;
    let n = s.len();
    let xs: Vec<f64> = (0..n).map(|k| s.x(k % s.nx)).collect();
    let ys: Vec<f64> = (0..n).map(|k| s.y(k / s.nx)).collect();
    let mut columns = vec![
        Column::new("x".into(), xs),
        Column::new("y".into(), ys),
        Column::new("fluid".into(), grid.fluid.clone()),
    ];
    for name in &grid.names {
        columns.push(Column::new(
            name.as_str().into(),
            grid.field(name).unwrap_or_default(),
        ));
    }
    let fail = |e: PolarsError| PostError::Output {
        path: path.into(),
        message: e.to_string(),
    };
    let mut df = DataFrame::new_infer_height(columns).map_err(fail)?;
    write_atomic(path, |f| {
        ParquetWriter::new(f)
            .finish(&mut df)
            .map(|_| ())
            .map_err(fail)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_io::layout;

    /// Staged files reach the output directory only when published; an
    /// unpublished staging directory disappears and leaves it as it was.
    #[test]
    fn staged_files_appear_only_when_published() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("post");
        let staging = Staging::new(&out).unwrap();
        write_text(&staging.path().join("eta_00.csv"), "a").unwrap();
        drop(staging);
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
        let staging = Staging::new(&out).unwrap();
        write_text(&staging.path().join("eta_00.csv"), "b").unwrap();
        write_text(&layout::metrics_json(staging.path()), "{}").unwrap();
        staging.publish().unwrap();
        let mut names: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(names, ["eta_00.csv", "metrics.json"]);
        assert_eq!(
            std::fs::read_to_string(out.join("eta_00.csv")).unwrap(),
            "b"
        );
    }
}
