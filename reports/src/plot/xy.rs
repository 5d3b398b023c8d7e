//! X-y panels: lines, markers and shaded polygons on linear axes.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::style;

/// One thing drawn on an x-y panel. A label puts it in the legend (an empty
/// label keeps it out, so many curves of one kind share one entry).
#[derive(Debug, Clone)]
pub enum Layer {
    /// Polylines; a NaN point breaks a polyline into pieces.
    Lines {
        /// Legend text.
        label: String,
        /// The polylines, each a list of (x, y).
        lines: Vec<Vec<(f64, f64)>>,
        /// Colour.
        color: RGBColor,
        /// Stroke width, pixels.
        width: u32,
    },
    /// Filled circles.
    Markers {
        /// Legend text.
        label: String,
        /// The points.
        points: Vec<(f64, f64)>,
        /// Colour.
        color: RGBColor,
        /// Radius, pixels.
        radius: u32,
    },
    /// A filled polygon (even-odd regions are drawn as the polygon plotters
    /// fills), with its outline.
    Area {
        /// Legend text.
        label: String,
        /// The polygon's corners in order.
        polygon: Vec<(f64, f64)>,
        /// Colour (drawn translucent).
        color: RGBColor,
    },
}

impl Layer {
    fn label(&self) -> &str {
        match self {
            Layer::Lines { label, .. }
            | Layer::Markers { label, .. }
            | Layer::Area { label, .. } => label,
        }
    }

    /// Every finite point of the layer, for automatic axis ranges.
    fn points(&self) -> Box<dyn Iterator<Item = (f64, f64)> + '_> {
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        match self {
            Layer::Lines { lines, .. } => Box::new(lines.iter().flatten().filter(finite).copied()),
            Layer::Markers { points, .. } => Box::new(points.iter().filter(finite).copied()),
            Layer::Area { polygon, .. } => Box::new(polygon.iter().filter(finite).copied()),
        }
    }
}

/// An x-y chart: a caption, axis descriptions with units, fixed or
/// automatic ranges, and layers drawn in order (first at the bottom).
#[derive(Debug, Clone)]
pub struct XyPanel {
    /// Caption above the plotting area.
    pub caption: String,
    /// x axis description with its unit.
    pub x_label: String,
    /// y axis description with its unit.
    pub y_label: String,
    /// x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// What is drawn.
    pub layers: Vec<Layer>,
    /// Where to draw the legend; `None` draws none.
    pub legend: Option<SeriesLabelPosition>,
    /// Pixels left empty at the right, so the axes line up with a field
    /// panel's scale bar above or below.
    pub right_gutter: u32,
}

/// Splits a polyline into the pieces whose points are `visible` (NaN
/// points are never visible, so they break a line too).
fn visible_pieces(
    line: &[(f64, f64)],
    visible: impl Fn(&(f64, f64)) -> bool,
) -> Vec<Vec<(f64, f64)>> {
    line.split(|p| !visible(p))
        .filter(|piece| !piece.is_empty())
        .map(<[_]>::to_vec)
        .collect()
}

/// A range around `values` with 5 % padding; (0, 1) when there are none.
pub(super) fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

impl XyPanel {
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let points = || self.layers.iter().flat_map(Layer::points);
        let x = self
            .x_range
            .unwrap_or_else(|| padded_range(points().map(|p| p.0)));
        let y = self
            .y_range
            .unwrap_or_else(|| padded_range(points().map(|p| p.1)));
        (x, y)
    }

    /// Draws the panel into `area`.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let (x, y) = self.ranges();
        let (width, _) = area.dim_in_pixel();
        let (area, _) = area.split_horizontally(width.saturating_sub(self.right_gutter));
        let mut chart = ChartBuilder::on(&area)
            .caption(&self.caption, style::caption_font())
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(style::axis_font())
            .label_style(style::label_font())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        draw_layers(&mut chart, &self.layers, self.legend.clone())
    }
}

/// The chart type of every x-y panel and of the field overlays.
pub(super) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `layers` in order on `chart`, then the legend when asked and when
/// a layer has a label.
pub(super) fn draw_layers<'a, DB: DrawingBackend + 'a>(
    chart: &mut XyChart<'a, DB>,
    layers: &[Layer],
    legend: Option<SeriesLabelPosition>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    // plotters clips to the panel, not to the axes: leave out what is outside.
    let (xs, ys) = (
        chart.plotting_area().get_x_range(),
        chart.plotting_area().get_y_range(),
    );
    let visible = |p: &(f64, f64)| xs.contains(&p.0) && ys.contains(&p.1);
    for layer in layers {
        let legend_color = match layer {
            Layer::Lines { color, .. }
            | Layer::Markers { color, .. }
            | Layer::Area { color, .. } => *color,
        };
        let drawn = match layer {
            Layer::Lines {
                lines,
                color,
                width,
                ..
            } => {
                let style = ShapeStyle::from(color).stroke_width(*width);
                // Segment by segment: plotters' bitmap backend joins wide
                // polylines with unlimited miters, which shoot spikes across
                // the figure where a surface turns back on itself.
                let segments: Vec<_> = lines
                    .iter()
                    .flat_map(|l| visible_pieces(l, visible))
                    .flat_map(|piece| {
                        let single = (piece.len() == 1).then(|| vec![piece[0], piece[0]]);
                        let pairs: Vec<_> = piece.windows(2).map(<[_]>::to_vec).collect();
                        single.into_iter().chain(pairs)
                    })
                    .collect();
                chart
                    .draw_series(segments.into_iter().map(|s| PathElement::new(s, style)))
                    .map_err(err)?
            }
            Layer::Markers {
                points,
                color,
                radius,
                ..
            } => chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| visible(p))
                        .map(|p| Circle::new(*p, *radius, color.filled())),
                )
                .map_err(err)?,
            Layer::Area { polygon, color, .. } => {
                let fill = color.mix(0.35).filled();
                let outline = ShapeStyle::from(color.mix(0.8)).stroke_width(1);
                let mut closed = polygon.clone();
                closed.extend(polygon.first().copied());
                chart
                    .draw_series(std::iter::once(Polygon::new(polygon.clone(), fill)))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(closed, outline)))
                    .map_err(err)?
            }
        };
        if !layer.label().is_empty() {
            drawn.label(layer.label()).legend(move |(px, py)| {
                Rectangle::new([(px, py - 4), (px + 18, py + 4)], legend_color.filled())
            });
        }
    }
    if let Some(position) = legend.filter(|_| layers.iter().any(|l| !l.label().is_empty())) {
        chart
            .configure_series_labels()
            .position(position)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(style::label_font())
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_points_break_a_polyline() {
        let line = [
            (0.0, 0.0),
            (1.0, 1.0),
            (f64::NAN, 0.0),
            (2.0, 2.0),
            (f64::NAN, f64::NAN),
        ];
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        assert_eq!(
            visible_pieces(&line, finite),
            vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(2.0, 2.0)]]
        );
    }

    #[test]
    fn range_is_padded_by_five_percent() {
        // 0..10 padded by 0.05 * 10 = 0.5 on both sides.
        assert_eq!(padded_range([0.0, 10.0, 4.0].into_iter()), (-0.5, 10.5));
        assert_eq!(padded_range(std::iter::empty()), (0.0, 1.0));
    }
}
