//! The 3D view: an orbit camera, the mesh drawn with raw GL through an `egui_glow` paint
//! callback (depth-tested, lit), wireframe / isoparms / normals as GL lines, and the control net
//! with draggable handles drawn by egui on top.

use std::sync::{Arc, Mutex};

use egui::{Color32, Pos2, Rect, Sense, Stroke, Vec2};
use egui_glow::glow::{self, HasContext};
use glam::{Mat4, Vec3, Vec4};
use serde::{Deserialize, Serialize};

use crate::preview::PreviewMesh;

/// Orbit camera around a target (z up).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct Camera {
    /// Rotation about z, radians.
    pub yaw: f32,
    /// Elevation, radians.
    pub pitch: f32,
    /// Distance from the target.
    pub distance: f32,
    /// The point looked at.
    pub target: [f32; 3],
}

impl Default for Camera {
    fn default() -> Self {
        Camera { yaw: -2.2, pitch: 0.6, distance: 8.0, target: [2.0, 2.0, 0.0] }
    }
}

impl Camera {
    /// Frames a bounding box.
    pub fn fit(&mut self, lo: [f32; 3], hi: [f32; 3]) {
        let c = Vec3::from(lo).lerp(Vec3::from(hi), 0.5);
        let d = (Vec3::from(hi) - Vec3::from(lo)).length().max(1e-3);
        self.target = c.into();
        self.distance = d * 1.45;
    }

    fn eye(&self) -> Vec3 {
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        Vec3::from(self.target) + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    fn basis(&self) -> (Vec3, Vec3) {
        let fwd = (Vec3::from(self.target) - self.eye()).normalize_or_zero();
        let right = fwd.cross(Vec3::Z).normalize_or(Vec3::X);
        let up = right.cross(fwd);
        (right, up)
    }

    /// The combined projection-view matrix for an aspect ratio.
    #[must_use]
    pub fn matrix(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.01).max(1e-4);
        perspective(0.8, aspect.max(1e-3), near, self.distance * 20.0 + 10.0)
            * look_at(self.eye(), Vec3::from(self.target), Vec3::Z)
    }
}

/// OpenGL perspective projection (clip z in -1..1), vertical field of view `fovy`.
fn perspective(fovy: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (0.5 * fovy).tan();
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
        Vec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
    )
}

/// Right-handed view matrix looking from `eye` at `target`.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize_or(Vec3::NEG_Z);
    let s = f.cross(up).normalize_or(Vec3::X);
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Which layers the 3D view shows.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default)]
pub struct Show3d {
    /// Lit, shaded triangles.
    pub shaded: bool,
    /// Triangle edges.
    pub wireframe: bool,
    /// The control net and its handles.
    pub control_net: bool,
    /// Isoparametric curves at the knots.
    pub isoparms: bool,
    /// Vertex normals.
    pub normals: bool,
}

impl Default for Show3d {
    fn default() -> Self {
        Show3d { shaded: true, wireframe: false, control_net: true, isoparms: true, normals: false }
    }
}

