//! Native tests of the editor's analysis shading, shareable links, linked views and focus:
//! the link format against RFC 4648 vectors and an exact round trip, damaged and oversized
//! links, the curvature field against the core's evaluation, picking against the exact
//! surface, what validation messages name, and the diagram's zoom.

use glam::{DVec2, DVec3, Mat4};
use nurbs_patch_editor::analysis::{self, Analysis, CurvatureField, DeviationField, Shading};
use nurbs_patch_editor::app::{example, EditorApp, Settings};
use nurbs_patch_editor::focus::{self, Focus, Kind};
use nurbs_patch_editor::share::{self, Link, LinkError};
use nurbs_patch_editor::state::Editor;
use nurbs_patch_editor::{linked, pick, preview};

mod support;
use support::frame;

fn ready(settings: Settings) -> (egui::Context, EditorApp) {
    let ctx = egui::Context::default();
    let mut app = EditorApp::new(settings);
    frame(&ctx, &mut app, vec![]);
    frame(&ctx, &mut app, vec![]);
    (ctx, app)
}

#[test]
fn base64url_matches_rfc4648_vectors() {
    // RFC 4648 §10 (base64, here in the URL alphabet without padding).
    for (plain, enc) in [
        ("", ""),
        ("f", "Zg"),
        ("fo", "Zm8"),
        ("foo", "Zm9v"),
        ("foob", "Zm9vYg"),
        ("fooba", "Zm9vYmE"),
        ("foobar", "Zm9vYmFy"),
    ] {
        assert_eq!(share::base64url_encode(plain.as_bytes()), enc);
        assert_eq!(share::base64url_decode(enc).unwrap(), plain.as_bytes());
    }
    // The URL alphabet: 0xfb 0xff -> "-_8".
    assert_eq!(share::base64url_encode(&[0xfb, 0xff]), "-_8");
    assert_eq!(share::base64url_decode("-_8").unwrap(), vec![0xfb, 0xff]);
    assert_eq!(share::base64url_decode("Zm9v=").unwrap(), b"foo");
    assert_eq!(share::base64url_decode("Zm9+"), None, "'+' is not base64url");
    assert_eq!(share::base64url_decode("Z"), None, "a lone character is no byte");
}

#[test]
fn link_round_trip_is_exact() {
    let mut settings = Settings { tolerance_rel: 0.000_733_1, ..Settings::default() };
    settings.camera.yaw = 0.123_456_8;
    settings.analysis.shading = Shading::Zebra;
    settings.analysis.zebra_width = 3.25;
    settings.diagram_window = Some([0.1, 0.2, 0.5, 0.7]);
    // A document with awkward numbers: every value must come back bit for bit.
    let mut e = Editor::from_json(example("trimmed-bicubic.json").unwrap()).unwrap();
    e.set_point(5, [0.1 + 0.2, 1.0 / 3.0, -2.5e-17, std::f64::consts::FRAC_1_SQRT_2 * 1.5], None);
    let link = Link::single("odd.json", &e.to_json(), &settings).unwrap();
    let frag = link.to_fragment().unwrap();
    assert!(frag.starts_with("s=") && frag.len() < share::MAX_LINK_CHARS);
    let back = Link::from_fragment(&format!("#{frag}")).unwrap().unwrap();
    assert_eq!(back, link);
    let (name, json) = back.active_patch();
    assert_eq!(name, "odd.json");
    let e2 = Editor::from_json(&json).unwrap();
    assert_eq!(e2.raw(), e.raw(), "the document is restored exactly");
    assert_eq!(back.settings.analysis, settings.analysis);
    assert_eq!(back.settings.camera, settings.camera);
    assert_eq!(back.settings.tolerance_rel.to_bits(), settings.tolerance_rel.to_bits());
    // The app opened from the link shows that document and those settings.
    let app = EditorApp::from_link(&frag, Settings::default());
    assert_eq!(app.editor.raw(), e.raw());
    assert_eq!(app.settings.analysis.shading, Shading::Zebra);
    assert_eq!(app.settings.diagram_window, settings.diagram_window);
    assert_eq!(app.settings.patch_name, "odd.json");
}

