//! The loop rules that need the curves' geometry (D6): a loop that crosses itself is an error; a
//! loop that encloses no area (zero length, or all on one line) or lies entirely outside the
//! active range is a warning. Both are exact tests on the rational Bézier
//! pieces of the curves ([`crate::bezier`]): no flattening to a tolerance, no triangulation.
//!
//! **Self-crossing.** A loop's pieces (zero-length ones dropped; each split until its control
//! polygon turns by less than π, so that no piece crosses itself; at least three per loop) go
//! into a bounding-box hierarchy that is walked pairwise ([`Tree`]): `O(n log n + k)` for `n`
//! pieces and `k` pairs of overlapping boxes (a loop of 10⁶ short segments has `k ≈ 2n`). Each
//! candidate pair is decided by recursive halving: boxes apart, or one piece flat to
//! floating-point resolution with the other's control points all on one side of its chord's line,
//! no crossing; both pieces flat, the exact segment test on their chords. Halves are
//! reparametrised to equal end weights ([`Piece::halves`]), so a weight of 10⁹ beside 1 does not
//! make halving crawl. A loop's pairs may be halved at most [`PAIR_WORK`] times (plus
//! [`PAIR_WORK_PER_PIECE`] per piece); pairs left then are decided on their chords. Neighbouring pieces share a joint: a meeting within the loop-closure tolerance of D6
//! (10⁻⁶ of the range's diagonal) of the joint is the joint itself, but a neighbour that doubles
//! back along the other crosses it.
//!
//! **Outside the range.** A loop lies outside the active range when no piece meets the range
//! (box tests, halving where a box straddles the range's boundary) and the range's centre is not
//! inside the loop (the parity of crossings of a ray, halving where a box straddles the ray).

use glam::{DVec2, DVec3};

use super::{Validator, LOOP_CLOSURE_TOLERANCE};
use crate::attr::Part;
use crate::bezier::{self, Piece};
use crate::error::{ValidationError, ValidationErrorKind as K, Warning, WarningKind};
use crate::geom::{doubles_back, segments_meet};
use crate::model::{Interval, Patch, TrimLoop};

/// Deepest halving of a piece (2⁻⁶⁴ of its parameter range is below floating-point resolution).
const MAX_DEPTH: u32 = 64;
/// Deepest halving to make a piece's control polygon turn by less than π.
const MAX_SIMPLE_DEPTH: u32 = 12;
/// Pairs of pieces one loop's self-crossing test may halve: this many, plus
/// [`PAIR_WORK_PER_PIECE`] per piece. Beyond it the pairs left are decided on their chords, as
/// at [`MAX_DEPTH`] (two pieces running along each other at a tiny angle halve a pair per
/// level for every pair of neighbouring boxes; 2.3 million for a RIB find before balancing).
const PAIR_WORK: usize = 1 << 16;
/// See [`PAIR_WORK`].
const PAIR_WORK_PER_PIECE: usize = 64;

/// What the tests of one loop need to know.
struct Ctx {
    /// Flatness to floating-point resolution at the loop's coordinates.
    eps: f64,
    /// The D6 loop-closure tolerance: meetings this close to a joint are the joint.
    joint_tol: f64,
    /// Pair halvings left ([`PAIR_WORK`]).
    work: std::cell::Cell<usize>,
}

impl Ctx {
    fn new(pieces: &[Piece], joint_tol: f64) -> Ctx {
        let work = PAIR_WORK + PAIR_WORK_PER_PIECE * pieces.len();
        Ctx { eps: resolution(pieces), joint_tol, work: std::cell::Cell::new(work) }
    }

    /// Takes one pair halving from the budget; `false` when it is spent.
    fn take(&self) -> bool {
        let w = self.work.get();
        self.work.set(w.saturating_sub(1));
        w > 0
    }
}

