//! Lays out a diagram: the view and pixel mapping, then every layer's shapes, as a [`Scene`].

use glam::DVec2;

use std::sync::Arc;

use super::fill;
use super::scene::{
    control_polygon_line, legend, Anchor, Layer, LegendEntry, LineStyle, MarkerKind, RegionFill,
    Rgba, Scene, Shape, Swatch, Viewport, MESH_LINE_WIDTH,
};
use super::{text, Aspect, DiagramOptions, FillSource};
use crate::model::{Interval, Patch, Sense, TrimCurve};
use crate::trim::dist_to_segment2;

/// Chord tolerance of the drawn trim curves, in pixels.
const CURVE_TOLERANCE_PX: f64 = 0.15;
/// Most points a drawn curve may have (a guard against huge inputs).
const MAX_POINTS_PER_CURVE: usize = 200_000;
/// Most knot spans sampled per curve at full density.
const MAX_DENSE_SPANS: usize = 4096;

/// A trim loop as the diagram draws it.
pub(crate) struct LoopInput {
    /// The curves that could be evaluated, in order.
    pub curves: Vec<TrimCurve>,
    /// The sense, when known.
    pub sense: Option<Sense>,
    /// Whether the loop is known to be closed (valid).
    pub closed: bool,
}

/// A problem to mark (an invalid patch).
pub(crate) enum Problem {
    /// An unclosed gap between two points.
    Gap { from: DVec2, to: DVec2, text: String },
    /// A self-crossing at a point.
    Crossing { at: DVec2, text: String },
}

/// Everything the layout needs, from a valid or an invalid patch.
pub(crate) struct Input<'a> {
    pub u_range: Interval,
    pub v_range: Interval,
    /// Effective knots along u and v (empty when unknown).
    pub u_knots: Vec<f64>,
    pub v_knots: Vec<f64>,
    pub loops: Vec<LoopInput>,
    /// The patch whose kept region is filled (`None` for an invalid patch).
    pub patch: Option<&'a Patch>,
    pub problems: Vec<Problem>,
    /// Lines of text shown above the plot (validation messages of an invalid patch).
    pub header: Vec<String>,
}

/// The scene of a valid patch.
pub(crate) fn compose(patch: &Patch, options: &DiagramOptions) -> Scene {
    let s = patch.surface();
    let loops = patch
        .loops()
        .iter()
        .map(|l| LoopInput { curves: l.curves().to_vec(), sense: Some(l.sense()), closed: true })
        .collect();
    let input = Input {
        u_range: s.u_range(),
        v_range: s.v_range(),
        u_knots: s.u_knots().knots().to_vec(),
        v_knots: s.v_knots().knots().to_vec(),
        loops,
        patch: Some(patch),
        problems: Vec::new(),
        header: Vec::new(),
    };
    compose_input(&input, options)
}

/// The parameters at which a curve is first sampled: each knot span in `[min, max]` split into
/// `per_span` equal steps.
fn initial_params(c: &TrimCurve, per_span: usize) -> Vec<f64> {
    let r = c.range();
    let mut breaks = vec![r.min];
    for &k in c.knot_vector().knots() {
        if k > r.min && k < r.max && breaks.last().is_some_and(|&b| k > b) {
            breaks.push(k);
        }
    }
    breaks.push(r.max);
    let per_span = if breaks.len() > MAX_DENSE_SPANS { 1 } else { per_span };
    let mut ts = Vec::with_capacity(breaks.len() * per_span);
    for w in breaks.windows(2) {
        for k in 0..per_span {
            ts.push(w[0] + (w[1] - w[0]) * k as f64 / per_span as f64);
        }
    }
    ts.push(r.max);
    ts
}

/// A coarse sampling (for bounding boxes).
pub(crate) fn coarse_points(c: &TrimCurve) -> Vec<DVec2> {
    initial_params(c, 8).into_iter().map(|t| c.point(t)).filter(|p| p.is_finite()).collect()
}

/// Samples a curve so the polyline stays within [`CURVE_TOLERANCE_PX`] of it in pixels.
fn dense_points(c: &TrimCurve, vp: &Viewport) -> Vec<DVec2> {
    let ts = initial_params(c, 8);
    let mut out = Vec::with_capacity(ts.len() * 2);
    let px = |p: DVec2| vp.to_pixel(p);
    for w in ts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (pa, pb) = (c.point(a), c.point(b));
        if out.is_empty() {
            out.push(pa);
        }
        // Iterative bisection with an explicit stack (depth-limited).
        let mut stack = vec![(a, pa, b, pb, 0u32)];
        while let Some((t0, p0, t1, p1, depth)) = stack.pop() {
            let tm = 0.5 * (t0 + t1);
            let pm = c.point(tm);
            // The distance to the chord, not to its midpoint: on a straight piece traversed
            // unevenly (weights 1e-6 beside 1e6) the midpoints never meet, and the line took
            // 200,000 points (fuzz find `diagram_invalid_uneven_straight_trim_lines`).
            let err = dist_to_segment2(px(pm), px(p0), px(p1));
            if depth < 14 && err > CURVE_TOLERANCE_PX && out.len() < MAX_POINTS_PER_CURVE {
                // Right half first so the left half is processed first.
                stack.push((tm, pm, t1, p1, depth + 1));
                stack.push((t0, p0, tm, pm, depth + 1));
            } else {
                out.push(p1);
            }
        }
    }
    out.retain(|p| p.is_finite());
    out
}

