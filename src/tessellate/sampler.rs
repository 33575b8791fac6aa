//! Fast surface points for the refinement's error measure.
//!
//! Inside one knot-span cell a NURBS surface is a (rational) tensor-product polynomial. The
//! [`Sampler`] converts every cell once to the power basis in the cell's local parameters
//! `x = (u - u_i) / (u_{i+1} - u_i)`, `y = ...` in `[0, 1]`: a point is then two span look-ups
//! and a Horner evaluation, about half the work of evaluating the basis functions (A2.2) at
//! every sample. The coefficients come from A2.2 itself run on polynomials (each `t - u_k`
//! becomes the linear polynomial `(u_i - u_k) + h x`), so they need no fitting.
//!
//! The power basis in local parameters is well conditioned for the orders used in practice, but
//! its rounding is not that of de Boor's algorithm: the sampler is only used when the
//! tolerance is far above that rounding (see [`Sampler::new`]); otherwise, and for very large
//! patches, it evaluates the surface directly. Mesh vertices are always evaluated directly.

use glam::{DVec2, DVec3, DVec4};

use crate::model::{KnotVector, Surface};

/// The largest number of cell coefficients the sampler converts (beyond: direct evaluation).
const MAX_COEFFICIENTS: usize = 1 << 16;
/// The largest order the sampler converts (higher orders are evaluated directly).
const MAX_ORDER: usize = 8;
/// The sampler is used when the target is above this multiple of the patch's coordinate scale.
const MIN_RELATIVE_TARGET: f64 = 1e-8;

/// The power-basis coefficients of one direction's basis functions, per span.
struct Spans {
    /// Knot at the start of each span (index `s - p`).
    start: Vec<f64>,
    /// `1 / length` of each span (0 for an empty span).
    inv_len: Vec<f64>,
    /// `coef[(s - p) * order * order + k * order + i]`: coefficient of `x^i` of the `k`-th
    /// non-zero basis function on span `s`.
    coef: Vec<f64>,
}

impl Spans {
    fn new(kv: &KnotVector) -> Spans {
        let (o, p) = (kv.order, kv.order - 1);
        let k = &kv.knots;
        let n = kv.count - 1;
        let count = n + 1 - p;
        let mut spans = Spans { start: vec![0.0; count], inv_len: vec![0.0; count], coef: vec![0.0; count * o * o] };
        for s in p..=n {
            let (k0, h) = (k[s], k[s + 1] - k[s]);
            spans.start[s - p] = k0;
            if !(h > 0.0) {
                continue;
            }
            spans.inv_len[s - p] = 1.0 / h;
            // A2.2 on polynomials in x (t = k0 + h x): left[j] = t - k[s+1-j], right[j] = k[s+j] - t.
            let mut out = [[0.0f64; MAX_ORDER]; MAX_ORDER];
            out[0][0] = 1.0;
            for j in 1..=p {
                let mut saved = [0.0f64; MAX_ORDER];
                for r in 0..j {
                    let denom = k[s + r + 1] - k[s + 1 + r - j];
                    let mut temp = out[r];
                    let f = if denom != 0.0 { 1.0 / denom } else { 0.0 };
                    temp.iter_mut().for_each(|c| *c *= f);
                    // out[r] = saved + right[r+1] * temp; saved = left[j-r] * temp.
                    let (rc, lc) = (k[s + r + 1] - k0, k0 - k[s + 1 + r - j]);
                    let mut next = saved;
                    let mut left = [0.0f64; MAX_ORDER];
                    for i in 0..j {
                        next[i] += rc * temp[i];
                        next[i + 1] -= h * temp[i];
                        left[i] += lc * temp[i];
                        left[i + 1] += h * temp[i];
                    }
                    out[r] = next;
                    saved = left;
                }
                out[j] = saved;
            }
            let base = (s - p) * o * o;
            for (kk, poly) in out.iter().take(o).enumerate() {
                spans.coef[base + kk * o..base + kk * o + o].copy_from_slice(&poly[..o]);
            }
        }
        spans
    }
}

