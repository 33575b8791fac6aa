//! The constrained Delaunay triangulation (spade) of the active range with the flattened loops as
//! constraints, and the classification of its faces by [`TrimRegion::contains`].
//!
//! The CDT lives in a *scaled* parameter plane `((u - u0) su, (v - v0) sv)`, where `su`, `sv` are
//! the mean lengths of `dS/du`, `dS/dv` over the range: Delaunay triangles there are close to
//! well-shaped in 3D even when the parameterisation is stretched. Triangles stay
//! counter-clockwise because both scale factors are positive.
//!
//! Constraints: the range sides (flattened), then every loop segment clipped to the range.
//! Loops may cross each other and may touch or cross the range sides; they are inserted with
//! spade's `add_constraint_and_split`, which splits at crossings instead of panicking.
//!
//! Classification: every face is classified at its centroid with [`TrimRegion::contains`] (the
//! crate's single rule); faces never straddle a constraint, so the centroid decides the face.

use glam::DVec2;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, HasPosition, Point2, Triangulation};

use crate::trim::TrimRegion;

/// A CDT vertex: its position in the scaled plane and its exact uv.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrimVertex {
    pub pos: Point2<f64>,
    pub uv: DVec2,
}

impl HasPosition for TrimVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

pub(crate) type Cdt = ConstrainedDelaunayTriangulation<TrimVertex>;

/// The affine map between uv and the CDT's scaled plane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scaling {
    pub origin: DVec2,
    pub scale: DVec2,
}

impl Scaling {
    pub fn to_plane(&self, uv: DVec2) -> Point2<f64> {
        let p = (uv - self.origin) * self.scale;
        Point2::new(p.x, p.y)
    }
    pub fn to_uv(&self, p: Point2<f64>) -> DVec2 {
        self.origin + DVec2::new(p.x, p.y) / self.scale
    }
    pub fn vertex(&self, uv: DVec2) -> TrimVertex {
        TrimVertex { pos: self.to_plane(uv), uv }
    }
}

/// The CDT plus what tessellation needs to know about it.
pub(crate) struct TrimCdt {
    pub cdt: Cdt,
    pub scaling: Scaling,
}

impl TrimCdt {
    /// A new empty CDT with the given scaling.
    pub fn new(scaling: Scaling) -> Self {
        TrimCdt { cdt: Cdt::new(), scaling }
    }

    /// Inserts a vertex at `uv` (an existing vertex at the same position is reused).
    pub fn insert(&mut self, uv: DVec2) -> Option<FixedVertexHandle> {
        self.cdt.insert(self.scaling.vertex(uv)).ok()
    }

    /// Adds the constraint `a -> b`, splitting it (and whatever it crosses) at crossings.
    pub fn constrain(&mut self, a: FixedVertexHandle, b: FixedVertexHandle) {
        if a == b {
            return;
        }
        let s = self.scaling;
        self.cdt.add_constraint_and_split(a, b, |p| TrimVertex { pos: p, uv: s.to_uv(p) });
    }

    /// Inserts the closed chain of range-side points (counter-clockwise, corners included).
    pub fn add_range_boundary(&mut self, chain: &[DVec2]) {
        let handles: Vec<Option<FixedVertexHandle>> = chain.iter().map(|&p| self.insert(p)).collect();
        let n = handles.len();
        for i in 0..n {
            if let (Some(a), Some(b)) = (handles[i], handles[(i + 1) % n]) {
                self.constrain(a, b);
            }
        }
    }

    /// Inserts an open polyline as constraints (its points must lie in the range).
    pub fn add_polyline(&mut self, pts: &[DVec2]) {
        let mut prev = None;
        for &p in pts {
            let h = self.insert(p);
            if let (Some(a), Some(b)) = (prev, h) {
                self.constrain(a, b);
            }
            prev = h;
        }
    }

    /// Inserts every loop of `region` clipped to the active range as constraints.
    pub fn add_loops(&mut self, region: &TrimRegion) {
        let (ur, vr) = region.range();
        let lo = DVec2::new(ur.min, vr.min);
        let hi = DVec2::new(ur.max, vr.max);
        for l in region.loops() {
            let n = l.points.len();
            if n < 2 {
                continue;
            }
            let mut prev: Option<(DVec2, FixedVertexHandle)> = None;
            for i in 0..n {
                let (a, b) = (l.points[i], l.points[(i + 1) % n]);
                let Some((ca, cb)) = clip_segment(a, b, lo, hi) else {
                    prev = None;
                    continue;
                };
                let ha = match prev {
                    Some((p, h)) if p == ca => Some(h),
                    _ => self.insert(ca),
                };
                let hb = self.insert(cb);
                if let (Some(ha), Some(hb)) = (ha, hb) {
                    self.constrain(ha, hb);
                }
                prev = hb.map(|h| (cb, h));
            }
        }
    }

