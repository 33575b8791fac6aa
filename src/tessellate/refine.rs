//! Refinement of the kept triangles to the tolerance, and mesh extraction.
//!
//! The CDT starts with the constraints and the seed points ([`seed`](super::seed)). Greedy
//! Delaunay refinement then runs in rounds: every kept triangle is measured (3D error at its edge
//! midpoints and centroid, plus the quadratic error model those determine; results cached per
//! edge and per triangle, since a triangle's error depends only on its vertices). Triangles
//! above `SAFETY * tolerance` (or with a 3D edge longer than `max_edge`) propose a point: the
//! midpoint of their worst interior edge (splitting it, so both neighbours improve) or their
//! centroid; a proposal inside the diametral circle of one of the triangle's constraint edges
//! splits that edge instead (Ruppert's encroachment rule: otherwise slivers hugging a boundary
//! can keep drawing points onto it). Proposals are taken worst first, at most one per vertex
//! neighbourhood per round, and inserted into the CDT, which keeps the triangulation Delaunay in
//! the metric-scaled plane (no slivers from insertion order).
//!
//! Phases: (1) the tolerance with that cheap measure; (2) every kept triangle is also measured
//! at its edges' quarter points and given the shape test ([`quality`]: below
//! [`TessellateOptions::min_angle`], within its limits, it gets an off-centre), and refinement
//! (tolerance and shape) resumes where that finds more. (A separate shape pass before the full
//! check costs one more pass over the triangles for the same result.)
//!
//! Boundary edges: the loops and range sides were flattened to the target beforehand (bisected
//! at the curve's `C(t_mid)`, with the same edge criterion this measure applies), so they rarely
//! need more. When a constraint edge is itself over the target (its midpoint or quarter points;
//! for loop edges the pre-pass did not guarantee, also the distance of `S(C(t))` from the chord)
//! or is too long, or a shape point would encroach it, it is split
//! ([`boundary`]): a loop edge at `C(t_mid)` of the curve interval it came from, the same point
//! inserted into the [`TrimRegion`]'s loop so the region keeps matching the mesh boundary; a
//! straight edge (range side, crease) at its uv midpoint.

use crate::fmath;
use std::collections::{hash_map, HashMap};
use std::sync::Arc;

use glam::{DVec2, DVec3};
use spade::handles::{FaceHandle, FixedVertexHandle, InnerTag};
use spade::{CdtEdge, Triangulation};

use super::bound::{SurfaceBounds, GRID4};
use super::cdt::{scaling_for, CdtInput, TrimCdt, TrimVertex};
use super::prescribed::{BoundarySplit, Prescribed};
use super::seed::{seeds, Seeding};
use super::{TessellateError, TessellateOptions};
use crate::mesh::Mesh;
use crate::model::{Patch, Surface};
use crate::sampler::Sampler;
use crate::trim::snap::crease_knots;
use crate::trim::{criteria_for, flatten_segment, surface_point, TrimRegion};

mod boundary;
mod quality;
pub(crate) mod resume;
#[cfg(test)]
mod tests;

/// Upper bound on refinement rounds (each round inserts points into every bad neighbourhood).
const MAX_ROUNDS: usize = 400;

/// The smallest folded triangle that refinement splits, as a fraction of the tolerance or of the
/// surface's size when that is smaller (its longest 3D edge): finer folds are far below what the
/// tolerance lets anyone see. (The size caps it: a tolerance 1000 times the size left folds
/// 1e-2 of the size across.)
const FOLD_FLOOR: f64 = 1e-4;

/// What to do with a bad triangle.
#[derive(Clone, Copy, Debug)]
enum Insert {
    /// Insert a point at this uv (inside the triangle or on one of its interior edges).
    At(DVec2),
    /// Split the constraint edge between these vertices (on its trim curve for a loop edge).
    Split(u32, u32),
    /// Improve the triangle's shape (an off-centre, see [`quality`]).
    Shape,
}

#[derive(Clone, Copy)]
struct Measure {
    /// The certified bound of the deviation ([`bound`](super::bound); infinite until the full
    /// check computed it).
    bound: f64,
    /// The largest trim error of its boundary edges that refinement measures (0 for others).
    trim: f64,
    /// Whether an edge is longer than `max_edge`.
    too_long: bool,
    /// What to insert if the triangle is bad.
    insert: Option<Insert>,
    bad: bool,
    /// Order of treatment (worst first): the error for triangles over the tolerance, below any
    /// of those for triangles refined for their shape.
    prio: f64,
    /// Whether the edge quarter points are included.
    full: bool,
    /// Whether the shape test was applied.
    shaped: bool,
}

/// Counters of what refinement did (for the tests and the profiling example).
#[derive(Clone, Debug, Default)]
pub(crate) struct RefineStats {
    /// The splits of prescribed boundaries, in the order made.
    pub boundary_splits: Vec<BoundarySplit>,
    /// Constraint edges split (on their curve, or at the midpoint of a straight one).
    pub splits: usize,
    /// Splits not taken (the curve point lay beyond the faces beside the edge).
    pub split_refused: usize,
    /// Points inserted for the triangles' shape.
    pub shape_points: usize,
    /// Whether the shape budget ran out.
    pub shape_budget_spent: bool,
}

pub(super) fn run(
    patch: &Patch,
    tol: f64,
    opts: &TessellateOptions,
) -> Result<Mesh, TessellateError> {
    run_with_region(patch, tol, opts).map(|(m, _)| m)
}

pub(super) fn run_with_region(
    patch: &Patch,
    tol: f64,
    opts: &TessellateOptions,
) -> Result<(Mesh, TrimRegion), TessellateError> {
    run_inner(patch, tol, opts, 1.0).map(|(m, r, _)| (m, r))
}

/// [`run_with_region`] with the boundary pre-pass flattened to `pre_pass` times the refinement
/// target (1 in use; tests flatten coarsely to exercise the boundary splits of refinement), and
/// what refinement did.
pub(crate) fn run_inner(
    patch: &Patch,
    tol: f64,
    opts: &TessellateOptions,
    pre_pass: f64,
) -> Result<(Mesh, TrimRegion, RefineStats), TessellateError> {
    run_prescribed(patch, tol, opts, pre_pass, None)
}

