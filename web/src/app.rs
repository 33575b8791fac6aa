//! The editor app: persisted [`Settings`], the [`Editor`] document, caches rebuilt when the
//! document changes (mesh, GPU buffers), the panels, and the commands they return.

use std::collections::BTreeMap;
use std::sync::Arc;

use egui::{Rect, Ui};
use serde::{Deserialize, Serialize};

use glam::DVec2;
use nurbs_patch::knots::Direction;
use nurbs_patch::RawPatch;

use crate::analysis::{self, Analysis, CurvatureField, DeviationField, Shading};
use crate::focus::{self, Focus};
use crate::linked::{self, Highlight, Hover, Source};
use crate::model_view::Model;
use crate::preview::{self, PreviewMesh};
use crate::refine;
use crate::scene_list::SceneDoc;
use crate::share::Link;
use crate::state::Editor;
use crate::view3d::{self, Camera, GpuData, Renderer, Show3d};
use crate::{diagram_view, panels, pick, platform, EXAMPLES};

mod model;

/// Isoparm samples per knot span (see [`preview::isoparms`]).
pub const ISO_PER_SPAN: usize = 8;

/// The shortest time between two stores of the settings while they keep changing (seconds).
pub const SAVE_INTERVAL_S: f64 = 0.5;

/// The example loaded on first start.
pub const DEFAULT_EXAMPLE: &str = "trimmed-bicubic.json";

/// What is persisted across reloads (eframe storage).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct Settings {
    /// The document in the attribute form.
    pub patch_json: String,
    /// Tessellation tolerance as a fraction of the model size (control-box diagonal).
    pub tolerance_rel: f64,
    /// The smallest angle (degrees) the tessellator aims for where the tolerance allows
    /// ([`nurbs_patch::TessellateOptions::min_angle`]; 0 is off).
    pub min_angle: f64,
    /// 3D view layers.
    pub show: Show3d,
    /// 3D camera.
    pub camera: Camera,
    /// Draw the mesh over the diagram.
    pub mesh_overlay: bool,
    /// Fit the camera to the next valid patch.
    pub fit_pending: bool,
    /// The document's name (the file or example it came from).
    pub patch_name: String,
    /// The 3D view's analysis shading.
    pub analysis: Analysis,
    /// The (u, v) window the diagram is zoomed to, `[umin, vmin, umax, vmax]`; `None` shows
    /// the whole diagram.
    pub diagram_window: Option<[f64; 4]>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            patch_json: example(DEFAULT_EXAMPLE).unwrap_or_default().to_string(),
            tolerance_rel: 1.0e-3,
            min_angle: nurbs_patch::TessellateOptions::DEFAULT_MIN_ANGLE,
            show: Show3d::default(),
            camera: Camera::default(),
            mesh_overlay: false,
            fit_pending: true,
            patch_name: DEFAULT_EXAMPLE.into(),
            analysis: Analysis::default(),
            diagram_window: None,
        }
    }
}

/// The text of a bundled example.
#[must_use]
pub fn example(name: &str) -> Option<&'static str> {
    EXAMPLES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Milliseconds of each phase, as last measured: the re-mesh phases are those of the last
/// re-mesh, the others of the last UI pass. Shown in the stats and published for tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// The core's validation of the last edit.
    pub validate: f64,
    /// The core's tessellation (part of `remesh`).
    pub tessellate: f64,
    /// Isoparms at the knots, cut to the kept region (part of `remesh`).
    pub isoparms: f64,
    /// Vertex arrays for the GPU (part of `remesh`).
    pub buffers: f64,
    /// The whole last re-mesh: tessellation, isoparms, vertex arrays.
    pub remesh: f64,
    /// The core's diagram scene (rebuilt when the document, mesh or view size changes).
    pub scene: f64,
    /// The menu, side and validation panels.
    pub panels: f64,
    /// The 3D and diagram views (their egui shapes, handles; `scene` included).
    pub views: f64,
    /// The core's curvature at every mesh vertex (only with a curvature shading).
    pub curvature: f64,
    /// The mesh's deviation per triangle, evaluated by the core (only with the deviation
    /// shading).
    pub deviation: f64,
    /// Picking the surface under the cursor.
    pub pick: f64,
    /// Writing the state for tests (`window.__nurbsEditor`).
    pub publish: f64,
    /// The whole UI pass (everything above that ran this frame).
    pub ui: f64,
    /// The previous frame's CPU time as eframe measures it (UI pass, egui tessellation and GL
    /// painting); 0 when unknown (native tests).
    pub cpu_frame: f64,
}

fn since(t: web_time::Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1000.0
}

/// What a mesh was made from: the valid patch's revision, the tolerance and smallest angle bits.
type MeshKey = (u64, u64, u64);

type SceneKey = (u64, Option<MeshKey>, u32, u32, bool);

/// What the model view was last checked for: the scene opened, the document revision, the
/// active patch, the tolerance and smallest angle bits.
type ModelKey = (u64, u64, usize, u64, u64);

/// A UI action, run at the end of the frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Undo one step.
    Undo,
    /// Redo one step.
    Redo,
    /// Load a bundled example by name.
    LoadExample(String),
    /// Load JSON text (opened or dropped file).
    LoadText(String, String),
    /// Show the file picker.
    Open,
    /// Download the document as JSON.
    SaveJson,
    /// Download the mesh as OBJ.
    ExportObj,
    /// Download the mesh as GLB.
    ExportGlb,
    /// Download the trim diagram as PNG.
    ExportPng,
    /// Frame the patch in the 3D view (and show the whole diagram).
    FitView,
    /// Copy a link holding the document and the view settings.
    CopyLink,
    /// Open a link's fragment (`#s=...`).
    OpenLink(String),
    /// Edit patch `k` of the open scene.
    PickPatch(usize),
    /// Download the open scene (with the edits) in its own format.
    SaveScene,
    /// Download the open scene (with the edits) in a format of choice (the core's writer; its
    /// warnings shown).
    SaveSceneAs(nurbs_patch::formats::Format),
}

