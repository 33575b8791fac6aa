//! Trim loops: flattening to polylines, containment and nesting, the kept-region rule of
//! docs/FORMAT.md D6, and crossing detection.
//!
//! [`TrimRegion`] is the one classification of the parameter plane used by the whole crate: the
//! tessellator removes triangles with it, the diagram fills the same region.
//!
//! # Tolerance
//! [`TrimRegion::new`] takes a tolerance in **3D model units**: each trim curve `C(t)` is
//! flattened until its image on the surface, `S(C(t))`, stays within the tolerance of the
//! polyline's image (see [`flatten`](self) for the criteria). The uv polyline also stays within
//! `tolerance * (uv range diagonal / control-point box diagonal)` of the curve in uv, so the
//! region converges in uv too where the surface collapses. A good default is
//! [`crate::surface::default_tolerance`] (1e-3 of the control points' box diagonal). The
//! number of polyline points grows like `1 / sqrt(tolerance)` for smooth curves.
//!
//! # The kept region (D6)
//! - A point's side of a loop is decided by the **even-odd** rule on the loop's polyline, so the
//!   direction of a loop never matters; points exactly on a polyline count as inside it.
//! - **Containment between loops** (for depths): loop `j` contains loop `i` when no point of
//!   `i`'s polyline is strictly outside `j` and no segment of `i` leaves `j` (touching is
//!   containment, crossing is not). So two loops that cross do not contain each other; where
//!   they overlap, the usual rule applies (the same depth: removal wins).
//! - A loop's depth is the number of other loops containing it. For a point, among the loops
//!   containing it, the deepest decide: removed if any of them has sense 1, kept if all have
//!   sense 0; a point in no loop is kept only if no depth-0 loop has sense 0.
//! - The result is intersected with the active range (closed rectangle).
//! - A loop within the merge distance ([`merge_epsilon`]) in u or in v, a sliver with no area at
//!   the mesh's resolution, keeps its depth (and counts for the others' depths and for "a
//!   depth-0 loop has sense 0"), but no point is inside it: only the sliver's own inside
//!   changes side, and no triangle of zero area is made in it.

mod flatten;
mod index;
pub(crate) mod snap;

pub use snap::{merge_epsilon, MERGE_RELATIVE, MERGE_ULPS};
pub(crate) mod intersect;
pub(crate) mod prescribed;
pub(crate) mod region;

use std::sync::OnceLock;

use glam::{DVec2, DVec3};

pub(crate) use flatten::{
    curve_breaks, dist_to_segment2, dist_to_segment3, flatten_segment, needs_split, surface_point,
    FlatPoint, FlattenCriteria,
};

use crate::model::{Interval, Patch, Sense, Surface};
use crate::sampler::Sampler;
use prescribed::Prescribed;

/// Largest number of polyline points [`TrimRegion::new`] produces in total (flattening stops
/// refining, never fails, when it is reached).
pub const MAX_FLAT_POINTS: usize = 1 << 20;

/// Where a polyline vertex lies on its trim curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveParam {
    /// Index of the curve within its loop.
    pub curve: usize,
    /// The curve parameter `t` (within the curve's `[min, max]`).
    pub t: f64,
}

/// One flattened trim loop: a closed polyline in (u, v).
#[derive(Clone, Debug, PartialEq)]
pub struct FlatLoop {
    /// The polyline's points in (u, v), in the loop's own direction. The loop is closed: the
    /// segment from the last point back to the first is implied (the first point is not
    /// repeated). Consecutive curves share their joint point exactly.
    pub points: Vec<DVec2>,
    /// For each point, the curve it starts and the parameter on it: the segment from point `k`
    /// to point `k + 1` lies on curve `params[k].curve`, from `params[k].t` to the next point's
    /// parameter (or the curve's `max` where the next point starts another curve).
    pub params: Vec<CurveParam>,
    /// The 3D image `S(uv)` of each point (uv clamped to the active range).
    pub(crate) positions: Vec<DVec3>,
    /// The loop's sense.
    pub sense: Sense,
    /// The number of other loops containing this one (D6).
    pub depth: usize,
    /// The loop's index in the patch (`trimcurves` order).
    pub index: usize,
    pub(crate) min: DVec2,
    pub(crate) max: DVec2,
    /// The polyline lies within the merge distance ([`merge_epsilon`]) in u or in v: a sliver
    /// enclosing no area at the mesh's resolution (every triangle inside it would have zero
    /// area). It keeps its depth and takes part in the depths of the others (so D6 classifies
    /// everything outside it as written), but contains no point and is no constraint of the
    /// triangulation: only the inside of the sliver changes side.
    pub(crate) thin: bool,
    /// Segment index for point tests.
    pub(crate) bands: region::Bands,
}