/// [`run_inner`] with boundary points prescribed (see [`prescribed`](super::prescribed)); the
/// splits of prescribed boundaries are in [`RefineStats::boundary_splits`].
pub(crate) fn run_prescribed(
    patch: &Patch,
    tol: f64,
    opts: &TessellateOptions,
    pre_pass: f64,
    prescribed: Option<&Prescribed>,
) -> Result<(Mesh, TrimRegion, RefineStats), TessellateError> {
    refined(patch, tol, opts, pre_pass, prescribed).and_then(|r| {
        let out = extract_mesh(r, tol);
        refuse_close_vertices(&out.0).map(|()| out)
    })
}

/// Where loops cross on a range a few hundred ulps wide, the triangulation's crossing points
/// can land within the merge distance of other vertices: such a mesh is refused, never returned
/// with the defect (every mesh of [`run_prescribed`] and of resumed refinement passes here).
pub(crate) fn refuse_close_vertices(mesh: &Mesh) -> Result<(), TessellateError> {
    match mesh.close_vertex_pairs().first() {
        Some(&(a, _)) => Err(TessellateError::VerticesTooClose { at: mesh.uvs[a as usize] }),
        None => Ok(()),
    }
}

/// The finished refinement of [`run_prescribed`] (normals computed), before mesh extraction.
fn refined<'a>(
    patch: &'a Patch,
    tol: f64,
    opts: &TessellateOptions,
    pre_pass: f64,
    prescribed: Option<&Prescribed>,
) -> Result<Refiner<'a>, TessellateError> {
    let surface = patch.surface();
    let target = tol * TessellateOptions::SAFETY;
    let max_edge = opts.max_edge.unwrap_or(f64::INFINITY);
    // Boundaries are flattened to the refinement target itself.
    let crit = criteria_for(surface, target * pre_pass, opts.max_edge.map(|l| l * pre_pass));
    let tol_uv = criteria_for(surface, target, None).tol_uv;
    let too_many =
        |needed: usize| TessellateError::TooManyTriangles { limit: opts.max_triangles, needed };

    let mut budget = opts.max_triangles.max(16);
    // One power-basis conversion of the surface for flattening and the error measure.
    let sampler = Sampler::new(surface, target);
    // The surface's derivative bounds (the certified error bound), and whether f64 parameters
    // can resolve the tolerance at all.
    let bounds = SurfaceBounds::new(surface, &sampler);
    if let Some((parameter, resolution)) = bounds.too_coarse(surface, tol) {
        return Err(TessellateError::ParameterResolution { tolerance: tol, parameter, resolution });
    }
    let raws = TrimRegion::flatten_loops(patch, &sampler, &crit, &mut budget, prescribed);
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }
    let region = TrimRegion::from_flat(patch, &sampler, &crit, raws);
    let (ur, vr) = (surface.u_range(), surface.v_range());
    let (lo, hi) = (DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
    let mut input = CdtInput::new(lo, hi);
    input.add_loops(&region);
    // C0 creases (interior knots of multiplicity >= degree) become constraint lines, so no
    // triangle straddles a kink.
    for (axis, kv) in [(0usize, surface.u_knots()), (1, surface.v_knots())] {
        for k in crease_knots(kv, if axis == 0 { ur } else { vr }) {
            let (a, b) = if axis == 0 {
                (DVec2::new(k, vr.min), DVec2::new(k, vr.max))
            } else {
                (DVec2::new(ur.min, k), DVec2::new(ur.max, k))
            };
            let line = flatten_segment(&sampler, a, b, &crit, &mut budget);
            input.add_crease(&line.iter().map(|p| p.uv).collect::<Vec<_>>());
        }
    }
    let corners = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    let sides: Vec<Vec<DVec2>> = (0..4)
        .map(|k| {
            if input.side_is_removed(k, &region) {
                return vec![corners[k], corners[(k + 1) % 4]];
            }
            if let Some(pts) =
                prescribed.and_then(|p| p.side_points(k, corners[k], corners[(k + 1) % 4]))
            {
                return pts;
            }
            // A prescribed curve along the side gives its points (the loops' side points).
            if prescribed.is_some_and(|p| p.curve_along_side(patch, k)) {
                return vec![corners[k], corners[(k + 1) % 4]];
            }
            let side =
                flatten_segment(&sampler, corners[k], corners[(k + 1) % 4], &crit, &mut budget);
            side.iter().map(|p| p.uv).collect()
        })
        .collect();
    input.add_range_boundary([&sides[0], &sides[1], &sides[2], &sides[3]]);
    if budget == 0 {
        return Err(too_many(opts.max_triangles.saturating_add(1)));
    }
    let scaling = scaling_for(surface, target);
    let seeding =
        Seeding { surface, sampler: &sampler, region: &region, scaling, target, max_edge };
    let seeds = seeds(&seeding, input.segments(), opts.max_triangles / 2)
        .map_err(|n| too_many(n.saturating_mul(2)))?;
    let t = input
        .triangulate(scaling, &seeds)
        .map_err(|detail| TessellateError::Internal { detail })?;

    let min_angle = opts.min_angle.clamp(0.0, TessellateOptions::MAX_MIN_ANGLE).to_radians();
    let mut r =
        Refiner::new(patch, sampler, bounds, t, region, target, max_edge, opts.max_triangles);
    r.tol = tol;
    r.trim_checked = pre_pass <= 1.0;
    r.tol_uv = tol_uv;
    r.min_angle = min_angle;
    r.cos_min_angle = min_angle.cos();
    r.prescribed = prescribed.filter(|p| !p.is_empty()).map(|p| Arc::new(p.clone()));
    r.run()?;
    r.kept_normals();
    Ok(r)
}