/// Distinct values with their multiplicities.
fn distinct_knots(knots: &[f64]) -> Vec<(f64, usize)> {
    let mut out: Vec<(f64, usize)> = Vec::new();
    for &k in knots.iter().filter(|k| k.is_finite()) {
        match out.last_mut() {
            Some((v, m)) if *v == k => *m += 1,
            _ => out.push((k, 1)),
        }
    }
    out
}

/// Formats a parameter value compactly (at most 6 significant digits, no trailing zeros).
pub(crate) fn fmt_value(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    let a = x.abs();
    let s = if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    };
    s.replace('-', "\u{2212}")
}

fn grow(lo: &mut DVec2, hi: &mut DVec2, p: DVec2) {
    if p.is_finite() {
        *lo = lo.min(p);
        *hi = hi.max(p);
    }
}

/// The legend entries for the drawn layers.
fn legend_entries(input: &Input<'_>, o: &DiagramOptions, extent_shown: bool) -> Vec<LegendEntry> {
    let p = &o.palette;
    let l = &o.layers;
    let mut e = Vec::new();
    let outline = LineStyle::solid(p.range, 1.0);
    if input.patch.is_some() && l.fill {
        e.push(LegendEntry { swatch: Swatch::OutlinedFill(p.kept, outline), text: "kept".into() });
        e.push(LegendEntry {
            swatch: Swatch::OutlinedFill(p.removed, outline),
            text: "removed (trimmed)".into(),
        });
    }
    if extent_shown && l.extent {
        e.push(LegendEntry {
            swatch: Swatch::OutlinedFill(
                p.outside_range,
                LineStyle::dashed(p.knot.with_alpha(255), 1.0, 3.0, 2.0),
            ),
            text: "outside the active range".into(),
        });
    }
    let has = |s: Sense| input.loops.iter().any(|lp| lp.sense == Some(s));
    if l.loops && !input.loops.is_empty() {
        if has(Sense::KeepInside) {
            e.push(LegendEntry {
                swatch: Swatch::Line(LineStyle::solid(p.keep_loop, 2.5)),
                text: "loop, sense 0: keeps inside".into(),
            });
        }
        if has(Sense::KeepOutside) {
            e.push(LegendEntry {
                swatch: Swatch::Line(LineStyle::solid(p.hole_loop, 2.5)),
                text: "loop, sense 1: hole".into(),
            });
        }
        e.push(LegendEntry { swatch: Swatch::Arrow(p.text), text: "direction".into() });
        e.push(LegendEntry {
            swatch: Swatch::Marker(MarkerKind::Circle, p.text),
            text: "start".into(),
        });
    } else if l.loops {
        e.push(LegendEntry {
            swatch: Swatch::Line(LineStyle::solid(p.text.with_alpha(0), 1.0)),
            text: "no trim loops".into(),
        });
    }
    if l.knots {
        e.push(LegendEntry {
            swatch: Swatch::Line(LineStyle::solid(p.knot, 2.0)),
            text: "knots (thicker: repeated)".into(),
        });
    }
    if l.mesh && input.patch.is_some() {
        e.push(LegendEntry {
            swatch: Swatch::Line(LineStyle::solid(p.mesh.with_alpha(200), 1.0)),
            text: "mesh".into(),
        });
    }
    if l.control_points || l.control_polygons {
        e.push(LegendEntry {
            swatch: Swatch::Marker(MarkerKind::Square, p.text),
            text: "trim control points (size: weight)".into(),
        });
    }
    if l.problems && !input.problems.is_empty() {
        e.push(LegendEntry {
            swatch: Swatch::Marker(MarkerKind::Cross, p.problem),
            text: "problem".into(),
        });
    }
    e
}

/// The legend's rows: per row, each entry's index and x.
type LegendRows = Vec<Vec<(usize, f32)>>;

