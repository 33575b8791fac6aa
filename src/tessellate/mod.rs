//! Trimmed tessellation to a guaranteed 3D tolerance.
//!
//! [`tessellate`] turns a [`Patch`] into a [`Mesh`]:
//! 1. the trim loops are flattened ([`TrimRegion`]) so the boundary stays within the tolerance
//!    of the true trimmed edge `S(C(t))`, and the range sides are flattened likewise;
//! 2. a constrained Delaunay triangulation (spade) of the active range takes the range sides and
//!    the loops (clipped to the range, split where they cross) as constraints
//!    ([`cdt`](self));
//! 3. faces are classified by the D6 rule ([`TrimRegion::contains`]);
//! 4. kept triangles are refined by Delaunay point insertion until every triangle is within the
//!    tolerance of the surface ([`refine`](self));
//! 5. the kept triangles become the mesh, with exact surface points and normals; a kept
//!    component smaller across than the tolerance whose triangles have zero 3D area on average
//!    (by [`Mesh::check`]: a speck below the mesh's resolution) is left out, and so is every
//!    triangle of zero 3D area by `Mesh::check`'s rule that lies within the tolerance of its
//!    longest edge (where the surface maps a part of the range to a point or a curve).
//!
//! # Tolerance
//! The tolerance is **absolute, in model units** (docs/FORMAT.md D7): the largest allowed distance
//! between a point of a mesh triangle and the surface point with the same (u, v)
//! (`|lerp(P) - S(lerp(uv))|`, which bounds the distance to the surface). The default is
//! [`default_tolerance`]: 1e-3 of the diagonal of the control points' bounding box. Halving the
//! tolerance roughly doubles the triangle count (the count grows like `1 / T` for smooth
//! surfaces); the time grows a little faster than the count.
//!
//! The tolerance is a guarantee: every kept triangle is certified with an upper bound of its
//! deviation (the largest error at its edge midpoints, or at 12 barycentric points, plus a
//! remainder from per-knot-cell bounds of the surface's second derivatives), refinement splits
//! any triangle whose bound is over the tolerance (fans along a boundary and around poles too),
//! and tessellation fails with [`TessellateError::ToleranceNotReached`] rather than return a
//! mesh over it. The certified maximum is reported in [`Mesh::max_deviation`], each triangle's
//! in [`Mesh::deviations`]; the same measure is public as [`TriangleMeasure`].

pub(crate) mod bound;
pub(crate) mod cdt;
pub(crate) use crate::trim::prescribed;
mod refine;
mod region;
mod seed;
pub(crate) use refine::resume::{mesh_resumable, Resumable};

pub use region::region_warnings;

use std::fmt;

use crate::mesh::Mesh;
use crate::model::Patch;
use crate::trim::TrimRegion;

pub use crate::surface::default_tolerance;
pub use crate::trim::{merge_epsilon, MERGE_RELATIVE, MERGE_ULPS};

/// Options of [`tessellate`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct TessellateOptions {
    /// The largest allowed distance between the mesh and the surface, in model units (see
    /// [# Tolerance](self)). Default `None`: [`default_tolerance`].
    pub tolerance: Option<f64>,
    /// The longest allowed triangle edge in 3D, in model units. Default `None`: no limit.
    pub max_edge: Option<f64>,
    /// The largest number of triangles; tessellation fails with
    /// [`TessellateError::TooManyTriangles`] before allocating more. Default
    /// [`TessellateOptions::DEFAULT_MAX_TRIANGLES`].
    pub max_triangles: usize,
    /// The smallest 3D angle (degrees) refinement aims for once the tolerance is met: a
    /// triangle below it gets a point at its off-centre, unless it is already tiny (longest edge
    /// below 4 tolerances), well shaped in the surface's error metric (stretched along a
    /// direction of low curvature, as the tolerance wants: e.g. the long strips along a
    /// cylinder), where that metric is strongly anisotropic (points among the strips of a
    /// cylinder make Delaunay refinement undo them), or the shape budget (about one point
    /// per eight triangles the tolerance needed, worst angles first) is spent; so the bound
    /// holds where the tolerance allows, not everywhere. In `0..=`[`MAX_MIN_ANGLE`](Self::MAX_MIN_ANGLE);
    /// 0 turns shape refinement off (fewest triangles); anything else (NaN, negative, above 30)
    /// is [`TessellateError::BadMinAngle`]. Default [`TessellateOptions::DEFAULT_MIN_ANGLE`].
    pub min_angle: f64,
}