/// The mesh of a refined triangulation; and the region and what refinement did.
fn extract_mesh(r: Refiner<'_>, tol: f64) -> (Mesh, TrimRegion, RefineStats) {
    let mesh = mesh_of(&r, tol);
    (mesh, r.region, r.stats)
}

/// The mesh of a refined triangulation: its kept triangles, each vertex once (clamped into the
/// active range, with its exact point and normal).
fn mesh_of(r: &Refiner<'_>, tol: f64) -> Mesh {
    let surface = r.patch.surface();
    let (ur, vr) = (surface.u_range(), surface.v_range());
    let (t, kept, normals, p3) = (&r.t, &r.kept, &r.normals, &r.p3);
    let mut remap = vec![u32::MAX; p3.len()];
    let mut mesh = Mesh {
        tolerance: tol,
        max_deviation: r.max_dev,
        range: [[ur.min, vr.min], [ur.max, vr.max]],
        size: size_of(surface),
        deviations: r.deviations.clone(),
        ..Mesh::default()
    };
    let verts: Vec<DVec2> = t.cdt.vertices().map(|v| v.data().uv).collect();
    for tri in kept {
        for &v in tri {
            let v = v as usize;
            if remap[v] == u32::MAX {
                remap[v] = mesh.positions.len() as u32;
                let uv = verts[v].clamp(DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
                // The vertex's exact point, and its normal (see `Refiner::vertex_normal`).
                let normal = normals[v];
                mesh.positions.push(p3[v].to_array());
                mesh.normals.push(normal.to_array());
                mesh.uvs.push(uv.to_array());
            }
            mesh.indices.push(remap[v]);
        }
    }
    mesh
}

/// The diagonal of the surface's control-point box (1 when it is zero or not finite).
pub(crate) fn size_of(surface: &Surface) -> f64 {
    let (lo, hi) = surface.control_bounds();
    let d = lo.distance(hi);
    if d > 0.0 && d.is_finite() {
        d
    } else {
        1.0
    }
}

/// A fast hasher for small integer keys (FNV-1a over the key's bytes would do; this is the
/// Fx multiply-rotate used by rustc).
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // Integer arrays (the `[u32; 3]` triangle keys) arrive here as their raw bytes.
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.write_u64(u64::from_le_bytes(w));
        }
    }
    fn write_u32(&mut self, i: u32) {
        self.write_u64(i as u64);
    }
    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, i: usize) {
        self.write_u64(i as u64);
    }
}

type BuildFast = std::hash::BuildHasherDefault<FastHasher>;

/// A map keyed by [`edge_key`].
pub(super) type EdgeMap<V> = HashMap<u64, V, BuildFast>;

/// A face's vertex indices (CCW) and the constraint flags of its edges `v0v1, v1v2, v2v0`.
fn face_info(
    t: &TrimCdt,
    f: FaceHandle<'_, InnerTag, TrimVertex, (), CdtEdge<()>, ()>,
) -> ([u32; 3], [bool; 3]) {
    let es = f.adjacent_edges();
    let tri = es.map(|e| e.from().fix().index() as u32);
    let con = es.map(|e| t.cdt.is_constraint_edge(e.fix().as_undirected()));
    (tri, con)
}

/// Whether `tri` (CCW) is still a face of the triangulation.
fn face_exists(t: &TrimCdt, tri: [u32; 3]) -> bool {
    let [a, b, c] = tri.map(|v| FixedVertexHandle::from_index(v as usize));
    match t.cdt.get_edge_from_neighbors(a, b) {
        Some(e) => e.face().as_inner().is_some() && e.next().to().fix() == c,
        None => false,
    }
}

/// The key of the undirected edge `a b` (smaller index first).
pub(super) fn edge_key(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

/// The refinement state: the CDT, the surface points of its vertices, which faces are kept,
/// and the measures cached per edge and per triangle (a triangle's error depends only on its
/// vertices, so a cached measure stays right while the triangle exists).
struct Refiner<'a> {
    patch: &'a Patch,
    /// The caller's prescribed boundaries, whose splits are logged.
    prescribed: Option<Arc<Prescribed>>,
    surface: &'a Surface,
    /// Surface points for the error samples.
    sampler: Sampler<'a>,
    /// The kept region; refinement inserts the points of boundary splits into its loops.
    region: TrimRegion,
    t: TrimCdt,
    p3: Vec<DVec3>,
    kept_face: Vec<bool>,
    /// Error vector at each edge's midpoint.
    mid: HashMap<u64, DVec3, BuildFast>,
    /// Error lengths at each edge's quarter points (final check only).
    quarter: HashMap<u64, [f64; 2], BuildFast>,
    tris: HashMap<[u32; 3], Measure, BuildFast>,
    /// Second-derivative bounds of the surface (the certified bound's remainder).
    bounds: SurfaceBounds,
    /// The tolerance (model units): every kept triangle's certified bound must be within it.
    tol: f64,
    /// What the tolerance phase aims its estimate at (`SAFETY * tol`).
    target: f64,
    max_edge: f64,
    max_triangles: usize,
    /// Whether measures include the edge quarter points.
    full: bool,
    /// Whether measures include the shape test, and its smallest angle (radians; 0: none).
    shaped: bool,
    min_angle: f64,
    /// `cos(min_angle)`.
    cos_min_angle: f64,
    /// How many more points the shape test may add.
    shape_budget: usize,
    /// Loop edges by their end points (built on the first boundary split).
    loop_edges: Option<HashMap<boundary::UvKey, boundary::LoopEdge, BuildFast>>,
    /// Whether the loops were flattened to the target (so their trim criteria hold).
    trim_checked: bool,
    /// The uv tolerance of the trim criteria (parameter units).
    tol_uv: f64,
    /// The diagonal of the control points' box (model units).
    size: f64,
    stats: RefineStats,
    kept: Vec<[u32; 3]>,
    /// Vertex normals, computed on first use (NaN: not yet), the mesh's normals.
    normals: Vec<DVec3>,
    /// The certified deviation of each kept triangle (the order of `kept`).
    deviations: Vec<f64>,
    max_dev: f64,
    /// Scratch: the faces around a new vertex.
    fan: Vec<spade::handles::FixedFaceHandle<InnerTag>>,
}