/// Wraps legend entries into rows that fit `width` pixels; returns the rows with each entry's x.
fn legend_rows(entries: &[LegendEntry], font: f32, left: f32, width: f32) -> LegendRows {
    let swatch_w = legend::SWATCH_W * font;
    let gap = legend::ENTRY_GAP * font;
    let mut rows: LegendRows = Vec::new();
    let mut x = left;
    for (i, e) in entries.iter().enumerate() {
        let w = swatch_w + legend::TEXT_GAP * font + text::measure(&e.text, font, false);
        if rows.is_empty() || (x + w > left + width && x > left) {
            rows.push(Vec::new());
            x = left;
        }
        if let Some(r) = rows.last_mut() {
            r.push((i, x));
        }
        x += w + gap;
    }
    rows
}

/// The legend's entries, font size and rows: at the font size `f` if its rows take at most a
/// fifth of the image height, else at the largest smaller size (down to 7 px) where they do,
/// else no legend (a small image keeps its plot).
fn fit_legend(
    entries: Vec<LegendEntry>,
    f: f32,
    margin: f32,
    w: f32,
    h: f32,
) -> (Vec<LegendEntry>, f32, LegendRows) {
    let mut size = f;
    while !entries.is_empty() && size >= 7.0_f32.min(f) {
        let rows = legend_rows(&entries, size, margin, w - 2.0 * margin);
        if rows.len() as f32 * 1.5 * size <= 0.2 * h {
            return (entries, size, rows);
        }
        size -= 1.0;
    }
    (Vec::new(), f, Vec::new())
}

/// An axis label: the value, its text, and its kind (0 a range bound, 1 a knot-extent bound, 2
/// an interior knot).
type AxisLabel = (f64, String, u8);

/// What the view shows, in (u, v): the active range, the knot extent and the drawn area.
struct Bounds {
    range_lo: DVec2,
    range_hi: DVec2,
    knot_lo: DVec2,
    knot_hi: DVec2,
    /// The knot extent along u and v (the range where the knots are unknown).
    ku: Interval,
    kv: Interval,
    /// The drawn area (the range, the knot extent, the loops, the control points when drawn),
    /// at most a range size beyond the range on each side.
    lo: DVec2,
    hi: DVec2,
    /// Whether the knot extent differs from the range.
    extent_shown: bool,
}

/// The layout every layer is drawn in (the viewport itself is the scene's).
struct Layout {
    bounds: Bounds,
    /// Margin and image width, pixels.
    m: f64,
    w: f64,
    /// Whether labels are drawn (asked for, and the image is large enough for text).
    labels_on: bool,
    u_labels: Vec<AxisLabel>,
    v_labels: Vec<AxisLabel>,
}

/// Lays out and composes the scene: the view, then one layer after another.
pub(crate) fn compose_input(input: &Input<'_>, o: &DiagramOptions) -> Scene {
    let (lay, mut scene) = layout(input, o);
    push_fills(&mut scene, input, o, &lay.bounds);
    if o.layers.knots {
        push_knots(&mut scene, input, o, &lay.bounds);
    }
    scene.push(
        Layer::Range,
        true,
        Shape::Rect {
            min: lay.bounds.range_lo,
            max: lay.bounds.range_hi,
            fill: None,
            line: Some(LineStyle::solid(o.palette.range, 1.5)),
        },
    );
    push_loops(&mut scene, input, o, &lay);
    if o.layers.problems {
        push_problems(&mut scene, input, o, &lay);
    }
    if lay.labels_on {
        let b = &lay.bounds;
        let (u, v) = (&lay.u_labels, &lay.v_labels);
        place_axis_labels(&mut scene, u, v, b.lo, b.hi, o.font_size, o.palette.text);
    }
    scene.sort_layers();
    scene
}

/// The view's bounds (see [`Bounds`]).
fn view_bounds(input: &Input<'_>, o: &DiagramOptions) -> Bounds {
    let range_lo = DVec2::new(input.u_range.min, input.v_range.min);
    let range_hi = DVec2::new(input.u_range.max, input.v_range.max);
    let (mut lo, mut hi) = (range_lo, range_hi);
    let ext = |k: &[f64], r: Interval| match (k.first(), k.last()) {
        (Some(&a), Some(&b)) if a.is_finite() && b.is_finite() && a <= b => {
            Interval::new(a.min(r.min), b.max(r.max))
        }
        _ => r,
    };
    let (ku, kv) = (ext(&input.u_knots, input.u_range), ext(&input.v_knots, input.v_range));
    let knot_lo = DVec2::new(ku.min, kv.min);
    let knot_hi = DVec2::new(ku.max, kv.max);
    grow(&mut lo, &mut hi, knot_lo);
    grow(&mut lo, &mut hi, knot_hi);
    for l in &input.loops {
        for c in &l.curves {
            for q in coarse_points(c) {
                grow(&mut lo, &mut hi, q);
            }
            if o.layers.control_points || o.layers.control_polygons {
                for k in 0..c.control_points().len() {
                    grow(&mut lo, &mut hi, c.control_point(k));
                }
            }
        }
    }
    let span = range_hi - range_lo;
    let cap = span.x.max(span.y);
    lo = lo.max(range_lo - DVec2::splat(cap));
    hi = hi.min(range_hi + DVec2::splat(cap));
    let extent_shown = knot_lo != range_lo || knot_hi != range_hi;
    Bounds { range_lo, range_hi, knot_lo, knot_hi, ku, kv, lo, hi, extent_shown }
}

