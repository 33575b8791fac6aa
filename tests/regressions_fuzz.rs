//! Finds of the fuzz targets and the property test (issue #18), one test per find, named for
//! what it is. Each replays `tests/fixtures/regressions/<name>.json` (the decoded patch and
//! options, readable) through the same check as its target (`tests/fuzz_support/check.rs`).
//!
//! Fixture form: `{"target": "tessellate" | "diagram" | "eval_grid" | "js_reader", "patch": {..},
//! "options": {..}}` with, per target, `options` = `{tolerance, max_edge, min_angle,
//! max_triangles}` (tolerance and max edge as fractions of the control points' diagonal, as the
//! generator makes them), `{width, height, margin, font_size, stretch, tolerance, mesh,
//! control_points, knots, text, draw_invalid}`, `{us, vs}`, or none (`patch` is the value read).

mod fuzz_support;

use fuzz_support::check::{self, Outcome};
use fuzz_support::gen::GenOptions;
use nurbs_patch::diagram::{Aspect, DiagramOptions, Layers};
use serde_json::Value;

fn num(o: &Value, k: &str) -> Option<f64> {
    o.get(k).and_then(Value::as_f64)
}

fn flag(o: &Value, k: &str) -> bool {
    o.get(k).and_then(Value::as_bool).unwrap_or(false)
}

/// The generator's tessellation options of a fixture's `options`.
fn gen_options(o: &Value) -> GenOptions {
    GenOptions {
        tolerance: num(o, "tolerance"),
        max_edge: num(o, "max_edge"),
        min_angle: num(o, "min_angle").unwrap_or(20.0),
        max_triangles: num(o, "max_triangles").unwrap_or(2e6) as usize,
    }
}

/// The diagram options of a `diagram` fixture's `options`.
fn diagram_options(o: &Value) -> DiagramOptions {
    let layers = Layers::DEFAULT
        .with_mesh(flag(o, "mesh"))
        .with_control(flag(o, "control_points"))
        .with_knots(flag(o, "knots"))
        .with_text(flag(o, "text"));
    DiagramOptions::DEFAULT
        .with_size(
            num(o, "width").unwrap_or(800.0) as u32,
            num(o, "height").unwrap_or(800.0) as u32,
        )
        .with_margin(num(o, "margin").unwrap_or(12.0) as u32)
        .with_font_size(num(o, "font_size").unwrap_or(14.0) as f32)
        .with_aspect(if flag(o, "stretch") { Aspect::Stretch } else { Aspect::Preserve })
        .with_tolerance(num(o, "tolerance"))
        .with_layers(layers)
}

