//! The panels: menu bar, the attribute editor (counts, orders, knots, range), the control-point
//! table, the trim-loop list, tessellation controls with statistics, view toggles, and the
//! validation list.

use egui::{Color32, RichText, Ui};
use nurbs_patch::formats::Format;
use nurbs_patch::knots::Direction;

use crate::app::{Command, EditorApp};
use crate::refine;
use crate::state::Selection;
use crate::trims;
use crate::{EXAMPLES, SCENE_EXAMPLES};

/// The top menu bar.
pub fn menu_bar(ui: &mut Ui, app: &mut EditorApp, cmds: &mut Vec<Command>) {
    egui::MenuBar::new().ui(ui, |ui| {
        let rects = &mut app.rects;
        let valid = app.editor.patch().is_some();
        let r = ui.menu_button("File", |ui| {
            let mut item = |ui: &mut Ui, name: &str, text: &str, enabled: bool, cmd: Command| {
                let r = ui.add_enabled(enabled, egui::Button::new(text));
                rects.insert(name.into(), r.rect);
                if r.clicked() {
                    cmds.push(cmd);
                }
            };
            item(ui, "file_open", "Open… (JSON, nsi, RIB, OBJ, USD)", true, Command::Open);
            item(ui, "file_save", "Save JSON", true, Command::SaveJson);
            item(ui, "file_link", "Copy link", true, Command::CopyLink);
            ui.separator();
            item(ui, "file_obj", "Export mesh (OBJ)", valid, Command::ExportObj);
            item(ui, "file_glb", "Export mesh (GLB)", valid, Command::ExportGlb);
            item(ui, "file_png", "Export diagram (PNG)", valid, Command::ExportPng);
        });
        app.rects.insert("menu_file".into(), r.response.rect);
        let rects = &mut app.rects;
        let r = ui.menu_button("Examples", |ui| {
            for (name, _) in EXAMPLES {
                let r = ui.button(*name);
                rects.insert(format!("example_{name}"), r.rect);
                if r.clicked() {
                    cmds.push(Command::LoadExample((*name).to_string()));
                }
            }
            ui.separator();
            ui.weak("Scenes");
            for (name, text) in SCENE_EXAMPLES {
                let r = ui.button(*name);
                rects.insert(format!("scene_example_{name}"), r.rect);
                if r.clicked() {
                    cmds.push(Command::LoadText((*name).to_string(), (*text).to_string()));
                }
            }
        });
        app.rects.insert("menu_examples".into(), r.response.rect);
        let r = ui.add_enabled(app.editor.can_undo(), egui::Button::new("⟲ Undo"));
        app.rects.insert("undo".into(), r.rect);
        if r.clicked() {
            cmds.push(Command::Undo);
        }
        let r = ui.add_enabled(app.editor.can_redo(), egui::Button::new("⟳ Redo"));
        app.rects.insert("redo".into(), r.rect);
        if r.clicked() {
            cmds.push(Command::Redo);
        }
        if ui.button("Fit view").clicked() {
            cmds.push(Command::FitView);
        }
        ui.separator();
        if let Some(e) = &app.editor.load_error {
            ui.colored_label(Color32::RED, e);
        } else if !app.status.is_empty() {
            ui.label(&app.status);
        } else {
            ui.weak("Drop a patch JSON file anywhere to open it.");
        }
    });
}

fn selected(app: &EditorApp, attrs: &[&str]) -> bool {
    app.editor.selection.as_ref().is_some_and(|s| attrs.contains(&s.attribute.as_str()))
}

fn label(ui: &mut Ui, app: &EditorApp, attr: &str, text: &str) {
    let mut t = RichText::new(text);
    if selected(app, &[attr]) {
        t = t.background_color(Color32::from_rgb(0x80, 0x70, 0x10)).color(Color32::WHITE);
    }
    ui.label(t);
}

