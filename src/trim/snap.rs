//! Merging nearly coincident trim points before anything is built from the loops.
//!
//! CAD kernels write trim curves that run along a side of the active range a few ulps off it
//! (crossing it back and forth), end an ulp away from a knot, or meet another loop at points
//! 1e-13 apart. Triangulated as they are, such points give triangles of no area (and NaN face
//! normals in a renderer). So each loop's polyline is cleaned once, right after flattening, with
//! the merge distance `eps` of [`merge_epsilon`] (per parameter direction):
//! 1. a coordinate within `eps` of a range end or of a knot line inside the range becomes that
//!    value (so points on the range sides are exactly on them, and a point next to a knot of a
//!    side, where the mesher puts a vertex, is that vertex); knots within `eps` of a range end
//!    or of each other are one line ([`knot_lines`]: the seeds, the sides' vertices and the
//!    crease constraints use the same lines);
//! 2. where a loop segment crosses a C0 crease line (which the mesher makes a constraint), the
//!    crossing point, exactly on the line, is inserted into the loop;
//! 3. consecutive points within `eps` of each other in both directions become one (the start of
//!    a curve is kept over other points, so every segment still lies on one curve);
//! 4. a point within `eps` of a point of an earlier loop (both directions) takes that point's
//!    exact value, so touching loops share their vertex; exact repeats are then dropped.
//!
//! Points move by at most `eps` (far below any tolerance: `1e-10` of the range), so the region
//! is the same to that precision, and the region, the diagram and the mesh all use these
//! points.

use glam::{DVec2, DVec3};

use super::CurveParam;
use crate::model::{Interval, KnotVector, Surface};
use crate::sampler::Sampler;

/// Trim points and mesh vertices closer than this fraction of the active range's extent (in one
/// parameter direction) are one point: see [`merge_epsilon`].
pub const MERGE_RELATIVE: f64 = 1e-10;
/// ... and never closer than this many units in the last place of the range's coordinates.
pub const MERGE_ULPS: f64 = 16.0;

/// The merge distance of one parameter direction with active range `r`:
/// `max(MERGE_RELATIVE * (max - min), MERGE_ULPS * ulp(max(|min|, |max|)))`.
///
/// Before the triangulation, a trim point within this distance (in u, resp. v) of a side of the
/// active range or of a knot is moved onto it, and trim points within it of each other (in both
/// directions) become one point; refinement never inserts a point within it of a vertex. So no
/// two vertices of a mesh are within it of each other in both directions
/// ([`crate::MeshDefect::CloseVertices`]).
#[must_use]
pub fn merge_epsilon(r: Interval) -> f64 {
    let m = r.min.abs().max(r.max.abs());
    let ulp = if m.is_finite() { f64::from_bits(m.to_bits() + 1) - m } else { 0.0 };
    (MERGE_RELATIVE * (r.max - r.min)).max(MERGE_ULPS * ulp)
}

/// One loop's flattened polyline while it is being cleaned.
pub(crate) struct RawLoop {
    pub points: Vec<DVec2>,
    pub params: Vec<CurveParam>,
    /// The points' 3D images (NaN where a point moved: [`fill_positions`] recomputes those).
    pub p3: Vec<DVec3>,
}

