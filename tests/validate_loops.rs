//! The loop rules that need the curves' geometry, decided on the exact rational curves (no
//! flattening to a tolerance): a loop crossing itself is an error, a loop entirely outside the
//! active range a warning. Cases a flattened polyline gets wrong either way (a near miss closer
//! than any flattening tolerance, a crossing hidden inside one curved piece, a control polygon
//! that reaches into the range while the curve does not), joints and gaps that must not count,
//! and a loop of 10^5 segments (fast: the sweep is not quadratic).

mod validate_support;

use nurbs_patch::{Report, ValidationErrorKind as K, WarningKind};
use serde_json::{json, Value};
use validate_support::{check, plain};

/// One trim curve: order, knots, homogeneous control points `(u·w, v·w, w)` given as Euclidean
/// `(u, v)` with weight `w`, and its `[min, max]`.
struct Curve {
    order: usize,
    knot: Vec<f64>,
    pts: Vec<(f64, f64, f64)>,
    range: (f64, f64),
}

/// A clamped polyline through `pts` (order 2).
fn polyline(pts: &[(f64, f64)]) -> Curve {
    let n = pts.len();
    let mut knot = vec![0.0];
    knot.extend((0..n).map(|i| i as f64));
    knot.push((n - 1) as f64);
    Curve {
        order: 2,
        knot,
        pts: pts.iter().map(|&(u, v)| (u, v, 1.0)).collect(),
        range: (0.0, (n - 1) as f64),
    }
}

/// One Bézier piece (clamped, no interior knots) through `pts` with weights.
fn bezier(pts: &[(f64, f64, f64)]) -> Curve {
    let n = pts.len();
    let mut knot = vec![0.0; n];
    knot.extend(vec![1.0; n]);
    Curve { order: n, knot, pts: pts.to_vec(), range: (0.0, 1.0) }
}

/// A circle of four rational quadratic quarter arcs (exact), centre `c`, radius `r`.
fn circle(c: (f64, f64), r: f64) -> Vec<Curve> {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let p = |a: f64, b: f64| (c.0 + r * a, c.1 + r * b);
    let corners = [
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (-1.0, 1.0),
        (-1.0, 0.0),
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
    ];
    (0..4)
        .map(|k| {
            let (a, m, b) = (corners[2 * k], corners[2 * k + 1], corners[(2 * k + 2) % 8]);
            let (a, m, b) = (p(a.0, a.1), p(m.0, m.1), p(b.0, b.1));
            bezier(&[(a.0, a.1, 1.0), (m.0, m.1, w), (b.0, b.1, 1.0)])
        })
        .collect()
}

/// `plain()` trimmed by `loops` (each a list of curves and a sense).
fn trimmed(loops: &[(Vec<Curve>, u8)]) -> Value {
    let mut v = plain();
    let (mut ncurves, mut n, mut order) = (vec![], vec![], vec![]);
    let (mut knot, mut min, mut max): (Vec<f64>, Vec<f64>, Vec<f64>) = (vec![], vec![], vec![]);
    let (mut u, mut vv, mut w, mut sense) = (vec![], vec![], vec![], vec![]);
    for (curves, s) in loops {
        ncurves.push(curves.len());
        sense.push(*s);
        for c in curves {
            n.push(c.pts.len());
            order.push(c.order);
            knot.extend(c.knot.iter().copied());
            min.push(c.range.0);
            max.push(c.range.1);
            for &(pu, pv, pw) in &c.pts {
                u.push(pu * pw);
                vv.push(pv * pw);
                w.push(pw);
            }
        }
    }
    let o = v.as_object_mut().unwrap();
    o.insert("trimcurves.nloops".into(), json!(loops.len()));
    for (k, a) in [
        ("ncurves", json!(ncurves)),
        ("n", json!(n)),
        ("order", json!(order)),
        ("knot", json!(knot)),
        ("min", json!(min)),
        ("max", json!(max)),
        ("u", json!(u)),
        ("v", json!(vv)),
        ("w", json!(w)),
        ("sense", json!(sense)),
    ] {
        o.insert(format!("trimcurves.{k}"), a);
    }
    v
}

fn crossing(r: &Report) -> Option<(usize, (f64, f64))> {
    r.errors.iter().find_map(|e| match e.kind {
        K::SelfIntersection { lp, at } => Some((lp, at)),
        _ => None,
    })
}

fn outside(r: &Report) -> Vec<usize> {
    r.warnings
        .iter()
        .filter_map(|w| match w.kind {
            WarningKind::LoopOutsideRange { lp } => Some(lp),
            _ => None,
        })
        .collect()
}

