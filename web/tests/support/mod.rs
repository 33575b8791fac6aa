//! Helpers shared by the editor's integration tests.

use nurbs_patch_editor::app::EditorApp;

/// Runs one headless UI frame of `app` (1400 x 900 points) with `events`.
pub fn frame(ctx: &egui::Context, app: &mut EditorApp, events: Vec<egui::Event>) {
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1400.0, 900.0))),
        events,
        ..Default::default()
    };
    let mut out = ctx.run_ui(input, |ui| app.ui(ui));
    out.textures_delta.clear();
}

/// A fresh app (default settings) after one frame, with `text` loaded as the file `name`,
/// then `frames` more frames. Not every test file opens files this way.
#[allow(dead_code)]
pub fn open(name: &str, text: &str, frames: usize) -> (egui::Context, EditorApp) {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(nurbs_patch_editor::app::Settings::default());
    frame(&ctx, &mut app, vec![]);
    app.run(&ctx, nurbs_patch_editor::app::Command::LoadText(name.into(), text.into()));
    for _ in 0..frames {
        frame(&ctx, &mut app, vec![]);
    }
    (ctx, app)
}