impl TessellateOptions {
    /// Default triangle budget: 2 million (about 100 MB of mesh data in f64).
    pub const DEFAULT_MAX_TRIANGLES: usize = 2_000_000;
    /// The refinement drives each triangle's measured error below this fraction of the
    /// tolerance, so that the error between the measured points stays within it.
    pub const SAFETY: f64 = 0.9;
    /// Default [`TessellateOptions::min_angle`], in degrees. Measured on the bundled patches:
    /// W3 gets 5 more triangles (416 -> 421) and a smallest angle of 18.5 degrees instead of
    /// 12.1 (about 4% more instructions); the bundled patches get at most 38% more triangles
    /// (most under 15%).
    pub const DEFAULT_MIN_ANGLE: f64 = 20.0;
    /// The largest accepted [`TessellateOptions::min_angle`] (degrees): above ~30 degrees
    /// Delaunay refinement need not terminate.
    pub const MAX_MIN_ANGLE: f64 = 30.0;
    /// The default options.
    pub const DEFAULT: TessellateOptions = TessellateOptions {
        tolerance: None,
        max_edge: None,
        max_triangles: Self::DEFAULT_MAX_TRIANGLES,
        min_angle: Self::DEFAULT_MIN_ANGLE,
    };

    /// Sets the tolerance (model units).
    #[must_use]
    pub const fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = Some(tolerance);
        self
    }
    /// Sets the longest allowed 3D edge (model units).
    #[must_use]
    pub const fn with_max_edge(mut self, max_edge: f64) -> Self {
        self.max_edge = Some(max_edge);
        self
    }
    /// Sets the smallest angle shape refinement aims for (degrees; 0 turns it off).
    #[must_use]
    pub const fn with_min_angle(mut self, degrees: f64) -> Self {
        self.min_angle = degrees;
        self
    }
    /// Sets the triangle budget.
    #[must_use]
    pub const fn with_max_triangles(mut self, max_triangles: usize) -> Self {
        self.max_triangles = max_triangles;
        self
    }
}

impl TessellateOptions {
    /// Checks the options on their own (before any patch is looked at): a tolerance and a
    /// maximum edge that are finite and > 0, a smallest angle in `0..=30` degrees.
    ///
    /// # Errors
    /// [`TessellateError::BadTolerance`], [`TessellateError::BadMaxEdge`] or
    /// [`TessellateError::BadMinAngle`].
    pub fn check(&self) -> Result<(), TessellateError> {
        if let Some(t) = self.tolerance {
            if !(t.is_finite() && t > 0.0) {
                return Err(TessellateError::BadTolerance { value: t });
            }
        }
        if let Some(l) = self.max_edge {
            if !(l.is_finite() && l > 0.0) {
                return Err(TessellateError::BadMaxEdge { value: l });
            }
        }
        if !(self.min_angle >= 0.0 && self.min_angle <= Self::MAX_MIN_ANGLE) {
            return Err(TessellateError::BadMinAngle { value: self.min_angle });
        }
        Ok(())
    }
}

impl Default for TessellateOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why tessellation failed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum TessellateError {
    /// The tolerance is NaN, infinite, zero or negative.
    BadTolerance {
        /// The value given.
        value: f64,
    },
    /// The maximum edge length is NaN, infinite, zero or negative.
    BadMaxEdge {
        /// The value given.
        value: f64,
    },
    /// The smallest angle is NaN or infinite.
    BadMinAngle {
        /// The value given.
        value: f64,
    },
    /// Reaching the tolerance needs more triangles than the budget allows.
    TooManyTriangles {
        /// The budget ([`TessellateOptions::max_triangles`]).
        limit: usize,
        /// How many triangles were about to be made.
        needed: usize,
    },
    /// Refinement could not bring every triangle within the tolerance: its certified error
    /// bound ([`crate::tessellate`'s tolerance section](self)) stays above it somewhere (the
    /// refinement rounds ran out, or no point could be inserted where it is needed). No mesh is
    /// returned.
    ToleranceNotReached {
        /// The tolerance asked for (model units).
        tolerance: f64,
        /// The largest certified bound left (model units; infinite if it could not be bounded).
        reached: f64,
        /// A (u, v) point of the worst triangle.
        at: [f64; 2],
    },
    /// The tolerance is below what f64 parameters can resolve: one unit in the last place of
    /// `parameter` moves the surface by more than a quarter of the tolerance (an active range
    /// only a few ulps wide), so no mesh can be certified within it.
    ParameterResolution {
        /// The tolerance asked for (model units).
        tolerance: f64,
        /// `"u"` or `"v"`.
        parameter: &'static str,
        /// How far the surface moves for one ulp of that parameter (model units).
        resolution: f64,
    },
    /// The active range is so narrow (a few hundred ulps) that f64 cannot keep the mesh's
    /// vertices apart: two of them, such as the points where trim loops cross, lie within the
    /// merge distance ([`merge_epsilon`]) of each other in both directions, near `at`.
    VerticesTooClose {
        /// The (u, v) of one of the two vertices.
        at: [f64; 2],
    },
    /// A bug: please file an issue.
    Internal {
        /// What went wrong.
        detail: String,
    },
}

