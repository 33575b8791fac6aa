//! The constrained Delaunay triangulation (spade) of the active range with the flattened loops as
//! constraints, and the classification of its faces by [`TrimRegion::contains`].
//!
//! The CDT lives in a *scaled* parameter plane `((u - u0) su, (v - v0) sv)`, where `su`, `sv` are
//! the square roots of the surface's error metric along u and v over the range (see
//! [`scaling_for`]): Delaunay triangles there are close to well-shaped for the tolerance, long
//! along a direction of low curvature (a cylinder's rulings), and close to well-shaped in 3D on
//! a flat or evenly curved surface even when the parameterisation is stretched. Triangles stay
//! counter-clockwise because both scale factors are positive.
//!
//! Construction ([`CdtInput`]): every constraint vertex and edge is gathered first (loop segments
//! clipped to the range, crease lines, the flattened range sides with every point where a loop
//! or crease meets a side merged into them). The range sides and the interior seed points are
//! loaded with spade's `try_bulk_load_cdt`; the loop and crease vertices are then inserted one by
//! one, in order (each located from the previous one), and their edges added as constraints.
//! Why not everything in the bulk load: it inserts points by distance from the centre, so the
//! points of a loop near the range boundary reach the growing hull before the corners do, and the
//! hull's convexity steps make slivers of nearly collinear loop points whose incircle tests (four
//! almost collinear points) all take spade's slow exact path (~9% of a trimmed tessellation).
//! Loops may cross each other; constraints that would cross an earlier one are then added with
//! `add_constraint_and_split`, which splits at crossings instead of panicking.
//!
//! Classification: every face is classified at its centroid with [`TrimRegion::contains`] (the
//! crate's single rule); faces never straddle a constraint, so the centroid decides the face.

use glam::DVec2;
use spade::handles::FixedVertexHandle;
use spade::{
    ConstrainedDelaunayTriangulation, HasPosition, Point2, PositionInTriangulation, Triangulation,
};

use crate::trim::region::Side;
use crate::trim::TrimRegion;

/// A CDT vertex: its position in the scaled plane and its exact uv.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrimVertex {
    pub pos: Point2<f64>,
    pub uv: DVec2,
    /// For a seed point, whether it is kept: seeds lie strictly inside one region (away from
    /// every constraint), so every face they are a corner of has their label. `None` for
    /// constraint and refinement vertices.
    pub kept: Option<bool>,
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
    pub fn to_plane(self, uv: DVec2) -> Point2<f64> {
        let p = (uv - self.origin) * self.scale;
        // spade rejects non-zero magnitudes below 2^-142; such offsets are far below any
        // meaningful resolution of a plane spanning about 1.
        let flush = |x: f64| if x.abs() < 1e-40 { 0.0 } else { x };
        Point2::new(flush(p.x), flush(p.y))
    }
    pub fn to_uv(self, p: Point2<f64>) -> DVec2 {
        self.origin + DVec2::new(p.x, p.y) / self.scale
    }
    pub fn vertex(&self, uv: DVec2) -> TrimVertex {
        TrimVertex { pos: self.to_plane(uv), uv, kept: None }
    }
}

/// The CDT plus what tessellation needs to know about it.
pub(crate) struct TrimCdt {
    pub cdt: Cdt,
    pub scaling: Scaling,
    /// The merge distance in u and v: no vertex is inserted within it of another.
    pub eps: DVec2,
}

impl TrimCdt {
    /// Inserts a vertex at `uv` (an existing vertex at the same position is reused); the
    /// point location walks from `near`, a vertex close to `uv` (spade's default starts from the
    /// last vertex inserted, which refinement's worst-first order puts anywhere).
    ///
    /// A vertex within the merge distance of `uv` (in both u and v) is returned instead of a
    /// new one: the vertices of the face (or edge) `uv` falls in, and the far corners of the
    /// faces beside it (a vertex that close to `uv` is one of those).
    pub fn insert(&mut self, uv: DVec2, near: u32) -> Option<FixedVertexHandle> {
        let v = self.scaling.vertex(uv);
        let hint = ((near as usize) < self.cdt.num_vertices())
            .then(|| FixedVertexHandle::from_index(near as usize));
        let at = match hint {
            Some(h) => self.cdt.locate_with_hint(v.pos, h),
            None => self.cdt.locate(v.pos),
        };
        if let Some(h) = self.close_vertex(uv, &at) {
            return Some(h);
        }
        self.insert_unchecked(uv, near)
    }

