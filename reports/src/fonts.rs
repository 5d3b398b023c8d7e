//! The bundled font: DejaVu Sans from the `dejavu` crate, registered with
//! plotters' `ab_glyph` text renderer, so no system font is needed to draw
//! (the SVG files name the same family and fall back to `sans-serif`).

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The family name every figure uses for its text.
pub(crate) const FAMILY: &str = "DejaVu Sans";

/// Registers DejaVu Sans (regular and bold) once per process.
pub(crate) fn register_bundled_fonts() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let fonts = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
            ];
            for (style, bytes) in fonts {
                plotters::style::register_font(FAMILY, style, bytes)
                    .map_err(|_| format!("the bundled {FAMILY} font could not be read"))?;
            }
            Ok(())
        })
        .clone()
}
