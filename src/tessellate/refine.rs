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
use spade::Triangulation;

use super::cdt::{scaling_for, TrimCdt};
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

    let mut p3: Vec<DVec3> = Vec::new();
    let mut mid_cache: HashMap<(u32, u32), DVec3> = HashMap::new();
    let mut tri_cache: HashMap<[u32; 3], Measure> = HashMap::new();
    let mut kept: Vec<[u32; 3]> = Vec::new();
    let mut max_dev = 0.0f64;
    let mut locked: Vec<u32> = Vec::new();
    for round in 0..=MAX_ROUNDS {
        // Surface points of new vertices.
        for v in t.cdt.vertices().skip(p3.len()) {
            p3.push(surface_point(surface, v.data().uv));
        }
        let labels = t.classify(&region);
        kept.clear();
        let mut cons: Vec<[bool; 3]> = Vec::new();
        for f in t.cdt.inner_faces() {
            if labels[f.fix().index()] != Some(true) {
                continue;
            }
            let vs = f.vertices().map(|v| v.fix().index() as u32);
            let es = f.adjacent_edges();
            // adjacent_edges()[k] goes from vertices()[k] to vertices()[k + 1].
            cons.push(es.map(|e| t.cdt.is_constraint_edge(e.fix().as_undirected())));
            kept.push(vs);
        }
        if kept.len() > opts.max_triangles {
            return Err(too_many(kept.len()));
        }
        max_dev = 0.0;
        let mut cands: Vec<(f64, [u32; 3], DVec2)> = Vec::new();
        for (tri, con) in kept.iter().zip(&cons) {
            let mut key = *tri;
            key.sort_unstable();
            let m = match tri_cache.get(&key) {
                Some(m) => *m,
                None => {
                    let m = measure(surface, &t, &p3, &mut mid_cache, *tri, *con, target, max_edge);
                    tri_cache.insert(key, m);
                    m
                }
            };
            max_dev = max_dev.max(m.err);
            if m.bad {
                if let Some(uv) = m.insert {
                    cands.push((m.err, *tri, uv));
                }
            }
        }
        if cands.is_empty() || round == MAX_ROUNDS {
            break;
        }
        cands.sort_by(|a, b| b.0.total_cmp(&a.0));
        locked.clear();
        locked.resize(p3.len(), u32::MAX);
        let mut accepted = Vec::new();
        for (_, tri, uv) in &cands {
            if tri.iter().any(|&v| locked[v as usize] == round as u32) {
                continue;
            }
            for &v in tri {
                locked[v as usize] = round as u32;
            }
            accepted.push(*uv);
        }
        let needed = kept.len().saturating_add(2 * accepted.len());
        if needed > opts.max_triangles {
            return Err(too_many(needed));
        }
        for uv in accepted {
            t.insert(uv);
        }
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

/// Measures one triangle (vertex indices in CCW order, constraint flags of its edges
/// `v0v1, v1v2, v2v0`).
fn measure(
    surface: &crate::Surface,
    t: &TrimCdt,
    p3: &[DVec3],
    mid_cache: &mut HashMap<(u32, u32), DVec3>,
    tri: [u32; 3],
    con: [bool; 3],
    target: f64,
    max_edge: f64,
) -> Measure {
    let uv = tri.map(|v| t.cdt.vertex(spade::handles::FixedVertexHandle::from_index(v as usize)).data().uv);
    let pl = tri.map(|v| t.cdt.vertex(spade::handles::FixedVertexHandle::from_index(v as usize)).position());
    let p = tri.map(|v| p3[v as usize]);
    let area2 = (pl[1].x - pl[0].x) * (pl[2].y - pl[0].y) - (pl[1].y - pl[0].y) * (pl[2].x - pl[0].x);
    let mut e = [DVec3::ZERO; 3];
    for k in 0..3 {
        let (a, b) = (tri[k], tri[(k + 1) % 3]);
        let key = (a.min(b), a.max(b));
        e[k] = *mid_cache.entry(key).or_insert_with(|| {
            let (i, j) = (k, (k + 1) % 3);
            surface_point(surface, 0.5 * (uv[i] + uv[j])) - 0.5 * (p[i] + p[j])
        });
    }
    let cuv = (uv[0] + uv[1] + uv[2]) / 3.0;
    let ec = surface_point(surface, cuv) - (p[0] + p[1] + p[2]) / 3.0;
    // Quadratic model through the vertices (zero) and the edge midpoints:
    // e(l) = 4 (e01 l0 l1 + e12 l1 l2 + e20 l2 l0).
    let model = |l0: f64, l1: f64, l2: f64| 4.0 * (e[0] * l0 * l1 + e[1] * l1 * l2 + e[2] * l2 * l0);
    let mut err = ec.length();
    for k in 0..3 {
        err = err.max(e[k].length());
    }
    for (a, b, c) in [(0.5, 0.25, 0.25), (0.25, 0.5, 0.25), (0.25, 0.25, 0.5)] {
        err = err.max(model(a, b, c).length());
    }
    let mut longest = (0.0f64, None);
    for k in 0..3 {
        let l = p[k].distance(p[(k + 1) % 3]);
        if !con[k] && l > longest.0 {
            longest = (l, Some(k));
        }
    }
    let too_long = (0..3).any(|k| p[k].distance(p[(k + 1) % 3]) > max_edge);
    let bad = err > target || too_long;
    if !bad || !(area2 > 1e-14) {
        return Measure { err, insert: None, bad };
    }
    // Where to insert: the worst interior edge midpoint, or the centroid.
    let mut best = (ec.length(), cuv);
    for k in 0..3 {
        if !con[k] && e[k].length() > best.0 {
            best = (e[k].length(), 0.5 * (uv[k] + uv[(k + 1) % 3]));
        }
    }
    if too_long && err <= target {
        if let (_, Some(k)) = longest {
            best.1 = 0.5 * (uv[k] + uv[(k + 1) % 3]);
        } else {
            best.1 = cuv;
        }
    }
    Measure { err, insert: Some(best.1), bad }
}