/// One axis's labels between `lo` and `hi`: range bounds (bold), knot-extent bounds (when
/// shown), interior knots (grey; none when there are more than 40).
fn axis_labels(
    r: Interval,
    k: Interval,
    knots: &[f64],
    lo: f64,
    hi: f64,
    extent_shown: bool,
) -> Vec<AxisLabel> {
    let mut l: Vec<AxisLabel> = vec![(r.min, fmt_value(r.min), 0), (r.max, fmt_value(r.max), 0)];
    if extent_shown {
        for x in [k.min, k.max] {
            if !l.iter().any(|e| e.0 == x) && x >= lo && x <= hi {
                l.push((x, fmt_value(x), 1));
            }
        }
    }
    let interior: Vec<f64> = distinct_knots(knots)
        .into_iter()
        .map(|d| d.0)
        .filter(|&x| x > lo && x < hi && !l.iter().any(|e| e.0 == x))
        .collect();
    if interior.len() <= 40 {
        l.extend(interior.into_iter().map(|x| (x, fmt_value(x), 2)));
    }
    l
}

/// The view, the text around the plot (v labels on the left, u labels below, legend rows and
/// header lines on top) and the pixel mapping: the layout and a scene with its viewport, legend
/// and header.
fn layout(input: &Input<'_>, o: &DiagramOptions) -> (Layout, Scene) {
    let p = &o.palette;
    let f = o.font_size;
    let (w, h) = (f64::from(o.width), f64::from(o.height));
    let m = f64::from(o.margin.min(o.width.min(o.height) / 4));
    let text_fits = w >= f64::from(16.0 * f) && h >= f64::from(16.0 * f);
    let labels_on = o.layers.labels && text_fits;
    let legend_on = o.layers.legend && text_fits;
    let b = view_bounds(input, o);
    let (lo, hi) = (b.lo, b.hi);
    let v_labels = axis_labels(input.v_range, b.kv, &input.v_knots, lo.y, hi.y, b.extent_shown);
    let u_labels = axis_labels(input.u_range, b.ku, &input.u_knots, lo.x, hi.x, b.extent_shown);
    let label_size = f;
    let left_gutter = if labels_on {
        v_labels
            .iter()
            .map(|l| text::measure(&l.1, label_size, l.2 == 0))
            .fold(text::measure("v \u{2191}", label_size, true), f32::max) as f64
            + 0.8 * f64::from(f)
    } else {
        0.0
    };
    let bottom_gutter = if labels_on { 1.9 * f64::from(f) } else { 0.0 };
    let right_gutter = if labels_on {
        u_labels.iter().map(|l| text::measure(&l.1, label_size, l.2 == 0)).fold(0.0, f32::max)
            as f64
            * 0.5
    } else {
        0.0
    };
    let entries = if legend_on { legend_entries(input, o, b.extent_shown) } else { Vec::new() };
    let (legend, legend_f, rows) = fit_legend(entries, f, m as f32, w as f32, h as f32);
    let row_h = 1.5 * f;
    let legend_row_h = 1.5 * legend_f;
    let header_lines: Vec<String> = if text_fits {
        input
            .header
            .iter()
            .take(8)
            .enumerate()
            .flat_map(|(i, l)| wrap(l, f, i == 0, (w - 2.0 * m) as f32))
            .take(12)
            .collect()
    } else {
        Vec::new()
    };
    let mut top_gutter =
        header_lines.len() as f64 * f64::from(row_h) + rows.len() as f64 * f64::from(legend_row_h);
    if labels_on {
        top_gutter += 0.7 * f64::from(f);
    }
    let plot = [m + left_gutter, m + top_gutter, w - m - right_gutter, h - m - bottom_gutter];
    let vp = viewport(o, plot, [m, w, h], lo, hi);
    let mut scene = Scene {
        viewport: vp,
        background: p.background,
        text_color: p.text,
        font_size: legend_f,
        items: Vec::new(),
        legend,
        legend_origin: [m as f32, (m + header_lines.len() as f64 * f64::from(row_h)) as f32],
        legend_row_height: legend_row_h,
        legend_rows: rows,
        notes: Vec::new(),
        fill_tolerance: None,
    };
    push_header(&mut scene, &header_lines, !input.header.is_empty(), o, m);
    (Layout { bounds: b, m, w, labels_on, u_labels, v_labels }, scene)
}