/// A scalar per vertex or per triangle for the colour-mapped analysis shading.
#[derive(Clone, Copy, Debug)]
pub enum Values<'a> {
    /// None (lit or zebra shading).
    None,
    /// One value per vertex (interpolated across triangles).
    PerVertex(&'a [f32]),
    /// One value per triangle (each triangle flat).
    PerTriangle(&'a [f32]),
}

/// Geometry uploaded to the GPU once per mesh (and per analysis value set).
#[derive(Default)]
pub struct GpuData {
    /// Changes whenever the data does.
    pub rev: u64,
    /// Position, normal and value per vertex (7 floats).
    tri: Vec<f32>,
    /// Triangles; empty when `tri` holds three vertices per triangle (per-triangle values).
    idx: Vec<u32>,
    wire: Vec<f32>,
    iso: Vec<f32>,
    nrm: Vec<f32>,
    /// The colour map (RGBA texels) of the analysis shading, if it uses one.
    cmap: Option<Vec<u8>>,
}

impl GpuData {
    /// Builds the buffers of a mesh and its isoparms; `normal_len` is the drawn normals' length,
    /// `values` the analysis values and `cmap` their colour map.
    #[must_use]
    pub fn build(
        rev: u64,
        m: &PreviewMesh,
        iso: &[Vec<[f32; 3]>],
        normal_len: f32,
        values: Values<'_>,
        cmap: Option<Vec<u8>>,
    ) -> Self {
        let vertex = |tri: &mut Vec<f32>, k: usize, val: f32| {
            tri.extend_from_slice(&m.positions[k]);
            tri.extend_from_slice(&m.normals[k]);
            tri.push(val);
        };
        let mut tri = Vec::new();
        let mut idx = Vec::new();
        match values {
            Values::PerTriangle(vals) if vals.len() == m.triangle_count() => {
                tri.reserve(m.indices.len() * 7);
                for (t, &val) in m.indices.chunks_exact(3).zip(vals) {
                    for &k in t {
                        vertex(&mut tri, k as usize, val);
                    }
                }
            }
            _ => {
                let vals = match values {
                    Values::PerVertex(v) if v.len() == m.positions.len() => Some(v),
                    _ => None,
                };
                tri.reserve(m.positions.len() * 7);
                for k in 0..m.positions.len() {
                    vertex(&mut tri, k, vals.map_or(0.0, |v| v[k]));
                }
                idx.clone_from(&m.indices);
            }
        }
        let mut wire = Vec::with_capacity(m.indices.len() * 6);
        for t in m.indices.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                wire.extend_from_slice(&m.positions[a as usize]);
                wire.extend_from_slice(&m.positions[b as usize]);
            }
        }
        let mut isov = Vec::new();
        for line in iso {
            for w in line.windows(2) {
                isov.extend_from_slice(&w[0]);
                isov.extend_from_slice(&w[1]);
            }
        }
        let mut nrm = Vec::with_capacity(m.positions.len() * 6);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            nrm.extend_from_slice(p);
            nrm.extend((0..3).map(|c| p[c] + n[c] * normal_len));
        }
        GpuData { rev, tri, idx, wire, iso: isov, nrm, cmap }
    }

    /// Whether the triangles are drawn unindexed (per-triangle values).
    #[must_use]
    pub fn is_flat(&self) -> bool {
        self.idx.is_empty() && !self.tri.is_empty()
    }
}

struct Gl3d {
    tri_prog: glow::Program,
    line_prog: glow::Program,
    vao: glow::VertexArray,
    tri_vbo: glow::Buffer,
    ibo: glow::Buffer,
    line_vbos: [glow::Buffer; 3],
    cmap: glow::Texture,
    counts: [i32; 4],
    flat: bool,
    rev: Option<u64>,
}

