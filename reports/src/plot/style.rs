//! Fonts and colours shared by every panel, so all figures look alike.

use plotters::prelude::*;

use crate::fonts::FAMILY;

/// Colour-blind-safe series colours (Okabe & Ito 2008, with black last).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(240, 228, 66),  // yellow
    RGBColor(0, 0, 0),       // black
];

/// The colour of series number `index` (cycling through the palette).
pub fn series_color(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// A stable colour for a label among `labels` (its position in the list).
pub fn color_for(label: &str, labels: &[String]) -> RGBColor {
    series_color(labels.iter().position(|l| l == label).unwrap_or(0))
}

/// The figure title font.
pub(crate) fn title_font() -> TextStyle<'static> {
    (FAMILY, 24, FontStyle::Bold).into_font().color(&BLACK)
}

/// A panel's caption font.
pub(crate) fn caption_font() -> TextStyle<'static> {
    (FAMILY, 19).into_font().color(&BLACK)
}

/// Axis descriptions ("x (m)").
pub(crate) fn axis_font() -> TextStyle<'static> {
    (FAMILY, 17).into_font().color(&BLACK)
}

/// Tick labels and legends.
pub(crate) fn label_font() -> TextStyle<'static> {
    (FAMILY, 15).into_font().color(&BLACK)
}

/// Small text printed on bars.
pub(crate) fn value_font() -> TextStyle<'static> {
    (FAMILY, 13).into_font().color(&BLACK)
}