#[test]
fn damaged_unrelated_and_oversized_links() {
    assert_eq!(Link::from_fragment(""), Ok(None));
    assert_eq!(Link::from_fragment("#section-2"), Ok(None));
    let bad = |f: &str| match Link::from_fragment(f) {
        Err(LinkError::Damaged(why)) => why,
        other => panic!("{f}: {other:?}"),
    };
    assert!(bad("s=***").contains("base64url"));
    assert!(bad("s=AAAA").contains("deflate") || bad("s=AAAA").contains("not a link"));
    let not_link = share::base64url_encode(&miniz_oxide::deflate::compress_to_vec(b"[1,2]", 9));
    assert!(bad(&format!("s={not_link}")).contains("not a link"));
    // A newer format is refused, naming both versions.
    let mut l = Link::single("a", "{}", &Settings::default()).unwrap();
    l.v = share::VERSION + 1;
    let json = serde_json::to_vec(&l).unwrap();
    let f = share::base64url_encode(&miniz_oxide::deflate::compress_to_vec(&json, 9));
    assert!(bad(&format!("s={f}")).contains("newer editor"));
    // A deflate bomb stops at the limit.
    let zeros = vec![b' '; share::MAX_INFLATED_BYTES + 10];
    let f = share::base64url_encode(&miniz_oxide::deflate::compress_to_vec(&zeros, 9));
    assert!(f.len() < share::MAX_LINK_CHARS);
    assert!(bad(&format!("s={f}")).contains("deflate"));
    // A damaged link leaves the stored document and says why.
    let app = EditorApp::from_link("s=***", Settings::default());
    assert!(app.status.contains("damaged"), "{}", app.status);
    // Too large: a 100 x 100 patch whose digits do not compress does not fit.
    let n = 100;
    let mut pts = Vec::new();
    for k in 0..n * n {
        let (i, j) = (f64::from(k / n), f64::from(k % n));
        let z = 1e-4 * (f64::from(k) * 0.618_033_988_749_895).fract();
        pts.extend_from_slice(&[j / f64::from(n - 1), i / f64::from(n - 1), z]);
    }
    let knots: Vec<f64> = (0..n + 4).map(|k| f64::from(k.clamp(3, n) - 3)).collect();
    let doc = serde_json::json!({"nu": n, "nv": n, "uorder": 4, "vorder": 4, "uknot": knots, "vknot": knots, "P": pts});
    let err = Link::single("big", &doc.to_string(), &Settings::default()).unwrap().to_fragment();
    match err {
        Err(e @ LinkError::TooLarge { chars }) => {
            assert!(chars > share::MAX_LINK_CHARS);
            assert!(e.to_string().contains("save the JSON"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn copy_link_command_publishes_the_link_and_reopens_the_same_state() {
    let (ctx, mut app) = ready(Settings::default());
    app.settings.analysis.shading = Shading::Mean;
    app.run(&ctx, nurbs_patch_editor::app::Command::CopyLink);
    let frag = app.link.clone().unwrap();
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert_eq!(state["link"], frag.as_str());
    let other = EditorApp::from_link(&frag, Settings::default());
    assert_eq!(other.editor.raw(), app.editor.raw());
    assert_eq!(other.settings.analysis, app.settings.analysis);
    assert_eq!(other.settings.camera, app.settings.camera);
}

#[test]
fn curvature_field_is_the_cores_curvature_at_the_vertices() {
    let (_ctx, app) = ready(Settings::default());
    let patch = app.editor.patch().unwrap();
    let mesh = app.mesh.core.clone().unwrap();
    let f = CurvatureField::compute(patch.surface(), &mesh);
    assert_eq!(f.gaussian.len(), mesh.vertex_count());
    for k in (0..mesh.vertex_count()).step_by(37) {
        let [u, v] = mesh.uvs[k];
        let c = patch.surface().curvature(u, v).unwrap().unwrap();
        assert_eq!(f.gaussian[k], c.gaussian as f32);
        assert_eq!(f.mean[k], c.mean as f32);
    }
    // The bundled bicubic bends both ways: K takes both signs, so the map is not flat.
    assert!(f.gaussian_minmax[0] < 0.0 && f.gaussian_minmax[1] > 0.0, "{:?}", f.gaussian_minmax);
    let p95 = analysis::percentile_abs(
        &f.gaussian.iter().map(|&x| f64::from(x)).collect::<Vec<_>>(),
        0.95,
    );
    assert!((p95 - f.gaussian_p95).abs() <= 1e-6 * p95);
    let a = Analysis { shading: Shading::Gaussian, ..Analysis::default() };
    assert_eq!(analysis::curvature_range(&a, &f), f.gaussian_p95);
    let manual = Analysis { auto_range: false, gaussian_range: 0.25, ..a };
    assert_eq!(analysis::curvature_range(&manual, &f), 0.25);
}

#[test]
fn colour_maps_and_shading_modes() {
    assert_eq!(analysis::diverging(0.0), [221, 221, 221]);
    assert_eq!(analysis::diverging(-1.0), [59, 76, 192]);
    assert_eq!(analysis::diverging(1.0), [180, 4, 38]);
    let tex = analysis::colormap_texture(Shading::Gaussian).unwrap();
    assert_eq!(tex.len(), 4 * analysis::CMAP_SIZE);
    assert!(analysis::colormap_texture(Shading::Zebra).is_none());
    // The app: a curvature shading computes the field and maps -range..range to 0..1.
    let mut s = Settings::default();
    s.analysis.shading = Shading::Gaussian;
    let (_ctx, app) = ready(s);
    let shade = app.shade();
    let (_, f) = app.curvature.as_ref().unwrap();
    let r = analysis::curvature_range(&app.settings.analysis, f) as f32;
    assert_eq!(shade.mode, 1);
    assert!((shade.map[0] * r - 0.5).abs() < 1e-6 && shade.map[1] == 0.5);
    let mut z = Settings::default();
    z.analysis.shading = Shading::Zebra;
    let (_ctx, app) = ready(z);
    assert_eq!(app.shade().mode, 2);
    assert!(app.curvature.is_none(), "zebra needs no curvature");
}

#[test]
fn deviation_field_is_the_meshs_distance_to_the_surface_in_tolerances() {
    let (_ctx, app) = ready(Settings::default());
    let patch = app.editor.patch().unwrap();
    let s = patch.surface();
    let mesh = app.mesh.core.clone().unwrap();
    let f = DeviationField::compute(s, &mesh);
    assert_eq!(f.per_triangle.len(), mesh.triangle_count());
    assert_eq!(f.tolerance, mesh.tolerance);
    // The tessellator measures at (at least) the same points: its reported maximum bounds ours,
    // and the mesh is within the tolerance.
    let core_max = mesh.max_deviation / mesh.tolerance;
    assert!(f.max <= core_max * (1.0 + 1e-9) && f.max <= 1.0, "{} vs {core_max}", f.max);
    // Not flat: flat triangles near the trims, deviating ones in between.
    assert!(f.max > 0.2 && f.mean < 0.8 * f.max, "max {} mean {}", f.max, f.mean);
    // Each triangle's value lies between the distance at its centroid and the largest distance
    // on a dense barycentric grid over it (evaluated independently, with the checked API).
    let dist = |t: usize, w: [f64; 3]| {
        let idx = mesh.triangle(t).map(|k| k as usize);
        let lerp = |q: &[[f64; 3]]| {
            DVec3::from_array(std::array::from_fn(|i| (0..3).map(|c| w[c] * q[idx[c]][i]).sum()))
        };
        let uv: [f64; 2] =
            std::array::from_fn(|i| (0..3).map(|c| w[c] * mesh.uvs[idx[c]][i]).sum());
        (lerp(&mesh.positions) - s.point(uv[0], uv[1]).unwrap()).length() / mesh.tolerance
    };
    let n = 12;
    for t in (0..mesh.triangle_count()).step_by(29) {
        let centre = dist(t, [1.0 / 3.0; 3]);
        let mut dense = 0.0f64;
        for i in 0..=n {
            for j in 0..=n - i {
                let (a, b) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
                dense = dense.max(dist(t, [a, b, 1.0 - a - b]));
            }
        }
        let v = f64::from(f.per_triangle[t]);
        assert!(v >= centre * (1.0 - 1e-6) - 1e-9, "triangle {t}: {v} < centroid {centre}");
        assert!(v <= dense * (1.0 + 1e-6) + 1e-9, "triangle {t}: {v} > dense max {dense}");
    }
    // The app: the deviation shading computes the field (and no curvature) and maps 0..1 of
    // the tolerance onto the colour map.
    let mut st = Settings::default();
    st.analysis.shading = Shading::Deviation;
    let (_ctx, app) = ready(st);
    assert_eq!(app.shade().mode, 1);
    assert_eq!(app.shade().map, [1.0, 0.0]);
    assert!(app.curvature.is_none());
    let (_, d) = app.deviation.as_ref().unwrap();
    assert_eq!(d.per_triangle.len(), app.mesh.triangle_count());
    assert_eq!(analysis::sequential(0.0), [68, 1, 84]);
    assert_eq!(analysis::sequential(1.0), [253, 231, 37]);
    assert!(analysis::colormap_texture(Shading::Deviation).is_some());
}

#[test]
fn picking_a_ray_lands_on_the_exact_surface() {
    let (_ctx, app) = ready(Settings::default());
    let patch = app.editor.patch().unwrap();
    let mesh = app.mesh.core.clone().unwrap();
    let s = patch.surface();
    // A ray from above, tilted a little, through the surface point at the (u, v) of a mesh
    // triangle's centroid (inside the kept region: a vertex may lie on its boundary, where a
    // tilted ray can pass just outside the mesh).
    let tri = &mesh.indices[3 * (mesh.triangle_count() / 2)..][..3];
    let uv = tri.iter().map(|&i| DVec2::from_array(mesh.uvs[i as usize])).sum::<DVec2>() / 3.0;
    let target = s.point(uv.x, uv.y).unwrap();
    let o = target + DVec3::new(0.3, -0.2, 5.0);
    let d = (target - o).normalize();
    let p = pick::pick(s, &mesh, o, d).expect("a hit");
    // The refined point is on the ray and on the surface; the mesh alone is only within T.
    let on_ray = (p.point - o).cross(d).length();
    assert!(on_ray < 1e-9, "off the ray by {on_ray}");
    assert!((p.uv - uv).length() < 1e-6, "uv {:?} vs {uv:?}", p.uv);
    assert!(pick::pick(s, &mesh, o, -d).is_none(), "pointing away hits nothing");
    // The ray of the view's centre pixel goes through the camera target.
    let mvp = app.settings.camera.matrix(1.5);
    let (o, d) = pick::ray(&mvp, [0.0, 0.0]).unwrap();
    let t = DVec3::from_array(app.settings.camera.target.map(f64::from));
    assert!((t - o).cross(d).length() < 1e-3 * (t - o).length());
    assert!(pick::ray(&Mat4::ZERO, [0.0, 0.0]).is_none());
}

#[test]
fn validation_messages_name_what_both_views_frame() {
    let raw_doc = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value =
            serde_json::from_str(example("trimmed-bicubic.json").unwrap()).unwrap();
        f(&mut v);
        Editor::from_json(&v.to_string()).unwrap()
    };
    // A decreasing knot: the message names uknot[5].
    let e = raw_doc(&|v| v["uknot"][5] = serde_json::json!(0.05));
    let err = e.report().errors.iter().find(|x| x.attribute == "uknot").expect("a knot error");
    let f = focus::of_message(
        e.raw(),
        e.loops().as_deref(),
        &err.attribute,
        err.index,
        Kind::Error(&err.kind),
    );
    assert_eq!(
        f,
        Some(Focus::Knot {
            u: true,
            index: err.index.unwrap(),
            value: e.raw().uknot.as_ref().unwrap()[err.index.unwrap()]
        })
    );
    // A trim control point's weight: the message names trimcurves.w[k] -> its curve and point.
    let e = raw_doc(&|v| v["trimcurves.w"][3] = serde_json::json!(-1.0));
    let err =
        e.report().errors.iter().find(|x| x.attribute == "trimcurves.w").expect("a weight error");
    let f = focus::of_message(
        e.raw(),
        e.loops().as_deref(),
        &err.attribute,
        err.index,
        Kind::Error(&err.kind),
    );
    let loops = e.loops().unwrap();
    let first = loops[0].curves[0].pts.len();
    let want = if 3 < first {
        Focus::Curve { lp: 0, curve: 0, point: Some(3) }
    } else {
        Focus::Curve { lp: 0, curve: 1, point: Some(3 - first) }
    };
    assert_eq!(f, Some(want));
    // A gap: moving one end of a closed curve opens its loop; the focus is the gap's middle.
    let e = raw_doc(&|v| {
        let u = v["trimcurves.u"][0].as_f64().unwrap();
        v["trimcurves.u"][0] = serde_json::json!(u + 0.02);
    });
    let err = e
        .report()
        .errors
        .iter()
        .find(|x| matches!(x.kind, nurbs_patch::ValidationErrorKind::LoopGap { .. }));
    let err = err.expect("a gap error");
    match focus::of_message(
        e.raw(),
        e.loops().as_deref(),
        &err.attribute,
        err.index,
        Kind::Error(&err.kind),
    ) {
        Some(Focus::At { lp: 0, uv }) => {
            // The 3D side is drawn on the last valid patch (here: the unedited example).
            let valid = raw_doc(&|_| {});
            let h = linked::highlight(
                Focus::At { lp: 0, uv },
                e.raw(),
                e.loops().as_deref(),
                valid.patch(),
                None,
            );
            let w = h.frame_uv.unwrap();
            assert!(w[0] < uv[0] && uv[0] < w[2] && w[1] < uv[1] && uv[1] < w[3]);
            assert!(h.mark3d.is_some() && h.frame3d.is_some());
        }
        other => panic!("{other:?}"),
    }
    // A control point: Greville abscissae of a clamped cubic's first point are the range start.
    let e = raw_doc(&|_| {});
    assert_eq!(focus::greville(e.raw(), 0), Some([0.0, 0.0]));
    let g = focus::greville(e.raw(), 7).unwrap();
    assert!(g[0] > 0.0 && g[1] > 0.0);
}

#[test]
fn clicking_a_validation_error_frames_it_in_both_views() {
    let mut v: serde_json::Value =
        serde_json::from_str(example("trimmed-bicubic.json").unwrap()).unwrap();
    v["uknot"][5] = serde_json::json!(0.05);
    // The valid example first, then the invalid edit (the 3D view shows the last valid patch).
    let (ctx, mut app) = ready(Settings::default());
    app.run(&ctx, nurbs_patch_editor::app::Command::LoadText("bad.json".into(), v.to_string()));
    frame(&ctx, &mut app, vec![]);
    frame(&ctx, &mut app, vec![]);
    assert!(!app.editor.is_valid() && app.editor.patch().is_some());
    let cam0 = app.settings.camera.clone();
    let pos = app.rects["issue_0"].center();
    let b = |pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    frame(&ctx, &mut app, vec![egui::Event::PointerMoved(pos)]);
    frame(&ctx, &mut app, vec![b(true)]);
    frame(&ctx, &mut app, vec![b(false)]);
    frame(&ctx, &mut app, vec![]);
    let (f, h) = app.focus.clone().expect("a focus");
    assert!(matches!(f, Focus::Knot { u: true, .. }), "{f:?}");
    assert_eq!(app.settings.diagram_window, h.frame_uv);
    assert_ne!(app.settings.camera, cam0, "the 3D view was framed");
    assert_eq!(h.lines3d.len(), 1);
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    assert!(state["focus"]["label"].as_str().unwrap().starts_with("uknot["));
    // The diagram's viewport shows the window.
    let vp = &state["diagramViewport"];
    let w = h.frame_uv.unwrap();
    assert!(vp["uvMin"][0].as_f64().unwrap() <= w[0] + 1e-12);
}

#[test]
fn zoomed_viewport_maps_the_window_into_the_plot() {
    let (_ctx, app) = ready(Settings::default());
    let patch = app.editor.patch().unwrap();
    let opts = nurbs_patch::diagram::DiagramOptions::DEFAULT.with_size(500, 400);
    let scene = nurbs_patch::diagram::build_scene(patch, &opts).unwrap();
    let vp = scene.viewport;
    let w = [0.2, 0.3, 0.4, 0.45];
    let z = linked::zoomed(vp, w);
    let [l, t, r, b] = vp.plot;
    for uv in [DVec2::new(w[0], w[1]), DVec2::new(w[2], w[3])] {
        let p = z.to_pixel(uv);
        assert!(p.x >= l - 1e-9 && p.x <= r + 1e-9 && p.y >= t - 1e-9 && p.y <= b + 1e-9, "{p:?}");
        assert!((z.to_uv(p) - uv).length() < 1e-12);
    }
    // Equal scales kept, and the window fills the plot in one direction.
    assert!((z.scale.x - z.scale.y).abs() < 1e-9 * z.scale.x);
    let (pw, ph) = ((w[2] - w[0]) * z.scale.x, (w[3] - w[1]) * z.scale.y);
    assert!((pw - (r - l)).abs() < 1e-9 || (ph - (b - t)).abs() < 1e-9);
    let zin = linked::zoom_about(w, DVec2::new(0.3, 0.4), 0.5);
    for (a, b) in zin.iter().zip([0.25, 0.35, 0.35, 0.425]) {
        assert!((a - b).abs() < 1e-15, "{zin:?}");
    }
    let _ = preview::model_size(patch);
}

#[test]
fn hovering_the_diagram_marks_the_surface_point() {
    let (ctx, mut app) = ready(Settings::default());
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
    let vp = &state["diagramViewport"];
    let d = app.rects["diagram"];
    // The pixel of (u, v) = (0.5, 0.5).
    let px = |c: usize, uv: f64| {
        vp["origin"][c].as_f64().unwrap()
            + if c == 0 { 1.0 } else { -1.0 }
                * (uv - vp["uvMin"][c].as_f64().unwrap())
                * vp["scale"][c].as_f64().unwrap()
    };
    let pos = egui::pos2(d.left() + px(0, 0.5) as f32, d.top() + px(1, 0.5) as f32);
    frame(&ctx, &mut app, vec![egui::Event::PointerMoved(pos)]);
    frame(&ctx, &mut app, vec![]);
    let h = app.hover.expect("a hover");
    assert_eq!(h.source, linked::Source::Diagram);
    assert!((h.uv[0] - 0.5).abs() < 0.01 && (h.uv[1] - 0.5).abs() < 0.01, "{:?}", h.uv);
    let p = app.editor.patch().unwrap().surface().point(h.uv[0], h.uv[1]).unwrap();
    assert_eq!(p.to_array(), h.point);
    assert!(h.curvature.is_some());
}

#[test]
fn drawing_an_invalid_weight_or_order_does_not_edit_it() {
    // A weight of 0 (invalid) and an order of 12 (outside the order field's 2..=10): drawing the
    // control-point table and the order fields must leave them as they are.
    let mut v: serde_json::Value =
        serde_json::from_str(example("trimmed-bicubic.json").unwrap()).unwrap();
    let p: Vec<f64> = serde_json::from_value(v["P"].take()).unwrap();
    let pw: Vec<f64> = p
        .chunks(3)
        .enumerate()
        .flat_map(|(k, c)| [c[0], c[1], c[2], if k == 6 { 0.0 } else { 1.0 }])
        .collect();
    v.as_object_mut().unwrap().remove("P");
    v["Pw"] = serde_json::json!(pw);
    let settings = Settings { patch_json: v.to_string(), ..Settings::default() };
    let (ctx, mut app) = ready(settings);
    // Selecting the weight's message opens the control-point table.
    app.editor.selection = Some(nurbs_patch_editor::state::Selection {
        attribute: "Pw".into(),
        index: Some(27),
        item: Some(0),
    });
    frame(&ctx, &mut app, vec![]);
    frame(&ctx, &mut app, vec![]);
    assert!(app.rects.contains_key("section_control_points"));
    assert!(!app.editor.is_valid(), "the zero weight is still an error");
    assert_eq!(app.editor.point(6).unwrap()[3], 0.0);
    assert!(!app.editor.can_undo(), "nothing was edited");
    v["uorder"] = serde_json::json!(12);
    let settings = Settings { patch_json: v.to_string(), ..Settings::default() };
    let (ctx, mut app) = ready(settings);
    frame(&ctx, &mut app, vec![]);
    assert_eq!(app.editor.raw().uorder, Some(12.0));
    assert!(!app.editor.can_undo());
}

#[test]
fn opening_another_document_drops_the_selected_point() {
    use nurbs_patch_editor::app::Command;
    let (ctx, mut app) = ready(Settings::default());
    app.selected_point = Some(6);
    app.run(&ctx, Command::LoadExample("islands.json".into()));
    assert_eq!(app.selected_point, None, "an example");
    app.selected_point = Some(6);
    let text = example("trimmed-bicubic.json").unwrap().to_owned();
    app.run(&ctx, Command::LoadText("b.json".into(), text));
    assert_eq!(app.selected_point, None, "an opened file");
    app.selected_point = Some(6);
    let link = app.make_link().unwrap();
    app.run(&ctx, Command::OpenLink(link));
    assert_eq!(app.selected_point, None, "a link");
}

#[test]
fn a_scene_lists_its_patches_and_saves_the_edited_one() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/scenes/drilled_plate.json"
    ))
    .unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let names: Vec<&str> =
        json["patches"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    let (ctx, mut app) = ready(Settings::default());
    let cmd = nurbs_patch_editor::app::Command::LoadText("drilled_plate.json".into(), text);
    app.run(&ctx, cmd);
    let doc = app.model.as_ref().expect("a scene");
    assert_eq!(doc.rows.iter().map(|r| r.name.as_str()).collect::<Vec<_>>(), names);
    assert!(doc.rows.iter().all(|r| r.valid && r.triangles > 0), "{:?}", doc.rows);
    assert_eq!(app.editor.raw(), doc.raw(0).unwrap(), "the first patch is edited");
    frame(&ctx, &mut app, vec![]);
    let doc = app.model.as_ref().unwrap();
    assert_eq!(app.mesh.triangle_count(), doc.rows[0].triangles, "the list meshes as the view");
    // Pick patch 1, move a control point, save: the scene holds the edit, patch 0 is unchanged.
    app.run(&ctx, nurbs_patch_editor::app::Command::PickPatch(1));
    assert_eq!(app.model.as_ref().unwrap().active, 1);
    let p0 = app.editor.point(0).unwrap();
    app.editor.set_point(0, [p0[0], p0[1], p0[2] + 0.125, p0[3]], None);
    app.run(&ctx, nurbs_patch_editor::app::Command::SaveScene);
    let doc = app.model.as_ref().unwrap();
    let back = nurbs_patch::formats::read_scene(&doc.write().unwrap(), doc.format).unwrap();
    assert_eq!(back.patches.len(), names.len());
    assert_eq!(back.patches[1].raw, *app.editor.raw());
    let first = nurbs_patch::formats::read_scene(&json.to_string(), doc.format).unwrap();
    assert_eq!(back.patches[0].raw, first.patches[0].raw, "the other patches are as read");
    assert_ne!(back.patches[1].raw, first.patches[1].raw);
    // A plain patch file still opens as one patch, and leaves the scene.
    let one = example("trimmed-bicubic.json").unwrap().to_owned();
    app.run(&ctx, nurbs_patch_editor::app::Command::LoadText("one.json".into(), one));
    assert!(app.model.is_none());
    frame(&ctx, &mut app, vec![]);
}
