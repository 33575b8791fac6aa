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
