//! The model view (#17 item 4, #19 item 1): the whole open scene in 3D as the core's scene
//! tessellation makes it ([`nurbs_patch::weld::tessellate_patches`]: welded where the scene has
//! stitching attributes, the per-patch meshes merged where it has none), each patch tinted,
//! the selected one highlighted, and the merged mesh's open edges (the core's
//! [`nurbs_patch::weld::Topology`]) drawn over it. Invalid patches, and patches the core could
//! not mesh, are left out and listed with their errors.
//!
//! This module holds no geometry rule of its own: meshing, welding and the open-edge test are
//! the core's; what is here is which patches go in, their tints and the picking of a patch.

use glam::DVec3;
use nurbs_patch::scene::Scene;
use nurbs_patch::weld::{self, SceneOptions, SceneTessellation};
use nurbs_patch::{Patch, TessellateOptions};

use crate::pick;
use crate::preview::{self, PreviewMesh};
use crate::scene_list::MeshSettings;

/// Tints of the patches (RGB), one after another; the selected patch is [`SELECTED`].
pub const TINTS: [[u8; 3]; 10] = [
    [0x5b, 0x8f, 0xd6],
    [0x6c, 0xbf, 0x84],
    [0xb4, 0x8e, 0xd8],
    [0x4f, 0xb8, 0xc0],
    [0x98, 0xb8, 0x98],
    [0x8c, 0xa6, 0x4e],
    [0xd8, 0x8e, 0xb8],
    [0x7a, 0x86, 0xc8],
    [0xa8, 0xc4, 0xd8],
    [0x9c, 0x9c, 0x9c],
];
/// The selected patch's colour.
pub const SELECTED: [u8; 3] = [0xff, 0xe0, 0x60];
/// The colour of the open edges drawn over the model.
pub const OPEN_EDGE: [u8; 3] = [0xff, 0x20, 0x20];

/// A patch left out of the model, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct LeftOut {
    /// Its index in the scene.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// The first error: validation, or the core's tessellation error.
    pub error: String,
}

/// The model of an open scene: the core's scene tessellation of its valid patches.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// The core's result (`None` when no patch could be meshed).
    pub tess: Option<SceneTessellation>,
    /// The scene index of each patch of [`SceneTessellation::mesh`] (in its order).
    pub scene_index: Vec<usize>,
    /// The patches left out.
    pub left_out: Vec<LeftOut>,
    /// The tolerance the scene was meshed to (one for all its patches).
    pub tolerance: f64,
    /// Milliseconds of the core's validation and tessellation.
    pub ms: f64,
    /// The merged mesh for the GPU (f32).
    pub display: PreviewMesh,
}

/// The tessellation options of the model: the editor's smallest angle and triangle bound per
/// patch, one tolerance `tolerance` for the whole scene. One thread: the result is the same for
/// any count, and the page has one.
#[must_use]
pub fn options(tolerance: Option<f64>, mesh: MeshSettings) -> SceneOptions {
    let mut t = TessellateOptions::DEFAULT
        .with_max_triangles(preview::MAX_TRIANGLES)
        .with_min_angle(mesh.min_angle);
    t.tolerance = tolerance;
    SceneOptions::DEFAULT.with_tessellate(t).with_threads(1)
}

/// The scene's tolerance at the editor's relative tolerance: the core's scene default
/// ([`weld::scene_tolerance`], 1e-3 of the scene's size) scaled to `tolerance_rel`, so the
/// editor's default 1e-3 is the core's default exactly.
#[must_use]
pub fn tolerance(patches: &[&Patch], tolerance_rel: f64) -> f64 {
    weld::scene_tolerance(patches) * (tolerance_rel / 1.0e-3)
}

impl Model {
    /// Validates and meshes `scene` with the core. A patch the core cannot mesh is left out
    /// and the rest meshed again.
    #[must_use]
    pub fn build(scene: &Scene, mesh: MeshSettings) -> Model {
        let t0 = web_time::Instant::now();
        let report = scene.validate();
        let mut model = Model::default();
        let mut valid: Vec<(usize, &str, &Patch)> = Vec::new();
        for (k, r) in report.patches.iter().enumerate() {
            let error = match (&r.result, r.patch.read_errors.first()) {
                (_, Some(e)) => r.patch.describe_error(e),
                (Ok(p), None) => {
                    valid.push((k, r.patch.name.as_str(), p));
                    continue;
                }
                (Err(rep), None) => {
                    rep.errors.first().map_or("invalid".into(), |e| r.patch.describe_error(e))
                }
            };
            model.left_out.push(LeftOut { index: k, name: r.patch.name.clone(), error });
        }
        while !valid.is_empty() {
            let ps: Vec<&Patch> = valid.iter().map(|v| v.2).collect();
            model.tolerance = tolerance(&ps, mesh.tolerance_rel);
            let named: Vec<(&str, &Patch)> = valid.iter().map(|v| (v.1, v.2)).collect();
            match weld::tessellate_patches(&named, &options(Some(model.tolerance), mesh)) {
                Ok(t) => {
                    model.scene_index = valid.iter().map(|v| v.0).collect();
                    model.display = PreviewMesh::display(&t.mesh.mesh, 0.0);
                    model.tess = Some(t);
                    break;
                }
                Err(e) => {
                    let at = e.patch.as_ref().and_then(|n| valid.iter().position(|v| v.1 == n));
                    let Some(at) = at else {
                        // An option error: nothing can be meshed.
                        model.left_out.push(LeftOut {
                            index: usize::MAX,
                            name: String::new(),
                            error: e.to_string(),
                        });
                        break;
                    };
                    let (index, name, _) = valid.remove(at);
                    let error = e.error.to_string();
                    model.left_out.push(LeftOut { index, name: name.to_owned(), error });
                }
            }
        }
        model.left_out.sort_by_key(|l| l.index);
        model.ms = t0.elapsed().as_secs_f64() * 1000.0;
        model
    }

