//! Trim-curve evaluation: rational 2D NURBS curves in homogeneous `(u, v, w)` (Piegl & Tiller
//! A4.1 / A4.2), with D5's reduced order where `n < order`.

use glam::{DVec2, DVec3};

use crate::error::EvalError;
use crate::limits::MAX_ORDER;
use crate::model::TrimCurve;

impl TrimCurve {
    /// The point C(t) in (u, v), without a range check (t clamped to the knot range).
    #[must_use]
    pub fn point(&self, t: f64) -> DVec2 {
        let p = self.knots.order;
        let span = self.knots.find_span(t);
        let mut n = [0.0; MAX_ORDER];
        self.knots.basis_funs(span, t, &mut n);
        let mut acc = DVec3::ZERO;
        for k in 0..p {
            acc += self.ctrl[span + 1 - p + k] * n[k];
        }
        DVec2::new(acc.x / acc.z, acc.y / acc.z)
    }

    /// The point C(t) and its derivative C'(t), without a range check.
    #[must_use]
    pub fn point_and_derivative(&self, t: f64) -> (DVec2, DVec2) {
        let p = self.knots.order;
        let span = self.knots.find_span(t);
        let mut d = [0.0; 2 * MAX_ORDER];
        self.knots.ders_basis_funs(span, t, 1, &mut d);
        let (mut a, mut da) = (DVec3::ZERO, DVec3::ZERO);
        for k in 0..p {
            let c = self.ctrl[span + 1 - p + k];
            a += c * d[k];
            da += c * d[p + k];
        }
        let pt = DVec2::new(a.x / a.z, a.y / a.z);
        let der = (DVec2::new(da.x, da.y) - pt * da.z) / a.z;
        (pt, der)
    }

    /// Evaluates C(t) for `t` in `[min, max]`.
    ///
    /// # Errors
    /// [`EvalError::OutOfRange`] naming `t` outside `[min, max]`.
    pub fn evaluate(&self, t: f64) -> Result<DVec2, EvalError> {
        if !(t >= self.range.min && t <= self.range.max) {
            return Err(EvalError::OutOfRange { parameter: "t", value: t, min: self.range.min, max: self.range.max });
        }
        Ok(self.point(t))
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
