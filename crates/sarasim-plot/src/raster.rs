//! PNG output: an SVG document rasterised by resvg, then PNG-encoded.
//!
//! Every PNG this crate makes is the rasterisation of an SVG document drawn by the same code
//! as [`crate::render_svg`]: usvg parses the document, resvg (on tiny-skia) fills and strokes it
//! with anti-aliasing, text included. The two formats therefore show the same picture; there
//! is no second drawing path that could disagree with the SVG. The one shortcut: the
//! document's straight horizontal and vertical strokes and its plain rectangles, which are
//! most of a chart's pixel rows and which resvg's path scan converter pays for row by row,
//! are painted here as the rectangles they are, each pixel weighted by its covered area
//! ([`fill_rect_exact`]); the rest of the document goes to resvg node by node, in order.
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

use std::cell::RefCell;
use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{Color, Paint, Pixmap, PixmapMut, Rect, Transform};
use resvg::usvg;
use resvg::usvg::tiny_skia_path::PathVerb;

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

/// Draws `tree` stretched to `width` × `height` on white and encodes it. The canvas and the
/// RGB buffer are the calling thread's, reused from one image to the next (a fresh 9 MB canvas
/// costs its page faults every time).
fn render_tree(tree: &usvg::Tree, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    check_size(width, height)?;
    thread_local! {
        static BUFFERS: RefCell<(Option<Pixmap>, Vec<u8>)> = const { RefCell::new((None, Vec::new())) };
    }
    BUFFERS.with_borrow_mut(|(canvas, rgb)| {
        let pixmap = match canvas {
            Some(p) if p.width() == width && p.height() == height => p,
            _ => canvas.insert(
                Pixmap::new(width, height).ok_or(PlotError::InvalidSize { width, height })?,
            ),
        };
        pixmap.fill(Color::WHITE);
        let size = tree.size();
        let transform =
            Transform::from_scale(width as f32 / size.width(), height as f32 / size.height());
        draw(tree, transform, &mut pixmap.as_mut());
        // The white fill makes every pixel opaque, so the premultiplied RGBA is plain RGB.
        rgb.resize(width as usize * height as usize * 3, 0);
        for (out, p) in rgb.chunks_exact_mut(3).zip(pixmap.data().chunks_exact(4)) {
            out.copy_from_slice(&p[..3]);
        }
        encode_rgb(rgb, width, height)
    })
}

/// Draws `tree` as `resvg::render` does, node by node ([`draw_group`]) when it can.
fn draw(tree: &usvg::Tree, transform: Transform, pixmap: &mut PixmapMut<'_>) {
    if drawable_node_by_node(tree.root()) {
        draw_group(tree.root(), transform, pixmap);
    } else {
        resvg::render(tree, transform, pixmap);
    }
}

/// Whether [`draw_group`] draws `group` as `resvg::render` would. `resvg::render_node`
/// draws nothing for a node without a bounding box, and a horizontal or vertical path has
/// none (its fill area is zero), so such a path is drawn here: as a rectangle
/// ([`fill_as_rect`]) or stroked with tiny-skia as resvg strokes it ([`stroke_flat`]), which
/// needs a solid colour.
fn drawable_node_by_node(group: &usvg::Group) -> bool {
    group.children().iter().all(|node| match node {
        usvg::Node::Group(g) if !g.should_isolate() => drawable_node_by_node(g),
        usvg::Node::Path(path) if node.abs_layer_bounding_box().is_none() => path
            .stroke()
            .is_none_or(|s| matches!(s.paint(), usvg::Paint::Color(_))),
        _ => true,
    })
}

/// Draws a group's children in document order, as `resvg::render` does, except that a
/// straight horizontal or vertical stroke and an axis-aligned filled rectangle are filled as
/// the rectangles they are ([`fill_as_rect`]).
fn draw_group(group: &usvg::Group, transform: Transform, pixmap: &mut PixmapMut<'_>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) if !g.should_isolate() => {
                draw_group(g, transform.pre_concat(g.transform()), pixmap);
            }
            usvg::Node::Path(path) if fill_as_rect(path, transform, pixmap) => {}
            _ => match node.abs_layer_bounding_box() {
                // resvg::render_node draws a node into a pixmap of its own bounding box (it
                // translates by the box's corner); the translation here undoes that.
                Some(bbox) => {
                    resvg::render_node(node, transform.pre_translate(bbox.x(), bbox.y()), pixmap);
                }
                None => {
                    if let usvg::Node::Path(path) = node {
                        stroke_flat(path, transform, pixmap);
                    }
                }
            },
        }
    }
}

