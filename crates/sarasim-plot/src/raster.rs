//! PNG output: supersampled rendering, box-filter downscale, PNG encoding.
//!
//! plotters' bitmap backend draws lines and polygons without anti-aliasing (only glyphs get
//! coverage from ab_glyph), so a chart is drawn on a canvas `k` times larger in each direction
//! (k = 3 normally, less for very large images to bound memory) and every k × k block is
//! averaged into one output pixel. That is 9 coverage samples per pixel: lines come out
//! smooth, and text is rendered at k times its size and averaged too. The PNG file itself is
//! written here ([`encode`]) with miniz_oxide's deflate.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;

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

/// Supersampling factor: 3, or less when the canvas would exceed ~36 million pixels.
fn supersample(width: u32, height: u32) -> u32 {
    const MAX_CANVAS_PIXELS: u64 = 36_000_000;
    let pixels = u64::from(width) * u64::from(height);
    (1..=3u32)
        .rev()
        .find(|k| pixels * u64::from(k * k) <= MAX_CANVAS_PIXELS)
        .unwrap_or(1)
}

/// Draws with `draw` on a white supersampled canvas and returns the PNG bytes of the
/// `width` × `height` downscaled image. `draw` receives the canvas and the supersampling
/// factor.
pub(crate) fn render<F>(width: u32, height: u32, draw: F) -> Result<Vec<u8>, PlotError>
where
    F: FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>, f64) -> Result<(), PlotError>,
{
    check_size(width, height)?;
    let k = supersample(width, height);
    let (cw, ch) = (width * k, height * k);
    let mut canvas = vec![255u8; cw as usize * ch as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut canvas, (cw, ch)).into_drawing_area();
        draw(&root, f64::from(k))?;
        root.present()
            .map_err(|e| PlotError::Backend(e.to_string()))?;
    }
    let image = downscale(&canvas, cw as usize, ch as usize, k as usize);
    encode(&image, width, height)
}

/// Averages each `k` × `k` block of an RGB8 image (rounded to nearest).
fn downscale(canvas: &[u8], cw: usize, ch: usize, k: usize) -> Vec<u8> {
    if k == 1 {
        return canvas.to_vec();
    }
    let (w, h) = (cw / k, ch / k);
    let mut out = vec![0u8; w * h * 3];
    let area = (k * k) as u32;
    let mut sums = vec![0u32; w * 3];
    for y in 0..h {
        sums.iter_mut().for_each(|s| *s = 0);
        for row in canvas.chunks_exact(cw * 3).skip(y * k).take(k) {
            for (x, block) in row.chunks_exact(k * 3).enumerate() {
                for px in block.chunks_exact(3) {
                    for c in 0..3 {
                        sums[x * 3 + c] += u32::from(px[c]);
                    }
                }
            }
        }
        for (o, s) in out[y * w * 3..(y + 1) * w * 3].iter_mut().zip(&sums) {
            *o = ((s + area / 2) / area) as u8;
        }
    }
    out
}

