//! The grid kernels of [`super::kernels`] written with WebAssembly simd128 intrinsics (used when
//! the module is built with `-C target-feature=+simd128`, as the npm package is).
//!
//! Why: the package is built at opt-level "s" for its size budget, and at that level LLVM neither
//! unrolls nor vectorises the portable kernels; they kept their accumulators in memory and ran
//! about 5x slower than natively. Here each point's homogeneous sums are two `f64x2` registers
//! (`x, y` and `z, w`), each basis value is splatted once, and the control points of the run are
//! preloaded as vector pairs, which needs no unrolling or vectoriser to be fast.
//!
//! The arithmetic is the same as the portable kernels' (the same products summed in the same
//! order, no fused multiply-add), so results are bit-identical to them.

use core::arch::wasm32::{f64x2, f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, v128};

use super::kernels::{self, Sink3};
use super::Table;

/// Runs `$body` for `$k` in `0..$o` (`$o` at most 8), unrolled by hand: opt-level "s" does not
/// unroll loops, and the rolled loop kept the control points in memory.
macro_rules! unrolled {
    ($o:expr, $k:ident => $body:block) => {
        unrolled!(@ $o, $k, $body, 0 1 2 3 4 5 6 7)
    };
    (@ $o:expr, $k:ident, $body:block, $($n:literal)*) => {
        $({
            let $k: usize = $n;
            if $k < $o $body
        })*
    };
}

/// A homogeneous control point as two vectors: `(x, y)` and `(z, w)`.
#[inline(always)]
fn pair(p: [f64; 4]) -> [v128; 2] {
    [f64x2(p[0], p[1]), f64x2(p[2], p[3])]
}

/// `acc + b * p`, lane-wise, for both halves.
#[inline(always)]
fn mul_add(acc: &mut [v128; 2], b: v128, p: &[v128; 2]) {
    acc[0] = f64x2_add(acc[0], f64x2_mul(b, p[0]));
    acc[1] = f64x2_add(acc[1], f64x2_mul(b, p[1]));
}

#[inline(always)]
fn lanes(a: &[v128; 2]) -> [f64; 4] {
    [
        f64x2_extract_lane::<0>(a[0]),
        f64x2_extract_lane::<1>(a[0]),
        f64x2_extract_lane::<0>(a[1]),
        f64x2_extract_lane::<1>(a[1]),
    ]
}

/// The run's `O` control points of `row`, as vector pairs.
#[inline(always)]
fn preload<const O: usize>(row: &[[f64; 4]], ctrl: usize) -> Option<[[v128; 2]; O]> {
    let p = row.get(ctrl..ctrl + O)?;
    let mut out = [[f64x2_splat(0.0); 2]; O];
    unrolled!(O, k => {
        out[k] = pair(p[k]);
    });
    Some(out)
}

/// Positions of one row (as [`super::kernels::positions`]).
#[inline(always)]
pub(super) fn positions<const O: usize, const R: bool, S: Sink3 + ?Sized>(
    row: &[[f64; 4]],
    t: &Table,
    out: &mut S,
) {
    for run in &t.runs {
        let len = run.end - run.begin;
        let Some(p) = preload::<O>(row, run.ctrl) else {
            continue;
        };
        let Some(vals) = t.val_pt.get(O * run.begin..O * run.end) else {
            continue;
        };
        let o = out.sub(run.begin, len);
        for (i, b) in vals.chunks_exact(O).enumerate() {
            let mut a = [f64x2_splat(0.0); 2];
            unrolled!(O, k => {
                mul_add(&mut a, f64x2_splat(b[k]), &p[k]);
            });
            let [x, y, z, w] = lanes(&a);
            if R {
                let inv = 1.0 / w;
                o.set(i, x * inv, y * inv, z * inv);
            } else {
                o.set(i, x, y, z);
            }
        }
    }
}

/// Points and unit normals of one row (as [`super::kernels::normals`]).
#[inline(always)]
pub(super) fn normals<const O: usize, const R: bool, S: Sink3 + ?Sized>(
    row: &[[f64; 4]],
    drow: &[[f64; 4]],
    t: &Table,
    pts: &mut S,
    nrm: &mut S,
    deg: &mut [f64],
) {
    for run in &t.runs {
        let len = run.end - run.begin;
        let (Some(p), Some(q)) = (preload::<O>(row, run.ctrl), preload::<O>(drow, run.ctrl)) else {
            continue;
        };
        let (Some(vals), Some(ders), Some(h2), Some(dg)) = (
            t.val_pt.get(O * run.begin..O * run.end),
            t.der_pt.get(O * run.begin..O * run.end),
            t.h2.get(run.begin..run.end),
            deg.get_mut(run.begin..run.end),
        ) else {
            continue;
        };
        let (po, no) = (pts.sub(run.begin, len), nrm.sub(run.begin, len));
        let per_point = vals.chunks_exact(O).zip(ders.chunks_exact(O)).zip(h2.iter().zip(dg.iter_mut()));
        for (i, ((b, d), (&h2, dg))) in per_point.enumerate() {
            let (mut a, mut au, mut av) = ([f64x2_splat(0.0); 2], [f64x2_splat(0.0); 2], [f64x2_splat(0.0); 2]);
            unrolled!(O, k => {
                let (bk, dk) = (f64x2_splat(b[k]), f64x2_splat(d[k]));
                mul_add(&mut a, bk, &p[k]);
                mul_add(&mut au, dk, &p[k]);
                mul_add(&mut av, bk, &q[k]);
            });
            let (s, c) = kernels::finish::<R>(lanes(&a), lanes(&au), lanes(&av));
            let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            let r = 1.0 / c2.sqrt();
            po.set(i, s[0], s[1], s[2]);
            no.set(i, c[0] * r, c[1] * r, c[2] * r);
            *dg = c2 * h2;
        }
    }
}

