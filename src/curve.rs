//! Trim-curve evaluation: rational 2D NURBS curves in homogeneous `(u, v, w)` (Piegl & Tiller
//! A4.1 / A4.2), with D5's reduced order where `n < order`.

use glam::{DVec2, DVec3};

use crate::error::EvalError;
use crate::limits::MAX_ORDER;
use crate::model::TrimCurve;

impl TrimCurve {
    /// The point C(t) in (u, v), without a range check (outside the valid knot range the
    /// first/last span is extrapolated). At `t == max` the span below `max` is used even where
    /// `max` is an interior knot (D8).
    #[must_use]
    pub fn point(&self, t: f64) -> DVec2 {
        let p = self.knots.order;
        let span = self.knots.find_span_in(t, self.range.max);
        let mut n = [0.0; MAX_ORDER];
        self.knots.basis_funs(span, t, &mut n);
        let mut acc = DVec3::ZERO;
        for k in 0..p {
            acc += self.ctrl[span + 1 - p + k] * n[k];
        }
        DVec2::new(acc.x / acc.z, acc.y / acc.z)
    }

    /// The point C(t) and its derivative C'(t) (quotient rule on the homogeneous curve, A4.2),
    /// without a range check; spans as for [`point`](Self::point).
    #[must_use]
    pub fn point_and_derivative(&self, t: f64) -> (DVec2, DVec2) {
        let p = self.knots.order;
        let span = self.knots.find_span_in(t, self.range.max);
        let (mut n, mut d) = ([0.0; MAX_ORDER], [0.0; MAX_ORDER]);
        self.knots.basis_funs_ders1(span, t, &mut n, &mut d);
        let (mut a, mut da) = (DVec3::ZERO, DVec3::ZERO);
        for k in 0..p {
            let c = self.ctrl[span + 1 - p + k];
            a += c * n[k];
            da += c * d[k];
        }
        let pt = DVec2::new(a.x / a.z, a.y / a.z);
        let der = (DVec2::new(da.x, da.y) - pt * da.z) / a.z;
        (pt, der)
    }

    fn check(&self, t: f64) -> Result<(), EvalError> {
        if !(t >= self.range.min && t <= self.range.max) {
            return Err(EvalError::OutOfRange {
                parameter: "t",
                value: t,
                min: self.range.min,
                max: self.range.max,
            });
        }
        Ok(())
    }

    /// Evaluates C(t) for `t` in `[min, max]` (`trimcurves.min`/`.max`).
    ///
    /// # Errors
    /// [`EvalError::OutOfRange`] naming `t` outside `[min, max]` (or NaN).
    ///
    /// # Examples
    /// ```
    /// # fn main() -> Result<(), nurbs_patch::Error> {
    /// // One trim loop: a closed square as one linear curve through five points.
    /// let patch = nurbs_patch::Patch::from_json(r#"{
    ///   "nu": 2, "nv": 2, "uorder": 2, "vorder": 2,
    ///   "uknot": [0,0,1,1], "vknot": [0,0,1,1], "P": [0,0,0, 1,0,0, 0,1,0, 1,1,0],
    ///   "trimcurves.nloops": 1, "trimcurves.ncurves": [1], "trimcurves.n": [5],
    ///   "trimcurves.order": [2], "trimcurves.knot": [0,0,1,2,3,4,4],
    ///   "trimcurves.min": [0], "trimcurves.max": [4],
    ///   "trimcurves.u": [0.25,0.75,0.75,0.25,0.25], "trimcurves.v": [0.25,0.25,0.75,0.75,0.25],
    ///   "trimcurves.w": [1,1,1,1,1], "trimcurves.sense": [0]
    /// }"#)?;
    /// let c = &patch.loops()[0].curves()[0];
    /// assert_eq!(c.evaluate(1.5)?, glam::DVec2::new(0.75, 0.5));
    /// let (_, d) = c.evaluate_with_derivative(1.5)?;
    /// assert_eq!(d, glam::DVec2::new(0.0, 0.5));
    /// assert!(c.evaluate(4.5).is_err());
    /// # Ok(()) }
    /// ```
    pub fn evaluate(&self, t: f64) -> Result<DVec2, EvalError> {
        self.check(t)?;
        Ok(self.point(t))
    }

    /// Evaluates C(t) and C'(t) for `t` in `[min, max]`.
    ///
    /// # Errors
    /// [`EvalError::OutOfRange`] naming `t` outside `[min, max]` (or NaN).
    pub fn evaluate_with_derivative(&self, t: f64) -> Result<(DVec2, DVec2), EvalError> {
        self.check(t)?;
        Ok(self.point_and_derivative(t))
    }

    /// The start point C(min).
    #[must_use]
    pub fn start(&self) -> DVec2 {
        self.point(self.range.min)
    }

    /// The end point C(max).
    #[must_use]
    pub fn end(&self) -> DVec2 {
        self.point(self.range.max)
    }
}
