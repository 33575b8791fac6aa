use glam::DVec2;

use super::*;
use crate::Patch;

/// A flat unit-square bilinear patch with the given loops (each a closed polygon, one
/// degree-1 curve per loop).
pub(crate) fn square_patch(loops: &[(&[(f64, f64)], u8)]) -> Patch {
    let mut n = Vec::new();
    let mut order = Vec::new();
    let mut knot = Vec::new();
    let mut min = Vec::new();
    let mut max = Vec::new();
    let (mut u, mut v, mut w) = (Vec::new(), Vec::new(), Vec::new());
    let mut sense = Vec::new();
    for (pts, s) in loops {
        let m = pts.len() + 1;
        n.push(m);
        order.push(2);
        knot.push(0.0);
        for k in 0..m {
            knot.push(k as f64);
        }
        knot.push((m - 1) as f64);
        min.push(0.0);
        max.push((m - 1) as f64);
        for k in 0..m {
            let p = pts[k % pts.len()];
            u.push(p.0);
            v.push(p.1);
            w.push(1.0);
        }
        sense.push(*s);
    }
    let j = serde_json::json!({
        "nu": 2, "nv": 2, "uorder": 2, "vorder": 2,
        "uknot": [0, 0, 1, 1], "vknot": [0, 0, 1, 1],
        "P": [0,0,0, 1,0,0, 0,1,0, 1,1,0],
        "trimcurves.nloops": loops.len(),
        "trimcurves.ncurves": vec![1; loops.len()],
        "trimcurves.n": n, "trimcurves.order": order, "trimcurves.knot": knot,
        "trimcurves.min": min, "trimcurves.max": max,
        "trimcurves.u": u, "trimcurves.v": v, "trimcurves.w": w,
        "trimcurves.sense": sense,
    });
    Patch::from_value(&j).expect("valid test patch")
}

fn sq(c: (f64, f64), r: f64) -> Vec<(f64, f64)> {
    vec![(c.0 - r, c.1 - r), (c.0 + r, c.1 - r), (c.0 + r, c.1 + r), (c.0 - r, c.1 + r)]
}