/// The left side panel: every editor section.
pub fn side(ui: &mut Ui, app: &mut EditorApp) {
    if app.model.is_some() {
        let r = egui::CollapsingHeader::new("Scene")
            .default_open(true)
            .show(ui, |ui| scene_ui(ui, app));
        app.rects.insert("section_scene".into(), r.header_response.rect);
    }
    section(
        ui,
        app,
        "Surface",
        &["nu", "nv", "uorder", "vorder", "umin", "umax", "vmin", "vmax"],
        true,
        surface_ui,
    );
    section(ui, app, "Knot vectors", &["uknot", "vknot"], false, knots_ui);
    section(ui, app, "Control points", &["P", "Pw"], false, points_ui);
    section(
        ui,
        app,
        "Trim loops",
        &[
            "trimcurves",
            "trimcurves.sense",
            "trimcurves.nloops",
            "trimcurves.u",
            "trimcurves.v",
            "trimcurves.w",
            "trimcurves.knot",
            "trimcurves.n",
            "trimcurves.order",
            "trimcurves.min",
            "trimcurves.max",
            "trimcurves.ncurves",
        ],
        true,
        trims_ui,
    );
    section(ui, app, "Tessellation", &[], true, tess_ui);
    section(ui, app, "View", &[], true, view_ui);
}

fn section(
    ui: &mut Ui,
    app: &mut EditorApp,
    title: &str,
    attrs: &[&str],
    open: bool,
    f: fn(&mut Ui, &mut EditorApp),
) {
    let mut h = egui::CollapsingHeader::new(title).default_open(open);
    if selected(app, attrs) {
        h = h.open(Some(true));
    }
    let r = h.show(ui, |ui| f(ui, app));
    app.rects.insert(
        format!("section_{}", title.to_lowercase().replace(' ', "_")),
        r.header_response.rect,
    );
}

/// The open scene's patches (name, valid or not, triangles): click one to edit it.
fn scene_ui(ui: &mut Ui, app: &mut EditorApp) {
    let Some(doc) = app.model.as_ref() else { return };
    let mut cmd = None;
    let mut rects = Vec::new();
    ui.weak(format!("{} ({}), {} patches", doc.file_name, doc.format.name(), doc.rows.len()));
    egui::Grid::new("scene_patches").num_columns(3).show(ui, |ui| {
        for (k, row) in doc.rows.iter().enumerate() {
            let r = ui.selectable_label(doc.active == k, &row.name);
            rects.push((format!("scene_patch_{k}"), r.rect));
            if r.clicked() && doc.active != k {
                cmd = Some(Command::PickPatch(k));
            }
            ui.horizontal(|ui| {
                if row.valid {
                    ui.colored_label(Color32::from_rgb(0x20, 0xa0, 0x40), "✓ valid");
                } else {
                    ui.colored_label(Color32::RED, "✖ invalid")
                        .on_hover_text(row.error.clone().unwrap_or_default());
                }
                if !row.warnings.is_empty() {
                    let amber = Color32::from_rgb(0xc0, 0x80, 0x00);
                    let n = row.warnings.len();
                    ui.colored_label(
                        amber,
                        if n == 1 { "1 warning".into() } else { format!("{n} warnings") },
                    )
                    .on_hover_text(row.warnings.join("\n"));
                }
            });
            ui.label(format!("{} triangles", row.triangles));
            ui.end_row();
        }
    });
    let r = ui.button(format!("Save scene ({})", doc.format.name()));
    rects.push(("scene_save".into(), r.rect));
    if r.clicked() {
        cmd = Some(Command::SaveScene);
    }
    // Any other format: the core's writers, their warnings shown below.
    ui.horizontal(|ui| {
        ui.label("Save as");
        for f in Format::ALL.into_iter().filter(|f| f.is_built()) {
            let r = ui.button(f.name()).on_hover_text(doc.file_name_as(f));
            rects.push((format!("scene_save_{}", f.name()), r.rect));
            if r.clicked() {
                cmd = Some(Command::SaveSceneAs(f));
            }
        }
    });
    if let Some(s) = app.saved_scene.as_ref().filter(|s| !s.warnings.is_empty()) {
        let title = format!("{} warnings saving {}", s.warnings.len(), s.file_name);
        let r = egui::CollapsingHeader::new(
            RichText::new(title).color(Color32::from_rgb(0xc0, 0x80, 0x00)),
        )
        .id_salt("scene_save_warnings")
        .default_open(s.warnings.len() <= 4)
        .show(ui, |ui| {
            for w in &s.warnings {
                ui.label(w);
            }
        });
        rects.push(("scene_save_warnings".into(), r.header_response.rect));
    }
    app.rects.extend(rects);
    model_ui(ui, app);
    if let Some(c) = cmd {
        let ctx = ui.ctx().clone();
        app.run(&ctx, c);
    }
}

