//! Grouped bar charts with the values printed on the bars (Figure 9).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style;

/// One bar: its series (the legend entry it belongs to), its value, and an
/// optional uncertainty interval drawn as a whisker.
#[derive(Debug, Clone)]
pub struct Bar {
    /// Series name; must be one of the panel's `series`.
    pub series: String,
    /// Bar height; `None` leaves the slot empty (e.g. a failed case).
    pub value: Option<f64>,
    /// Lower end of the whisker.
    pub low: Option<f64>,
    /// Upper end of the whisker.
    pub high: Option<f64>,
    /// The part of the value that is the instrument's (Figure 9: the
    /// metric's floor at the bar's d0), drawn pale under a black line.
    pub floor: Option<f64>,
}

/// A group of bars sharing one label on the x axis.
#[derive(Debug, Clone)]
pub struct BarGroup {
    /// Label under the group; `\n` breaks it into lines.
    pub label: String,
    /// The bars, in any order (placed by their series).
    pub bars: Vec<Bar>,
}

/// A grouped bar chart.
#[derive(Debug, Clone)]
pub struct BarPanel {
    /// Caption above the chart.
    pub caption: String,
    /// Description of what the groups are (under the group labels).
    pub x_label: String,
    /// Description of the bar values, with unit.
    pub y_label: String,
    /// Series in legend and slot order; colour i is `series_color(i)`.
    pub series: Vec<String>,
    /// The groups, left to right.
    pub groups: Vec<BarGroup>,
    /// Decimals of the printed values.
    pub decimals: usize,
}

/// Height of one line of a group label, px (the axis font is 17 px).
const LABEL_LINE: i32 = 20;

/// Fraction of a group's width that its bars fill.
const GROUP_FILL: f64 = 0.84;

/// A bar with a whisker holds its printed value inside when it is at least
/// this fraction of the y axis tall (room for one line of the value font).
const TALL_ENOUGH_FOR_LABEL: f64 = 0.08;

impl BarPanel {
    /// x extent of the bar of `series` in group `group`.
    fn slot(&self, group: usize, series: usize) -> (f64, f64) {
        let width = GROUP_FILL / self.series.len().max(1) as f64;
        let left = group as f64 + (1.0 - GROUP_FILL) / 2.0 + series as f64 * width;
        (left + 0.06 * width, left + 0.94 * width)
    }

    /// Top of the y axis: the highest bar or whisker plus room for the
    /// printed values and the legend.
    fn y_max(&self) -> f64 {
        let top = self
            .groups
            .iter()
            .flat_map(|g| &g.bars)
            .flat_map(|b| [b.value, b.high])
            .flatten()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        if top > 0.0 { top * 1.35 } else { 1.0 }
    }

    /// Lines of the tallest group label.
    fn label_lines(&self) -> i32 {
        let most = self.groups.iter().map(|g| g.label.lines().count()).max();
        most.unwrap_or(1).max(1) as i32
    }

    /// Draws the panel into `area`.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let groups = self.groups.len().max(1) as f64;
        let extra_lines = self.label_lines() - 1;
        let mut chart = ChartBuilder::on(area)
            .caption(&self.caption, style::caption_font())
            .margin(12)
            .x_label_area_size(64 + LABEL_LINE * extra_lines)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..groups, 0.0..self.y_max())
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .x_label_formatter(&|_| String::new())
            .y_desc(&self.y_label)
            .axis_desc_style(style::axis_font())
            .label_style(style::label_font())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for (i, name) in self.series.iter().enumerate() {
            let color = style::series_color(i);
            chart
                .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.filled())
                });
        }
        for (g, group) in self.groups.iter().enumerate() {
            for bar in &group.bars {
                let Some(s) = self.series.iter().position(|n| *n == bar.series) else {
                    continue;
                };
                self.draw_bar(&mut chart, g, s, bar).map_err(err)?;
            }
        }
        let centered_top = Pos::new(HPos::Center, VPos::Top);
        for (g, group) in self.groups.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(g as f64 + 0.5, 0.0));
            let (ox, oy) = area.get_base_pixel();
            for (i, line) in group.label.lines().enumerate() {
                area.draw(&Text::new(
                    line.to_owned(),
                    (px - ox, py - oy + 8 + LABEL_LINE * i as i32),
                    style::axis_font().pos(centered_top),
                ))
                .map_err(err)?;
            }
        }
        let (px, py) = chart.backend_coord(&(groups / 2.0, 0.0));
        let (ox, oy) = area.get_base_pixel();
        area.draw(&Text::new(
            self.x_label.clone(),
            (px - ox, py - oy + 34 + LABEL_LINE * extra_lines),
            style::label_font().pos(centered_top),
        ))
        .map_err(err)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(style::label_font())
            .draw()
            .map_err(err)
    }

    /// One bar, its whisker and its printed value.
    fn draw_bar<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<
            DB,
            Cartesian2d<
                plotters::coord::types::RangedCoordf64,
                plotters::coord::types::RangedCoordf64,
            >,
        >,
        group: usize,
        series: usize,
        bar: &Bar,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let Some(value) = bar.value.filter(|v| v.is_finite()) else {
            return Ok(());
        };
        let (x0, x1) = self.slot(group, series);
        let color = style::series_color(series);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, 0.0), (x1, value)],
            color.filled(),
        )))?;
        if let Some(floor) = bar.floor.filter(|f| f.is_finite() && *f > 0.0) {
            let floor = floor.min(value);
            chart.draw_series([
                Rectangle::new([(x0, 0.0), (x1, floor)], WHITE.mix(0.55).filled()),
                Rectangle::new([(x0, floor), (x1, floor)], BLACK.stroke_width(3)),
            ])?;
        }
        let mid = 0.5 * (x0 + x1);
        let mut label = style::value_font().pos(Pos::new(HPos::Center, VPos::Bottom));
        let mut label_at = value;
        if let (Some(low), Some(high)) = (bar.low, bar.high) {
            let cap = 0.25 * (x1 - x0);
            let ink = ShapeStyle::from(&BLACK).stroke_width(2);
            chart.draw_series([
                PathElement::new(vec![(mid, low), (mid, high)], ink),
                PathElement::new(vec![(mid - cap, low), (mid + cap, low)], ink),
                PathElement::new(vec![(mid - cap, high), (mid + cap, high)], ink),
            ])?;
            // The value goes inside the bar, under its top, so that it is
            // not read as the whisker's end; a bar too short to hold it
            // keeps it above the whisker.
            if value > TALL_ENOUGH_FOR_LABEL * self.y_max() {
                label = style::value_font()
                    .color(&WHITE)
                    .pos(Pos::new(HPos::Center, VPos::Top));
                label_at = value - 0.02 * self.y_max();
            } else {
                label_at = label_at.max(high);
            }
        }
        chart.draw_series(std::iter::once(Text::new(
            format!("{value:.*}", self.decimals),
            (mid, label_at),
            label,
        )))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_of_a_group_do_not_overlap_and_stay_inside_it() {
        let panel = BarPanel {
            caption: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: vec!["a".into(), "b".into(), "c".into()],
            groups: vec![],
            decimals: 1,
        };
        let slots: Vec<_> = (0..3).map(|s| panel.slot(1, s)).collect();
        assert!(slots[0].0 > 1.0 && slots[2].1 < 2.0);
        assert!(slots.windows(2).all(|w| w[0].1 < w[1].0));
    }
}