fn p(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

#[test]
fn hole_island_and_depths() {
    let outer = sq((0.5, 0.5), 0.45);
    let hole = sq((0.5, 0.5), 0.3);
    let island = sq((0.5, 0.5), 0.1);
    let patch = square_patch(&[(&outer, 0), (&hole, 1), (&island, 0)]);
    let r = TrimRegion::new(&patch, 1e-3);
    assert_eq!(r.loops().iter().map(|l| l.depth).collect::<Vec<_>>(), vec![0, 1, 2]);
    assert!(!r.contains(p(0.02, 0.02))); // outside the outer sense-0 loop
    assert!(r.contains(p(0.1, 0.5))); // between outer and hole
    assert!(!r.contains(p(0.25, 0.5))); // in the hole
    assert!(r.contains(p(0.5, 0.5))); // on the island
    assert!(!r.is_empty());
}

#[test]
fn direction_does_not_matter() {
    let mut a = sq((0.5, 0.5), 0.2);
    let patch = square_patch(&[(&a, 1)]);
    a.reverse();
    let rev = square_patch(&[(&a, 1)]);
    let (r1, r2) = (TrimRegion::new(&patch, 1e-3), TrimRegion::new(&rev, 1e-3));
    for i in 0..50 {
        for j in 0..50 {
            let q = p(i as f64 / 49.0, j as f64 / 49.0 + 1e-9);
            assert_eq!(r1.contains(q), r2.contains(q));
        }
    }
    assert!(!r1.contains(p(0.5, 0.5)) && r1.contains(p(0.1, 0.1)));
}

#[test]
fn crossing_holes_same_depth_removal_wins() {
    let a = sq((0.4, 0.5), 0.2);
    let b = sq((0.6, 0.5), 0.2);
    let patch = square_patch(&[(&a, 1), (&b, 0)]);
    let r = TrimRegion::new(&patch, 1e-3);
    assert_eq!(r.loops()[0].depth, 0);
    assert_eq!(r.loops()[1].depth, 0);
    assert!(!r.contains(p(0.5, 0.5))); // in both: removal wins
    assert!(r.contains(p(0.75, 0.5))); // only in the sense-0 loop
    assert!(!r.contains(p(0.25, 0.5))); // only in the hole
    assert!(!r.contains(p(0.05, 0.05))); // in none, but a depth-0 loop has sense 0
}

/// A sense-0 triangle 1e-11 wide in u (under the merge distance, 1e-10 of the range) that
/// starts inside a hole and crosses out of it: it is thin (no point inside it, no constraint), but it
/// keeps its D6 depth 0, so points in no loop stay removed and the hole stays a hole. (Collapsing
/// it to its first point, inside the hole, would have given it depth 1 and kept everything
/// outside the hole.)
#[test]
fn loop_thinner_than_the_merge_distance_keeps_its_depth() {
    let hole = sq((0.5, 0.5), 0.3);
    let w = 1e-11;
    let slit = [(0.5, 0.5), (0.5, 0.05), (0.5 + w, 0.06)];
    let patch = square_patch(&[(&hole, 1), (&slit, 0)]);
    let r = TrimRegion::new(&patch, 1e-3);
    assert_eq!(
        r.loops().iter().map(|l| (l.depth, l.thin)).collect::<Vec<_>>(),
        [(0, false), (0, true)]
    );
    assert_eq!(r.loops()[1].points.len(), 3); // a real sliver, not merged to a segment
    assert!(!r.contains(p(0.05, 0.05))); // in no loop: a depth-0 loop has sense 0
    assert!(!r.contains(p(0.5 + 0.5 * w, 0.1))); // inside the sliver: no area at this resolution
    assert!(!r.contains(p(0.5, 0.5)) && r.is_empty());
    // The same sliver as a hole in a kept square changes nothing outside it.
    let outer = sq((0.5, 0.5), 0.45);
    let r = TrimRegion::new(&square_patch(&[(&outer, 0), (&slit, 1)]), 1e-3);
    assert!(r.contains(p(0.5 + 0.5 * w, 0.1)) && r.contains(p(0.3, 0.3)));
    assert!(!r.contains(p(0.02, 0.02)));
}

#[test]
fn lone_keep_loop_outside_range_leaves_nothing() {
    let out = sq((3.0, 3.0), 0.5);
    let patch_err = Patch::from_value(&serde_json::json!({"nu": 2})); // sanity: invalid input errors
    assert!(patch_err.is_err());
    let patch = square_patch(&[(&out, 0)]);
    let r = TrimRegion::new(&patch, 1e-3);
    assert!(r.is_empty());
    assert!(patch
        .warnings()
        .iter()
        .any(|w| matches!(w.kind, crate::WarningKind::LoopOutsideRange { lp: 0 })));
    assert_eq!(
        crate::tessellate::region_warnings(&patch)[0].kind,
        crate::WarningKind::EmptyKeptRegion
    );
    let hole_out = TrimRegion::new(&square_patch(&[(&out, 1)]), 1e-3);
    assert!(!hole_out.is_empty());
}

#[test]
fn self_crossing_loop_is_a_validation_error() {
    let bowtie = [(0.2, 0.2), (0.8, 0.8), (0.8, 0.2), (0.2, 0.8)];
    let j = {
        let mut knot = vec![0.0];
        knot.extend((0..5).map(|k| k as f64));
        knot.push(4.0);
        serde_json::json!({
            "nu": 2, "nv": 2, "uorder": 2, "vorder": 2,
            "uknot": [0, 0, 1, 1], "vknot": [0, 0, 1, 1],
            "P": [0,0,0, 1,0,0, 0,1,0, 1,1,0],
            "trimcurves.nloops": 1, "trimcurves.ncurves": [1], "trimcurves.n": [5],
            "trimcurves.order": [2], "trimcurves.knot": knot, "trimcurves.min": [0], "trimcurves.max": [4],
            "trimcurves.u": bowtie.iter().chain(&bowtie[..1]).map(|p| p.0).collect::<Vec<_>>(),
            "trimcurves.v": bowtie.iter().chain(&bowtie[..1]).map(|p| p.1).collect::<Vec<_>>(),
            "trimcurves.w": [1, 1, 1, 1, 1], "trimcurves.sense": [0],
        })
    };
    let err = Patch::from_value(&j).unwrap_err();
    let crate::Error::Invalid(report) = err else { panic!("expected a validation error") };
    assert!(report.errors.iter().any(|e| e.attribute == "trimcurves"
        && matches!(e.kind, crate::ValidationErrorKind::SelfIntersection { lp: 0, at } if (at.0 - 0.5).abs() < 1e-9 && (at.1 - 0.5).abs() < 1e-9)));
}

#[test]
fn banded_point_test_matches_the_plain_one() {
    // A star polygon with many points (so it gets bands).
    let n = 97;
    let star: Vec<DVec2> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = if k % 2 == 0 { 0.4 } else { 0.15 };
            DVec2::new(0.5 + r * a.cos(), 0.5 + r * a.sin())
        })
        .collect();
    assert_banded_test_matches(&star);
    // A comb whose horizontal teeth and sides have many points (listed apart from the bands).
    let mut comb = Vec::new();
    for t in 0..6 {
        let (y0, y1) = (0.1 + 0.13 * t as f64, 0.15 + 0.13 * t as f64);
        comb.extend((0..=20).map(|k| DVec2::new(0.2 + 0.03 * k as f64, y0)));
        comb.extend((0..=20).rev().map(|k| DVec2::new(0.2 + 0.03 * k as f64, y1)));
    }
    comb.extend((0..=40).map(|k| DVec2::new(0.2 - 0.1 * k as f64 / 40.0, 0.9)));
    comb.push(DVec2::new(0.1, 0.1));
    assert_banded_test_matches(&comb);
}

