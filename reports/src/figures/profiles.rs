//! Free surfaces over the experiment: Figures 5-8 (the EOS x viscosity
//! cases of a group) and each case's own figure.

use super::{
    BuiltFigure, EXPERIMENT_GREY, FigureKind, fig9_axes, file_stem, group_label, time_caption,
};
use crate::ReportError;
use crate::case_files::read_surface;
use crate::plot::{Figure, Layer, Panel, SeriesLabelPosition, XyPanel, color_for};
use crate::study::{Case, PAIR_PARAMS, Study};

/// Experimental profile layers of reference time `k`: shaded polygon and points.
fn experiment_layers(study: &Study, k: usize, label: bool) -> Vec<Layer> {
    let Some(profile) = study.reference.as_ref().and_then(|r| r.profiles.get(k)) else {
        return Vec::new();
    };
    let name = |s: &str| if label { s.to_owned() } else { String::new() };
    vec![
        Layer::Area {
            label: name("experiment"),
            polygon: profile.polygon().into_iter().map(|[x, y]| (x, y)).collect(),
            color: EXPERIMENT_GREY,
        },
        Layer::Markers {
            label: String::new(),
            points: profile.points().map(|[x, y]| (x, y)).collect(),
            color: EXPERIMENT_GREY,
            radius: 2,
        },
    ]
}

/// Axis ranges of the surface panels: the reference window with a margin,
/// and the bed up to 1.3 times the highest experimental point.
fn surface_ranges(study: &Study) -> [Option<(f64, f64)>; 2] {
    let Some(reference) = &study.reference else {
        return [None, None];
    };
    let (x0, x1) = reference.x_window();
    let y_max = reference
        .profiles
        .iter()
        .map(|p| p.y_max())
        .fold(0.0, f64::max);
    [
        Some((x0 - 0.05, x1 + 0.05)),
        Some((0.0, 1.3 * y_max.max(0.01))),
    ]
}

/// One panel per reference time: the experiment and the surfaces of `cases`
/// (each coloured by its EOS x viscosity pair).
pub fn profile_figure(
    study: &Study,
    stem: &str,
    title: &str,
    cases: &[&Case],
) -> Result<Figure, ReportError> {
    let [x_range, y_range] = surface_ranges(study);
    let times = study.times();
    let mut panels = Vec::with_capacity(times.len());
    for (k, &t_exp) in times.iter().enumerate() {
        let mut layers = experiment_layers(study, k, k == 0);
        for case in cases {
            if let Some(lines) = read_surface(&case.post_dir, k)? {
                layers.push(Layer::Lines {
                    label: if k == 0 { case.pair() } else { String::new() },
                    lines,
                    color: color_for(&case.pair(), &study.pairs),
                    width: 2,
                });
            }
        }
        panels.push(Panel::Xy(XyPanel {
            caption: time_caption(study, k, t_exp),
            x_label: "x (m)".to_owned(),
            y_label: "y (m)".to_owned(),
            x_range,
            y_range,
            layers,
            legend: (k == 0).then_some(SeriesLabelPosition::UpperRight),
            right_gutter: 0,
        }));
    }
    Ok(Figure {
        stem: file_stem(stem),
        title: title.to_owned(),
        panels,
        columns: 2,
        panel_size: (760, 330),
    })
}

/// Figures 5-8: per resolution (or per value of the first non-pair axis),
/// the six EOS x viscosity cases over the experiment. Other parameters are
/// held at the best case's values.
pub fn surface_figures(study: &Study) -> Result<Vec<BuiltFigure>, ReportError> {
    let axis = fig9_axes(study).into_iter().next().unwrap_or_default();
    let Some(best) = study.best().or(study.cases.first()) else {
        return Ok(Vec::new());
    };
    let held: Vec<&str> = study
        .axes
        .iter()
        .map(|a| a.name.as_str())
        .filter(|n| *n != axis && !PAIR_PARAMS.contains(n))
        .collect();
    let values = study.values_of(&axis);
    let mut figures = Vec::new();
    for value in values {
        let in_group = |c: &&Case| axis.is_empty() || c.param(&axis) == value;
        let like_best = |c: &&Case| held.iter().all(|n| c.param(n) == best.param(n));
        let chosen: Vec<&Case> = study
            .pairs
            .iter()
            .filter_map(|pair| {
                let of_pair = || {
                    study
                        .cases
                        .iter()
                        .filter(in_group)
                        .filter(|c| c.pair() == *pair && c.row.is_ok())
                };
                of_pair().find(like_best).or_else(|| of_pair().next())
            })
            .collect();
        if chosen.is_empty() {
            continue;
        }
        let group = group_label(&axis, &value);
        let held_text: Vec<String> = held
            .iter()
            .map(|n| format!("{n} = {}", best.param(n)))
            .collect();
        let figure = profile_figure(
            study,
            &format!(
                "surfaces_{}",
                if axis.is_empty() {
                    "all".to_owned()
                } else {
                    format!("{axis}_{value}")
                }
            ),
            &format!("Free surfaces, {group}, over the experiment (cf. paper Figures 5-8)"),
            &chosen,
        )?;
        figures.push(BuiltFigure {
            figure,
            kind: FigureKind::Surfaces,
            case_id: None,
            caption: format!(
                "Free surfaces (dummy nodes, else the highest fluid node per column) of the EOS x viscosity cases with {group}{}; grey: the experimental profile (shaded) and its points.",
                if held_text.is_empty() { String::new() } else { format!(", {}", held_text.join(", ")) }
            ),
        });
    }
    Ok(figures)
}

/// A case's own figure: its surfaces over the experiment at every time.
pub fn case_figure(study: &Study, case: &Case) -> Result<BuiltFigure, ReportError> {
    let id = &case.row.case_id;
    Ok(BuiltFigure {
        figure: profile_figure(
            study,
            &format!("case_{id}"),
            &format!("{id}: free surface over the experiment"),
            &[case],
        )?,
        kind: FigureKind::Case,
        case_id: Some(id.clone()),
        caption: format!(
            "Free surface of {id} (coloured) over the experimental profile (grey) at each reference time."
        ),
    })
}