/// Strokes a path of zero area (a horizontal or vertical polyline: its fill paints nothing)
/// in a solid colour exactly as resvg does (`resvg::path::stroke_path`).
fn stroke_flat(path: &usvg::Path, transform: Transform, pixmap: &mut PixmapMut<'_>) {
    let Some(stroke) = path.stroke() else {
        return;
    };
    let usvg::Paint::Color(c) = stroke.paint() else {
        return;
    };
    if !path.is_visible() {
        return;
    }
    let mut paint = Paint::default();
    paint.set_color_rgba8(c.red, c.green, c.blue, stroke.opacity().to_u8());
    paint.anti_alias = path.rendering_mode().use_shape_antialiasing();
    pixmap.stroke_path(path.data(), &paint, &stroke.to_tiny_skia(), transform, None);
}

/// Fills `path` as one rectangle when [`axis_aligned_rect`] finds it is one and `transform`
/// neither rotates nor skews; returns whether it did.
///
/// This is the shape resvg would fill, anti-aliased by its exact area coverage
/// ([`fill_rect_exact`]) instead of resvg's path scan converter (4 × 4 samples per pixel),
/// and far faster: the path scan converter pays per pixel row, and a chart's grid lines,
/// ticks and dashed markers are thousands of rows of thin lines.
fn fill_as_rect(path: &usvg::Path, transform: Transform, pixmap: &mut PixmapMut<'_>) -> bool {
    if !path.is_visible() || transform.kx != 0.0 || transform.ky != 0.0 {
        return false;
    }
    let Some((rect, colour, opacity)) = axis_aligned_rect(path) else {
        return false;
    };
    let Some(rect) = rect.transform(transform) else {
        return true; // nothing to draw
    };
    if path.rendering_mode().use_shape_antialiasing() {
        fill_rect_exact(pixmap, rect, colour, opacity.get());
    } else {
        let mut paint = Paint::default();
        paint.set_color_rgba8(colour.red, colour.green, colour.blue, opacity.to_u8());
        paint.anti_alias = false;
        pixmap.fill_rect(rect, &paint, Transform::identity(), None);
    }
    true
}

/// Paints `colour` at `opacity` over `rect` (device pixels), each pixel weighted by the
/// fraction of its area the rectangle covers (source-over on the premultiplied canvas,
/// rounded to the nearest level). tiny-skia's own rectangle filler computes the same coverage
/// but runs its pipeline once per pixel row of a one-pixel column, which is most of a
/// vertical line.
fn fill_rect_exact(pixmap: &mut PixmapMut<'_>, rect: Rect, colour: usvg::Color, opacity: f32) {
    let (width, height) = (pixmap.width(), pixmap.height());
    let x0 = rect.left().max(0.0);
    let x1 = rect.right().min(width as f32);
    let y0 = rect.top().max(0.0);
    let y1 = rect.bottom().min(height as f32);
    if !(x0 < x1 && y0 < y1) {
        return;
    }
    // Pixel columns and rows touched, the covered fraction of each, and the columns covered
    // whole (filled without blending where the row is covered whole too and opaque).
    let cover = |i: usize, lo: f32, hi: f32| hi.min(i as f32 + 1.0) - lo.max(i as f32);
    let (i0, i1) = (x0.floor() as usize, x1.ceil() as usize);
    let columns: Vec<f32> = (i0..i1).map(|i| cover(i, x0, x1)).collect();
    let (whole0, whole1) = (
        x0.ceil() as usize,
        (x1.floor() as usize).max(x0.ceil() as usize),
    );
    let source = [colour.red, colour.green, colour.blue, 255].map(f32::from);
    let solid = [colour.red, colour.green, colour.blue, 255];
    let blend = |px: &mut [u8], a: f32| {
        for (d, s) in px.iter_mut().zip(source) {
            *d = (s * a + f32::from(*d) * (1.0 - a) + 0.5) as u8;
        }
    };
    let row_bytes = width as usize * 4;
    let data = pixmap.data_mut();
    for j in y0.floor() as usize..y1.ceil() as usize {
        let cy = cover(j, y0, y1) * opacity;
        let row = &mut data[j * row_bytes..(j + 1) * row_bytes];
        if cy >= 1.0 {
            for px in row[whole0 * 4..whole1 * 4].chunks_exact_mut(4) {
                px.copy_from_slice(&solid);
            }
            for i in (i0..whole0.min(i1)).chain(whole1..i1) {
                blend(&mut row[i * 4..i * 4 + 4], columns[i - i0]);
            }
        } else {
            for (px, cx) in row[i0 * 4..i1 * 4].chunks_exact_mut(4).zip(&columns) {
                blend(px, cy * cx);
            }
        }
    }
}

