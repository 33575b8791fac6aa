//! B-spline basis functions: knot span search and basis values/derivatives
//! (Piegl & Tiller, *The NURBS Book*, algorithms A2.1, A2.2, A2.3). Pure f64, no glam.

use crate::model::KnotVector;

impl KnotVector {
    /// The knot span index `s` with `knots[s] <= t < knots[s+1]`, clamped to
    /// `[order-1, count-1]` (Piegl & Tiller A2.1, binary search).
    ///
    /// On an interior knot (e.g. a C0 crease) the span above is used; at the upper end of the
    /// valid range the span below (DECISIONS D8). `t` outside the valid range is clamped.
    #[must_use]
    pub fn find_span(&self, t: f64) -> usize {
        let p = self.order - 1;
        let n = self.count - 1; // last control-point index
        let k = &self.knots;
        if t >= k[n + 1] {
            // Upper end (or beyond): the last non-empty span at or below n.
            let mut s = n;
            while s > p && k[s] >= k[n + 1] {
                s -= 1;
            }
            return s;
        }
        if t <= k[p] {
            // Lower end: the first non-empty span at or above p.
            let mut s = p;
            while s < n && k[s + 1] <= k[p] {
                s += 1;
            }
            return s;
        }
        let (mut lo, mut hi) = (p, n + 1);
        // Invariant: k[lo] <= t < k[hi]
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if t < k[mid] {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    }

    /// The `order` non-zero basis functions at `t` in span `span` (Piegl & Tiller A2.2), written
    /// to `out[..order]`.
    pub fn basis_funs(&self, span: usize, t: f64, out: &mut [f64]) {
        let p = self.order - 1;
        let k = &self.knots;
        let mut left = [0.0f64; crate::limits::MAX_ORDER];
        let mut right = [0.0f64; crate::limits::MAX_ORDER];
        out[0] = 1.0;
        for j in 1..=p {
            left[j] = t - k[span + 1 - j];
            right[j] = k[span + j] - t;
            let mut saved = 0.0;
            for r in 0..j {
                let denom = right[r + 1] + left[j - r];
                let temp = if denom != 0.0 { out[r] / denom } else { 0.0 };
                out[r] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            out[j] = saved;
        }
    }

    /// Basis functions and their derivatives up to `nders` at `t` in span `span`
    /// (Piegl & Tiller A2.3). `out[k * order + j]` is the k-th derivative of basis function
    /// `span - p + j`; `out` must hold `(nders + 1) * order` values. Derivatives above the degree
    /// are zero.
    pub fn ders_basis_funs(&self, span: usize, t: f64, nders: usize, out: &mut [f64]) {
        let p = self.order - 1;
        let ord = self.order;
        let k = &self.knots;
        const M: usize = crate::limits::MAX_ORDER;
        let mut ndu = [[0.0f64; M]; M];
        let mut left = [0.0f64; M];
        let mut right = [0.0f64; M];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = t - k[span + 1 - j];
            right[j] = k[span + j] - t;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = if ndu[j][r] != 0.0 { ndu[r][j - 1] / ndu[j][r] } else { 0.0 };
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        for v in out.iter_mut().take((nders + 1) * ord) {
            *v = 0.0;
        }
        for j in 0..=p {
            out[j] = ndu[j][p];
        }
        let mut a = [[0.0f64; M]; 2];
        let top = nders.min(p);
        for r in 0..=p {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for kk in 1..=top {
                let mut d = 0.0;
                let rk = r as isize - kk as isize;
                let pk = p - kk;
                if r >= kk {
                    let den = ndu[pk + 1][rk as usize];
                    a[s2][0] = if den != 0.0 { a[s1][0] / den } else { 0.0 };
                    d = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if (r as isize - 1) <= pk as isize { kk - 1 } else { p - r };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    let den = ndu[pk + 1][idx];
                    a[s2][j] = if den != 0.0 { (a[s1][j] - a[s1][j - 1]) / den } else { 0.0 };
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    let den = ndu[pk + 1][r];
                    a[s2][kk] = if den != 0.0 { -a[s1][kk - 1] / den } else { 0.0 };
                    d += a[s2][kk] * ndu[r][pk];
                }
                out[kk * ord + r] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = p as f64;
        for kk in 1..=top {
            for j in 0..=p {
                out[kk * ord + j] *= f;
            }
            f *= (p - kk) as f64;
        }
    }
}
