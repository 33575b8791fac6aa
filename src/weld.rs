//! Scene tessellation with welds (docs/FORMAT.md "Stitching"): a model exported as one patch per
//! face meshes without cracks along the edges its stitching ids name.
//!
//! [`tessellate_patches`] (and [`tessellate_scene`], which validates first) meshes every patch
//! to one tolerance `T` and merges the meshes into a [`SceneMesh`]. Boundaries with the same
//! non-negative edge id (trim curves with `trimcurves.edgeid`, sides of the active range with
//! `stitch.edgeid`; in one patch or across patches) are one **edge**:
//! - The edge is sampled once in 3D ([`polyline`](self)): flattened on its first use's parameter,
//!   a segment split while *any* use fails the boundary criteria of the tessellator on its own
//!   surface (its `S(C(t))` within the target of the chord, the chord's points within it of
//!   `S(lerp uv)`, the uv chord within the uv tolerance, `max_edge`); every other use's parameter
//!   at a vertex is the projection of that point onto its own `S(C(t))`. Edge ends meet at
//!   model vertices (where consecutive welded curves of a loop or two welded sides at a corner
//!   join), which take one position for every edge and patch there.
//! - Every patch is meshed with its welded curves and sides prescribed: their polylines are
//!   those parameters. Where refinement still splits such a boundary edge (rare: for a
//!   triangle's shape or an encroaching point; or a point lands on it, a crease line meets it:
//!   [`missed`](self) finds them in the mesh itself), the split is added to the edge for every
//!   use and the other uses' patches are meshed again, in rounds, until no patch splits a welded
//!   edge; after two rounds the welded boundaries are locked (refinement inserts interior points
//!   instead), so the rounds end (3 at most on the corpus models). Meshing again mostly
//!   *resumes* the patch's refinement (kept from its last round): the new points are inserted
//!   into the boundary edges they lie on and refinement goes on from the faces that changed,
//!   with the same measures, so the mesh is certified as a fresh one (see
//!   `tessellate::refine::resume`). A patch is meshed afresh instead where a point cannot be
//!   inserted that way or more points are new than 5% of its triangles (a mesh made for them
//!   from the start has fewer triangles).
//! - The merged mesh keeps each patch's own vertices (its normals `Su x Sv` and its uvs: a
//!   crease has two normals, a seam two uvs), but a welded vertex's **position** is the edge's
//!   shared one, bitwise the same in every use: the mean of the uses' exact points. So the mesh
//!   is closed in its position topology ([`position_topology`]: vertices at the same position
//!   are one), which is what [`SceneTessellation::topology`] reports (a closed solid has no open
//!   edge).
//! - Faces whose `Su x Sv` points into the solid are flipped (see [`orient`](self)): their
//!   triangles then wind clockwise in their (u, v), and their normals are `-(Su x Sv)`.
//!
//! # Tolerance
//! Every triangle stays within `T` of its own surface: a patch whose welded vertices lie `d`
//! from its own surface (the uses' mean is not exactly on every use) is meshed to `T - 2d`, and
//! its [`crate::Mesh::max_deviation`] includes `d`. Uses that disagree by more than `T` get a
//! [`WeldWarning`] naming the edge and the patches and are still welded at their mean (then that
//! patch is meshed to `T / 2` and its deviation can exceed `T` by what the model's own data
//! disagree), unless they are so far apart (more than a tenth of the edge's length) that they
//! cannot be the same edge: then they are not welded at all (a warning says so) and stay open,
//! except at model vertices their ends share with welded edges (a straight seam whose only
//! vertices are its ends can so stay closed).
//!
//! Scenes without stitching attributes (or with `weld` off) are meshed patch by patch as
//! before and merged ([`SceneMesh::merge`]); nothing is moved or flipped.

mod orient;
mod parallel;
mod polyline;
mod uses;

use std::fmt;

use glam::DVec3;

pub use crate::mesh::{position_index, position_topology, Topology};
pub use parallel::thread_count;

use crate::mesh::Mesh;
use crate::model::Patch;
use crate::sampler::Sampler;
use crate::scene::{Scene, SceneMesh};
use crate::tessellate::prescribed::{BoundarySplit, Prescribed};
use crate::tessellate::{TessellateError, TessellateOptions};
use crate::trim::criteria_for;
use polyline::{UseCtx, Vertex};
use uses::{Boundary, Edge, Element};

