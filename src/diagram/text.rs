//! Text for the raster backend: the embedded DejaVu Sans subset (see `assets/fonts/README.md`),
//! outlines read by `glyph.rs` and filled by the diagram's anti-aliased filler (`scan.rs`, exact
//! area coverage as in font rasterisers) at whole-pixel pen positions, so glyphs stay crisp.

use std::sync::OnceLock;

use tiny_skia::{PathBuilder, Pixmap, PremultipliedColorU8};

use super::glyph::{Font, Segment};
use super::scene::{Anchor, Rgba};

static REGULAR_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// How far bold text's second copy of each glyph is drawn to the right, and how much wider each
/// glyph advances, in ems. Bold is synthetic: the regular outline filled twice, `BOLD_EM` apart
/// (non-zero winding: their union), which widens the stems from DejaVu Sans's 0.09 em to about
/// DejaVu Sans Bold's 0.14 em. Embedding the bold face instead cost 6.8 KB of the npm package's
/// gzipped module.
const BOLD_EM: f32 = 0.07;

fn font() -> Option<&'static Font> {
    static REGULAR: OnceLock<Option<Font>> = OnceLock::new();
    REGULAR.get_or_init(|| Font::parse(REGULAR_TTF)).as_ref()
}

/// The extra advance per glyph of bold text at `size` pixels.
fn bold_extra(size: f32, bold: bool) -> f32 {
    if bold {
        BOLD_EM * size
    } else {
        0.0
    }
}

/// The glyph of `c`; characters outside the embedded subset are drawn as `?`.
fn glyph(f: &Font, c: char) -> u16 {
    f.glyph(c).or_else(|| f.glyph('?')).unwrap_or(0)
}

/// The advance width of `text` at `size` pixels, in pixels.
pub(crate) fn measure(text: &str, size: f32, bold: bool) -> f32 {
    let Some(f) = font() else { return 0.0 };
    let scale = size / f.units_per_em();
    let extra = bold_extra(size, bold);
    text.chars().map(|c| f.advance(glyph(f, c)) * scale + extra).sum()
}

/// Ascent and descent (positive, below the baseline) of the font at `size` pixels.
pub(crate) fn line_metrics(size: f32) -> (f32, f32) {
    font().map_or((0.8 * size, 0.2 * size), |f| {
        let (a, d) = f.vertical_metrics();
        let scale = size / f.units_per_em();
        (a * scale, -d * scale)
    })
}

/// Draws `text` with its anchor point at pixel `(x, y)`.
pub(crate) fn draw(
    pixmap: &mut Pixmap,
    text: &str,
    x: f32,
    y: f32,
    anchor: Anchor,
    size: f32,
    bold: bool,
    color: Rgba,
) {
    let Some(f) = font() else { return };
    if text.is_empty() || !(size > 0.0) || !x.is_finite() || !y.is_finite() {
        return;
    }
    let width = measure(text, size, bold);
    let (ascent, descent) = line_metrics(size);
    let (hx, vy) = anchor.factors();
    let left = x - hx * width;
    // The text box runs from baseline - ascent to baseline + descent.
    let baseline = (y - vy * (ascent + descent) + ascent).round();
    let scale = size / f.units_per_em();
    let mut pen = left.round();
    let mut pb = PathBuilder::new();
    let mut segs = Vec::new();
    let extra = bold_extra(size, bold);
    for c in text.chars() {
        let g = glyph(f, c);
        segs.clear();
        f.outline(g, &mut segs);
        // Each glyph's origin on a whole pixel (the pen advances by the unrounded widths).
        let ox = pen.round();
        push_outline(&mut pb, &segs, ox, baseline, scale);
        if bold {
            push_outline(&mut pb, &segs, ox + extra, baseline, scale);
        }
        pen += f.advance(g) * scale + extra;
    }
    if let Some(path) = pb.finish() {
        super::scan::fill_path(pixmap, &path, color, None);
    }
}

/// Appends a glyph outline (font units, y up) with its origin at pixel `(ox, baseline)`.
fn push_outline(pb: &mut PathBuilder, segs: &[Segment], ox: f32, baseline: f32, scale: f32) {
    let at = |p: [f32; 2]| (ox + p[0] * scale, baseline - p[1] * scale);
    for s in segs {
        match *s {
            Segment::Move(p) => {
                let (x, y) = at(p);
                pb.move_to(x, y);
            }
            Segment::Line(p) => {
                let (x, y) = at(p);
                pb.line_to(x, y);
            }
            Segment::Quad(c, p) => {
                let ((cx, cy), (x, y)) = (at(c), at(p));
                pb.quad_to(cx, cy, x, y);
            }
            Segment::Close => pb.close(),
        }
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
    fn embedded_font_parses_and_covers_ascii() {
        let f = font().expect("embedded font parses");
        for c in ' '..='~' {
            assert!(f.glyph(c).is_some(), "{c:?} missing");
        }
        for c in ['°', '×', '–', '—', '…', '←', '↑', '→', '↓', '−', '≤', '≥', '●']
        {
            assert!(f.glyph(c).is_some(), "{c:?} missing");
        }
        assert!(measure("0.25", 14.0, false) > 14.0);
        assert_eq!(measure("", 14.0, false), 0.0);
        // Bold advances BOLD_EM wider per glyph.
        let wider = measure("ab", 14.0, true) - measure("ab", 14.0, false);
        assert!((wider - 2.0 * BOLD_EM * 14.0).abs() < 1e-4, "{wider}");
    }
}