const TRI_VS: &str = r"#version 300 es
precision highp float;
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in float a_val;
uniform mat4 u_mvp;
out vec3 v_nrm;
out vec3 v_pos;
out float v_val;
void main() {
  v_nrm = a_nrm; v_pos = a_pos; v_val = a_val;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
}
";
/// Modes: 0 lit (front blue, back orange), 1 colour map (`t = val * u_map.x + u_map.y` into the
/// colour-map texture, lightly shaded), 2 zebra (reflection of stripes perpendicular to `u_zdir`,
/// `u_zwidth` radians each, anti-aliased over one pixel).
const TRI_FS: &str = r"#version 300 es
precision highp float;
in vec3 v_nrm;
in vec3 v_pos;
in float v_val;
uniform vec3 u_eye;
uniform vec3 u_light;
uniform int u_mode;
uniform vec2 u_map;
uniform sampler2D u_cmap;
uniform vec3 u_zdir;
uniform float u_zwidth;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_nrm);
  vec3 vd = normalize(u_eye - v_pos);
  bool back = dot(n, vd) < 0.0;
  if (back) { n = -n; }
  vec3 l = normalize(u_light);
  float d = max(dot(n, l), 0.0);
  float fill = max(dot(n, vd), 0.0);
  if (u_mode == 2) {
    vec3 r = reflect(-vd, n);
    float s = asin(clamp(dot(r, u_zdir), -1.0, 1.0)) / u_zwidth;
    float tri = abs(fract(s) * 2.0 - 1.0);
    float w = max(fwidth(s) * 2.0, 1e-4);
    float c = smoothstep(0.5 - w, 0.5 + w, tri);
    o_color = vec4(mix(vec3(0.06), vec3(0.96), c), 1.0);
    return;
  }
  if (u_mode == 1) {
    float t = clamp(v_val * u_map.x + u_map.y, 0.0, 1.0);
    vec3 base = texture(u_cmap, vec2(t, 0.5)).rgb;
    o_color = vec4(min(base * (0.62 + 0.30 * d + 0.12 * fill), vec3(1.0)), 1.0);
    return;
  }
  vec3 base = back ? vec3(0.80, 0.52, 0.32) : vec3(0.32, 0.56, 0.86);
  vec3 h = normalize(l + vd);
  float sp = pow(max(dot(n, h), 0.0), 48.0);
  vec3 c = base * (0.18 + 0.62 * d + 0.25 * fill) + vec3(0.35) * sp;
  o_color = vec4(min(c, vec3(1.0)), 1.0);
}
";
const LINE_VS: &str = r"#version 300 es
precision highp float;
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
";
const LINE_FS: &str = r"#version 300 es
precision highp float;
uniform vec4 u_color;
out vec4 o_color;
void main() { o_color = u_color; }
";

unsafe fn program(gl: &glow::Context, vs: &str, fs: &str) -> Result<glow::Program, String> {
    // SAFETY (whole fn): plain GL object creation on the painter's current context.
    unsafe {
        let prog = gl.create_program()?;
        let mut shaders = Vec::new();
        for (kind, src) in [(glow::VERTEX_SHADER, vs), (glow::FRAGMENT_SHADER, fs)] {
            let sh = gl.create_shader(kind)?;
            gl.shader_source(sh, src);
            gl.compile_shader(sh);
            if !gl.get_shader_compile_status(sh) {
                return Err(gl.get_shader_info_log(sh));
            }
            gl.attach_shader(prog, sh);
            shaders.push(sh);
        }
        gl.link_program(prog);
        if !gl.get_program_link_status(prog) {
            return Err(gl.get_program_info_log(prog));
        }
        for sh in shaders {
            gl.detach_shader(prog, sh);
            gl.delete_shader(sh);
        }
        Ok(prog)
    }
}

impl Gl3d {
    fn new(gl: &glow::Context) -> Result<Self, String> {
        // SAFETY: GL calls on the painter's current context.
        unsafe {
            Ok(Gl3d {
                tri_prog: program(gl, TRI_VS, TRI_FS)?,
                line_prog: program(gl, LINE_VS, LINE_FS)?,
                vao: gl.create_vertex_array()?,
                tri_vbo: gl.create_buffer()?,
                ibo: gl.create_buffer()?,
                line_vbos: [gl.create_buffer()?, gl.create_buffer()?, gl.create_buffer()?],
                cmap: gl.create_texture()?,
                counts: [0; 4],
                flat: false,
                rev: None,
            })
        }
    }