    /// [`insert`](Self::insert) without the merge-distance check (the caller made it).
    pub fn insert_unchecked(&mut self, uv: DVec2, near: u32) -> Option<FixedVertexHandle> {
        let v = self.scaling.vertex(uv);
        if (near as usize) < self.cdt.num_vertices() {
            self.cdt.insert_with_hint(v, FixedVertexHandle::from_index(near as usize)).ok()
        } else {
            self.cdt.insert(v).ok()
        }
    }

    /// A vertex near the location `at` of `uv` within the merge distance of it.
    pub fn close_vertex(
        &self,
        uv: DVec2,
        at: &PositionInTriangulation,
    ) -> Option<FixedVertexHandle> {
        let close = |h: FixedVertexHandle| {
            let w = self.cdt.vertex(h).data().uv;
            ((w.x - uv.x).abs() <= self.eps.x && (w.y - uv.y).abs() <= self.eps.y).then_some(h)
        };
        let edges = match *at {
            PositionInTriangulation::OnVertex(h) => return Some(h),
            PositionInTriangulation::OnEdge(e) => {
                let e = self.cdt.directed_edge(e);
                [Some(e), Some(e.rev()), None]
            }
            PositionInTriangulation::OnFace(f) => self.cdt.face(f).adjacent_edges().map(Some),
            _ => return None,
        };
        for e in edges.into_iter().flatten() {
            // The edge's ends, and the far corner of the face across it.
            let far = e.rev().opposite_vertex().map(|v| v.fix());
            for h in [Some(e.from().fix()), Some(e.to().fix()), far].into_iter().flatten() {
                if let Some(h) = close(h) {
                    return Some(h);
                }
            }
        }
        None
    }

    /// Labels every face (by spade's face index): `Some(true)` kept, `Some(false)` removed,
    /// `None` for the outer face.
    ///
    /// Every inner face is classified on its own, at its centroid, with
    /// [`TrimRegion::contains`] (the crate's single rule). Faces never straddle a constraint, so
    /// the centroid decides the whole face; classifying each face (rather than one point per
    /// region of faces connected across non-constraint edges) stays right even where clipping a
    /// loop to the range leaves a region open. A face with a seed corner takes the seed's label,
    /// which `contains` gave it (the same rule, at a point of the same region).
    pub fn classify(&self, region: &TrimRegion) -> Vec<Option<bool>> {
        let mut labels = vec![None; self.cdt.num_all_faces()];
        for face in self.cdt.inner_faces() {
            let v = face.vertices().map(|v| *v.data());
            let seed = v.iter().find_map(|v| v.kept);
            let [a, b, c] = v.map(|v| v.uv);
            labels[face.fix().index()] =
                Some(seed.unwrap_or_else(|| region.contains((a + b + c) / 3.0)));
        }
        labels
    }
}

/// The vertices and constraint edges of a CDT, gathered before one bulk load.
pub(crate) struct CdtInput {
    lo: DVec2,
    hi: DVec2,
    verts: Vec<DVec2>,
    edges: Vec<[usize; 2]>,
    /// Points where loops and creases meet the range sides: merged into the side chains.
    side_points: Vec<DVec2>,
    /// Index of the first range-boundary vertex in `verts` (everything before is loops and
    /// creases).
    chain_start: usize,
    /// Number of loop vertices at the start of `verts` (creases come after them).
    loop_verts: usize,
    /// Loop segments that run along a range side (not constraints: the side is one).
    along: Vec<(DVec2, DVec2)>,
    /// The merge distance in u and v ([`merge_epsilon`](super::merge_epsilon)).
    eps: DVec2,
}

impl CdtInput {
    /// An empty input for the active range `[lo, hi]`.
    pub fn new(lo: DVec2, hi: DVec2) -> Self {
        CdtInput {
            lo,
            hi,
            verts: Vec::new(),
            edges: Vec::new(),
            side_points: Vec::new(),
            chain_start: usize::MAX,
            loop_verts: 0,
            along: Vec::new(),
            eps: DVec2::new(
                super::merge_epsilon(crate::Interval { min: lo.x, max: hi.x }),
                super::merge_epsilon(crate::Interval { min: lo.y, max: hi.y }),
            ),
        }
    }

