//! Native tests of the editor's state logic: edits, undo/redo, invalid states, the shape-keeping
//! row/column edits (checked against the core's evaluation of the unedited surface), and the UI
//! run headless through `egui::Context::run_ui` with real pointer events.

use nurbs_patch::knots::Direction;
use nurbs_patch::model::KnotVector;
use nurbs_patch::Patch;
use nurbs_patch_editor::app::{example, EditorApp, Settings};
use nurbs_patch_editor::refine;
use nurbs_patch_editor::state::Editor;
use nurbs_patch_editor::trims;

mod support;
use support::frame;

fn bicubic() -> Editor {
    Editor::from_json(example("trimmed-bicubic.json").expect("bundled example")).expect("json")
}

/// Max distance between two valid patches' surfaces on a grid over the first one's range.
fn surface_distance(a: &Patch, b: &Patch) -> f64 {
    let (sa, sb) = (a.surface(), b.surface());
    let (ur, vr) = (sa.u_range(), sa.v_range());
    let mut d: f64 = 0.0;
    for i in 0..=20 {
        for j in 0..=20 {
            let (u, v) = (ur.lerp(j as f64 / 20.0), vr.lerp(i as f64 / 20.0));
            let p = sa.evaluate(u, v).unwrap().point;
            let q = sb.evaluate(u, v).unwrap().point;
            d = d.max((p - q).length());
        }
    }
    d
}

#[test]
fn bundled_example_is_valid_and_has_two_loops() {
    let e = bicubic();
    assert!(e.is_valid(), "{}", e.report());
    let loops = e.loops().unwrap();
    assert_eq!(loops.len(), 2);
    assert_eq!(e.patch().unwrap().loops().len(), 2);
}

#[test]
fn toggle_sense_undo_redo() {
    let mut e = bicubic();
    let before = e.loops().unwrap()[1].sense;
    e.toggle_sense(1);
    assert_eq!(e.loops().unwrap()[1].sense, 1 - before);
    assert_eq!(e.raw().trim.sense.as_ref().unwrap()[1], f64::from(1 - before));
    assert!(e.can_undo());
    e.undo();
    assert_eq!(e.loops().unwrap()[1].sense, before);
    assert!(e.can_redo());
    e.redo();
    assert_eq!(e.loops().unwrap()[1].sense, 1 - before);
    // A new edit clears the redo stack.
    e.undo();
    e.toggle_sense(0);
    assert!(!e.can_redo());
}

#[test]
fn invalid_edit_keeps_last_valid_patch_and_names_the_attribute() {
    let mut e = bicubic();
    let good = e.patch().unwrap().clone();
    let rev = e.patch_revision();
    // Decreasing knots are invalid.
    e.edit(None, |r| r.uknot.as_mut().unwrap()[5] = 0.1);
    assert!(!e.is_valid());
    assert!(e.report().errors.iter().any(|x| x.attribute == "uknot"), "{}", e.report());
    assert_eq!(e.patch_revision(), rev, "the shown patch must not change");
    assert_eq!(e.patch().unwrap(), &good);
    // A wrong-length P is also an error; NaN never reaches the views.
    e.edit(None, |r| r.p.as_mut().unwrap().truncate(7));
    assert!(!e.is_valid());
    assert_eq!(e.point(3), None);
    e.undo();
    e.undo();
    assert!(e.is_valid());
    assert_eq!(e.patch().unwrap().raw(), good.raw());
}

#[test]
fn not_json_leaves_the_document_unchanged() {
    let mut e = bicubic();
    let raw = e.raw().clone();
    assert!(!e.load_json("bad.json", "{ not json"));
    assert!(e.load_error.as_deref().unwrap().contains("bad.json"));
    assert_eq!(e.raw(), &raw);
    assert!(!e.load_json("arr.json", "[1, 2]"));
    assert_eq!(e.raw(), &raw);
}

#[test]
fn coalesced_edits_are_one_undo_step() {
    let mut e = bicubic();
    let p0 = e.point(7).unwrap();
    for k in 1..=5 {
        e.set_point(7, [p0[0], p0[1], p0[2] + 0.1 * f64::from(k), 1.0], Some("drag P7"));
    }
    e.end_coalesce();
    assert!((e.point(7).unwrap()[2] - (p0[2] + 0.5)).abs() < 1e-12);
    e.undo();
    assert_eq!(e.point(7).unwrap(), p0);
    assert!(!e.can_undo());
}