/// Encodes an RGB8 image as PNG (ISO/IEC 15948): signature, IHDR (8-bit truecolour, no
/// interlace), one zlib-compressed IDAT, IEND. Each scanline takes the filter (None, Sub, Up
/// or Paeth) that minimises the sum of absolute residuals, the usual libpng heuristic.
/// A dozen lines of chunk writing here replace the `png` crate and its five dependencies.
fn encode(image: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let stride = width as usize * 3;
    if image.len() != stride * height as usize {
        return Err(PlotError::Png(
            "image buffer does not match its size".into(),
        ));
    }
    let mut filtered = Vec::with_capacity((stride + 1) * height as usize);
    let zero_row = vec![0u8; stride];
    let mut candidate = vec![0u8; stride];
    let mut best = vec![0u8; stride];
    for (y, row) in image.chunks_exact(stride).enumerate() {
        let up = if y == 0 {
            &zero_row[..]
        } else {
            &image[(y - 1) * stride..y * stride]
        };
        let mut best_filter = 0u8;
        let mut best_cost = u64::MAX;
        for filter in [0u8, 1, 2, 4] {
            for i in 0..stride {
                let a = if i >= 3 { row[i - 3] } else { 0 };
                let b = up[i];
                let c = if i >= 3 { up[i - 3] } else { 0 };
                let predictor = match filter {
                    0 => 0,
                    1 => a,
                    2 => b,
                    _ => paeth(a, b, c),
                };
                candidate[i] = row[i].wrapping_sub(predictor);
            }
            let cost: u64 = candidate
                .iter()
                .map(|&v| u64::from((v as i8).unsigned_abs()))
                .sum();
            if cost < best_cost {
                best_cost = cost;
                best_filter = filter;
                best.copy_from_slice(&candidate);
            }
        }
        filtered.push(best_filter);
        filtered.extend_from_slice(&best);
    }

    let mut header = Vec::with_capacity(13);
    header.extend_from_slice(&width.to_be_bytes());
    header.extend_from_slice(&height.to_be_bytes());
    // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
    header.extend_from_slice(&[8, 2, 0, 0, 0]);
    let compressed = miniz_oxide::deflate::compress_to_vec_zlib(&filtered, 6);

    let mut out = Vec::with_capacity(compressed.len() + 64);
    out.extend_from_slice(b"\x89PNG\r\n\x1a\n");
    chunk(&mut out, b"IHDR", &header);
    chunk(&mut out, b"IDAT", &compressed);
    chunk(&mut out, b"IEND", &[]);
    Ok(out)
}

/// The Paeth predictor of the PNG specification.
fn paeth(a: u8, b: u8, c: u8) -> u8 {
    let p = i16::from(a) + i16::from(b) - i16::from(c);
    let (pa, pb, pc) = (
        (p - i16::from(a)).abs(),
        (p - i16::from(b)).abs(),
        (p - i16::from(c)).abs(),
    );
    if pa <= pb && pa <= pc {
        a
    } else if pb <= pc {
        b
    } else {
        c
    }
}

/// Appends a PNG chunk: length, type, data, CRC-32 of type and data.
fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&[kind.as_slice(), data]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// CRC-32 (ISO 3309, polynomial 0xEDB88320 reflected) over the concatenated parts.
fn crc32(parts: &[&[u8]]) -> u32 {
    static TABLE: std::sync::OnceLock<[u32; 256]> = std::sync::OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let mut table = [0u32; 256];
        for (n, entry) in table.iter_mut().enumerate() {
            let mut c = n as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
            *entry = c;
        }
        table
    });
    let mut crc = 0xFFFF_FFFFu32;
    for &byte in parts.iter().flat_map(|p| p.iter()) {
        crc = table[((crc ^ u32::from(byte)) & 0xFF) as usize] ^ (crc >> 8);
    }
    crc ^ 0xFFFF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downscale_averages_blocks() {
        // 2x2 canvas, k = 2: one output pixel, the mean of 0, 255, 255, 255 = 191.25 -> 191.
        let canvas = [0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255];
        assert_eq!(downscale(&canvas, 2, 2, 2), vec![191, 191, 191]);
    }

    #[test]
    fn crc32_matches_the_standard_check_value() {
        // The CRC-32 check value of "123456789" is 0xCBF43926; the IEND chunk's CRC is
        // 0xAE426082 in every PNG file.
        assert_eq!(crc32(&[b"1234", b"56789"]), 0xCBF4_3926);
        assert_eq!(crc32(&[b"IEND"]), 0xAE42_6082);
    }

    #[test]
    fn encoded_png_decodes_to_the_same_pixels() {
        // A gradient with noise exercises every filter choice.
        let (w, h) = (37u32, 23u32);
        let image: Vec<u8> = (0..w * h * 3)
            .map(|i| ((i * 7 + (i / 111) * 13) % 256) as u8 ^ ((i % 5) as u8 * 40))
            .collect();
        let bytes = encode(&image, w, h).unwrap();
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(&buf[..info.buffer_size()], &image[..]);
        assert!(encode(&image[1..], w, h).is_err());
    }

    #[test]
    fn supersampling_is_bounded_for_huge_images() {
        assert_eq!(supersample(960, 600), 3);
        assert_eq!(supersample(4000, 4000), 1);
        assert!(check_size(8, 600).is_err());
        assert!(check_size(960, 0).is_err());
        assert!(check_size(MAX_SIDE + 1, 600).is_err());
    }
}