/// The last scene saved: its file, format, text and the writer's warnings.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedScene {
    /// The file name it was downloaded as.
    pub file_name: String,
    /// The format written.
    pub format: String,
    /// The text written.
    pub text: String,
    /// The core writer's notes where the format cannot say what a patch says.
    pub warnings: Vec<String>,
}

/// The editor application (platform-independent; `web.rs` wraps it for eframe).
pub struct EditorApp {
    /// Persisted settings (the patch JSON is refreshed from the document on save).
    pub settings: Settings,
    /// The document.
    pub editor: Editor,
    /// The current display mesh (of the last valid patch).
    pub mesh: PreviewMesh,
    mesh_key: Option<MeshKey>,
    /// The diagram scene and its unzoomed viewport.
    scene:
        Option<(SceneKey, Option<(nurbs_patch::diagram::Viewport, nurbs_patch::diagram::Scene)>)>,
    gpu: Arc<GpuData>,
    renderer: Renderer,
    /// Widget rects of this frame, by name (published for tests).
    pub rects: BTreeMap<String, Rect>,
    handles3d: Vec<(usize, egui::Pos2)>,
    trim_handles: Vec<(usize, usize, usize, egui::Pos2)>,
    /// The selected control point (table row / 3D handle).
    pub selected_point: Option<usize>,
    frame: u64,
    /// Milliseconds of each phase.
    pub timings: Timings,
    /// How many re-meshes ran (published, so tests can tell the frames that re-meshed).
    pub remesh_count: u64,
    /// A message for the status line (exports etc.).
    pub status: String,
    /// The row/column edits offered for the document revision they were computed for:
    /// `[add u, add v, remove u, remove v]` (computed once per revision, not every frame).
    line_edits: Option<(u64, [Option<RawPatch>; 4])>,
    doc_state: std::cell::RefCell<Option<(u64, String)>>,
    /// The isoparms of the current mesh (kept for rebuilding the GPU data).
    iso: Vec<Vec<[f32; 3]>>,
    /// The GPU data's inputs: mesh key and the analysis values it holds.
    gpu_key: Option<(Option<MeshKey>, Shading)>,
    /// The exact curvature at the mesh vertices, for the mesh key it was computed for.
    pub curvature: Option<(Option<MeshKey>, CurvatureField)>,
    /// The mesh's deviation per triangle, for the mesh key it was computed for.
    pub deviation: Option<(Option<MeshKey>, DeviationField)>,
    /// The surface point under the cursor (either view).
    pub hover: Option<Hover>,
    /// What the selected validation message names, and its highlight.
    pub focus: Option<(Focus, Highlight)>,
    focused_selection: Option<crate::state::Selection>,
    /// The last link made by "Copy link" (the fragment, without `#`), or why none was made.
    pub link: Result<String, String>,
    /// Where the 3D view drew the marked point this frame (published for tests).
    marker3d: Option<egui::Pos2>,
    /// The document revision and settings last stored, and when.
    saved: Option<(u64, Settings, web_time::Instant)>,
    /// The open scene, when a scene file was opened (the editor holds its active patch).
    pub model: Option<SceneDoc>,
    /// The last scene saved (cleared when another file opens).
    pub saved_scene: Option<SavedScene>,
    /// Whether the 3D view shows the whole open scene (the model view; on when a scene opens).
    pub model_view: bool,
    /// The model view's mesh: the core's scene tessellation of the open scene.
    pub scene_model: Option<Model>,
    scene_generation: u64,
    model_key: Option<ModelKey>,
    /// The scene and settings the model was built from (a real change re-meshes it).
    model_built: Option<(nurbs_patch::scene::Scene, crate::scene_list::MeshSettings)>,
    model_gpu: Arc<GpuData>,
    model_gpu_key: Option<(u64, usize)>,
    model_rev: u64,
    model_edges: Vec<[[f64; 3]; 2]>,
    model_fit_pending: bool,
    /// The scene index of the model's patch under the pointer.
    pub model_hover: Option<usize>,
    /// Whether a pointer button is down this frame (a drag: the model waits for its end).
    pointer_down: bool,
}

impl EditorApp {
    /// An app from persisted settings (a bad stored document falls back to the default example).
    #[must_use]
    pub fn new(settings: Settings) -> Self {
        let editor = Editor::from_json(&settings.patch_json)
            .or_else(|_| Editor::from_json(example(DEFAULT_EXAMPLE).unwrap_or("{}")))
            .unwrap_or_else(|_| Editor::new(nurbs_patch::RawPatch::default()));
        EditorApp {
            settings,
            editor,
            mesh: PreviewMesh::default(),
            mesh_key: None,
            scene: None,
            gpu: Arc::new(GpuData::default()),
            renderer: Renderer::default(),
            rects: BTreeMap::new(),
            handles3d: Vec::new(),
            trim_handles: Vec::new(),
            selected_point: None,
            frame: 0,
            timings: Timings::default(),
            remesh_count: 0,
            status: String::new(),
            line_edits: None,
            doc_state: std::cell::RefCell::new(None),
            iso: Vec::new(),
            gpu_key: None,
            curvature: None,
            deviation: None,
            hover: None,
            focus: None,
            focused_selection: None,
            link: Err(String::new()),
            saved: None,
            marker3d: None,
            model: None,
            model_view: false,
            saved_scene: None,
            scene_model: None,
            scene_generation: 0,
            model_key: None,
            model_built: None,
            model_gpu: Arc::new(GpuData::default()),
            model_gpu_key: None,
            model_rev: 0,
            model_edges: Vec::new(),
            model_fit_pending: false,
            model_hover: None,
            pointer_down: false,
        }
    }

