//! Output: the Parquet dumps, the VTK files and run.json, all written atomically.

pub mod dump;
pub mod manifest;
pub mod vtk;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::SolverError;

/// How the temporary files of [`write_atomically`] are named (a killed
/// run's leftovers are recognised by it and removed when it resumes).
pub const TEMPORARY_PREFIX: &str = ".tmp";

/// Writes `path` atomically: `write` fills a uniquely named temporary file
/// in the same directory (tempfile), which is then renamed over `path`, so
/// readers (and a killed run) only ever see whole files.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), String>,
) -> Result<(), SolverError> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let result = (|| {
        let mut builder = tempfile::Builder::new();
        builder.prefix(TEMPORARY_PREFIX);
        // 0o666 less the umask, as File::create gives: tempfile's own 0o600
        // would hide the results from the rest of a group.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let tmp = builder
            .tempfile_in(dir.unwrap_or(Path::new(".")))
            .map_err(|e| e.to_string())?;
        let (file, tmp_path) = tmp.into_parts();
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        out.flush().map_err(|e| e.to_string())?;
        tmp_path.persist(path).map_err(|e| e.to_string())
    })();
    result.map_err(|e| SolverError::output(path, e))
}

/// The particle fields of a dump, in id order (one row per particle).
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// Particle id.
    pub id: Vec<u32>,
    /// Kind: 0 fluid, 1 wall, 2 gate.
    pub kind: Vec<u8>,
    /// Position x, m.
    pub x: Vec<f64>,
    /// Position y, m.
    pub y: Vec<f64>,
    /// Velocity x, m/s.
    pub vx: Vec<f64>,
    /// Velocity y, m/s.
    pub vy: Vec<f64>,
    /// Density, kg/m^3.
    pub rho: Vec<f64>,
    /// Pressure, Pa.
    pub p: Vec<f64>,
    /// Smoothing length, m.
    pub h: Vec<f64>,
    /// Mass per unit depth, kg/m.
    pub m: Vec<f64>,
}

impl Snapshot {
    /// The state of a simulation, sorted back into id order.
    pub fn of(sim: &crate::simulation::Simulation) -> Snapshot {
        let p = sim.particles();
        let n = p.len();
        let mut at = vec![0usize; n];
        for (k, &id) in p.id.iter().enumerate() {
            at[id as usize] = k;
        }
        let col = |v: &[f64]| at.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        Snapshot {
            id: (0..n as u32).collect(),
            kind: at.iter().map(|&k| p.kind[k]).collect(),
            x: col(&p.x),
            y: col(&p.y),
            vx: col(&p.vx),
            vy: col(&p.vy),
            rho: col(&p.rho),
            p: at.iter().map(|&k| sim.pressure(k)).collect(),
            h: col(&p.h),
            m: col(&p.m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A result file gets the permissions of an ordinary new file (umask
    /// applied), not tempfile's owner-only 0o600.
    #[cfg(unix)]
    #[test]
    fn results_are_readable_like_ordinary_files() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let ordinary = dir.path().join("ordinary");
        std::fs::write(&ordinary, b"x").unwrap();
        let atomic = dir.path().join("atomic");
        write_atomically(&atomic, |out| {
            out.write_all(b"x").map_err(|e| e.to_string())
        })
        .unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&ordinary));
    }
}