/// The model view's switch, its status line and the patches it leaves out.
fn model_ui(ui: &mut Ui, app: &mut EditorApp) {
    let r = ui
        .checkbox(&mut app.model_view, "Model view: the whole scene in 3D")
        .on_hover_text("the scene's merged mesh (welded where it has stitching ids), open edges in red; click a patch to edit it");
    app.rects.insert("model_view".into(), r.rect);
    let Some(m) = app.scene_model.as_ref().filter(|_| app.model_view) else { return };
    ui.label(m.status_line());
    if m.open_edges() > 0 {
        let c = crate::model_view::OPEN_EDGE;
        ui.colored_label(Color32::from_rgb(c[0], c[1], c[2]), "open edges drawn in red");
    }
    for l in &m.left_out {
        ui.colored_label(Color32::RED, format!("left out: {}", l.error));
    }
    if let Some(t) = &m.tess {
        for w in t.warnings.iter().take(5) {
            ui.colored_label(Color32::from_rgb(0xd0, 0x90, 0x20), w.to_string());
        }
    }
}

fn surface_ui(ui: &mut Ui, app: &mut EditorApp) {
    let (nu, nv) = (app.editor.raw().nu, app.editor.raw().nv);
    egui::Grid::new("counts").num_columns(4).show(ui, |ui| {
        for (dir, name, oname) in [(Direction::U, "nu", "uorder"), (Direction::V, "nv", "vorder")] {
            let n = if dir == Direction::U { nu } else { nv };
            label(ui, app, name, name);
            ui.label(n.map_or("—".into(), |x| format!("{x}")));
            let line = if dir == Direction::U { "column" } else { "row" };
            ui.horizontal(|ui| {
                let can = app.line_edit(dir, true).is_some();
                let r = ui.add_enabled(can, egui::Button::new("+")).on_hover_text(format!("add a {line} by knot insertion (shape unchanged)"));
                app.rects.insert(format!("add_{name}"), r.rect);
                if r.clicked() {
                    if let Some(new) = app.line_edit(dir, true).cloned() {
                        app.editor.edit(None, |r| *r = new);
                    }
                }
                let can = app.line_edit(dir, false).is_some();
                let r = ui.add_enabled(can, egui::Button::new("−")).on_hover_text(format!("remove a {line} by removing the interior knot that changes the net least (exact when removable)"));
                app.rects.insert(format!("remove_{name}"), r.rect);
                if r.clicked() {
                    if let Some(new) = app.line_edit(dir, false).cloned() {
                        app.editor.edit(None, |r| *r = new);
                    }
                }
            });
            ui.end_row();
            label(ui, app, oname, oname);
            let o = if dir == Direction::U { app.editor.raw().uorder } else { app.editor.raw().vorder };
            let mut ov = o.unwrap_or(4.0) as i64;
            // A value outside the range is shown as it is, not clamped (drawing must not edit).
            let r = ui.add(
                egui::DragValue::new(&mut ov).range(2..=10).clamp_existing_to_range(false).speed(0.05),
            );
            if r.changed() {
                if let Some(new) = refine::set_order(app.editor.raw(), dir, ov as usize) {
                    app.editor.edit(None, |r| *r = new);
                }
            }
            ui.label("");
            ui.end_row();
        }
    });
    ui.separator();
    ui.label("Active range (empty = the default of D4)");
    egui::Grid::new("range").num_columns(3).show(ui, |ui| {
        let raw = app.editor.raw();
        let range =
            [("umin", raw.umin), ("umax", raw.umax), ("vmin", raw.vmin), ("vmax", raw.vmax)];
        for (name, get) in range {
            label(ui, app, name, name);
            let mut on = get.is_some();
            if ui.checkbox(&mut on, "").changed() {
                let def = app.editor.active_range().map(|(u, v)| match name {
                    "umin" => u[0],
                    "umax" => u[1],
                    "vmin" => v[0],
                    _ => v[1],
                });
                let val = on.then(|| def.unwrap_or(0.0));
                app.editor.edit(None, |r| *range_slot(r, name) = val);
            }
            if let Some(mut x) = get {
                if ui.add(egui::DragValue::new(&mut x).speed(0.005).max_decimals(6)).changed() {
                    app.editor.edit(Some(name), |r| *range_slot(r, name) = Some(x));
                }
            } else {
                ui.weak("default");
            }
            ui.end_row();
        }
    });
}

