//! The bundled font.
//!
//! DejaVu Sans (Bitstream Vera licence, see `fonts/LICENSE`) is compiled into the crate. It is
//! registered with plotters' ab_glyph text renderer the first time a chart is drawn (plotters
//! measures text with it to lay the chart out) and it is the only font of the database the
//! PNG rasteriser shapes text with (`raster.rs`), so layout and PNG pixels are the same on
//! every machine, with no system font lookup. SVG output names the family as
//! `"DejaVu Sans, sans-serif"`, so viewers without DejaVu fall back to their sans-serif face.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use crate::PlotError;

/// Family name under which the font is registered (and written into SVG files).
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

/// The font's own family name (its name table's family record).
pub(crate) const FONT_NAME: &str = "DejaVu Sans";

/// The font file, DejaVu Sans 2.37.
pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the bundled font once; later calls return the first outcome.
pub(crate) fn ensure_registered() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Backend(
            "the bundled font could not be parsed".into(),
        ))
    }
}