/// Rounds of meshing again after splits of welded edges, at most.
const MAX_ROUNDS: usize = 16;

/// Options of [`tessellate_patches`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct SceneOptions {
    /// The tessellation options of every patch. `tolerance: None` is [`scene_tolerance`] (one
    /// tolerance for the whole scene); the triangle budget is per patch.
    pub tessellate: TessellateOptions,
    /// Whether boundaries with equal edge ids are welded (default true).
    pub weld: bool,
    /// Threads to mesh patches on (0, the default: every core; 1: the calling thread only).
    /// The result is the same for any count. Always 1 in WebAssembly or without the default
    /// feature `parallel`.
    pub threads: usize,
}

impl SceneOptions {
    /// The defaults: [`TessellateOptions::DEFAULT`], welding, every core.
    pub const DEFAULT: SceneOptions =
        SceneOptions { tessellate: TessellateOptions::DEFAULT, weld: true, threads: 0 };

    /// Sets the tessellation options.
    #[must_use]
    pub const fn with_tessellate(mut self, options: TessellateOptions) -> Self {
        self.tessellate = options;
        self
    }
    /// Turns welding on or off.
    #[must_use]
    pub const fn with_weld(mut self, weld: bool) -> Self {
        self.weld = weld;
        self
    }
    /// Sets the number of threads (0: every core).
    #[must_use]
    pub const fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads;
        self
    }
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Something welding noticed: uses of an edge that disagree, a patch left out, a welded edge
/// that is not all in its patches' meshes.
#[derive(Clone, Debug, PartialEq)]
pub struct WeldWarning {
    /// The edge id, when the warning is about one.
    pub edge: Option<u64>,
    /// The patches concerned, by name.
    pub patches: Vec<String>,
    /// What happened.
    pub message: String,
}

impl fmt::Display for WeldWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.edge {
            Some(id) => write!(f, "edge {id} ({}): {}", self.patches.join(", "), self.message),
            None => write!(f, "{}: {}", self.patches.join(", "), self.message),
        }
    }
}

/// Counters of a scene tessellation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WeldStats {
    /// Distinct edge ids.
    pub edges: usize,
    /// Edges welded (the others' uses are too far apart).
    pub welded_edges: usize,
    /// Meshing rounds (1 when no patch split a welded edge).
    pub rounds: usize,
    /// Patch tessellations run, over all rounds.
    pub tessellations: usize,
    /// Of those, the ones that resumed the patch's earlier refinement with the points other
    /// uses added to its welded edges (instead of meshing it again from scratch).
    pub resumed: usize,
}

/// A scene's mesh and what welding found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneTessellation {
    /// The merged mesh: each patch's vertices and triangles, welded positions shared.
    pub mesh: SceneMesh,
    /// The merged mesh's position topology (its open edges).
    pub topology: Topology,
    /// Per patch (in [`SceneMesh::patches`] order): whether its triangles were flipped.
    pub flipped: Vec<bool>,
    /// Per patch: its mesh's largest deviation from its own surface (welded vertices' offsets
    /// included).
    pub deviations: Vec<f64>,
    /// What welding noticed.
    pub warnings: Vec<WeldWarning>,
    /// Counters.
    pub stats: WeldStats,
}

impl SceneTessellation {
    /// Patch `k`'s part of the merged mesh as a mesh of its own (its vertices renumbered from
    /// 0, welded positions as in the merged mesh); empty for an index past the last patch.
    #[must_use]
    pub fn patch_mesh(&self, k: usize) -> Mesh {
        let m = &self.mesh.mesh;
        let Some(&(first, count)) = self.mesh.triangle_ranges().get(k) else {
            return Mesh::default();
        };
        let tris = &m.indices[3 * first..3 * (first + count)];
        let mut remap = std::collections::BTreeMap::new();
        for &i in tris {
            let next = remap.len() as u32;
            remap.entry(i).or_insert(next);
        }
        let mut order: Vec<(u32, u32)> = remap.iter().map(|(&old, &new)| (new, old)).collect();
        order.sort_unstable();
        let pick = |v: &[[f64; 3]]| order.iter().map(|&(_, o)| v[o as usize]).collect();
        Mesh {
            positions: pick(&m.positions),
            normals: pick(&m.normals),
            uvs: order.iter().map(|&(_, o)| m.uvs[o as usize]).collect(),
            indices: tris.iter().map(|i| remap[i]).collect(),
            max_deviation: self.deviations.get(k).copied().unwrap_or(m.max_deviation),
            tolerance: m.tolerance,
            ..Mesh::default()
        }
    }
}