/// Replays a `diagram` fixture through its check, then returns the scene's notes (the
/// validation errors of an invalid patch drawn with `draw_invalid`, the fill's notes).
fn diagram_notes(name: &str) -> Vec<String> {
    assert_replays(name);
    let path = format!("{}/tests/fixtures/regressions/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let f: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect(&path)).expect(&path);
    let json = serde_json::to_string(&f["patch"]).expect("patch");
    let o = diagram_options(&f["options"]);
    let scene = match nurbs_patch::Patch::from_json(&json) {
        Ok(p) => nurbs_patch::diagram::build_scene(&p, &o),
        Err(_) => {
            let (raw, _) = nurbs_patch::json::raw_from_json_str(&json).expect("raw patch");
            nurbs_patch::diagram::build_raw_scene(&raw, &o)
        }
    };
    scene.expect("scene").notes
}

/// Whether some note starts with `prefix`.
fn has_note(notes: &[String], prefix: &str) -> bool {
    notes.iter().any(|n| n.starts_with(prefix))
}

/// Replays one fixture; `Err` is the broken invariant.
fn replay(name: &str) -> Result<(), String> {
    let path = format!("{}/tests/fixtures/regressions/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let f: Value = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let patch = f["patch"].clone();
    let json = serde_json::to_string(&patch).map_err(|e| e.to_string())?;
    let o = &f["options"];
    match f["target"].as_str() {
        Some("tessellate") => check::tessellation(&json, &gen_options(o)).map(drop),
        Some("diagram") => {
            check::diagram(&json, &diagram_options(o), flag(o, "draw_invalid")).map(drop)
        }
        Some("eval_grid") => {
            let list = |k: &str| -> Vec<f64> {
                o[k].as_array()
                    .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
                    .unwrap_or_default()
            };
            check::eval_grid(&json, &list("us"), &list("vs")).map(drop)
        }
        Some("js_reader") => check::readers(&patch),
        other => Err(format!("{path}: unknown target {other:?}")),
    }
}

fn assert_replays(name: &str) {
    if let Err(e) = replay(name) {
        panic!("{name}: {e}");
    }
}

// Open finds, handed to `robust` (issue #14: tessellator robustness and the tolerance guarantee)
// with these fixtures (see /work/NOTES-reliab.md); each is ignored until fixed, then enabled.
// (Fixed finds follow at the end.)

/// A diagram whose fill tolerance is 1.8e-14 of the patch's size (4.47e-9 on a patch 2.4e5
/// across, untrimmed, order 8): the kept-region fill tessellates with a budget of 10^6
/// triangles, and flattening the range's sides to that tolerance ran over 120 s. The flattening
/// spends the point budget per split (each attempt stops at 10^6 points and is refused before
/// the loops are nested), so the four attempts of the mesh layer (the tolerance, then 4x
/// coarser) take 8 s CPU in release for the check's two builds (17 s at load 8). A floor on the
/// tolerance (1e-9 of the size) was tried and is slower: the mesh then gets to refinement.
#[test]
#[cfg_attr(debug_assertions, ignore = "minutes in a debug build: cargo test --release")]
fn diagram_fill_tolerance_2e_14_of_size() {
    let t0 = std::time::Instant::now();
    assert_replays("diagram-fill-tolerance-2e-14-of-size");
    assert!(t0.elapsed().as_secs_f64() < 60.0, "{:?}", t0.elapsed());
}

/// Validation of a loop whose cubic has six equal control points (three spans collapsed to one
/// point, 31 trim control points in all): the exact self-crossing test (`validate::loops`)
/// halved the pieces beside a flat one to floating-point flatness, 0.78 s CPU in a release
/// build, 180 s in this debug test (load 20). Since a flat piece is compared by its chord's
/// line (the RIB finds of `tests/regressions_scene.rs`) it takes milliseconds.
#[test]
fn validate_collapsed_cubic_spans_slow() {
    let t0 = std::time::Instant::now();
    assert_replays("validate-collapsed-cubic-spans-slow");
    assert!(t0.elapsed().as_secs_f64() < 1.0, "{:?}", t0.elapsed());
}

/// The campaign's last diagram find (timeout-cdc59af6, over 300 s in release): fill tolerance
/// 7.2e-8 with the mesh layer, three coincident rectangles whose sides lie on the range's edges.
/// The mesh layer's tessellations (the tolerance, then 4x coarser three times) flatten the loops
/// to up to 10^6 points; the crossing sweep of `trim::intersect` was `O(n²)` on the many
/// segments sharing a u (now a box tree), each point test on a horizontal side scanned all its
/// segments (now listed apart, by binary search), and a spent budget was refused only after
/// nesting the loops (now before). Release: 10 s CPU for the check's two builds (22 s at load 8).
#[test]
#[cfg_attr(debug_assertions, ignore = "minutes in a debug build: cargo test --release")]
fn diagram_mesh_tolerance_7e_8_crossing_sweep() {
    let t0 = std::time::Instant::now();
    assert_replays("diagram-mesh-tolerance-7e-8-crossing-sweep");
    assert!(t0.elapsed().as_secs_f64() < 60.0, "{:?}", t0.elapsed());
}

/// A u range two ulps wide (order reduced by D5) with six loops: validation flattened the loops
/// and ran over 120 s / 3 GB; since validation tests the exact curves (5065781) it names the
/// loops that cross themselves at once. Bounded generously for a debug build.
#[test]
fn range_2ulp_wide_validates_quickly() {
    let t0 = std::time::Instant::now();
    assert_replays("range-2ulp-wide-validates-quickly");
    assert!(t0.elapsed().as_secs_f64() < 20.0, "{:?}", t0.elapsed());
}

/// An invalid patch whose trim weight is 1e-300 (below validation's 1e-12), drawn with
/// `draw_invalid`: the best-effort diagram took the curve for well formed (it only asked for a
/// weight > 0) and its Loops layer got non-finite points. Now it draws only curves within
/// validation's number limits (src/diagram/invalid.rs).
#[test]
fn diagram_invalid_trim_weight_1e_300() {
    assert_replays("diagram-invalid-trim-weight-1e-300");
}

/// A collapsed row (pole) on a cylinder-like net with unclamped knots gave triangles whose normal
/// disagrees with all three vertex normals (folded slivers fanning into the pole, within the
/// tolerance); refinement now splits folded triangles (robust).
#[test]
fn tess_pole_normal_disagrees() {
    assert_replays("tess-pole-normal-disagrees");
}

/// A flat plane (order 8 x 7, a triple interior u knot, unclamped v; its parametrisation is not
/// affine, so the parametric deviation is not zero) with a hole loop that crosses the range side
/// u = 0 meshed with zero-area slivers and `max_deviation` over T (exit 0); since 14519ac it was
/// `ToleranceNotReached` (8.13e-8 > T = 7.44e-8 near (0.0228, 2.76)): the two triangles beside
/// the loop pieces cut by the side (no loop edge, so not splittable) kept their bound. Such a
/// piece is now split at its uv midpoint (robust).
#[test]
fn tess_plane_collinear_sliver() {
    assert_replays("tess-plane-collinear-sliver");
}

/// A corner fillet with a pole 3000 units from the origin (box_fillet_all's face_5 moved by
/// y += 3000) ran out of its triangle budget: the splits of folded triangles converged onto the
/// pole, where the normals of nearby points are rounding noise at such coordinates. Folds
/// smaller than 1e-4 of the tolerance are no longer split; the budget here is 20,000 (344
/// triangles are made).
#[test]
fn tess_fillet_far_from_origin() {
    assert_replays("tess-fillet-far-from-origin");
}

/// Replays a `tessellate` fixture that must mesh (not a named error, not an invalid patch):
/// every invariant of `check::tessellation` holds (`Mesh::check` empty, the tolerance measured
/// at ten points of every triangle, centroids in the kept region). Returns the triangle count.
fn assert_meshes(name: &str) -> usize {
    let path = format!("{}/tests/fixtures/regressions/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let f: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect(&path)).expect(&path);
    let json = serde_json::to_string(&f["patch"]).expect("patch");
    match check::tessellation(&json, &gen_options(&f["options"])) {
        Ok(Outcome::Mesh(n)) => n,
        other => panic!("{name}: {other:?}"),
    }
}

/// Property test case 41 (`FUZZ_PROPS_CASES=300`), minimised: the only loop (sense 0) is a
/// circle 5.3e-7 across in uv, 4e-7 of the patch's size in 3D, with a tolerance of 8.2e-4; it
/// meshed as 6 zero-area triangles (3D). A kept component smaller across than the tolerance
/// whose mean triangle has zero area is now left out (robust): the mesh is empty.
#[test]
fn tess_speck_circle_below_tolerance() {
    assert_eq!(assert_meshes("tess-speck-circle-below-tolerance"), 0);
}

/// Property test case 162, minimised: a sense-0 loop 3e-12 wide in u, where the merge distance
/// is 7.8e-11, meshed as zero-area triangles (uv). A loop within the merge distance in u or v
/// contains no point at the mesh's resolution (robust): the kept region is empty.
#[test]
fn tess_loop_thinner_than_merge_distance() {
    assert_eq!(assert_meshes("tess-loop-thinner-than-merge-distance"), 0);
}

/// Property test case 298 (three of its five loops): a sense-0 circle 9.2e-5 tall in v on a v
/// range of 1e6 (merge distance 1e-4), crossing a hole, gave zero-area triangles in the sliver.
/// The thin loop still counts for D6 (a depth-0 sense-0 loop, so points in no loop stay
/// removed) but keeps nothing itself; the sense-0 triangle beside it still meshes.
#[test]
fn tess_thin_loop_across_hole() {
    assert!(assert_meshes("tess-thin-loop-across-hole") > 0);
}

// Finds of the nine-target campaign (2026-12-22, 30 minutes per target, main at ffc671a).

/// Fill tolerance 4.4e-8 (1.6e-12 of the patch's size) with two loops of long constant-u
/// edges: over 120 s alone. The region fill flattened to its 2^20-point budget, and two sweeps
/// over the points are O(n²) when many share a u: merging points across loops (now columns by
/// u, runs by v) and the crossing sweep of `trim::intersect` (still O(n²): 78 s in release for
/// `TrimRegion::new` of this patch at this tolerance, open). The fill now flattens to at most one
/// point per plot pixel (20,330 here), with a note.
#[test]
fn diagram_constant_u_edges_fine_tolerance() {
    let notes = diagram_notes("diagram-constant-u-edges-fine-tolerance");
    assert!(has_note(&notes, "kept-region fill coarser than its tolerance"), "{notes:?}");
}

/// An active u range 4 ulps wide at the automatic tolerance (142 x 103 pixels, mesh layer): the
/// region fill's 3D criterion cannot be met, so it spent the whole 2^20-point budget (0.32 s,
/// 118 MB in release). Now one point per plot pixel; the mesh is refused by name.
#[test]
fn diagram_u_range_4_ulps_region_fill() {
    let notes = diagram_notes("diagram-u-range-4-ulps-region-fill");
    assert!(has_note(&notes, "kept-region fill unavailable: tolerance:"), "{notes:?}");
    assert!(has_note(&notes, "kept-region fill coarser than its tolerance"), "{notes:?}");
}

/// The same kind of 4-ulp u range on an image 3 pixels wide: the fill flattens to the minimum
/// of 4096 points.
#[test]
fn diagram_u_range_4_ulps_width_3() {
    let notes = diagram_notes("diagram-u-range-4-ulps-width-3");
    assert!(
        has_note(
            &notes,
            "kept-region fill coarser than its tolerance: loops flattened to 4096 points"
        ),
        "{notes:?}"
    );
}

/// A 4-ulp u range without the mesh layer: the region fill alone spent the 2^20 points.
#[test]
fn diagram_u_range_4_ulps_no_mesh() {
    let notes = diagram_notes("diagram-u-range-4-ulps-no-mesh");
    assert!(has_note(&notes, "kept-region fill coarser than its tolerance"), "{notes:?}");
}

/// An invalid patch drawn with `draw_invalid` whose vertical trim line is traversed unevenly:
/// the drawn curve's sampling compared the curve's midpoint with the chord's, which never meet
/// on such a line, so it took the 200,000-point cap and stroking it took a second (release).
/// The sampling now measures the distance to the chord; the errors are listed.
#[test]
fn diagram_uneven_straight_trim_line_62e13a() {
    let notes = diagram_notes("diagram-uneven-straight-trim-line-62e13a");
    assert!(has_note(&notes, "vknot[0]: knot 1 is repeated 7 times"), "{notes:?}");
}

/// The same with a horizontal line, in a patch whose loops 2 and 5 cross themselves.
#[test]
fn diagram_uneven_straight_trim_line_48bb4b() {
    let notes = diagram_notes("diagram-uneven-straight-trim-line-48bb4b");
    assert!(has_note(&notes, "trimcurves: loop 2 crosses itself"), "{notes:?}");
}

/// A mutation of `diagram_uneven_straight_trim_line_48bb4b`.
#[test]
fn diagram_uneven_straight_trim_line_d28b08() {
    let notes = diagram_notes("diagram-uneven-straight-trim-line-d28b08");
    assert!(has_note(&notes, "trimcurves: loop 5 crosses itself"), "{notes:?}");
}

/// Another of that family (0.2 s to render in release before).
#[test]
fn diagram_uneven_straight_trim_line_13a9ee() {
    let notes = diagram_notes("diagram-uneven-straight-trim-line-13a9ee");
    assert!(has_note(&notes, "trimcurves: loop 2 crosses itself"), "{notes:?}");
}

/// The validation errors of a fixture's patch (empty when it is valid).
fn validation_errors(name: &str) -> Vec<String> {
    let path = format!("{}/tests/fixtures/regressions/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let f: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect(&path)).expect(&path);
    match nurbs_patch::Patch::from_json(&f["patch"].to_string()) {
        Ok(_) => Vec::new(),
        Err(nurbs_patch::Error::Invalid(r)) => r.errors.iter().map(ToString::to_string).collect(),
        Err(e) => vec![e.to_string()],
    }
}

/// Replays a fixture (its target's check) and asserts which loops validation names as crossing
/// themselves (none: the patch is valid).
fn assert_self_crossing_loops(name: &str, loops: &[usize]) {
    assert_replays(name);
    let errors = validation_errors(name);
    let want: Vec<String> =
        loops.iter().map(|lp| format!("trimcurves: loop {lp} crosses itself near")).collect();
    assert_eq!(errors.len(), want.len(), "{errors:?}");
    for (e, w) in errors.iter().zip(&want) {
        assert!(e.starts_with(w.as_str()), "{errors:?}");
    }
}

/// `eval_grid` slow-unit-3f2a1f (0.75 s CPU alone in the fuzz build; 31 loops, loops 6, 21, 28 cross themselves): reading the
/// patch spent its time in the self-crossing test, halving curved pieces beside a flat piece
/// (a segment, or a piece flat to floating-point resolution), whose box they all overlapped,
/// to flatness. A flat piece is now compared by the line of its chord (`validate::loops`). The
/// campaign's other `eval_grid` finds (below) were the same.
#[test]
fn validate_arc_beside_flat_piece_3f2a1f() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-3f2a1f", &[6, 21, 28]);
}

/// `eval_grid` slow-unit-99fa34 (1.36 s CPU in the fuzz build; 46 loops, loops 5, 24, 35 cross themselves): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_99fa34() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-99fa34", &[5, 24, 35]);
}

/// `eval_grid` slow-unit-c0607c (1.14 s CPU in the fuzz build; 8 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_c0607c() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-c0607c", &[]);
}

/// `eval_grid` slow-unit-e89c8e (1.98 s CPU in the fuzz build; 3 loops, loop 2 crosses itself): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_e89c8e() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-e89c8e", &[2]);
}