impl TessellateError {
    /// A stable name of the error (the variant's name, e.g. `TooManyTriangles`), for bindings
    /// and machine-readable reports (the package's `kind`).
    #[must_use]
    pub fn code(&self) -> &'static str {
        match self {
            TessellateError::BadTolerance { .. } => "BadTolerance",
            TessellateError::BadMaxEdge { .. } => "BadMaxEdge",
            TessellateError::BadMinAngle { .. } => "BadMinAngle",
            TessellateError::TooManyTriangles { .. } => "TooManyTriangles",
            TessellateError::ToleranceNotReached { .. } => "ToleranceNotReached",
            TessellateError::ParameterResolution { .. } => "ParameterResolution",
            TessellateError::VerticesTooClose { .. } => "VerticesTooClose",
            TessellateError::Internal { .. } => "Internal",
        }
    }

    /// The option the error is about, by its field name in [`TessellateOptions`]
    /// (`"tolerance"`, `"max_edge"`, `"min_angle"`, `"max_triangles"`), or `None` for an
    /// internal error. Front ends print it in their own spelling (`--max-triangles`,
    /// `maxTriangles`) before [`TessellateError::detail`]; `Display` is `option: detail`.
    #[must_use]
    pub fn option(&self) -> Option<&'static str> {
        match self {
            TessellateError::BadTolerance { .. } => Some("tolerance"),
            TessellateError::BadMaxEdge { .. } => Some("max_edge"),
            TessellateError::BadMinAngle { .. } => Some("min_angle"),
            TessellateError::TooManyTriangles { .. } => Some("max_triangles"),
            TessellateError::ToleranceNotReached { .. }
            | TessellateError::ParameterResolution { .. } => Some("tolerance"),
            TessellateError::VerticesTooClose { .. } | TessellateError::Internal { .. } => None,
        }
    }

    /// The message without the option's name. `tolerance` and `budget` name the tolerance and
    /// triangle-budget options in the caller's spelling (in a budget error's advice).
    #[must_use]
    pub fn detail_with(&self, tolerance: &str, budget: &str) -> String {
        match self {
            TessellateError::BadTolerance { value } | TessellateError::BadMaxEdge { value } => {
                format!("must be a finite number > 0, got {value}")
            }
            TessellateError::BadMinAngle { value } => {
                format!("must be a number of degrees in 0..=30 (0 turns shape refinement off), got {value}")
            }
            TessellateError::TooManyTriangles { limit, needed } => format!(
                "reaching the tolerance needs more than {limit} triangles (about {needed} so far); raise {tolerance} or {budget}"
            ),
            TessellateError::ToleranceNotReached { tolerance: t, reached, at } => format!(
                "{t:.3e} cannot be reached: the mesh stays up to {reached:.3e} from the surface near (u, v) = ({}, {}); raise {tolerance}",
                at[0], at[1]
            ),
            TessellateError::ParameterResolution { tolerance: t, parameter, resolution } => format!(
                "{t:.3e} cannot be reached: one unit in the last place of {parameter} moves the surface by {resolution:.3e} (the active {parameter} range is too narrow for f64); raise {tolerance} above {:.3e} or widen the range",
                4.0 * resolution
            ),
            TessellateError::VerticesTooClose { at } => format!(
                "the active range is too narrow for f64: two mesh vertices near ({:e}, {:e}) are closer than the merge distance; widen the range",
                at[0], at[1]
            ),
            TessellateError::Internal { detail } => {
                format!("internal error (please file an issue): {detail}")
            }
        }
    }

    /// [`TessellateError::detail_with`] with the advice in words ("raise the tolerance or the
    /// budget").
    #[must_use]
    pub fn detail(&self) -> String {
        self.detail_with("the tolerance", "the budget")
    }
}

impl fmt::Display for TessellateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.option() {
            Some(option) => write!(f, "{option}: {}", self.detail()),
            None => f.write_str(&self.detail()),
        }
    }
}

impl std::error::Error for TessellateError {}

/// Tessellates a patch to the options' tolerance. See the [module docs](self).
///
/// An empty kept region gives a mesh with no triangles (not an error).
///
/// # Errors
/// [`TessellateError::BadTolerance`] / [`TessellateError::BadMaxEdge`] for an option that is not
/// finite and positive, [`TessellateError::TooManyTriangles`] when the budget would be exceeded.
///
/// # Examples
/// ```
/// # fn main() -> Result<(), nurbs_patch::Error> {
/// use nurbs_patch::{tessellate, Patch, TessellateOptions};
/// let patch = Patch::from_json(r#"{
///     "nu": 2, "nv": 2, "uorder": 2, "vorder": 2,
///     "uknot": [0, 0, 1, 1], "vknot": [0, 0, 1, 1],
///     "P": [0,0,0, 1,0,0, 0,1,0, 1,1,1]
/// }"#)?;
/// let mesh = tessellate(&patch, &TessellateOptions::DEFAULT.with_tolerance(1e-3))?;
/// assert!(mesh.max_deviation <= 1e-3);
/// assert_eq!(mesh.indices.len() % 3, 0);
/// # Ok(()) }
/// ```
pub fn tessellate(patch: &Patch, options: &TessellateOptions) -> Result<Mesh, TessellateError> {
    refine::run(patch, checked_tolerance(patch, options)?, options)
}