    /// The number of open edges of the merged mesh.
    #[must_use]
    pub fn open_edges(&self) -> usize {
        self.tess.as_ref().map_or(0, |t| t.topology.open_edges.len())
    }

    /// The largest deviation of any patch's mesh from its own surface.
    #[must_use]
    pub fn max_deviation(&self) -> f64 {
        self.tess.as_ref().map_or(0.0, |t| t.deviations.iter().copied().fold(0.0, f64::max))
    }

    /// Triangles of each patch of the model (in [`Model::scene_index`] order).
    #[must_use]
    pub fn triangles_per_patch(&self) -> Vec<usize> {
        self.tess
            .as_ref()
            .map_or_else(Vec::new, |t| t.mesh.triangle_ranges().iter().map(|r| r.1).collect())
    }

    /// Triangles of the scene's patch `k` in the model (`None`: left out, or no model): what
    /// the scene's list shows.
    #[must_use]
    pub fn triangles_of(&self, k: usize) -> Option<usize> {
        let at = self.scene_index.iter().position(|&i| i == k)?;
        self.triangles_per_patch().get(at).copied()
    }

    /// Whether the weld is strained: the core warned (uses of an edge that disagree beyond the
    /// tolerance, ...) or a patch's mesh is further than the tolerance from its surface.
    #[must_use]
    pub fn strained(&self) -> bool {
        let warned = self.tess.as_ref().is_some_and(|t| !t.warnings.is_empty());
        warned || self.max_deviation() > self.tolerance
    }

    /// The status line: patches, vertices, triangles, open edges, worst deviation / tolerance,
    /// time.
    #[must_use]
    pub fn status_line(&self) -> String {
        let Some(t) = &self.tess else {
            return format!("no model: {} patches left out", self.left_out.len());
        };
        let m = &t.mesh.mesh;
        let out = if self.left_out.is_empty() {
            String::new()
        } else {
            format!(" ({} left out)", self.left_out.len())
        };
        format!(
            "{} patches{out}, {} vertices, {} triangles, {} open edges, deviation {:.3e} / {:.3e}, {:.0} ms",
            self.scene_index.len(),
            m.positions.len(),
            m.triangle_count(),
            self.open_edges(),
            self.max_deviation(),
            self.tolerance,
            self.ms
        )
    }

    /// Per triangle, its colour's coordinate in [`palette_texture`]: the tint of its patch, or
    /// [`SELECTED`] for the patch with scene index `selected`.
    #[must_use]
    pub fn triangle_values(&self, selected: Option<usize>) -> Vec<f32> {
        let n = (TINTS.len() + 1) as f32;
        let Some(t) = &self.tess else { return Vec::new() };
        t.mesh
            .triangle_patch
            .iter()
            .map(|&p| {
                let scene = self.scene_index.get(p as usize).copied();
                let slot = if scene.is_some() && scene == selected {
                    TINTS.len()
                } else {
                    p as usize % TINTS.len()
                };
                (slot as f32 + 0.5) / n
            })
            .collect()
    }

    /// The open edges as segments (model coordinates).
    #[must_use]
    pub fn open_edge_segments(&self) -> Vec<[[f64; 3]; 2]> {
        let Some(t) = &self.tess else { return Vec::new() };
        let p = &t.mesh.mesh.positions;
        t.topology.open_edges.iter().map(|e| [p[e[0] as usize], p[e[1] as usize]]).collect()
    }

    /// The scene index of the patch the ray `o + t d` first hits.
    #[must_use]
    pub fn pick(&self, o: DVec3, d: DVec3) -> Option<usize> {
        let t = self.tess.as_ref()?;
        let (tri, ..) = pick::hit_mesh(&t.mesh.mesh, o, d)?;
        let p = *t.mesh.triangle_patch.get(tri)?;
        self.scene_index.get(p as usize).copied()
    }

    /// The bounding box of the merged mesh.
    #[must_use]
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let ps = &self.display.positions;
        let first = *ps.first()?;
        Some(ps.iter().fold((first, first), |(lo, hi), p| {
            (std::array::from_fn(|c| lo[c].min(p[c])), std::array::from_fn(|c| hi[c].max(p[c])))
        }))
    }
}

/// The status line as a label, red when the weld is strained ([`Model::strained`]).
pub fn status_label(ui: &mut egui::Ui, m: &Model) {
    let t = egui::RichText::new(m.status_line());
    ui.label(if m.strained() { t.color(egui::Color32::RED) } else { t });
}

/// The colour-map texture (RGBA texels) of the tints, then [`SELECTED`].
#[must_use]
pub fn palette_texture() -> Vec<u8> {
    TINTS.iter().chain([&SELECTED]).flat_map(|c| [c[0], c[1], c[2], 255]).collect()
}