impl<'a> Refiner<'a> {
    #[allow(clippy::too_many_arguments)]
    fn new(
        patch: &'a Patch,
        sampler: Sampler<'a>,
        bounds: SurfaceBounds,
        t: TrimCdt,
        region: TrimRegion,
        target: f64,
        max_edge: f64,
        max_triangles: usize,
    ) -> Self {
        let n = t.cdt.num_vertices();
        // Faces are classified once; refinement inserts points only inside kept faces (or on
        // edges between them), and a Delaunay insertion only re-triangulates faces connected to
        // the containing face across non-constraint edges, which lie on the same side of every
        // loop: the new faces are kept too.
        let kept_face = t.classify(&region).iter().map(|k| *k == Some(true)).collect();
        let mut r = Refiner {
            patch,
            prescribed: None,
            surface: patch.surface(),
            sampler,
            region,
            t,
            p3: Vec::with_capacity(2 * n),
            kept_face,
            mid: HashMap::with_capacity_and_hasher(8 * n, BuildFast::default()),
            quarter: HashMap::with_capacity_and_hasher(4 * n, BuildFast::default()),
            tris: HashMap::with_capacity_and_hasher(8 * n, BuildFast::default()),
            bounds,
            tol: target / TessellateOptions::SAFETY,
            target,
            max_edge,
            max_triangles,
            full: false,
            shaped: false,
            min_angle: 0.0,
            cos_min_angle: 1.0,
            shape_budget: 0,
            loop_edges: None,
            trim_checked: true,
            tol_uv: 0.0,
            size: size_of(patch.surface()),
            stats: RefineStats::default(),
            kept: Vec::new(),
            normals: Vec::new(),
            deviations: Vec::new(),
            max_dev: 0.0,
            fan: Vec::with_capacity(16),
        };
        r.fill_points();
        r
    }

    /// Evaluates the surface at every vertex that has no point yet.
    fn fill_points(&mut self) {
        for i in self.p3.len()..self.t.cdt.num_vertices() {
            let uv = self.t.cdt.vertex(FixedVertexHandle::from_index(i)).data().uv;
            self.p3.push(surface_point(self.surface, uv));
        }
    }

    fn too_many(&self, needed: usize) -> TessellateError {
        TessellateError::TooManyTriangles { limit: self.max_triangles, needed }
    }

    /// Measures every kept face; returns the bad ones (priority, vertices, what to insert) and
    /// the number of kept faces.
    fn measure_all(&mut self) -> (Vec<(f64, [u32; 3], Insert)>, usize) {
        let faces: Vec<_> = self
            .t
            .cdt
            .inner_faces()
            .filter(|f| self.kept_face[f.fix().index()])
            .map(|f| f.fix())
            .collect();
        let mut bad = Vec::new();
        for &f in &faces {
            let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
            let m = self.measured(tri, con);
            if let (true, Some(ins)) = (m.bad, m.insert) {
                bad.push((m.prio, tri, ins));
            }
        }
        (bad, faces.len())
    }

    /// Refines until every kept triangle passes the cheap measure (edge midpoints, centroid,
    /// quadratic model), then for the triangles' shape (when asked), then checks the final
    /// triangles at their edge quarter points too and refines again where that finds more error
    /// (or a new bad shape).
    fn run(&mut self) -> Result<(), TessellateError> {
        let (mut bad, mut kept_count) = self.measure_all();
        if kept_count > self.max_triangles {
            return Err(self.too_many(kept_count));
        }
        kept_count = self.rounds(bad, kept_count)?;
        // The shape test joins the full check: one more pass over the triangles, not two.
        self.shaped = self.min_angle > 0.0;
        self.shape_budget =
            (kept_count as f64 * quality::SHAPE_BUDGET) as usize + quality::SHAPE_BUDGET_MIN;
        self.full = true;
        bad = self.measure_all().0;
        self.rounds(bad, kept_count)?;
        self.finish()
    }

    /// Computes the normals of the kept triangles' vertices (the mesh's normals).
    fn kept_normals(&mut self) {
        self.stats.shape_budget_spent = self.min_angle > 0.0 && self.shape_budget == 0;
        for k in 0..self.kept.len() {
            for v in self.kept[k] {
                self.vertex_normal(v);
            }
        }
    }

    /// Collects the kept triangles and their deviations (less flat ones and specks); fails if
    /// one is over the tolerance.
    fn finish(&mut self) -> Result<(), TessellateError> {
        self.kept.clear();
        self.deviations.clear();
        // The kept triangles and their measured maximum (cached, full measures).
        let faces: Vec<_> = self
            .t
            .cdt
            .inner_faces()
            .filter(|f| self.kept_face[f.fix().index()])
            .map(|f| f.fix())
            .collect();
        for f in faces {
            let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
            let m = self.measured(tri, con);
            self.kept.push(tri);
            self.deviations.push(fmath::max(m.bound, m.trim));
        }
        self.drop_flat();
        self.drop_specks();
        let mut worst = (0.0f64, DVec2::ZERO);
        for (&tri, &dev) in self.kept.iter().zip(&self.deviations) {
            if !(dev <= worst.0) {
                let (uv, _, _) = self.corners(tri);
                worst = (dev, (uv[0] + uv[1] + uv[2]) / 3.0);
            }
        }
        self.max_dev = worst.0;
        if !(worst.0 <= self.tol) {
            return Err(TessellateError::ToleranceNotReached {
                tolerance: self.tol,
                reached: worst.0,
                at: worst.1.to_array(),
            });
        }
        Ok(())
    }