/// `eval_grid` timeout-373ef2 (2.06 s CPU in the fuzz build; 36 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_373ef2() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-373ef2", &[]);
}

/// `eval_grid` timeout-4053dd (1.1 s CPU in the fuzz build; 7 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_4053dd() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-4053dd", &[]);
}

/// `eval_grid` timeout-87a679 (2.73 s CPU in the fuzz build; 41 loops, loops 2, 8, 19, 22 cross themselves): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_87a679() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-87a679", &[2, 8, 19, 22]);
}

/// `eval_grid` timeout-cf7168 (1.68 s CPU in the fuzz build; 26 loops, loops 8, 19, 20, 23 cross themselves): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_cf7168() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-cf7168", &[8, 19, 20, 23]);
}

/// `eval_grid` timeout-d9209b (1.84 s CPU in the fuzz build; 3 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_d9209b() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-d9209b", &[]);
}

/// `eval_grid` slow-unit 35207c (3.33 s CPU in the fuzz build; 27 loops, loop 0 crosses itself): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_35207c() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-35207c", &[0]);
}

/// `eval_grid` slow-unit 49eb7d (2.11 s CPU in the fuzz build; 20 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_49eb7d() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-49eb7d", &[]);
}

/// `eval_grid` slow-unit and timeout 9af677 (0.85 s CPU in the fuzz build; 37 loops, loops 10, 22, 23 cross themselves): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_9af677() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-9af677", &[10, 22, 23]);
}

