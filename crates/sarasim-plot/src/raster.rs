//! PNG output: an SVG document rasterised by resvg, then PNG-encoded.
//!
//! Every PNG this crate makes is the rasterisation of an SVG document drawn by the same code
//! as [`crate::render_svg`]: usvg parses the document, resvg (on tiny-skia) fills and strokes it
//! with anti-aliasing, text included. The two formats therefore show the same picture; there
//! is no second drawing path that could disagree with the SVG.
//!
//! Text is shaped with the bundled DejaVu Sans from an in-memory font database built once
//! ([`options`]): no system font is looked up, so pixels are the same on every machine. The
//! parser is given no way to read files (an `<image href="...">` to a path is ignored).
//!
//! Encoding ([`encode_rgb`]): 8-bit RGB (the canvas is opaque white, so the alpha channel
//! carries nothing), every scanline with the Paeth filter and the png crate's fastest deflate
//! (fdeflate, made for filtered PNG rows). Measured on a 1920 × 1200 mission chart: 6 ms and
//! 240 KB, against 14 ms per row-adaptive filter choice at zlib level 1 and 50-55 ms and
//! 150 KB at level 6 (the encoder this replaced). A chart is drawn to be looked at, and that
//! is not worth eight times the encoding time.

use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{Color, Pixmap, Transform};
use resvg::usvg;

use crate::PlotError;
use crate::font;

/// Smallest accepted image side, pixels.
pub const MIN_SIDE: u32 = 16;
/// Largest accepted image side, pixels.
pub const MAX_SIDE: u32 = 8192;

/// Rejects sizes outside `MIN_SIDE..=MAX_SIDE`.
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    let ok = |v: u32| (MIN_SIDE..=MAX_SIDE).contains(&v);
    if ok(width) && ok(height) {
        Ok(())
    } else {
        Err(PlotError::InvalidSize { width, height })
    }
}

/// The parser options shared by every rasterisation: the bundled font as the only font (and
/// as the default and sans-serif family), and no file access for images.
fn options() -> &'static usvg::Options<'static> {
    static OPTIONS: OnceLock<usvg::Options<'static>> = OnceLock::new();
    OPTIONS.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_source(usvg::fontdb::Source::Binary(Arc::new(font::DEJAVU_SANS)));
        db.set_sans_serif_family(font::FONT_NAME);
        let mut opts = usvg::Options {
            font_family: font::FONT_NAME.to_owned(),
            fontdb: Arc::new(db),
            ..usvg::Options::default()
        };
        opts.image_href_resolver.resolve_string = Box::new(|_, _| None);
        opts
    })
}

/// Rasterises an SVG document `scale` times its declared size (`width`/`height`
/// attributes, else its `viewBox`) on a white background and returns the PNG bytes.
///
/// The pixel size is the scaled size rounded to whole pixels; it must lie within
/// [`MIN_SIDE`]..=[`MAX_SIDE`] on each side.
pub fn rasterise_svg(svg: &str, scale: f64) -> Result<Vec<u8>, PlotError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(PlotError::InvalidScale(scale));
    }
    let tree = usvg::Tree::from_str(svg, options()).map_err(|e| PlotError::Svg(e.to_string()))?;
    let size = tree.size();
    let side = |v: f32| {
        let pixels = (f64::from(v) * scale).round();
        // Out-of-range sides are reported by check_size; the clamp only guards the cast.
        pixels.clamp(0.0, f64::from(u32::MAX)) as u32
    };
    let (width, height) = (side(size.width()), side(size.height()));
    render_tree(&tree, width, height)
}

/// Rasterises a document this crate drew at exactly `width` × `height` pixels.
pub(crate) fn rasterise_at(svg: &str, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let tree = usvg::Tree::from_str(svg, options()).map_err(|e| PlotError::Svg(e.to_string()))?;
    render_tree(&tree, width, height)
}

/// Draws `tree` stretched to `width` × `height` on white and encodes it.
fn render_tree(tree: &usvg::Tree, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    check_size(width, height)?;
    let mut pixmap = Pixmap::new(width, height).ok_or(PlotError::InvalidSize { width, height })?;
    pixmap.fill(Color::WHITE);
    let size = tree.size();
    let transform =
        Transform::from_scale(width as f32 / size.width(), height as f32 / size.height());
    resvg::render(tree, transform, &mut pixmap.as_mut());
    // The white fill makes every pixel opaque, so the premultiplied RGBA is plain RGB.
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    encode_rgb(&rgb, width, height)
}

/// Encodes an 8-bit RGB image as PNG: the Paeth filter on every scanline, fdeflate.
pub(crate) fn encode_rgb(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    if rgb.len() != width as usize * height as usize * 3 {
        return Err(PlotError::Png(
            "image buffer does not match its size".into(),
        ));
    }
    let mut out = Vec::with_capacity(rgb.len() / 8 + 1024);
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_deflate_compression(png::DeflateCompression::FdeflateUltraFast);
    encoder.set_filter(png::Filter::Paeth);
    let png_error = |e: png::EncodingError| PlotError::Png(e.to_string());
    let mut writer = encoder.write_header().map_err(png_error)?;
    writer.write_image_data(rgb).map_err(png_error)?;
    writer.finish().map_err(png_error)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoded_png_decodes_to_the_same_pixels() {
        // A gradient with noise: the filter and the deflate stream round-trip exactly.
        let (w, h) = (37u32, 23u32);
        let image: Vec<u8> = (0..w * h * 3)
            .map(|i| ((i * 7 + (i / 111) * 13) % 256) as u8 ^ ((i % 5) as u8 * 40))
            .collect();
        let bytes = encode_rgb(&image, w, h).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(&buf[..info.buffer_size()], &image[..]);
        assert!(encode_rgb(&image[1..], w, h).is_err());
    }

    #[test]
    fn sizes_and_scales_are_checked() {
        assert!(check_size(8, 600).is_err());
        assert!(check_size(960, 0).is_err());
        assert!(check_size(MAX_SIDE + 1, 600).is_err());
        assert!(check_size(MIN_SIDE, MAX_SIDE).is_ok());
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50"/>"#;
        for scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                rasterise_svg(svg, scale),
                Err(PlotError::InvalidScale(_))
            ));
        }
        assert!(matches!(
            rasterise_svg(svg, 0.1),
            Err(PlotError::InvalidSize {
                width: 10,
                height: 5
            })
        ));
        assert!(matches!(
            rasterise_svg(svg, 1000.0),
            Err(PlotError::InvalidSize { .. })
        ));
        assert!(matches!(rasterise_svg("<svg", 1.0), Err(PlotError::Svg(_))));
    }

    #[test]
    fn images_referring_to_files_are_not_loaded() {
        // A red square in a file beside the test; the document refers to it by path. With
        // usvg's default resolver it would be drawn; here the library reads no file.
        let dir = std::env::temp_dir().join(format!("sarasim-plot-href-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let red = dir.join("red.svg");
        std::fs::write(
            &red,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="20" height="20" fill="red"/></svg>"#,
        )
        .unwrap();
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><image href="{}" width="20" height="20"/></svg>"#,
            red.display()
        );
        let png = rasterise_svg(&svg, 1.0).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        assert!(buf.iter().all(|&v| v == 255));
    }
}