/// The knot lines of `kv` inside `r` (sorted): the distinct knots farther than the merge
/// distance ([`merge_epsilon`]) from the range's ends, knots within it of each other taken as
/// one line (the one of highest multiplicity, the first on a tie); and which of them are C0
/// creases (multiplicity, summed over the knots merged, at least the degree: the surface may
/// kink there, and the mesher makes the line a constraint). A knot within the merge distance of
/// a range end is that end (kernels write knots like `6e-16` beside a range starting at
/// `-7e-16`: a line of its own would give zero-area triangles along the side).
pub(crate) fn knot_lines(kv: &KnotVector, r: Interval) -> (Vec<f64>, Vec<f64>) {
    let eps = merge_epsilon(r);
    let ks = kv.knots();
    let (mut lines, mut creases) = (Vec::new(), Vec::new());
    // The current group: its line, that knot's multiplicity, the summed multiplicity and the
    // group's last knot.
    let mut group: Option<(f64, usize, usize, f64)> = None;
    let mut close = |g: (f64, usize, usize, f64)| {
        lines.push(g.0);
        if g.2 >= kv.degree() {
            creases.push(g.0);
        }
    };
    let mut i = 0;
    while i < ks.len() {
        let k = ks[i];
        let mut j = i;
        while j < ks.len() && ks[j] == k {
            j += 1;
        }
        let m = j - i;
        i = j;
        if !(k - r.min > eps && r.max - k > eps) {
            continue;
        }
        group = match group {
            Some((x, mx, sum, last)) if k - last <= eps => {
                Some(if m > mx { (k, m, sum + m, k) } else { (x, mx, sum + m, k) })
            }
            g => {
                if let Some(g) = g {
                    close(g);
                }
                Some((k, m, m, k))
            }
        };
    }
    if let Some(g) = group {
        close(g);
    }
    (lines, creases)
}

/// The C0 crease lines of `kv` inside `r` (see [`knot_lines`]).
pub(crate) fn crease_knots(kv: &KnotVector, r: Interval) -> Vec<f64> {
    knot_lines(kv, r).1
}

/// What loop points snap to, per direction.
pub(crate) struct SnapLines {
    /// The merge distance in u and in v.
    pub eps: DVec2,
    /// Sorted values a coordinate snaps to: the range ends and the knot lines inside.
    lines: [Vec<f64>; 2],
    /// The C0 crease lines inside the range.
    creases: [Vec<f64>; 2],
}

impl SnapLines {
    pub(crate) fn new(surface: &Surface) -> SnapLines {
        let (ur, vr) = (surface.u_range(), surface.v_range());
        let lines = |kv: &KnotVector, r: Interval| {
            let (inner, creases) = knot_lines(kv, r);
            let mut l = Vec::with_capacity(inner.len() + 2);
            l.push(r.min);
            l.extend(inner);
            l.push(r.max);
            l.dedup();
            (l, creases)
        };
        let ((lu, cu), (lv, cv)) = (lines(surface.u_knots(), ur), lines(surface.v_knots(), vr));
        SnapLines {
            eps: DVec2::new(merge_epsilon(ur), merge_epsilon(vr)),
            lines: [lu, lv],
            creases: [cu, cv],
        }
    }

    /// `x` (a coordinate along `axis`) moved onto the nearest line within the merge distance.
    fn snap(&self, axis: usize, x: f64) -> f64 {
        let (l, eps) = (&self.lines[axis], self.eps[axis]);
        let k = l.partition_point(|&y| y < x);
        let near = |i: usize| l.get(i).copied().filter(|&y| (y - x).abs() <= eps);
        match (k.checked_sub(1).and_then(near), near(k)) {
            (Some(a), Some(b)) => {
                if (x - a).abs() <= (b - x).abs() {
                    a
                } else {
                    b
                }
            }
            (Some(a), None) => a,
            (None, Some(b)) => b,
            (None, None) => x,
        }
    }

    fn close(&self, a: DVec2, b: DVec2) -> bool {
        (a.x - b.x).abs() <= self.eps.x && (a.y - b.y).abs() <= self.eps.y
    }
}

/// Steps 1-3 of the module docs on one loop; `ranges` are its curves' parameter ranges (for the
/// parameters of inserted crease points). Then [`merge_across`] all loops, and
/// [`drop_repeats`] and [`fill_positions`] each.
pub(crate) fn snap_loop(l: &mut RawLoop, lines: &SnapLines, ranges: &[Interval]) {
    for (p, p3) in l.points.iter_mut().zip(&mut l.p3) {
        let q = DVec2::new(lines.snap(0, p.x), lines.snap(1, p.y));
        if q != *p {
            *p = q;
            *p3 = DVec3::NAN;
        }
    }
    insert_crease_crossings(l, lines, ranges);
    dedup(l, lines);
}