impl Validator {
    /// The loop rules of an otherwise valid patch: errors (a loop crossing itself), or else the
    /// warnings (loops that enclose no area, loops entirely outside the active range).
    pub(super) fn loop_rules(&mut self, patch: &Patch) -> (Vec<ValidationError>, Vec<Warning>) {
        let group = Part::Trim.group_name(self.naming);
        let s = patch.surface();
        let joint_tol = LOOP_CLOSURE_TOLERANCE * s.range_diagonal();
        let pieces: Vec<Vec<Piece>> = patch.loops().iter().map(loop_pieces).collect();
        let mut errors = Vec::new();
        let mut degenerate = vec![None; pieces.len()];
        for (lp, ps) in pieces.iter().enumerate() {
            degenerate[lp] = there_and_back(ps);
            if degenerate[lp].is_some() {
                continue;
            }
            let ctx = Ctx::new(ps, joint_tol);
            if let Some(at) = self_crossing(&at_least_three(ps.clone()), &ctx) {
                let kind = K::SelfIntersection { lp, at: (at.x, at.y) };
                errors.push(ValidationError::new(group, None, kind));
            } else if collinear(ps) {
                degenerate[lp] = Some(false);
            }
        }
        if !errors.is_empty() {
            return (errors, Vec::new());
        }
        let mut warnings = Vec::new();
        for (lp, (ps, l)) in pieces.iter().zip(patch.loops()).enumerate() {
            let ctx = Ctx::new(ps, joint_tol);
            let kind = if let Some(zero_length) = degenerate[lp] {
                WarningKind::DegenerateLoop { lp, zero_length }
            } else if outside_range(ps, l, s.u_range(), s.v_range(), &ctx) {
                WarningKind::LoopOutsideRange { lp }
            } else {
                continue;
            };
            warnings.push(Warning::new(group, None, kind));
        }
        (Vec::new(), warnings)
    }
}

/// A loop that encloses no area by its points alone: `Some(true)` when it has zero length (no
/// piece of non-zero length), `Some(false)` when it runs from one point to another and straight
/// back (two pieces with the same two end points and no other control points). Such a loop
/// trims nothing; it is a warning, not a self-crossing.
fn there_and_back(pieces: &[Piece]) -> Option<bool> {
    match pieces {
        [] => Some(true),
        [a, b] => {
            let ends = [a.first(), a.last()];
            let only_ends =
                |p: &Piece| p.pts.iter().all(|&q| ends.contains(&DVec2::new(q.x / q.z, q.y / q.z)));
            (b.first() == ends[1] && b.last() == ends[0] && only_ends(a) && only_ends(b))
                .then_some(false)
        }
        _ => None,
    }
}

/// Whether every control point lies on one line, up to rounding (then so does the loop: it
/// encloses no area).
fn collinear(pieces: &[Piece]) -> bool {
    let pts: Vec<DVec2> = pieces
        .iter()
        .flat_map(|p| p.pts.iter().map(|&q| DVec2::new(q.x / q.z, q.y / q.z)))
        .collect();
    let Some(&a) = pts.first() else { return true };
    let far = |from: DVec2| {
        pts.iter().copied().fold(from, |m, p| {
            if p.distance_squared(from) > m.distance_squared(from) {
                p
            } else {
                m
            }
        })
    };
    let b = far(a);
    let c = far(b);
    let e = b - c;
    // |cross| of a point on the line c-b is a rounding error of its terms' size.
    pts.iter().all(|&p| {
        e.perp_dot(p - c).abs()
            <= 8.0 * f64::EPSILON * e.length() * (p - c).length().max(e.length())
    })
}

/// Flatness to floating-point resolution: a few ulps of the largest coordinate.
fn resolution(pieces: &[Piece]) -> f64 {
    let m = pieces.iter().map(|p| p.lo.abs().max(p.hi.abs()).max_element()).fold(0.0, f64::max);
    64.0 * f64::EPSILON * m.max(f64::MIN_POSITIVE)
}

/// The loop's pieces in order: zero-length ones dropped, each split until its control polygon
/// turns by less than π (see the module docs).
fn loop_pieces(l: &TrimLoop) -> Vec<Piece> {
    fn simple(p: Piece, depth: u32, out: &mut Vec<Piece>) {
        if depth < MAX_SIMPLE_DEPTH && p.polygon_turning() >= std::f64::consts::PI * 0.999 {
            let (a, b) = p.halves();
            simple(a, depth + 1, out);
            simple(b, depth + 1, out);
        } else {
            out.push(p);
        }
    }
    let mut out = Vec::new();
    for c in l.curves() {
        for p in bezier::pieces(c) {
            if !p.is_point() {
                simple(p.balanced(), 0, &mut out);
            }
        }
    }
    out
}