    fn upload(&mut self, gl: &glow::Context, d: &GpuData) {
        // SAFETY: buffers are ours; data slices outlive the calls.
        unsafe {
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.tri_vbo));
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes(&d.tri), glow::STATIC_DRAW);
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(self.ibo));
            let ib: Vec<u8> = d.idx.iter().flat_map(|i| i.to_ne_bytes()).collect();
            gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, &ib, glow::STATIC_DRAW);
            for (k, data) in [&d.wire, &d.iso, &d.nrm].into_iter().enumerate() {
                gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.line_vbos[k]));
                gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes(data), glow::STATIC_DRAW);
                self.counts[k + 1] = (data.len() / 3) as i32;
            }
            self.flat = d.is_flat();
            self.counts[0] = if self.flat { (d.tri.len() / 7) as i32 } else { d.idx.len() as i32 };
            gl.bind_vertex_array(None);
            if let Some(texels) = &d.cmap {
                gl.bind_texture(glow::TEXTURE_2D, Some(self.cmap));
                gl.tex_image_2d(
                    glow::TEXTURE_2D,
                    0,
                    glow::RGBA8 as i32,
                    (texels.len() / 4) as i32,
                    1,
                    0,
                    glow::RGBA,
                    glow::UNSIGNED_BYTE,
                    glow::PixelUnpackData::Slice(Some(texels)),
                );
                for (p, v) in [
                    (glow::TEXTURE_MIN_FILTER, glow::LINEAR),
                    (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
                    (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
                    (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
                ] {
                    gl.tex_parameter_i32(glow::TEXTURE_2D, p, v as i32);
                }
                gl.bind_texture(glow::TEXTURE_2D, None);
            }
        }
        self.rev = Some(d.rev);
    }

    fn paint(&mut self, gl: &glow::Context, d: &GpuData, u: &Uniforms) {
        if self.rev != Some(d.rev) {
            self.upload(gl, d);
        }
        // SAFETY: GL state is restored by egui_glow after the callback; we unbind what we bound.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LEQUAL);
            gl.depth_mask(true);
            gl.clear_depth_f32(1.0);
            gl.clear(glow::DEPTH_BUFFER_BIT);
            gl.disable(glow::CULL_FACE);
            gl.disable(glow::BLEND);
            gl.bind_vertex_array(Some(self.vao));
            if u.show.shaded && self.counts[0] > 0 {
                self.draw_surface(gl, u);
            }
            gl.use_program(Some(self.line_prog));
            set_mat(gl, self.line_prog, "u_mvp", &u.mvp);
            let layers = [
                (u.show.wireframe, 0usize, [0.08, 0.10, 0.16, 1.0]),
                (u.show.isoparms, 1, [0.95, 0.85, 0.25, 1.0]),
                (u.show.normals, 2, [0.2, 0.8, 0.3, 1.0]),
            ];
            for (on, k, color) in layers {
                if on && self.counts[k + 1] > 0 {
                    let loc = gl.get_uniform_location(self.line_prog, "u_color");
                    gl.uniform_4_f32_slice(loc.as_ref(), &color);
                    gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.line_vbos[k]));
                    gl.enable_vertex_attrib_array(0);
                    gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, 12, 0);
                    gl.draw_arrays(glow::LINES, 0, self.counts[k + 1]);
                }
            }
            gl.disable_vertex_attrib_array(0);
            gl.bind_vertex_array(None);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
            gl.disable(glow::DEPTH_TEST);
        }
    }
}

