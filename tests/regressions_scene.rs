//! Finds of the scene-format fuzz targets (`scene_json`, `scene_nsi`, `scene_rib`, `scene_obj`;
//! issue #18), one test per find, named for what it is. Each replays a file
//! `tests/fixtures/regressions/<name>.<format>` (the minimised input, as libFuzzer left it)
//! through the target's own check (`tests/fuzz_support/check.rs`, `scene`), and then asserts
//! what the reader must say about it.

mod fuzz_support;

use nurbs_patch::formats::{read_scene, Format};

fn fixture(name: &str) -> String {
    let path = format!("{}/tests/fixtures/regressions/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn replay(name: &str, format: Format) -> nurbs_patch::scene::Scene {
    let text = fixture(name);
    fuzz_support::check::scene(&text, format).unwrap_or_else(|e| panic!("{name}: {e}"));
    read_scene(&text, format).unwrap()
}

/// `nurbs_reversedloops` names a loop whose `TrimCurve` counts promise more values than the
/// arrays hold: the reader reversed the loop before validation and sliced past the arrays
/// (panic in `formats::loops::reverse_loop`). Now the loop is left alone and validation names
/// the short arrays.
#[test]
fn rib_reversed_loop_with_short_trim_arrays() {
    let scene = replay("rib-reversed-loop-short-trim.rib", Format::Rib);
    let report = scene.validate();
    let lines = report.error_lines();
    assert!(lines.iter().any(|l| l.starts_with("patch_0: ")), "{lines:?}");
    assert!(lines.iter().any(|l| l.contains("trimcurves.")), "{lines:?}");
}

/// A node with the empty handle `""` and another named `patch_0`: the writer gave the unnamed
/// one the handle `patch_<i>` = `patch_0` as well, so the stream it wrote read back as one node
/// (2 patches written, 1 read back). Now an unnamed patch's handle avoids every other name.
#[test]
fn nsi_unnamed_node_beside_patch_0() {
    let scene = replay("nsi-unnamed-node-and-patch-0.nsi", Format::Nsi);
    let names: Vec<&str> = scene.patches.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["", "patch_0"]);
}

/// A triple-quoted string that runs past a newline to the end of the file: the lexer's error
/// took the column from the current line's start, which lay beyond the string's start, and
/// sliced backwards (panic in `usda::parse::Lexer::error`; found by scene_usda, 37 crashes in a
/// 95 s run). Now it is a syntax error at the string's own line and column.
#[test]
fn usda_unterminated_triple_quoted_string() {
    let text = fixture("usda-unterminated-triple-quoted-string.usda");
    fuzz_support::check::scene(&text, Format::Usda).unwrap();
    let e = read_scene(&text, Format::Usda).unwrap_err().to_string();
    assert!(e.contains("line 3, column 3") && e.contains("unterminated string"), "{e}");
}

/// A `TrimCurve` circle whose middle control point has weight 7.8e8 (a mutated 0.707): that
/// arc is a hairpin, two nearly straight branches meeting at a point, and one branch crosses
/// the next arc. The self-crossing test halved the arc beside the flat branch to floating-point
/// flatness, every half overlapping the branch's box (2.3 million pair tests, 3.7 s debug,
/// ~1 s release CLI `validate`; scene_rib slow-unit-7c140ba2). Now a flat piece is compared by
/// the line of its chord, and halves are reparametrised to equal end weights: 32 pair tests.
#[test]
fn rib_heavy_weight_hairpin_beside_arc() {
    let scene = replay("rib-heavy-weight-hairpin-beside-arc.rib", Format::Rib);
    let lines = scene.validate().error_lines();
    let crossing =
        |lp: usize| format!("patch_0: trimcurves (line 6): loop {lp} crosses itself near");
    assert!(lines.iter().any(|l| l.starts_with(&crossing(1))), "{lines:?}");
    assert!(lines.iter().any(|l| l.starts_with(&crossing(0))), "{lines:?}");
}

/// The same kind of input with trim weights 10001.77 and 7001.76 (scene_rib slow-unit-db4a355b,
/// 2.1 s in the fuzz build): loop 0 crosses itself, found in 27 pair tests.
#[test]
fn rib_heavy_weights_loop_crosses_itself() {
    let scene = replay("rib-heavy-weights-loop-crosses-itself.rib", Format::Rib);
    let lines = scene.validate().error_lines();
    let want = "patch_0: trimcurves (line 6): loop 0 crosses itself near";
    assert!(lines.iter().any(|l| l.starts_with(want)), "{lines:?}");
}

/// A valid RIB scene (`tLimcurve "sense" "inside"`, three loops, one a conic with a control
/// point pulled out to a spike 9 units long) written as USD: the writer reversed every loop to
/// say its sense, and the reader took the senses from the reversed loops' orientation before
/// undoing the reversal. Validation finds the reversed spike crossing itself near its tip (the
/// original does not), so the reader kept its provisional senses, 0, and read back another
/// patch (scene_rib confirmation run, 26 crashes in 600 s). Now the reader undoes the reversal
/// first and analyses the writer's own loops.
#[test]
fn rib_sharp_conic_written_as_usda_keeps_its_senses() {
    for name in
        ["rib-sharp-conic-written-as-usda.rib", "rib-crossing-keep-and-hole-written-as-usda.rib"]
    {
        let scene = replay(name, Format::Rib);
        let usda = nurbs_patch::formats::write_scene(
            &scene,
            Format::Usda,
            &nurbs_patch::formats::WriteOptions::DEFAULT,
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let back = read_scene(&usda.text, Format::Usda).unwrap();
        for (p, q) in scene.patches.iter().zip(&back.patches) {
            assert_eq!(q.raw.trim.sense, p.raw.trim.sense, "{name}: {}", p.name);
        }
    }
}