/// The pieces split (the longest first) until there are at least three, so that every pair of
/// neighbours shares exactly one joint.
fn at_least_three(mut pieces: Vec<Piece>) -> Vec<Piece> {
    while !pieces.is_empty() && pieces.len() < 3 {
        let (i, _) = pieces
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p.hi - p.lo).length()))
            .fold((0, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        let (a, b) = pieces[i].halves();
        pieces.splice(i..=i, [a, b]);
    }
    pieces
}

/// Where the loop (its pieces in order) crosses itself, if it does.
fn self_crossing(pieces: &[Piece], ctx: &Ctx) -> Option<DVec2> {
    let tree = Tree::new(pieces);
    tree.root.and_then(|r| tree.within(r, ctx))
}

/// Whether pieces `i` and `j` (indices around the loop) cross.
fn pair_crossing(pieces: &[Piece], i: usize, j: usize, ctx: &Ctx) -> Option<DVec2> {
    let n = pieces.len();
    // Neighbours, ordered so that the joint is the first's end and the second's start.
    let (a, b, neighbours) = if (i + 1) % n == j {
        (i, j, true)
    } else if (j + 1) % n == i {
        (j, i, true)
    } else {
        (i, j, false)
    };
    let joint = neighbours.then(|| pieces[a].last().midpoint(pieces[b].first()));
    crossing(&pieces[a], &pieces[b], joint, ctx, 0)
}

/// A bounding-box hierarchy over a loop's pieces (split at the middle of the longer axis of the
/// boxes' centres), walked pairwise: subtrees whose boxes are apart are never compared, so the
/// work is `O(n log n + k)` for `k` pairs of pieces whose boxes overlap, in both directions
/// (a comb of long teeth, whose boxes all overlap in u, costs no more than a circle).
struct Tree<'a> {
    pieces: &'a [Piece],
    order: Vec<usize>,
    nodes: Vec<Node>,
    root: Option<usize>,
}

/// A node: its box and its pieces `order[start..end]`, with children unless it is a leaf.
struct Node {
    lo: DVec2,
    hi: DVec2,
    start: usize,
    end: usize,
    children: Option<(usize, usize)>,
}

/// Pieces per leaf.
const LEAF: usize = 4;