impl Gl3d {
    /// The shaded triangles, in the analysis mode of `u`.
    fn draw_surface(&self, gl: &glow::Context, u: &Uniforms) {
        // SAFETY: GL calls on the painter's current context with our own objects.
        unsafe {
            let p = self.tri_prog;
            gl.use_program(Some(p));
            set_mat(gl, p, "u_mvp", &u.mvp);
            let loc = |name: &str| gl.get_uniform_location(p, name);
            gl.uniform_3_f32_slice(loc("u_eye").as_ref(), &u.eye);
            gl.uniform_3_f32_slice(loc("u_light").as_ref(), &u.light);
            gl.uniform_1_i32(loc("u_mode").as_ref(), u.shade.mode);
            gl.uniform_2_f32_slice(loc("u_map").as_ref(), &u.shade.map);
            gl.uniform_3_f32_slice(loc("u_zdir").as_ref(), &u.zdir);
            gl.uniform_1_f32(loc("u_zwidth").as_ref(), u.shade.zebra_width.max(1e-3));
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_2D, Some(self.cmap));
            gl.uniform_1_i32(loc("u_cmap").as_ref(), 0);
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.tri_vbo));
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, 28, 0);
            gl.enable_vertex_attrib_array(1);
            gl.vertex_attrib_pointer_f32(1, 3, glow::FLOAT, false, 28, 12);
            gl.enable_vertex_attrib_array(2);
            gl.vertex_attrib_pointer_f32(2, 1, glow::FLOAT, false, 28, 24);
            gl.enable(glow::POLYGON_OFFSET_FILL);
            gl.polygon_offset(1.0, 1.0);
            if self.flat {
                gl.draw_arrays(glow::TRIANGLES, 0, self.counts[0]);
            } else {
                gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(self.ibo));
                gl.draw_elements(glow::TRIANGLES, self.counts[0], glow::UNSIGNED_INT, 0);
            }
            gl.disable(glow::POLYGON_OFFSET_FILL);
            gl.disable_vertex_attrib_array(2);
            gl.disable_vertex_attrib_array(1);
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
    }
}

fn bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_ne_bytes()).collect()
}

unsafe fn set_mat(gl: &glow::Context, prog: glow::Program, name: &str, m: &[f32; 16]) {
    // SAFETY: a uniform upload on the current program.
    unsafe {
        let loc = gl.get_uniform_location(prog, name);
        gl.uniform_matrix_4_f32_slice(loc.as_ref(), false, m);
    }
}

/// How the surface is shaded this frame (see the fragment shader's modes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shade {
    /// 0 lit, 1 colour map, 2 zebra.
    pub mode: i32,
    /// Colour-map coordinate `t = value * map[0] + map[1]`.
    pub map: [f32; 2],
    /// Zebra stripe direction on the screen, radians (0: horizontal stripes).
    pub zebra_angle: f32,
    /// Zebra stripe width, radians of reflection angle.
    pub zebra_width: f32,
}

#[derive(Clone)]
struct Uniforms {
    mvp: [f32; 16],
    eye: [f32; 3],
    light: [f32; 3],
    zdir: [f32; 3],
    show: Show3d,
    shade: Shade,
}

/// The GL side of the view, shared with the paint callback (created on first paint).
#[derive(Clone, Default)]
pub struct Renderer {
    gl: Arc<Mutex<Option<Result<Gl3d, String>>>>,
}

/// What the 3D view draws this frame besides the GPU data.
pub struct View3dInput<'a> {
    /// Layers.
    pub show: &'a Show3d,
    /// The surface's shading.
    pub shade: Shade,
    /// The control net (`nu`, `nv`, Euclidean points) of the document being edited.
    pub net: Option<(usize, usize, &'a [[f64; 3]])>,
    /// The selected control point.
    pub selected: Option<usize>,
    /// A marked surface point (the linked views' cursor).
    pub marker: Option<[f64; 3]>,
    /// Highlighted polylines (what a validation message names).
    pub highlight: &'a [Vec<[f64; 3]>],
    /// Segments drawn bright over everything (the model view's open edges) and their colour.
    pub open_edges: (&'a [[[f64; 3]; 2]], Color32),
}

/// What the 3D view reports back for the frame.
pub struct View3dOutput {
    /// The view's rect.
    pub rect: Rect,
    /// A control point being dragged: its index and new Euclidean position.
    pub dragged: Option<(usize, [f64; 3])>,
    /// A drag of a control point ended.
    pub drag_ended: bool,
    /// Screen positions of the control-point handles (index, centre).
    pub handles: Vec<(usize, Pos2)>,
    /// The pointer over the view (not dragging), in normalised device coordinates.
    pub hover_ndc: Option<[f32; 2]>,
    /// Where the view was clicked (not dragged), in normalised device coordinates.
    pub clicked_ndc: Option<[f32; 2]>,
    /// The projection-view matrix of this frame.
    pub mvp: Mat4,
    /// Where the marker was drawn.
    pub marker: Option<Pos2>,
}

/// Orbit (drag), pan (shift, right or middle drag) and zoom (wheel, pinch) of the camera.
fn orbit(ui: &egui::Ui, resp: &egui::Response, cam: &mut Camera, rect: Rect) {
    let pan = ui.input(|i| i.modifiers.shift)
        || resp.dragged_by(egui::PointerButton::Secondary)
        || resp.dragged_by(egui::PointerButton::Middle);
    if resp.dragged() {
        let d = resp.drag_delta();
        if pan {
            let (r, u) = cam.basis();
            let s = cam.distance * 0.8 / rect.height().max(1.0);
            let t = Vec3::from(cam.target) - r * d.x * s + u * d.y * s;
            cam.target = t.into();
        } else {
            cam.yaw -= d.x * 0.01;
            cam.pitch = (cam.pitch + d.y * 0.01).clamp(-1.55, 1.55);
        }
    }
    if resp.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        let zoom = ui.input(|i| i.zoom_delta());
        cam.distance = (cam.distance * (-scroll * 0.002).exp() / zoom).clamp(1e-3, 1e6);
    }
}