    /// Labels every face (by spade's face index): `Some(true)` kept, `Some(false)` removed,
    /// `None` for the outer face.
    ///
    /// Every inner face is classified on its own, at its centroid, with
    /// [`TrimRegion::contains`] (the crate's single rule). Faces never straddle a constraint, so
    /// the centroid decides the whole face; classifying each face (rather than one point per
    /// region of faces connected across non-constraint edges) stays right even where clipping a
    /// loop to the range leaves a region open.
    pub fn classify(&self, region: &TrimRegion) -> Vec<Option<bool>> {
        let mut labels = vec![None; self.cdt.num_all_faces()];
        for face in self.cdt.inner_faces() {
            let [a, b, c] = face.vertices().map(|v| v.data().uv);
            labels[face.fix().index()] = Some(region.contains((a + b + c) / 3.0));
        }
        labels
    }
}

/// Clips the segment `a b` to the closed box `[lo, hi]` (Liang-Barsky). End points moved onto
/// the box are snapped exactly onto its side.
pub(crate) fn clip_segment(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut s0 = None; // side snapped at t0: (axis, value)
    let mut s1 = None;
    for (axis, p, q) in [
        (0usize, -d.x, a.x - lo.x),
        (0, d.x, hi.x - a.x),
        (1, -d.y, a.y - lo.y),
        (1, d.y, hi.y - a.y),
    ] {
        let side = if axis == 0 { if p < 0.0 { lo.x } else { hi.x } } else if p < 0.0 { lo.y } else { hi.y };
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return None;
                }
                if r > t0 {
                    t0 = r;
                    s0 = Some((axis, side));
                }
            } else {
                if r < t0 {
                    return None;
                }
                if r < t1 {
                    t1 = r;
                    s1 = Some((axis, side));
                }
            }
        }
    }
    let snap = |t: f64, s: Option<(usize, f64)>, end: DVec2| {
        let mut p = if t == 0.0 { a } else if t == 1.0 { end } else { a + d * t };
        if let Some((axis, v)) = s {
            if axis == 0 {
                p.x = v;
            } else {
                p.y = v;
            }
        }
        p.clamp(lo, hi)
    };
    let ca = snap(t0, s0, b);
    let cb = snap(t1, s1, b);
    if ca == cb {
        return None;
    }
    Some((ca, cb))
}

/// The scaling of the CDT plane for a surface: mean `|dS/du|`, `|dS/dv|` on a 5x5 grid.
pub(crate) fn scaling_for(surface: &crate::Surface) -> Scaling {
    let (ur, vr) = (surface.u_range(), surface.v_range());
    let (mut su, mut sv) = (0.0, 0.0);
    const N: usize = 5;
    for i in 0..N {
        for j in 0..N {
            let u = ur.lerp((i as f64 + 0.5) / N as f64);
            let v = vr.lerp((j as f64 + 0.5) / N as f64);
            let p = surface.evaluate_unchecked(u, v);
            su += p.du.length();
            sv += p.dv.length();
        }
    }
    let (lu, lv) = (ur.length(), vr.length());
    let mut scale = DVec2::new(su / (N * N) as f64, sv / (N * N) as f64);
    // Degenerate or non-finite: fall back to a plane where the range is a unit-ish square.
    if !(scale.x > 0.0 && scale.x.is_finite() && scale.y > 0.0 && scale.y.is_finite()) {
        scale = DVec2::new(1.0 / lu, 1.0 / lv);
    }
    // Keep the ratio bounded so a nearly collapsed direction does not flatten the plane.
    let ratio_limit = 1e3;
    let (a, b) = (scale.x * lu, scale.y * lv);
    if a > b * ratio_limit {
        scale.y = a / ratio_limit / lv;
    } else if b > a * ratio_limit {
        scale.x = b / ratio_limit / lu;
    }
    // Normalise so the range spans about 1 in its larger dimension (spade's limits are huge,
    // this only keeps numbers tidy).
    let m = (scale.x * lu).max(scale.y * lv);
    Scaling { origin: DVec2::new(ur.min, vr.min), scale: scale / m }
}

/// Whether any part of the range is kept (for [`TrimRegion::is_empty`]).
pub(crate) fn any_kept_area(region: &TrimRegion) -> bool {
    let (ur, vr) = region.range();
    let s = Scaling {
        origin: DVec2::new(ur.min, vr.min),
        scale: DVec2::new(1.0 / ur.length(), 1.0 / vr.length()),
    };
    let mut t = TrimCdt::new(s);
    t.add_range_boundary(&[
        DVec2::new(ur.min, vr.min),
        DVec2::new(ur.max, vr.min),
        DVec2::new(ur.max, vr.max),
        DVec2::new(ur.min, vr.max),
    ]);
    t.add_loops(region);
    t.classify(region).iter().any(|k| *k == Some(true))
}
