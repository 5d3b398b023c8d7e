//! The metrics of a post-processed run (`metrics.json` in its post
//! folder): the one type post-processing writes and the study table and
//! the report read, and its reader. Written last, so its presence marks a
//! finished post-processing.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::pressure::BoundaryPressures;
use wetbed_io::Found as _;

use crate::{Floor, PostError};

/// One profile time in `metrics.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeMetrics {
    /// Experiment time, s.
    pub t_exp: f64,
    /// Simulation time compared, t_exp - shift, s.
    pub t_sim: f64,
    /// Time of the dump used for t_sim (within the time tolerance), s;
    /// `None` when the state was interpolated (and in older files).
    #[serde(default)]
    pub t_dump: Option<f64>,
    /// Overlap error, a fraction.
    pub error: f64,
    /// Grid nodes with experimental water (in the profile's x window).
    pub exp_nodes: usize,
    /// Grid nodes where exactly one side has water.
    pub mismatch_nodes: usize,
    /// True when no dump was at t_sim and the particles were interpolated
    /// linearly in time between the two nearest dumps.
    pub interpolated: bool,
    /// Bore front of the simulation (from eta(x)), m; `None` when eta never
    /// exceeds depth + threshold or the front has left the grid window.
    pub front_sim: Option<f64>,
    /// Bore front of the experiment, m.
    pub front_exp: Option<f64>,
    /// Overlap error against the profile moved down by the profile offset;
    /// `None` when the lowered profile has no water in the window.
    #[serde(default)]
    pub error_down: Option<f64>,
    /// Overlap error against the profile moved up by the profile offset.
    #[serde(default)]
    pub error_up: Option<f64>,
    /// The particle pressures near the walls and on the free surface of
    /// the state compared (absent in files written before them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<BoundaryPressures>,
}

/// One point of the `--shift auto` scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShiftPoint {
    /// Shift, s.
    pub shift: f64,
    /// Mean error at that shift.
    pub mean_error: f64,
}

/// `post/metrics.json` (contract 4).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Mean of the per-time errors, a fraction.
    pub mean_error: f64,
    /// One entry per reference time, in the reference's order.
    pub per_time: Vec<TimeMetrics>,
    /// Shift used, s.
    pub shift: f64,
    /// Grid spacing, m (the error depends on it).
    pub grid_spacing: f64,
    /// Reference set name.
    pub reference: String,
    /// ARC radius, m.
    pub arc_radius: f64,
    /// Dummy spacing, m.
    pub dummy_spacing: f64,
    /// Particle spacing d0 used for the defaults, m.
    pub d0: f64,
    /// Version of wetbed that post-processed.
    pub wetbed_version: String,
    /// Grid window `[x0, x1, y0, y1]`, m.
    pub window: [f64; 4],
    /// Error versus shift, with `--shift auto`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shift_scan: Option<Vec<ShiftPoint>>,
    /// Vertical offset of the profile behind the error band, m.
    #[serde(default)]
    pub profile_offset: f64,
    /// Mean error against the profile moved down by `profile_offset`.
    #[serde(default)]
    pub mean_error_down: Option<f64>,
    /// Mean error against the profile moved up by `profile_offset`.
    #[serde(default)]
    pub mean_error_up: Option<f64>,
    /// Lower end of the error band: the smallest of `mean_error`,
    /// `mean_error_down` and `mean_error_up`.
    #[serde(default)]
    pub mean_error_low: Option<f64>,
    /// Upper end of the error band: the largest of the three.
    #[serde(default)]
    pub mean_error_high: Option<f64>,
    /// Distance of the dummies from their surface particle, m: where the
    /// surface stands (absent in files written before it).
    #[serde(default)]
    pub surface_radius: Option<f64>,
    /// The metric's floor at this d0, ARC radius and grid: the reference's
    /// own water sampled as particles and scored against itself (absent in
    /// files written before it).
    #[serde(default)]
    pub floor: Option<Floor>,
    /// The noise of the run's pressure probe, Pa ([`crate::noise`]): none
    /// without a probe series or where no fluid reached the probe.
    #[serde(default)]
    pub pressure_noise_pa: Option<f64>,
    /// Height above the undisturbed depth that marks the fronts
    /// (`front_sim`, `front_exp`), m (absent in files written before it:
    /// [`wetbed_reference::DEFAULT_FRONT_THRESHOLD`]).
    #[serde(default)]
    pub front_threshold: Option<f64>,
}

/// The version of the metric: raised whenever what post-processing
/// computes from the same dumps changes. A study records it with every
/// case and re-posts (without re-running) the finished cases whose record
/// carries another. 1: the first round; 2: the calibrated instrument
/// (dummies at the surface radius, the fluid-triangle rule, the profile
/// closed at its furthest downstream point, the floor).
pub const METRIC_VERSION: u32 = 2;

impl Metrics {
    /// The largest metrics file read, bytes.
    pub const MAX_BYTES: u64 = 64 << 20;

    /// Reads the metrics of the post folder `post_dir`; `None` when there
    /// are none (post-processing has not finished there). A file that is
    /// there but is not a complete metrics file is an error naming it, the
    /// line and the column.
    pub fn read(post_dir: &Path) -> Result<Option<Metrics>, PostError> {
        let path = wetbed_io::layout::metrics_json(post_dir);
        let Some(text) = wetbed_io::read_text(&path, Self::MAX_BYTES, "metrics file").found()?
        else {
            return Ok(None);
        };
        Ok(Some(wetbed_io::parse_json(&path, &text)?))
    }
}