    /// Whether range side `k` (0 bottom, 1 right, 2 top, 3 left) bounds no kept area: no loop
    /// or crease meets it and its midpoint is removed. Such a side needs no points but its
    /// corners (nothing of it is meshed).
    pub fn side_is_removed(&self, k: usize, region: &TrimRegion) -> bool {
        let (lo, hi) = (self.lo, self.hi);
        let on = |p: &DVec2| match k {
            0 => p.y == lo.y,
            1 => p.x == hi.x,
            2 => p.y == hi.y,
            _ => p.x == lo.x,
        };
        let mid = 0.5 * (lo + hi);
        let m = match k {
            0 => DVec2::new(mid.x, lo.y),
            1 => DVec2::new(hi.x, mid.y),
            2 => DVec2::new(mid.x, hi.y),
            _ => DVec2::new(lo.x, mid.y),
        };
        !self.side_points.iter().any(on) && !region.contains(m)
    }

    fn on_side(&self, p: DVec2) -> bool {
        p.x == self.lo.x || p.x == self.hi.x || p.y == self.lo.y || p.y == self.hi.y
    }

    /// Whether `a b` runs along one range side (the side is a constraint already).
    fn along_side(&self, a: DVec2, b: DVec2) -> bool {
        (a.x == b.x && (a.x == self.lo.x || a.x == self.hi.x))
            || (a.y == b.y && (a.y == self.lo.y || a.y == self.hi.y))
    }

    /// Adds the constraint `a -> b` (points in the range); `prev` is the previous end point and
    /// its vertex index, reused when `a` equals it. Returns the new end point.
    fn segment(
        &mut self,
        prev: Option<(DVec2, usize)>,
        a: DVec2,
        b: DVec2,
    ) -> Option<(DVec2, usize)> {
        for p in [a, b] {
            if self.on_side(p) {
                self.side_points.push(p);
            }
        }
        if a != b && self.along_side(a, b) {
            self.along.push((a, b));
        }
        if a == b || self.along_side(a, b) {
            return None;
        }
        let ia = match prev {
            Some((p, i)) if p == a => i,
            _ => {
                self.verts.push(a);
                self.verts.len() - 1
            }
        };
        self.verts.push(b);
        let ib = self.verts.len() - 1;
        self.edges.push([ia, ib]);
        Some((b, ib))
    }

    /// Adds every loop of `region`, clipped to the active range, as constraints.
    pub fn add_loops(&mut self, region: &TrimRegion) {
        for l in region.loops() {
            let n = l.points.len();
            if n < 2 || l.thin {
                continue;
            }
            let mut prev = None;
            for i in 0..n {
                let (a, b) = (l.points[i], l.points[(i + 1) % n]);
                prev = match clip_segment(a, b, self.lo, self.hi) {
                    Some((ca, cb)) => self.segment(prev, ca, cb),
                    None => None,
                };
            }
        }
        self.loop_verts = self.verts.len();
    }

    /// Adds the crease line through the flattened points `pts` (a straight line `u = const`
    /// or `v = const` from side to side) as constraints, with the loop vertices that lie on
    /// it merged in (see [`merge_along`]). Call after the loops.
    pub fn add_crease(&mut self, pts: &[DVec2]) {
        let (Some(&a), Some(&b)) = (pts.first(), pts.last()) else { return };
        let axis = if a.x == b.x { 0 } else { 1 };
        let mut all: Vec<(DVec2, u8)> = pts.iter().map(|&p| (p, 0)).collect();
        mark_ends(&mut all);
        let on = |p: &DVec2| p[axis] == a[axis];
        all.extend(self.verts[..self.loop_verts].iter().filter(|p| on(p)).map(|&p| (p, 1)));
        let (verts, c) = (&self.verts, 1 - axis);
        let spans = self
            .edges
            .iter()
            .filter(|e| e[0] < self.loop_verts && e[1] < self.loop_verts)
            .map(|e| (verts[e[0]], verts[e[1]]))
            .filter(|(p, q)| on(p) && on(q))
            .map(|(p, q)| (p[c].min(q[c]), p[c].max(q[c])))
            .collect();
        let line = merge_along(all, c, self.eps, spans);
        self.add_polyline(&line);
    }