/// Probes the banded point test of a loop through `pts` at random points, at its vertices, on
/// its edges and on band borders: it must agree exactly with the plain one.
fn assert_banded_test_matches(pts: &[DVec2]) {
    let n = pts.len();
    let (mut min, mut max) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for &p in pts {
        min = min.min(p);
        max = max.max(p);
    }
    let bands = region::Bands::new(pts, min, max);
    assert_ne!(bands, region::Bands::default());
    bands.check(pts).unwrap();
    let lp = FlatLoop {
        points: pts.to_vec(),
        params: Vec::new(),
        positions: Vec::new(),
        sense: Sense::KeepOutside,
        depth: 0,
        index: 0,
        min,
        max,
        thin: false,
        bands,
    };
    let mut probes: Vec<DVec2> = pts.to_vec();
    probes.extend(pts.windows(2).map(|w| w[0].lerp(w[1], 0.5)));
    probes.extend(pts.iter().map(|p| DVec2::new(p.x + 1e-3, p.y)));
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..4000 {
        probes.push(DVec2::new(rnd(), rnd()));
    }
    let count = n / 2;
    for k in 0..=count {
        let y = min.y + (max.y - min.y) * k as f64 / count as f64;
        probes.push(DVec2::new(0.5, y));
        probes.push(DVec2::new(rnd(), y));
    }
    for p in probes {
        let inside = p.cmpge(min).all() && p.cmple(max).all();
        let plain = if inside { region::side_of(pts, p) } else { region::Side::Outside };
        assert_eq!(lp.side(p), plain, "at {p:?}");
    }
}