#[test]
fn weight_edit_makes_pw_and_is_rational() {
    let mut e = bicubic();
    let p = e.point(14).unwrap();
    let q = e.patch().unwrap().clone();
    e.set_point(14, [p[0], p[1], p[2], 3.0], None);
    assert!(e.is_valid(), "{}", e.report());
    assert!(e.raw().p.is_none() && e.raw().pw.is_some());
    // Homogeneous storage (D3): x*w at index 4*14.
    assert!((e.raw().pw.as_ref().unwrap()[4 * 14] - 3.0 * p[0]).abs() < 1e-12);
    let back = e.point(14).unwrap();
    for (a, b) in back.iter().zip([p[0], p[1], p[2], 3.0]) {
        assert!((a - b).abs() < 1e-12, "{back:?}");
    }
    // A heavier weight pulls the surface toward that control point.
    let s_old = q.surface();
    let s_new = e.patch().unwrap().surface();
    let (u, v) = (0.5, 0.4);
    let cp = glam::DVec3::new(p[0], p[1], p[2]);
    let d_old = (s_old.evaluate(u, v).unwrap().point - cp).length();
    let d_new = (s_new.evaluate(u, v).unwrap().point - cp).length();
    assert!(d_new < d_old, "{d_new} !< {d_old}");
    // All weights 1 except one: the corner is still interpolated (clamped knots).
    let corner = s_new.evaluate(0.0, 0.0).unwrap().point;
    assert!((corner - s_new.control_point(0, 0)).length() < 1e-12);
}

#[test]
fn adding_a_column_or_row_keeps_the_shape() {
    let e = bicubic();
    let a = e.patch().unwrap().clone();
    for dir in [Direction::U, Direction::V] {
        let raw = refine::add_line(e.raw(), dir).expect("consistent");
        let b = Patch::from_raw(raw.clone()).expect("valid after insertion");
        match dir {
            Direction::U => assert_eq!(b.surface().nu(), 7),
            Direction::V => assert_eq!(b.surface().nv(), 7),
        }
        assert!(surface_distance(&a, &b) < 1e-12, "{dir:?}");
        // Removing it again is exact (the inserted knot is removable) and restores the net.
        let back = refine::remove_line(&raw, dir).expect("removable");
        let c = Patch::from_raw(back.clone()).unwrap();
        assert!(surface_distance(&a, &c) < 1e-9);
        for (x, y) in back.p.as_ref().unwrap().iter().zip(e.raw().p.as_ref().unwrap()) {
            assert!((x - y).abs() < 1e-9);
        }
    }
}

#[test]
fn rational_insertion_keeps_the_shape() {
    let mut e = bicubic();
    e.set_point(8, [1.0, 0.9, 0.7, 2.5], None);
    let a = e.patch().unwrap().clone();
    let raw = refine::add_line(e.raw(), Direction::U).unwrap();
    let b = Patch::from_raw(raw).unwrap();
    assert!(surface_distance(&a, &b) < 1e-12);
}

#[test]
fn remove_at_a_bezier_is_refused() {
    let e = Editor::from_json(example("bicubic.json").unwrap()).unwrap();
    let raw = e.raw();
    if raw.nu == raw.uorder {
        assert!(refine::remove_line(raw, Direction::U).is_none());
    }
}

#[test]
fn knot_generators_match_closed_forms() {
    let k = KnotVector::clamped_uniform(6, 4, 0.0, 1.0);
    let want = [0.0, 0.0, 0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 1.0, 1.0];
    assert_eq!(k.len(), want.len());
    for (a, b) in k.iter().zip(want) {
        assert!((a - b).abs() < 1e-15);
    }
    // Uniform: equal steps, valid range [k[order-1], k[n]] = [a, b].
    let u = KnotVector::uniform(6, 4, 2.0, 5.0);
    assert_eq!(u.len(), 10);
    assert!((u[3] - 2.0).abs() < 1e-12 && (u[6] - 5.0).abs() < 1e-12);
    for w in u.windows(2) {
        assert!((w[1] - w[0] - 1.0).abs() < 1e-12);
    }
    // Regenerating the example's u knots as uniform keeps it valid (range unchanged).
    let e = bicubic();
    let raw = refine::regenerate(e.raw(), Direction::U, false).unwrap();
    let p = Patch::from_raw(raw).expect("valid with uniform knots");
    assert_eq!(p.surface().u_range(), e.patch().unwrap().surface().u_range());
}