/// Surface points for the error measure (see the [module docs](self)).
pub(crate) struct Sampler<'a> {
    surface: &'a Surface,
    cells: Option<Cells>,
}

/// Every cell's coefficients `a[j][i]` of `x^i y^j` (homogeneous when rational).
struct Cells {
    u: Spans,
    v: Spans,
    /// Spans along u (including empty ones).
    nsu: usize,
    coef: Vec<DVec4>,
}

impl<'a> Sampler<'a> {
    /// A sampler for `surface`, converted to the power basis when the `target` error is far
    /// above the conversion's rounding and the patch is not too large.
    pub(crate) fn new(surface: &'a Surface, target: f64) -> Sampler<'a> {
        let (lo, hi) = surface.control_bounds();
        let scale = lo.abs().max(hi.abs()).max_element().max(lo.distance(hi));
        let (ou, ov) = (surface.u.order, surface.v.order);
        let (nsu, nsv) = (surface.u.count + 1 - ou, surface.v.count + 1 - ov);
        let size = nsu.saturating_mul(nsv).saturating_mul(ou * ov);
        let worth = target > MIN_RELATIVE_TARGET * scale
            && scale.is_finite()
            && ou.max(ov) <= MAX_ORDER
            && size <= MAX_COEFFICIENTS;
        Sampler { surface, cells: worth.then(|| Cells::new(surface, nsu, nsv)) }
    }

    /// The surface point at `uv` clamped to the active range.
    #[inline]
    pub(crate) fn point(&self, uv: DVec2) -> DVec3 {
        let s = self.surface;
        let Some(c) = &self.cells else {
            return crate::trim::surface_point(s, uv);
        };
        let (u, v) = (uv.x.clamp(s.urange.min, s.urange.max), uv.y.clamp(s.vrange.min, s.vrange.max));
        let (su, sv) = s.spans(u, v);
        let (iu, iv) = (su + 1 - s.u.order, sv + 1 - s.v.order);
        let x = (u - c.u.start[iu]) * c.u.inv_len[iu];
        let y = (v - c.v.start[iv]) * c.v.inv_len[iv];
        let (ou, ov) = (s.u.order, s.v.order);
        let base = (iv * c.nsu + iu) * ou * ov;
        let a = &c.coef[base..base + ou * ov];
        let h = match (ou, ov) {
            (4, 4) => horner::<4, 4>(a, x, y),
            (3, 3) => horner::<3, 3>(a, x, y),
            (2, 2) => horner::<2, 2>(a, x, y),
            _ => horner_any(a, ou, ov, x, y),
        };
        if s.rational {
            h.truncate() / h.w
        } else {
            h.truncate()
        }
    }
}

#[inline(always)]
fn horner<const OU: usize, const OV: usize>(a: &[DVec4], x: f64, y: f64) -> DVec4 {
    let a = &a[..OU * OV];
    let mut acc = DVec4::ZERO;
    for j in (0..OV).rev() {
        let row = &a[j * OU..j * OU + OU];
        let mut r = row[OU - 1];
        for i in (0..OU - 1).rev() {
            r = r * x + row[i];
        }
        acc = acc * y + r;
    }
    acc
}

fn horner_any(a: &[DVec4], ou: usize, ov: usize, x: f64, y: f64) -> DVec4 {
    let mut acc = DVec4::ZERO;
    for j in (0..ov).rev() {
        let row = &a[j * ou..j * ou + ou];
        let mut r = DVec4::ZERO;
        for i in (0..ou).rev() {
            r = r * x + row[i];
        }
        acc = acc * y + r;
    }
    acc
}

impl Cells {
    fn new(s: &Surface, nsu: usize, nsv: usize) -> Cells {
        let (u, v) = (Spans::new(&s.u), Spans::new(&s.v));
        let (ou, ov) = (s.u.order, s.v.order);
        let nuc = s.u.count;
        let mut coef = vec![DVec4::ZERO; nsu * nsv * ou * ov];
        let mut t = vec![DVec4::ZERO; ou * ov];
        for iv in 0..nsv {
            if v.inv_len[iv] == 0.0 {
                continue;
            }
            for iu in 0..nsu {
                if u.inv_len[iu] == 0.0 {
                    continue;
                }
                let cu = &u.coef[iu * ou * ou..][..ou * ou];
                let cv = &v.coef[iv * ov * ov..][..ov * ov];
                // t[l][i] = sum_k cu[k][i] P[l][k]  (rows l along v of the cell's control net)
                for l in 0..ov {
                    let row = &s.ctrl[(iv + l) * nuc + iu..][..ou];
                    for i in 0..ou {
                        t[l * ou + i] = (0..ou).map(|k| row[k] * cu[k * ou + i]).sum();
                    }
                }
                let out = &mut coef[(iv * nsu + iu) * ou * ov..][..ou * ov];
                for j in 0..ov {
                    for i in 0..ou {
                        out[j * ou + i] = (0..ov).map(|l| t[l * ou + i] * cv[l * ov + j]).sum();
                    }
                }
            }
        }
        Cells { u, v, nsu, coef }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Patch;

    fn patch(uorder: usize, vorder: usize, rational: bool) -> Patch {
        let (nu, nv) = (7, 6);
        let knots = |n: usize, o: usize| -> Vec<f64> {
            // Clamped, non-uniform, one repeated interior knot.
            let mut k = vec![0.0; o];
            let inner = n - o;
            for i in 1..=inner {
                let x = (i as f64 / (inner + 1) as f64).powf(1.3);
                k.push(if i == 2 { k[k.len() - 1] } else { x });
            }
            k.extend(std::iter::repeat_n(1.0, o));
            k
        };
        let mut p = Vec::new();
        for j in 0..nv {
            for i in 0..nu {
                let (x, y) = (i as f64, j as f64);
                p.extend([x, y, (x * 0.7).sin() * (y * 0.9).cos() * 2.0]);
                if rational {
                    p.push(1.0 + 0.3 * ((i + 2 * j) % 3) as f64);
                }
            }
        }
        let attr = if rational { "Pw" } else { "P" };
        let json = format!(
            r#"{{"nu":{nu},"nv":{nv},"uorder":{uorder},"vorder":{vorder},"uknot":{:?},"vknot":{:?},"{attr}":{:?},"umin":0.05,"umax":0.9,"vmin":0.0,"vmax":0.97}}"#,
            knots(nu, uorder),
            knots(nv, vorder),
            p
        );
        Patch::from_json(&json).unwrap()
    }

    #[test]
    fn matches_de_boor_everywhere() {
        for (ou, ov) in [(2, 2), (3, 3), (4, 4), (2, 4), (5, 3), (4, 6)] {
            for rational in [false, true] {
                let p = patch(ou, ov, rational);
                let s = p.surface();
                let sampler = Sampler::new(s, 1e-3);
                assert!(sampler.cells.is_some());
                let mut worst = 0.0f64;
                for i in 0..=60 {
                    for j in 0..=60 {
                        // Includes points beyond the range (clamped) and exactly on knots.
                        let uv = DVec2::new(-0.02 + i as f64 / 58.0, -0.01 + j as f64 / 59.0);
                        let exact = crate::trim::surface_point(s, uv);
                        worst = worst.max(sampler.point(uv).distance(exact));
                    }
                }
                assert!(worst < 1e-12, "orders {ou}x{ov} rational {rational}: {worst}");
            }
        }
    }

    #[test]
    fn tiny_targets_evaluate_directly() {
        let p = patch(4, 4, false);
        assert!(Sampler::new(p.surface(), 1e-12).cells.is_none());
    }
}
