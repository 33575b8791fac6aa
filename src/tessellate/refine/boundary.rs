//! Splitting boundary (constraint) edges during refinement, on their trim curve.
//!
//! A loop edge (a segment of a flattened loop inside the range) remembers the curve and the
//! parameter interval `[t0, t1]` it came from ([`LoopEdge`], keyed by its end points' uv, so
//! the record survives anything that renumbers vertices). Splitting it inserts `C(t_mid)`,
//! `t_mid = (t0 + t1) / 2`, so the mesh boundary converges to the true trim. Range sides and
//! crease lines are straight in uv: they are split at their uv midpoint, exactly on the line; so
//! are the loop pieces that are no loop edge (cut by a range side, or at a crossing of two loops:
//! an end is not on the curve, and the region's polygon has the straight piece), except on a
//! prescribed boundary.
//!
//! How the CDT is changed (spade): when the new point lies exactly on the edge, spade's insertion
//! splits the constraint itself. Otherwise the point must lie inside one of the two faces beside
//! the edge (located with spade's exact predicates): it is inserted there, the two halves `a m`,
//! `m b` (edges of that face's fan) become constraints, and the old chord `a b` is released
//! (spade then flips it if it is no longer Delaunay). Every face this changes is incident to the
//! new vertex, so relabelling its fan with [`TrimRegion::contains`] keeps the kept/removed
//! labels right on either side of the new boundary; the same point is inserted into the region's
//! polyline first, so the region and the mesh boundary stay the same. A split point anywhere
//! else (beyond the faces beside the edge: another vertex is closer to the edge than the curve's
//! bulge) is not taken; the triangle falls back to its centroid.

use crate::fmath;
use std::collections::HashMap;

use glam::DVec2;
use spade::handles::FixedVertexHandle;
use spade::{PositionInTriangulation, Triangulation};

use super::{BuildFast, Insert, Refiner};
use crate::model::Patch;
use crate::tessellate::prescribed::{flat_curve_index, BoundarySplit};
use crate::trim::{dist_to_segment2, dist_to_segment3, surface_point, CurveParam, TrimRegion};

/// Where a loop edge lies on its trim curve.
#[derive(Clone, Copy, Debug)]
pub(super) struct LoopEdge {
    /// The loop's index in the region (= in the patch).
    pub lp: usize,
    /// The curve's index within the loop.
    pub curve: usize,
    /// The parameter interval, in the loop's direction.
    pub t0: f64,
    pub t1: f64,
    /// The uv of the end at `t0`.
    pub start: DVec2,
    /// Whether the trim criteria are known to hold (the pre-pass flattened it to the target);
    /// otherwise refinement measures them.
    pub checked: bool,
    /// Trim error measured at `t_mid` (and, once the full check runs, at the quarter points).
    pub err: Option<f64>,
    pub err_full: Option<f64>,
}

/// An undirected edge by its end points' uv bits.
pub(super) type UvKey = [u64; 4];

pub(super) fn uv_key(a: DVec2, b: DVec2) -> UvKey {
    let (ka, kb) = ([a.x.to_bits(), a.y.to_bits()], [b.x.to_bits(), b.y.to_bits()]);
    let (p, q) = if ka <= kb { (ka, kb) } else { (kb, ka) };
    [p[0], p[1], q[0], q[1]]
}

/// The loop edges of `region` inside the active range (clipped pieces and pieces split at loop
/// crossings are not loop edges: their ends are not on the curve).
pub(super) fn loop_edges(
    region: &TrimRegion,
    patch: &Patch,
    checked: bool,
) -> HashMap<UvKey, LoopEdge, BuildFast> {
    let mut map = HashMap::default();
    for (lp, l) in region.loops().iter().enumerate() {
        let n = l.points.len();
        let Some(ploop) = patch.loops().get(l.index) else { continue };
        let curves = ploop.curves();
        if n < 2 || l.thin {
            continue;
        }
        for k in 0..n {
            let (a, b) = (l.points[k], l.points[(k + 1) % n]);
            if !region.in_range(a) || !region.in_range(b) {
                continue;
            }
            let c = l.params[k].curve;
            let Some(curve) = curves.get(c) else { continue };
            let next = (k + 1) % n;
            let t1 = if next != 0 && l.params[next].curve == c {
                l.params[next].t
            } else {
                curve.range().max
            };
            let t0 = l.params[k].t;
            if t1 > t0 {
                let le =
                    LoopEdge { lp, curve: c, t0, t1, start: a, checked, err: None, err_full: None };
                map.insert(uv_key(a, b), le);
            }
        }
    }
    map
}