/// A patch that could not be meshed.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The patch's name (`None` for an option error).
    pub patch: Option<String>,
    /// Why.
    pub error: TessellateError,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.patch {
            Some(p) if !p.is_empty() => write!(f, "{p}: {}", self.error),
            _ => write!(f, "{}", self.error),
        }
    }
}

impl std::error::Error for SceneError {}

/// The default tolerance of a scene: 1e-3 of the diagonal of all its patches' control-point
/// bounding boxes (the first patch's own default when that is zero or not finite).
#[must_use]
pub fn scene_tolerance(patches: &[&Patch]) -> f64 {
    let mut bounds: Option<(DVec3, DVec3)> = None;
    for p in patches {
        let (a, b) = p.surface().control_bounds();
        bounds = Some(bounds.map_or((a, b), |(lo, hi)| (a.min(lo), b.max(hi))));
    }
    let d = bounds.map_or(0.0, |(lo, hi)| lo.distance(hi));
    if d.is_finite() && d > 0.0 {
        1e-3 * d
    } else {
        patches.first().map_or(1e-3, |p| crate::default_tolerance(p.surface()))
    }
}

/// Validates every patch of `scene` and meshes the valid ones with [`tessellate_patches`]; each
/// invalid patch is left out with a warning.
///
/// # Errors
/// As [`tessellate_patches`].
pub fn tessellate_scene(
    scene: &Scene,
    options: &SceneOptions,
) -> Result<SceneTessellation, SceneError> {
    let report = scene.validate();
    let mut valid = Vec::new();
    let mut left_out = Vec::new();
    for r in &report.patches {
        match &r.result {
            Ok(p) => valid.push((r.patch.name.as_str(), p)),
            Err(_) => left_out.push(r.patch.name.clone()),
        }
    }
    let mut out = tessellate_patches(&valid, options)?;
    for name in left_out {
        let message = "invalid, left out of the mesh".to_string();
        out.warnings.push(WeldWarning { edge: None, patches: vec![name], message });
    }
    Ok(out)
}

/// Meshes `patches` (named) into one mesh, welded (see the [module docs](self)).
///
/// # Errors
/// A bad option (no patch named), or the first patch (in the order given) that could not be
/// meshed, with its [`TessellateError`].
pub fn tessellate_patches(
    patches: &[(&str, &Patch)],
    options: &SceneOptions,
) -> Result<SceneTessellation, SceneError> {
    options.tessellate.check().map_err(|error| SceneError { patch: None, error })?;
    let ps: Vec<&Patch> = patches.iter().map(|p| p.1).collect();
    let tol = options.tessellate.tolerance.unwrap_or_else(|| scene_tolerance(&ps));
    let opts = options.tessellate.with_tolerance(tol);
    let edges = if options.weld { uses::collect_edges(&ps) } else { Vec::new() };
    let named = |k: usize, error| SceneError { patch: Some(patches[k].0.to_string()), error };
    if edges.is_empty() {
        let idx: Vec<usize> = (0..ps.len()).collect();
        let meshes = parallel::map(&idx, options.threads, |&k| crate::tessellate(ps[k], &opts));
        let meshes = meshes
            .into_iter()
            .enumerate()
            .map(|(k, m)| m.map_err(|e| named(k, e)))
            .collect::<Result<Vec<Mesh>, _>>()?;
        let parts: Vec<(&str, &Mesh)> = patches.iter().map(|p| p.0).zip(&meshes).collect();
        let mesh = SceneMesh::merge(&parts);
        let topology = position_topology(&mesh.mesh);
        let stats = WeldStats { rounds: 1, tessellations: ps.len(), ..WeldStats::default() };
        let flipped = vec![false; ps.len()];
        let deviations = meshes.iter().map(|m| m.max_deviation).collect();
        let warnings = Vec::new();
        return Ok(SceneTessellation { mesh, topology, flipped, deviations, warnings, stats });
    }
    let mut w = Welds::new(&ps, edges, tol, &opts);
    let meshes = w.mesh_rounds(options.threads).map_err(|(k, e)| named(k, e))?;
    Ok(w.assemble(patches, meshes))
}

