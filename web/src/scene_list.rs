//! Scenes in the editor (#16 item 6, #19 item 1): a scene file (a JSON scene, the ɴsɪ stream,
//! RIB, OBJ free-form, USD `.usda`; by its extension) read by the core's
//! [`nurbs_patch::formats::read_scene`], its patches listed with name, validity and triangle
//! count, one of them edited at a time, and the scene written by the core's
//! [`nurbs_patch::formats::write_scene`] in its own format or any other, with the writer's
//! warnings (where a format cannot say what the patch says).

use nurbs_patch::formats::{self, Format};
use nurbs_patch::scene::{Scene, ScenePatch};
use nurbs_patch::RawPatch;

use crate::preview;

/// The editor's meshing settings the list's triangle counts use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshSettings {
    /// Tolerance as a fraction of the patch's size ([`crate::app::Settings::tolerance_rel`]).
    pub tolerance_rel: f64,
    /// Smallest angle, degrees ([`crate::app::Settings::min_angle`]).
    pub min_angle: f64,
}

/// One row of the scene's patch list.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The patch's name in the scene.
    pub name: String,
    /// Whether the patch validates.
    pub valid: bool,
    /// Triangles at the editor's tolerance and smallest angle (0 when invalid or not meshed).
    pub triangles: usize,
    /// The first error (validation or tessellation), if any.
    pub error: Option<String>,
    /// The core's warnings: how the reader mapped the file's data (a skipped RIB parameter, a
    /// derived trim sense), then validation's.
    pub warnings: Vec<String>,
}

/// An open scene: its file, format, patches and which one the editor holds.
#[derive(Clone, Debug)]
pub struct SceneDoc {
    /// The file name it was opened from (and is saved as).
    pub file_name: String,
    /// Its format (saved in the same).
    pub format: Format,
    /// The scene as read (the active patch's attributes are updated on [`SceneDoc::store`]).
    pub scene: Scene,
    /// The patch list.
    pub rows: Vec<Row>,
    /// Index of the patch in the editor.
    pub active: usize,
}

impl SceneDoc {
    /// Reads `text` (the file `file_name`) as a scene. `None` when it is a single patch (a
    /// plain attribute object: the editor opens it as before) or not a scene file at all.
    ///
    /// # Errors
    /// The reader's message when the file is a scene format that cannot be read.
    pub fn open(file_name: &str, text: &str, mesh: MeshSettings) -> Option<Result<Self, String>> {
        let format = Format::from_path(file_name).unwrap_or(Format::Json);
        let scene = match formats::read_scene(text, format) {
            Ok(s) => s,
            Err(e) if format == Format::Json => {
                // Not a JSON scene: the single-patch path reports the problem.
                let _ = e;
                return None;
            }
            Err(e) => return Some(Err(format!("{file_name}: {e}"))),
        };
        let single = scene.patches.len() == 1 && scene.patches[0].name.is_empty();
        if scene.patches.is_empty() || (single && format == Format::Json) {
            return None;
        }
        let rows = scene.patches.iter().map(|p| row(p, mesh)).collect();
        Some(Ok(SceneDoc { file_name: file_name.to_owned(), format, scene, rows, active: 0 }))
    }

    /// The attributes of patch `k`.
    #[must_use]
    pub fn raw(&self, k: usize) -> Option<&RawPatch> {
        self.scene.patches.get(k).map(|p| &p.raw)
    }

    /// Stores the editor's document as the active patch and refreshes its row.
    pub fn store(&mut self, raw: &RawPatch, mesh: MeshSettings) {
        if let Some(p) = self.scene.patches.get_mut(self.active) {
            if put(p, raw) {
                self.rows[self.active] = row(p, mesh);
            }
        }
    }

    /// The scene with the editor's document as the active patch (what [`SceneDoc::store`]
    /// would make it), leaving the list as it is.
    #[must_use]
    pub fn with_active(&self, raw: &RawPatch) -> Scene {
        let mut scene = self.scene.clone();
        if let Some(p) = scene.patches.get_mut(self.active) {
            put(p, raw);
        }
        scene
    }

    /// The scene's text in its own format.
    ///
    /// # Errors
    /// The writer's message (a value with no text form, a format not built in).
    pub fn write(&self) -> Result<String, String> {
        self.write_as(self.format).map(|w| w.text)
    }

    /// The scene written in `format` by the core's writer: the text and its warnings (each
    /// starting with the patch's name).
    ///
    /// # Errors
    /// The writer's message (a value with no text form, a format not built in).
    pub fn write_as(&self, format: Format) -> Result<formats::Written, String> {
        formats::write_scene(&self.scene, format, &formats::WriteOptions::DEFAULT)
            .map_err(|e| e.to_string())
    }

    /// The file name the scene is saved as in `format`: its own name with that extension.
    #[must_use]
    pub fn file_name_as(&self, format: Format) -> String {
        if format == self.format {
            return self.file_name.clone();
        }
        let stem = self.file_name.rsplit_once('.').map_or(self.file_name.as_str(), |(s, _)| s);
        format!("{stem}.{}", format.extension())
    }
}

/// Puts `raw` into `p` (its reading errors then no longer apply); whether it changed.
fn put(p: &mut ScenePatch, raw: &RawPatch) -> bool {
    if p.raw == *raw {
        return false;
    }
    p.raw = raw.clone();
    p.read_errors.clear();
    true
}

fn row(p: &ScenePatch, mesh: MeshSettings) -> Row {
    let name = if p.name.is_empty() { "(unnamed)".to_owned() } else { p.name.clone() };
    let strings = |ws: &[nurbs_patch::Warning]| ws.iter().map(ToString::to_string).collect();
    if let Some(e) = p.read_errors.first() {
        let warnings = strings(&p.read_warnings);
        return Row { name, valid: false, triangles: 0, error: Some(e.to_string()), warnings };
    }
    match p.validate() {
        Ok(patch) => {
            let tol = mesh.tolerance_rel * preview::model_size(&patch);
            let m = preview::mesh(&patch, tol, mesh.min_angle);
            let warnings = strings(patch.warnings());
            Row { name, valid: true, triangles: m.triangle_count(), error: m.error, warnings }
        }
        Err(report) => Row {
            name,
            valid: false,
            triangles: 0,
            error: report.errors.first().map(ToString::to_string),
            warnings: strings(&report.warnings),
        },
    }
}
