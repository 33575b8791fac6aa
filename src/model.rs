//! The patch model: the raw attribute form ([`RawPatch`], mirrors the JSON 1:1) and the validated,
//! typed [`Patch`] (a [`Surface`] plus [`TrimLoop`]s) that the rest of the crate trusts.
//!
//! A [`Patch`] can only be built by validation ([`Patch::from_raw`], [`Patch::from_json`]), so every
//! invariant of the specification holds for it: knot vectors are long enough and non-decreasing,
//! ranges lie inside the valid parameter range, weights are finite and positive, loops are closed.

use glam::{DVec2, DVec3, DVec4};
use serde::{Deserialize, Serialize};

/// A closed parameter interval `[min, max]` with `min < max`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

impl Interval {
    /// A new interval (no check: callers guarantee `min <= max`).
    #[must_use]
    pub const fn new(min: f64, max: f64) -> Self {
        Interval { min, max }
    }
    /// `max - min`.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.max - self.min
    }
    /// The midpoint.
    #[must_use]
    pub fn mid(&self) -> f64 {
        0.5 * (self.min + self.max)
    }
    /// Whether `t` lies in `[min, max]`.
    #[must_use]
    pub fn contains(&self, t: f64) -> bool {
        t >= self.min && t <= self.max
    }
    /// `min + s * (max - min)`.
    #[must_use]
    pub fn lerp(&self, s: f64) -> f64 {
        self.min + s * (self.max - self.min)
    }
}

/// A knot vector with its order, after DECISIONS D5: when the control-point count `n` is smaller
/// than the declared order, the effective order is `n` and the effective knots are the first `n`
/// and the last `n` knots of the declared vector (so a clamped vector stays clamped).
///
/// Invariants (guaranteed by validation): `order >= 2`, `count >= order`,
/// `knots.len() == count + order`, knots finite and non-decreasing, and the valid range
/// `[knots[order-1], knots[count]]` non-empty.
#[derive(Clone, Debug, PartialEq)]
pub struct KnotVector {
    pub(crate) order: usize,
    pub(crate) declared_order: usize,
    pub(crate) count: usize,
    pub(crate) knots: Vec<f64>,
}

impl KnotVector {
    /// Builds the effective knot vector of D5 from the declared attributes.
    ///
    /// Callers (validation) guarantee `count >= 2`, `declared_order >= 2` and
    /// `knots.len() == count + declared_order`.
    pub(crate) fn from_declared(count: usize, declared_order: usize, knots: &[f64]) -> Self {
        debug_assert_eq!(knots.len(), count + declared_order);
        if count >= declared_order {
            KnotVector { order: declared_order, declared_order, count, knots: knots.to_vec() }
        } else {
            let mut eff = Vec::with_capacity(2 * count);
            eff.extend_from_slice(&knots[..count]);
            eff.extend_from_slice(&knots[knots.len() - count..]);
            KnotVector { order: count, declared_order, count, knots: eff }
        }
    }

    /// The effective order (degree + 1).
    #[must_use]
    pub fn order(&self) -> usize {
        self.order
    }
    /// The effective degree (`order - 1`).
    #[must_use]
    pub fn degree(&self) -> usize {
        self.order - 1
    }
    /// The order as declared in the attributes (may exceed [`order`](Self::order), D5).
    #[must_use]
    pub fn declared_order(&self) -> usize {
        self.declared_order
    }
    /// The number of control points along this direction.
    #[must_use]
    pub fn count(&self) -> usize {
        self.count
    }
    /// The effective knots (`count + order` values).
    #[must_use]
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
    /// The widest range the rules allow: `[knots[order-1], knots[count]]` (DECISIONS D4).
    #[must_use]
    pub fn valid_range(&self) -> Interval {
        Interval::new(self.knots[self.order - 1], self.knots[self.count])
    }
}

/// The sense of a trim loop (`trimcurves.sense`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Sense {
    /// `0`: the surface inside the loop is kept.
    KeepInside,
    /// `1`: the surface outside the loop is kept (the loop is a hole).
    KeepOutside,
}

