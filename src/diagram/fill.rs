//! The kept-region fill: the uv triangles of the mesh the tessellator makes, so the diagram shows
//! exactly what the mesh covers (the same D6 classification, never re-implemented here).

use glam::DVec2;

use super::scene::Viewport;
use crate::model::Patch;

/// The kept region as the mesh's uv triangles, and the mesh's unique edges (for the wireframe).
pub(crate) struct KeptFill {
    /// Triangles in (u, v), counter-clockwise.
    pub triangles: Vec<[DVec2; 3]>,
    /// Unique edges in (u, v).
    pub edges: Vec<[DVec2; 2]>,
    /// The tessellation tolerance used.
    #[allow(dead_code)]
    pub tolerance: f64,
}

/// Tessellates `patch` and returns its uv triangles; `Err` carries a note for the caller.
pub(crate) fn kept_fill(_patch: &Patch, _tolerance: Option<f64>, _vp: &Viewport) -> Result<KeptFill, String> {
    Err("kept-region fill: the tessellator is not available yet".into())
}