fn range_slot<'a>(r: &'a mut nurbs_patch::RawPatch, name: &str) -> &'a mut Option<f64> {
    match name {
        "umin" => &mut r.umin,
        "umax" => &mut r.umax,
        "vmin" => &mut r.vmin,
        _ => &mut r.vmax,
    }
}

fn knots_ui(ui: &mut Ui, app: &mut EditorApp) {
    for (dir, name) in [(Direction::U, "uknot"), (Direction::V, "vknot")] {
        let raw = app.editor.raw().clone();
        ui.horizontal(|ui| {
            label(ui, app, name, name);
            if ui.small_button("clamped uniform").clicked() {
                if let Some(new) = refine::regenerate(&raw, dir, true) {
                    app.editor.edit(None, |r| *r = new);
                }
            }
            if ui.small_button("uniform").clicked() {
                if let Some(new) = refine::regenerate(&raw, dir, false) {
                    app.editor.edit(None, |r| *r = new);
                }
            }
        });
        let knots = if dir == Direction::U { raw.uknot.clone() } else { raw.vknot.clone() }
            .unwrap_or_default();
        ui.horizontal_wrapped(|ui| {
            for (i, mut k) in knots.iter().copied().enumerate() {
                let hl = app
                    .editor
                    .selection
                    .as_ref()
                    .is_some_and(|s| s.attribute == name && s.index == Some(i));
                let r = ui.add(egui::DragValue::new(&mut k).speed(0.002).max_decimals(5));
                if hl {
                    ui.painter().rect_stroke(
                        r.rect.expand(1.0),
                        2.0,
                        egui::Stroke::new(2.0, Color32::YELLOW),
                        egui::StrokeKind::Outside,
                    );
                }
                if r.changed() {
                    app.editor.edit(Some(&format!("{name}{i}")), |r| {
                        let v = if dir == Direction::U { &mut r.uknot } else { &mut r.vknot };
                        if let Some(x) = v.as_mut().and_then(|v| v.get_mut(i)) {
                            *x = k;
                        }
                    });
                }
            }
        });
    }
}

fn points_ui(ui: &mut Ui, app: &mut EditorApp) {
    let n = app.editor.point_count();
    let nu = app.editor.raw().nu.filter(|x| *x >= 1.0).unwrap_or(1.0) as usize;
    ui.weak("x, y, z are Euclidean; w is the weight (w ≠ 1 makes the patch rational, Pw).");
    egui::ScrollArea::vertical().max_height(260.0).id_salt("pts").show(ui, |ui| {
        egui::Grid::new("points").num_columns(6).striped(true).show(ui, |ui| {
            ui.label("i,j");
            for h in ["x", "y", "z", "w"] {
                ui.label(h);
            }
            ui.end_row();
            for k in 0..n {
                let Some(mut p) = app.editor.point(k) else { continue };
                let sel = app.selected_point == Some(k)
                    || app.editor.selection.as_ref().is_some_and(|s| {
                        (s.attribute == "P" || s.attribute == "Pw")
                            && s.index.map(|i| i / if s.attribute == "P" { 3 } else { 4 })
                                == Some(k)
                    });
                let t = RichText::new(format!("{},{}", k / nu, k % nu));
                if ui.selectable_label(sel, t).clicked() {
                    app.selected_point = Some(k);
                }
                let mut changed = false;
                for (c, v) in p.iter_mut().enumerate() {
                    let dv = egui::DragValue::new(v).speed(0.01).max_decimals(5);
                    // A weight outside the range (e.g. an invalid 0) is shown, not clamped into it.
                    let dv = if c == 3 {
                        dv.range(0.01..=100.0).clamp_existing_to_range(false)
                    } else {
                        dv
                    };
                    changed |= ui.add(dv).changed();
                }
                if changed {
                    app.editor.set_point(k, p, Some(&format!("table P{k}")));
                }
                ui.end_row();
            }
        });
    });
}

