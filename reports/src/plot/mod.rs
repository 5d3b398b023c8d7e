//! Plot primitives: the drawing mechanism every figure shares.
//!
//! A [`Figure`] is a grid of [`Panel`]s under a title; a panel is an x-y
//! chart of [`Layer`]s (lines, markers, shaded polygons), a grouped bar
//! chart, or a colour-mapped field with its scale bar. [`render`] draws a
//! figure once into a PNG and once into an SVG, both written atomically;
//! [`render_animation`] draws figures of one size as the frames of a GIF.
//! The paper's figures (`crate::figures`) only build these descriptions.

mod bars;
mod field;
mod style;
mod xy;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::ReportError;
use crate::atomic::write_bytes_atomically;

pub use bars::{Bar, BarGroup, BarPanel};
pub use field::{FieldPanel, SCALE_BAR_WIDTH};
pub use plotters::chart::SeriesLabelPosition;
pub use style::{color_for, series_color};
pub use xy::{Layer, XyPanel};

/// One panel of a figure.
#[derive(Debug, Clone)]
pub enum Panel {
    /// Curves, markers and shaded regions on x-y axes.
    Xy(XyPanel),
    /// Grouped bars with their values printed.
    Bars(BarPanel),
    /// A scalar field on a regular grid, colour-mapped, with overlays.
    Field(FieldPanel),
}

/// A figure: a title and a grid of panels, `columns` wide.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem of the PNG and SVG (`fig9_res`).
    pub stem: String,
    /// Title drawn above the panels.
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Size of one panel, pixels.
    pub panel_size: (u32, u32),
}

/// The files a figure was written to, relative to the report directory.
#[derive(Debug, Clone, Serialize)]
pub struct FigureFiles {
    /// The PNG, for the page.
    pub png: String,
    /// The SVG, for print and editing.
    pub svg: String,
}

/// Height of the title strip above the panels, pixels.
const TITLE_HEIGHT: u32 = 44;

impl Figure {
    /// Pixel size of the whole figure.
    fn size(&self) -> (u32, u32) {
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        (
            self.panel_size.0 * columns as u32,
            self.panel_size.1 * rows as u32 + TITLE_HEIGHT,
        )
    }

    /// Draws the figure on any plotters backend.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (top, body) = root.split_vertically(TITLE_HEIGHT);
        let (width, _) = top.dim_in_pixel();
        top.draw(&Text::new(
            self.title.clone(),
            ((width / 2) as i32, 10),
            style::title_font().pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            )),
        ))
        .map_err(|e| e.to_string())?;
        let columns = self.columns.max(1);
        let rows = self.panels.len().div_ceil(columns).max(1);
        let cells = body.split_evenly((rows, columns));
        for (panel, area) in self.panels.iter().zip(cells.iter()) {
            match panel {
                Panel::Xy(p) => p.draw(area)?,
                Panel::Bars(p) => p.draw(area)?,
                Panel::Field(p) => p.draw(area)?,
            }
        }
        root.present().map_err(|e| e.to_string())
    }
}

/// Draws `figure` into `dir/<stem>.png` and `dir/<stem>.svg` (atomically)
/// and returns their names relative to `dir`.
pub fn render(figure: &Figure, dir: &Path) -> Result<FigureFiles, ReportError> {
    crate::fonts::register_bundled_fonts().map_err(|message| ReportError::Draw {
        figure: figure.stem.clone(),
        message,
    })?;
    let draw_error = |message: String| ReportError::Draw {
        figure: figure.stem.clone(),
        message,
    };
    let size = figure.size();
    let png = format!("{}.png", figure.stem);
    let svg = format!("{}.svg", figure.stem);

    let png_path = dir.join(&png);
    // The encoder picks the format from the extension, so the temporary name
    // ends in `.png` too; the rename makes the write atomic.
    let png_tmp = crate::atomic::temporary_beside(&png_path, ".png")?;
    let drawn = {
        let root = BitMapBackend::new(png_tmp.path(), size).into_drawing_area();
        figure.draw(&root)
    };
    drawn.map_err(draw_error)?;
    crate::atomic::commit(png_tmp, &png_path)?;

    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        figure.draw(&root).map_err(draw_error)?;
    }
    write_bytes_atomically(&dir.join(&svg), text.as_bytes())?;
    Ok(FigureFiles { png, svg })
}

/// Draws `frames` (figures of one size) as the frames of an animated GIF
/// at `path` (written atomically), `frame_ms` milliseconds each, looping.
pub fn render_animation(frames: &[Figure], path: &Path, frame_ms: u32) -> Result<(), ReportError> {
    let name = path.display().to_string();
    let draw_error = |message: String| ReportError::Draw {
        figure: name.clone(),
        message,
    };
    let Some(first) = frames.first() else {
        return Err(draw_error("an animation needs at least one frame".into()));
    };
    crate::fonts::register_bundled_fonts().map_err(draw_error)?;
    let size = first.size();
    if let Some(other) = frames.iter().find(|f| f.size() != size) {
        return Err(draw_error(format!(
            "frame {:?} is {:?} pixels, the first {size:?}: the frames of a GIF share one size",
            other.title,
            other.size()
        )));
    }
    let tmp = crate::atomic::temporary_beside(path, ".gif")?;
    let drawn = (|| {
        let root = BitMapBackend::gif(tmp.path(), size, frame_ms)
            .map_err(|e| e.to_string())?
            .into_drawing_area();
        frames.iter().try_for_each(|frame| frame.draw(&root))
    })();
    drawn.map_err(draw_error)?;
    crate::atomic::commit(tmp, path)
}