/// Most control points per run the runtime-order kernels preload; higher orders use the
/// portable kernels.
const MAX_DYN: usize = 8;

/// The run's control points of `row` for a runtime `order` (at most [`MAX_DYN`]).
#[inline(always)]
fn preload_dyn(row: &[[f64; 4]], ctrl: usize, order: usize) -> Option<[[v128; 2]; MAX_DYN]> {
    let p = row.get(ctrl..ctrl + order)?;
    let mut out = [[f64x2_splat(0.0); 2]; MAX_DYN];
    for (o, &q) in out.iter_mut().zip(p) {
        *o = pair(q);
    }
    Some(out)
}

/// [`positions`] for a runtime order (a rolled loop; orders 5 to 8 in WebAssembly, the portable
/// kernel above).
pub(super) fn positions_dyn<const R: bool, S: Sink3 + ?Sized>(row: &[[f64; 4]], t: &Table, out: &mut S) {
    let o_ = t.order;
    if o_ > MAX_DYN {
        return kernels::positions_dyn::<R, S>(row, t, out);
    }
    for run in &t.runs {
        let len = run.end - run.begin;
        let (Some(p), Some(vals)) = (preload_dyn(row, run.ctrl, o_), t.val_pt.get(o_ * run.begin..o_ * run.end)) else {
            continue;
        };
        let o = out.sub(run.begin, len);
        for (i, b) in vals.chunks_exact(o_).enumerate() {
            let mut a = [f64x2_splat(0.0); 2];
            for (&b, p) in b.iter().zip(&p) {
                mul_add(&mut a, f64x2_splat(b), p);
            }
            let [x, y, z, w] = lanes(&a);
            let inv = if R { 1.0 / w } else { 1.0 };
            o.set(i, x * inv, y * inv, z * inv);
        }
    }
}

/// [`normals`] for a runtime order (as [`positions_dyn`]).
pub(super) fn normals_dyn<const R: bool, S: Sink3 + ?Sized>(
    row: &[[f64; 4]],
    drow: &[[f64; 4]],
    t: &Table,
    pts: &mut S,
    nrm: &mut S,
    deg: &mut [f64],
) {
    let o_ = t.order;
    if o_ > MAX_DYN {
        return kernels::normals_dyn::<R, S>(row, drow, t, pts, nrm, deg);
    }
    for run in &t.runs {
        let len = run.end - run.begin;
        let (Some(p), Some(q)) = (preload_dyn(row, run.ctrl, o_), preload_dyn(drow, run.ctrl, o_)) else {
            continue;
        };
        let (Some(vals), Some(ders), Some(h2), Some(dg)) = (
            t.val_pt.get(o_ * run.begin..o_ * run.end),
            t.der_pt.get(o_ * run.begin..o_ * run.end),
            t.h2.get(run.begin..run.end),
            deg.get_mut(run.begin..run.end),
        ) else {
            continue;
        };
        let (po, no) = (pts.sub(run.begin, len), nrm.sub(run.begin, len));
        let per_point = vals.chunks_exact(o_).zip(ders.chunks_exact(o_)).zip(h2.iter().zip(dg.iter_mut()));
        for (i, ((b, d), (&h2, dg))) in per_point.enumerate() {
            let (mut a, mut au, mut av) = ([f64x2_splat(0.0); 2], [f64x2_splat(0.0); 2], [f64x2_splat(0.0); 2]);
            for (((&b, &d), p), q) in b.iter().zip(d).zip(&p).zip(&q) {
                let (bk, dk) = (f64x2_splat(b), f64x2_splat(d));
                mul_add(&mut a, bk, p);
                mul_add(&mut au, dk, p);
                mul_add(&mut av, bk, q);
            }
            let (s, c) = kernels::finish::<R>(lanes(&a), lanes(&au), lanes(&av));
            let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            let r = 1.0 / c2.sqrt();
            po.set(i, s[0], s[1], s[2]);
            no.set(i, c[0] * r, c[1] * r, c[2] * r);
            *dg = c2 * h2;
        }
    }
}
