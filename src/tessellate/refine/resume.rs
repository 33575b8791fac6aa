//! Resuming a finished refinement with more prescribed boundary points, instead of meshing the
//! patch again from scratch: scene welding ([`crate::weld`]) adds to a welded edge the points
//! another use's refinement split it at, and every other use needs them too.
//!
//! The points the new prescription has and the triangulation lacks are inserted as splits of
//! the boundary edges they lie on (a side's point exactly on its straight edge; a curve's point
//! `C(t)` into the loop edge whose interval holds `t`, as refinement splits it), and refinement
//! resumes from the faces that changed: the same rounds with the same full measure and shape
//! test, so every kept triangle is again certified within the tolerance. Where a point cannot be
//! inserted this way (it is not on a boundary edge of the mesh), resuming gives up and the
//! caller meshes the patch again.

use std::collections::HashMap;
use std::sync::Arc;

use glam::DVec2;
use spade::{PositionInTriangulation, Triangulation};

use super::boundary::{LoopEdge, SplitPoint, UvKey};
use super::{mesh_of, refined, refuse_close_vertices, BuildFast, Insert, Refiner, FOLD_FLOOR};
use crate::mesh::Mesh;
use crate::model::Patch;
use crate::tessellate::prescribed::{flat_curve_index, BoundarySplit, Prescribed};
use crate::tessellate::{TessellateError, TessellateOptions};
use crate::trim::criteria_for;

/// Resuming gives up when more points are missing than this share of the mesh's triangles (a
/// mesh made for them from the start has fewer triangles: on the corpus, resuming with 13% more
/// boundary points than triangles left 8% more triangles than meshing again).
const MAX_SHARE: f64 = 0.05;

/// So many new points are always taken (a small patch's mesh, e.g. a fillet's 20 triangles,
/// resumed with 6 more points has as many triangles as one meshed again).
const MIN_TAKEN: usize = 8;

/// Bad faces found while inserting, and the faces measured this round.
type Scratch = (HashMap<[u32; 3], (), BuildFast>, Vec<(f64, [u32; 3], Insert)>);

/// A patch's finished refinement, kept so that more prescribed points can be added to it.
pub(crate) struct Resumable<'a> {
    r: Refiner<'a>,
    tol: f64,
}

/// What meshing with a prescription gives: the mesh and the splits of prescribed boundaries.
pub(crate) type Meshed = (Mesh, Vec<BoundarySplit>);

/// Meshes `patch` with the boundary points `prescribed` gives (see
/// [`prescribed`](crate::tessellate::prescribed)) to the tolerance `tol` (the options' own is
/// not used), reports the splits refinement made on the prescribed curves and sides, and keeps
/// the refinement to [`resume`](Resumable::resume).
///
/// # Errors
/// As [`crate::tessellate`].
pub(crate) fn mesh_resumable<'a>(
    patch: &'a Patch,
    tol: f64,
    opts: &TessellateOptions,
    prescribed: &Prescribed,
) -> Result<(Meshed, Resumable<'a>), TessellateError> {
    opts.check()?;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(TessellateError::BadTolerance { value: tol });
    }
    let mut r = refined(patch, tol, opts, 1.0, Some(prescribed))?;
    let splits = std::mem::take(&mut r.stats.boundary_splits);
    let mesh = mesh_of(&r, tol);
    refuse_close_vertices(&mesh)?;
    Ok(((mesh, splits), Resumable { r, tol }))
}

impl Resumable<'_> {
    /// The mesh with the points of `prescribed` (the old prescription's and more) on its
    /// boundaries: `None` when a point cannot be inserted (mesh the patch again instead).
    ///
    /// # Errors
    /// As [`crate::tessellate`] (too many triangles, the tolerance not reached).
    pub(crate) fn resume(
        &mut self,
        prescribed: &Prescribed,
        tol: f64,
    ) -> Option<Result<Meshed, TessellateError>> {
        let r = &mut self.r;
        r.prescribed = Some(Arc::new(prescribed.clone()));
        let retargeted = r.retarget(tol);
        self.tol = tol;
        let mut scratch: Scratch = (HashMap::default(), Vec::new());
        let added = r.insert_prescribed(prescribed, &mut scratch)?;
        // The points inserted are the prescription's, no splits of it.
        r.stats.boundary_splits.clear();
        let kept = r.kept.len().saturating_add(2 * added);
        // At another tolerance every kept face is measured again (from the cache where it
        // certifies the new one); else the faces the insertions made are the ones to refine.
        let bad = if retargeted { r.measure_all().0 } else { scratch.1 };
        let done = r.rounds(bad, kept).and_then(|_| r.finish());
        Some(done.and_then(|()| {
            r.kept_normals();
            let mesh = mesh_of(r, tol);
            refuse_close_vertices(&mesh)?;
            Ok((mesh, std::mem::take(&mut r.stats.boundary_splits)))
        }))
    }
}