impl FlatLoop {
    /// The polyline's bounding box `(min, max)` in (u, v).
    #[must_use]
    pub fn bounds(&self) -> (DVec2, DVec2) {
        (self.min, self.max)
    }
}

/// The kept region of a patch (docs/FORMAT.md D6 intersected with the active range), with the
/// flattened loops it is made of. See the [module docs](self) for the rule and the tolerance.
#[derive(Debug)]
pub struct TrimRegion {
    pub(crate) loops: Vec<FlatLoop>,
    pub(crate) urange: Interval,
    pub(crate) vrange: Interval,
    /// Some depth-0 loop has sense 0 (so points in no loop are removed).
    pub(crate) outer_keep_inside: bool,
    pub(crate) meets: Vec<(usize, usize)>,
    pub(crate) tolerance: f64,
    /// Which loops can hold a point (their boxes on a grid).
    pub(crate) index: index::LoopIndex,
    /// Whether the region is empty, once known (`crate::tessellate::region`).
    pub(crate) empty: OnceLock<bool>,
}

/// The flattening criteria for a tolerance on a surface (see the module docs).
pub(crate) fn criteria_for(
    surface: &Surface,
    tol3d: f64,
    max_edge: Option<f64>,
) -> FlattenCriteria {
    let (lo, hi) = surface.control_bounds();
    let model = lo.distance(hi);
    let range = surface.range_diagonal();
    let tol_uv =
        if model > 0.0 && model.is_finite() { tol3d * range / model } else { 1e-3 * range };
    FlattenCriteria { tol3d, tol_uv, max_edge: max_edge.unwrap_or(f64::INFINITY) }
}

impl TrimRegion {
    /// Flattens the patch's loops to `tolerance` (3D model units, see [# Tolerance](self)) and
    /// computes their depths. A tolerance that is not finite and positive is replaced by
    /// [`crate::surface::default_tolerance`].
    #[must_use]
    pub fn new(patch: &Patch, tolerance: f64) -> TrimRegion {
        let mut budget = MAX_FLAT_POINTS;
        Self::with_budget(patch, tolerance, &mut budget)
    }

    /// [`new`](Self::new) with a budget of polyline points (decremented; 0 when flattening
    /// stopped refining before reaching the tolerance).
    pub(crate) fn with_budget(patch: &Patch, tolerance: f64, budget: &mut usize) -> TrimRegion {
        let tol = if tolerance.is_finite() && tolerance > 0.0 {
            tolerance
        } else {
            crate::surface::default_tolerance(patch.surface())
        };
        Self::build(patch, &criteria_for(patch.surface(), tol, None), budget)
    }

    /// Flattens with explicit criteria and a point budget (decremented; flattening gets coarser
    /// when it runs out).
    pub(crate) fn build(patch: &Patch, c: &FlattenCriteria, budget: &mut usize) -> TrimRegion {
        Self::build_with(patch, &Sampler::new(patch.surface(), c.tol3d), c, budget, None)
    }

    /// [`build`](Self::build) with the caller's sampler of the patch's surface; the curves
    /// `prescribed` gives take its parameters instead of being flattened.
    pub(crate) fn build_with(
        patch: &Patch,
        sampler: &Sampler<'_>,
        c: &FlattenCriteria,
        budget: &mut usize,
        prescribed: Option<&Prescribed>,
    ) -> TrimRegion {
        let raws = Self::flatten_loops(patch, sampler, c, budget, prescribed);
        Self::from_flat(patch, sampler, c, raws)
    }

