//! Native tests of the editor's scene formats (#16 item 6, #19 item 1): the bundled RIB, OBJ and
//! USD scenes open (Examples > Scenes, File > Open and drop all reach `Command::LoadText`) with
//! the patches the core's `read_scene` reads from the same text, edit, and save in every format
//! through the core's writers, reading back to the same validated patches; a conversion that
//! changes meaning shows the writer's warnings, and the reader's warnings are listed per patch.

use nurbs_patch::attr::Naming;
use nurbs_patch::formats::{read_scene, write_scene, Format, WriteOptions};
use nurbs_patch::scene::Scene;
use nurbs_patch::RawPatch;
use nurbs_patch_editor::app::{Command, EditorApp};
use nurbs_patch_editor::SCENE_EXAMPLES;

mod support;
use support::frame;

/// The file `examples/scenes/{name}` as on disk.
fn file(name: &str) -> String {
    let path = format!("{}/../examples/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The app with `text` open as the file `name` (1 frame after loading it).
fn open(name: &str, text: &str) -> (egui::Context, EditorApp) {
    support::open(name, text, 1)
}

/// Every patch's name and validated attributes (in one naming form, as tests/scene_gallery.rs
/// compares formats).
fn validated(scene: &Scene) -> Vec<(String, RawPatch)> {
    let r = scene.validate();
    assert!(r.is_valid(), "{:?}", r.error_lines());
    r.patches
        .into_iter()
        .map(|p| {
            let mut raw = p.result.unwrap().raw().clone();
            raw.naming = Naming::Seed;
            (p.patch.name.clone(), raw)
        })
        .collect()
}

const FORMATS: [(&str, Format); 3] =
    [("gallery.rib", Format::Rib), ("gallery.obj", Format::Obj), ("gallery.usda", Format::Usda)];

#[test]
fn the_bundled_rib_obj_and_usd_scenes_are_in_the_examples_menu() {
    for (name, _) in FORMATS {
        let bundled = SCENE_EXAMPLES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t);
        assert_eq!(bundled, Some(file(name).as_str()), "{name} in Examples > Scenes");
    }
}

#[test]
fn rib_obj_and_usd_scenes_open_with_the_cores_patches() {
    for (name, format) in FORMATS {
        let text = file(name);
        let core = read_scene(&text, format).unwrap();
        let (_ctx, app) = open(name, &text);
        let doc = app.model.as_ref().unwrap_or_else(|| panic!("{name}: a scene ({})", app.status));
        assert_eq!(doc.format, format);
        let names: Vec<&str> = core.patches.iter().map(|p| p.name.as_str()).collect();
        assert!(names.len() >= 2, "{name}: {names:?}");
        assert_eq!(doc.rows.iter().map(|r| r.name.as_str()).collect::<Vec<_>>(), names, "{name}");
        assert!(doc.rows.iter().all(|r| r.valid && r.triangles > 0), "{name}: {:?}", doc.rows);
        assert_eq!(app.editor.raw(), &core.patches[0].raw, "{name}: the first patch is edited");
        assert_eq!(app.status, format!("opened {name}: {} patches", names.len()));
        let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
        assert_eq!(state["sceneFormat"], format.name());
        assert_eq!(state["scenePatches"].as_array().unwrap().len(), names.len());
    }
}

#[test]
fn an_edited_scene_saves_in_every_format_to_the_same_validated_patches() {
    for (name, format) in FORMATS {
        let (ctx, mut app) = open(name, &file(name));
        // Edit patch 1: a control point moved.
        app.run(&ctx, Command::PickPatch(1));
        let p0 = app.editor.point(0).unwrap();
        app.editor.set_point(0, [p0[0], p0[1], p0[2] + 0.125, p0[3]], None);
        frame(&ctx, &mut app, vec![]);
        app.run(&ctx, Command::SaveScene);
        let own = app.saved_scene.clone().expect("saved");
        assert_eq!(own.file_name, name, "saved in its own format under its own name");
        assert_eq!(own.format, format.name());
        let expected = validated(&app.model.as_ref().unwrap().scene);
        let doc = app.model.clone().unwrap();
        assert_eq!(doc.scene.patches[1].raw, *app.editor.raw(), "the edit is in the scene");
        assert_eq!(validated(&read_scene(&own.text, format).unwrap()), expected, "{name}");
        for to in Format::ALL {
            app.run(&ctx, Command::SaveSceneAs(to));
            let saved = app.saved_scene.clone().expect("saved");
            let stem = name.rsplit_once('.').unwrap().0;
            assert_eq!(saved.file_name, format!("{stem}.{}", to.extension()));
            assert_eq!(saved.format, to.name());
            let back =
                read_scene(&saved.text, to).unwrap_or_else(|e| panic!("{name} as {to}: {e}"));
            assert_eq!(validated(&back), expected, "{name} saved as {to}");
            // The core's warnings (RIB's one trim sense and USD's orientation rule cannot say
            // what the gallery's crossing loops say), in the status and the Scene panel.
            let core = write_scene(&doc.scene, to, &WriteOptions::DEFAULT).unwrap();
            assert_eq!(saved.warnings, core.warnings, "{name} as {to}");
            assert_eq!(saved.text, core.text, "{name} as {to}");
            let status = match saved.warnings.len() {
                0 => format!("saved {}", saved.file_name),
                1 => format!("saved {}: {}", saved.file_name, saved.warnings[0]),
                n => format!("saved {} with {n} warnings (Scene panel)", saved.file_name),
            };
            assert_eq!(saved.warnings.is_empty(), !matches!(to, Format::Rib | Format::Usda));
            assert_eq!(app.status, status);
            frame(&ctx, &mut app, vec![]);
        }
        assert!(app.model.is_some(), "saving keeps the scene open");
    }
}

#[test]
fn a_conversion_that_changes_the_file_shows_the_writers_warnings() {
    // A patch name that is no USD prim name: the writer renames the prim and says so.
    let mut json: serde_json::Value = serde_json::from_str(&file("gallery.json")).unwrap();
    json["patches"][0]["name"] = "my patch".into();
    let text = json.to_string();
    let (ctx, mut app) = open("renamed.json", &text);
    app.run(&ctx, Command::SaveSceneAs(Format::Usda));
    let saved = app.saved_scene.clone().expect("saved");
    let core = write_scene(
        &read_scene(&text, Format::Json).unwrap(),
        Format::Usda,
        &WriteOptions::DEFAULT,
    )
    .unwrap();
    assert!(!core.warnings.is_empty());
    assert_eq!(saved.warnings, core.warnings, "the core's warnings, as written");
    assert_eq!(saved.text, core.text);
    assert!(saved.warnings.iter().any(|w| w.starts_with("my patch: written as the prim")));
    let n = core.warnings.len();
    assert_eq!(app.status, format!("saved renamed.usda with {n} warnings (Scene panel)"));
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["sceneSaved"]["file"], "renamed.usda");
    assert_eq!(state["sceneSaved"]["warnings"].as_array().unwrap().len(), core.warnings.len());
    // Read back, the patch keeps its name (nurbs:name).
    let back = read_scene(&saved.text, Format::Usda).unwrap();
    assert_eq!(back.patches.iter().filter(|p| p.name == "my patch").count(), 1);
    frame(&ctx, &mut app, vec![]);
}

#[test]
fn the_readers_warnings_are_listed_per_patch() {
    // A NuPatch parameter that is no patch attribute: the RIB reader skips it and says so.
    let text = file("gallery.rib").replacen("    \"P\" [", "    \"Cs\" [1 0 0] \"P\" [", 1);
    let core = read_scene(&text, Format::Rib).unwrap();
    let expected: Vec<String> =
        core.patches[0].validate().unwrap().warnings().iter().map(ToString::to_string).collect();
    assert!(expected.iter().any(|w| w.contains("`Cs`")), "{expected:?}");
    let (_ctx, app) = open("colour.rib", &text);
    let doc = app.model.as_ref().expect("a scene");
    assert_eq!(doc.rows[0].warnings, expected);
    assert!(doc.rows[0].valid);
    assert!(doc.rows[1..].iter().all(|r| r.warnings.is_empty()), "{:?}", doc.rows);
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["scenePatches"][0]["warnings"].as_array().unwrap().len(), expected.len());
}