/// The tolerance the options give for `patch`, after checking every option.
fn checked_tolerance(patch: &Patch, options: &TessellateOptions) -> Result<f64, TessellateError> {
    options.check()?;
    Ok(options.tolerance.unwrap_or_else(|| default_tolerance(patch.surface())))
}

/// The tessellator's own error measure of a triangle (the certified bound refinement drives
/// below the tolerance; see [# Tolerance](self)), for callers that change a mesh (e.g. collapse
/// edges) or show where it deviates. Built once per patch (it converts the surface and bounds its
/// second derivatives per knot cell), then [`error`](Self::error) per triangle.
///
/// [`Mesh::deviations`] holds the values refinement computed for the triangles it kept (the
/// same formula; for a triangle already within the tolerance from its edge midpoints refinement
/// skips the finer samples, so its value can be larger than `error`'s, never smaller).
///
/// # Examples
/// ```
/// # fn main() -> Result<(), nurbs_patch::Error> {
/// use nurbs_patch::tessellate::TriangleMeasure;
/// use nurbs_patch::{tessellate, Patch, TessellateOptions};
/// let patch = Patch::from_json(r#"{
///     "nu": 3, "nv": 2, "uorder": 3, "vorder": 2,
///     "uknot": [0, 0, 0, 1, 1, 1], "vknot": [0, 0, 1, 1],
///     "P": [0,0,0, 1,0,1, 2,0,0, 0,1,0, 1,1,1, 2,1,0]
/// }"#)?;
/// let mesh = tessellate(&patch, &TessellateOptions::DEFAULT.with_tolerance(1e-3))?;
/// let measure = TriangleMeasure::new(&patch, 1e-3);
/// for (k, t) in mesh.indices.chunks(3).enumerate() {
///     let uv = [0, 1, 2].map(|i| mesh.uvs[t[i] as usize]);
///     let p = [0, 1, 2].map(|i| mesh.positions[t[i] as usize]);
///     let e = measure.error(uv, p);
///     assert!(e <= mesh.deviations[k] && mesh.deviations[k] <= 1e-3);
/// }
/// # Ok(()) }
/// ```
pub struct TriangleMeasure<'a> {
    sampler: crate::sampler::Sampler<'a>,
    bounds: bound::SurfaceBounds,
}

impl<'a> TriangleMeasure<'a> {
    /// The measure for `patch`'s surface; `tolerance` (model units) is the precision it is
    /// needed at (the surface is sampled in the power basis when that is far above its rounding,
    /// as in [`tessellate`]).
    #[must_use]
    pub fn new(patch: &'a Patch, tolerance: f64) -> TriangleMeasure<'a> {
        let surface = patch.surface();
        let sampler = crate::sampler::Sampler::new(surface, tolerance * TessellateOptions::SAFETY);
        let bounds = bound::SurfaceBounds::new(surface, &sampler);
        TriangleMeasure { sampler, bounds }
    }

    /// An upper bound of `|lerp(points) - S(lerp(uv))|` over the triangle with parameter corners
    /// `uv` and 3D corners `points` (normally the surface points `S(uv)`): the largest error
    /// at 12 barycentric grid points plus a remainder from the surface's second-derivative
    /// bounds. It holds for a triangle inside the active range that does not cross a C0 crease
    /// (a knot of multiplicity >= the degree), up to the sampler's rounding (~1e-12 of the
    /// coordinates). Model units.
    #[must_use]
    pub fn error(&self, uv: [[f64; 2]; 3], points: [[f64; 3]; 3]) -> f64 {
        bound::triangle_error_bound(
            &self.sampler,
            &self.bounds,
            uv.map(glam::DVec2::from),
            points.map(glam::DVec3::from),
        )
    }
}

/// Tessellates and also returns the trim region it used (for callers that draw or classify
/// with the same flattened loops).
///
/// # Errors
/// As [`tessellate`].
pub fn tessellate_with_region(
    patch: &Patch,
    options: &TessellateOptions,
) -> Result<(Mesh, TrimRegion), TessellateError> {
    refine::run_with_region(patch, checked_tolerance(patch, options)?, options)
}
