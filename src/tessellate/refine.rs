//! Refinement of the kept triangles to the tolerance, and mesh extraction.
//!
//! The CDT starts with the constraints and the seed points ([`seed`](super::seed)). Greedy
//! Delaunay refinement then runs in rounds: every kept triangle is measured (3D error at its edge
//! midpoints and centroid, plus the quadratic error model those determine; results cached per
//! edge and per triangle, since a triangle's error depends only on its vertices). Triangles
//! above `SAFETY * tolerance` (or with a 3D edge longer than `max_edge`) propose a point: the
//! midpoint of their worst interior edge (splitting it, so both neighbours improve) or their
//! centroid. Proposals are taken worst first, at most one per vertex neighbourhood per round,
//! and inserted into the CDT, which keeps the triangulation Delaunay in the metric-scaled plane
//! (no slivers from insertion order). When no triangle is bad, every kept triangle is also
//! measured at its edges' quarter points, and refinement resumes where that finds more error.
//! Boundary edges are not split here: they were flattened to the target beforehand (bisected at
//! the curve's `C(t_mid)`), with the same edge criterion this measure applies.

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use spade::handles::{FaceHandle, FixedVertexHandle, InnerTag};
use spade::{CdtEdge, Triangulation};

use super::cdt::{scaling_for, CdtInput, TrimCdt, TrimVertex};
use super::sampler::Sampler;
use super::seed::{seeds, Seeding};
use super::{TessellateError, TessellateOptions};
use crate::mesh::Mesh;
use crate::model::{Patch, Surface};
use crate::trim::{criteria_for, flatten_segment, surface_point, TrimRegion};

/// Upper bound on refinement rounds (each round inserts points into every bad neighbourhood).
const MAX_ROUNDS: usize = 400;

#[derive(Clone, Copy)]
struct Measure {
    err: f64,
    /// uv where to insert a point if the triangle is bad.
    insert: Option<DVec2>,
    bad: bool,
    /// Whether the edge quarter points are included.
    full: bool,
}

pub(super) fn run(patch: &Patch, tol: f64, opts: &TessellateOptions) -> Result<Mesh, TessellateError> {
    run_with_region(patch, tol, opts).map(|(m, _)| m)
}

