//! Figure 3: a case's velocity field with the experimental points, and its
//! dummy nodes with the streamlines.

use super::{BuiltFigure, FigureKind, PAPER_BLUE, PAPER_RED, file_stem, time_caption};
use crate::ReportError;
use crate::case_files::{read_dummies, read_grid, read_streamlines};
use crate::plot::{
    FieldPanel, Figure, Layer, Panel, SCALE_BAR_WIDTH, SeriesLabelPosition, XyPanel,
};
use crate::study::{Case, Study};

/// Figure 3 for `case` at reference time `k`: the |v| field with the
/// experimental points, and the dummy nodes with the streamlines.
pub fn field_figure(
    study: &Study,
    case: &Case,
    k: usize,
) -> Result<Option<BuiltFigure>, ReportError> {
    let Some(grid) = read_grid(&case.post_dir, k)? else {
        return Ok(None);
    };
    let t_exp = study.times().get(k).copied().unwrap_or(f64::NAN);
    let x_range = (
        grid.origin.0,
        grid.origin.0 + grid.spacing.0 * (grid.nx.max(1) - 1) as f64,
    );
    let y_range = (
        grid.origin.1,
        grid.origin.1 + grid.spacing.1 * (grid.ny.max(1) - 1) as f64,
    );
    let points: Vec<(f64, f64)> = study
        .reference
        .as_ref()
        .and_then(|r| r.profiles.get(k))
        .map(|p| p.points().map(|[x, y]| (x, y)).collect())
        .unwrap_or_default();
    let field = Panel::Field(FieldPanel {
        caption: format!("|v| at {}", time_caption(study, k, t_exp)),
        x_label: "x (m)".to_owned(),
        y_label: "y (m)".to_owned(),
        value_label: "|v| (m/s)".to_owned(),
        nx: grid.nx,
        ny: grid.ny,
        origin: grid.origin,
        spacing: grid.spacing,
        values: grid.vmag,
        overlays: vec![Layer::Markers {
            label: "experiment".to_owned(),
            points,
            color: PAPER_RED,
            radius: 3,
        }],
        x_range: Some(x_range),
        y_range: Some(y_range),
    });
    let dummies = read_dummies(&case.post_dir, k)?.unwrap_or_default();
    let streamlines = read_streamlines(&case.post_dir, k)?.unwrap_or_default();
    let lines = Panel::Xy(XyPanel {
        caption: format!("dummy nodes and {} streamlines", streamlines.len()),
        x_label: "x (m)".to_owned(),
        y_label: "y (m)".to_owned(),
        x_range: Some(x_range),
        y_range: Some(y_range),
        layers: vec![
            Layer::Lines {
                label: "streamlines".to_owned(),
                lines: streamlines,
                color: PAPER_BLUE,
                width: 1,
            },
            Layer::Markers {
                label: "dummy nodes".to_owned(),
                points: dummies,
                color: PAPER_RED,
                radius: 2,
            },
        ],
        legend: Some(SeriesLabelPosition::UpperRight),
        right_gutter: SCALE_BAR_WIDTH,
    });
    let id = &case.row.case_id;
    Ok(Some(BuiltFigure {
        figure: Figure {
            stem: file_stem(&format!("fig3_{id}_t{k:02}")),
            title: format!("{id}: velocity field and streamlines (cf. paper Figure 3)"),
            panels: vec![field, lines],
            columns: 1,
            panel_size: (1400, 420),
        },
        kind: FigureKind::Field,
        case_id: Some(id.clone()),
        caption: format!(
            "Top: |v| on the post-processing grid (white: no fluid) with the experimental points (red). Below: the dummy nodes (red) that form the free surface and the streamlines (blue). Case {id}, reference time {}.",
            k + 1
        ),
    }))
}
