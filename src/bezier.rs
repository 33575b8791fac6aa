//! Trim curves as rational Bézier pieces, for exact geometric tests without a tolerance.
//!
//! [`pieces`] splits a trim curve over its `[min, max]` into one rational Bézier piece per
//! non-empty knot span (control points by blossoming: the piece's `k`-th point is the blossom
//! `b(a, …, a, b, …, b)` with `k` arguments `b`, evaluated by de Boor's algorithm with one
//! argument per level; Ramshaw, "Blossoms are polar forms", 1989). Weights are positive
//! (validation), so a piece lies in the convex hull, hence in the bounding box, of its Euclidean
//! control points: tests that prune by boxes and subdivide ([`Piece::split`], de Casteljau in
//! homogeneous coordinates) until a piece is flat to floating-point resolution are exact up to
//! that resolution.

use glam::{DVec2, DVec3};

use crate::model::TrimCurve;

/// One rational Bézier piece: homogeneous control points `(u·w, v·w, w)` and the bounding box of
/// their Euclidean points.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Piece {
    pub pts: Vec<DVec3>,
    pub lo: DVec2,
    pub hi: DVec2,
}

fn euclid(p: DVec3) -> DVec2 {
    DVec2::new(p.x / p.z, p.y / p.z)
}

impl Piece {
    /// A piece from its homogeneous control points.
    pub fn new(pts: Vec<DVec3>) -> Piece {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &p in &pts {
            let e = euclid(p);
            lo = lo.min(e);
            hi = hi.max(e);
        }
        Piece { pts, lo, hi }
    }
    /// The start point.
    pub fn first(&self) -> DVec2 {
        euclid(self.pts[0])
    }
    /// The end point.
    pub fn last(&self) -> DVec2 {
        euclid(self.pts[self.pts.len() - 1])
    }
    /// Whether every control point is the same (a piece of zero length).
    pub fn is_point(&self) -> bool {
        self.lo == self.hi
    }
    /// Whether the boxes of `self` and `other` share a point.
    pub fn boxes_meet(&self, other: &Piece) -> bool {
        self.lo.x <= other.hi.x
            && other.lo.x <= self.hi.x
            && self.lo.y <= other.hi.y
            && other.lo.y <= self.hi.y
    }
    /// Whether every control point lies within `eps` of the chord (so the piece does too).
    pub fn is_flat(&self, eps: f64) -> bool {
        let (a, b) = (self.first(), self.last());
        let d = b - a;
        let len = d.length();
        self.pts.iter().all(|&p| {
            let e = euclid(p) - a;
            let dist = if len > 0.0 { d.perp_dot(e).abs() / len } else { e.length() };
            dist <= eps
        })
    }
    /// The halves at parameter 1/2 (de Casteljau on the homogeneous points).
    pub fn split(&self) -> (Piece, Piece) {
        let mut work = self.pts.clone();
        let n = work.len();
        let mut left = Vec::with_capacity(n);
        let mut right = vec![DVec3::ZERO; n];
        for level in 0..n {
            left.push(work[0]);
            right[n - 1 - level] = work[n - 1 - level];
            for i in 0..n - 1 - level {
                work[i] = 0.5 * (work[i] + work[i + 1]);
            }
        }
        (Piece::new(left), Piece::new(right))
    }
    /// The halves at parameter 1/2, each [`balanced`](Self::balanced).
    pub fn halves(&self) -> (Piece, Piece) {
        let (l, r) = self.split();
        (l.balanced(), r.balanced())
    }
    /// The same curve reparametrised so its end weights are about equal: homogeneous point `i`
    /// scaled by `c^i`, `c` the power of two nearest below `(w_0 / w_n)^(1/n)` (exact; the
    /// Euclidean control points do not change). Halving then halves the curve's geometry too:
    /// with a middle weight of 10⁹ beside end weights of 1, halving at 1/2 without it took ~30
    /// halvings to resolve the curve near its ends.
    pub fn balanced(mut self) -> Piece {
        let n = self.pts.len() as i64 - 1;
        let r = self.pts[0].z / self.pts[self.pts.len() - 1].z;
        // floor(log2 r) from the exponent bits of a normal r.
        let e = ((r.to_bits() >> 52) & 0x7ff) as i64 - 1023;
        let k = if n > 0 && r.is_normal() { e.div_euclid(n) } else { 0 };
        if k != 0 {
            let c = f64::from_bits(((k + 1023) as u64) << 52);
            let mut f = 1.0;
            for p in &mut self.pts {
                *p *= f;
                f *= c;
            }
        }
        self
    }
    /// The total absolute turning of the control polygon (radians): the curve turns no more
    /// (variation diminishing), so below π the piece cannot cross itself.
    pub fn polygon_turning(&self) -> f64 {
        if self.pts.len() <= 2 {
            return 0.0;
        }
        let pts: Vec<DVec2> = self.pts.iter().map(|&p| euclid(p)).collect();
        let dirs: Vec<DVec2> =
            pts.windows(2).map(|w| w[1] - w[0]).filter(|d| *d != DVec2::ZERO).collect();
        dirs.windows(2).map(|w| w[0].perp_dot(w[1]).atan2(w[0].dot(w[1])).abs()).sum()
    }
}