#[test]
fn inserted_loop_points_keep_the_band_index_and_the_point_test_exact() {
    // A 40-gon hole (degree-1 loop: enough points for bands). Points pushed out of its edges are
    // inserted as refinement's boundary splits do, the last one beyond the loop's y-range (the
    // bands are rebuilt then); after each, the band index is checked and the point test agrees
    // with the plain one.
    let n = 40;
    let poly: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            (0.5 + 0.3 * a.cos(), 0.5 + 0.3 * a.sin())
        })
        .collect();
    let patch = square_patch(&[(&poly, 1)]);
    let mut r = TrimRegion::new(&patch, 1e-3);
    let before = r.loops()[0].points.len();
    assert!(before >= 16, "the loop has bands");
    let probes: Vec<DVec2> =
        (0..60).flat_map(|i| (0..60).map(move |j| p(i as f64 / 59.0, j as f64 / 59.0))).collect();
    let top = r.loops()[0].max.y;
    for k in [3usize, 17, 31, 0, 9, 42, usize::MAX] {
        let pts = &r.loops()[0].points;
        let k = if k == usize::MAX { pts.len() - 1 } else { k }; // the closing segment
        let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
        let m = 0.5 * (a + b);
        let push = if k == 9 { 0.05 } else { 0.01 };
        let out = m + (m - p(0.5, 0.5)).normalize() * push;
        let param = CurveParam { curve: 0, t: k as f64 + 0.5 };
        assert!(r.insert_loop_point(0, a, b, out, param, glam::DVec3::new(out.x, out.y, 0.0)));
        let l = &r.loops()[0];
        assert_ne!(l.bands, region::Bands::default());
        l.bands
            .check(&l.points)
            .unwrap_or_else(|e| panic!("after inserting near segment {k}: {e}"));
        for &q in &probes {
            let plain = region::side_of(&l.points, q) != region::Side::Outside;
            assert_eq!(l.contains(q), plain, "after inserting near segment {k}, at {q:?}");
        }
        assert!(
            !r.contains(out) && !r.contains(p(0.5, 0.5)),
            "on the loop and inside the hole: removed"
        );
    }
    // Not a segment of the loop: nothing changes.
    assert!(!r.insert_loop_point(
        0,
        p(0.0, 0.0),
        p(1.0, 1.0),
        p(0.5, 0.5),
        CurveParam { curve: 0, t: 0.0 },
        glam::DVec3::ZERO
    ));
    let l = &r.loops()[0];
    assert_eq!(l.points.len(), before + 7);
    assert!(l.max.y > top, "one point went beyond the old y-range");
    // A fresh index over the final points gives the same answers.
    let fresh = region::Bands::new(&l.points, l.min, l.max);
    fresh.check(&l.points).expect("fresh bands");
}

#[test]
fn knot_lines_merge_knots_next_to_the_range_ends_and_each_other() {
    use crate::model::{Interval, KnotVector};
    // Quadratic (creases: multiplicity >= 2), range [-7e-16, 1 + 3 ulps].
    let r = Interval { min: -7e-16, max: 1.0 + 6.6e-16 };
    let e = 1e-15;
    let knots = [-4e-8, -4e-8, -4e-8, 6e-16, 6e-16, 0.3, 0.5, 0.5 + e, 0.7, 0.7, 1.0 - e, 1.0 - e];
    let knots: Vec<f64> = knots.into_iter().chain([1.0 + 4e-8; 3]).collect();
    let kv = KnotVector::from_declared(knots.len() - 3, 3, &knots);
    let (lines, creases) = snap::knot_lines(&kv, r);
    // 6e-16 and 1 - 1e-15 are the range ends; 0.5 and 0.5 + 1e-15 are one line, a crease
    // (multiplicities 1 + 1), at the first of the two.
    assert_eq!(lines, vec![0.3, 0.5, 0.7]);
    assert_eq!(creases, vec![0.5, 0.7]);
    assert_eq!(snap::crease_knots(&kv, r), creases);
}
