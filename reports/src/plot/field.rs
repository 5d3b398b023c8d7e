//! Colour-mapped scalar fields on a regular grid, with a scale bar and
//! overlays (Figure 3 left: |v| with the experimental points).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use super::style;
use super::xy::{Layer, draw_layers, padded_range};

/// A scalar field sampled at the nodes of a regular grid, x fastest; NaN
/// marks a node without fluid (drawn white).
#[derive(Debug, Clone)]
pub struct FieldPanel {
    /// Caption above the map.
    pub caption: String,
    /// x axis description with unit.
    pub x_label: String,
    /// y axis description with unit.
    pub y_label: String,
    /// Scale-bar description with unit (`|v| (m/s)`).
    pub value_label: String,
    /// Number of grid columns.
    pub nx: usize,
    /// Number of grid rows.
    pub ny: usize,
    /// First node, m.
    pub origin: (f64, f64),
    /// Node spacing in x and y, m.
    pub spacing: (f64, f64),
    /// `nx * ny` values, x fastest.
    pub values: Vec<f64>,
    /// Drawn over the map.
    pub overlays: Vec<Layer>,
    /// Visible x range; `None` shows the whole grid.
    pub x_range: Option<(f64, f64)>,
    /// Visible y range; `None` shows the whole grid.
    pub y_range: Option<(f64, f64)>,
}

/// Width of the scale bar strip, pixels.
pub const SCALE_BAR_WIDTH: u32 = 120;
/// At most this many cells per axis are drawn (coarser grids are drawn as
/// they are; finer ones are sampled every k-th node so the SVG stays small).
const MAX_CELLS_PER_AXIS: usize = 400;
/// Colour levels of the map: neighbouring cells of one level in a row are
/// drawn as one rectangle (fewer SVG elements, no visible banding).
const COLOR_LEVELS: f64 = 64.0;

/// Cells of one row with the same colour level, drawn as one rectangle.
#[derive(Debug, Clone, PartialEq)]
struct ColorRun {
    lower_left: (f64, f64),
    upper_right: (f64, f64),
    color: RGBColor,
}