impl Refiner<'_> {
    /// Refines to `tol` from now on (welding lowers a patch's tolerance by twice its welded
    /// vertices' offset, which grows as points are added): the cached measures that do not
    /// certify the new tolerance are dropped (so those triangles are measured again), and so
    /// are those of triangles small enough that the fold test's floor (a fraction of the
    /// tolerance) may now reach them. Returns whether the tolerance changed.
    fn retarget(&mut self, tol: f64) -> bool {
        if tol == self.tol {
            return false;
        }
        let floor = 2.0 * FOLD_FLOOR * self.tol.max(tol).min(self.size);
        self.tol = tol;
        self.target = tol * TessellateOptions::SAFETY;
        self.tol_uv = criteria_for(self.surface, self.target, None).tol_uv;
        let (target, p3) = (self.target, &self.p3);
        self.tris.retain(|tri, m| {
            let p = tri.map(|v| p3[v as usize]);
            let longest = (0..3).map(|k| p[k].distance(p[(k + 1) % 3])).fold(0.0, f64::max);
            m.full && !m.bad && m.bound <= tol && m.trim <= target && longest >= floor
        });
        true
    }

    /// Inserts every boundary point of `pr` the triangulation lacks; the number inserted, or
    /// `None` when one could not be.
    fn insert_prescribed(&mut self, pr: &Prescribed, scratch: &mut Scratch) -> Option<usize> {
        let missing = self.missing_points(pr);
        // Many new points: a mesh made for them from the start has fewer triangles.
        if missing.len() > MIN_TAKEN && missing.len() as f64 > MAX_SHARE * self.kept.len() as f64 {
            return None;
        }
        for &(uv, curve) in &missing {
            self.ensure_point(uv, curve, scratch)?;
        }
        Some(missing.len())
    }

    /// The boundary points of `pr` that are no vertex of the triangulation (with the trim
    /// curve and parameter of each on a curve), in the prescription's order.
    fn missing_points(&self, pr: &Prescribed) -> Vec<(DVec2, Option<(usize, f64)>)> {
        let (ur, vr) = (self.surface.u_range(), self.surface.v_range());
        let mut out = Vec::new();
        for (side, coords) in pr.sides.iter().enumerate() {
            let Some(coords) = coords else { continue };
            for &x in coords.iter().skip(1).take(coords.len().saturating_sub(2)) {
                let uv = match side {
                    0 => DVec2::new(ur.min, x),
                    1 => DVec2::new(ur.max, x),
                    2 => DVec2::new(x, vr.min),
                    _ => DVec2::new(x, vr.max),
                };
                out.push((uv, None));
            }
        }
        let mut flat = 0;
        for lp in self.patch.loops() {
            for curve in lp.curves() {
                // The interior parameters (the ends are loop vertices).
                let ts = pr.curve(flat).unwrap_or(&[]);
                for &t in ts.iter().skip(1).take(ts.len().saturating_sub(2)) {
                    out.push((curve.point(t), Some((flat, t))));
                }
                flat += 1;
            }
        }
        out.retain(|&(uv, _)| self.vertex_at(uv).is_none());
        out
    }

    /// Makes `uv` (on trim curve `curve` at `t`, or on a range side) a vertex; `None` when it
    /// could not be inserted.
    fn ensure_point(
        &mut self,
        uv: DVec2,
        curve: Option<(usize, f64)>,
        scratch: &mut Scratch,
    ) -> Option<()> {
        let pm = self.t.scaling.to_plane(uv);
        let (a, b, on_curve) = match self.t.cdt.locate(pm) {
            PositionInTriangulation::OnVertex(_) => return Some(()),
            PositionInTriangulation::OnEdge(e) => {
                let e = self.t.cdt.directed_edge(e);
                if !e.is_constraint_edge() {
                    return None;
                }
                let (a, b) = (e.from().fix().index() as u32, e.to().fix().index() as u32);
                let key = super::boundary::uv_key(self.uv_of(a), self.uv_of(b));
                let le = self.loop_edges_mut().get(&key).copied();
                (a, b, curve.and_then(|(_, t)| le.filter(|l| l.t0 < t && t < l.t1)).zip(curve))
            }
            PositionInTriangulation::OnFace(_) => {
                let (flat, t) = curve?;
                let (key, le) = self.loop_edge_at(flat, t)?;
                let end = key_end(key, le.start);
                let (a, b) = (self.vertex_at(le.start)?, self.vertex_at(end)?);
                (a, b, Some((le, (flat, t))))
            }
            _ => return None,
        };
        let sp = SplitPoint { uv, on_curve: on_curve.map(|(le, (_, t))| (le, t)) };
        self.split_at(a, b, sp, &mut scratch.0, &mut scratch.1).then_some(())
    }

    fn uv_of(&self, v: u32) -> DVec2 {
        self.t.cdt.vertex(spade::handles::FixedVertexHandle::from_index(v as usize)).data().uv
    }

    /// The vertex at exactly `uv`.
    fn vertex_at(&self, uv: DVec2) -> Option<u32> {
        match self.t.cdt.locate(self.t.scaling.to_plane(uv)) {
            PositionInTriangulation::OnVertex(h) => Some(h.index() as u32),
            _ => None,
        }
    }

    /// The loop edge of trim curve `flat` (index over all loops' curves) whose parameter
    /// interval holds `t`.
    fn loop_edge_at(&mut self, flat: usize, t: f64) -> Option<(UvKey, LoopEdge)> {
        let patch = self.patch;
        let loops: Vec<usize> = self.region.loops().iter().map(|l| l.index).collect();
        let map = self.loop_edges_mut();
        let mut found: Vec<(UvKey, LoopEdge)> = map
            .iter()
            .filter(|(_, le)| le.t0 < t && t < le.t1)
            .filter(|(_, le)| flat_curve_index(patch, loops[le.lp], le.curve) == flat)
            .map(|(k, le)| (*k, *le))
            .collect();
        // One interval holds `t` (more only where loops overlap: then none is taken).
        (found.len() == 1).then(|| found.remove(0))
    }
}

/// The end of the edge `key` that is not `start`.
fn key_end(key: UvKey, start: DVec2) -> DVec2 {
    let a = DVec2::new(f64::from_bits(key[0]), f64::from_bits(key[1]));
    let b = DVec2::new(f64::from_bits(key[2]), f64::from_bits(key[3]));
    if a == start {
        b
    } else {
        a
    }
}