impl<'a> Tree<'a> {
    fn new(pieces: &'a [Piece]) -> Tree<'a> {
        let mut t =
            Tree { pieces, order: (0..pieces.len()).collect(), nodes: Vec::new(), root: None };
        if !pieces.is_empty() {
            t.root = Some(t.build(0, pieces.len()));
        }
        t
    }

    fn build(&mut self, start: usize, end: usize) -> usize {
        let ps = self.pieces;
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        let (mut clo, mut chi) = (lo, hi);
        for &i in &self.order[start..end] {
            lo = lo.min(ps[i].lo);
            hi = hi.max(ps[i].hi);
            let c = ps[i].lo + ps[i].hi;
            clo = clo.min(c);
            chi = chi.max(c);
        }
        let children = (end - start > LEAF).then(|| {
            // Split at the middle of the centres' extent along its longer axis (a partition, no
            // sort); a split that leaves one side with under an eighth splits by count instead,
            // so the depth stays logarithmic.
            let axis = usize::from(chi.y - clo.y > chi.x - clo.x);
            let cut = 0.5 * (clo[axis] + chi[axis]);
            let mut mid = start;
            for k in start..end {
                let i = self.order[k];
                if (ps[i].lo + ps[i].hi)[axis] < cut {
                    self.order.swap(mid, k);
                    mid += 1;
                }
            }
            // (At least one each side: 5 to 7 pieces with one box centre, a loop running back
            // and forth along a line, recursed without end, a stack overflow.)
            if (mid - start).min(end - mid) < ((end - start) / 8).max(1) {
                mid = start + (end - start) / 2;
            }
            (self.build(start, mid), self.build(mid, end))
        });
        self.nodes.push(Node { lo, hi, start, end, children });
        self.nodes.len() - 1
    }

    /// A crossing among the pieces of node `n`.
    fn within(&self, n: usize, ctx: &Ctx) -> Option<DVec2> {
        let node = &self.nodes[n];
        match node.children {
            Some((l, r)) => self
                .within(l, ctx)
                .or_else(|| self.within(r, ctx))
                .or_else(|| self.between(l, r, ctx)),
            None => {
                let idx = &self.order[node.start..node.end];
                for (k, &i) in idx.iter().enumerate() {
                    for &j in &idx[k + 1..] {
                        if let Some(p) = self.pair(i, j, ctx) {
                            return Some(p);
                        }
                    }
                }
                None
            }
        }
    }

    /// A crossing between a piece of node `a` and one of node `b`.
    fn between(&self, a: usize, b: usize, ctx: &Ctx) -> Option<DVec2> {
        let (na, nb) = (&self.nodes[a], &self.nodes[b]);
        if na.hi.x < nb.lo.x || nb.hi.x < na.lo.x || na.hi.y < nb.lo.y || nb.hi.y < na.lo.y {
            return None;
        }
        let split_a = match (na.children, nb.children) {
            (None, None) => {
                for &i in &self.order[na.start..na.end] {
                    for &j in &self.order[nb.start..nb.end] {
                        if let Some(p) = self.pair(i, j, ctx) {
                            return Some(p);
                        }
                    }
                }
                return None;
            }
            (Some(_), None) => true,
            (None, Some(_)) => false,
            // Split the node with more pieces.
            (Some(_), Some(_)) => na.end - na.start >= nb.end - nb.start,
        };
        match (split_a, na.children, nb.children) {
            (true, Some((l, r)), _) => self.between(l, b, ctx).or_else(|| self.between(r, b, ctx)),
            (false, _, Some((l, r))) => self.between(a, l, ctx).or_else(|| self.between(a, r, ctx)),
            _ => None,
        }
    }

    fn pair(&self, i: usize, j: usize, ctx: &Ctx) -> Option<DVec2> {
        let (p, q) = (&self.pieces[i], &self.pieces[j]);
        if !p.boxes_meet(q) {
            return None;
        }
        pair_crossing(self.pieces, i, j, ctx)
    }
}

/// Whether two pieces cross (see the module docs); `joint` is where `a` ends and `b` starts
/// when they are neighbours.
fn crossing(a: &Piece, b: &Piece, joint: Option<DVec2>, ctx: &Ctx, depth: u32) -> Option<DVec2> {
    if !a.boxes_meet(b) {
        return None;
    }
    if let Some(j) = joint {
        if within(a, j, ctx.joint_tol) && within(b, j, ctx.joint_tol) {
            return None;
        }
    }
    // Segments (two control points) are their own chords.
    let (fa, fb) = (a.pts.len() == 2 || a.is_flat(ctx.eps), b.pts.len() == 2 || b.is_flat(ctx.eps));
    // A flat piece is not halved, so its box stays as large as its chord's: test the other
    // piece's hull against the chord's line, or every part of it inside that box would be
    // halved to flatness (2^20 pairs for an arc beside a long diagonal line).
    if (fa && beside(b, a, ctx.eps)) || (fb && beside(a, b, ctx.eps)) {
        return None;
    }
    if (fa && fb) || depth >= MAX_DEPTH || !ctx.take() {
        return chord_crossing(a, b, joint, ctx);
    }
    // Both are halved, a flat one too: kept whole, a long diagonal chord's box would hold
    // every half of the other piece down to its flatness (10^7 halves for a cubic beside a
    // straight span 6e7 long; issue #18's collapsed cubic spans).
    let (ha, hb) = (a.halves(), b.halves());
    let (ha, hb) = ([ha.0, ha.1], [hb.0, hb.1]);
    for (ia, x) in ha.iter().enumerate() {
        for (ib, y) in hb.iter().enumerate() {
            // The joint stays with a's last part and b's first part.
            let j = joint.filter(|_| ia + 1 == ha.len() && ib == 0);
            if let Some(p) = crossing(x, y, j, ctx, depth + 1) {
                return Some(p);
            }
        }
    }
    None
}

/// Whether every control point of `p` lies more than `eps` to one side of the line through the
/// chord of the flat piece `flat` (so `p`, in their convex hull, cannot meet it).
fn beside(p: &Piece, flat: &Piece, eps: f64) -> bool {
    let (a, b) = (flat.first(), flat.last());
    let d = b - a;
    let len = d.length();
    if !(len > 0.0) {
        return false;
    }
    let side = |q: &DVec3| d.perp_dot(DVec2::new(q.x / q.z, q.y / q.z) - a) / len;
    p.pts.iter().all(|q| side(q) > eps) || p.pts.iter().all(|q| side(q) < -eps)
}

/// Whether the piece's box lies within `tol` of `j`.
fn within(p: &Piece, j: DVec2, tol: f64) -> bool {
    (p.lo - j).abs().max_element() <= tol && (p.hi - j).abs().max_element() <= tol
}

/// The exact test on the chords of two flat pieces.
fn chord_crossing(a: &Piece, b: &Piece, joint: Option<DVec2>, ctx: &Ctx) -> Option<DVec2> {
    let (a0, a1, b0, b1) = (a.first(), a.last(), b.first(), b.last());
    let Some(j) = joint else { return segments_meet(a0, a1, b0, b1) };
    let p = if a1 == b0 { doubles_back(a1, a0, b1)? } else { segments_meet(a0, a1, b0, b1)? };
    (p.distance(j) > ctx.joint_tol).then_some(p)
}

/// Whether the loop lies entirely outside the active range `u × v` without enclosing it.
fn outside_range(pieces: &[Piece], l: &TrimLoop, u: Interval, v: Interval, ctx: &Ctx) -> bool {
    let inside = |p: DVec2| u.contains(p.x) && v.contains(p.y);
    if pieces.is_empty() {
        // A loop of zero length: a point.
        return l.curves().first().is_none_or(|c| !inside(c.point(c.range().min)));
    }
    let (rlo, rhi) = (DVec2::new(u.min, v.min), DVec2::new(u.max, v.max));
    let apart = |p: &Piece| p.hi.x < rlo.x || p.lo.x > rhi.x || p.hi.y < rlo.y || p.lo.y > rhi.y;
    if pieces.iter().all(apart) {
        return true;
    }
    if pieces.iter().any(|p| meets_range(p, rlo, rhi, ctx, 0)) {
        return false;
    }
    let centre = DVec2::new(u.mid(), v.mid());
    !pieces.iter().fold(false, |odd, p| odd ^ ray_parity(p, centre, ctx, 0))
}

/// Whether the piece meets the closed rectangle `lo..hi`.
fn meets_range(p: &Piece, lo: DVec2, hi: DVec2, ctx: &Ctx, depth: u32) -> bool {
    let inside = |q: DVec2| q.cmpge(lo).all() && q.cmple(hi).all();
    if p.hi.x < lo.x || p.lo.x > hi.x || p.hi.y < lo.y || p.lo.y > hi.y {
        return false;
    }
    if (inside(p.lo) && inside(p.hi)) || inside(p.first()) || inside(p.last()) {
        return true;
    }
    if p.is_flat(ctx.eps) || depth >= MAX_DEPTH {
        let (a, b) = (p.first(), p.last());
        let c = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
        return (0..4).any(|k| segments_meet(a, b, c[k], c[(k + 1) % 4]).is_some());
    }
    let (l, r) = p.halves();
    meets_range(&l, lo, hi, ctx, depth + 1) || meets_range(&r, lo, hi, ctx, depth + 1)
}

/// The parity of the crossings of the piece with the ray from `c` towards +u (half-open in v:
/// a point counts as above when `v >= c.y`).
fn ray_parity(p: &Piece, c: DVec2, ctx: &Ctx, depth: u32) -> bool {
    let above = |q: DVec2| q.y >= c.y;
    if p.hi.x < c.x || p.hi.y < c.y || p.lo.y > c.y {
        // Left of the ray, or entirely below or above its line.
        return false;
    }
    if p.lo.x > c.x {
        return above(p.first()) != above(p.last());
    }
    if p.is_flat(ctx.eps) || depth >= MAX_DEPTH {
        let (a, b) = (p.first(), p.last());
        if above(a) == above(b) {
            return false;
        }
        let x = a.x + (b.x - a.x) * (c.y - a.y) / (b.y - a.y);
        return x > c.x;
    }
    let (l, r) = p.halves();
    ray_parity(&l, c, ctx, depth + 1) ^ ray_parity(&r, c, ctx, depth + 1)
}
