//! What the views draw, computed by the core from the last valid patch: the mesh (with its
//! statistics and timing) and the isoparametric curves at the knots.

use nurbs_patch::Patch;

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
}

impl PreviewMesh {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// The diagonal of the control points' bounding box (the scale of the model).
#[must_use]
pub fn model_size(patch: &Patch) -> f64 {
    let (lo, hi) = patch.surface().control_bounds();
    let d = (hi - lo).length();
    if d.is_finite() && d > 0.0 { d } else { 1.0 }
}

/// A temporary preview until the core's tessellator lands: the untrimmed surface on a grid,
/// evaluated by the core (the trims are not applied).
#[must_use]
pub fn mesh(patch: &Patch, tolerance: f64) -> PreviewMesh {
    let t0 = web_time::Instant::now();
    let s = patch.surface();
    let (ur, vr) = (s.u_range(), s.v_range());
    let n = 48usize;
    let mut m = PreviewMesh { tolerance, ..PreviewMesh::default() };
    for i in 0..=n {
        for j in 0..=n {
            let (u, v) = (ur.lerp(j as f64 / n as f64), vr.lerp(i as f64 / n as f64));
            let p = s.evaluate_unchecked(u, v);
            m.positions.push([p.point.x as f32, p.point.y as f32, p.point.z as f32]);
            m.normals.push([p.normal.x as f32, p.normal.y as f32, p.normal.z as f32]);
            m.uvs.push([u as f32, v as f32]);
        }
    }
    let w = n as u32 + 1;
    for i in 0..n as u32 {
        for j in 0..n as u32 {
            let a = i * w + j;
            m.indices.extend_from_slice(&[a, a + 1, a + w + 1, a, a + w + 1, a + w]);
        }
    }
    m.ms = t0.elapsed().as_secs_f64() * 1000.0;
    m
}

/// The isoparametric curves at the distinct knots inside the active range (both directions), as
/// polylines evaluated by the core.
#[must_use]
pub fn isoparms(patch: &Patch, samples: usize) -> Vec<Vec<[f32; 3]>> {
    let s = patch.surface();
    let (ur, vr) = (s.u_range(), s.v_range());
    let mut out = Vec::new();
    let distinct = |k: &[f64], lo: f64, hi: f64| {
        let mut v: Vec<f64> = k.iter().copied().filter(|&t| t >= lo && t <= hi).collect();
        v.dedup();
        v
    };
    for u in distinct(s.u_knots().knots(), ur.min, ur.max) {
        out.push(
            (0..=samples)
                .map(|k| s.point_unchecked(u, vr.lerp(k as f64 / samples as f64)))
                .map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect(),
        );
    }
    for v in distinct(s.v_knots().knots(), vr.min, vr.max) {
        out.push(
            (0..=samples)
                .map(|k| s.point_unchecked(ur.lerp(k as f64 / samples as f64), v))
                .map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect(),
        );
    }
    out
}
