//! Native tests of the model view (#17 item 4, #19 item 1): the open scene's merged mesh is the
//! core's scene tessellation (welded for the bundled closed model: no open edge; the per-patch
//! meshes merged for a scene without stitching: open edges), invalid patches are left out with
//! their errors, a click on a patch in the model selects it, and an edit re-meshes the model.

use nurbs_patch::scene::Scene;
use nurbs_patch::weld;
use nurbs_patch_editor::app::{Command, EditorApp};
use nurbs_patch_editor::model_view::{self, Model};
use nurbs_patch_editor::{view3d, SCENE_EXAMPLES};

mod support;
use support::frame;

const CLOSED: &str = "capsule_cylinder.json";
const UNSTITCHED: &str = "gallery.json";

fn scene_text(name: &str) -> &'static str {
    SCENE_EXAMPLES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).expect("bundled scene")
}

/// The app with `text` open as the file `name` (2 frames after loading it).
fn open(name: &str, text: &str) -> (egui::Context, EditorApp) {
    support::open(name, text, 2)
}

fn read(text: &str) -> Scene {
    nurbs_patch::formats::read_scene(text, nurbs_patch::formats::Format::Json).unwrap()
}

/// The scene's JSON with every stitching attribute taken out.
fn unstitched(text: &str) -> String {
    let mut json: serde_json::Value = serde_json::from_str(text).unwrap();
    for p in json["patches"].as_array_mut().unwrap() {
        let attrs = p["attributes"].as_object_mut().unwrap();
        attrs.retain(|k, _| !k.contains("edgeid") && !k.contains("edgeorientation"));
    }
    json.to_string()
}

#[test]
fn the_bundled_closed_model_is_welded_with_no_open_edge() {
    let text = scene_text(CLOSED);
    let (_ctx, app) = open(CLOSED, text);
    assert!(app.model_shown(), "a scene opens in the model view");
    let m = app.scene_model.as_ref().expect("a model");
    let t = m.tess.as_ref().expect("meshed");
    let scene = read(text);
    assert!(m.left_out.is_empty(), "{:?}", m.left_out);
    assert_eq!(m.scene_index, (0..scene.patches.len()).collect::<Vec<_>>());
    assert_eq!(m.open_edges(), 0, "{}", m.status_line());
    assert!(t.topology.is_closed(), "{:?}", t.topology);
    assert!(t.stats.welded_edges > 0);
    // The core's own scene tessellation at its default tolerance (the editor's default 1e-3).
    let core = weld::tessellate_scene(&scene, &model_view::options(None, app.mesh_settings()))
        .expect("the core meshes it");
    assert_eq!(t.mesh.mesh.positions.len(), core.mesh.mesh.positions.len());
    assert_eq!(app.settings.tolerance_rel, 1.0e-3, "the editor's default, untouched");
    assert_eq!(t.mesh.mesh.indices, core.mesh.mesh.indices);
    assert_eq!(m.tolerance, core.mesh.mesh.tolerance);
    let per = m.triangles_per_patch();
    assert_eq!(per.len(), scene.patches.len());
    assert!(per.iter().all(|&n| n > 0), "{per:?}");
    assert_eq!(per.iter().sum::<usize>(), t.mesh.mesh.triangle_count());
    assert!(m.max_deviation() <= m.tolerance, "{}", m.status_line());
    assert!(m.status_line().contains(" 0 open edges"), "{}", m.status_line());
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["model"]["openEdges"], 0);
    assert_eq!(state["model"]["closed"], true);
    assert_eq!(state["model"]["vertices"], core.mesh.mesh.positions.len());
    // One tint per patch, the selected one highlighted.
    let vals = m.triangle_values(Some(0));
    assert_eq!(vals.len(), t.mesh.mesh.triangle_count());
    let n = (model_view::TINTS.len() + 1) as f32;
    let selected = (model_view::TINTS.len() as f32 + 0.5) / n;
    for (v, &p) in vals.iter().zip(&t.mesh.triangle_patch) {
        assert_eq!(*v == selected, p == 0);
    }
    assert_eq!(model_view::palette_texture().len(), 4 * (model_view::TINTS.len() + 1));
}