/// Where to split a constraint edge.
#[derive(Clone, Copy, Debug)]
pub(super) struct SplitPoint {
    pub uv: DVec2,
    /// The loop edge and the curve parameter of `uv`, for a split on a trim curve.
    pub on_curve: Option<(LoopEdge, f64)>,
}

impl Refiner<'_> {
    fn uv(&self, v: u32) -> DVec2 {
        self.t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).data().uv
    }

    /// The loop-edge records, built on first use.
    pub(super) fn loop_edges_mut(&mut self) -> &mut HashMap<UvKey, LoopEdge, BuildFast> {
        if self.loop_edges.is_none() {
            self.loop_edges = Some(loop_edges(&self.region, self.patch, self.trim_checked));
        }
        self.loop_edges.get_or_insert_with(HashMap::default)
    }

    /// Whether `a b` lies along one side of the active range.
    fn along_range_side(&self, a: DVec2, b: DVec2) -> bool {
        let (ur, vr) = self.region.range();
        (a.x == b.x && (a.x == ur.min || a.x == ur.max))
            || (a.y == b.y && (a.y == vr.min || a.y == vr.max))
    }

    /// Where the constraint edge between uv points `a` and `b` is split, if it can be.
    pub(super) fn split_point(&mut self, a: DVec2, b: DVec2) -> Option<SplitPoint> {
        let axis = a.x == b.x || a.y == b.y;
        let snap = |mut p: DVec2| {
            if a.x == b.x {
                p.x = a.x;
            }
            if a.y == b.y {
                p.y = a.y;
            }
            p
        };
        if !self.along_range_side(a, b) {
            let patch = self.patch;
            if let Some(le) = self.loop_edges_mut().get(&uv_key(a, b)).copied() {
                let t = 0.5 * (le.t0 + le.t1);
                let curve = &patch.loops()[self.region.loops()[le.lp].index].curves()[le.curve];
                let mut uv = curve.point(t);
                // A straight loop edge along an axis: keep the shared coordinate exact (the
                // curve's rational evaluation rounds), so the split stays on the line.
                if axis && dist_to_segment2(uv, a, b) <= 1e-12 * a.distance(b) {
                    uv = snap(uv);
                }
                if uv.is_finite()
                    && self.region.in_range(uv)
                    && uv != a
                    && uv != b
                    && t > le.t0
                    && t < le.t1
                {
                    return Some(SplitPoint { uv, on_curve: Some((le, t)) });
                }
                return None;
            }
        }
        // A range side or crease line, or a loop piece that is no loop edge (cut by a range side
        // or at a crossing of two loops: an end is not on the curve), is straight in the region:
        // its uv midpoint (left alone on a prescribed boundary, whose points are the welder's).
        if axis || self.prescribed.is_none() {
            let m = snap(a.lerp(b, 0.5));
            if m != a && m != b {
                return Some(SplitPoint { uv: m, on_curve: None });
            }
        }
        None
    }

    /// The trim error of the loop edge `a b` (vertex indices) when refinement has to measure
    /// it (the pre-pass did not guarantee it): the distance of `S(C(t))` from the 3D chord and
    /// of `C(t)` from the uv chord (scaled to model units), at `t_mid`, or at the quarter
    /// points too when `full`. Zero for other edges.
    pub(super) fn trim_error(&mut self, a: u32, b: u32, full: bool) -> f64 {
        if self.loop_edges.is_none() && self.trim_checked {
            return 0.0;
        }
        let (ua, ub) = (self.uv(a), self.uv(b));
        let (pa, pb) = (self.p3[a as usize], self.p3[b as usize]);
        let key = uv_key(ua, ub);
        let Some(le) = self.loop_edges_mut().get(&key).copied() else { return 0.0 };
        if le.checked {
            return 0.0;
        }
        let cached = if full { le.err_full } else { le.err };
        if let Some(e) = cached {
            return e;
        }
        let curve = &self.patch.loops()[self.region.loops()[le.lp].index].curves()[le.curve];
        let uv_scale = self.target / self.tol_uv;
        let mut err = if full { le.err.unwrap_or(0.0) } else { 0.0 };
        let ss: &[f64] = if full { &[0.5, 0.25, 0.75] } else { &[0.5] };
        for &s in ss {
            let c = curve.point(le.t0 + (le.t1 - le.t0) * s);
            let d3 = dist_to_segment3(self.sampler.point(c), pa, pb);
            let duv = dist_to_segment2(c, ua, ub) * uv_scale;
            err = fmath::max(fmath::max(err, d3), duv);
        }
        if let Some(le) = self.loop_edges_mut().get_mut(&key) {
            if full {
                le.err_full = Some(err);
            } else {
                le.err = Some(err);
            }
        }
        err
    }

    /// The split of a prescribed curve or side at `sp` ([`BoundarySplit`]), if it is one.
    fn prescribed_split(&mut self, sp: &SplitPoint, ua: DVec2, ub: DVec2) -> Option<BoundarySplit> {
        let pr = self.prescribed.clone()?;
        match sp.on_curve {
            Some((le, t)) => {
                let curve =
                    flat_curve_index(self.patch, self.region.loops()[le.lp].index, le.curve);
                pr.curve(curve).map(|_| BoundarySplit::Curve { curve, t })
            }
            // A loop edge along a range side is split at its midpoint, as the side.
            None => {
                self.chord_split(ua, ub, sp.uv).or_else(|| pr.side_split(self.patch, ua, ub, sp.uv))
            }
        }
    }

    /// The split at `m` of the loop edge `a b` of a prescribed curve, at the curve parameter
    /// interpolated along the chord.
    fn chord_split(&mut self, a: DVec2, b: DVec2, m: DVec2) -> Option<BoundarySplit> {
        let pr = self.prescribed.clone()?;
        let le = self.loop_edges_mut().get(&uv_key(a, b)).copied()?;
        let end = if le.start == a { b } else { a };
        let s = le.start.distance(m) / le.start.distance(end);
        let t = le.t0 + (le.t1 - le.t0) * s;
        let curve = flat_curve_index(self.patch, self.region.loops()[le.lp].index, le.curve);
        pr.curve(curve).map(|_| BoundarySplit::Curve { curve, t })
    }

    /// Logs the split of a prescribed curve or side by a point that landed exactly on it (vertex
    /// `h`, inserted as an interior point).
    pub(super) fn log_landed(&mut self, h: FixedVertexHandle) {
        let Some(pr) = self.prescribed.clone() else { return };
        let v = self.t.cdt.vertex(h);
        let mut ends = v.out_edges().filter(|e| e.is_constraint_edge()).map(|e| e.to().data().uv);
        let (Some(a), Some(b), None) = (ends.next(), ends.next(), ends.next()) else { return };
        let m = v.data().uv;
        let split = self.chord_split(a, b, m).or_else(|| pr.side_split(self.patch, a, b, m));
        self.stats.boundary_splits.extend(split);
    }

    /// Splits the constraint edge `a b` (vertex indices), on its trim curve for a loop edge (see
    /// the module docs); relabels and measures the new faces like
    /// [`insert_and_measure`](Refiner::insert_and_measure). Returns whether it was split.
    pub(super) fn split_edge(
        &mut self,
        a: u32,
        b: u32,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], Insert)>,
    ) -> bool {
        let (ha, hb) =
            (FixedVertexHandle::from_index(a as usize), FixedVertexHandle::from_index(b as usize));
        let Some(e) = self.t.cdt.get_edge_from_neighbors(ha, hb) else { return false };
        if !e.is_constraint_edge() {
            return false;
        }
        let (ua, ub) = (self.uv(a), self.uv(b));
        let Some(sp) = self.split_point(ua, ub) else { return false };
        let prescribed = self.prescribed_split(&sp, ua, ub);
        if prescribed.is_some() && self.prescribed.as_ref().is_some_and(|p| p.locked) {
            self.stats.split_refused += 1;
            return false; // a locked prescribed boundary keeps its points
        }
        if !self.split_at(a, b, sp, seen, bad) {
            return false;
        }
        self.stats.boundary_splits.extend(prescribed);
        true
    }

    /// Splits the constraint edge `a b` (vertex indices) at `sp` (see
    /// [`split_edge`](Self::split_edge)). Returns whether it was split.
    pub(super) fn split_at(
        &mut self,
        a: u32,
        b: u32,
        sp: SplitPoint,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], Insert)>,
    ) -> bool {
        let (ha, hb) =
            (FixedVertexHandle::from_index(a as usize), FixedVertexHandle::from_index(b as usize));
        let Some(e) = self.t.cdt.get_edge_from_neighbors(ha, hb) else { return false };
        if !e.is_constraint_edge() {
            return false;
        }
        let ab = e.fix().as_undirected();
        let (ua, ub) = (self.uv(a), self.uv(b));
        let pm = self.t.scaling.to_plane(sp.uv);
        let at = self.t.cdt.locate_with_hint(pm, ha);
        if self.t.close_vertex(sp.uv, &at).is_some() {
            return false; // the edge is as short as the merge distance
        }
        let on_edge = match at {
            PositionInTriangulation::OnEdge(d) => d.as_undirected() == ab,
            PositionInTriangulation::OnFace(f) => {
                let vs = self.t.cdt.face(f).vertices().map(|v| v.fix());
                if !(vs.contains(&ha) && vs.contains(&hb)) {
                    self.stats.split_refused += 1;
                    return false;
                }
                false
            }
            _ => return false,
        };
        // The region first (it decides the labels of the new faces).
        if let Some((le, t)) = sp.on_curve {
            let end = if le.start == ua { ub } else { ua };
            let p3 = surface_point(self.surface, sp.uv);
            let param = CurveParam { curve: le.curve, t };
            if !self.region.insert_loop_point(le.lp, le.start, end, sp.uv, param, p3) {
                return false;
            }
            let map = self.loop_edges_mut();
            map.remove(&uv_key(ua, ub));
            let half = |start: DVec2, t0: f64, t1: f64| LoopEdge {
                start,
                t0,
                t1,
                checked: false,
                err: None,
                err_full: None,
                ..le
            };
            map.insert(uv_key(le.start, sp.uv), half(le.start, le.t0, t));
            map.insert(uv_key(sp.uv, end), half(sp.uv, t, le.t1));
        }
        let before = self.t.cdt.num_vertices();
        let Some(h) = self.t.insert_unchecked(sp.uv, a) else { return false };
        if h.index() < before {
            return false;
        }
        if !on_edge {
            // Inside a face beside the edge: its fan holds `a m` and `m b`.
            self.t.cdt.add_constraint(ha, h);
            self.t.cdt.add_constraint(h, hb);
            if let Some(e) = self.t.cdt.get_edge_from_neighbors(ha, hb) {
                let e = e.fix().as_undirected();
                self.t.cdt.remove_constraint_edge(e);
            }
        }
        self.stats.splits += 1;
        self.fill_points();
        self.kept_face.resize(self.t.cdt.num_all_faces(), false);
        self.label_fan_and_measure(h, seen, bad);
        true
    }
}
