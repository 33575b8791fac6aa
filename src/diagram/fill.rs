//! The mesh side of the diagram: the uv triangles of the mesh that
//! [`crate::tessellate::tessellate`] makes (for [`super::FillSource::Mesh`] and the wireframe),
//! and the automatic tolerance. The D6 classification itself, [`crate::trim::TrimRegion`], is
//! never re-implemented here.

use std::collections::HashSet;

use glam::DVec2;

use super::scene::Viewport;
use crate::model::Patch;
use crate::tessellate::{tessellate, TessellateError, TessellateOptions};
use crate::trim::{TrimRegion, MAX_FLAT_POINTS};

/// Triangle budget of a diagram's mesh; above it the tolerance is relaxed.
const MAX_DIAGRAM_TRIANGLES: usize = 1_000_000;
/// Retries with a 4× coarser tolerance when the budget is exceeded.
const RETRIES: usize = 3;

/// The kept region as the mesh's uv triangles, and the mesh's unique edges (for the wireframe).
pub(crate) struct KeptFill {
    /// Triangles in (u, v), counter-clockwise.
    pub triangles: Vec<[DVec2; 3]>,
    /// Unique edges in (u, v).
    pub edges: Vec<[DVec2; 2]>,
    /// The tessellation tolerance used.
    pub tolerance: f64,
}

/// The automatic tolerance: about half a pixel, i.e. half the control-point bounding-box
/// diagonal divided by the plot's larger side in pixels.
pub(crate) fn auto_tolerance(patch: &Patch, vp: &Viewport) -> f64 {
    let (lo, hi) = patch.surface().control_bounds();
    let diag = lo.distance(hi);
    let px = (vp.plot[2] - vp.plot[0]).max(vp.plot[3] - vp.plot[1]).max(1.0);
    let t = 0.5 * diag / px;
    if t.is_finite() && t > 0.0 {
        t
    } else {
        1e-3
    }
}

/// Fewest polyline points the kept-region fill may use, however small the plot.
const MIN_REGION_POINTS: usize = 4096;

/// The kept region of the fill, flattened to `tolerance` with at most one polyline point per
/// pixel of the plot (at least [`MIN_REGION_POINTS`]): more cannot show, and a tolerance far
/// below a pixel, or one f64 cannot reach, no longer spends all of [`MAX_FLAT_POINTS`]. With a
/// note when flattening stopped there, coarser than the tolerance.
pub(crate) fn kept_region(
    patch: &Patch,
    tolerance: f64,
    vp: &Viewport,
) -> (TrimRegion, Option<String>) {
    let [x0, y0, x1, y1] = vp.plot;
    let pixels = (x1 - x0).max(1.0) * (y1 - y0).max(1.0);
    let limit = (pixels as usize).clamp(MIN_REGION_POINTS, MAX_FLAT_POINTS);
    let mut budget = limit;
    let region = TrimRegion::with_budget(patch, tolerance, &mut budget);
    let note = (budget == 0).then(|| {
        format!("kept-region fill coarser than its tolerance: loops flattened to {limit} points (one per pixel of the plot)")
    });
    (region, note)
}

/// Tessellates `patch` and returns its uv triangles; `Err` carries a note for the caller.
pub(crate) fn kept_fill(patch: &Patch, tolerance: f64) -> Result<KeptFill, String> {
    let mut tol = tolerance;
    let mut attempt = 0;
    let mesh = loop {
        let opts = TessellateOptions::DEFAULT
            .with_tolerance(tol)
            .with_max_triangles(MAX_DIAGRAM_TRIANGLES);
        match tessellate(patch, &opts) {
            Ok(m) => break m,
            Err(TessellateError::TooManyTriangles { .. }) if attempt < RETRIES => {
                attempt += 1;
                tol *= 4.0;
            }
            Err(e) => return Err(format!("kept-region fill unavailable: {e}")),
        }
    };
    let uv = |i: u32| mesh.uvs.get(i as usize).map(|p| DVec2::new(p[0], p[1]));
    let mut triangles = Vec::with_capacity(mesh.indices.len() / 3);
    let mut seen = HashSet::new();
    let mut edges = Vec::new();
    for t in mesh.indices.chunks_exact(3) {
        let (Some(a), Some(b), Some(c)) = (uv(t[0]), uv(t[1]), uv(t[2])) else { continue };
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            continue;
        }
        triangles.push([a, b, c]);
        for (i, j, p, q) in [(t[0], t[1], a, b), (t[1], t[2], b, c), (t[2], t[0], c, a)] {
            if seen.insert((i.min(j), i.max(j))) {
                edges.push([p, q]);
            }
        }
    }
    Ok(KeptFill { triangles, edges, tolerance: tol })
}