#[test]
fn a_scene_without_stitching_is_its_patch_meshes_merged_with_open_edges() {
    for (name, text) in [
        (UNSTITCHED.to_owned(), scene_text(UNSTITCHED).to_owned()),
        ("unstitched.json".to_owned(), unstitched(scene_text(CLOSED))),
    ] {
        let (_ctx, app) = open(&name, &text);
        let m = app.scene_model.as_ref().expect("a model");
        let t = m.tess.as_ref().expect("meshed");
        assert!(m.left_out.is_empty(), "{name}: {:?}", m.left_out);
        assert_eq!(t.stats.welded_edges, 0, "{name}");
        assert!(m.open_edges() > 0, "{name}: {}", m.status_line());
        let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
        assert_eq!(state["model"]["openEdges"], m.open_edges());
        // Each patch meshed on its own at the scene's tolerance, one after another.
        let scene = read(&text);
        let opts = model_view::options(Some(m.tolerance), app.mesh_settings()).tessellate;
        let mut vertices = 0;
        for (k, p) in scene.patches.iter().enumerate() {
            let own = nurbs_patch::tessellate(&p.validate().unwrap(), &opts).unwrap();
            assert_eq!(m.triangles_per_patch()[k], own.triangle_count(), "{name}: patch {k}");
            vertices += own.positions.len();
        }
        assert_eq!(t.mesh.mesh.positions.len(), vertices, "{name}");
        assert_eq!(m.open_edge_segments().len(), m.open_edges());
    }
}

#[test]
fn invalid_patches_are_left_out_with_their_errors() {
    let mut json: serde_json::Value = serde_json::from_str(scene_text(CLOSED)).unwrap();
    let patches = json["patches"].as_array_mut().unwrap();
    let bad = patches[1]["name"].as_str().unwrap().to_owned();
    patches[1]["attributes"]["uorder"] = serde_json::json!(0);
    patches[3]["attributes"]["P"] = serde_json::json!([0.0, 1.0]);
    let text = json.to_string();
    let (_ctx, app) = open("broken.json", &text);
    let m = app.scene_model.as_ref().expect("a model of the valid patches");
    assert_eq!(m.left_out.iter().map(|l| l.index).collect::<Vec<_>>(), [1, 3]);
    assert_eq!(m.left_out[0].name, bad);
    assert!(m.left_out.iter().all(|l| !l.error.is_empty()), "{:?}", m.left_out);
    assert_eq!(m.scene_index, [0, 2, 4]);
    assert!(m.open_edges() > 0, "the holes are open");
    assert!(m.status_line().contains("(2 left out)"), "{}", m.status_line());
    // Nothing valid at all: no model, no panic.
    for p in json["patches"].as_array_mut().unwrap() {
        p["attributes"]["uorder"] = serde_json::json!(0);
    }
    let none = Model::build(&read(&json.to_string()), app.mesh_settings());
    assert!(none.tess.is_none() && none.left_out.len() == 5 && none.open_edges() == 0);
    assert!(none.status_line().contains("5 patches left out"), "{}", none.status_line());
}

/// A screen point over the model where the model's own pick gives a patch other than the
/// active one (from the centroids of that patch's triangles).
fn point_on_other_patch(app: &EditorApp) -> Option<(egui::Pos2, usize)> {
    let m = app.scene_model.as_ref()?;
    let t = m.tess.as_ref()?;
    let rect = app.rects["view3d"];
    let mvp = app.settings.camera.matrix(rect.width() / rect.height());
    let active = app.model.as_ref()?.active;
    let pos = &t.mesh.mesh.positions;
    for (tri, &p) in t.mesh.triangle_patch.iter().enumerate().step_by(7) {
        if m.scene_index[p as usize] == active {
            continue;
        }
        let c: [f64; 3] = std::array::from_fn(|i| {
            (0..3).map(|k| pos[t.mesh.mesh.indices[3 * tri + k] as usize][i]).sum::<f64>() / 3.0
        });
        let Some((s, _)) = view3d::project(&mvp, rect, c) else { continue };
        if !rect.shrink(60.0).contains(s) {
            continue;
        }
        let ndc = [
            (s.x - rect.left()) / rect.width() * 2.0 - 1.0,
            1.0 - (s.y - rect.top()) / rect.height() * 2.0,
        ];
        let (o, d) = nurbs_patch_editor::pick::ray(&mvp, ndc)?;
        if let Some(k) = m.pick(o, d).filter(|&k| k != active) {
            return Some((s, k));
        }
    }
    None
}