impl Sense {
    /// The attribute value (0 or 1).
    #[must_use]
    pub fn to_value(self) -> u8 {
        match self {
            Sense::KeepInside => 0,
            Sense::KeepOutside => 1,
        }
    }
}

/// A validated tensor-product NURBS surface.
///
/// Control points are stored homogeneous (`(w·x, w·y, w·z, w)`, DECISIONS D3; `w = 1` for `P`),
/// in the attribute layout of D2: index `i * nu + j` is row `i` (along v) and column `j`
/// (along u).
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub(crate) u: KnotVector,
    pub(crate) v: KnotVector,
    pub(crate) ctrl: Vec<DVec4>,
    pub(crate) rational: bool,
    pub(crate) urange: Interval,
    pub(crate) vrange: Interval,
}

impl Surface {
    /// The knot vector along u (effective, D5).
    #[must_use]
    pub fn u_knots(&self) -> &KnotVector {
        &self.u
    }
    /// The knot vector along v (effective, D5).
    #[must_use]
    pub fn v_knots(&self) -> &KnotVector {
        &self.v
    }
    /// Control-point count along u.
    #[must_use]
    pub fn nu(&self) -> usize {
        self.u.count
    }
    /// Control-point count along v.
    #[must_use]
    pub fn nv(&self) -> usize {
        self.v.count
    }
    /// Homogeneous control points, index `i * nu + j` (D2, D3).
    #[must_use]
    pub fn control_points(&self) -> &[DVec4] {
        &self.ctrl
    }
    /// The Euclidean control point at row `i` (v), column `j` (u).
    #[must_use]
    pub fn control_point(&self, i: usize, j: usize) -> DVec3 {
        let p = self.ctrl[i * self.u.count + j];
        p.truncate() / p.w
    }
    /// Whether the surface came from `Pw` (rational).
    #[must_use]
    pub fn is_rational(&self) -> bool {
        self.rational
    }
    /// The active range along u.
    #[must_use]
    pub fn u_range(&self) -> Interval {
        self.urange
    }
    /// The active range along v.
    #[must_use]
    pub fn v_range(&self) -> Interval {
        self.vrange
    }
    /// The diagonal length of the active parameter range (used by the D6 closure tolerance).
    #[must_use]
    pub fn range_diagonal(&self) -> f64 {
        self.urange.length().hypot(self.vrange.length())
    }
    /// Axis-aligned bounding box `(min, max)` of the Euclidean control points.
    #[must_use]
    pub fn control_bounds(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in &self.ctrl {
            let e = p.truncate() / p.w;
            lo = lo.min(e);
            hi = hi.max(e);
        }
        (lo, hi)
    }
}

/// A validated rational trim curve in homogeneous `(u, v, w)` parameter space, used over
/// `[min, max]` (`trimcurves.min`/`.max`).
#[derive(Clone, Debug, PartialEq)]
pub struct TrimCurve {
    pub(crate) knots: KnotVector,
    /// Homogeneous control points `(u, v, w)` as given in the attributes: the actual point is
    /// `(u / w, v / w)`.
    pub(crate) ctrl: Vec<DVec3>,
    pub(crate) range: Interval,
}

impl TrimCurve {
    /// The knot vector (effective, D5).
    #[must_use]
    pub fn knot_vector(&self) -> &KnotVector {
        &self.knots
    }
    /// Homogeneous control points `(u, v, w)`.
    #[must_use]
    pub fn control_points(&self) -> &[DVec3] {
        &self.ctrl
    }
    /// The Euclidean `(u, v)` of control point `k`.
    #[must_use]
    pub fn control_point(&self, k: usize) -> DVec2 {
        let p = self.ctrl[k];
        DVec2::new(p.x / p.z, p.y / p.z)
    }
    /// The parameter interval `[min, max]` over which the curve is used.
    #[must_use]
    pub fn range(&self) -> Interval {
        self.range
    }
}