fn trims_ui(ui: &mut Ui, app: &mut EditorApp) {
    let Some(mut loops) = app.editor.loops() else {
        ui.colored_label(Color32::RED, "The trimcurves.* counts do not add up; see the validation panel (undo, or open other JSON).");
        return;
    };
    let mut changed = false;
    let mut delete = None;
    for (li, lp) in loops.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            ui.colored_label(crate::diagram_view::sense_color(lp.sense), format!("loop {li}"));
            ui.label(format!("{} curve(s)", lp.curves.len()));
            let text = if lp.sense == 0 { "sense 0: keep inside" } else { "sense 1: hole" };
            let r = ui.button(text).on_hover_text("toggle the loop's sense");
            app.rects.insert(format!("sense_{li}"), r.rect);
            if r.clicked() {
                lp.sense = 1 - lp.sense.min(1);
                changed = true;
            }
            let r = ui.small_button("✖").on_hover_text("delete this loop");
            app.rects.insert(format!("delete_loop_{li}"), r.rect);
            if r.clicked() {
                delete = Some(li);
            }
        });
    }
    if let Some(li) = delete {
        loops.remove(li);
        changed = true;
    }
    let (ur, vr) = app.editor.active_range().unwrap_or(([0.0, 1.0], [0.0, 1.0]));
    let c = [0.5 * (ur[0] + ur[1]), 0.5 * (vr[0] + vr[1])];
    let size = (ur[1] - ur[0]).min(vr[1] - vr[0]);
    // New loops are placed at a spot that moves with the count, so they do not pile up.
    let k = loops.len() as f64;
    let off = [c[0] + 0.2 * size * (k * 2.1).cos(), c[1] + 0.2 * size * (k * 2.1).sin()];
    ui.horizontal(|ui| {
        let r = ui.button("+ circle");
        app.rects.insert("add_circle".into(), r.rect);
        if r.clicked() {
            loops.push(trims::circle_loop(off, 0.1 * size, 1));
            changed = true;
        }
        let r = ui.button("+ rectangle");
        app.rects.insert("add_rectangle".into(), r.rect);
        if r.clicked() {
            let h = 0.08 * size;
            loops.push(trims::rectangle_loop(
                [off[0] - h, off[1] - h],
                [off[0] + h, off[1] + h],
                1,
            ));
            changed = true;
        }
        let r = ui.button("+ polygon");
        app.rects.insert("add_polygon".into(), r.rect);
        if r.clicked() {
            loops.push(trims::polygon_loop(off, 0.1 * size, 5, 1));
            changed = true;
        }
    });
    ui.weak("Drag trim control points in the diagram view.");
    if changed {
        app.editor.set_loops(&loops, None);
    }
}

fn tess_ui(ui: &mut Ui, app: &mut EditorApp) {
    let size = app.editor.patch().map_or(1.0, crate::preview::model_size);
    let mut tol = app.settings.tolerance_rel * size;
    ui.horizontal(|ui| {
        ui.label("tolerance");
        let r = ui.add(
            egui::Slider::new(&mut tol, (1e-4 * size)..=(5e-2 * size))
                .logarithmic(true)
                .max_decimals(6)
                // Not `Always`: that rounds the shown value to 6 decimals in every frame, and
                // the rounding then moved the tolerance off the core's default 1e-3.
                .clamping(egui::SliderClamping::Edits),
        );
        app.rects.insert("tolerance_slider".into(), r.rect);
        if r.changed() && tol > 0.0 {
            app.settings.tolerance_rel = tol / size;
        }
        let r = ui
            .small_button("default")
            .on_hover_text("the core's default: 1e-3 of the control-box diagonal");
        app.rects.insert("tolerance_default".into(), r.rect);
        if r.clicked() {
            app.settings.tolerance_rel = 1.0e-3;
        }
    });
    ui.horizontal(|ui| {
        ui.label("min angle");
        let r = ui
            .add(egui::Slider::new(&mut app.settings.min_angle, 0.0..=30.0).suffix("°").max_decimals(1))
            .on_hover_text("the smallest angle refinement aims for where the tolerance allows (0: off, fewest triangles)");
        app.rects.insert("min_angle_slider".into(), r.rect);
        let r = ui.small_button("default").on_hover_text("the core's default: 20°");
        app.rects.insert("min_angle_default".into(), r.rect);
        if r.clicked() {
            app.settings.min_angle = nurbs_patch::TessellateOptions::DEFAULT_MIN_ANGLE;
        }
    });
    let m = &app.mesh;
    egui::Grid::new("stats").num_columns(2).show(ui, |ui| {
        ui.label("vertices");
        ui.label(m.positions.len().to_string());
        ui.end_row();
        ui.label("triangles");
        ui.label(m.triangle_count().to_string());
        ui.end_row();
        ui.label("deviation");
        ui.label(format!("{:.3e} (tolerance {:.3e})", m.max_deviation, m.tolerance));
        ui.end_row();
        let t = &app.timings;
        ui.label("re-mesh");
        ui.label(format!("{:.2} ms", t.remesh)).on_hover_text(format!(
            "tessellation {:.2} ms, isoparms {:.2} ms, vertex arrays {:.2} ms",
            t.tessellate, t.isoparms, t.buffers
        ));
        ui.end_row();
        ui.label("validation");
        ui.label(format!("{:.2} ms", t.validate));
        ui.end_row();
        ui.label("UI pass");
        ui.label(format!("{:.2} ms", t.ui)).on_hover_text(format!(
            "panels {:.2} ms, views {:.2} ms (diagram scene {:.2} ms), state {:.2} ms",
            t.panels, t.views, t.scene, t.publish
        ));
        ui.end_row();
        if t.cpu_frame > 0.0 {
            ui.label("frame (CPU)");
            ui.label(format!("{:.2} ms", t.cpu_frame))
                .on_hover_text("the previous frame: UI pass, egui tessellation and GL painting");
            ui.end_row();
        }
    });
    if let Some(e) = &m.error {
        ui.colored_label(Color32::RED, e);
    }
}