pub(super) fn run_with_region(
    patch: &Patch,
    tol: f64,
    opts: &TessellateOptions,
) -> Result<(Mesh, TrimRegion), TessellateError> {
    let surface = patch.surface();
    let target = tol * TessellateOptions::SAFETY;
    let max_edge = opts.max_edge.unwrap_or(f64::INFINITY);
    // Boundaries are flattened to the refinement target itself.
    let crit = criteria_for(surface, target, opts.max_edge);
    let too_many = |needed: usize| TessellateError::TooManyTriangles { limit: opts.max_triangles, needed };

    let mut budget = opts.max_triangles.max(16);
    let region = TrimRegion::build(patch, &crit, &mut budget);
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }
    let (ur, vr) = (surface.u_range(), surface.v_range());
    let (lo, hi) = (DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
    let mut input = CdtInput::new(lo, hi);
    input.add_loops(&region);
    // C0 creases (interior knots of multiplicity >= degree) become constraint lines, so no
    // triangle straddles a kink.
    for (axis, kv) in [(0usize, surface.u_knots()), (1, surface.v_knots())] {
        let r = if axis == 0 { ur } else { vr };
        let ks = kv.knots();
        let mut i = 0;
        while i < ks.len() {
            let mut j = i;
            while j < ks.len() && ks[j] == ks[i] {
                j += 1;
            }
            if j - i >= kv.degree() && ks[i] > r.min && ks[i] < r.max {
                let (a, b) = if axis == 0 {
                    (DVec2::new(ks[i], vr.min), DVec2::new(ks[i], vr.max))
                } else {
                    (DVec2::new(ur.min, ks[i]), DVec2::new(ur.max, ks[i]))
                };
                let line = flatten_segment(surface, a, b, &crit, &mut budget);
                input.add_polyline(&line.iter().map(|p| p.uv).collect::<Vec<_>>());
            }
            i = j;
        }
    }
    let corners = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    let sides: Vec<Vec<DVec2>> = (0..4)
        .map(|k| {
            if input.side_is_removed(k, &region) {
                return vec![corners[k], corners[(k + 1) % 4]];
            }
            let side = flatten_segment(surface, corners[k], corners[(k + 1) % 4], &crit, &mut budget);
            side.iter().map(|p| p.uv).collect()
        })
        .collect();
    input.add_range_boundary([&sides[0], &sides[1], &sides[2], &sides[3]]);
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }
    let scaling = scaling_for(surface);
    let seeding = Seeding { surface, region: &region, scaling, target, max_edge };
    let seeds = seeds(&seeding, input.segments(), opts.max_triangles / 2)
        .map_err(|n| too_many(n.saturating_mul(2)))?;
    let t = input.triangulate(scaling, &seeds).map_err(|detail| TessellateError::Internal { detail })?;

    let mut r = Refiner::new(surface, t, &region, target, max_edge, opts.max_triangles);
    r.run()?;
    let (t, kept, max_dev) = (r.t, r.kept, r.max_dev);
    let p3 = r.p3;
    // Extract the mesh.
    let mut remap = vec![u32::MAX; p3.len()];
    let mut mesh = Mesh { tolerance: tol, max_deviation: max_dev, ..Mesh::default() };
    let verts: Vec<DVec2> = t.cdt.vertices().map(|v| v.data().uv).collect();
    for tri in &kept {
        for &v in tri {
            let v = v as usize;
            if remap[v] == u32::MAX {
                remap[v] = mesh.positions.len() as u32;
                let uv = verts[v].clamp(DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
                let sp = surface.evaluate_unchecked(uv.x, uv.y);
                mesh.positions.push(sp.point.to_array());
                mesh.normals.push(sp.normal.to_array());
                mesh.uvs.push(uv.to_array());
            }
            mesh.indices.push(remap[v]);
        }
    }
    Ok((mesh, region))
}

/// A fast hasher for small integer keys (FNV-1a over the key's bytes would do; this is the
/// Fx multiply-rotate used by rustc).
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // Integer arrays (the `[u32; 3]` triangle keys) arrive here as their raw bytes.
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
}

type BuildFast = std::hash::BuildHasherDefault<FastHasher>;

/// A face's vertex indices (CCW) and the constraint flags of its edges `v0v1, v1v2, v2v0`.
fn face_info(t: &TrimCdt, f: FaceHandle<'_, InnerTag, TrimVertex, (), CdtEdge<()>, ()>) -> ([u32; 3], [bool; 3]) {
    let es = f.adjacent_edges();
    let tri = es.map(|e| e.from().fix().index() as u32);
    let con = es.map(|e| t.cdt.is_constraint_edge(e.fix().as_undirected()));
    (tri, con)
}

/// Whether `tri` (CCW) is still a face of the triangulation.
fn face_exists(t: &TrimCdt, tri: [u32; 3]) -> bool {
    let [a, b, c] = tri.map(|v| FixedVertexHandle::from_index(v as usize));
    match t.cdt.get_edge_from_neighbors(a, b) {
        Some(e) => e.face().as_inner().is_some() && e.next().to().fix() == c,
        None => false,
    }
}

/// The key of the undirected edge `a b` (smaller index first).
fn edge_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

/// The refinement state: the CDT, the surface points of its vertices, which faces are kept,
/// and the measures cached per edge and per triangle (a triangle's error depends only on its
/// vertices, so a cached measure stays right while the triangle exists).
struct Refiner<'a> {
    surface: &'a Surface,
    /// Surface points for the error samples.
    sampler: Sampler<'a>,
    region: &'a TrimRegion,
    t: TrimCdt,
    p3: Vec<DVec3>,
    kept_face: Vec<bool>,
    /// Error vector at each edge's midpoint.
    mid: HashMap<u64, DVec3, BuildFast>,
    /// Error lengths at each edge's quarter points (final check only).
    quarter: HashMap<u64, [f64; 2], BuildFast>,
    tris: HashMap<[u32; 3], Measure, BuildFast>,
    target: f64,
    max_edge: f64,
    max_triangles: usize,
    /// Whether measures include the edge quarter points.
    full: bool,
    kept: Vec<[u32; 3]>,
    max_dev: f64,
}