    /// Adds an open polyline (points in the range) as constraints.
    pub fn add_polyline(&mut self, pts: &[DVec2]) {
        let mut prev = None;
        for w in pts.windows(2) {
            prev = self.segment(prev, w[0], w[1]);
        }
    }

    /// Adds the range boundary: `sides[k]` are the points of side `k` (bottom, right, top, left:
    /// counter-clockwise, each from its first corner to the next), to which every point where a
    /// loop or crease meets that side is added. Call after the loops and creases.
    pub fn add_range_boundary(&mut self, sides: [&[DVec2]; 4]) {
        let mut chain: Vec<DVec2> = Vec::new();
        for (k, side) in sides.iter().enumerate() {
            let pts: Vec<DVec2> = side.to_vec();
            let on = |p: &DVec2| match k {
                0 => p.y == self.lo.y,
                1 => p.x == self.hi.x,
                2 => p.y == self.hi.y,
                _ => p.x == self.lo.x,
            };
            // The side's own points, its corners first among equals, then the points of loops and
            // creases on it; merged along the side (see `merge_along`), in the side's direction.
            let mut all: Vec<(DVec2, u8)> = pts.iter().map(|&p| (p, 0)).collect();
            mark_ends(&mut all);
            all.extend(self.side_points.iter().filter(|p| on(p)).map(|&p| (p, 1)));
            let c = k % 2;
            let spans = self
                .along
                .iter()
                .filter(|(p, q)| on(p) && on(q))
                .map(|(p, q)| (p[c].min(q[c]), p[c].max(q[c])))
                .collect();
            let mut pts = merge_along(all, c, self.eps, spans);
            if k >= 2 {
                pts.reverse();
            }
            // The side's last point is the next side's first corner.
            chain.extend(pts.iter().take(pts.len().saturating_sub(1)));
        }
        let first = self.verts.len();
        self.chain_start = first;
        self.verts.extend_from_slice(&chain);
        let n = chain.len();
        for i in 0..n {
            self.edges.push([first + i, first + (i + 1) % n]);
        }
    }

    /// The constraint segments (uv), e.g. to keep seed points away from them.
    pub fn segments(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        self.edges.iter().map(|&[a, b]| (self.verts[a], self.verts[b]))
    }

    /// Triangulates the constraints and the `seeds` (interior points): see the module docs.
    ///
    /// # Errors
    /// When spade rejects a vertex (a non-finite coordinate: not reachable for a valid patch).
    ///
    /// `seeds` are interior points with their labels (see [`TrimVertex::kept`]).
    pub fn triangulate(self, scaling: Scaling, seeds: &[(DVec2, bool)]) -> Result<TrimCdt, String> {
        // The range chain (appended last by `add_range_boundary`) and the seeds are bulk-loaded;
        // loop and crease vertices are inserted afterwards, in order, each next to the last.
        let split = self.chain_start.min(self.verts.len());
        let verts: Vec<TrimVertex> = self.verts[split..]
            .iter()
            .map(|&uv| scaling.vertex(uv))
            .chain(
                seeds
                    .iter()
                    .map(|&(uv, kept)| TrimVertex { kept: Some(kept), ..scaling.vertex(uv) }),
            )
            .collect();
        let (early, late): (Vec<[usize; 2]>, Vec<[usize; 2]>) =
            self.edges.iter().partition(|e| e[0] >= split && e[1] >= split);
        let early = early.into_iter().map(|[a, b]| [a - split, b - split]).collect();
        let mut conflicts = Vec::new();
        let cdt = Cdt::try_bulk_load_cdt(verts, early, |e| conflicts.push(e))
            .map_err(|e| format!("triangulation rejected a vertex: {e:?}"))?;
        // Loop and crease vertices within the merge distance of one inserted before (a copy of
        // a loop, loops that touch) reuse it: no two vertices closer than the merge distance.
        let mut t = TrimCdt { cdt, scaling, eps: self.eps };
        let mut handles = Vec::with_capacity(split);
        let mut near = u32::MAX;
        for &uv in &self.verts[..split] {
            let h = t.insert(uv, near).ok_or("triangulation rejected a vertex")?;
            handles.push(h);
            near = h.index() as u32;
        }
        let cdt = &mut t.cdt;
        let mut pending: Vec<[FixedVertexHandle; 2]> =
            conflicts.into_iter().map(|[a, b]| [a, b].map(FixedVertexHandle::from_index)).collect();
        for [a, b] in late {
            let (a, b) = (handles[a], handles[b]);
            if a != b && cdt.try_add_constraint(a, b).is_empty() {
                pending.push([a, b]);
            }
        }
        // Constraints crossing earlier ones (loops that cross each other): split at crossings.
        // Each once: a copy of a loop repeats its constraints, and adding one again after it was
        // split re-splits it near the first crossing, a vertex an ulp away from it. (The map is
        // refinement's edge-midpoint map type, so its code is shared: the .wasm budget.)
        let mut seen: super::refine::EdgeMap<glam::DVec3> = Default::default();
        let key = |[a, b]: [FixedVertexHandle; 2]| {
            super::refine::edge_key(a.index() as u32, b.index() as u32)
        };
        pending.retain(|&e| seen.insert(key(e), glam::DVec3::ZERO).is_none());
        for [a, b] in pending {
            if a != b {
                cdt.add_constraint_and_split(a, b, |p| TrimVertex {
                    pos: p,
                    uv: scaling.to_uv(p),
                    kept: None,
                });
            }
        }
        Ok(t)
    }
}

