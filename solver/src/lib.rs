//! `wetbed-solver`: a compact 2D weakly compressible SPH solver for the
//! SPHERIC wet-bed dam break, set up as the paper's (Jonsson et al. 2015,
//! LS-DYNA) model with every parameter the paper varies as a case field.
//!
//! It owns: the case ([`CaseConfig`], docs/model.md §1, with its presets) and
//! its geometry, particle lattice and wall-particle layers; the physics of
//! docs/model.md §2-§4, one trait per concept and one file per variant
//! ([`kernel`]: cubic spline, Wendland C2; [`eos`]; [`walls`]: penalty
//! contact, dynamic boundary particles; [`integrator`]), the Monaghan
//! viscosity, the smoothing length, the time step, and the models beyond
//! the paper: density diffusion ([`diffusion`], delta-SPH), the Shepard
//! filter ([`shepard`]) and the pressure probe with its noise measure
//! ([`probe`]); the
//! neighbour search (a cell-linked list, particles sorted by cell) and the
//! one pair loop ([`rates`]) that gives every rate, on rayon threads with
//! results that do not depend on the thread count; and the output of a run
//! ([`run_case`]: Parquet dumps, optional VTK, `probe.csv`, `run.json`, all
//! atomic), and what a case costs before it runs ([`cost`]).
//!
//! It never touches post-processing, reference data, figures or the
//! command line, and depends on no other wetbed crate but `wetbed-io` (the
//! atomic file writer, which knows no format): the dump files and run.json
//! are its whole interface (ARCHITECTURE.md contracts 1-3).

#![warn(missing_docs)]

pub mod bench;
pub mod config;
pub mod constants;
pub mod cost;
pub mod counters;
pub mod diffusion;
pub mod eos;
pub mod error;
pub mod geometry;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod neighbours;
pub mod output;
pub mod particles;
pub mod probe;
pub mod rates;
pub mod resume;
pub mod run;
pub mod shepard;
pub mod simulation;
pub mod smoothing;
pub mod tasks;
pub mod timestep;
pub mod viscosity;
pub mod walls;

pub use bench::{BenchConfig, BenchReport, bench};
pub use config::{
    CaseConfig, DiffusionKind, EosKind, IntegratorKind, KernelKind, MomentumForm, Preset,
    QConvention, SmoothingFactor, SmoothingMode, WallKind,
};
pub use counters::Counters;
pub use error::SolverError;
pub use geometry::Geometry;
pub use output::manifest::{DumpEntry, ParticleCounts, RunManifest, RunStatus};
pub use run::{NoProgress, Progress, ProgressSink, RunSummary, run_case};
pub use simulation::Simulation;

/// What several test modules share.
#[cfg(test)]
pub(crate) mod test_support {
    /// A reproducible stream of uniform numbers in [0, 1) from `seed` (a
    /// 64-bit linear congruential generator, Knuth's MMIX constants): test
    /// inputs that look random but are the same on every run.
    pub fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }
}
