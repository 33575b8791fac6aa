//! Refinement of the kept triangles to the tolerance, and mesh extraction.
//!
//! Greedy Delaunay refinement in rounds: every kept triangle is measured (3D error at its edge
//! midpoints and centroid, plus the quadratic error model those determine; results cached per
//! edge and per triangle, since a triangle's error depends only on its vertices). Triangles
//! above `SAFETY * tolerance` (or with a 3D edge longer than `max_edge`) propose a point: the
//! midpoint of their worst interior edge (splitting it, so both neighbours improve) or their
//! centroid. Proposals are taken worst first, at most one per vertex neighbourhood per round,
//! and inserted into the CDT, which keeps the triangulation Delaunay in the metric-scaled plane
//! (no slivers from insertion order). Boundary edges are never split here: they were flattened
//! to `BOUNDARY_FRACTION` of the target beforehand, so triangles along them can converge.

use std::collections::HashMap;

use glam::{DVec2, DVec3};
use spade::handles::{FaceHandle, FixedVertexHandle, InnerTag};
use spade::{CdtEdge, Triangulation};

use super::cdt::{scaling_for, TrimCdt, TrimVertex};
use super::{TessellateError, TessellateOptions};
use crate::mesh::Mesh;
use crate::model::Patch;
use crate::trim::{criteria_for, flatten_segment, surface_point, TrimRegion};

/// Boundary polylines are flattened to this fraction of the refinement target.
const BOUNDARY_FRACTION: f64 = 0.75;
/// Upper bound on refinement rounds (each round inserts points into every bad neighbourhood).
const MAX_ROUNDS: usize = 400;

#[derive(Clone, Copy)]
struct Measure {
    err: f64,
    /// uv where to insert a point if the triangle is bad.
    insert: Option<DVec2>,
    bad: bool,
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
    let crit = criteria_for(surface, target * BOUNDARY_FRACTION, opts.max_edge);
    let too_many = |needed: usize| TessellateError::TooManyTriangles { limit: opts.max_triangles, needed };