/// Gives the first and last of a line's points the highest merge priority.
fn mark_ends(pts: &mut [(DVec2, u8)]) {
    if let Some(p) = pts.first_mut() {
        p.1 = 2;
    }
    if let Some(p) = pts.last_mut() {
        p.1 = 2;
    }
}

/// The points of a straight line (all with the same coordinate `1 - axis`), sorted by their
/// coordinate `axis`, with points within the merge distance `eps` of each other (in both
/// directions) made one: the one of the highest priority (corners and line ends 2, loop points
/// 1, the line's own flattening points 0; the first of equals) is kept, so loop vertices stay
/// exactly what the trim region has. The line's own points strictly inside a loop segment that
/// runs along it (`spans`: intervals of the `axis` coordinate) are dropped: the loop was
/// flattened there already, and a second, independent set of points on the same line would
/// only make tiny triangles between the two.
pub(crate) fn merge_along(
    mut pts: Vec<(DVec2, u8)>,
    axis: usize,
    eps: DVec2,
    mut spans: Vec<(f64, f64)>,
) -> Vec<DVec2> {
    crate::sort::by_key(&mut pts, crate::sort::Dir::Ascending, |p| p.0[axis]);
    if !spans.is_empty() {
        crate::sort::by_key(&mut spans, crate::sort::Dir::Ascending, |s| s.0);
        // The largest end among spans starting at or before each, for a binary search.
        let mut reach = Vec::with_capacity(spans.len());
        let mut r = f64::NEG_INFINITY;
        for s in &spans {
            r = r.max(s.1);
            reach.push(r);
        }
        pts.retain(|&(p, prio)| {
            let x = p[axis];
            let k = spans.partition_point(|s| s.0 < x);
            prio > 0 || k == 0 || !(reach[k - 1] > x)
        });
    }
    let mut out: Vec<(DVec2, u8)> = Vec::with_capacity(pts.len());
    for (p, prio) in pts {
        match out.last_mut() {
            Some(q) if (q.0.x - p.x).abs() <= eps.x && (q.0.y - p.y).abs() <= eps.y => {
                if prio > q.1 {
                    *q = (p, prio);
                }
            }
            _ => out.push((p, prio)),
        }
    }
    out.into_iter().map(|p| p.0).collect()
}