/// Inserts the points where segments of `l` cross a crease line strictly between their ends.
fn insert_crease_crossings(l: &mut RawLoop, lines: &SnapLines, ranges: &[Interval]) {
    if lines.creases[0].is_empty() && lines.creases[1].is_empty() {
        return;
    }
    let n = l.points.len();
    if n < 2 {
        return;
    }
    let mut points = Vec::with_capacity(n);
    let mut params = Vec::with_capacity(n);
    let mut p3 = Vec::with_capacity(n);
    let mut cuts: Vec<(f64, DVec2)> = Vec::new();
    for k in 0..n {
        let (a, b) = (l.points[k], l.points[(k + 1) % n]);
        points.push(a);
        params.push(l.params[k]);
        p3.push(l.p3[k]);
        cuts.clear();
        for axis in 0..2 {
            let (lo, hi) = if a[axis] < b[axis] { (a[axis], b[axis]) } else { (b[axis], a[axis]) };
            let cs = &lines.creases[axis];
            let (i0, i1) = (cs.partition_point(|&x| x <= lo), cs.partition_point(|&x| x < hi));
            for &c in cs.get(i0..i1).unwrap_or_default() {
                let s = (c - a[axis]) / (b[axis] - a[axis]);
                let mut p = a.lerp(b, s);
                p[axis] = c;
                p[1 - axis] = lines.snap(1 - axis, p[1 - axis]);
                cuts.push((s, p));
            }
        }
        if cuts.is_empty() {
            continue;
        }
        crate::sort::by_key(&mut cuts, crate::sort::Dir::Ascending, |c| c.0);
        let pa = l.params[k];
        let next = (k + 1) % n;
        let t1 = if next != 0 && l.params[next].curve == pa.curve {
            l.params[next].t
        } else {
            ranges.get(pa.curve).map_or(pa.t, |r| r.max)
        };
        for &(s, p) in &cuts {
            if p != a && p != b && points.last() != Some(&p) {
                points.push(p);
                params.push(CurveParam { curve: pa.curve, t: pa.t + (t1 - pa.t) * s });
                p3.push(DVec3::NAN);
            }
        }
    }
    l.points = points;
    l.params = params;
    l.p3 = p3;
}

/// Merges consecutive points within the merge distance (see the module docs).
fn dedup(l: &mut RawLoop, lines: &SnapLines) {
    let n = l.points.len();
    if n < 2 {
        return;
    }
    let joint = |params: &[CurveParam], k: usize| k == 0 || params[k].curve != params[k - 1].curve;
    let mut points: Vec<DVec2> = Vec::with_capacity(n);
    let mut params: Vec<CurveParam> = Vec::with_capacity(n);
    let mut p3: Vec<DVec3> = Vec::with_capacity(n);
    let mut joints: Vec<bool> = Vec::with_capacity(n);
    for k in 0..n {
        let (p, j) = (l.points[k], joint(&l.params, k));
        match points.last() {
            Some(&q) if lines.close(p, q) => {
                let last = points.len() - 1;
                if j && !joints[last] {
                    points[last] = p;
                    params[last] = l.params[k];
                    p3[last] = l.p3[k];
                    joints[last] = true;
                }
            }
            _ => {
                points.push(p);
                params.push(l.params[k]);
                p3.push(l.p3[k]);
                joints.push(j);
            }
        }
    }
    while points.len() > 1 && lines.close(points[points.len() - 1], points[0]) {
        points.pop();
        params.pop();
        p3.pop();
    }
    l.points = points;
    l.params = params;
    l.p3 = p3;
}