/// The pixel mapping of `lo..hi` into `plot` (left, top, right, bottom; the whole image inside
/// the margin when that leaves less than 8 px), `[m, w, h]` the margin and image size.
fn viewport(
    o: &DiagramOptions,
    plot: [f64; 4],
    [m, w, h]: [f64; 3],
    lo: DVec2,
    hi: DVec2,
) -> Viewport {
    let mut plot = plot;
    if plot[2] - plot[0] < 8.0 || plot[3] - plot[1] < 8.0 {
        plot = [m, m, w - m, h - m];
    }
    let (pw, ph) = (plot[2] - plot[0], plot[3] - plot[1]);
    let view = hi - lo;
    let mut scale = DVec2::new(pw / view.x, ph / view.y);
    if o.aspect == Aspect::Preserve {
        let s = scale.x.min(scale.y);
        // Keep the drawing at least a quarter of the plot area along each axis.
        scale = DVec2::new(s.max(0.25 * scale.x), s.max(0.25 * scale.y));
    }
    let drawn = view * scale;
    let origin = DVec2::new(plot[0] + 0.5 * (pw - drawn.x), plot[3] - 0.5 * (ph - drawn.y));
    Viewport { width: o.width, height: o.height, uv_min: lo, uv_max: hi, origin, scale, plot }
}

/// The header's lines (validation messages of an invalid patch) at the top left; the first is
/// bold when `first_bold`.
fn push_header(scene: &mut Scene, lines: &[String], first_bold: bool, o: &DiagramOptions, m: f64) {
    let f = o.font_size;
    let row_h = 1.5 * f;
    let vp = scene.viewport;
    for (i, line) in lines.iter().enumerate() {
        let at = vp.to_uv(DVec2::new(m, m + i as f64 * f64::from(row_h)));
        scene.push(
            Layer::Labels,
            false,
            Shape::Label {
                at,
                offset: [0.0, 0.0],
                anchor: Anchor::TopLeft,
                text: line.clone(),
                size: f,
                bold: i == 0 && first_bold,
                color: o.palette.problem,
            },
        );
    }
}

/// The knot extent outside the range, the removed range, and the kept fill and mesh of a valid
/// patch.
fn push_fills(scene: &mut Scene, input: &Input<'_>, o: &DiagramOptions, b: &Bounds) {
    let p = &o.palette;
    if o.layers.extent && b.extent_shown {
        scene.push(
            Layer::Extent,
            true,
            Shape::Rect {
                min: b.knot_lo,
                max: b.knot_hi,
                fill: Some(p.outside_range),
                line: Some(LineStyle::dashed(p.knot.with_alpha(200), 1.0, 4.0, 3.0)),
            },
        );
    }
    scene.push(
        Layer::Fill,
        true,
        Shape::Rect { min: b.range_lo, max: b.range_hi, fill: Some(p.removed), line: None },
    );
    let Some(patch) = input.patch else { return };
    let tol = o.tolerance.unwrap_or_else(|| fill::auto_tolerance(patch, &scene.viewport));
    let mesh_needed = o.layers.mesh || (o.layers.fill && o.fill_source == FillSource::Mesh);
    let mut kept = None;
    if mesh_needed {
        match fill::kept_fill(patch, tol) {
            Ok(k) => kept = Some(k),
            Err(note) => scene.notes.push(note),
        }
    }
    if o.layers.fill {
        match (o.fill_source, &kept) {
            (FillSource::Region, _) => {
                let (region, note) = fill::kept_region(patch, tol, &scene.viewport);
                scene.notes.extend(note);
                let region = Arc::new(region);
                scene.fill_tolerance = Some(region.tolerance());
                scene.push(
                    Layer::Fill,
                    true,
                    Shape::Region { region: RegionFill(region), color: p.kept },
                );
            }
            (FillSource::Mesh, Some(k)) => {
                scene.fill_tolerance = Some(k.tolerance);
                scene.push(
                    Layer::Fill,
                    true,
                    Shape::Triangles { triangles: k.triangles.clone(), color: p.kept },
                );
            }
            (FillSource::Mesh, None) => {}
        }
    }
    if let (true, Some(k)) = (o.layers.mesh, &kept) {
        if !k.edges.is_empty() {
            scene.push(
                Layer::Mesh,
                true,
                Shape::Segments {
                    segments: k.edges.clone(),
                    line: LineStyle::solid(p.mesh, MESH_LINE_WIDTH),
                },
            );
        }
    }
}

