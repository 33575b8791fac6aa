//! The trim diagram in (u, v), drawn with egui's painter: the active range, the kept region
//! (the mesh's own uv triangles), the optional mesh overlay, the trim loops (sampled by the core)
//! and their control polygons with draggable control points.

use egui::emath::RectTransform;
use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use nurbs_patch::{Patch, Sense as LoopSense};

use crate::preview::PreviewMesh;
use crate::trims::LoopEdit;

/// The colour of a loop by its sense (kept inside: green; hole: red), as in the core's diagram.
#[must_use]
pub fn sense_color(sense: u8) -> Color32 {
    if sense == 0 { Color32::from_rgb(0x1f, 0x9d, 0x55) } else { Color32::from_rgb(0xd6, 0x3a, 0x3a) }
}

/// What the diagram reports back.
pub struct DiagramOutput {
    /// The view's rect.
    pub rect: Rect,
    /// A trim control point dragged to a new (u, v): (loop, curve, point, uv).
    pub dragged: Option<(usize, usize, usize, [f64; 2])>,
    /// A drag ended.
    pub drag_ended: bool,
    /// Screen positions of the trim control points: (loop, curve, point, centre).
    pub handles: Vec<(usize, usize, usize, Pos2)>,
}

/// Draws the diagram. `patch` is the last valid patch, `loops` the loops being edited.
pub fn ui(
    ui: &mut egui::Ui,
    patch: Option<&Patch>,
    mesh: &PreviewMesh,
    loops: Option<&[LoopEdit]>,
    overlay: bool,
) -> DiagramOutput {
    let (rect, _resp) = ui.allocate_exact_size(ui.available_size(), Sense::hover());
    let mut out = DiagramOutput { rect, dragged: None, drag_ended: false, handles: Vec::new() };
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_rgb(0xf4, 0xf4, 0xf2));
    let Some(patch) = patch else {
        painter.text(rect.center(), egui::Align2::CENTER_CENTER, "no valid patch yet", egui::FontId::proportional(14.0), Color32::GRAY);
        return out;
    };
    let s = patch.surface();
    let (ur, vr) = (s.u_range(), s.v_range());
    // Fit the active range (plus a margin) into the rect, same scale on both axes, v up.
    let (w, h) = (ur.length(), vr.length());
    let margin = 0.08 * w.max(h);
    let (bw, bh) = (w + 2.0 * margin, h + 2.0 * margin);
    let scale = (rect.width() as f64 / bw).min(rect.height() as f64 / bh);
    let size = Vec2::new((bw * scale) as f32, (bh * scale) as f32);
    let screen = Rect::from_center_size(rect.center(), size);
    let uv_rect = Rect::from_min_max(
        Pos2::new((ur.min - margin) as f32, (vr.max + margin) as f32),
        Pos2::new((ur.max + margin) as f32, (vr.min - margin) as f32),
    );
    let to_screen = RectTransform::from_to(uv_rect, screen);
    let from_screen = to_screen.inverse();
    let at = |u: f64, v: f64| to_screen.transform_pos(Pos2::new(u as f32, v as f32));

    // Active range.
    let range = Rect::from_two_pos(at(ur.min, vr.min), at(ur.max, vr.max));
    painter.rect_filled(range, 0.0, Color32::WHITE);
    // Kept region: the mesh's own triangles in (u, v).
    let screen_uv: Vec<Pos2> = mesh.uvs.iter().map(|p| at(f64::from(p[0]), f64::from(p[1]))).collect();
    if !mesh.indices.is_empty() {
        let mut m = egui::Mesh::default();
        for p in &screen_uv {
            m.colored_vertex(*p, Color32::from_rgb(0xbf, 0xd7, 0xf2));
        }
        m.indices = mesh.indices.clone();
        painter.add(Shape::mesh(m));
    }
    if overlay {
        let stroke = Stroke::new(0.5, Color32::from_rgba_unmultiplied(0x30, 0x50, 0x80, 140));
        for t in mesh.indices.chunks_exact(3) {
            let p = [screen_uv[t[0] as usize], screen_uv[t[1] as usize], screen_uv[t[2] as usize]];
            painter.add(Shape::closed_line(p.to_vec(), stroke));
        }
    }
    painter.rect_stroke(range, 0.0, Stroke::new(1.0, Color32::DARK_GRAY), egui::StrokeKind::Middle);

    // The loops as the core evaluates them (last valid patch).
    for lp in patch.loops() {
        let color = sense_color(if lp.sense() == LoopSense::KeepInside { 0 } else { 1 });
        for c in lp.curves() {
            let r = c.range();
            let n = 24 * c.control_points().len().max(2);
            let pts: Vec<Pos2> = (0..=n)
                .map(|k| {
                    let p = c.point(r.lerp(k as f64 / n as f64));
                    at(p.x, p.y)
                })
                .collect();
            painter.add(Shape::line(pts, Stroke::new(2.0, color)));
        }
    }

    // Control polygons and draggable control points of the loops being edited.
    if let Some(loops) = loops {
        for (li, lp) in loops.iter().enumerate() {
            let color = sense_color(lp.sense);
            for (ci, c) in lp.curves.iter().enumerate() {
                let pts: Vec<Pos2> = (0..c.pts.len()).map(|k| { let p = c.point(k); at(p[0], p[1]) }).collect();
                painter.add(Shape::dashed_line(&pts, Stroke::new(1.0, color.gamma_multiply(0.6)), 4.0, 3.0));
                for (k, &pos) in pts.iter().enumerate() {
                    if !rect.contains(pos) {
                        continue;
                    }
                    let id = ui.scope_id().with(("trimcp", li, ci, k));
                    let hr = ui.interact(Rect::from_center_size(pos, Vec2::splat(12.0)), id, Sense::drag());
                    let hot = hr.hovered() || hr.dragged();
                    painter.rect_filled(Rect::from_center_size(pos, Vec2::splat(if hot { 9.0 } else { 7.0 })), 1.0, if hot { Color32::YELLOW } else { color });
                    out.handles.push((li, ci, k, pos));
                    if hr.dragged() {
                        if let Some(ptr) = hr.interact_pointer_pos() {
                            let uv = from_screen.transform_pos(ptr);
                            out.dragged = Some((li, ci, k, [f64::from(uv.x), f64::from(uv.y)]));
                        }
                    }
                    if hr.drag_stopped() {
                        out.drag_ended = true;
                    }
                }
            }
        }
    }
    painter.text(range.left_bottom() + Vec2::new(0.0, 4.0), egui::Align2::LEFT_TOP, format!("u {:.3} .. {:.3}", ur.min, ur.max), egui::FontId::proportional(11.0), Color32::DARK_GRAY);
    painter.text(range.left_top() - Vec2::new(0.0, 4.0), egui::Align2::LEFT_BOTTOM, format!("v {:.3} .. {:.3}", vr.min, vr.max), egui::FontId::proportional(11.0), Color32::DARK_GRAY);
    out
}