    /// An app opened from a link's fragment: the link's document and settings, or (no link, or
    /// a damaged one, then said in the status line) `stored`.
    #[must_use]
    pub fn from_link(fragment: &str, stored: Settings) -> Self {
        match Link::from_fragment(fragment) {
            Ok(Some(link)) => {
                let (name, json) = link.active_patch();
                let settings = Settings {
                    patch_json: json,
                    patch_name: name.to_owned(),
                    ..link.settings.clone()
                };
                let mut app = EditorApp::new(settings);
                app.status = format!("opened the link ({name})");
                app
            }
            Ok(None) => EditorApp::new(stored),
            Err(e) => {
                let mut app = EditorApp::new(stored);
                app.status = e.to_string();
                app
            }
        }
    }

    /// The document after adding (`add`) or removing a row (`Direction::V`) or column
    /// (`Direction::U`), or `None` when that edit is not possible (cached per document revision).
    pub fn line_edit(&mut self, dir: Direction, add: bool) -> Option<&RawPatch> {
        let rev = self.editor.revision();
        if self.line_edits.as_ref().is_none_or(|(r, _)| *r != rev) {
            let raw = self.editor.raw();
            let edits = [
                refine::add_line(raw, Direction::U),
                refine::add_line(raw, Direction::V),
                refine::remove_line(raw, Direction::U),
                refine::remove_line(raw, Direction::V),
            ];
            self.line_edits = Some((rev, edits));
        }
        let k = usize::from(dir == Direction::V) + if add { 0 } else { 2 };
        self.line_edits.as_ref().and_then(|(_, e)| e[k].as_ref())
    }

    /// The tolerance and smallest angle the scene list meshes with.
    #[must_use]
    pub fn mesh_settings(&self) -> crate::scene_list::MeshSettings {
        crate::scene_list::MeshSettings {
            tolerance_rel: self.settings.tolerance_rel,
            min_angle: self.settings.min_angle,
        }
    }