/// Knot lines across the knot extent, grouped by multiplicity (thicker: repeated).
fn push_knots(scene: &mut Scene, input: &Input<'_>, o: &DiagramOptions, b: &Bounds) {
    for (knots, along_u) in [(&input.u_knots, true), (&input.v_knots, false)] {
        let mut by_mult: Vec<(usize, Vec<[DVec2; 2]>)> = Vec::new();
        for (k, mult) in distinct_knots(knots) {
            let seg = if along_u {
                [DVec2::new(k, b.knot_lo.y), DVec2::new(k, b.knot_hi.y)]
            } else {
                [DVec2::new(b.knot_lo.x, k), DVec2::new(b.knot_hi.x, k)]
            };
            match by_mult.iter_mut().find(|(mm, _)| *mm == mult) {
                Some((_, v)) => v.push(seg),
                None => by_mult.push((mult, vec![seg])),
            }
        }
        for (mult, segments) in by_mult {
            let width = (0.8 + 0.9 * (mult as f32 - 1.0)).min(4.5);
            scene.push(
                Layer::Knots,
                true,
                Shape::Segments { segments, line: LineStyle::solid(o.palette.knot, width) },
            );
        }
    }
}

/// The trim loops: control polygons and points, the curves, direction arrows, the start point
/// and the loop's name.
fn push_loops(scene: &mut Scene, input: &Input<'_>, o: &DiagramOptions, lay: &Layout) {
    let p = &o.palette;
    let vp = scene.viewport;
    let many = input.loops.len() > 40;
    for (li, l) in input.loops.iter().enumerate() {
        let color = match l.sense {
            Some(Sense::KeepInside) => p.keep_loop,
            Some(Sense::KeepOutside) => p.hole_loop,
            None => p.problem,
        };
        if o.layers.control_polygons || o.layers.control_points {
            draw_control(scene, l, color, o);
        }
        if !o.layers.loops {
            continue;
        }
        let pts = loop_points(scene, l, color);
        if pts.len() < 2 {
            continue;
        }
        if l.closed {
            scene.push(
                Layer::Loops,
                true,
                Shape::Polyline {
                    points: pts.clone(),
                    closed: true,
                    line: LineStyle::solid(color, 2.25),
                },
            );
        }
        draw_arrows(scene, &pts, color, &vp, if many { 1 } else { 16 });
        let start = pts[0];
        scene.push(
            Layer::Loops,
            true,
            Shape::Marker {
                at: start,
                kind: MarkerKind::Circle,
                radius: 4.5,
                fill: Some(color),
                line: Some(LineStyle::solid(Rgba::hex(0xffffff), 1.5)),
            },
        );
        if lay.labels_on && !many {
            scene.push(
                Layer::Labels,
                !vp_contains(&vp, start),
                loop_label(li, start, color, o, lay, &vp),
            );
        }
    }
}

/// A loop's drawn points, curve after curve (a closed loop's joints once); the curves of a loop
/// that is not closed are each drawn as they come.
fn loop_points(scene: &mut Scene, l: &LoopInput, color: Rgba) -> Vec<DVec2> {
    let vp = scene.viewport;
    let mut pts: Vec<DVec2> = Vec::new();
    for c in &l.curves {
        let d = dense_points(c, &vp);
        if l.closed {
            // Consecutive curves meet (D6): drop the duplicate joint.
            let skip = usize::from(!pts.is_empty());
            pts.extend(d.into_iter().skip(skip));
        } else if d.len() >= 2 {
            scene.push(
                Layer::Loops,
                true,
                Shape::Polyline {
                    points: d.clone(),
                    closed: false,
                    line: LineStyle::solid(color, 2.25),
                },
            );
            pts.extend(d);
        }
    }
    pts
}

/// Whether the pixel of `at` lies in the drawing.
fn vp_contains(vp: &Viewport, at: DVec2) -> bool {
    let sp = vp.to_pixel(at);
    let [dl, dt, dr, db] = vp.drawing_rect();
    sp.x >= dl && sp.x <= dr && sp.y >= dt && sp.y <= db
}

/// Loop `li`'s name beside its start point, kept inside the image: left of the start point near
/// the right edge.
fn loop_label(
    li: usize,
    start: DVec2,
    color: Rgba,
    o: &DiagramOptions,
    lay: &Layout,
    vp: &Viewport,
) -> Shape {
    let f = o.font_size;
    let name = format!("loop {li}");
    let sp = vp.to_pixel(start);
    let room = lay.w - lay.m - sp.x - 7.0;
    let right = f64::from(text::measure(&name, 0.9 * f, true)) <= room;
    Shape::Label {
        at: start,
        offset: if right { [7.0, -5.0] } else { [-7.0, -5.0] },
        anchor: if right { Anchor::BottomLeft } else { Anchor::BottomRight },
        text: name,
        size: 0.9 * f,
        bold: true,
        color,
    }
}