#[test]
fn exact_circles_and_squares_are_simple() {
    let r = check(&trimmed(&[
        (circle((0.5, 0.5), 0.3), 0),
        (vec![polyline(&[(0.4, 0.4), (0.6, 0.4), (0.6, 0.6), (0.4, 0.6), (0.4, 0.4)])], 1),
    ]));
    assert!(r.is_valid(), "{r}");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

#[test]
fn a_bowtie_crosses_itself_where_its_diagonals_meet() {
    let r = check(&trimmed(&[(
        vec![polyline(&[(0.2, 0.2), (0.8, 0.8), (0.8, 0.2), (0.2, 0.8), (0.2, 0.2)])],
        0,
    )]));
    let (lp, at) = crossing(&r).expect("a crossing");
    assert_eq!(lp, 0);
    assert!((at.0 - 0.5).abs() < 1e-12 && (at.1 - 0.5).abs() < 1e-12, "{at:?}");
    assert_eq!(r.errors.len(), 1);
}

#[test]
fn a_crossing_inside_one_curved_piece_is_found() {
    // A cubic whose control polygon folds over: the curve makes a small loop (it crosses itself
    // near (0.5, 0.42)); closed by a straight line back to its start.
    let knot = vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let cubic = Curve {
        order: 4,
        knot,
        pts: vec![(0.2, 0.3, 1.0), (1.1, 0.7, 1.0), (-0.1, 0.7, 1.0), (0.8, 0.3, 1.0)],
        range: (0.0, 1.0),
    };
    let back = polyline(&[(0.8, 0.3), (0.5, 0.1), (0.2, 0.3)]);
    let r = check(&trimmed(&[(vec![cubic, back], 0)]));
    let (_, at) = crossing(&r).expect("the cubic's own loop");
    // The cubic is symmetric about u = 0.5: its double point is on that line.
    assert!((at.0 - 0.5).abs() < 1e-9, "{at:?}");
    // The same cubic unfolded is simple.
    let knot = vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let cubic = Curve {
        order: 4,
        knot,
        pts: vec![(0.2, 0.3, 1.0), (0.3, 0.7, 1.0), (0.7, 0.7, 1.0), (0.8, 0.3, 1.0)],
        range: (0.0, 1.0),
    };
    assert!(check(&trimmed(&[(vec![cubic, polyline(&[(0.8, 0.3), (0.5, 0.1), (0.2, 0.3)])], 0)]))
        .is_valid());
}

#[test]
fn a_near_miss_closer_than_any_flattening_is_not_a_crossing() {
    // An arc with its apex at (0.5, 0.55), and a polyline whose V dips to within `gap` above the
    // apex (a flattening to 1e-3 of the size would make them cross); a V 1e-9 lower crosses it.
    for (gap, crosses) in [(1e-9, false), (-1e-9, true)] {
        let arc = bezier(&[(0.2, 0.2, 1.0), (0.5, 0.9, 1.0), (0.8, 0.2, 1.0)]);
        let v = polyline(&[(0.8, 0.2), (0.8, 0.7), (0.5, 0.55 + gap), (0.2, 0.7), (0.2, 0.2)]);
        let r = check(&trimmed(&[(vec![arc, v], 0)]));
        assert_eq!(crossing(&r).is_some(), crosses, "gap {gap}: {r}");
        if crosses {
            let (_, at) = crossing(&r).unwrap();
            assert!((at.0 - 0.5).abs() < 1e-4 && (at.1 - 0.55).abs() < 1e-6, "{at:?}");
        }
    }
}

#[test]
fn doubling_back_is_a_crossing_but_a_joint_is_not() {
    // A polyline that runs back along itself (a slit).
    let r = check(&trimmed(&[(
        vec![polyline(&[(0.2, 0.2), (0.8, 0.2), (0.5, 0.2), (0.5, 0.8), (0.2, 0.2)])],
        0,
    )]));
    assert!(crossing(&r).is_some(), "{r}");
    // Only neighbours overlap: three segments there and back along one line, and one quadratic
    // that runs out along a line and back (a cusp), closed by a line.
    let there_and_back = polyline(&[(0.2, 0.2), (0.8, 0.2), (0.5, 0.2), (0.2, 0.2)]);
    assert!(crossing(&check(&trimmed(&[(vec![there_and_back], 0)]))).is_some());
    let cusp = bezier(&[(0.2, 0.2, 1.0), (0.8, 0.2, 1.0), (0.5, 0.2, 1.0)]);
    let r = check(&trimmed(&[(vec![cusp, polyline(&[(0.5, 0.2), (0.3, 0.7), (0.2, 0.2)])], 0)]));
    assert!(crossing(&r).is_some(), "{r}");
    // Curves meeting with a gap below the closure tolerance (1e-6 of the diagonal) at a sharp
    // corner: no crossing.
    let g = 3e-7;
    let loop_ = vec![
        polyline(&[(0.2, 0.2), (0.8, 0.2)]),
        polyline(&[(0.8 + g, 0.2 - g), (0.8, 0.8)]),
        polyline(&[(0.8, 0.8 + g), (0.2, 0.2 + g)]),
    ];
    let r = check(&trimmed(&[(loop_, 0)]));
    assert!(r.is_valid(), "{r}");
}

#[test]
fn outside_the_range_is_decided_on_the_curve_not_its_control_polygon() {
    // A lens right of the range (u in [0, 1]) whose arcs' control points reach into it: outside.
    let lens = vec![
        bezier(&[(1.2, 0.2, 1.0), (0.9, 0.5, 1.0), (1.2, 0.8, 1.0)]),
        polyline(&[(1.2, 0.8), (1.4, 0.5), (1.2, 0.2)]),
    ];
    let r = check(&trimmed(&[(lens, 1)]));
    assert!(r.is_valid(), "{r}");
    assert_eq!(outside(&r), [0]);
    // Pulled 0.2 further left the arc enters the range (its apex is at u = 1.05 - 0.15 = 0.9).
    let lens = vec![
        bezier(&[(1.0, 0.2, 1.0), (0.8, 0.5, 1.0), (1.0, 0.8, 1.0)]),
        polyline(&[(1.0, 0.8), (1.2, 0.5), (1.0, 0.2)]),
    ];
    assert!(outside(&check(&trimmed(&[(lens, 1)]))).is_empty());
    // A circle around the whole range is not outside it; one beside it is.
    let r = check(&trimmed(&[(circle((0.5, 0.5), 2.0), 0), (circle((3.0, 3.0), 0.5), 1)]));
    assert_eq!(outside(&r), [1], "{:?}", r.warnings);
}

/// Validation only (the full report adds the kept region's warnings, which flatten and
/// triangulate).
fn pure(v: &Value) -> Report {
    let (raw, errors) = nurbs_patch::json::raw_from_value(v).unwrap();
    nurbs_patch::validate::validate_raw(raw, errors)
        .map_or_else(|r| r, |p| Report { errors: Vec::new(), warnings: p.warnings().to_vec() })
}

#[test]
fn loops_of_many_segments_are_checked_quickly() {
    let n = 100_000;
    // A wavy circle (short segments, as sampled CAD data), and a comb of 2,000 long teeth (all
    // boxes overlap in u: a sweep along u alone would compare every pair).
    let wavy: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let a = (k % n) as f64 / n as f64 * std::f64::consts::TAU;
            let r = 0.4 + 0.01 * (200.0 * a).sin();
            (0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    let teeth = 2000;
    let mut comb = vec![(0.1, 0.1)];
    for k in 0..teeth {
        let y = 0.1 + 0.8 * (k as f64 + 0.5) / teeth as f64;
        let h = 0.2 / teeth as f64;
        comb.extend([(0.9, y - h), (0.9, y + h), (0.2, y + h), (0.2, y + 2.0 * h)]);
    }
    comb.extend([(0.1, 0.9), (0.1, 0.1)]);
    let t = std::time::Instant::now();
    // One vertex pushed across the loop (to `out`) makes it cross itself.
    for (shape, out) in [(&wavy, (0.95, 0.5)), (&comb, (0.05, 0.5))] {
        let r = pure(&trimmed(&[(vec![polyline(shape)], 0)]));
        assert!(r.is_valid(), "{r}");
        let mut bad = shape.clone();
        let m = bad.len() / 2;
        bad[m] = out;
        let r = pure(&trimmed(&[(vec![polyline(&bad)], 0)]));
        assert!(crossing(&r).is_some(), "{r}");
    }
    // Debug build on a loaded machine: generous. Validation that flattened and triangulated took
    // 9.8 s for 10^6 points in release.
    assert!(t.elapsed().as_secs_f64() < 30.0, "{:?}", t.elapsed());
}

/// Six segments running back and forth along one line: every piece's box has the same centre,
/// so the bounding-box hierarchy's split put all six on one side and recursed on the same six
/// without end, a stack overflow (the campaign of 2026-12-22: eval_grid's log counts 37 job
/// crashes, SIGSEGV, exit 139, with no artifact written, as a stack overflow does under
/// libFuzzer; this loop reproduces one). A split now leaves at least one piece on each side.
#[test]
fn a_loop_back_and_forth_along_a_line_crosses_itself() {
    let (a, b) = ((0.2, 0.5), (0.8, 0.5));
    let r = check(&trimmed(&[(vec![polyline(&[a, b, a, b, a, b, a])], 0)]));
    let (lp, _) = crossing(&r).expect("a crossing");
    assert_eq!(lp, 0, "{r}");
}