    /// The absolute tolerance for the current patch.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.editor.patch().map_or(self.settings.tolerance_rel, |p| {
            self.settings.tolerance_rel * preview::model_size(p)
        })
    }

    /// Re-meshes when the valid patch, the tolerance or the smallest angle changed.
    pub fn refresh_mesh(&mut self) {
        let key = (
            self.editor.patch_revision(),
            self.settings.tolerance_rel.to_bits(),
            self.settings.min_angle.to_bits(),
        );
        if self.mesh_key == Some(key) {
            return;
        }
        self.mesh_key = Some(key);
        let Some(patch) = self.editor.patch() else { return };
        let tol = self.tolerance();
        let t0 = web_time::Instant::now();
        self.mesh = preview::mesh(patch, tol, self.settings.min_angle);
        self.timings.tessellate = self.mesh.ms;
        let t = web_time::Instant::now();
        let iso = preview::isoparms(patch, ISO_PER_SPAN, self.mesh.region.as_deref());
        self.timings.isoparms = since(t);
        self.iso = iso;
        self.gpu_key = None;
        self.refresh_gpu();
        self.timings.remesh = since(t0);
        self.remesh_count += 1;
        let Some(patch) = self.editor.patch() else { return };
        if self.settings.fit_pending {
            let (lo, hi) = patch.surface().control_bounds();
            self.settings.camera.fit(
                [lo.x as f32, lo.y as f32, lo.z as f32],
                [hi.x as f32, hi.y as f32, hi.z as f32],
            );
            self.settings.fit_pending = false;
        }
    }

    /// Rebuilds the GPU data when the mesh or the analysis values it needs changed (the
    /// curvature of every vertex is computed by the core only for a curvature shading).
    pub fn refresh_gpu(&mut self) {
        let shading = self.settings.analysis.shading;
        // Lit and zebra shading need no values: one GPU data serves both.
        let values_kind = if shading == Shading::Zebra { Shading::Lit } else { shading };
        let key = (self.mesh_key, values_kind);
        if self.gpu_key == Some(key) {
            return;
        }
        self.gpu_key = Some(key);
        if shading.is_curvature() {
            self.refresh_curvature();
        }
        if shading == Shading::Deviation {
            self.refresh_deviation();
        }
        let t = web_time::Instant::now();
        let size = self.editor.patch().map_or(1.0, preview::model_size) as f32;
        let field = self.curvature.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| f);
        let dev = self.deviation.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| f);
        let values = match (values_kind, field, dev) {
            (Shading::Gaussian, Some(f), _) => view3d::Values::PerVertex(&f.gaussian),
            (Shading::Mean, Some(f), _) => view3d::Values::PerVertex(&f.mean),
            (Shading::Deviation, _, Some(d)) => view3d::Values::PerTriangle(&d.per_triangle),
            _ => view3d::Values::None,
        };
        self.gpu = Arc::new(GpuData::build(
            self.editor.patch_revision() * 1_000_003 + self.frame,
            &self.mesh,
            &self.iso,
            size * 0.03,
            values,
            analysis::colormap_texture(values_kind),
        ));
        self.timings.buffers = since(t);
    }

    fn refresh_curvature(&mut self) {
        if self.curvature.as_ref().is_some_and(|(k, _)| *k == self.mesh_key) {
            return;
        }
        let (Some(patch), Some(mesh)) = (self.editor.patch(), self.mesh.core.as_ref()) else {
            return;
        };
        let f = CurvatureField::compute(patch.surface(), mesh);
        self.timings.curvature = f.ms;
        self.curvature = Some((self.mesh_key, f));
    }

    fn refresh_deviation(&mut self) {
        if self.deviation.as_ref().is_some_and(|(k, _)| *k == self.mesh_key) {
            return;
        }
        let (Some(patch), Some(mesh)) = (self.editor.patch(), self.mesh.core.as_ref()) else {
            return;
        };
        let f = DeviationField::compute(patch.surface(), mesh);
        self.timings.deviation = f.ms;
        self.deviation = Some((self.mesh_key, f));
    }

    /// The shading the 3D view uses this frame (the colour map's scale from the range).
    #[must_use]
    pub fn shade(&self) -> view3d::Shade {
        let a = &self.settings.analysis;
        let mut s = view3d::Shade {
            mode: 0,
            map: [0.0, 0.0],
            zebra_angle: a.zebra_angle.to_radians(),
            zebra_width: a.zebra_width.to_radians(),
        };
        match a.shading {
            Shading::Gaussian | Shading::Mean => {
                if let Some((_, f)) = &self.curvature {
                    let r = analysis::curvature_range(a, f);
                    s.mode = 1;
                    s.map = [(0.5 / r) as f32, 0.5];
                }
            }
            Shading::Zebra => s.mode = 2,
            Shading::Deviation => {
                if self.deviation.is_some() {
                    // t = deviation / tolerance: the map spans 0 ..= the tolerance.
                    s.mode = 1;
                    s.map = [1.0, 0.0];
                }
            }
            Shading::Lit => {}
        }
        s
    }

    /// The link of the current document and settings (the fragment without `#`).
    ///
    /// # Errors
    /// When the document is too large for a link ([`crate::share::MAX_LINK_CHARS`]).
    pub fn make_link(&self) -> Result<String, String> {
        let settings =
            Settings { diagram_window: self.settings.diagram_window, ..self.settings.clone() };
        Link::single(&self.settings.patch_name, &self.editor.to_json(), &settings)
            .and_then(|l| l.to_fragment())
            .map_err(|e| e.to_string())
    }

    /// Opens a link: its document (undoable) and its settings.
    fn open_link(&mut self, fragment: &str) {
        match Link::from_fragment(fragment) {
            Ok(Some(link)) => {
                let (name, json) = link.active_patch();
                if self.editor.load_json(name, &json) {
                    self.model = None;
                    self.settings = Settings {
                        patch_json: String::new(),
                        patch_name: name.to_owned(),
                        ..link.settings.clone()
                    };
                    self.mesh_key = None;
                    self.selected_point = None;
                    self.status = format!("opened the link ({name})");
                }
                platform::clear_fragment();
            }
            Ok(None) => {}
            Err(e) => self.status = e.to_string(),
        }
    }

    /// Runs one command.
    pub fn run(&mut self, ctx: &egui::Context, cmd: Command) {
        match cmd {
            Command::Undo => self.editor.undo(),
            Command::Redo => self.editor.redo(),
            Command::LoadExample(name) => {
                if let Some(text) = example(&name) {
                    self.editor.load_json(&name, text);
                    // A patch of its own: it leaves the open scene (not its active patch).
                    self.model = None;
                    self.saved_scene = None;
                    self.settings.fit_pending = true;
                    self.settings.diagram_window = None;
                    self.settings.patch_name = name;
                    self.selected_point = None;
                }
            }
            Command::LoadText(name, text) => {
                match SceneDoc::open(&name, &text, self.mesh_settings()) {
                    Some(Ok(doc)) => {
                        let raw = doc.raw(0).cloned().unwrap_or_default();
                        self.status = format!("opened {name}: {} patches", doc.rows.len());
                        let patch_name = format!("{name}: {}", doc.rows[0].name);
                        self.model = Some(doc);
                        self.saved_scene = None;
                        self.scene_generation += 1;
                        self.model_view = true;
                        self.model_fit_pending = true;
                        self.editor.edit(None, |r| *r = raw);
                        self.editor.load_error = None;
                        self.settings.fit_pending = true;
                        self.settings.diagram_window = None;
                        self.settings.patch_name = patch_name;
                        self.selected_point = None;
                        return;
                    }
                    Some(Err(e)) => {
                        self.status = e;
                        return;
                    }
                    None => {}
                }
                if self.editor.load_json(&name, &text) {
                    self.model = None;
                    self.saved_scene = None;
                    self.settings.fit_pending = true;
                    self.settings.diagram_window = None;
                    self.status = format!("opened {name}");
                    self.settings.patch_name = name;
                    self.selected_point = None;
                }
            }
            Command::CopyLink => {
                self.link = self.make_link();
                match &self.link {
                    Ok(f) => {
                        let url = platform::link_url(f);
                        ctx.copy_text(url.clone());
                        platform::set_fragment(f);
                        self.status = format!("link copied ({} characters)", url.len());
                    }
                    Err(e) => self.status.clone_from(e),
                }
            }
            Command::OpenLink(f) => self.open_link(&f),
            Command::PickPatch(k) => {
                let tol = self.mesh_settings();
                let Some(doc) = self.model.as_mut() else { return };
                doc.store(self.editor.raw(), tol);
                let Some(raw) = doc.raw(k).cloned() else { return };
                doc.active = k;
                self.settings.patch_name = format!("{}: {}", doc.file_name, doc.rows[k].name);
                self.editor.edit(None, |r| *r = raw);
                // The model view keeps its camera on the model.
                self.settings.fit_pending = !self.model_shown();
                self.settings.diagram_window = None;
                self.selected_point = None;
                self.mesh_key = None;
            }
            Command::SaveScene | Command::SaveSceneAs(_) => {
                let tol = self.mesh_settings();
                let Some(doc) = self.model.as_mut() else { return };
                doc.store(self.editor.raw(), tol);
                let format = match cmd {
                    Command::SaveSceneAs(f) => f,
                    _ => doc.format,
                };
                match doc.write_as(format) {
                    Ok(w) => {
                        let file_name = doc.file_name_as(format);
                        platform::download(&file_name, "text/plain", w.text.as_bytes());
                        self.status = match w.warnings.len() {
                            0 => format!("saved {file_name}"),
                            1 => format!("saved {file_name}: {}", w.warnings[0]),
                            n => format!("saved {file_name} with {n} warnings (Scene panel)"),
                        };
                        let format = format.name().to_owned();
                        let warnings = w.warnings;
                        self.saved_scene =
                            Some(SavedScene { file_name, format, text: w.text, warnings });
                    }
                    Err(e) => self.status = e,
                }
            }
            Command::Open => platform::open_file_dialog(ctx),
            Command::SaveJson => platform::download(
                "patch.json",
                "application/json",
                self.editor.to_json().as_bytes(),
            ),
            Command::ExportObj | Command::ExportGlb | Command::ExportPng => self.export(&cmd),
            Command::FitView => {
                self.model_fit_pending = self.model_shown();
                self.settings.fit_pending = !self.model_fit_pending;
                self.settings.diagram_window = None;
                self.mesh_key = None;
            }
        }
    }

    fn export(&mut self, cmd: &Command) {
        let Some(patch) = self.editor.patch() else {
            self.status = "nothing to export: no valid patch".into();
            return;
        };
        let stale = if self.editor.is_valid() { "" } else { " (the last valid patch)" };
        match cmd {
            Command::ExportObj | Command::ExportGlb => {
                let Some(mesh) = self.mesh.core.clone() else {
                    self.status = "no mesh to export".into();
                    return;
                };
                if *cmd == Command::ExportObj {
                    platform::download(
                        "patch.obj",
                        "model/obj",
                        nurbs_patch::export::to_obj(&mesh).as_bytes(),
                    );
                } else {
                    platform::download(
                        "patch.glb",
                        "model/gltf-binary",
                        &nurbs_patch::export::to_glb(&mesh),
                    );
                }
                self.status = format!("exported {} triangles{stale}", mesh.triangle_count());
            }
            Command::ExportPng => {
                let layers =
                    nurbs_patch::diagram::Layers::DEFAULT.with_mesh(self.settings.mesh_overlay);
                let opts = nurbs_patch::diagram::DiagramOptions::DEFAULT
                    .with_size(1024, 1024)
                    .with_layers(layers);
                match nurbs_patch::diagram::render_png(patch, &opts) {
                    Ok(png) => {
                        platform::download("diagram.png", "image/png", &png);
                        self.status = format!("exported the diagram{stale}");
                    }
                    Err(e) => self.status = format!("diagram: {e}"),
                }
            }
            _ => {}
        }
    }

    /// One frame of the whole UI.
    pub fn ui(&mut self, ui: &mut Ui) {
        let t0 = web_time::Instant::now();
        let ctx = ui.ctx().clone();
        if self.frame == 0 {
            // Before any text of the first pass is laid out, so it applies at once.
            crate::fonts::install(&ctx);
        }
        self.frame += 1;
        self.rects.clear();
        self.pointer_down = ctx.input(|i| i.pointer.any_down());
        let mut cmds: Vec<Command> = Vec::new();

        // Files dropped on the page or opened with the picker; links pasted into the address bar.
        platform::read_dropped(&ctx, ctx.input(|i| i.raw.dropped_files.clone()));
        for (name, text) in platform::take_opened() {
            cmds.push(Command::LoadText(name, text));
        }
        if let Some(f) = platform::take_fragment_change() {
            cmds.push(Command::OpenLink(f));
        }
        self.keys(&ctx, &mut cmds);

        self.refresh_mesh();
        self.refresh_gpu();
        self.refresh_model();

        let t = web_time::Instant::now();
        egui::Panel::top("menu").show(ui, |ui| panels::menu_bar(ui, self, &mut cmds));
        egui::Panel::bottom("validation").resizable(true).default_size(110.0).show(ui, |ui| {
            panels::validation(ui, self);
        });
        egui::Panel::left("attributes").resizable(true).default_size(340.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| panels::side(ui, self));
        });
        self.timings.panels = since(t);
        self.refresh_focus();
        let t = web_time::Instant::now();
        egui::CentralPanel::default().show(ui, |ui| self.views(ui));
        self.timings.views = since(t);

        for c in cmds {
            self.run(&ctx, c);
        }
        self.refresh_mesh();
        self.refresh_gpu();
        self.refresh_model();
        self.timings.validate = self.editor.validate_ms();
        self.autosave(&ctx);
        let t = web_time::Instant::now();
        platform::publish(&self.state_json());
        self.timings.publish = since(t);
        self.timings.ui = since(t0);
    }

    /// Stores the settings (with the document) when they changed: at once, or (while they
    /// keep changing, e.g. during a drag) [`SAVE_INTERVAL_S`] seconds after the last store,
    /// with a repaint requested for then so the last change is never left unsaved.
    fn autosave(&mut self, ctx: &egui::Context) {
        let changed = self
            .saved
            .as_ref()
            .is_none_or(|(rev, s, _)| *rev != self.editor.revision() || *s != self.settings);
        if !changed {
            return;
        }
        let now = web_time::Instant::now();
        let wait = self
            .saved
            .as_ref()
            .map_or(0.0, |(_, _, t)| SAVE_INTERVAL_S - now.duration_since(*t).as_secs_f64());
        if wait > 0.0 {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait));
            return;
        }
        if let Ok(json) = serde_json::to_string(&self.settings_to_save()) {
            platform::save_settings(&json);
        }
        self.saved = Some((self.editor.revision(), self.settings.clone(), now));
    }

    /// Keyboard undo / redo.
    fn keys(&self, ctx: &egui::Context, cmds: &mut Vec<Command>) {
        let (undo, redo) = ctx.input_mut(|i| {
            let redo = i
                .consume_key(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z)
                || i.consume_key(egui::Modifiers::COMMAND, egui::Key::Y);
            let undo = i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z);
            (undo, redo)
        });
        if undo && !ctx.egui_wants_keyboard_input() {
            cmds.push(Command::Undo);
        }
        if redo && !ctx.egui_wants_keyboard_input() {
            cmds.push(Command::Redo);
        }
    }

    /// When the validation panel's selection changed: find what its message names, highlight
    /// it and frame it in both views. A document edit keeps the focus but recomputes it.
    fn refresh_focus(&mut self) {
        let sel = self.editor.selection.clone();
        if sel == self.focused_selection && self.focus.is_none() == sel.is_none() {
            return;
        }
        let newly = sel != self.focused_selection;
        self.focused_selection.clone_from(&sel);
        let Some(sel) = sel else {
            self.focus = None;
            return;
        };
        let report = self.editor.report();
        let kinds = report
            .errors
            .iter()
            .map(|e| (&e.attribute, e.index, focus::Kind::Error(&e.kind)))
            .chain(
                report
                    .warnings
                    .iter()
                    .map(|w| (&w.attribute, w.index, focus::Kind::Warning(&w.kind))),
            );
        let picked = kinds
            .enumerate()
            .find(|(k, (a, i, _))| {
                sel.item.is_none_or(|it| it == *k) && **a == sel.attribute && *i == sel.index
            })
            .map(|(_, m)| m);
        let loops = self.editor.loops();
        let f = picked.and_then(|(a, i, kind)| {
            focus::of_message(self.editor.raw(), loops.as_deref(), a, i, kind)
        });
        let Some(f) = f else {
            self.focus = None;
            return;
        };
        let net = self.net();
        let h = linked::highlight(
            f,
            self.editor.raw(),
            loops.as_deref(),
            self.editor.patch(),
            net.as_ref().map(|(_, _, p)| p.as_slice()),
        );
        if newly {
            if let Some((lo, hi)) = h.frame3d {
                self.settings.camera.fit(lo, hi);
            }
            if h.frame_uv.is_some() {
                self.settings.diagram_window = h.frame_uv;
            }
            if let Focus::Point(k) = f {
                self.selected_point = Some(k);
            }
            self.status = format!("selected {}", h.label);
        }
        self.focus = Some((f, h));
    }

    fn views(&mut self, ui: &mut Ui) {
        let full = ui.available_rect_before_wrap();
        let split = full.width() * 0.58;
        let left =
            Rect::from_min_max(full.min, egui::pos2(full.left() + split - 3.0, full.bottom()));
        let right = Rect::from_min_max(egui::pos2(full.left() + split + 3.0, full.top()), full.max);
        self.rects.insert("view3d".into(), left);
        self.rects.insert("diagram".into(), right);
        let hover3d = self.view_3d(ui, left);
        let hover_uv = self.view_diagram(ui, right);
        let t = web_time::Instant::now();
        self.hover = match (hover3d, hover_uv, self.editor.patch()) {
            (Some((mvp, ndc)), _, Some(patch)) => self.mesh.core.as_ref().and_then(|m| {
                let (o, d) = pick::ray(&mvp, ndc)?;
                let p = pick::pick(patch.surface(), m, o, d)?;
                Some(Hover::at(patch, p.uv, Source::View3d))
            }),
            (_, Some(uv), Some(patch)) => Some(Hover::at(patch, uv, Source::Diagram)),
            _ => None,
        };
        self.timings.pick = since(t);
    }

    /// The 3D view with the control net of the document being edited, the analysis controls and
    /// legend; returns the hovered position (projection-view matrix, NDC) to pick.
    fn view_3d(&mut self, ui: &mut Ui, rect: Rect) -> Option<(glam::Mat4, [f32; 2])> {
        let net = self.net();
        let empty = Vec::new();
        let (gpu, shade, shown) = self.view_data();
        let open_edges: &[[[f64; 3]; 2]] = if shown { &self.model_edges } else { &[] };
        let edge_colour = egui::Color32::from_rgb(
            crate::model_view::OPEN_EDGE[0],
            crate::model_view::OPEN_EDGE[1],
            crate::model_view::OPEN_EDGE[2],
        );
        let input = view3d::View3dInput {
            show: &self.settings.show,
            shade,
            net: net.as_ref().map(|(nu, nv, p)| (*nu, *nv, p.as_slice())),
            selected: self.selected_point,
            marker: self
                .hover
                .filter(|h| h.source == Source::Diagram)
                .map(|h| h.point)
                .or_else(|| self.focus.as_ref().and_then(|(_, h)| h.mark3d)),
            highlight: self.focus.as_ref().map_or(&empty, |(_, h)| &h.lines3d),
            open_edges: (open_edges, edge_colour),
        };
        let mut ui3 = ui.new_child(egui::UiBuilder::new().max_rect(rect));
        let out = view3d::ui(&mut ui3, &mut self.settings.camera, &self.renderer, &gpu, &input);
        self.handles3d = out.handles;
        self.marker3d = out.marker;
        if let Some((k, p)) = out.dragged {
            if let Some(old) = self.editor.point(k) {
                self.selected_point = Some(k);
                self.editor.set_point(k, [p[0], p[1], p[2], old[3]], Some(&format!("drag P{k}")));
            }
        }
        if out.drag_ended {
            self.editor.end_coalesce();
        }
        // The patch of the model under the pointer; a click on one selects it for editing.
        let model_pick = |ndc: [f32; 2]| {
            let (o, d) = pick::ray(&out.mvp, ndc)?;
            self.scene_model.as_ref()?.pick(o, d)
        };
        let shown = self.model_shown();
        self.model_hover = out.hover_ndc.filter(|_| shown).and_then(model_pick);
        let picked = out.clicked_ndc.filter(|_| shown).and_then(model_pick);
        if let Some(k) = picked.filter(|&k| self.model.as_ref().is_some_and(|m| m.active != k)) {
            let ctx = ui.ctx().clone();
            self.run(&ctx, Command::PickPatch(k));
        }
        if self.model_shown() {
            // No surface hover: the view shows the scene, not this patch's mesh.
            self.model_overlay(ui, rect);
            return None;
        }
        self.analysis_overlay(ui, rect);
        let painter = ui.painter_at(rect);
        if let Some(h) = self.hover.filter(|h| h.source == Source::View3d) {
            linked::readout(&painter, rect, &h.text());
        }
        out.hover_ndc.map(|ndc| (out.mvp, ndc))
    }

    /// The analysis controls over the 3D view's top-left corner and the legend in its
    /// bottom-right one.
    fn analysis_overlay(&mut self, ui: &mut Ui, rect: Rect) {
        let bar = Rect::from_min_size(
            rect.min + egui::vec2(8.0, 6.0),
            egui::vec2(rect.width() - 16.0, 24.0),
        );
        let mut child = ui.new_child(egui::UiBuilder::new().max_rect(bar));
        let field = self.curvature.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| f);
        let rects = &mut self.rects;
        // A panel-coloured frame, so the controls read as on the side panels (the view is dark).
        let frame = egui::Frame::new()
            .fill(child.visuals().panel_fill.gamma_multiply(0.92))
            .corner_radius(4.0)
            .inner_margin(egui::Margin::symmetric(6, 2));
        frame.show(&mut child, |ui| {
            analysis::controls(ui, &mut self.settings.analysis, field, &mut |n, r| {
                rects.insert(n.to_owned(), r);
            });
        });
        let a = &self.settings.analysis;
        let painter = ui.painter_at(rect);
        if let (true, Some(f)) = (a.shading.is_curvature(), field) {
            let note = match (f.limits, f.undefined) {
                (0, 0) => String::new(),
                (l, 0) => format!("{l} vertices at poles/collapsed edges: limit from inside"),
                (l, u) => {
                    format!("{l} vertices: limit from inside; {u} with no tangent plane (grey)")
                }
            };
            analysis::legend(&painter, rect, a.shading, analysis::curvature_range(a, f), &note);
        }
        let dev = self.deviation.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| f);
        if let (Shading::Deviation, Some(d)) = (a.shading, dev) {
            let note = format!("max {:.2}, mean {:.2} of {:.2e}", d.max, d.mean, d.tolerance);
            analysis::legend(&painter, rect, a.shading, 1.0, &note);
        }
    }

    /// The diagram with its trim handles, zoom (wheel), the focus highlight and the cursor
    /// mark; returns the hovered (u, v) inside the active range.
    fn view_diagram(&mut self, ui: &mut Ui, right: Rect) -> Option<DVec2> {
        let loops = self.editor.loops();
        let key = (
            self.editor.revision(),
            self.mesh_key,
            right.size().round().x as u32,
            right.size().round().y as u32,
            self.settings.mesh_overlay,
        );
        if self.scene.as_ref().is_none_or(|(k, _)| *k != key) {
            let t = web_time::Instant::now();
            let valid = if self.editor.is_valid() { self.editor.patch() } else { None };
            let scene = diagram_view::build(
                self.editor.raw(),
                valid,
                &self.mesh,
                right.size(),
                self.settings.mesh_overlay,
            );
            self.scene = Some((key, scene.map(|s| (s.viewport, s))));
            self.timings.scene = since(t);
        }
        // Zoom: the wheel over the diagram, about the pointer.
        let pointer = ui.input(|i| i.pointer.hover_pos()).filter(|p| right.contains(*p));
        if let Some((full, scene)) = self.scene.as_mut().and_then(|(_, s)| s.as_mut()) {
            let w = self.settings.diagram_window;
            let vp = w.map_or(*full, |w| linked::zoomed(*full, w));
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if let (Some(p), true) = (pointer, scroll != 0.0) {
                let at = vp
                    .to_uv(DVec2::new(f64::from(p.x - right.left()), f64::from(p.y - right.top())));
                let cur = w.unwrap_or([vp.uv_min.x, vp.uv_min.y, vp.uv_max.x, vp.uv_max.y]);
                self.settings.diagram_window =
                    Some(linked::zoom_about(cur, at, f64::from((-scroll * 0.002).exp())));
            }
            scene.viewport =
                self.settings.diagram_window.map_or(*full, |w| linked::zoomed(*full, w));
        }
        let scene = self.scene.as_ref().and_then(|(_, s)| s.as_ref()).map(|(_, s)| s);
        let mut uid = ui.new_child(egui::UiBuilder::new().max_rect(right));
        let out = diagram_view::ui(&mut uid, scene, loops.as_deref());
        self.trim_handles = out.handles;
        let vp = scene.map(|s| s.viewport);
        if let Some(vp) = vp {
            let hl = self.focus.as_ref().map(|(_, h)| h);
            linked::paint_diagram(&ui.painter_at(right), right, &vp, hl, self.hover.as_ref());
        }
        if let (Some((li, ci, k, uv)), Some(mut loops)) = (out.dragged, loops) {
            if let Some(c) = loops.get_mut(li).and_then(|l| l.curves.get_mut(ci)) {
                // Keep a closed curve closed: coinciding first and last points move together.
                let last = c.pts.len() - 1;
                let (a, b) = (c.point(0), c.point(last));
                let closed = last > 0 && (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-12;
                c.set_point(k, uv);
                if closed && (k == 0 || k == last) {
                    c.set_point(if k == 0 { last } else { 0 }, uv);
                }
                self.editor.set_loops(&loops, Some(&format!("drag trim {li} {ci} {k}")));
            }
        }
        if out.drag_ended {
            self.editor.end_coalesce();
        }
        let (vp, p) = (vp?, pointer?);
        let uv = vp.to_uv(DVec2::new(f64::from(p.x - right.left()), f64::from(p.y - right.top())));
        let s = self.editor.patch()?.surface();
        (s.u_range().contains(uv.x) && s.v_range().contains(uv.y)).then_some(uv)
    }

    /// The control net of the document (`nu`, `nv`, Euclidean points) when it is consistent.
    fn net(&self) -> Option<(usize, usize, Vec<[f64; 3]>)> {
        let raw = self.editor.raw();
        let (nu, nv) = (raw.nu?, raw.nv?);
        if !(nu >= 1.0 && nv >= 1.0 && nu.fract() == 0.0 && nv.fract() == 0.0 && nu * nv <= 1.0e6) {
            return None;
        }
        let (nu, nv) = (nu as usize, nv as usize);
        let pts: Option<Vec<[f64; 3]>> =
            (0..nu * nv).map(|k| self.editor.point(k).map(|p| [p[0], p[1], p[2]])).collect();
        pts.map(|p| (nu, nv, p))
    }

    /// Settings with the current document, for storage.
    #[must_use]
    pub fn settings_to_save(&self) -> Settings {
        Settings { patch_json: self.editor.to_json(), ..self.settings.clone() }
    }

    /// The state published to `window.__nurbsEditor` each frame (for tests and automation).
    #[must_use]
    pub fn state_json(&self) -> String {
        let r = |rect: &Rect| [rect.left(), rect.top(), rect.width(), rect.height()];
        let rects: serde_json::Map<String, serde_json::Value> =
            self.rects.iter().map(|(k, v)| (k.clone(), serde_json::json!(r(v)))).collect();
        let frame = serde_json::json!({
            "ready": self.editor.patch().is_some() && self.frame > 1,
            "frame": self.frame,
            "triangles": self.mesh.triangle_count(),
            "vertices": self.mesh.positions.len(),
            "maxDeviation": self.mesh.max_deviation,
            "tolerance": self.tolerance(),
            "toleranceRel": self.settings.tolerance_rel,
            "minAngle": self.settings.min_angle,
            "remeshMs": self.timings.remesh,
            "frameMs": self.timings.ui,
            "timings": self.timings,
            "remeshCount": self.remesh_count,
            "selection": self.editor.selection.as_ref().map(|s| serde_json::json!({"attribute": s.attribute, "index": s.index})),
            "status": self.status,
            "rects": rects,
            "handles3d": self.handles3d.iter().map(|(k, p)| serde_json::json!([k, p.x, p.y])).collect::<Vec<_>>(),
            "trimHandles": self.trim_handles.iter().map(|(l, c, k, p)| serde_json::json!([l, c, k, p.x, p.y])).collect::<Vec<_>>(),
            "name": self.settings.patch_name,
            "camera": self.settings.camera,
            "show": self.settings.show,
            "analysis": self.settings.analysis,
            "shade": { "mode": self.shade().mode, "map": self.shade().map },
            "curvature": self.curvature.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| serde_json::json!({
                "gaussian": f.gaussian_minmax, "mean": f.mean_minmax, "gaussianP95": f.gaussian_p95,
                "meanP95": f.mean_p95, "limits": f.limits, "undefined": f.undefined, "ms": f.ms,
            })),
            "deviation": self.deviation.as_ref().filter(|(k, _)| *k == self.mesh_key).map(|(_, f)| serde_json::json!({
                "max": f.max, "mean": f.mean, "tolerance": f.tolerance, "triangles": f.per_triangle.len(), "ms": f.ms,
            })),
            "hover": self.hover,
            "marker3d": self.marker3d.map(|p| [p.x, p.y]),
            "focus": self.focus.as_ref().map(|(f, h)| serde_json::json!({
                "what": format!("{f:?}"), "label": h.label, "frameUv": h.frame_uv, "mark3d": h.mark3d,
                "markUv": h.mark_uv, "lines3d": h.lines3d.len(), "linesUv": h.lines_uv.len(),
            })),
            "diagramWindow": self.settings.diagram_window,
            "diagramViewport": self.scene.as_ref().and_then(|(_, s)| s.as_ref()).map(|(_, s)| {
                let v = s.viewport;
                serde_json::json!({"uvMin": [v.uv_min.x, v.uv_min.y], "uvMax": [v.uv_max.x, v.uv_max.y], "origin": [v.origin.x, v.origin.y], "scale": [v.scale.x, v.scale.y]})
            }),
            "scenePatches": self.model.as_ref().map(|d| d.rows.iter().map(|r| serde_json::json!({"name": r.name, "valid": r.valid, "triangles": r.triangles, "error": r.error, "warnings": r.warnings})).collect::<Vec<_>>()),
            "sceneActive": self.model.as_ref().map(|d| d.active),
            "sceneFormat": self.model.as_ref().map(|d| d.format.name()),
            "sceneSaved": self.saved_scene.as_ref().map(|s| serde_json::json!({"file": s.file_name, "format": s.format, "warnings": s.warnings})),
            "model": self.model_state(),
            "link": self.link.as_ref().ok(),
            "linkError": self.link.as_ref().err().filter(|e| !e.is_empty()),
        })
        .to_string();
        // The document's part changes only with its revision: serialised once per revision.
        let rev = self.editor.revision();
        let mut cache = self.doc_state.borrow_mut();
        if cache.as_ref().is_none_or(|(r, _)| *r != rev) {
            let report = self.editor.report();
            let loops = self.editor.loops().unwrap_or_default();
            let points: Vec<[f64; 4]> =
                (0..self.editor.point_count()).filter_map(|k| self.editor.point(k)).collect();
            let doc = serde_json::json!({
                "valid": self.editor.is_valid(),
                "errors": report.errors.iter().map(|e| serde_json::json!({"attribute": e.attribute, "index": e.index, "message": e.message()})).collect::<Vec<_>>(),
                "warnings": report.warnings.iter().map(|w| serde_json::json!({"attribute": w.attribute, "index": w.index, "message": w.message()})).collect::<Vec<_>>(),
                "senses": loops.iter().map(|l| l.sense).collect::<Vec<_>>(),
                "points": points,
                "revision": rev,
                "canUndo": self.editor.can_undo(),
                "canRedo": self.editor.can_redo(),
            });
            *cache = Some((rev, doc.to_string()));
        }
        let doc = cache.as_ref().map_or("{}", |(_, d)| d.as_str());
        // Both are JSON objects: join their members.
        format!("{},{}", &frame[..frame.len() - 1], &doc[1..])
    }
}