/// A validated closed trim loop: curves head to tail, with its sense.
#[derive(Clone, Debug, PartialEq)]
pub struct TrimLoop {
    pub(crate) curves: Vec<TrimCurve>,
    pub(crate) sense: Sense,
}

impl TrimLoop {
    /// The curves, in order.
    #[must_use]
    pub fn curves(&self) -> &[TrimCurve] {
        &self.curves
    }
    /// The loop's sense.
    #[must_use]
    pub fn sense(&self) -> Sense {
        self.sense
    }
}

/// A validated trimmed NURBS patch: the surface and its trim loops.
///
/// Build one with [`Patch::from_json`] or [`Patch::from_raw`]; both run every validation rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    pub(crate) surface: Surface,
    pub(crate) loops: Vec<TrimLoop>,
    pub(crate) raw: RawPatch,
    pub(crate) warnings: Vec<crate::Warning>,
}

impl Patch {
    /// The surface.
    #[must_use]
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The trim loops (empty when untrimmed).
    #[must_use]
    pub fn loops(&self) -> &[TrimLoop] {
        &self.loops
    }
    /// The attribute form this patch was built from.
    #[must_use]
    pub fn raw(&self) -> &RawPatch {
        &self.raw
    }
    /// The warnings validation reported (they do not make the patch invalid).
    #[must_use]
    pub fn warnings(&self) -> &[crate::Warning] {
        &self.warnings
    }
}

/// The attribute form (DECISIONS D1), one field per attribute, as given: counts are kept as
/// numbers (validation checks they are integer-valued), every array is flat.
///
/// `None` means the attribute was absent.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawPatch {
    /// `nu`
    pub nu: Option<f64>,
    /// `nv`
    pub nv: Option<f64>,
    /// `uorder`
    pub uorder: Option<f64>,
    /// `vorder`
    pub vorder: Option<f64>,
    /// `uknot`
    pub uknot: Option<Vec<f64>>,
    /// `vknot`
    pub vknot: Option<Vec<f64>>,
    /// `umin`
    pub umin: Option<f64>,
    /// `umax`
    pub umax: Option<f64>,
    /// `vmin`
    pub vmin: Option<f64>,
    /// `vmax`
    pub vmax: Option<f64>,
    /// `P` (3 values per point)
    pub p: Option<Vec<f64>>,
    /// `Pw` (4 values per point, homogeneous)
    pub pw: Option<Vec<f64>>,
    /// The `trimcurves.*` attributes.
    pub trim: RawTrim,
}

/// The `trimcurves.*` attributes as given; all or none must be present.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawTrim {
    /// `trimcurves.nloops`
    pub nloops: Option<f64>,
    /// `trimcurves.ncurves` (one per loop)
    pub ncurves: Option<Vec<f64>>,
    /// `trimcurves.n` (one per curve)
    pub n: Option<Vec<f64>>,
    /// `trimcurves.order` (one per curve)
    pub order: Option<Vec<f64>>,
    /// `trimcurves.knot` (concatenated)
    pub knot: Option<Vec<f64>>,
    /// `trimcurves.min` (one per curve)
    pub min: Option<Vec<f64>>,
    /// `trimcurves.max` (one per curve)
    pub max: Option<Vec<f64>>,
    /// `trimcurves.u` (concatenated)
    pub u: Option<Vec<f64>>,
    /// `trimcurves.v` (concatenated)
    pub v: Option<Vec<f64>>,
    /// `trimcurves.w` (concatenated)
    pub w: Option<Vec<f64>>,
    /// `trimcurves.sense` (one per loop)
    pub sense: Option<Vec<f64>>,
}

impl RawTrim {
    /// Whether any `trimcurves.*` attribute is present.
    #[must_use]
    pub fn any_present(&self) -> bool {
        self.nloops.is_some()
            || self.ncurves.is_some()
            || self.n.is_some()
            || self.order.is_some()
            || self.knot.is_some()
            || self.min.is_some()
            || self.max.is_some()
            || self.u.is_some()
            || self.v.is_some()
            || self.w.is_some()
            || self.sense.is_some()
    }
}