    /// Leaves out the kept components (triangles joined at vertices) that are specks below the
    /// mesh's resolution: smaller across than the tolerance (every vertex within half of it of
    /// one vertex, in 3D), with a 3D area of at most [`ZERO_AREA`](crate::mesh::ZERO_AREA)
    /// `* size^2` per triangle (so at least one of its triangles has zero area by
    /// `Mesh::check`). Such a speck (say a loop ~1e-7 of the size across, or where loops almost
    /// cancel) has no triangulation without zero-area triangles, and leaving it out moves no
    /// part of the mesh: what is lost lies within the tolerance of one point. A component larger
    /// across than the tolerance is always kept. (Loops thinner than the merge distance in u or
    /// v make no triangles at all: `FlatLoop::thin`.)
    fn drop_specks(&mut self) {
        let min_3d = crate::mesh::ZERO_AREA * self.size * self.size;
        let mut root: Vec<u32> = (0..self.p3.len() as u32).collect();
        #[inline(never)]
        fn find(r: &mut [u32], mut v: u32) -> usize {
            while r[v as usize] != v {
                let up = r[r[v as usize] as usize];
                r[v as usize] = up;
                v = up;
            }
            v as usize
        }
        for t in &self.kept {
            let a = find(&mut root, t[0]);
            for &v in &t[1..] {
                let b = find(&mut root, v);
                root[b] = a as u32;
            }
        }
        // Per component (at its root vertex): the 3D area less the zero-area bound per triangle,
        // and the farthest squared 3D distance of a vertex from the root's point.
        let mut parts = vec![[0.0f64; 2]; root.len()];
        for &t in &self.kept {
            let r = find(&mut root, t[0]);
            let [p, q, s] = t.map(|v| self.p3[v as usize]);
            let o = self.p3[r];
            let part = &mut parts[r];
            part[0] += 0.5 * (q - p).cross(s - p).length() - min_3d;
            for d in [o.distance_squared(p), o.distance_squared(q), o.distance_squared(s)] {
                if !(d <= part[1]) {
                    part[1] = d;
                }
            }
        }
        // Within half the tolerance of the root's point: smaller across than the tolerance.
        let half_sq = 0.25 * self.tol * self.tol;
        let keep: Vec<bool> = (0..self.kept.len())
            .map(|k| {
                let part = parts[find(&mut root, self.kept[k][0])];
                part[0] > 0.0 || !(part[1] <= half_sq)
            })
            .collect();
        self.retain(&keep);
    }