/// Draws the view into the available space and handles orbit/pan/zoom and handle drags.
pub fn ui(
    ui: &mut egui::Ui,
    cam: &mut Camera,
    renderer: &Renderer,
    gpu: &Arc<GpuData>,
    input: &View3dInput<'_>,
) -> View3dOutput {
    let (rect, resp) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 0.0, Color32::from_rgb(0x24, 0x27, 0x2e));
    orbit(ui, &resp, cam, rect);

    let m = cam.matrix(rect.width() / rect.height().max(1.0));
    let busy = ui.input(|i| i.pointer.any_down());
    let ndc = |p: Pos2| {
        [
            (p.x - rect.left()) / rect.width().max(1.0) * 2.0 - 1.0,
            1.0 - (p.y - rect.top()) / rect.height().max(1.0) * 2.0,
        ]
    };
    let hover_ndc = resp.hover_pos().filter(|_| !resp.dragged() && !busy).map(ndc);
    let clicked_ndc = resp.interact_pointer_pos().filter(|_| resp.clicked()).map(ndc);
    let mut out = View3dOutput {
        rect,
        dragged: None,
        drag_ended: false,
        handles: Vec::new(),
        hover_ndc,
        clicked_ndc,
        mvp: m,
        marker: None,
    };
    let eye = cam.eye();
    let (r, u) = cam.basis();
    let light = (r * 0.6 + u * 0.9 + (eye - Vec3::from(cam.target)).normalize_or_zero())
        .normalize_or(Vec3::Z);
    let (sa, ca) = input.shade.zebra_angle.sin_cos();
    let uni = Uniforms {
        mvp: m.to_cols_array(),
        eye: eye.into(),
        light: light.into(),
        zdir: (u * ca + r * sa).normalize_or(Vec3::Z).into(),
        show: input.show.clone(),
        shade: input.shade,
    };
    let gl = renderer.gl.clone();
    let data = gpu.clone();
    let cb = egui_glow::CallbackFn::new(move |_info, painter| {
        let Ok(mut slot) = gl.lock() else { return };
        if slot.is_none() {
            *slot = Some(Gl3d::new(painter.gl()));
        }
        if let Some(Ok(g)) = slot.as_mut() {
            g.paint(painter.gl(), &data, &uni);
        }
    });
    painter.add(egui::PaintCallback { rect, callback: Arc::new(cb) });

    let project = |p: [f64; 3]| project(&m, rect, p);
    for line in input.highlight {
        let pts: Vec<Pos2> = line.iter().filter_map(|&p| project(p).map(|q| q.0)).collect();
        painter.add(egui::Shape::line(pts, Stroke::new(3.0, Color32::from_rgb(0xff, 0x40, 0xe0))));
    }
    let (edges, colour) = input.open_edges;
    for e in edges {
        if let (Some(a), Some(b)) = (project(e[0]), project(e[1])) {
            painter.line_segment([a.0, b.0], Stroke::new(2.5, colour));
        }
    }
    if input.show.control_net {
        if let Some(net) = input.net {
            control_net(ui, &painter, &mut out, cam, net, input.selected);
        }
    }
    if let Some((c, _)) = input.marker.and_then(project) {
        out.marker = Some(c);
        let s = Stroke::new(2.0, Color32::from_rgb(0x20, 0xff, 0xff));
        painter.circle_stroke(c, 6.0, s);
        painter.line_segment([c - Vec2::new(10.0, 0.0), c + Vec2::new(10.0, 0.0)], s);
        painter.line_segment([c - Vec2::new(0.0, 10.0), c + Vec2::new(0.0, 10.0)], s);
    }
    if let Some(Some(Err(e))) = renderer.gl.lock().ok().as_deref() {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            format!("WebGL error: {e}"),
            egui::FontId::proportional(14.0),
            Color32::RED,
        );
    }
    out
}