    /// The first half of [`build_with`](Self::build_with): each loop flattened and snapped, so a
    /// caller that refuses a spent budget stops before the rest of the work.
    pub(crate) fn flatten_loops(
        patch: &Patch,
        sampler: &Sampler<'_>,
        c: &FlattenCriteria,
        budget: &mut usize,
        prescribed: Option<&Prescribed>,
    ) -> Vec<snap::RawLoop> {
        let lines = snap::SnapLines::new(patch.surface());
        let mut raws = Vec::with_capacity(patch.loops().len());
        let mut flat_index = 0;
        for lp in patch.loops() {
            let mut pts: Vec<FlatPoint> = Vec::new();
            let mut params: Vec<CurveParam> = Vec::new();
            let nc = lp.curves().len();
            for (ci, curve) in lp.curves().iter().enumerate() {
                let flat = match prescribed.and_then(|p| p.curve(flat_index)) {
                    Some(ts) => prescribed::curve_points(sampler, curve, ts),
                    None => flatten::flatten_curve(sampler, curve, c, budget),
                };
                flat_index += 1;
                let last = flat.len().saturating_sub(1);
                for (k, fp) in flat.into_iter().enumerate() {
                    // The joint with the previous curve is that curve's end point (snapped);
                    // the last curve's end is the first curve's start.
                    if (k == 0 && ci > 0) || (k == last && ci == nc - 1) {
                        continue;
                    }
                    // The first point of curve ci (>0) was skipped: the previous curve's end
                    // point starts curve ci instead.
                    if k == last {
                        pts.push(fp);
                        params
                            .push(CurveParam { curve: ci + 1, t: lp.curves()[ci + 1].range().min });
                        continue;
                    }
                    pts.push(fp);
                    params.push(CurveParam { curve: ci, t: fp.t });
                }
            }
            let mut raw = snap::RawLoop {
                points: pts.iter().map(|fp| fp.uv).collect(),
                params,
                p3: pts.iter().map(|fp| fp.p3).collect(),
            };
            let ranges: Vec<Interval> = lp.curves().iter().map(|c| c.range()).collect();
            snap::snap_loop(&mut raw, &lines, &ranges);
            raws.push(raw);
        }
        raws
    }

    /// The second half of [`build_with`](Self::build_with): the loops of
    /// [`flatten_loops`](Self::flatten_loops) merged, indexed and nested.
    pub(crate) fn from_flat(
        patch: &Patch,
        sampler: &Sampler<'_>,
        c: &FlattenCriteria,
        mut raws: Vec<snap::RawLoop>,
    ) -> TrimRegion {
        let surface = patch.surface();
        let lines = snap::SnapLines::new(surface);
        let mut loops = Vec::with_capacity(raws.len());
        snap::merge_across(&mut raws, &lines);
        for (index, (lp, mut raw)) in patch.loops().iter().zip(raws).enumerate() {
            snap::drop_repeats(&mut raw);
            snap::fill_positions(&mut raw, sampler);
            let snap::RawLoop { points, params: kept_params, p3: positions } = raw;
            let mut min = DVec2::splat(f64::INFINITY);
            let mut max = DVec2::splat(f64::NEG_INFINITY);
            for &p in &points {
                min = min.min(p);
                max = max.max(p);
            }
            let thin = points.len() >= 2 && (max - min).cmple(lines.eps).any();
            let bands = region::Bands::new(&points, min, max);
            loops.push(FlatLoop {
                bands,
                points,
                params: kept_params,
                positions,
                sense: lp.sense(),
                depth: 0,
                index,
                min,
                max,
                thin,
            });
        }
        let polys: Vec<&[DVec2]> = loops.iter().map(|l| l.points.as_slice()).collect();
        let meets = intersect::meeting_pairs(&polys);
        let index = index::LoopIndex::new(&loops);
        region::compute_depths(&mut loops, &meets, &index);
        let outer_keep_inside = loops.iter().any(|l| l.depth == 0 && l.sense == Sense::KeepInside);
        TrimRegion {
            loops,
            urange: surface.u_range(),
            vrange: surface.v_range(),
            outer_keep_inside,
            meets,
            tolerance: c.tol3d,
            index,
            empty: OnceLock::new(),
        }
    }

    /// Whether `uv` is kept: the D6 rule intersected with the (closed) active range. This is the
    /// crate's one classification of the parameter plane.
    #[must_use]
    pub fn contains(&self, uv: DVec2) -> bool {
        self.in_range(uv) && self.rule(uv)
    }

    /// Whether `uv` lies in the closed active range.
    #[must_use]
    pub fn in_range(&self, uv: DVec2) -> bool {
        self.urange.contains(uv.x) && self.vrange.contains(uv.y)
    }

    /// The flattened loops, in the patch's order.
    #[must_use]
    pub fn loops(&self) -> &[FlatLoop] {
        &self.loops
    }

    /// Pairs `(i, j)`, `i < j`, of loops whose polylines meet (touch or cross).
    #[must_use]
    pub fn meeting_pairs(&self) -> &[(usize, usize)] {
        &self.meets
    }

    /// The 3D tolerance the loops were flattened to.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The active range `(u, v)`.
    #[must_use]
    pub fn range(&self) -> (Interval, Interval) {
        (self.urange, self.vrange)
    }
}

#[cfg(test)]
mod tests;