/// Where each welded element of a patch is used: (edge, use) per curve and per side.
#[derive(Clone, Debug, Default)]
struct PatchUses {
    curves: Vec<Option<(usize, usize)>>,
    sides: [Option<(usize, usize)>; 4],
}

/// The welding state of a scene.
struct Welds<'a> {
    patches: &'a [&'a Patch],
    samplers: Vec<Sampler<'a>>,
    tol: f64,
    opts: TessellateOptions,
    edges: Vec<Edge>,
    /// Whether each edge is welded (its uses are close enough).
    welded: Vec<bool>,
    /// Whether each edge is collapsed to a point (a pole): all its vertices take one position.
    collapsed: Vec<bool>,
    /// Each edge's shared polyline.
    lines: Vec<Vec<Vertex>>,
    /// The model vertex of each edge's start and end, and each model vertex's position.
    class_of: Vec<[usize; 2]>,
    class_pos: Vec<DVec3>,
    at: Vec<PatchUses>,
    /// The tolerance each patch is meshed to (`T` less twice its welded vertices' offsets).
    tol_p: Vec<f64>,
    /// Patches still being split when the rounds ran out, and the message.
    pending_unfinished: Option<(Vec<usize>, String)>,
    warnings: Vec<WeldWarning>,
    stats: WeldStats,
}

impl<'a> Welds<'a> {
    fn new(patches: &'a [&'a Patch], edges: Vec<Edge>, tol: f64, opts: &TessellateOptions) -> Self {
        let target = tol * TessellateOptions::SAFETY;
        let samplers = patches.iter().map(|p| Sampler::new(p.surface(), target)).collect();
        let stats = WeldStats { edges: edges.len(), ..WeldStats::default() };
        let mut w = Welds {
            patches,
            samplers,
            tol,
            opts: *opts,
            welded: vec![true; edges.len()],
            collapsed: vec![false; edges.len()],
            lines: Vec::new(),
            class_of: Vec::new(),
            class_pos: Vec::new(),
            at: Vec::new(),
            tol_p: vec![tol; patches.len()],
            pending_unfinished: None,
            warnings: Vec::new(),
            edges,
            stats,
        };
        let mut budget = opts.max_triangles.max(16);
        let lines = (0..w.edges.len()).map(|e| polyline::flatten_edge(&w.ctx(e), &mut budget));
        w.lines = lines.collect();
        w.collapsed = (0..w.edges.len()).map(|e| polyline::leader(&w.ctx(e)).is_none()).collect();
        w.decide();
        w.join_vertices();
        w
    }

    /// The per-use context of edge `e` (criteria at the tolerance each patch is meshed to).
    fn ctx(&self, e: usize) -> Vec<UseCtx<'_, 'a>> {
        self.edges[e]
            .uses
            .iter()
            .map(|u| {
                let patch = self.patches[u.patch];
                let target = self.tol_p[u.patch] * TessellateOptions::SAFETY;
                UseCtx {
                    boundary: Boundary::new(patch, u.element),
                    sampler: &self.samplers[u.patch],
                    criteria: criteria_for(patch.surface(), target, self.opts.max_edge),
                    reversed: u.reversed,
                }
            })
            .collect()
    }

    fn names(&self, e: usize, patches: &[(&str, &Patch)]) -> Vec<String> {
        polyline::patch_list(&self.edges[e]).iter().map(|&p| patches[p].0.to_string()).collect()
    }

    /// Which edges are welded: not those whose uses are further apart than a tenth of the
    /// edge's length (and the tolerance); uses more than the tolerance apart are warned about
    /// later (with the patches' names).
    fn decide(&mut self) {
        for (e, line) in self.lines.iter().enumerate() {
            let spread = line.iter().map(spread).fold(0.0, f64::max);
            let length: f64 = line.windows(2).map(|w| w[0].p[0].distance(w[1].p[0])).sum();
            if spread > self.tol && spread > 0.1 * length {
                self.welded[e] = false;
            }
        }
        self.stats.welded_edges = self.welded.iter().filter(|&&w| w).count();
    }
}

/// The largest distance between two uses' points at a vertex.
fn spread(v: &Vertex) -> f64 {
    let mut d = 0.0f64;
    for i in 0..v.p.len() {
        for j in i + 1..v.p.len() {
            d = d.max(v.p[i].distance(v.p[j]));
        }
    }
    d
}

mod assemble;
mod missed;
mod rounds;
