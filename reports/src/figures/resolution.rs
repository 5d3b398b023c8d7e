//! Convergence with resolution: the mean error and the front position
//! against the particle spacing d0, one line per configuration.

use wetbed_reference::DEFAULT_FRONT_THRESHOLD;

use super::{BuiltFigure, EXPERIMENT_GREY, FigureKind, file_stem};
use crate::convergence::{ConvergenceNumbers, Series};
use crate::plot::{Figure, Layer, Panel, SeriesLabelPosition, XyPanel, color_for};
use crate::study::Study;

/// Series per convergence figure: the palette's colours, each used once.
const SERIES_PER_FIGURE: usize = 8;

/// Metres to millimetres, for d0 axes.
const MM_PER_M: f64 = 1000.0;

/// The convergence figures: per group of up to [`SERIES_PER_FIGURE`]
/// configurations, the mean error and the front position against d0, and
/// the successive differences of the mean error on log-log axes (their
/// slope is the observed order; the error itself tends to the model's
/// error, not to zero, so it is drawn on linear axes).
pub fn convergence_figures(study: &Study, numbers: &ConvergenceNumbers) -> Vec<BuiltFigure> {
    let experiment_front = numbers.front_time.and_then(|k| {
        let reference = study.reference.as_ref()?;
        reference
            .profiles
            .get(k)?
            .front(reference.depth, DEFAULT_FRONT_THRESHOLD)
    });
    let chunks: Vec<&[Series]> = numbers.series.chunks(SERIES_PER_FIGURE).collect();
    chunks
        .iter()
        .enumerate()
        .map(|(n, chunk)| {
            let stem = if chunks.len() == 1 {
                "convergence".to_owned()
            } else {
                format!("convergence_{}", n + 1)
            };
            convergence_figure(&stem, chunk, numbers.front_t_exp, experiment_front)
        })
        .collect()
}

/// A line with markers per series: `points` gives its (x, y), `label`
/// its legend entry (empty: none).
fn series_layers(
    chunk: &[Series],
    points: impl Fn(&Series) -> Vec<(f64, f64)>,
    label: impl Fn(&Series) -> String,
) -> Vec<Layer> {
    let labels: Vec<String> = chunk.iter().map(|s| s.label.clone()).collect();
    let mut layers = Vec::new();
    for series in chunk {
        let color = color_for(&series.label, &labels);
        let line: Vec<(f64, f64)> = points(series)
            .into_iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        layers.push(Layer::Lines {
            label: label(series),
            lines: vec![line.clone()],
            color,
            width: 2,
        });
        layers.push(Layer::Markers {
            label: String::new(),
            points: line,
            color,
            radius: 4,
        });
    }
    layers
}

/// One convergence figure for a group of series.
fn convergence_figure(
    stem: &str,
    chunk: &[Series],
    front_t_exp: Option<f64>,
    experiment_front: Option<f64>,
) -> BuiltFigure {
    let mm = |s: &Series| s.d0.iter().map(|d| d * MM_PER_M).collect::<Vec<f64>>();
    let errors = series_layers(
        chunk,
        |s| {
            mm(s)
                .into_iter()
                .zip(s.mean_error.iter().map(|e| 100.0 * e))
                .collect()
        },
        |s| format!("{}: {}", s.label, s.error_order.describe()),
    );
    let mut fronts = series_layers(
        chunk,
        |s| mm(s).into_iter().zip(s.front.iter().copied()).collect(),
        |s| format!("{}: {}", s.label, s.front_order.describe()),
    );
    if let Some(x) = experiment_front {
        let d0s: Vec<f64> = chunk.iter().flat_map(mm).collect();
        let (lo, hi) = d0s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &d| {
                (a.min(d), b.max(d))
            });
        fronts.push(Layer::Lines {
            label: "experiment".to_owned(),
            lines: vec![vec![(lo, x), (hi, x)]],
            color: EXPERIMENT_GREY,
            width: 3,
        });
    }
    let differences = series_layers(
        chunk,
        |s| {
            s.d0.windows(2)
                .zip(s.mean_error.windows(2))
                .map(|(d, e)| ((d[0] * d[1]).sqrt().log10(), (e[0] - e[1]).abs().log10()))
                .collect()
        },
        |_| String::new(),
    );
    // A slope needs two differences, i.e. three resolutions.
    let three_resolutions = chunk.iter().any(|s| s.d0.len() >= 3);
    let at = front_t_exp.map_or(String::new(), |t| format!(" at t_exp = {t:.3} s"));
    let xy = |caption: String, x_label: &str, y_label: String, layers: Vec<Layer>, legend: bool| {
        Panel::Xy(XyPanel {
            caption,
            x_label: x_label.to_owned(),
            y_label,
            x_range: None,
            y_range: None,
            layers,
            legend: legend.then_some(SeriesLabelPosition::UpperLeft),
            right_gutter: 0,
        })
    };
    BuiltFigure {
        figure: Figure {
            stem: file_stem(stem),
            title: "Convergence with resolution: mean error and front position against d0"
                .to_owned(),
            panels: [
                xy(
                    "mean error (legend: observed order from the three finest)".to_owned(),
                    "particle spacing d0 (mm)",
                    "mean error (%)".to_owned(),
                    errors,
                    true,
                ),
                xy(
                    format!("front position{at} (legend: observed order)"),
                    "particle spacing d0 (mm)",
                    "front position x (m)".to_owned(),
                    fronts,
                    true,
                ),
            ]
            .into_iter()
            .chain(three_resolutions.then(|| {
                xy(
                    "successive differences of the mean error, log-log (slope: order)".to_owned(),
                    "log10 of the pair's mean d0 (m)",
                    "log10 |change of the mean error|".to_owned(),
                    differences,
                    false,
                )
            }))
            .collect(),
            columns: 1,
            panel_size: (1300, 480),
        },
        kind: FigureKind::Convergence,
        case_id: None,
        caption: format!(
            "Each line is one configuration (the cases that differ only in resolution). Observed order p from the three finest d0 (Richardson, with the unequal-ratio form of Celik et al. 2008); \"not converging\" where the differences change sign or grow as d0 shrinks. Front: the most downstream x {:.0} cm above the bed depth{at}; grey: the experiment's.",
            100.0 * DEFAULT_FRONT_THRESHOLD
        ),
    }
}