impl<'a> Refiner<'a> {
    fn new(
        surface: &'a Surface,
        t: TrimCdt,
        region: &'a TrimRegion,
        target: f64,
        max_edge: f64,
        max_triangles: usize,
    ) -> Self {
        let n = t.cdt.num_vertices();
        // Faces are classified once; refinement inserts points only inside kept faces (or on
        // edges between them), and a Delaunay insertion only re-triangulates faces connected to
        // the containing face across non-constraint edges, which lie on the same side of every
        // loop: the new faces are kept too.
        let kept_face = t.classify(region).iter().map(|k| *k == Some(true)).collect();
        let mut r = Refiner {
            surface,
            sampler: Sampler::new(surface, target),
            region,
            t,
            p3: Vec::with_capacity(2 * n),
            kept_face,
            mid: HashMap::with_capacity_and_hasher(8 * n, BuildFast::default()),
            quarter: HashMap::default(),
            tris: HashMap::with_capacity_and_hasher(8 * n, BuildFast::default()),
            target,
            max_edge,
            max_triangles,
            full: false,
            kept: Vec::new(),
            max_dev: 0.0,
        };
        r.fill_points();
        r
    }

    /// Evaluates the surface at every vertex that has no point yet.
    fn fill_points(&mut self) {
        for i in self.p3.len()..self.t.cdt.num_vertices() {
            let uv = self.t.cdt.vertex(FixedVertexHandle::from_index(i)).data().uv;
            self.p3.push(surface_point(self.surface, uv));
        }
    }

    fn too_many(&self, needed: usize) -> TessellateError {
        TessellateError::TooManyTriangles { limit: self.max_triangles, needed }
    }

    /// Measures every kept face; returns the bad ones (error, vertices, where to insert) and
    /// the number of kept faces.
    fn measure_all(&mut self) -> (Vec<(f64, [u32; 3], DVec2)>, usize) {
        let faces: Vec<_> = self.t.cdt.inner_faces().filter(|f| self.kept_face[f.fix().index()]).map(|f| f.fix()).collect();
        let mut bad = Vec::new();
        for &f in &faces {
            let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
            let m = self.measured(tri, con);
            if let (true, Some(uv)) = (m.bad, m.insert) {
                bad.push((m.err, tri, uv));
            }
        }
        (bad, faces.len())
    }

    /// Refines until every kept triangle passes the cheap measure (edge midpoints, centroid,
    /// quadratic model), then checks the final triangles at their edge quarter points too and
    /// refines again where that finds more error.
    fn run(&mut self) -> Result<(), TessellateError> {
        let (mut bad, mut kept_count) = self.measure_all();
        if kept_count > self.max_triangles {
            return Err(self.too_many(kept_count));
        }
        // The tolerance, then the full check (and the tolerance again where it finds more error).
        loop {
            kept_count = self.rounds(bad, kept_count)?;
            if self.full {
                break;
            }
            self.full = true;
            bad = self.measure_all().0;
        }
        // The kept triangles and their measured maximum (cached, full measures).
        let faces: Vec<_> = self.t.cdt.inner_faces().filter(|f| self.kept_face[f.fix().index()]).map(|f| f.fix()).collect();
        for f in faces {
            let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
            let m = self.measured(tri, con);
            self.max_dev = self.max_dev.max(m.err);
            self.kept.push(tri);
        }
        Ok(())
    }