#[test]
fn added_loops_are_valid_and_exact() {
    let mut e = bicubic();
    let mut loops = e.loops().unwrap();
    loops.push(trims::circle_loop([0.3, 0.7], 0.1, 1));
    loops.push(trims::rectangle_loop([0.65, 0.15], [0.8, 0.3], 1));
    loops.push(trims::polygon_loop([0.7, 0.7], 0.08, 5, 1));
    e.set_loops(&loops, None);
    assert!(e.is_valid(), "{}", e.report());
    let patch = e.patch().unwrap();
    assert_eq!(patch.loops().len(), 5);
    // The circle, as evaluated by the core, is at distance r from its centre everywhere.
    let c = &patch.loops()[2].curves()[0];
    for k in 0..=40 {
        let p = c.point(c.range().lerp(f64::from(k) / 40.0));
        assert!(((p - glam::DVec2::new(0.3, 0.7)).length() - 0.1).abs() < 1e-12);
    }
    // Round trip of the attribute regrouping.
    assert_eq!(trims::loops_from_raw(&trims::loops_to_raw(&loops)).unwrap(), loops);
    // Deleting every loop removes all trimcurves attributes.
    e.set_loops(&[], None);
    assert!(e.is_valid());
    assert!(!e.raw().trim.any_present());
}

// ----- the UI, headless -----

fn click(ctx: &egui::Context, app: &mut EditorApp, name: &str) {
    let r = app.rects[name];
    let pos = r.center();
    frame(ctx, app, vec![egui::Event::PointerMoved(pos)]);
    let b = |pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    frame(ctx, app, vec![b(true)]);
    frame(ctx, app, vec![b(false)]);
}

/// The editor with its default settings after two headless frames (laid out, meshed).
fn ready_app() -> (egui::Context, EditorApp) {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(Settings::default());
    frame(&ctx, &mut app, vec![]);
    frame(&ctx, &mut app, vec![]);
    (ctx, app)
}

#[test]
fn headless_ui_shows_a_mesh_and_a_click_toggles_a_sense() {
    let (ctx, mut app) = ready_app();
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["ready"], true);
    assert_eq!(state["valid"], true);
    assert!(state["triangles"].as_u64().unwrap() > 50, "{}", state["triangles"]);
    assert!(state["rects"]["view3d"].is_array() && state["rects"]["sense_1"].is_array());
    let s0 = app.editor.loops().unwrap()[1].sense;
    click(&ctx, &mut app, "sense_1");
    assert_eq!(app.editor.loops().unwrap()[1].sense, 1 - s0);
    click(&ctx, &mut app, "undo");
    assert_eq!(app.editor.loops().unwrap()[1].sense, s0);
}

#[test]
fn headless_ui_drag_of_a_control_point_moves_it() {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(Settings::default());
    for _ in 0..3 {
        frame(&ctx, &mut app, vec![]);
    }
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    let h = &state["handles3d"].as_array().unwrap()[14];
    let (k, x, y) = (
        h[0].as_u64().unwrap() as usize,
        h[1].as_f64().unwrap() as f32,
        h[2].as_f64().unwrap() as f32,
    );
    let before = app.editor.point(k).unwrap();
    let start = egui::pos2(x, y);
    let b = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    frame(&ctx, &mut app, vec![egui::Event::PointerMoved(start)]);
    frame(&ctx, &mut app, vec![b(start, true)]);
    for s in 1..=10 {
        frame(
            &ctx,
            &mut app,
            vec![egui::Event::PointerMoved(start + egui::vec2(0.0, -6.0 * s as f32))],
        );
    }
    frame(&ctx, &mut app, vec![b(start + egui::vec2(0.0, -60.0), false)]);
    let after = app.editor.point(k).unwrap();
    let moved = ((after[0] - before[0]).powi(2)
        + (after[1] - before[1]).powi(2)
        + (after[2] - before[2]).powi(2))
    .sqrt();
    assert!(moved > 0.1, "control point {k} moved only {moved}");
    // One drag is one undo step.
    app.editor.undo();
    assert_eq!(app.editor.point(k).unwrap(), before);
}

