//! The overlap error and the wave-front position against time, every case
//! (the front beside the experiment's and Stoker's bore).

use wetbed_reference::{DEFAULT_FRONT_THRESHOLD, G, Stoker, X_GATE};

use super::{BuiltFigure, EXPERIMENT_GREY, FigureKind, file_stem};
use crate::plot::{Figure, Layer, Panel, SeriesLabelPosition, XyPanel, color_for};
use crate::study::{Case, Study};

/// One line per finished case, coloured by its pair, drawn pair by pair so
/// the legend lists the pairs in order (one entry each).
fn case_lines(
    study: &Study,
    keep: &dyn Fn(&Case) -> bool,
    series: impl Fn(&Case) -> Vec<(f64, f64)>,
) -> Vec<Layer> {
    let mut layers = Vec::new();
    for pair in &study.pairs {
        let of_pair = study
            .cases
            .iter()
            .filter(|c| c.row.is_ok() && c.pair() == *pair && keep(c));
        for (i, case) in of_pair.enumerate() {
            layers.push(Layer::Lines {
                label: if i == 0 { pair.clone() } else { String::new() },
                lines: vec![series(case)],
                color: color_for(pair, &study.pairs),
                width: 2,
            });
        }
    }
    layers
}

/// Error against time for every case.
pub fn error_time_figure(study: &Study) -> BuiltFigure {
    let layers = case_lines(study, &|_| true, |c| {
        c.row
            .t_exp
            .iter()
            .zip(&c.row.errors)
            .map(|(&t, &e)| (t, 100.0 * e))
            .collect()
    });
    BuiltFigure {
        figure: Figure {
            stem: "error_vs_time".to_owned(),
            title: "Overlap error against time, every case".to_owned(),
            panels: vec![Panel::Xy(XyPanel {
                caption: String::new(),
                x_label: "experiment time t_exp (s)".to_owned(),
                y_label: "overlap error (%)".to_owned(),
                x_range: None,
                y_range: None,
                layers,
                legend: Some(SeriesLabelPosition::UpperRight),
                right_gutter: 0,
            })],
            columns: 1,
            panel_size: (1200, 600),
        },
        kind: FigureKind::ErrorTime,
        case_id: None,
        caption: "Overlap error of each reference time (docs/metric.md §5.6), one line per case, coloured by EOS x viscosity pair.".to_owned(),
    }
}

/// Front position against time: every case, the experiment's fronts (from
/// its profiles) and the Stoker bore (its t = 0 is the simulation's, so it
/// is drawn at t_exp = t + shift).
pub fn front_time_figure(study: &Study) -> BuiltFigure {
    fronts_of(
        study,
        &|_| true,
        "front_vs_time",
        "Wave-front position against time".to_owned(),
        "Cases",
    )
}

/// The front figure of each reading of (q1, q2) when the study varies it
/// (the paper's claims about the front depend on the reading); none when
/// it does not, the figure of every case being that reading's.
pub fn reading_front_figures(study: &Study) -> Vec<BuiltFigure> {
    let readings = study.readings();
    if readings.len() < 2 {
        return Vec::new();
    }
    readings
        .iter()
        .map(|reading| {
            fronts_of(
                study,
                &|c| c.reading() == *reading,
                &format!("front_vs_time_{}", file_stem(reading)),
                format!("Wave-front position against time, q_convention = {reading}"),
                &format!("Cases with q_convention = {reading}"),
            )
        })
        .collect()
}

/// The front figure of the cases `keep` accepts.
fn fronts_of(
    study: &Study,
    keep: &dyn Fn(&Case) -> bool,
    stem: &str,
    title: String,
    which: &str,
) -> BuiltFigure {
    let mut layers = case_lines(study, keep, |c| {
        c.row
            .t_exp
            .iter()
            .zip(&c.row.fronts)
            .map(|(&t, &x)| (t, x))
            .collect()
    });
    let times = study.times();
    let (t0, t1) = times
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let fronts = study.experiment_fronts();
    if !fronts.is_empty() {
        layers.push(Layer::Markers {
            label: "experiment".to_owned(),
            points: fronts,
            color: EXPERIMENT_GREY,
            radius: 6,
        });
    }
    if let (Some(depth), true) = (study.depth, t1 > t0) {
        let tank = study
            .reference
            .as_ref()
            .map_or(wetbed_reference::TANK_DEPTH, |r| r.tank_depth);
        if let Ok(stoker) = Stoker::new(tank, depth, G) {
            const SAMPLES: usize = 100;
            let line = (0..=SAMPLES)
                .map(|i| t0 + (t1 - t0) * i as f64 / SAMPLES as f64)
                .filter(|t| t - study.shift > 0.0)
                .map(|t| (t, X_GATE + stoker.x_c(t - study.shift)))
                .collect();
            layers.push(Layer::Lines {
                label: "Stoker (1957) bore".to_owned(),
                lines: vec![line],
                color: plotters::style::BLACK,
                width: 2,
            });
        }
    }
    BuiltFigure {
        figure: Figure {
            stem: stem.to_owned(),
            title,
            panels: vec![Panel::Xy(XyPanel {
                caption: String::new(),
                x_label: "experiment time t_exp (s)".to_owned(),
                y_label: "front position x (m)".to_owned(),
                x_range: None,
                y_range: None,
                layers,
                legend: Some(SeriesLabelPosition::LowerRight),
                right_gutter: 0,
            })],
            columns: 1,
            panel_size: (1200, 600),
        },
        kind: FigureKind::FrontTime,
        case_id: None,
        caption: format!(
            "Front: the most downstream x where the surface stands {:.0} cm above the bed depth. {which} coloured by EOS x viscosity pair; grey: the experiment's front (from its profiles, or the front_exp of the cases' metrics); black: Stoker's bore from the gate at x = {X_GATE} m, drawn at t_exp = t + {:.3} s (shallow water, no gate; in the 0.38 m tank it holds until the rarefaction returns from the back wall, t of about 0.31 s).",
            100.0 * DEFAULT_FRONT_THRESHOLD,
            study.shift
        ),
    }
}