    /// Greedy refinement rounds: proposals are taken worst first, at most one per vertex
    /// neighbourhood per round, and inserted into the CDT. Returns the kept-face estimate.
    fn rounds(&mut self, mut bad: Vec<(f64, [u32; 3], DVec2)>, mut kept_count: usize) -> Result<usize, TessellateError> {
        let mut locked: Vec<u32> = vec![u32::MAX; self.p3.len()];
        let mut next_bad = Vec::new();
        let mut accepted: Vec<DVec2> = Vec::new();
        let mut seen_round: HashMap<[u32; 3], (), BuildFast> = HashMap::default();
        for round in 0..MAX_ROUNDS as u32 {
            if bad.is_empty() {
                break;
            }
            bad.sort_by(|a, b| b.0.total_cmp(&a.0));
            accepted.clear();
            next_bad.clear();
            for &(err, tri, uv) in &bad {
                if !face_exists(&self.t, tri) {
                    continue;
                }
                if tri.iter().any(|&v| locked[v as usize] == round) {
                    next_bad.push((err, tri, uv));
                    continue;
                }
                for &v in &tri {
                    locked[v as usize] = round;
                }
                accepted.push(uv);
            }
            let needed = kept_count.saturating_add(2 * accepted.len());
            if needed > self.max_triangles {
                return Err(self.too_many(needed));
            }
            seen_round.clear();
            for &uv in &accepted {
                if self.insert_and_measure(uv, &mut seen_round, &mut next_bad) {
                    kept_count += 2;
                    locked.resize(self.p3.len(), u32::MAX);
                }
            }
            std::mem::swap(&mut bad, &mut next_bad);
        }
        Ok(kept_count)
    }