/// `eval_grid` slow-unit c15990 (2.21 s CPU in the fuzz build; 4 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_c15990() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-c15990", &[]);
}

/// `eval_grid` slow-unit c1c045 (1.37 s CPU in the fuzz build; 3 loops, loop 0 crosses itself): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_c1c045() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-c1c045", &[0]);
}

/// `eval_grid` timeout 6e3ea5 (2.17 s CPU in the fuzz build; 25 loops, loop 8 crosses itself): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_6e3ea5() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-6e3ea5", &[8]);
}

/// `eval_grid` timeout bf874d (1.49 s CPU in the fuzz build; 20 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_bf874d() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-bf874d", &[]);
}

/// `eval_grid` timeout c0928c (0.51 s CPU in the fuzz build; 14 loops, valid): as
/// `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_c0928c() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-c0928c", &[]);
}

/// `eval_grid` slow-unit 3956ad (2.50 s CPU in the fuzz build; 31 loops, loops 11, 22 cross
/// themselves): as `validate_arc_beside_flat_piece_3f2a1f`.
#[test]
fn validate_arc_beside_flat_piece_3956ad() {
    assert_self_crossing_loops("validate-arc-beside-flat-piece-3956ad", &[11, 22]);
}

macro_rules! replays {
    ($($(#[$doc:meta])* $name:ident,)*) => {
        $(
            $(#[$doc])*
            #[test]
            fn $name() {
                assert_replays(&stringify!($name).replace('_', "-"));
            }
        )*
    };
}

// The `tessellate` target's first 30-minute campaign (d93cc98, fuzz/open/tessellate/ until
// fixed; each fixture's `find` names its file). Zero 3D area (45 finds): surfaces that map a
// part of their range, or all of it, to a point or a curve. Such triangles are left out of the
// mesh by the rule `Mesh::check` flags them with (`mesh::ZeroArea3d`; docs/FORMAT.md
// "Tessellation"): they cover no area of the surface and give renderers no face normal.
replays! {
    /// Every control point on one line (2 x 2 to 3 x 2 nets of two or three distinct points,
    /// orders 2 to 8, with or without loops): the whole surface is a segment. Only the
    /// triangles with an edge on a collapsed side (a pole, allowed) remain. `c1db60` and
    /// `96c6e2` (ranges 113 ulps wide) also had loop vertices within the merge distance of each
    /// other, merged since.
    tess_segment_surface_0b25cd,
    tess_segment_surface_0e0877,
    tess_segment_surface_0f3c1c,
    tess_segment_surface_12f568,
    tess_segment_surface_24c8cd,
    tess_segment_surface_262ec9,
    tess_segment_surface_2c333a,
    tess_segment_surface_349272,
    tess_segment_surface_3cfa32,
    tess_segment_surface_717c0c,
    tess_segment_surface_74ef8c,
    tess_segment_surface_7ee79c,
    tess_segment_surface_8a2b69,
    tess_segment_surface_8eb15b,
    tess_segment_surface_951cd0,
    tess_segment_surface_9530bf,
    tess_segment_surface_96c6e2,
    tess_segment_surface_9b334a,
    tess_segment_surface_9fd876,
    tess_segment_surface_a1abb5,
    tess_segment_surface_a3633a,
    tess_segment_surface_b15e34,
    tess_segment_surface_b297b4,
    tess_segment_surface_ba18c4,
    tess_segment_surface_bca73e,
    tess_segment_surface_c1db60,
    tess_segment_surface_c25a89,
    tess_segment_surface_c7aaa4,
    tess_segment_surface_ca7d30,
    tess_segment_surface_cd78ea,
    tess_segment_surface_d36df2,
    tess_segment_surface_d51a20,
    tess_segment_surface_dafcef,
    tess_segment_surface_e2e667,
    tess_segment_surface_e39848,
    tess_segment_surface_e420dd,
    tess_segment_surface_e86997,
    tess_segment_surface_f42861,
    tess_segment_surface_f6ed1e,
    tess_segment_surface_f9ef08,
    /// Coincident control points (2 x 5, 12 x 7, 4 x 8 nets with 2 to 11 points repeated): a
    /// sub-rectangle of the range maps to a point or a curve.
    tess_coincident_control_points_1fc55b,
    tess_coincident_control_points_49630e,
    tess_coincident_control_points_ae65f7,
    /// Weights from 1e-6 to 1e6 (ratio 3e10 and 1e12): a part of the range is pulled onto one
    /// control point.
    tess_extreme_weights_7bb2f4,
    tess_extreme_weights_dac020,
    /// `ZeroArea-uv`: a loop 1e-9 of the range across (3D: 1e-9 of the size, tolerance 1e-3 of
    /// it) inside kept area: the ring of triangles around it had zero area in uv and in 3D;
    /// left out by the same rule (they lie within 1e-12 of the size of one point).
    tess_tiny_loop_ring_zero_area_435d5a,
    /// `CloseVertices`: a range 5e-14 wide (113 ulps) with 20 loops, copies and loops that
    /// touch: vertices of different loops within the merge distance (7.1e-15) of each other.
    /// Loop vertices are now inserted with the merge-distance check (`TrimCdt::insert`).
    tess_tiny_range_touching_loops_67b137,
    tess_tiny_range_touching_loops_89718d,
    /// `CloseVertices`: the same kind of range with 20 loops that cross: the crossing points
    /// the constrained triangulation inserts (`add_constraint_and_split`) landed within the merge
    /// distance of loop vertices or of each other. A mesh with such a pair is now refused with
    /// `VerticesTooClose` (the range is too narrow for f64); 1a8216 meshes clean.
    tess_tiny_range_crossing_loops_1a8216,
    tess_tiny_range_crossing_loops_9dd5a8,
    tess_tiny_range_crossing_loops_e46d69,
    tess_tiny_range_crossing_loops_e5b1da,
    /// `ZeroArea-uv`: seven copies of a loop crossing another at the same two points (a 0.5 x
    /// 0.5 range): each copy re-added the crossing constraint after the first had split it, and
    /// every such split left a vertex an ulp from the first (CloseVertices, then degenerate and
    /// zero-uv-area triangles between them). A crossing constraint is now added once.
    tess_repeated_crossing_constraints_02d565,
    /// `NormalDisagrees`: a tolerance 1000 times the patch's size (1.6e9 on 1.6e6; the
    /// generator's 1e3 of the size): folded triangles 1e-2 of the size across were below the
    /// fold floor (1e-4 of the tolerance) and kept. The floor is now 1e-4 of the tolerance or
    /// the size, whichever is smaller.
    tess_fold_under_tolerance_above_size_1293f6,
}

/// One test per find that must replay within `secs` seconds (wall time of a debug build, with
/// room for a loaded machine: the bound catches unbounded work, not a slowdown).
macro_rules! replays_within {
    ($($(#[$doc:meta])* $name:ident: $secs:expr,)*) => {
        $(
            $(#[$doc])*
            #[test]
            fn $name() {
                let t0 = std::time::Instant::now();
                assert_replays(&stringify!($name).replace('_', "-"));
                let t = t0.elapsed().as_secs_f64();
                assert!(t < $secs, "{}: {t:.2} s", stringify!($name));
            }
        )*
    };
}

// The campaign's timeouts (over libFuzzer's 20 s) and slow units that tessellate, measured
// again one at a time (docs/FORMAT.md "Work limits"): slow only under load (release CPU time in
// each doc line; the fuzz build, with debug assertions and coverage, is about 6 times slower,
// and it ran at nice 19 on a loaded machine). Each is refused by the budget or meshes; the work
// grows with the budget.
replays_within! {
    /// `timeout-a7c9a1`: a tolerance of 1e-9 of the size, TooManyTriangles at the budget of
    /// 15,608 (1.1 s CPU release, 6.1 s in the fuzz build; 19 s in a debug build, so it runs
    /// under `cargo test --release` only).
    #[cfg_attr(debug_assertions, ignore = "19 s in a debug build: cargo test --release")]
    tess_tolerance_1e_9_refused_by_budget_a7c9a1: 20.0,
    /// `timeout-f1fa68` and `slow-unit-f1fa68` (the same input): max edge 1.8e-2 of the size,
    /// TooManyTriangles at 17,492 (0.13 s).
    tess_max_edge_refused_by_budget_f1fa68: 60.0,
    /// `timeout-f93cd0`: max edge 1e-3 of the size, TooManyTriangles at 6332 (0.16 s, 1.0 s in
    /// the fuzz build).
    tess_max_edge_1e_3_refused_by_budget_f93cd0: 60.0,
    /// `slow-unit-f9ff66`: the same patch and options as `f93cd0` (0.16 s).
    tess_max_edge_1e_3_refused_by_budget_f9ff66: 60.0,
    /// `slow-unit-1cf594`: 20 loops, max edge 1.3e-2 of the size, TooManyTriangles (0.01 s).
    tess_max_edge_refused_by_budget_1cf594: 60.0,
    /// `slow-unit-236b95`: a rational 8 x 8, tolerance 16 times the size, TooManyTriangles at
    /// 16,367 (0.12 s).
    tess_rational_8x8_budget_at_tolerance_16x_size_236b95: 60.0,
    /// `slow-unit-33d02b`: a tolerance of 1e-4 of the size, TooManyTriangles at 17,265 (0.06 s).
    tess_tolerance_1e_4_refused_by_budget_33d02b: 60.0,
    /// `slow-unit-673403`: 36 loops, 6008 triangles (0.02 s).
    tess_36_loops_meshes_673403: 60.0,
}

// The campaign's other five slow units: invalid patches whose loops have collapsed spans (runs
// of three to eight equal control points in cubics and quadratics); validation took 0.65 to
// 1.8 s CPU in a release build (the self-crossing test, see `validate_collapsed_cubic_spans_slow`).
replays_within! {
    /// `slow-unit-015278`: 20 loops, eleven curves with collapsed spans (1.2 s).
    validate_collapsed_spans_015278: 10.0,
    /// `slow-unit-2c84b5`: 15 loops, two cubics with three equal points (0.87 s).
    validate_collapsed_spans_2c84b5: 10.0,
    /// `slow-unit-9105a8`: 3 loops, two cubics with four equal points (1.8 s).
    validate_collapsed_spans_9105a8: 10.0,
    /// `slow-unit-f757ef`: the patch of `015278` (other trailing bytes; 0.98 s).
    validate_collapsed_spans_f757ef: 10.0,
    /// `slow-unit-f8f011`: 13 loops, three curves with collapsed spans (0.65 s).
    validate_collapsed_spans_f8f011: 10.0,
}