/// The curve over `[min, max]` as rational Bézier pieces, one per non-empty knot span, in order.
pub(crate) fn pieces(curve: &TrimCurve) -> Vec<Piece> {
    let kv = curve.knot_vector();
    let (k, p) = (kv.knots(), kv.degree());
    let ctrl = curve.control_points();
    let r = curve.range();
    let mut out = Vec::new();
    for s in p..kv.count() {
        let (a, b) = (k[s].max(r.min), k[s + 1].min(r.max));
        if !(a < b) {
            continue;
        }
        if p == 1 {
            // A line segment: the two points at a and b.
            let (c0, c1) = (ctrl[s - 1], ctrl[s]);
            let at = |t: f64| {
                let alpha = (t - k[s]) / (k[s + 1] - k[s]);
                c0 * (1.0 - alpha) + c1 * alpha
            };
            let pts = if a == k[s] && b == k[s + 1] { vec![c0, c1] } else { vec![at(a), at(b)] };
            out.push(Piece::new(pts));
            continue;
        }
        let pts = (0..=p)
            .map(|j| {
                // Blossom with p - j arguments a and j arguments b.
                let mut d: Vec<DVec3> = ctrl[s - p..=s].to_vec();
                for level in 1..=p {
                    let t = if level <= p - j { a } else { b };
                    for i in (level..=p).rev() {
                        let ki = s - p + i;
                        let alpha = (t - k[ki]) / (k[ki + p + 1 - level] - k[ki]);
                        d[i] = d[i - 1] * (1.0 - alpha) + d[i] * alpha;
                    }
                }
                d[p]
            })
            .collect();
        out.push(Piece::new(pts));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trim curve from its parts (`pts` as Euclidean (u, v) with weight w).
    fn curve(
        n: usize,
        order: usize,
        knot: &[f64],
        pts: &[(f64, f64, f64)],
        r: (f64, f64),
    ) -> TrimCurve {
        let kv = crate::model::KnotVector::from_declared(n, order, knot);
        let ctrl = pts.iter().map(|&(u, v, w)| DVec3::new(u * w, v * w, w)).collect();
        TrimCurve { knots: kv, ctrl, range: crate::model::Interval::new(r.0, r.1), edge: None }
    }

    /// A rational Bézier piece evaluated at `t` (de Casteljau), in (u, v).
    fn eval(p: &Piece, t: f64) -> DVec2 {
        let mut w = p.pts.clone();
        for level in 1..w.len() {
            for i in 0..w.len() - level {
                w[i] = w[i] * (1.0 - t) + w[i + 1] * t;
            }
        }
        euclid(w[0])
    }

    #[test]
    fn pieces_reproduce_the_curve() {
        // A non-uniform rational cubic with an interior double knot, used over part of its range.
        let knot = [0.0, 0.0, 0.0, 0.0, 0.3, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0];
        let pts = [
            (0.1, 0.1, 1.0),
            (0.5, 0.0, 2.0),
            (0.9, 0.2, 0.5),
            (0.8, 0.7, 1.5),
            (0.4, 0.9, 1.0),
            (0.2, 0.5, 3.0),
            (0.1, 0.2, 1.0),
        ];
        let c = curve(7, 4, &knot, &pts, (0.1, 0.9));
        let ps = pieces(&c);
        // Spans [0.1, 0.3], [0.3, 0.5], [0.5, 0.9].
        assert_eq!(ps.len(), 3);
        let spans = [(0.1, 0.3), (0.3, 0.5), (0.5, 0.9)];
        for (piece, (a, b)) in ps.iter().zip(spans) {
            for s in [0.0, 0.25, 0.5, 0.9, 1.0] {
                let want = c.point(a + (b - a) * s);
                let got = eval(piece, s);
                assert!(got.distance(want) < 1e-14, "{a}..{b} at {s}: {got} vs {want}");
            }
            // The curve lies in the box (convex hull of positive-weight points).
            for s in 0..=20 {
                let q = c.point(a + (b - a) * s as f64 / 20.0);
                assert!(q.cmpge(piece.lo - 1e-15).all() && q.cmple(piece.hi + 1e-15).all());
            }
        }
        // Halves reproduce the piece.
        let (l, r) = ps[1].split();
        for s in [0.0, 0.3, 1.0] {
            assert!(eval(&l, s).distance(eval(&ps[1], 0.5 * s)) < 1e-15);
            assert!(eval(&r, s).distance(eval(&ps[1], 0.5 + 0.5 * s)) < 1e-15);
        }
    }

    #[test]
    fn balancing_keeps_the_curve() {
        let p = Piece::new(vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(2.0, 6.0, 4.0),
            DVec3::new(8.0, 2.0, 8.0),
            DVec3::new(12.0, 0.0, 16.0),
        ]);
        let b = p.clone().balanced();
        // End weights 1 and 16: scaled by 2^-(4/3 rounded down) = 1/4 per point.
        assert_eq!((b.pts[0].z, b.pts[3].z), (1.0, 16.0 / 64.0));
        assert_eq!((b.lo, b.hi), (p.lo, p.hi));
        // The same point set: each balanced point lies on the original curve.
        for s in [0.1, 0.5, 0.9] {
            let q = eval(&b, s);
            let d = (0..=10_000).map(|k| eval(&p, k as f64 / 1e4).distance(q)).fold(1.0, f64::min);
            assert!(d < 1e-3, "{s}: {d}");
        }
    }

    #[test]
    fn flatness_and_turning() {
        let line = Piece::new(vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 2.0),
            DVec3::new(1.0, 1.0, 1.0),
        ]);
        assert!(line.is_flat(1e-15) && line.polygon_turning() == 0.0);
        let bend = Piece::new(vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 1.0, 1.0),
        ]);
        assert!(!bend.is_flat(0.1));
        assert!((bend.polygon_turning() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