/// Clips the segment `a b` to the closed box `[lo, hi]` (Liang-Barsky). End points moved onto
/// the box are snapped exactly onto its side.
pub(crate) fn clip_segment(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut s0 = None; // side snapped at t0: (axis, value)
    let mut s1 = None;
    // (axis, p, q, the side's coordinate): each boundary of the box, crossed entering (p < 0)
    // or leaving (p > 0); the crossing point is snapped onto that boundary.
    for (axis, p, q, side) in [
        (0usize, -d.x, a.x - lo.x, lo.x),
        (0, d.x, hi.x - a.x, hi.x),
        (1, -d.y, a.y - lo.y, lo.y),
        (1, d.y, hi.y - a.y, hi.y),
    ] {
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
        let mut p = if t == 0.0 {
            a
        } else if t == 1.0 {
            end
        } else {
            a + d * t
        };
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

/// The scaling of the CDT plane for a surface and refinement target: per direction, the square
/// root of the surface's **error metric** there, averaged on a 5x5 grid.
///
/// An edge of uv length `d` along u deviates from the surface by about `|S_uu| d^2 / 8` at its
/// middle, so in a plane scaled by `sqrt(mean |S_uu|)` (and likewise for v) equal plane lengths
/// mean about equal errors, and Delaunay triangles there are well shaped *for the tolerance*:
/// on a cylinder, where `S_vv` is zero along the rulings, the plane is squashed along them and
/// the triangulation makes the long strips the tolerance allows (a plane scaled by 3D length
/// made isotropic triangles there and ten times more of them). The metric gets a floor, the
/// metric of 3D length at which an edge as long as the control box diagonal counts as one
/// target (`8 target |S_u|^2 / size^2`), so a flat direction (or a plane) is scaled by 3D length
/// as before and the ratio between the directions stays bounded.
pub(crate) fn scaling_for(surface: &crate::Surface, target: f64) -> Scaling {
    let (ur, vr) = (surface.u_range(), surface.v_range());
    // Sums of |S_u|, |S_v|, |S_uu|, |S_vv|.
    let (mut su, mut sv, mut suu, mut svv) = (0.0, 0.0, 0.0, 0.0);
    const N: usize = 5;
    for i in 0..N {
        for j in 0..N {
            let u = ur.lerp((i as f64 + 0.5) / N as f64);
            let v = vr.lerp((j as f64 + 0.5) / N as f64);
            let d = surface.derivatives_unchecked(u, v, 2);
            su += d.du.length();
            sv += d.dv.length();
            suu += d.duu.length();
            svv += d.dvv.length();
        }
    }
    let n = (N * N) as f64;
    let size = super::refine::size_of(surface);
    let floor = 8.0 * target / (size * size);
    let metric = |speed: f64, second: f64| (second / n + floor * (speed / n).powi(2)).sqrt();
    let (lu, lv) = (ur.length(), vr.length());
    let mut scale = DVec2::new(metric(su, suu), metric(sv, svv));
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

/// Whether any part of the range is kept (for [`TrimRegion::is_empty`]): a kept probe point
/// off every loop proves it at once; otherwise the range is triangulated with the loops as
/// constraints and every piece classified.
pub(crate) fn any_kept_area(region: &TrimRegion) -> bool {
    kept_probe(region) || kept_piece(region)
}

/// Probe points per direction for [`kept_probe`].
const PROBES: usize = 16;

/// Whether one of a grid of points strictly inside the range is kept and lies on no loop. Such a
/// point has a neighbourhood that no loop crosses, so the kept region has area there (exact:
/// the classification and the on-loop test are the crate's exact point tests).
fn kept_probe(region: &TrimRegion) -> bool {
    let (ur, vr) = region.range();
    let at = |r: crate::model::Interval, k: usize| {
        r.min + (r.max - r.min) * (k as f64 + 0.5) / PROBES as f64
    };
    (0..PROBES * PROBES).any(|k| {
        let p = DVec2::new(at(ur, k % PROBES), at(vr, k / PROBES));
        region.contains(p) && region.loops().iter().all(|l| l.side(p) != Side::On)
    })
}

/// Whether a piece of the triangulated range is kept (the exact fallback of [`any_kept_area`]).
fn kept_piece(region: &TrimRegion) -> bool {
    let (ur, vr) = region.range();
    let (lo, hi) = (DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
    let s = Scaling { origin: lo, scale: DVec2::new(1.0 / ur.length(), 1.0 / vr.length()) };
    let mut input = CdtInput::new(lo, hi);
    input.add_loops(region);
    let c = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    input.add_range_boundary([&[c[0], c[1]], &[c[1], c[2]], &[c[2], c[3]], &[c[3], c[0]]]);
    match input.triangulate(s, &[]) {
        Ok(t) => t.classify(region).contains(&Some(true)),
        Err(_) => false,
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    /// Every valid trimmed patch of the repository: the probe never claims a kept area the
    /// exact triangulation does not find, and it decides the common (non-empty) case alone.
    #[test]
    fn kept_probe_agrees_with_the_triangulation() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let (mut regions, mut probed) = (0, 0);
        for dir in ["examples/patches", "tests/fixtures/valid", "tests/fixtures/faces"] {
            for entry in std::fs::read_dir(root.join(dir)).unwrap() {
                let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
                let Ok(patch) = crate::Patch::from_json(&text) else { continue };
                if patch.loops().is_empty() {
                    continue;
                }
                let region = TrimRegion::new(&patch, crate::default_tolerance(patch.surface()));
                let probe = kept_probe(&region);
                assert!(
                    !probe || kept_piece(&region),
                    "{dir}: the probe found area the CDT did not"
                );
                regions += 1;
                probed += usize::from(probe);
            }
        }
        assert!(regions >= 40 && probed * 10 >= regions * 9, "{probed} of {regions} probed");
    }

    /// A kept region that is only a sliver between two loops, narrower than the probe spacing:
    /// no probe lands in it, and the triangulation still finds it.
    #[test]
    fn a_sliver_missed_by_the_probes_is_found_by_the_triangulation() {
        let s = |v0: f64, v1: f64| format!("[{v0}, {v0}, {v1}, {v1}, {v0}]");
        let json = format!(
            r#"{{"nu": 2, "nv": 2, "uorder": 2, "vorder": 2, "uknot": [0, 0, 1, 1],
            "vknot": [0, 0, 1, 1], "P": [0,0,0, 1,0,0, 0,1,0, 1,1,0],
            "trimcurves.nloops": 1, "trimcurves.ncurves": [1], "trimcurves.n": [5],
            "trimcurves.order": [2], "trimcurves.knot": [0, 0, 1, 2, 3, 4, 4],
            "trimcurves.min": [0], "trimcurves.max": [4],
            "trimcurves.u": [0.1, 0.9, 0.9, 0.1, 0.1], "trimcurves.v": {},
            "trimcurves.w": [1, 1, 1, 1, 1], "trimcurves.sense": [0]}}"#,
            s(0.5, 0.51)
        );
        let patch = crate::Patch::from_json(&json).unwrap();
        let region = TrimRegion::new(&patch, 1e-3);
        assert!(!kept_probe(&region) && kept_piece(&region) && !region.is_empty());
    }

    #[test]
    fn clipping_snaps_onto_the_side_crossed_in_either_direction() {
        let (lo, hi) = (DVec2::new(0.1, 0.0), DVec2::new(0.9, 0.8));
        let p = DVec2::new;
        // Entering and leaving through each side, both directions, crossing strictly inside.
        let cases = [
            (p(0.0, 0.4), p(0.5, 0.4), p(0.1, 0.4), p(0.5, 0.4)),
            (p(0.5, 0.4), p(0.0, 0.4), p(0.5, 0.4), p(0.1, 0.4)),
            (p(1.0, 0.4), p(0.5, 0.4), p(0.9, 0.4), p(0.5, 0.4)),
            (p(0.5, 0.4), p(1.0, 0.4), p(0.5, 0.4), p(0.9, 0.4)),
            (p(0.5, -0.2), p(0.5, 0.4), p(0.5, 0.0), p(0.5, 0.4)),
            (p(0.5, 0.4), p(0.5, -0.2), p(0.5, 0.4), p(0.5, 0.0)),
            (p(0.5, 1.0), p(0.5, 0.4), p(0.5, 0.8), p(0.5, 0.4)),
            (p(0.5, 0.4), p(0.5, 1.0), p(0.5, 0.4), p(0.5, 0.8)),
            // Through the whole box, right to left.
            (p(1.3, 0.4), p(-0.3, 0.4), p(0.9, 0.4), p(0.1, 0.4)),
        ];
        for (a, b, ca, cb) in cases {
            let (x, y) = clip_segment(a, b, lo, hi).expect("crosses the box");
            assert!(x.distance(ca) < 1e-12 && y.distance(cb) < 1e-12, "{a:?}->{b:?}: {x:?} {y:?}");
        }
        // Touching the box at an end point only (the loops-beyond-range case): one point, no
        // segment; and a segment entirely outside.
        assert_eq!(clip_segment(p(0.936, 0.5967), p(0.9, 0.6), lo, hi), None);
        assert_eq!(clip_segment(p(1.0, 0.1), p(1.2, 0.7), lo, hi), None);
    }
}