/// The rectangle (in the path's coordinates) that `path` paints and its solid colour and
/// opacity, when it is one of:
/// - a stroke of one horizontal or vertical segment (`<line>`, a two-point `<polyline>`)
///   with butt caps and no dashes: the rectangle the segment sweeps, half the stroke width
///   each side (a fill of the segment paints nothing);
/// - an unstroked fill of an axis-aligned rectangle (`<rect>`: a move, three lines, a close).
///
/// `None` for any other path (a zero-length segment included) and any other paint.
// Exact comparisons: a segment is vertical when its two x are the same number (both parsed
// from the same text); a nearly vertical one is not a rectangle and goes to resvg.
#[expect(clippy::float_cmp, reason = "exactly horizontal or vertical edges")]
fn axis_aligned_rect(path: &usvg::Path) -> Option<(Rect, usvg::Color, usvg::Opacity)> {
    use PathVerb::{Close, Line, Move};
    let data = path.data();
    let p = data.points();
    let (rect, paint, opacity) = match (path.stroke(), path.fill()) {
        (Some(stroke), _) => {
            if stroke.dasharray().is_some()
                || stroke.linecap() != usvg::LineCap::Butt
                || data.verbs() != [Move, Line]
            {
                return None;
            }
            let half = stroke.width().get() / 2.0;
            let (x0, x1) = (p[0].x.min(p[1].x), p[0].x.max(p[1].x));
            let (y0, y1) = (p[0].y.min(p[1].y), p[0].y.max(p[1].y));
            let rect = if x0 == x1 {
                Rect::from_ltrb(x0 - half, y0, x0 + half, y1)?
            } else if y0 == y1 {
                Rect::from_ltrb(x0, y0 - half, x1, y0 + half)?
            } else {
                return None;
            };
            (rect, stroke.paint(), stroke.opacity())
        }
        (None, Some(fill)) => {
            if data.verbs() != [Move, Line, Line, Line, Close] {
                return None;
            }
            // Edges alternate horizontal and vertical, each of non-zero length.
            let edge = |i: usize| (p[i], p[(i + 1) % 4]);
            let horizontal = |i: usize| {
                let (a, b) = edge(i);
                a.y == b.y && a.x != b.x
            };
            let vertical = |i: usize| {
                let (a, b) = edge(i);
                a.x == b.x && a.y != b.y
            };
            let h_first = (0..4).all(|i| {
                if i % 2 == 0 {
                    horizontal(i)
                } else {
                    vertical(i)
                }
            });
            let v_first = (0..4).all(|i| {
                if i % 2 == 0 {
                    vertical(i)
                } else {
                    horizontal(i)
                }
            });
            if !(h_first || v_first) {
                return None;
            }
            (data.bounds(), fill.paint(), fill.opacity())
        }
        (None, None) => return None,
    };
    match paint {
        usvg::Paint::Color(c) => Some((rect, *c, opacity)),
        _ => None,
    }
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

    /// The shapes [`fill_as_rect`] takes over from resvg, and some it must leave alone.
    const LINES: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="120" viewBox="0 0 800 480">
<rect x="0" y="0" width="800" height="480" fill="#FFFFFF"/>
<line stroke="#DDDDDD" stroke-width="4" x1="101" y1="460" x2="101" y2="20"/>
<line stroke="#222222" stroke-width="5" x1="30" y1="403" x2="770" y2="403"/>
<polyline fill="none" stroke="#555555" stroke-width="4" points="250,30 250,47"/>
<polyline fill="none" stroke="#0072B2" stroke-width="8" points="600,400 300,401"/>
<polyline fill="none" opacity="0.45" stroke="#222222" stroke-width="3" points="413,20 413,300"/>
<rect x="522" y="37" width="131" height="77" fill="#D55E00" fill-opacity="0.16"/>
<rect x="51" y="301" width="7" height="9" fill="#009E73"/>
<polyline fill="none" stroke="#CC79A7" stroke-width="8" points="20,20 780,460"/>
<line stroke="#56B4E9" stroke-width="6" stroke-dasharray="10 6" x1="700" y1="20" x2="700" y2="460"/>
</svg>"##;

    fn paths(svg: &str) -> Vec<usvg::Path> {
        let tree = usvg::Tree::from_str(svg, options()).unwrap();
        fn collect(g: &usvg::Group, out: &mut Vec<usvg::Path>) {
            for node in g.children() {
                match node {
                    usvg::Node::Group(g) => collect(g, out),
                    usvg::Node::Path(p) => out.push((**p).clone()),
                    _ => {}
                }
            }
        }
        let mut out = Vec::new();
        collect(tree.root(), &mut out);
        out
    }

    #[test]
    fn straight_strokes_and_rectangles_are_recognised_and_nothing_else() {
        let found: Vec<Option<(f32, f32, f32, f32)>> = paths(LINES)
            .iter()
            .map(|p| axis_aligned_rect(p).map(|(r, ..)| (r.left(), r.top(), r.right(), r.bottom())))
            .collect();
        assert_eq!(
            found,
            [
                Some((0.0, 0.0, 800.0, 480.0)),
                Some((99.0, 20.0, 103.0, 460.0)),
                Some((30.0, 400.5, 770.0, 405.5)),
                Some((248.0, 30.0, 252.0, 47.0)),
                None, // 1 unit off horizontal over 300
                Some((411.5, 20.0, 414.5, 300.0)),
                Some((522.0, 37.0, 653.0, 114.0)),
                Some((51.0, 301.0, 58.0, 310.0)),
                None, // diagonal
                None, // dashed
            ]
        );
        assert!(drawable_node_by_node(
            usvg::Tree::from_str(LINES, options()).unwrap().root()
        ));
    }

    #[test]
    fn flat_strokes_that_are_not_rectangles_are_drawn_as_resvg_draws_them() {
        // Horizontal and vertical lines with round or square caps, dashes, or several points
        // have no bounding box for resvg::render_node; stroke_flat draws them, pixel for
        // pixel as resvg::render does.
        let flat = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="120">
<line stroke="#E69F00" stroke-width="6" stroke-linecap="round" x1="20" y1="30" x2="150" y2="30"/>
<line stroke="#56B4E9" stroke-width="3" stroke-linecap="square" x1="170" y1="10" x2="170" y2="100"/>
<line stroke="#0072B2" stroke-width="2" stroke-dasharray="5 3" x1="10" y1="60" x2="190" y2="60"/>
<polyline fill="none" stroke="#D55E00" stroke-width="4" points="30,90 80,90 60,90 120,90"/>
</svg>"##;
        let tree = usvg::Tree::from_str(flat, options()).unwrap();
        assert!(drawable_node_by_node(tree.root()));
        let (reference, ours, _) = both_ways(flat, 1.5);
        assert!(reference.iter().any(|&v| v < 128), "something is drawn");
        assert!(reference == ours);
        // A flat stroke painted with a gradient is left to resvg::render, whole.
        let gradient = r##"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50">
<linearGradient id="g" gradientUnits="userSpaceOnUse" x1="0" y1="0" x2="100" y2="0"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/></linearGradient>
<line stroke="url(#g)" stroke-width="4" x1="10" y1="25" x2="90" y2="25"/>
</svg>"##;
        let tree = usvg::Tree::from_str(gradient, options()).unwrap();
        assert!(!drawable_node_by_node(tree.root()));
        let (reference, ours, _) = both_ways(gradient, 1.0);
        assert!(reference == ours);
    }

    /// Pixels of `svg` drawn by resvg alone and by [`draw`], premultiplied RGBA.
    fn both_ways(svg: &str, scale: f32) -> (Vec<u8>, Vec<u8>, u32) {
        let tree = usvg::Tree::from_str(svg, options()).unwrap();
        let (w, h) = (
            (tree.size().width() * scale).round() as u32,
            (tree.size().height() * scale).round() as u32,
        );
        let transform = Transform::from_scale(scale, scale);
        let mut reference = Pixmap::new(w, h).unwrap();
        reference.fill(Color::WHITE);
        resvg::render(&tree, transform, &mut reference.as_mut());
        let mut ours = Pixmap::new(w, h).unwrap();
        ours.fill(Color::WHITE);
        draw(&tree, transform, &mut ours.as_mut());
        (reference.take(), ours.take(), w)
    }

    /// Opaque non-overlapping rectangles and straight strokes on white (document units, four
    /// per pixel at scale 1).
    const RECTS: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="120" viewBox="0 0 800 480">
<line stroke="#DDDDDD" stroke-width="4" x1="101" y1="460" x2="101" y2="20"/>
<line stroke="#222222" stroke-width="5" x1="130" y1="403" x2="770" y2="403"/>
<polyline fill="none" stroke="#555555" stroke-width="3" points="250,30 250,47"/>
<rect x="522" y="37" width="131" height="77" fill="#D55E00"/>
<rect x="51" y="301" width="7" height="9" fill="#009E73"/>
</svg>"##;

    /// The exact ink of [`RECTS`] at scale 1: Σ area · (255 − channel) over the RGB channels.
    fn exact_ink() -> f64 {
        // (width, height) in units, colour
        let shapes: [(f64, f64, [f64; 3]); 5] = [
            (4.0, 440.0, [221.0; 3]),
            (640.0, 5.0, [34.0; 3]),
            (3.0, 17.0, [85.0; 3]),
            (131.0, 77.0, [213.0, 94.0, 0.0]),
            (7.0, 9.0, [0.0, 158.0, 115.0]),
        ];
        shapes
            .iter()
            .map(|(w, h, c)| w * h / 16.0 * c.iter().map(|c| 255.0 - c).sum::<f64>())
            .sum()
    }

    /// The largest difference of two RGBA images and where (x, y), and their summed
    /// darkening of the RGB channels.
    fn compare(a: &[u8], b: &[u8], width: u32) -> (i32, (u32, u32), f64, f64) {
        let mut worst = (0, 0);
        let mut ink = (0.0, 0.0);
        for (i, (a, b)) in a.iter().zip(b).enumerate() {
            let d = (i32::from(*a) - i32::from(*b)).abs();
            if d > worst.0 {
                worst = (d, i as u32 / 4);
            }
            if i % 4 != 3 {
                ink.0 += f64::from(255 - a);
                ink.1 += f64::from(255 - b);
            }
        }
        (worst.0, (worst.1 % width, worst.1 / width), ink.0, ink.1)
    }

    #[test]
    fn rectangles_filled_directly_have_the_exact_ink_and_resvg_pixels_but_for_its_sampling() {
        // The rectangle filler computes each pixel's covered area, so the ink
        // (the summed darkening of the channels) of opaque shapes is their area's, to the
        // rounding of edge pixels: 0.1 % here, where
        // a line a quarter of a pixel too wide or narrow would be 10 % or more (resvg's own
        // ink is 0.03-2 % off, printed). resvg's path scan converter samples four sub-rows per
        // pixel row at a quarter-pixel horizontal resolution: its edge pixels may differ from
        // the area by up to an eighth of full coverage in each direction (half a sample), a
        // quarter at a corner, 64 of 255; elsewhere the two agree.
        for scale in [1.0, 1.5, 2.0, 0.75] {
            for svg in [RECTS, LINES] {
                let (reference, ours, width) = both_ways(svg, scale);
                let (worst, at, _, _) = compare(&reference, &ours, width);
                assert!(
                    worst <= 64,
                    "scale {scale}: a pixel differs by {worst} at {at:?}"
                );
            }
            let (reference, ours, width) = both_ways(RECTS, scale);
            let (_, _, resvg_ink, ink) = compare(&reference, &ours, width);
            let exact = exact_ink() * f64::from(scale * scale);
            let error = |v: f64| (v - exact).abs() / exact;
            assert!(
                error(ink) < 2e-3,
                "scale {scale}: ink {ink} against {exact} (resvg's {resvg_ink})"
            );
            eprintln!(
                "scale {scale}: ink error {:.1e} (resvg's {:.1e})",
                error(ink),
                error(resvg_ink)
            );
        }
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