fn view_ui(ui: &mut Ui, app: &mut EditorApp) {
    let s = &mut app.settings.show;
    ui.horizontal_wrapped(|ui| {
        for (v, name) in [
            (&mut s.shaded, "shaded"),
            (&mut s.wireframe, "wireframe"),
            (&mut s.control_net, "control net"),
            (&mut s.isoparms, "isoparms"),
            (&mut s.normals, "normals"),
        ] {
            let r = ui.checkbox(v, name);
            app.rects.insert(format!("show_{}", name.replace(' ', "_")), r.rect);
        }
    });
    let r = ui.checkbox(&mut app.settings.mesh_overlay, "mesh overlay in the diagram");
    app.rects.insert("show_overlay".into(), r.rect);
    ui.weak("3D: drag to orbit, shift/right-drag to pan, wheel to zoom; drag the red handles to move control points.");
}

/// The bottom panel: every error and warning of the core; clicking one selects its attribute.
pub fn validation(ui: &mut Ui, app: &mut EditorApp) {
    let report = app.editor.report().clone();
    ui.horizontal(|ui| {
        if report.errors.is_empty() {
            ui.colored_label(Color32::from_rgb(0x40, 0xc0, 0x60), "✔ valid");
        } else {
            ui.colored_label(
                Color32::RED,
                format!("✖ {} error(s): the views show the last valid patch", report.errors.len()),
            );
        }
        if !report.warnings.is_empty() {
            ui.colored_label(
                Color32::from_rgb(0xe0, 0xb0, 0x30),
                format!("{} warning(s)", report.warnings.len()),
            );
        }
    });
    egui::ScrollArea::vertical().id_salt("val").show(ui, |ui| {
        let items = report
            .errors
            .iter()
            .map(|e| (true, e.attribute.clone(), e.index, e.to_string()))
            .chain(
                report
                    .warnings
                    .iter()
                    .map(|w| (false, w.attribute.clone(), w.index, w.to_string())),
            );
        for (k, (is_err, attribute, index, text)) in items.enumerate() {
            let color = if is_err {
                Color32::from_rgb(0xff, 0x70, 0x70)
            } else {
                Color32::from_rgb(0xe0, 0xb0, 0x30)
            };
            let sel = app
                .editor
                .selection
                .as_ref()
                .is_some_and(|s| s.attribute == attribute && s.index == index);
            let r = ui.selectable_label(sel, RichText::new(text).color(color));
            app.rects.insert(format!("issue_{k}"), r.rect);
            if r.clicked() {
                app.editor.selection = Some(Selection { attribute, index, item: Some(k) });
            }
        }
    });
}