impl FieldPanel {
    /// The finite range of the values; (0, 1) when there is none.
    fn value_range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else if lo.is_finite() {
            (lo, lo + 1.0)
        } else {
            (0.0, 1.0)
        }
    }

    /// Position of node (i, j), m.
    fn node(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.origin.0 + i as f64 * self.spacing.0,
            self.origin.1 + j as f64 * self.spacing.1,
        )
    }

    /// The colour level (0..=COLOR_LEVELS) of a finite value in `(lo, hi)`.
    fn level(value: f64, (lo, hi): (f64, f64)) -> u32 {
        (((value - lo) / (hi - lo)).clamp(0.0, 1.0) * COLOR_LEVELS).round() as u32
    }

    /// The map as rectangles: rows (every k-th when the grid is finer than
    /// MAX_CELLS_PER_AXIS), consecutive cells of one colour level merged.
    fn color_runs(&self, range: (f64, f64)) -> Vec<ColorRun> {
        let stride_x = self.nx.div_ceil(MAX_CELLS_PER_AXIS).max(1);
        let stride_y = self.ny.div_ceil(MAX_CELLS_PER_AXIS).max(1);
        let hx = 0.5 * self.spacing.0 * stride_x as f64;
        let hy = 0.5 * self.spacing.1 * stride_y as f64;
        let mut runs = Vec::new();
        for j in (0..self.ny).step_by(stride_y) {
            let mut open: Option<(u32, usize, usize)> = None; // (level, first i, last i)
            let close = |run: Option<(u32, usize, usize)>, runs: &mut Vec<ColorRun>| {
                if let Some((level, first, last)) = run {
                    let (x0, y) = self.node(first, j);
                    let (x1, _) = self.node(last, j);
                    let t = f64::from(level) / COLOR_LEVELS;
                    runs.push(ColorRun {
                        lower_left: (x0 - hx, y - hy),
                        upper_right: (x1 + hx, y + hy),
                        color: ViridisRGB.get_color(t as f32),
                    });
                }
            };
            for i in (0..self.nx).step_by(stride_x) {
                let value = self
                    .values
                    .get(j * self.nx + i)
                    .copied()
                    .unwrap_or(f64::NAN);
                let level = value.is_finite().then(|| Self::level(value, range));
                match (open, level) {
                    (Some((l, first, _)), Some(level)) if l == level => open = Some((l, first, i)),
                    (_, level) => {
                        close(open.take(), &mut runs);
                        open = level.map(|level| (level, i, i));
                    }
                }
            }
            close(open, &mut runs);
        }
        runs
    }

    /// Draws the map and its scale bar into `area`.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let (width, _) = area.dim_in_pixel();
        let (map_area, bar_area) = area.split_horizontally(width.saturating_sub(SCALE_BAR_WIDTH));
        let corners = [
            self.node(0, 0),
            self.node(self.nx.saturating_sub(1), self.ny.saturating_sub(1)),
        ];
        let x = self
            .x_range
            .unwrap_or_else(|| padded_range(corners.iter().map(|c| c.0)));
        let y = self
            .y_range
            .unwrap_or_else(|| padded_range(corners.iter().map(|c| c.1)));
        let mut chart = ChartBuilder::on(&map_area)
            .caption(&self.caption, style::caption_font())
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(style::axis_font())
            .label_style(style::label_font())
            .draw()
            .map_err(err)?;
        let (lo, hi) = self.value_range();
        let cells = self
            .color_runs((lo, hi))
            .into_iter()
            .map(|run| Rectangle::new([run.lower_left, run.upper_right], run.color.filled()));
        chart.draw_series(cells).map_err(err)?;
        draw_layers(
            &mut chart,
            &self.overlays,
            Some(SeriesLabelPosition::UpperRight),
        )?;
        self.draw_scale_bar(&bar_area, (lo, hi))
    }

    /// The colour scale: a vertical strip from `lo` to `hi` with its axis.
    fn draw_scale_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (lo, hi): (f64, f64),
    ) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let mut bar = ChartBuilder::on(area)
            .margin_top(40)
            .margin_bottom(60)
            .margin_right(8)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(err)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(&self.value_label)
            .axis_desc_style(style::axis_font())
            .label_style(style::label_font())
            .draw()
            .map_err(err)?;
        const STEPS: usize = 100;
        let step = (hi - lo) / STEPS as f64;
        bar.draw_series((0..STEPS).map(|k| {
            let v0 = lo + k as f64 * step;
            let color =
                ViridisRGB.get_color_normalized((v0 + 0.5 * step) as f32, lo as f32, hi as f32);
            Rectangle::new([(0.0, v0), (1.0, v0 + step)], color.filled())
        }))
        .map_err(err)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(values: Vec<f64>, nx: usize) -> FieldPanel {
        FieldPanel {
            caption: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            value_label: String::new(),
            ny: values.len() / nx,
            nx,
            origin: (0.0, 0.0),
            spacing: (1.0, 1.0),
            values,
            overlays: vec![],
            x_range: None,
            y_range: None,
        }
    }

    #[test]
    fn equal_neighbours_merge_and_no_fluid_breaks_a_run() {
        // Row: 0, 0, NaN, 1, 1 on (0, 1): runs [-0.5, 1.5] level 0 and [2.5, 4.5] level 64.
        let p = panel(vec![0.0, 0.0, f64::NAN, 1.0, 1.0], 5);
        let runs = p.color_runs((0.0, 1.0));
        assert_eq!(runs.len(), 2);
        assert_eq!(
            (runs[0].lower_left, runs[0].upper_right),
            ((-0.5, -0.5), (1.5, 0.5))
        );
        assert_eq!(
            (runs[1].lower_left, runs[1].upper_right),
            ((2.5, -0.5), (4.5, 0.5))
        );
        assert_ne!(runs[0].color, runs[1].color);
    }
}