#[test]
fn clicking_a_patch_in_the_model_edits_it_and_an_edit_remeshes_the_model() {
    let text = scene_text(CLOSED);
    let (ctx, mut app) = open(CLOSED, text);
    let (at, k) = point_on_other_patch(&app).expect("another patch in view");
    let camera = app.settings.camera.clone();
    let button = |pressed| egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    frame(&ctx, &mut app, vec![egui::Event::PointerMoved(at)]);
    frame(&ctx, &mut app, vec![button(true)]);
    frame(&ctx, &mut app, vec![button(false)]);
    frame(&ctx, &mut app, vec![]);
    let doc = app.model.as_ref().unwrap();
    assert_eq!(doc.active, k, "the clicked patch is edited");
    assert_eq!(app.editor.raw(), doc.raw(k).unwrap());
    assert_eq!(app.settings.camera, camera, "the model view keeps its camera");
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["sceneActive"], k);
    // Move one control point of the patch: the model is meshed again with it.
    let (rev, before) = (state["model"]["rev"].clone(), app.scene_model.clone().unwrap());
    let p = app.editor.point(0).unwrap();
    app.editor.set_point(0, [p[0], p[1], p[2] + 0.5, p[3]], None);
    frame(&ctx, &mut app, vec![]);
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_ne!(state["model"]["rev"], rev);
    let after = app.scene_model.as_ref().unwrap();
    let (b, a) = (&before.tess.unwrap().mesh.mesh, &after.tess.as_ref().unwrap().mesh.mesh);
    assert_ne!(a.positions, b.positions, "the edit reaches the model");
    // The same scene again (picking a patch, a frame) does not mesh it again.
    frame(&ctx, &mut app, vec![]);
    let again: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(again["model"]["rev"], state["model"]["rev"]);
    // A drag of a control-point handle: the model waits for the drag's end, then follows.
    let handle = again["handles3d"][0].as_array().unwrap().clone();
    let at = egui::pos2(handle[1].as_f64().unwrap() as f32, handle[2].as_f64().unwrap() as f32);
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    let rev = again["model"]["rev"].clone();
    let (revision, points) = (app.editor.revision(), app.editor.point_count());
    frame(&ctx, &mut app, vec![egui::Event::PointerMoved(at)]);
    frame(&ctx, &mut app, vec![press(at, true)]);
    for i in 1..=4 {
        let to = at + egui::vec2(0.0, -8.0 * i as f32);
        frame(&ctx, &mut app, vec![egui::Event::PointerMoved(to)]);
    }
    let during: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert!(app.editor.revision() > revision && app.editor.point_count() == points, "dragged");
    assert_eq!(during["model"]["rev"], rev, "no re-mesh while the pointer is down");
    frame(&ctx, &mut app, vec![press(at + egui::vec2(0.0, -32.0), false)]);
    let after: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_ne!(after["model"]["rev"], rev, "re-meshed when the drag ended");
    // Off: the patch view, and the state says so.
    app.model_view = false;
    frame(&ctx, &mut app, vec![]);
    let off: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(off["model"]["shown"], false);
    // A bundled patch example or a link is a document of its own: it leaves the scene.
    app.model_view = true;
    app.run(&ctx, Command::LoadExample("bicubic.json".into()));
    assert!(app.model.is_none() && !app.model_shown());
    frame(&ctx, &mut app, vec![]);
}