    let mut budget = opts.max_triangles.max(16);
    let region = TrimRegion::build(patch, &crit, &mut budget);
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }
    let (ur, vr) = (surface.u_range(), surface.v_range());
    let corners = [
        DVec2::new(ur.min, vr.min),
        DVec2::new(ur.max, vr.min),
        DVec2::new(ur.max, vr.max),
        DVec2::new(ur.min, vr.max),
    ];
    let mut chain = Vec::new();
    for k in 0..4 {
        let side = flatten_segment(surface, corners[k], corners[(k + 1) % 4], &crit, &mut budget);
        chain.extend(side.iter().take(side.len().saturating_sub(1)).map(|p| p.uv));
    }
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }

    let mut t = TrimCdt::new(scaling_for(surface));
    t.add_range_boundary(&chain);
    t.add_loops(&region);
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
                t.add_polyline(&line.iter().map(|p| p.uv).collect::<Vec<_>>());
            }
            i = j;
        }
    }
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }

    let mut p3: Vec<DVec3> = Vec::new();
    let mut mid_cache: HashMap<u64, EdgeErr, BuildFast> = HashMap::default();
    let mut tri_cache: HashMap<[u32; 3], Measure, BuildFast> = HashMap::default();
    fill_points(surface, &t, &mut p3);

    // Initial classification; every kept face measured.
    let labels = t.classify(&region);
    let mut kept_count = 0usize;
    let mut bad: Vec<(f64, [u32; 3], DVec2)> = Vec::new();
    for f in t.cdt.inner_faces() {
        if labels[f.fix().index()] != Some(true) {
            continue;
        }
        kept_count += 1;
        let (tri, con) = face_info(&t, f);
        let m = measured(surface, &t, &p3, &mut mid_cache, &mut tri_cache, tri, con, target, max_edge);
        if let (true, Some(uv)) = (m.bad, m.insert) {
            bad.push((m.err, tri, uv));
        }
    }
    if kept_count > opts.max_triangles {
        return Err(too_many(kept_count));
    }
    let mut locked: Vec<u32> = vec![u32::MAX; p3.len()];
    let mut next_bad = Vec::new();
    let mut seen_round: HashMap<[u32; 3], (), BuildFast> = HashMap::default();
    for round in 0..MAX_ROUNDS as u32 {
        if bad.is_empty() {
            break;
        }
        bad.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut accepted: Vec<DVec2> = Vec::new();
        next_bad.clear();
        for &(err, tri, uv) in &bad {
            if !face_exists(&t, tri) {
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
        if needed > opts.max_triangles {
            return Err(too_many(needed));
        }
        seen_round.clear();
        for uv in accepted {
            let before = t.cdt.num_vertices();
            let Some(h) = t.insert(uv) else { continue };
            if h.index() < before {
                continue; // an existing vertex: nothing changed
            }
            kept_count += 2;
            fill_points(surface, &t, &mut p3);
            locked.resize(p3.len(), u32::MAX);
            let faces: Vec<_> = t.cdt.vertex(h).out_edges().filter_map(|e| e.face().as_inner()).map(|f| f.fix()).collect();
            for f in faces {
                let (tri, con) = face_info(&t, t.cdt.face(f));
                if seen_round.insert(tri, ()).is_some() {
                    continue;
                }
                let m = measured(surface, &t, &p3, &mut mid_cache, &mut tri_cache, tri, con, target, max_edge);
                if let (true, Some(uv)) = (m.bad, m.insert) {
                    next_bad.push((m.err, tri, uv));
                }
            }
        }
        std::mem::swap(&mut bad, &mut next_bad);
    }

    // Final classification (regions are unchanged by interior insertions, but faces moved).
    let labels = t.classify(&region);
    let mut kept: Vec<[u32; 3]> = Vec::new();
    let mut max_dev = 0.0f64;
    let faces: Vec<_> = t.cdt.inner_faces().filter(|f| labels[f.fix().index()] == Some(true)).map(|f| f.fix()).collect();
    for f in faces {
        let (tri, con) = face_info(&t, t.cdt.face(f));
        let m = measured(surface, &t, &p3, &mut mid_cache, &mut tri_cache, tri, con, target, max_edge);
        max_dev = max_dev.max(m.err);
        kept.push(tri);
    }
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
        for &b in bytes {
            self.write_u64(b as u64);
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

/// Evaluates the surface at every vertex that has no point yet.
fn fill_points(surface: &crate::Surface, t: &TrimCdt, p3: &mut Vec<DVec3>) {
    let n = t.cdt.num_vertices();
    for i in p3.len()..n {
        let uv = t.cdt.vertex(FixedVertexHandle::from_index(i)).data().uv;
        p3.push(surface_point(surface, uv));
    }
}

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

/// The cached measure of a triangle (measured on first sight).
fn measured(
    surface: &crate::Surface,
    t: &TrimCdt,
    p3: &[DVec3],
    mid_cache: &mut HashMap<u64, EdgeErr, BuildFast>,
    tri_cache: &mut HashMap<[u32; 3], Measure, BuildFast>,
    tri: [u32; 3],
    con: [bool; 3],
    target: f64,
    max_edge: f64,
) -> Measure {
    // Rotate so the key is unique per triangle but keeps the CCW order.
    let r = (0..3).min_by_key(|&k| tri[k]).unwrap_or(0);
    let key = [tri[r], tri[(r + 1) % 3], tri[(r + 2) % 3]];
    if let Some(m) = tri_cache.get(&key) {
        return *m;
    }
    let m = measure(surface, t, p3, mid_cache, tri, con, target, max_edge);
    tri_cache.insert(key, m);
    m
}

/// The error vectors at the quarter, mid and three-quarter points of an edge (`a -> b` in the
/// direction of increasing vertex index, so both triangles share the entry).
#[derive(Clone, Copy)]
pub(crate) struct EdgeErr {
    e: [DVec3; 3],
}

/// Measures one triangle (vertex indices in CCW order, constraint flags of its edges
/// `v0v1, v1v2, v2v0`): 3D error at the quarter, mid and three-quarter points of each edge
/// (cached per edge) and at the centroid, plus the quadratic model the edge midpoints determine
/// at three interior points.
fn measure(
    surface: &crate::Surface,
    t: &TrimCdt,
    p3: &[DVec3],
    mid_cache: &mut HashMap<u64, EdgeErr, BuildFast>,
    tri: [u32; 3],
    con: [bool; 3],
    target: f64,
    max_edge: f64,
) -> Measure {
    let uv = tri.map(|v| t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).data().uv);
    let pl = tri.map(|v| t.cdt.vertex(FixedVertexHandle::from_index(v as usize)).position());
    let p = tri.map(|v| p3[v as usize]);
    let area2 = (pl[1].x - pl[0].x) * (pl[2].y - pl[0].y) - (pl[1].y - pl[0].y) * (pl[2].x - pl[0].x);
    const S: [f64; 3] = [0.25, 0.5, 0.75];
    let mut e = [DVec3::ZERO; 3];
    // (error length, uv) of the worst edge sample on a non-constraint edge.
    let mut worst_edge = (0.0f64, DVec2::ZERO);
    let mut err = 0.0f64;
    for k in 0..3 {
        let (i, j) = (k, (k + 1) % 3);
        // Orient the edge from the smaller vertex index so both triangles share samples.
        let (lo, hi) = if tri[i] < tri[j] { (i, j) } else { (j, i) };
        let key = ((tri[lo] as u64) << 32) | tri[hi] as u64;
        let ee = *mid_cache.entry(key).or_insert_with(|| EdgeErr {
            e: S.map(|s| surface_point(surface, uv[lo].lerp(uv[hi], s)) - p[lo].lerp(p[hi], s)),
        });
        e[k] = ee.e[1];
        for (q, &s) in S.iter().enumerate() {
            let l = ee.e[q].length();
            err = err.max(l);
            if !con[k] && l > worst_edge.0 {
                worst_edge = (l, uv[lo].lerp(uv[hi], s));
            }
        }
    }
    let cuv = (uv[0] + uv[1] + uv[2]) / 3.0;
    let ec = (surface_point(surface, cuv) - (p[0] + p[1] + p[2]) / 3.0).length();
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
        too_long |= l > max_edge;
        if !con[k] && l > longest.0 {
            longest = (l, Some(k));
        }
    }
    let bad = err > target || too_long;
    if !bad || !(area2 > 1e-14) {
        return Measure { err, insert: None, bad };
    }
    // Where to insert: the worst interior edge sample, or the centroid.
    let mut at = if worst_edge.0 > ec { worst_edge.1 } else { cuv };
    if too_long && err <= target {
        at = match longest {
            (_, Some(k)) => 0.5 * (uv[k] + uv[(k + 1) % 3]),
            _ => cuv,
        };
    }
    Measure { err, insert: Some(at), bad }
}