    /// Inserts a point at `uv` (inside a kept face or on an edge between kept faces), labels
    /// and measures the new faces (each once per `seen`), and appends the bad ones to `bad`.
    /// Returns whether a vertex was added.
    fn insert_and_measure(
        &mut self,
        uv: DVec2,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], DVec2)>,
    ) -> bool {
        let before = self.t.cdt.num_vertices();
        let Some(h) = self.t.insert(uv) else { return false };
        if h.index() < before {
            return false; // an existing vertex: nothing changed
        }
        self.fill_points();
        self.kept_face.resize(self.t.cdt.num_all_faces(), false);
        let v = self.t.cdt.vertex(h);
        let on_constraint = v.out_edges().any(|e| e.is_constraint_edge());
        let faces: Vec<_> = v.out_edges().filter_map(|e| e.face().as_inner()).map(|f| f.fix()).collect();
        for f in faces {
            // A point landing exactly on a constraint (a degenerate sliver's centroid) splits
            // faces on both sides: classify those.
            let kept = !on_constraint || {
                let [a, b, c] = self.t.cdt.face(f).vertices().map(|v| v.data().uv);
                self.region.contains((a + b + c) / 3.0)
            };
            self.kept_face[f.index()] = kept;
            if !kept {
                continue;
            }
            let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
            if seen.insert(tri, ()).is_some() {
                continue;
            }
            let m = self.measured(tri, con);
            if let (true, Some(uv)) = (m.bad, m.insert) {
                bad.push((m.err, tri, uv));
            }
        }
        true
    }

    /// The cached measure of a triangle (measured on first sight; extended by the quarter
    /// points once `full` is set).
    fn measured(&mut self, tri: [u32; 3], con: [bool; 3]) -> Measure {
        // Rotate so the key is unique per triangle but keeps the CCW order.
        let r = (0..3).min_by_key(|&k| tri[k]).unwrap_or(0);
        let key = [tri[r], tri[(r + 1) % 3], tri[(r + 2) % 3]];
        let m = match self.tris.get(&key) {
            Some(m) if m.full || !self.full => return *m,
            Some(m) => *m,
            None => self.measure(tri, con),
        };
        let m = if self.full { self.extend(m, tri, con) } else { m };
        self.tris.insert(key, m);
        m
    }

    /// Measures one triangle (vertex indices in CCW order, constraint flags of its edges
    /// `v0v1, v1v2, v2v0`): 3D error at its edge midpoints (cached per edge) and centroid, plus
    /// the quadratic model the edge midpoints determine at three interior points.
    fn measure(&mut self, tri: [u32; 3], con: [bool; 3]) -> Measure {
        let uv = tri.map(|v| self.t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).data().uv);
        let pl = tri.map(|v| self.t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).position());
        let p = tri.map(|v| self.p3[v as usize]);
        let area2 = (pl[1].x - pl[0].x) * (pl[2].y - pl[0].y) - (pl[1].y - pl[0].y) * (pl[2].x - pl[0].x);
        let mut e = [DVec3::ZERO; 3];
        // (error length, uv) of the worst edge midpoint on a non-constraint edge.
        let mut worst_edge = (0.0f64, DVec2::ZERO);
        let mut err = 0.0f64;
        for k in 0..3 {
            let j = (k + 1) % 3;
            let sampler = &self.sampler;
            e[k] = *self
                .mid
                .entry(edge_key(tri[k], tri[j]))
                .or_insert_with(|| sampler.point(uv[k].lerp(uv[j], 0.5)) - p[k].lerp(p[j], 0.5));
            let l = e[k].length();
            err = err.max(l);
            if !con[k] && l > worst_edge.0 {
                worst_edge = (l, uv[k].lerp(uv[j], 0.5));
            }
        }
        let cuv = (uv[0] + uv[1] + uv[2]) / 3.0;
        let ec = (self.sampler.point(cuv) - (p[0] + p[1] + p[2]) / 3.0).length();
        err = err.max(ec);
        // Quadratic model through the vertices (zero) and the edge midpoints:
        // e(l) = 4 (e01 l0 l1 + e12 l1 l2 + e20 l2 l0).
        let model = |l0: f64, l1: f64, l2: f64| 4.0 * (e[0] * l0 * l1 + e[1] * l1 * l2 + e[2] * l2 * l0);
        for (a, b, c) in [(0.5, 0.25, 0.25), (0.25, 0.5, 0.25), (0.25, 0.25, 0.5)] {
            err = err.max(model(a, b, c).length());
        }
        let mut longest = (0.0f64, None);
        let mut too_long = false;
        for k in 0..3 {
            let l = p[k].distance(p[(k + 1) % 3]);
            too_long |= l > self.max_edge;
            if !con[k] && l > longest.0 {
                longest = (l, Some(k));
            }
        }
        let bad = err > self.target || too_long;
        if !bad || !(area2 > 1e-14) {
            return Measure { err, insert: None, bad, full: false };
        }
        // Where to insert: the worst interior edge midpoint, or the centroid.
        let mut at = if worst_edge.0 > ec { worst_edge.1 } else { cuv };
        if too_long && err <= self.target {
            at = match longest {
                (_, Some(k)) => 0.5 * (uv[k] + uv[(k + 1) % 3]),
                _ => cuv,
            };
        }
        Measure { err, insert: Some(at), bad, full: false }
    }

    /// Adds the error at the quarter points of the triangle's edges (cached per edge) to `m`.
    fn extend(&mut self, mut m: Measure, tri: [u32; 3], con: [bool; 3]) -> Measure {
        let uv = tri.map(|v| self.t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).data().uv);
        let p = tri.map(|v| self.p3[v as usize]);
        let mut worst = (0.0f64, None);
        for k in 0..3 {
            let j = (k + 1) % 3;
            // Orient from the smaller index so both triangles share the samples.
            let (a, b) = if tri[k] < tri[j] { (k, j) } else { (j, k) };
            let sampler = &self.sampler;
            let q = *self.quarter.entry(edge_key(tri[k], tri[j])).or_insert_with(|| {
                [0.25, 0.75].map(|s| (sampler.point(uv[a].lerp(uv[b], s)) - p[a].lerp(p[b], s)).length())
            });
            for (i, s) in [0.25, 0.75].into_iter().enumerate() {
                if q[i] > worst.0 {
                    worst = (q[i], (!con[k]).then(|| uv[a].lerp(uv[b], s)));
                }
            }
        }
        m.full = true;
        if worst.0 > m.err {
            m.err = worst.0;
            if m.err > self.target {
                m.bad = true;
                if worst.1.is_some() {
                    m.insert = worst.1;
                } else if m.insert.is_none() {
                    let cuv = (uv[0] + uv[1] + uv[2]) / 3.0;
                    m.insert = Some(cuv);
                }
            }
        }
        m
    }
}