/// The problems of an invalid patch: gaps (dashed, ringed ends) and crossings (crosses), each
/// with its message when labels are drawn.
fn push_problems(scene: &mut Scene, input: &Input<'_>, o: &DiagramOptions, lay: &Layout) {
    let (p, f, vp) = (&o.palette, o.font_size, scene.viewport);
    let label =
        |at: DVec2, text: &str| side_label(&vp, at, text, 0.9 * f, lay.w - lay.m, p.problem);
    for pr in &input.problems {
        match pr {
            Problem::Gap { from, to, text } => {
                scene.push(
                    Layer::Problems,
                    true,
                    Shape::Polyline {
                        points: vec![*from, *to],
                        closed: false,
                        line: LineStyle::dashed(p.problem, 1.5, 3.0, 2.0),
                    },
                );
                for at in [*from, *to] {
                    scene.push(
                        Layer::Problems,
                        true,
                        Shape::Marker {
                            at,
                            kind: MarkerKind::Circle,
                            radius: 7.0,
                            fill: None,
                            line: Some(LineStyle::solid(p.problem, 2.0)),
                        },
                    );
                }
                if lay.labels_on {
                    scene.push(Layer::Labels, false, label(*to, text));
                }
            }
            Problem::Crossing { at, text } => {
                scene.push(
                    Layer::Problems,
                    true,
                    Shape::Marker {
                        at: *at,
                        kind: MarkerKind::Cross,
                        radius: 7.0,
                        fill: None,
                        line: Some(LineStyle::solid(p.problem, 2.5)),
                    },
                );
                if lay.labels_on {
                    scene.push(Layer::Labels, false, label(*at, text));
                }
            }
        }
    }
}

/// A bold label below-right of `at`, or below-left when it would pass `right_edge` (pixels).
fn side_label(vp: &Viewport, at: DVec2, t: &str, size: f32, right_edge: f64, color: Rgba) -> Shape {
    let x = vp.to_pixel(at).x;
    let fits = x + 10.0 + f64::from(text::measure(t, size, true)) <= right_edge;
    Shape::Label {
        at,
        offset: if fits { [10.0, 10.0] } else { [-10.0, 10.0] },
        anchor: if fits { Anchor::TopLeft } else { Anchor::TopRight },
        text: t.to_owned(),
        size,
        bold: true,
        color,
    }
}