#[test]
fn isoparms_are_cut_at_the_trim_boundary() {
    use nurbs_patch_editor::preview;
    let e = bicubic();
    let patch = e.patch().unwrap();
    let region = nurbs_patch::TrimRegion::new(patch, 1e-3 * preview::model_size(patch));
    let s = patch.surface();
    let (ur, vr) = (s.u_range(), s.v_range());
    let lines = preview::isoparms_uv(patch, 8, Some(&region));
    let untrimmed = preview::isoparms_uv(patch, 8, None);
    // Untrimmed: one whole line per distinct knot in the range, in each direction.
    let distinct = |k: &[f64], lo: f64, hi: f64| {
        let mut v: Vec<f64> = k.iter().copied().filter(|&t| t >= lo && t <= hi).collect();
        v.dedup();
        v.len()
    };
    assert_eq!(
        untrimmed.len(),
        distinct(s.u_knots().knots(), ur.min, ur.max)
            + distinct(s.v_knots().knots(), vr.min, vr.max)
    );
    assert!(lines.len() > 2, "{} pieces", lines.len());
    let step = 1e-4 * (ur.max - ur.min).max(vr.max - vr.min);
    let on_range_edge = |q: glam::DVec2| {
        [q.x - ur.min, ur.max - q.x, q.y - vr.min, vr.max - q.y].iter().any(|d| d.abs() < 1e-12)
    };
    let mut cut_ends = 0;
    for line in &lines {
        assert!(line.len() >= 2);
        for q in line {
            assert!(region.contains(*q), "a kept isoparm point {q} is outside the kept region");
        }
        // Each end is on the range's edge, or a step beyond it along the line leaves the region.
        for (end, next) in [(line[0], line[1]), (line[line.len() - 1], line[line.len() - 2])] {
            if on_range_edge(end) {
                continue;
            }
            let beyond = end + (end - next).normalize() * step;
            assert!(
                !region.contains(beyond),
                "the piece ending at {end} continues into the kept region"
            );
            cut_ends += 1;
        }
    }
    assert!(cut_ends >= 4, "the hole cuts isoparms ({cut_ends} cut ends)");
}

#[test]
fn min_angle_setting_reaches_the_tessellator() {
    let (ctx, mut app) = ready_app();
    assert!(
        app.rects.contains_key("min_angle_slider") && app.rects.contains_key("min_angle_default")
    );
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["minAngle"], nurbs_patch::TessellateOptions::DEFAULT_MIN_ANGLE);
    // The editor's mesh is the core's for the same patch, tolerance and smallest angle. (The
    // bound is in the surface's error metric, so the smallest 3D angle need not grow with it.)
    let core = |app: &EditorApp, min_angle: f64| {
        let patch = Patch::from_json(&app.settings.patch_json).unwrap();
        let opts = nurbs_patch::TessellateOptions::DEFAULT
            .with_tolerance(app.mesh.tolerance)
            .with_min_angle(min_angle);
        nurbs_patch::tessellate::tessellate(&patch, &opts).unwrap()
    };
    let n_default = app.mesh.triangle_count();
    assert_eq!(
        app.mesh.indices,
        core(&app, nurbs_patch::TessellateOptions::DEFAULT_MIN_ANGLE).indices
    );
    app.settings.min_angle = 0.0;
    frame(&ctx, &mut app, vec![]);
    let n_off = app.mesh.triangle_count();
    assert_eq!(app.mesh.indices, core(&app, 0.0).indices);
    // Off: only the tolerance decides, so fewer triangles.
    assert!(n_off < n_default, "{n_off} triangles without the bound, {n_default} with it");
    click(&ctx, &mut app, "min_angle_default");
    frame(&ctx, &mut app, vec![]);
    assert_eq!(app.settings.min_angle, nurbs_patch::TessellateOptions::DEFAULT_MIN_ANGLE);
    assert_eq!(app.mesh.triangle_count(), n_default);
}