/// Moves points within the merge distance of a point of an earlier loop onto that point (the
/// nearest such, the earliest on a tie; a point that is itself merged passes on its own target).
/// The points are sorted into columns `eps` wide in u, by v within a column, so each point looks
/// only at the run of v within `eps` in its column and the two beside it: `O(n log n)` even when
/// many points share a u (a long constant-u edge flattened finely was `O(n²)`: fuzz find
/// `diagram_constant_u_edges_fine_tolerance`).
pub(crate) fn merge_across(loops: &mut [RawLoop], lines: &SnapLines) {
    if loops.len() < 2 {
        return;
    }
    let eps = lines.eps;
    let mut all: Vec<(u32, u32)> = Vec::new();
    for (i, l) in loops.iter().enumerate() {
        all.extend((0..l.points.len() as u32).map(|k| (i as u32, k)));
    }
    let at = |loops: &[RawLoop], (i, k): (u32, u32)| loops[i as usize].points[k as usize];
    // `+ 0.0`: u = -0 is column 0 too.
    let col = |p: DVec2| (p.x / eps.x).floor() + 0.0;
    // One sort instance for both keys (each closure type is its own copy in WebAssembly).
    let mut sort = |key: &dyn Fn(DVec2) -> f64| {
        crate::sort::by_key(&mut all, crate::sort::Dir::Ascending, |&p| key(at(loops, p)));
    };
    sort(&|p| p.y);
    sort(&col);
    let cols: Vec<f64> = all.iter().map(|&p| col(at(loops, p))).collect();
    // For each point (by its position in `all`), the position of the point it merges onto.
    let target: Vec<usize> =
        (0..all.len()).map(|s| merge_target(loops, lines, &all, &cols, s).unwrap_or(s)).collect();
    // Targets lie in strictly earlier loops, so following them ends; values from the roots.
    let values: Vec<DVec2> = (0..all.len())
        .map(|s| {
            let mut r = s;
            while target[r] != r {
                r = target[r];
            }
            at(loops, all[r])
        })
        .collect();
    for (s, &(i, k)) in all.iter().enumerate() {
        let l = &mut loops[i as usize];
        if l.points[k as usize] != values[s] {
            l.points[k as usize] = values[s];
            l.p3[k as usize] = DVec3::NAN;
        }
    }
}

/// The position in `all` (sorted by column, then v) of the nearest point of an earlier loop
/// within the merge distance of point `s` (the earliest on a tie).
fn merge_target(
    loops: &[RawLoop],
    lines: &SnapLines,
    all: &[(u32, u32)],
    cols: &[f64],
    s: usize,
) -> Option<usize> {
    let at = |(i, k): (u32, u32)| loops[i as usize].points[k as usize];
    let (p, lp, eps) = (at(all[s]), all[s].0, lines.eps);
    let mut best: Option<(f64, (u32, u32), usize)> = None;
    let mut last_col = f64::NAN;
    for c in [cols[s] - 1.0, cols[s], cols[s] + 1.0] {
        // Beyond 2^53 the neighbouring columns are the same one.
        if lp == 0 || c == last_col {
            continue;
        }
        last_col = c;
        let end = cols.partition_point(|&k| k <= c);
        let start = cols[..end].partition_point(|&k| k < c);
        let from = start + all[start..end].partition_point(|&q| at(q).y < p.y - eps.y);
        for r in from..end {
            let q = at(all[r]);
            if q.y > p.y + eps.y {
                break;
            }
            let d = q.distance_squared(p);
            if all[r].0 < lp && lines.close(p, q) && best.is_none_or(|b| (d, all[r]) < (b.0, b.1)) {
                best = Some((d, all[r], r));
            }
        }
    }
    best.map(|b| b.2)
}

/// Drops exact consecutive repeats (and a last point equal to the first), keeping the start of
/// a curve over another point.
pub(crate) fn drop_repeats(l: &mut RawLoop) {
    let mut k = 1;
    while k < l.points.len() {
        if l.points[k] == l.points[k - 1] {
            let joint = l.params[k].curve != l.params[k - 1].curve;
            let gone = if joint && k >= 2 && l.params[k - 1].curve == l.params[k - 2].curve {
                k - 1
            } else {
                k
            };
            l.points.remove(gone);
            l.params.remove(gone);
            l.p3.remove(gone);
        } else {
            k += 1;
        }
    }
    while l.points.len() > 1 && l.points.last() == l.points.first() {
        l.points.pop();
        l.params.pop();
        l.p3.pop();
    }
}

/// Recomputes the 3D images of the points that moved (marked NaN) with `sampler`.
pub(crate) fn fill_positions(l: &mut RawLoop, sampler: &Sampler<'_>) {
    for (p, p3) in l.points.iter().zip(&mut l.p3) {
        if p3.is_nan() {
            *p3 = sampler.point(*p);
        }
    }
}
