//! The pressure at the probe against time and the pressure noise per
//! group of speed of sound, density diffusion and Shepard filter.

use super::{BuiltFigure, FigureKind, PAPER_BLUE};
use crate::ReportError;
use crate::case_files::read_probe;
use crate::noise::NoiseGroup;
use crate::plot::{Bar, BarGroup, BarPanel, Figure, Layer, Panel, XyPanel};
use crate::study::{Case, Study};

/// Points drawn per probe signal: a longer record is cut into this many
/// buckets and each drawn by its lowest and highest sample, in time order,
/// so the envelope of the oscillations survives.
const PROBE_POINTS: usize = 1500;

/// The samples of a signal reduced to at most 2 x [`PROBE_POINTS`] points
/// that keep each bucket's extremes (NaN samples, no fluid, are dropped).
fn envelope(times: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    let samples: Vec<(f64, f64)> = times
        .iter()
        .copied()
        .zip(values.iter().copied())
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .collect();
    if samples.len() <= 2 * PROBE_POINTS {
        return samples;
    }
    let per_bucket = samples.len().div_ceil(PROBE_POINTS);
    let mut out = Vec::with_capacity(2 * PROBE_POINTS);
    for bucket in samples.chunks(per_bucket) {
        let by_value = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let lo = bucket.iter().min_by(by_value).expect("non-empty bucket");
        let hi = bucket.iter().max_by(by_value).expect("non-empty bucket");
        let (first, second) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        out.extend([*first, *second]);
    }
    out
}

/// The pressure at the probe against time, one panel per noise group: the
/// signal of the group's representative case (its finest resolution, then
/// the lowest mean error). `None` when no case has a probe file.
pub fn probe_figure(
    study: &Study,
    groups: &[NoiseGroup],
) -> Result<Option<BuiltFigure>, ReportError> {
    let mut panels = Vec::new();
    for group in groups {
        let members: Vec<&Case> = group.cases.iter().filter_map(|id| study.case(id)).collect();
        let finest = |c: &&Case| crate::convergence::case_d0(c).unwrap_or(f64::INFINITY);
        let Some(case) = members
            .iter()
            .min_by(|a, b| {
                finest(a).total_cmp(&finest(b)).then(
                    a.mean_error()
                        .unwrap_or(f64::INFINITY)
                        .total_cmp(&b.mean_error().unwrap_or(f64::INFINITY)),
                )
            })
            .copied()
        else {
            continue;
        };
        let case_dir = case.post_dir.parent().unwrap_or(&case.post_dir);
        let Some((times, pressures)) = read_probe(case_dir)? else {
            continue;
        };
        let kpa: Vec<f64> = pressures.iter().map(|p| p / 1000.0).collect();
        panels.push(Panel::Xy(XyPanel {
            caption: format!(
                "{}: {} (noise {:.3} kPa)",
                group.label,
                case.row.case_id,
                case.row.pressure_noise_pa.unwrap_or(f64::NAN) / 1000.0
            ),
            x_label: "simulation time t (s)".to_owned(),
            y_label: "pressure at the probe (kPa)".to_owned(),
            x_range: None,
            y_range: None,
            layers: vec![Layer::Lines {
                label: String::new(),
                lines: vec![envelope(&times, &kpa)],
                color: PAPER_BLUE,
                width: 1,
            }],
            legend: None,
            right_gutter: 0,
        }));
    }
    if panels.is_empty() {
        return Ok(None);
    }
    Ok(Some(BuiltFigure {
        figure: Figure {
            stem: "pressure_probe".to_owned(),
            title: "Pressure at the probe near the bed against time".to_owned(),
            panels,
            columns: 1,
            panel_size: (1300, 360),
        },
        kind: FigureKind::PressureProbe,
        case_id: None,
        caption: "The solver's pressure probe (probe.csv; by default x = 0.5 m, 1.5 d0 above the bed), one panel per group of speed of sound, density diffusion and Shepard filter, for the group's finest-resolution case with the lowest mean error. Long records are drawn by the lowest and highest sample of each of 1,500 time buckets, so the oscillations' envelope is kept.".to_owned(),
    }))
}

/// The noise measure per noise group as bars (log10 of the mean noise in
/// Pa, whiskers from the quietest to the noisiest case): the groups span
/// decades (the physical c0 is about 100 times the reduced one).
pub fn noise_figure(groups: &[NoiseGroup]) -> Option<BuiltFigure> {
    if groups.is_empty() {
        return None;
    }
    const SERIES: &str = "mean over the group's cases";
    let bars = groups
        .iter()
        .map(|g| BarGroup {
            label: g.chart_label.clone(),
            bars: vec![Bar {
                series: SERIES.to_owned(),
                value: Some(g.mean_pa.log10()),
                low: Some(g.min_pa.log10()),
                high: Some(g.max_pa.log10()),
                floor: None,
            }],
        })
        .collect();
    Some(BuiltFigure {
        figure: Figure {
            stem: "pressure_noise".to_owned(),
            title: "Pressure noise at the probe by speed of sound, density diffusion and Shepard filter".to_owned(),
            panels: vec![Panel::Bars(BarPanel {
                caption: String::new(),
                x_label: String::new(),
                y_label: "log10 of the noise (Pa)".to_owned(),
                series: vec![SERIES.to_owned()],
                groups: bars,
                decimals: 2,
            })],
            columns: 1,
            panel_size: (1300, 560),
        },
        kind: FigureKind::PressureNoise,
        case_id: None,
        caption: "Noise: the standard deviation of the high-pass part of the probe signal (the signal minus its 10 ms centred moving average), log10 of Pa (3 is 1 kPa, 6 is 1 MPa, the paper's figure for the physical c0). Bars: the mean over the group's cases; whiskers: the quietest and the noisiest case. The table below gives the numbers.".to_owned(),
    })
}