/// The screen position and clip w of a model point in the view `rect` (`None` behind the eye).
#[must_use]
pub fn project(m: &Mat4, rect: Rect, p: [f64; 3]) -> Option<(Pos2, f32)> {
    let c = *m * Vec4::new(p[0] as f32, p[1] as f32, p[2] as f32, 1.0);
    (c.w > 1e-6).then(|| {
        let n = c / c.w;
        (
            Pos2::new(
                rect.left() + (n.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - n.y) * 0.5 * rect.height(),
            ),
            c.w,
        )
    })
}

/// The control net and its draggable handles.
fn control_net(
    ui: &egui::Ui,
    painter: &egui::Painter,
    out: &mut View3dOutput,
    cam: &Camera,
    (nu, nv, pts): (usize, usize, &[[f64; 3]]),
    selected: Option<usize>,
) {
    let rect = out.rect;
    let (r, u) = cam.basis();
    let stroke = Stroke::new(1.0, Color32::from_rgb(0xe0, 0x60, 0x60));
    let sp: Vec<Option<(Pos2, f32)>> = pts.iter().map(|&p| project(&out.mvp, rect, p)).collect();
    for i in 0..nv {
        for j in 0..nu {
            let a = sp[i * nu + j];
            for b in [
                (j + 1 < nu).then(|| sp[i * nu + j + 1]),
                (i + 1 < nv).then(|| sp[(i + 1) * nu + j]),
            ]
            .into_iter()
            .flatten()
            {
                if let (Some(a), Some(b)) = (a, b) {
                    painter.line_segment([a.0, b.0], stroke);
                }
            }
        }
    }
    for (k, s) in sp.iter().enumerate() {
        let Some((pos, depth)) = *s else { continue };
        if !rect.contains(pos) {
            continue;
        }
        let id = ui.scope_id().with(("cp3d", k));
        let h = ui.interact(Rect::from_center_size(pos, Vec2::splat(12.0)), id, Sense::drag());
        let hot = h.hovered() || h.dragged() || selected == Some(k);
        painter.circle(
            pos,
            if hot { 5.5 } else { 4.0 },
            if hot { Color32::YELLOW } else { Color32::from_rgb(0xf0, 0x80, 0x80) },
            Stroke::new(1.0, Color32::BLACK),
        );
        out.handles.push((k, pos));
        if h.dragged() {
            let d = h.drag_delta();
            // Drag in the view plane, at the point's depth.
            let s = depth * 2.0 * (0.4f32).tan() / rect.height().max(1.0);
            let w = r * d.x * s - u * d.y * s;
            let p = pts[k];
            out.dragged =
                Some((k, [p[0] + f64::from(w.x), p[1] + f64::from(w.y), p[2] + f64::from(w.z)]));
        }
        if h.drag_stopped() {
            out.drag_ended = true;
        }
    }
}