/// Splits `t` into lines no wider than `width` pixels (at spaces; a long word stays whole).
fn wrap(t: &str, size: f32, bold: bool, width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in t.split(' ') {
        let cand = if cur.is_empty() { word.to_owned() } else { format!("{cur} {word}") };
        if !cur.is_empty() && text::measure(&cand, size, bold) > width {
            lines.push(std::mem::take(&mut cur));
            cur = format!("   {word}");
        } else {
            cur = cand;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Places the axis labels greedily in priority order (axis names, range bounds, knot extent,
/// interior knots), leaving out any that would overlap one already placed.
fn place_axis_labels(
    scene: &mut Scene,
    u_labels: &[(f64, String, u8)],
    v_labels: &[(f64, String, u8)],
    lo: DVec2,
    hi: DVec2,
    size: f32,
    color: Rgba,
) {
    let vp = scene.viewport;
    let gap = 0.4 * size;
    let grey = Rgba::hex(0x707070);
    let mid = 0.5 * (lo + hi);
    let pad = f64::from(0.5 * size);
    // Occupied pixel intervals along each axis.
    let mut u_taken: Vec<(f64, f64)> = Vec::new();
    let mut v_taken: Vec<(f64, f64)> = Vec::new();
    let free = |taken: &[(f64, f64)], a: f64, b: f64| {
        taken.iter().all(|&(x, y)| b + pad <= x || a >= y + pad)
    };
    let u_name = "u \u{2192}";
    let v_name = "v \u{2191}";
    let cx = vp.to_pixel(DVec2::new(mid.x, lo.y)).x;
    let half = 0.5 * f64::from(text::measure(u_name, size, true));
    u_taken.push((cx - half, cx + half));
    let cy = vp.to_pixel(DVec2::new(lo.x, mid.y)).y;
    let h = f64::from(size);
    v_taken.push((cy - 0.5 * h, cy + 0.5 * h));
    scene.push(
        Layer::Labels,
        false,
        Shape::Label {
            at: DVec2::new(mid.x, lo.y),
            offset: [0.0, gap],
            anchor: Anchor::TopCenter,
            text: u_name.into(),
            size,
            bold: true,
            color,
        },
    );
    scene.push(
        Layer::Labels,
        false,
        Shape::Label {
            at: DVec2::new(lo.x, mid.y),
            offset: [-gap, 0.0],
            anchor: Anchor::MiddleRight,
            text: v_name.into(),
            size,
            bold: true,
            color,
        },
    );
    for (x, t, kind) in u_labels {
        let (sz, bold, c) =
            if *kind == 2 { (0.85 * size, false, grey) } else { (size, *kind == 0, color) };
        let px = vp.to_pixel(DVec2::new(*x, lo.y)).x;
        let half = 0.5 * f64::from(text::measure(t, sz, bold));
        if free(&u_taken, px - half, px + half) {
            u_taken.push((px - half, px + half));
            scene.push(
                Layer::Labels,
                false,
                Shape::Label {
                    at: DVec2::new(*x, lo.y),
                    offset: [0.0, gap],
                    anchor: Anchor::TopCenter,
                    text: t.clone(),
                    size: sz,
                    bold,
                    color: c,
                },
            );
        }
    }
    for (y, t, kind) in v_labels {
        let (sz, bold, c) =
            if *kind == 2 { (0.85 * size, false, grey) } else { (size, *kind == 0, color) };
        let py = vp.to_pixel(DVec2::new(lo.x, *y)).y;
        let half = 0.5 * f64::from(sz);
        if free(&v_taken, py - half, py + half) {
            v_taken.push((py - half, py + half));
            scene.push(
                Layer::Labels,
                false,
                Shape::Label {
                    at: DVec2::new(lo.x, *y),
                    offset: [-gap, 0.0],
                    anchor: Anchor::MiddleRight,
                    text: t.clone(),
                    size: sz,
                    bold,
                    color: c,
                },
            );
        }
    }
}

/// Arrowheads along a closed or open polyline, evenly spaced by pixel arc length.
fn draw_arrows(scene: &mut Scene, pts: &[DVec2], color: Rgba, vp: &Viewport, max: usize) {
    let px: Vec<DVec2> = pts.iter().map(|&q| vp.to_pixel(q)).collect();
    let mut cum = vec![0.0];
    for w in px.windows(2) {
        let last = cum.last().copied().unwrap_or(0.0);
        cum.push(last + w[0].distance(w[1]));
    }
    let total = cum.last().copied().unwrap_or(0.0);
    if !(total > 30.0) {
        return;
    }
    // Two arrows on a long loop, unless the caller allows only one (`max` 1: many loops).
    let n = ((total / 160.0).round() as usize).max(2).min(max.max(1));
    let mut seg = 0;
    for k in 0..n {
        let target = total * (k as f64 + 0.5) / n as f64;
        while seg + 1 < cum.len() - 1 && cum[seg + 1] < target {
            seg += 1;
        }
        let (a, b) = (pts[seg], pts[seg + 1]);
        let len = cum[seg + 1] - cum[seg];
        let s = if len > 0.0 { (target - cum[seg]) / len } else { 0.0 };
        let at = a.lerp(b, s);
        // The segment's own direction, or over a few points around it when it is tiny.
        let dir = if len >= 2.0 {
            b - a
        } else {
            pts[(seg + 3).min(pts.len() - 1)] - pts[seg.saturating_sub(2)]
        };
        if dir.length_squared() > 0.0 {
            scene.push(Layer::Loops, true, Shape::Arrow { at, direction: dir, size: 13.0, color });
        }
    }
}

/// Control polygons (dashed) and control points (radius grows with weight) of a loop.
fn draw_control(scene: &mut Scene, l: &LoopInput, color: Rgba, o: &DiagramOptions) {
    for c in &l.curves {
        let pts: Vec<DVec2> = (0..c.control_points().len())
            .map(|k| c.control_point(k))
            .filter(|q| q.is_finite())
            .collect();
        if o.layers.control_polygons && pts.len() >= 2 {
            scene.push(
                Layer::ControlPolygons,
                true,
                Shape::Polyline {
                    points: pts.clone(),
                    closed: false,
                    line: control_polygon_line(color),
                },
            );
        }
        if o.layers.control_points {
            for (k, q) in pts.iter().enumerate() {
                let wgt = c.control_points()[k].z;
                let radius = (3.0 * wgt.sqrt()).clamp(1.5, 10.0) as f32;
                scene.push(
                    Layer::ControlPoints,
                    true,
                    Shape::Marker {
                        at: *q,
                        kind: MarkerKind::Square,
                        radius,
                        fill: Some(Rgba::hex(0xffffff)),
                        line: Some(LineStyle::solid(color, 1.2)),
                    },
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_formatted_compactly() {
        assert_eq!(fmt_value(0.0), "0");
        assert_eq!(fmt_value(1.0), "1");
        assert_eq!(fmt_value(0.25), "0.25");
        assert_eq!(fmt_value(-2.5), "\u{2212}2.5");
        assert_eq!(fmt_value(1.0 / 3.0), "0.333333");
        assert_eq!(fmt_value(12345.678), "12345.7");
        assert_eq!(fmt_value(1e-7), "1.000e\u{2212}7");
    }

    #[test]
    fn knot_multiplicities() {
        assert_eq!(
            distinct_knots(&[0.0, 0.0, 0.0, 0.5, 1.0, 1.0]),
            vec![(0.0, 3), (0.5, 1), (1.0, 2)]
        );
    }
}
