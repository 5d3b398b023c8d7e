//! Output: the Parquet dumps, the VTK files and run.json, all written atomically.

pub mod dump;
pub mod manifest;
pub mod vtk;

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::error::SolverError;

pub use wetbed_io::TEMPORARY_PREFIX;

/// Writes `path` atomically and durably through the one writer of the
/// workspace ([`wetbed_io::write_atomically`]: temporary file beside it,
/// synced, renamed, directory synced), so readers, a killed run and a
/// crashed machine only ever see whole files.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), String>,
) -> Result<(), SolverError> {
    wetbed_io::write_atomically(path, write).map_err(|e| SolverError::output(path, e))
}

/// The particle fields of a dump, in id order (one row per particle).
#[derive(Debug, Clone, Default)]
pub struct DumpSnapshot {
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

impl DumpSnapshot {
    /// The state of a simulation, sorted back into id order.
    pub fn of(sim: &crate::simulation::Simulation) -> DumpSnapshot {
        let p = sim.particles();
        let n = p.len();
        let mut at = vec![0usize; n];
        for (k, &id) in p.id.iter().enumerate() {
            at[id as usize] = k;
        }
        let col = |v: &[f64]| at.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        DumpSnapshot {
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
