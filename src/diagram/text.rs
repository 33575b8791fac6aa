//! Text for the raster backend: the embedded DejaVu Sans subset (see `assets/fonts/README.md`),
//! rasterised with fontdue and blended into the pixmap at whole-pixel positions, so glyphs stay
//! crisp.

use std::sync::OnceLock;

use tiny_skia::{Pixmap, PremultipliedColorU8};

use super::scene::{Anchor, Rgba};

static REGULAR_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");
static BOLD_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-Bold-subset.ttf");

fn load(bytes: &'static [u8]) -> Option<fontdue::Font> {
    let settings = fontdue::FontSettings { scale: 14.0, ..fontdue::FontSettings::default() };
    fontdue::Font::from_bytes(bytes, settings).ok()
}

fn font(bold: bool) -> Option<&'static fontdue::Font> {
    static REGULAR: OnceLock<Option<fontdue::Font>> = OnceLock::new();
    static BOLD: OnceLock<Option<fontdue::Font>> = OnceLock::new();
    if bold {
        BOLD.get_or_init(|| load(BOLD_TTF)).as_ref()
    } else {
        REGULAR.get_or_init(|| load(REGULAR_TTF)).as_ref()
    }
}

/// Characters outside the embedded subset are drawn as `?`.
fn glyph_char(f: &fontdue::Font, c: char) -> char {
    if f.has_glyph(c) {
        c
    } else {
        '?'
    }
}

/// The advance width of `text` at `size` pixels, in pixels.
pub(crate) fn measure(text: &str, size: f32, bold: bool) -> f32 {
    let Some(f) = font(bold) else { return 0.0 };
    text.chars().map(|c| f.metrics(glyph_char(f, c), size).advance_width).sum()
}

/// Ascent and descent (positive, below the baseline) of the font at `size` pixels.
pub(crate) fn line_metrics(size: f32) -> (f32, f32) {
    font(false)
        .and_then(|f| f.horizontal_line_metrics(size))
        .map_or((0.8 * size, 0.2 * size), |m| (m.ascent, -m.descent))
}

/// Draws `text` with its anchor point at pixel `(x, y)`.
pub(crate) fn draw(pixmap: &mut Pixmap, text: &str, x: f32, y: f32, anchor: Anchor, size: f32, bold: bool, color: Rgba) {
    let Some(f) = font(bold) else { return };
    if text.is_empty() || !(size > 0.0) || !x.is_finite() || !y.is_finite() {
        return;
    }
    let width = measure(text, size, bold);
    let (ascent, descent) = line_metrics(size);
    let (hx, vy) = anchor.factors();
    let left = x - hx * width;
    // The text box runs from baseline - ascent to baseline + descent.
    let baseline = (y - vy * (ascent + descent) + ascent).round();
    let mut pen = left.round();
    let (pw, ph) = (pixmap.width() as i64, pixmap.height() as i64);
    let stride = pixmap.width() as usize;
    let pixels = pixmap.pixels_mut();
    for c in text.chars() {
        let c = glyph_char(f, c);
        let (m, cov) = f.rasterize(c, size);
        let gx = pen.round() as i64 + i64::from(m.xmin);
        let gy = baseline as i64 - i64::from(m.ymin) - m.height as i64;
        for row in 0..m.height {
            let py = gy + row as i64;
            if py < 0 || py >= ph {
                continue;
            }
            for col in 0..m.width {
                let px = gx + col as i64;
                if px < 0 || px >= pw {
                    continue;
                }
                let a = u32::from(cov[row * m.width + col]) * u32::from(color.a) / 255;
                if a == 0 {
                    continue;
                }
                let idx = py as usize * stride + px as usize;
                pixels[idx] = blend(pixels[idx], color, a);
            }
        }
        pen += m.advance_width;
    }
}

/// Source-over of a straight-alpha colour with coverage `a` (0..=255) onto a premultiplied pixel.
pub(crate) fn blend(dst: PremultipliedColorU8, c: Rgba, a: u32) -> PremultipliedColorU8 {
    let inv = 255 - a;
    let mix = |s: u8, d: u8| ((u32::from(s) * a + u32::from(d) * inv + 127) / 255) as u8;
    let out_a = ((255 * a + u32::from(dst.alpha()) * inv + 127) / 255) as u8;
    let r = mix(c.r, dst.red()).min(out_a);
    let g = mix(c.g, dst.green()).min(out_a);
    let b = mix(c.b, dst.blue()).min(out_a);
    PremultipliedColorU8::from_rgba(r, g, b, out_a).unwrap_or(dst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_fonts_parse_and_cover_ascii() {
        for bold in [false, true] {
            let f = font(bold).expect("embedded font parses");
            for c in ' '..='~' {
                assert!(f.has_glyph(c), "{c:?} missing");
            }
        }
        assert!(measure("0.25", 14.0, false) > 14.0);
        assert_eq!(measure("", 14.0, false), 0.0);
    }
}