    /// Leaves out the kept triangles of zero 3D area by `Mesh::check`'s rule
    /// ([`ZeroArea3d`](crate::mesh::ZeroArea3d)) that lie within the tolerance of their longest
    /// edge (twice the area over that edge at most the tolerance): where the surface maps a part
    /// of the range to a point or a curve (coincident control points, a surface whose control
    /// points are collinear). Such a triangle covers no area of the surface and gives renderers no
    /// face normal; its neighbours meet along the same segment, so leaving it out opens no gap
    /// wider than the tolerance (docs/FORMAT.md "Tessellation").
    fn drop_flat(&mut self) {
        let (ur, vr) = (self.surface.u_range(), self.surface.v_range());
        let (lo, hi) = (DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
        let rule = crate::mesh::ZeroArea3d::new(ur, vr, self.size);
        let keep: Vec<bool> = (0..self.kept.len())
            .map(|k| {
                let (uv, _, p) = self.corners(self.kept[k]);
                let thin =
                    (p[1] - p[0]).cross(p[2] - p[0]).length() <= self.tol * self.longest_edge(p).0;
                !(thin && rule.is_zero(uv.map(|x| x.clamp(lo, hi)), p))
            })
            .collect();
        self.retain(&keep);
    }

    /// Keeps the kept triangles (and their deviations) whose flag in `keep` is set.
    fn retain(&mut self, keep: &[bool]) {
        let mut n = 0;
        for k in 0..self.kept.len() {
            if keep[k] {
                self.kept[n] = self.kept[k];
                self.deviations[n] = self.deviations[k];
                n += 1;
            }
        }
        self.kept.truncate(n);
        self.deviations.truncate(n);
    }

    /// Greedy refinement rounds: proposals are taken worst first, at most one per vertex
    /// neighbourhood per round, and inserted into the CDT. Returns the kept-face estimate.
    fn rounds(
        &mut self,
        mut bad: Vec<(f64, [u32; 3], Insert)>,
        mut kept_count: usize,
    ) -> Result<usize, TessellateError> {
        let mut locked: Vec<u32> = vec![u32::MAX; self.p3.len()];
        let mut next_bad = Vec::new();
        let mut accepted: Vec<([u32; 3], Insert)> = Vec::new();
        let mut seen_round: HashMap<[u32; 3], (), BuildFast> =
            HashMap::with_capacity_and_hasher(256, BuildFast::default());
        for round in 0..MAX_ROUNDS as u32 {
            if bad.is_empty() {
                break;
            }
            crate::sort::by_key(&mut bad, crate::sort::Dir::Descending, |b| b.0);
            accepted.clear();
            next_bad.clear();
            for &(prio, tri, ins) in &bad {
                if !face_exists(&self.t, tri) {
                    continue;
                }
                if tri.iter().any(|&v| locked[v as usize] == round) {
                    next_bad.push((prio, tri, ins));
                    continue;
                }
                for &v in &tri {
                    locked[v as usize] = round;
                }
                accepted.push((tri, ins));
            }
            let needed = kept_count.saturating_add(2 * accepted.len());
            if needed > self.max_triangles {
                return Err(self.too_many(needed));
            }
            seen_round.clear();
            for &(tri, ins) in &accepted {
                let added = match ins {
                    Insert::At(uv) => {
                        self.insert_and_measure(uv, tri[0], &mut seen_round, &mut next_bad)
                    }
                    Insert::Split(a, b) => {
                        self.split_edge(a, b, &mut seen_round, &mut next_bad) || {
                            // Not splittable: the centroid instead.
                            let c = tri.map(|v| {
                                self.t
                                    .cdt
                                    .vertex(FixedVertexHandle::from_index(v as usize))
                                    .data()
                                    .uv
                            });
                            face_exists(&self.t, tri)
                                && self.insert_and_measure(
                                    (c[0] + c[1] + c[2]) / 3.0,
                                    tri[0],
                                    &mut seen_round,
                                    &mut next_bad,
                                )
                        }
                    }
                    Insert::Shape => self.improve_shape(tri, &mut seen_round, &mut next_bad),
                };
                if added {
                    kept_count += 2;
                    locked.resize(self.p3.len(), u32::MAX);
                }
            }
            std::mem::swap(&mut bad, &mut next_bad);
        }
        Ok(kept_count)
    }

    /// Inserts a point at `uv` (inside a kept face or on an edge between kept faces; `near` is a
    /// vertex close to it, where the point location starts), labels
    /// and measures the new faces (each once per `seen`), and appends the bad ones to `bad`.
    /// Returns whether a vertex was added.
    fn insert_and_measure(
        &mut self,
        uv: DVec2,
        near: u32,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], Insert)>,
    ) -> bool {
        let before = self.t.cdt.num_vertices();
        let Some(h) = self.t.insert(uv, near) else { return false };
        if h.index() < before {
            return false; // an existing vertex: nothing changed
        }
        self.fill_points();
        self.kept_face.resize(self.t.cdt.num_all_faces(), false);
        let v = self.t.cdt.vertex(h);
        if v.out_edges().any(|e| e.is_constraint_edge()) {
            // A point landing exactly on a constraint (a degenerate sliver's centroid) splits
            // faces on both sides: classify those.
            self.log_landed(h);
            self.label_fan_and_measure(h, seen, bad);
            return true;
        }
        let mut faces = std::mem::take(&mut self.fan);
        faces.clear();
        faces.extend(v.out_edges().filter_map(|e| e.face().as_inner()).map(|f| f.fix()));
        for &f in &faces {
            self.kept_face[f.index()] = true;
            self.measure_new(f, seen, bad);
        }
        self.fan = faces;
        true
    }

    /// Classifies every face around `h` with the region and measures the kept ones.
    fn label_fan_and_measure(
        &mut self,
        h: FixedVertexHandle,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], Insert)>,
    ) {
        let faces: Vec<_> = self
            .t
            .cdt
            .vertex(h)
            .out_edges()
            .filter_map(|e| e.face().as_inner())
            .map(|f| f.fix())
            .collect();
        for f in faces {
            let [a, b, c] = self.t.cdt.face(f).vertices().map(|v| v.data().uv);
            let kept = self.region.contains((a + b + c) / 3.0);
            self.kept_face[f.index()] = kept;
            if kept {
                self.measure_new(f, seen, bad);
            }
        }
    }

    /// Measures a new kept face once per `seen`, appending it to `bad` if it is bad.
    fn measure_new(
        &mut self,
        f: spade::handles::FixedFaceHandle<InnerTag>,
        seen: &mut HashMap<[u32; 3], (), BuildFast>,
        bad: &mut Vec<(f64, [u32; 3], Insert)>,
    ) {
        let (tri, con) = face_info(&self.t, self.t.cdt.face(f));
        if seen.insert(tri, ()).is_some() {
            return;
        }
        let m = self.measured(tri, con);
        if let (true, Some(ins)) = (m.bad, m.insert) {
            bad.push((m.prio, tri, ins));
        }
    }

    /// The cached measure of a triangle (measured on first sight; extended by the quarter
    /// points once `full` is set, and by the shape test once `shaped` is).
    fn measured(&mut self, tri: [u32; 3], con: [bool; 3]) -> Measure {
        // Rotate so the key is unique per triangle but keeps the CCW order.
        let r = (0..3).min_by_key(|&k| tri[k]).unwrap_or(0);
        let key = [tri[r], tri[(r + 1) % 3], tri[(r + 2) % 3]];
        // One hash look-up: the map is taken out while the measure (which needs `self`) runs.
        let mut tris = std::mem::take(&mut self.tris);
        let entry = tris.entry(key);
        let cached = match &entry {
            hash_map::Entry::Occupied(o) => Some(*o.get()),
            hash_map::Entry::Vacant(_) => None,
        };
        let m = match cached {
            Some(m) if (m.full || !self.full) && (m.shaped || !self.shaped) => m,
            _ => {
                let mut m = cached.unwrap_or_else(|| self.measure(tri, con));
                if self.full && !m.full {
                    m = self.extend(m, tri, con);
                }
                if self.shaped && !m.shaped {
                    m = self.shape_test(m, tri);
                }
                entry.insert_entry(m);
                m
            }
        };
        self.tris = tris;
        m
    }

    /// The uv, plane position and surface point of a triangle's corners (written out: `[_; 3]::map`
    /// was not inlined here, and these run for every measure).
    #[inline(always)]
    fn corners(&self, tri: [u32; 3]) -> ([DVec2; 3], [spade::Point2<f64>; 3], [DVec3; 3]) {
        let v =
            |k: usize| *self.t.cdt.vertex(FixedVertexHandle::from_index(tri[k] as usize)).data();
        let (a, b, c) = (v(0), v(1), v(2));
        let p = |k: usize| self.p3[tri[k] as usize];
        ([a.uv, b.uv, c.uv], [a.pos, b.pos, c.pos], [p(0), p(1), p(2)])
    }

    /// Measures one triangle (vertex indices in CCW order, constraint flags of its edges
    /// `v0v1, v1v2, v2v0`): 3D error at its edge midpoints (cached per edge) and centroid, plus
    /// the quadratic model the edge midpoints determine at three interior points; for loop
    /// edges whose trim criteria the pre-pass did not guarantee, their trim error too. This is
    /// the cheap estimate the tolerance phase refines on; [`extend`](Self::extend) certifies.
    fn measure(&mut self, tri: [u32; 3], con: [bool; 3]) -> Measure {
        let (uv, pl, p) = self.corners(tri);
        let area2 =
            (pl[1].x - pl[0].x) * (pl[2].y - pl[0].y) - (pl[1].y - pl[0].y) * (pl[2].x - pl[0].x);
        let mut e = [DVec3::ZERO; 3];
        // (error length, uv) of the worst edge midpoint on a non-constraint edge.
        let mut worst_edge = (0.0f64, DVec2::ZERO);
        // (error, edge) of the worst constraint edge.
        let mut worst_con = (0.0f64, 0usize);
        let (mut err, mut trim) = (0.0f64, 0.0f64);
        for k in 0..3 {
            let j = (k + 1) % 3;
            let sampler = &self.sampler;
            e[k] = *self
                .mid
                .entry(edge_key(tri[k], tri[j]))
                .or_insert_with(|| sampler.point(uv[k].lerp(uv[j], 0.5)) - p[k].lerp(p[j], 0.5));
            let mut l = e[k].length();
            if con[k] {
                let t = self.trim_error(tri[k], tri[j], false);
                trim = fmath::max(trim, t);
                l = fmath::max(l, t);
                if l > worst_con.0 {
                    worst_con = (l, k);
                }
            } else if l > worst_edge.0 {
                worst_edge = (l, uv[k].lerp(uv[j], 0.5));
            }
            err = fmath::max(err, l);
        }
        let cuv = (uv[0] + uv[1] + uv[2]) / 3.0;
        let ec = (self.sampler.point(cuv) - (p[0] + p[1] + p[2]) / 3.0).length();
        err = fmath::max(err, ec);
        // Quadratic model through the vertices (zero) and the edge midpoints:
        // e(l) = 4 (e01 l0 l1 + e12 l1 l2 + e20 l2 l0).
        let model =
            |l0: f64, l1: f64, l2: f64| 4.0 * (e[0] * l0 * l1 + e[1] * l1 * l2 + e[2] * l2 * l0);
        for (a, b, c) in [(0.5, 0.25, 0.25), (0.25, 0.5, 0.25), (0.25, 0.25, 0.5)] {
            err = fmath::max(err, model(a, b, c).length());
        }
        let longest = self.longest_edge(p);
        let too_long = longest.0 > self.max_edge;
        let bad = err > self.target || too_long;
        let m = |insert| Measure {
            bound: f64::INFINITY,
            trim,
            too_long,
            insert,
            bad,
            prio: err,
            full: false,
            shaped: false,
        };
        if !bad {
            return m(None);
        }
        let split = |k: usize| Insert::Split(tri[k], tri[(k + 1) % 3]);
        // Where to insert: a constraint edge over the target is split (on its curve); else the
        // worst interior edge midpoint, or the centroid.
        // A constraint edge that is the triangle's worst sample is split too when the triangle is
        // bad only through the quadratic model (which can reach 1.25 times the largest edge
        // error): an interior point would leave that edge, and the model, as they are.
        if worst_con.0 > self.target
            || (err > self.target && worst_con.0 > fmath::max(worst_edge.0, ec))
        {
            return m(Some(split(worst_con.1)));
        }
        if (too_long && err <= self.target) || !(area2 > 1e-14) {
            // Too long, or next to no area (an interior point would not be inside it): the
            // longest edge.
            return m(Some(self.edge_insert(tri, con, uv, longest.1)));
        }
        let at = if worst_edge.0 > ec { worst_edge.1 } else { cuv };
        m(Some(self.unless_encroaching(tri, con, pl, at)))
    }

    /// The longest 3D edge of a triangle: its length and index.
    fn longest_edge(&self, p: [DVec3; 3]) -> (f64, usize) {
        let mut longest = (0.0f64, 0usize);
        for k in 0..3 {
            let l = p[k].distance(p[(k + 1) % 3]);
            if l > longest.0 {
                longest = (l, k);
            }
        }
        longest
    }

    /// The exact unit normal of vertex `v` (cached): from the sampler's partials where they are
    /// well apart, else the surface's limit normal (D7, at poles and apexes).
    fn vertex_normal(&mut self, v: u32) -> DVec3 {
        let v = v as usize;
        if self.normals.len() <= v {
            self.normals.resize(self.p3.len().max(v + 1), DVec3::NAN);
        }
        if self.normals[v].is_nan() {
            let uv = self.t.cdt.vertex(FixedVertexHandle::from_index(v)).data().uv;
            let (ur, vr) = (self.surface.u_range(), self.surface.v_range());
            let uv = uv.clamp(DVec2::new(ur.min, vr.min), DVec2::new(ur.max, vr.max));
            self.normals[v] = match self.sampler.normal(uv) {
                Some(n) => n,
                None => self.surface.evaluate_unchecked(uv.x, uv.y).normal,
            };
        }
        self.normals[v]
    }

    /// Whether the triangle (3D corners `p`) is folded over: its geometric normal points away
    /// from all three vertex normals ([`Mesh::check`]'s `NormalDisagrees`; only for a 3D area
    /// that is not negligible, and only for a triangle of at least [`FOLD_FLOOR`] of the
    /// tolerance or the size: the splits of a fold converge onto its pole or apex, where the vertex normals
    /// of points near it are rounding noise once the coordinates are large (a fillet 3000 units
    /// from the origin kept splitting until the triangle budget ran out).
    fn folded(&mut self, tri: [u32; 3], p: [DVec3; 3]) -> bool {
        let g = (p[1] - p[0]).cross(p[2] - p[0]);
        let scale = (p[1] - p[0]).length().max((p[2] - p[0]).length());
        scale >= FOLD_FLOOR * self.tol.min(self.size)
            && g.length() > 1e-12 * scale * scale
            && tri.iter().all(|&v| g.dot(self.vertex_normal(v)) <= 0.0)
    }

    /// The longest edge of the uv triangle in the metric of the bound's remainder.
    fn longest_in_metric(&self, uv: [DVec2; 3]) -> usize {
        let s = self.bounds.metric(uv);
        let l = |k: usize| ((uv[(k + 1) % 3] - uv[k]) * s).length_squared();
        if l(0) >= l(1) && l(0) >= l(2) {
            0
        } else if l(1) >= l(2) {
            1
        } else {
            2
        }
    }

    /// A split of edge `k` of `tri`: on its curve for a constraint, at its midpoint otherwise.
    fn edge_insert(&self, tri: [u32; 3], con: [bool; 3], uv: [DVec2; 3], k: usize) -> Insert {
        if con[k] {
            Insert::Split(tri[k], tri[(k + 1) % 3])
        } else {
            Insert::At(0.5 * (uv[k] + uv[(k + 1) % 3]))
        }
    }

    /// `Insert::At(at)`, unless `at` lies inside the diametral circle of one of the triangle's
    /// constraint edges (a sliver hugging a boundary: its interior edges run along it): then
    /// that edge is split instead, as in Ruppert's algorithm; otherwise interior points could
    /// keep converging onto a boundary edge whose own midpoint sample happens to pass.
    fn unless_encroaching(
        &self,
        tri: [u32; 3],
        con: [bool; 3],
        pl: [spade::Point2<f64>; 3],
        at: DVec2,
    ) -> Insert {
        let pa = self.t.scaling.to_plane(at);
        for k in 0..3 {
            let (a, b) = (pl[k], pl[(k + 1) % 3]);
            let mid = ((a.x + b.x) * 0.5, (a.y + b.y) * 0.5);
            let r2 = ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y)) * 0.25;
            if con[k] && (pa.x - mid.0).powi(2) + (pa.y - mid.1).powi(2) < r2 {
                return Insert::Split(tri[k], tri[(k + 1) % 3]);
            }
        }
        Insert::At(at)
    }

    /// The full check: certifies the triangle with the bound of [`bound`](super::bound) and
    /// makes it bad if that bound is over the tolerance (or a trim error over the target, or an
    /// edge too long). The bound from the edge midpoints (`k = 2`) comes first; only when it is
    /// over the tolerance are the edges' quarter points (cached per edge) and the three interior
    /// points of [`GRID4`] sampled (`k = 4`), and the worst of those samples is where the
    /// triangle is split. For loop edges the refiner measures, their trim error at the quarter
    /// points is added too.
    fn extend(&mut self, mut m: Measure, tri: [u32; 3], con: [bool; 3]) -> Measure {
        m.full = true;
        let (uv, pl, p) = self.corners(tri);
        let mut mids = [0.0f64; 3];
        for k in 0..3 {
            let j = (k + 1) % 3;
            let sampler = &self.sampler;
            mids[k] = self
                .mid
                .entry(edge_key(tri[k], tri[j]))
                .or_insert_with(|| sampler.point(uv[k].lerp(uv[j], 0.5)) - p[k].lerp(p[j], 0.5))
                .length();
            if con[k] {
                m.trim = fmath::max(m.trim, self.trim_error(tri[k], tri[j], true));
            }
        }
        let mids_max = fmath::max(fmath::max(mids[0], mids[1]), mids[2]);
        // The remainders R^2 / (2 k^2) for k = 2 and 4 (see `bound`).
        let r2 = self.bounds.radius2(uv);
        let mut bound = self.bounds.certified(mids_max, None, r2);
        let mut worst = (0.0f64, None);
        if bound > self.tol {
            let (samples, at) = self.grid_samples(tri, con, uv, p, mids);
            bound = self.bounds.certified(mids_max, Some(samples), r2);
            worst = (samples, Some(at));
        }
        m.bound = bound;
        if bound > self.tol {
            m.bad = true;
            m.prio = bound;
            // Where the samples explain the bound, at the worst one; where the remainder does
            // (the triangle is large for its curvature bound, e.g. along a pole), the longest
            // edge in the bound's metric.
            m.insert = match worst.1 {
                Some(Insert::At(x)) if worst.0 > 0.5 * bound => {
                    Some(self.unless_encroaching(tri, con, pl, x))
                }
                Some(i) if worst.0 > 0.5 * bound => Some(i),
                _ => Some(self.edge_insert(tri, con, uv, self.longest_in_metric(uv))),
            };
        } else if m.trim > self.target || m.too_long {
            m.bad = true;
            if m.insert.is_none() {
                m.insert = Some(self.edge_insert(tri, con, uv, self.longest_edge(p).1));
            }
        } else if self.folded(tri, p) {
            // Within the tolerance but folded over in 3D (a sliver fanning into a pole whose
            // surface points turn the other way): its longest 3D edge is split.
            m.bad = true;
            m.prio = self.tol;
            m.insert = Some(self.edge_insert(tri, con, uv, self.longest_edge(p).1));
        } else {
            m.bad = false;
            m.insert = None;
        }
        m
    }

    /// The largest deviation at the points of [`GRID4`] (edge samples cached per edge) and
    /// where to insert for it: the worst sample, or a split of the constraint edge it is on.
    fn grid_samples(
        &mut self,
        tri: [u32; 3],
        con: [bool; 3],
        uv: [DVec2; 3],
        p: [DVec3; 3],
        mids: [f64; 3],
    ) -> (f64, Insert) {
        let mut worst = (-1.0f64, Insert::At(uv[0]));
        let mut take = |l: f64, at: Insert| {
            if l > worst.0 {
                worst = (l, at);
            }
        };
        for k in 0..3 {
            let j = (k + 1) % 3;
            // Orient from the smaller index so both triangles share the samples.
            let (a, b) = if tri[k] < tri[j] { (k, j) } else { (j, k) };
            let sampler = &self.sampler;
            let q = *self.quarter.entry(edge_key(tri[k], tri[j])).or_insert_with(|| {
                [0.25, 0.75]
                    .map(|s| (sampler.point(uv[a].lerp(uv[b], s)) - p[a].lerp(p[b], s)).length())
            });
            for (l, s) in [(q[0], 0.25), (mids[k], 0.5), (q[1], 0.75)] {
                let at = if con[k] {
                    Insert::Split(tri[k], tri[j])
                } else {
                    Insert::At(uv[a].lerp(uv[b], s))
                };
                take(l, at);
            }
        }
        for w in &GRID4[9..] {
            let x = uv[0] * w[0] + uv[1] * w[1] + uv[2] * w[2];
            let l = (self.sampler.point(x) - (p[0] * w[0] + p[1] * w[1] + p[2] * w[2])).length();
            take(l, Insert::At(x));
        }
        worst
    }
}
