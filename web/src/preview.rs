//! What the views draw, computed by the core from the last valid patch: the mesh (with its
//! statistics and timing) and the isoparametric curves at the knots.

use std::sync::Arc;

use glam::DVec2;
use nurbs_patch::{Mesh, Patch, TessellateOptions, TrimRegion};

/// The most triangles the editor asks the core for.
pub const MAX_TRIANGLES: usize = 400_000;

/// A display mesh (f32, ready for the GPU) plus the core's statistics.
#[derive(Clone, Debug, Default)]
pub struct PreviewMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Vertex (u, v), in the patch's parameter units.
    pub uvs: Vec<[f32; 2]>,
    /// Triangles, counter-clockwise in (u, v).
    pub indices: Vec<u32>,
    /// The largest distance from the mesh to the surface the core measured (model units).
    pub max_deviation: f64,
    /// The tolerance the mesh was made for.
    pub tolerance: f64,
    /// Milliseconds the core took.
    pub ms: f64,
    /// Why there is no mesh, if there is none.
    pub error: Option<String>,
    /// The core's mesh (for the exports).
    pub core: Option<Arc<Mesh>>,
    /// The trim region the mesh was classified with (reused for the isoparms).
    pub region: Option<Arc<TrimRegion>>,
}

impl PreviewMesh {
    /// The display form (f32) of a core mesh, without the core mesh itself.
    #[must_use]
    pub fn display(m: &Mesh, ms: f64) -> PreviewMesh {
        PreviewMesh {
            positions: m.positions.iter().map(|p| p.map(|x| x as f32)).collect(),
            normals: m.normals.iter().map(|p| p.map(|x| x as f32)).collect(),
            uvs: m.uvs.iter().map(|p| p.map(|x| x as f32)).collect(),
            indices: m.indices.clone(),
            max_deviation: m.max_deviation,
            tolerance: m.tolerance,
            ms,
            ..PreviewMesh::default()
        }
    }

    fn with_core(mut self, m: Mesh) -> Self {
        self.core = Some(Arc::new(m));
        self
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// The scale of the model: the core's [`nurbs_patch::Surface::model_size`] (the diagonal of the
/// control points' bounding box, 1 when that is zero), which the default tolerance is 1e-3 of.
#[must_use]
pub fn model_size(patch: &Patch) -> f64 {
    patch.surface().model_size()
}

/// Tessellates `patch` to `tolerance` (absolute, model units) with the core, aiming for
/// triangles no sharper than `min_angle` degrees where the tolerance allows (0: off).
#[must_use]
pub fn mesh(patch: &Patch, tolerance: f64, min_angle: f64) -> PreviewMesh {
    let t0 = web_time::Instant::now();
    // Bounded so that a tiny tolerance on a big patch cannot stall the page.
    let opts = TessellateOptions::DEFAULT
        .with_tolerance(tolerance)
        .with_max_triangles(MAX_TRIANGLES)
        .with_min_angle(min_angle);
    let result = nurbs_patch::tessellate::tessellate_with_region(patch, &opts);
    let ms = t0.elapsed().as_secs_f64() * 1000.0;
    match result {
        Ok((m, region)) => PreviewMesh {
            core: None,
            region: Some(Arc::new(region)),
            ..PreviewMesh::display(&m, ms)
        }
        .with_core(m),
        Err(e) => {
            PreviewMesh { error: Some(e.to_string()), tolerance, ms, ..PreviewMesh::default() }
        }
    }
}

/// Bisection steps that place an isoparm's cut at the kept region's boundary (to 2^-10 of a
/// sample step).
const CUT_STEPS: usize = 10;

/// The isoparametric curves at the distinct knots inside the active range (both directions),
/// evaluated by the core and cut to the kept region (the core's D6 classification, `region`).
/// Each curve is sampled `per_span` times per knot span along it (at least 24, at most 160
/// times); where a sample's classification changes, the cut is found by bisection, so the
/// curves end at the trim boundary rather than at the nearest sample.
#[must_use]
pub fn isoparms(patch: &Patch, per_span: usize, region: Option<&TrimRegion>) -> Vec<Vec<[f32; 3]>> {
    let s = patch.surface();
    isoparms_uv(patch, per_span, region)
        .iter()
        .map(|line| {
            line.iter()
                .map(|q| {
                    let p = s.point_unchecked(q.x, q.y);
                    [p.x as f32, p.y as f32, p.z as f32]
                })
                .collect()
        })
        .collect()
}

/// The pieces of [`isoparms`] in (u, v), before they are evaluated on the surface.
#[must_use]
pub fn isoparms_uv(patch: &Patch, per_span: usize, region: Option<&TrimRegion>) -> Vec<Vec<DVec2>> {
    let s = patch.surface();
    let (ur, vr) = (s.u_range(), s.v_range());
    let mut out = Vec::new();
    let distinct = |k: &[f64], lo: f64, hi: f64| {
        let mut v: Vec<f64> = k.iter().copied().filter(|&t| t >= lo && t <= hi).collect();
        v.dedup();
        v
    };
    let (uk, vk) = (
        distinct(s.u_knots().knots(), ur.min, ur.max),
        distinct(s.v_knots().knots(), vr.min, vr.max),
    );
    let samples_along = |k: &[f64]| (per_span * k.len().saturating_sub(1)).clamp(24, 160);
    let mut trace = |samples: usize, uv: &dyn Fn(f64) -> DVec2| {
        let kept = |t: f64| region.is_none_or(|r| r.contains(uv(t)));
        let point = |t: f64| uv(t);
        let mut cur: Vec<DVec2> = Vec::new();
        let mut prev: Option<(f64, bool)> = None;
        for k in 0..=samples {
            let t = k as f64 / samples as f64;
            let here = kept(t);
            if let Some((t0, was)) = prev {
                if was != here {
                    // The boundary lies between t0 and t: bisect to it, keep the kept side.
                    let (mut a, mut b) = (t0, t);
                    for _ in 0..CUT_STEPS {
                        let m = 0.5 * (a + b);
                        if kept(m) == was {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    if was {
                        cur.push(point(a));
                        if cur.len() > 1 {
                            out.push(std::mem::take(&mut cur));
                        }
                        cur.clear();
                    } else {
                        cur.push(point(b));
                    }
                }
            }
            if here {
                cur.push(point(t));
            }
            prev = Some((t, here));
        }
        if cur.len() > 1 {
            out.push(cur);
        }
    };
    let nv = samples_along(&vk);
    for &u in &uk {
        trace(nv, &|t| DVec2::new(u, vr.lerp(t)));
    }
    let nu = samples_along(&uk);
    for &v in &vk {
        trace(nu, &|t| DVec2::new(ur.lerp(t), v));
    }
    out
}
