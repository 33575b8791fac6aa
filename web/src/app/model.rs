//! The app's side of the model view ([`crate::model_view`]): when the open scene is
//! re-meshed, its GPU data, the camera fit and the published state.

use std::sync::Arc;

use crate::model_view::{self, Model};
use crate::view3d::{self, GpuData};

use super::{since, EditorApp};

impl EditorApp {
    /// Whether the 3D view shows the model view this frame (a scene is open and it is on).
    #[must_use]
    pub fn model_shown(&self) -> bool {
        self.model_view && self.model.is_some()
    }

    /// Re-meshes the model when a scene is open (shown or not: the scene's list shows its
    /// triangle counts) and the scene (with the document being edited as its active patch),
    /// the tolerance or the smallest angle changed; rebuilds its GPU data when it is shown and
    /// the model or the selected patch changed. While a pointer button is down (a drag of a
    /// control point or a slider) the model keeps its last mesh and is re-meshed when the drag
    /// ends: meshing a whole scene takes longer than a frame.
    pub fn refresh_model(&mut self) {
        let Some(doc) = self.model.as_ref() else { return };
        let key = (
            self.scene_generation,
            self.editor.revision(),
            doc.active,
            self.settings.tolerance_rel.to_bits(),
            self.settings.min_angle.to_bits(),
        );
        let wait = self.pointer_down && self.scene_model.is_some();
        if self.model_key != Some(key) && !wait {
            self.model_key = Some(key);
            let scene = doc.with_active(self.editor.raw());
            let settings = self.mesh_settings();
            let same =
                self.model_built.as_ref().is_some_and(|(s, m)| *s == scene && *m == settings);
            if !same || self.scene_model.is_none() {
                let model = Model::build(&scene, settings);
                self.model_edges = model.open_edge_segments();
                self.scene_model = Some(model);
                self.model_built = Some((scene, settings));
                self.model_rev += 1;
            }
        }
        if !self.model_shown() {
            return;
        }
        if self.model_fit_pending {
            if let Some((lo, hi)) = self.scene_model.as_ref().and_then(Model::bounds) {
                self.settings.camera.fit(lo, hi);
            }
            self.model_fit_pending = false;
        }
        self.refresh_model_gpu();
    }

    fn refresh_model_gpu(&mut self) {
        let (Some(model), Some(doc)) = (self.scene_model.as_ref(), self.model.as_ref()) else {
            return;
        };
        let key = (self.model_rev, doc.active);
        if self.model_gpu_key == Some(key) {
            return;
        }
        self.model_gpu_key = Some(key);
        let t = web_time::Instant::now();
        let size = model.bounds().map_or(1.0, |(lo, hi)| {
            (0..3).map(|c| (hi[c] - lo[c]).powi(2)).sum::<f32>().sqrt().max(1e-6)
        });
        let values = model.triangle_values(Some(doc.active));
        self.model_gpu = Arc::new(GpuData::build(
            (1u64 << 63) + self.frame,
            &model.display,
            &[],
            size * 0.03,
            view3d::Values::PerTriangle(&values),
            Some(model_view::palette_texture()),
        ));
        self.timings.buffers = since(t);
    }

    /// The GPU data and shading the 3D view draws, and whether they are the model's (in the
    /// model view) rather than the patch's.
    pub(super) fn view_data(&self) -> (Arc<GpuData>, view3d::Shade, bool) {
        if self.model_shown() && self.scene_model.is_some() {
            // The per-triangle tint as a colour map (`t = value`).
            let shade = view3d::Shade { mode: 1, map: [1.0, 0.0], ..self.shade() };
            (self.model_gpu.clone(), shade, true)
        } else {
            (self.gpu.clone(), self.shade(), false)
        }
    }

    /// The model's status line over the 3D view's top-left corner.
    pub(super) fn model_overlay(&mut self, ui: &mut egui::Ui, rect: egui::Rect) {
        let Some(m) = self.scene_model.as_ref() else { return };
        let bar = egui::Rect::from_min_size(
            rect.min + egui::vec2(8.0, 6.0),
            egui::vec2(rect.width() - 16.0, 48.0),
        );
        let mut child = ui.new_child(egui::UiBuilder::new().max_rect(bar));
        let frame = egui::Frame::new()
            .fill(child.visuals().panel_fill.gamma_multiply(0.92))
            .corner_radius(4.0)
            .inner_margin(egui::Margin::symmetric(6, 2));
        let r = frame.show(&mut child, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.strong("Model");
                model_view::status_label(ui, m);
                if let Some(w) = m.tess.as_ref().and_then(|t| t.warnings.first()) {
                    ui.colored_label(egui::Color32::RED, w.to_string());
                }
                let names = self.model.as_ref().map(|d| &d.rows);
                let hover = self.model_hover.and_then(|k| names.and_then(|r| r.get(k)));
                if let Some(row) = hover {
                    ui.weak(format!("· {} (click to edit)", row.name));
                }
            });
        });
        self.rects.insert("model_status".into(), r.response.rect);
    }

    /// The model view's part of the published state.
    #[must_use]
    pub fn model_state(&self) -> serde_json::Value {
        let Some(m) = self.scene_model.as_ref().filter(|_| self.model_shown()) else {
            return serde_json::json!({ "shown": false });
        };
        let mesh = m.tess.as_ref().map(|t| &t.mesh.mesh);
        serde_json::json!({
            "shown": true,
            "patches": m.scene_index.len(),
            "sceneIndex": m.scene_index,
            "vertices": mesh.map_or(0, |x| x.positions.len()),
            "triangles": mesh.map_or(0, nurbs_patch::Mesh::triangle_count),
            "trianglesPerPatch": m.triangles_per_patch(),
            "openEdges": m.open_edges(),
            "closed": m.tess.as_ref().is_some_and(|t| t.topology.is_closed()),
            "maxDeviation": m.max_deviation(),
            "tolerance": m.tolerance,
            "ms": m.ms,
            "rev": self.model_rev,
            "status": m.status_line(),
            "leftOut": m.left_out.iter().map(|l| serde_json::json!({"index": l.index, "name": l.name, "error": l.error})).collect::<Vec<_>>(),
            "warnings": m.tess.as_ref().map_or(0, |t| t.warnings.len()),
            "strained": m.strained(),
            "hover": self.model_hover,
        })
    }
}
