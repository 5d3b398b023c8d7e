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
const SCALE_BAR_WIDTH: u32 = 120;
/// At most this many cells per axis are drawn (coarser grids are drawn as
/// they are; finer ones are sampled every k-th node so the SVG stays small).
const MAX_CELLS_PER_AXIS: usize = 600;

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
        let stride_x = self.nx.div_ceil(MAX_CELLS_PER_AXIS).max(1);
        let stride_y = self.ny.div_ceil(MAX_CELLS_PER_AXIS).max(1);
        let (hx, hy) = (
            0.5 * self.spacing.0 * stride_x as f64,
            0.5 * self.spacing.1 * stride_y as f64,
        );
        let cells = (0..self.ny).step_by(stride_y).flat_map(|j| {
            (0..self.nx).step_by(stride_x).filter_map(move |i| {
                let value = *self.values.get(j * self.nx + i)?;
                value.is_finite().then(|| {
                    let (cx, cy) = self.node(i, j);
                    let color = ViridisRGB.get_color_normalized(value as f32, lo as f32, hi as f32);
                    Rectangle::new([(cx - hx, cy - hy), (cx + hx, cy + hy)], color.filled())
                })
            })
        });
        chart.draw_series(cells).map_err(err)?;
        draw_layers(&mut chart, &self.overlays, true)?;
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
