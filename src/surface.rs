//! Surface evaluation: point, partial derivatives and unit normal of a (rational) tensor-product
//! NURBS surface (Piegl & Tiller A3.6 / A4.4 on homogeneous control points, DECISIONS D2/D3).

use glam::{DVec3, DVec4};

use crate::error::EvalError;
use crate::limits::MAX_ORDER;
use crate::model::Surface;

/// A point on the surface with its first partial derivatives and unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// S(u, v).
    pub point: DVec3,
    /// dS/du.
    pub du: DVec3,
    /// dS/dv.
    pub dv: DVec3,
    /// dS/du x dS/dv normalised; at a degenerate point the limit from inside the patch (D7).
    pub normal: DVec3,
}

/// S and its partial derivatives up to second order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceDerivatives {
    /// S(u, v).
    pub point: DVec3,
    /// dS/du.
    pub du: DVec3,
    /// dS/dv.
    pub dv: DVec3,
    /// d2S/du2.
    pub duu: DVec3,
    /// d2S/dudv.
    pub duv: DVec3,
    /// d2S/dv2.
    pub dvv: DVec3,
}

impl Surface {
    fn check(&self, u: f64, v: f64) -> Result<(), EvalError> {
        let (ur, vr) = (self.urange, self.vrange);
        if !(u >= ur.min && u <= ur.max) {
            return Err(EvalError::OutOfRange { parameter: "u", value: u, min: ur.min, max: ur.max });
        }
        if !(v >= vr.min && v <= vr.max) {
            return Err(EvalError::OutOfRange { parameter: "v", value: v, min: vr.min, max: vr.max });
        }
        Ok(())
    }

    /// Evaluates point, first derivatives and unit normal at `(u, v)`.
    ///
    /// # Errors
    /// [`EvalError::OutOfRange`] naming `u` or `v` when outside the active range (D8).
    pub fn evaluate(&self, u: f64, v: f64) -> Result<SurfacePoint, EvalError> {
        self.check(u, v)?;
        Ok(self.evaluate_unchecked(u, v))
    }

    /// As [`evaluate`](Self::evaluate) without the range check (parameters are clamped to the
    /// valid knot range).
    #[must_use]
    pub fn evaluate_unchecked(&self, u: f64, v: f64) -> SurfacePoint {
        let d = self.derivatives_unchecked(u, v, 1);
        let normal = self.normal_from(u, v, d.du, d.dv);
        SurfacePoint { point: d.point, du: d.du, dv: d.dv, normal }
    }

    /// Derivatives up to second order at `(u, v)`.
    ///
    /// # Errors
    /// [`EvalError::OutOfRange`] as for [`evaluate`](Self::evaluate).
    pub fn derivatives(&self, u: f64, v: f64) -> Result<SurfaceDerivatives, EvalError> {
        self.check(u, v)?;
        Ok(self.derivatives_unchecked(u, v, 2))
    }

    /// The point S(u, v) without the range check.
    #[must_use]
    pub fn point_unchecked(&self, u: f64, v: f64) -> DVec3 {
        let (pu, pv) = (self.u.order, self.v.order);
        let su = self.u.find_span(u);
        let sv = self.v.find_span(v);
        let mut nu = [0.0; MAX_ORDER];
        let mut nv = [0.0; MAX_ORDER];
        self.u.basis_funs(su, u, &mut nu);
        self.v.basis_funs(sv, v, &mut nv);
        let nuc = self.u.count;
        let mut acc = DVec4::ZERO;
        for l in 0..pv {
            let row = (sv + 1 - pv + l) * nuc + (su + 1 - pu);
            let mut tmp = DVec4::ZERO;
            for k in 0..pu {
                tmp += self.ctrl[row + k] * nu[k];
            }
            acc += tmp * nv[l];
        }
        acc.truncate() / acc.w
    }

    /// Derivatives up to order `nd` (0..=2; higher entries zero) without the range check.
    #[must_use]
    pub fn derivatives_unchecked(&self, u: f64, v: f64, nd: usize) -> SurfaceDerivatives {
        let nd = nd.min(2);
        let (pu, pv) = (self.u.order, self.v.order);
        let su = self.u.find_span(u);
        let sv = self.v.find_span(v);
        let mut bu = [0.0; 3 * MAX_ORDER];
        let mut bv = [0.0; 3 * MAX_ORDER];
        self.u.ders_basis_funs(su, u, nd, &mut bu);
        self.v.ders_basis_funs(sv, v, nd, &mut bv);
        let nuc = self.u.count;
        // a[k][l] = d^{k+l} A / du^k dv^l (homogeneous)
        let mut a = [[DVec4::ZERO; 3]; 3];
        for k in 0..=nd {
            let mut temp = [DVec4::ZERO; MAX_ORDER];
            for s in 0..pv {
                let row = (sv + 1 - pv + s) * nuc + (su + 1 - pu);
                let mut t = DVec4::ZERO;
                for r in 0..pu {
                    t += self.ctrl[row + r] * bu[k * pu + r];
                }
                temp[s] = t;
            }
            for l in 0..=(nd - k) {
                let mut t = DVec4::ZERO;
                for s in 0..pv {
                    t += temp[s] * bv[l * pv + s];
                }
                a[k][l] = t;
            }
        }
        // Rational derivatives (Piegl & Tiller A4.4).
        let w = |k: usize, l: usize| a[k][l].w;
        let aw = |k: usize, l: usize| a[k][l].truncate();
        let mut s = [[DVec3::ZERO; 3]; 3];
        let binom = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 2.0, 1.0]];
        for k in 0..=nd {
            for l in 0..=(nd - k) {
                let mut v = aw(k, l);
                for j in 1..=l {
                    v -= binom[l][j] * w(0, j) * s[k][l - j];
                }
                for i in 1..=k {
                    v -= binom[k][i] * w(i, 0) * s[k - i][l];
                    let mut v2 = DVec3::ZERO;
                    for j in 1..=l {
                        v2 += binom[l][j] * w(i, j) * s[k - i][l - j];
                    }
                    v -= binom[k][i] * v2;
                }
                s[k][l] = v / w(0, 0);
            }
        }
        SurfaceDerivatives {
            point: s[0][0],
            du: s[1][0],
            dv: s[0][1],
            duu: if nd >= 2 { s[2][0] } else { DVec3::ZERO },
            duv: if nd >= 2 { s[1][1] } else { DVec3::ZERO },
            dvv: if nd >= 2 { s[0][2] } else { DVec3::ZERO },
        }
    }

    /// The unit normal from the partials; where their cross product vanishes, the limit from
    /// inside the patch (D7).
    fn normal_from(&self, u: f64, v: f64, du: DVec3, dv: DVec3) -> DVec3 {
        let n = du.cross(dv);
        let scale = du.length() * dv.length();
        if n.length() > 1e-12 * scale && n.length() > 0.0 {
            return n.normalize();
        }
        // Degenerate: step towards the centre of the active range and take the limit.
        let (cu, cv) = (self.urange.mid(), self.vrange.mid());
        let mut h = 1e-7;
        for _ in 0..12 {
            let uu = u + (cu - u) * h;
            let vv = v + (cv - v) * h;
            let d = self.derivatives_unchecked(uu, vv, 1);
            let n = d.du.cross(d.dv);
            if n.length() > 0.0 && n.is_finite() {
                return n.normalize();
            }
            h *= 10.0;
        }
        DVec3::Z
    }
}
