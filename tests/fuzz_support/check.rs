//! The invariants the fuzz targets, the property test and the regression tests assert: not
//! just "no panic" but a mesh that passes `Mesh::check` within its tolerance (measured here
//! independently), finite output, classification that agrees with the trim region, determinism
//! (twice, the same bits), or a named error.

use glam::{DVec2, DVec3};
use nurbs_patch::diagram::{self, DiagramOptions, Shape};
use nurbs_patch::tessellate::tessellate_with_region;
use nurbs_patch::{Mesh, Patch, TessellateError, TessellateOptions};

use super::gen::GenOptions;

/// What a checked call gave (for the statistics of the property test).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The patch did not validate (a named report).
    Invalid,
    /// A mesh with this many triangles, every invariant held.
    Mesh(usize),
    /// A named error for the options or the budget.
    Refused,
}

/// Reads and validates; `None` for an invalid or unreadable patch (every error named).
pub fn read(json: &str) -> Result<Option<Patch>, String> {
    match Patch::from_json(json) {
        Ok(p) => Ok(Some(p)),
        Err(nurbs_patch::Error::Invalid(r)) => {
            if r.errors.is_empty() || r.errors.iter().any(|e| e.attribute.is_empty()) {
                return Err(format!("an invalid report without named errors: {r:?}"));
            }
            Ok(None)
        }
        Err(_) => Ok(None),
    }
}

/// The library options for generated ones (fractions of the patch's size).
pub fn library_options(patch: &Patch, o: &GenOptions) -> TessellateOptions {
    let (lo, hi) = patch.surface().control_bounds();
    let size = lo.distance(hi).max(1e-300);
    let mut t =
        TessellateOptions::DEFAULT.with_min_angle(o.min_angle).with_max_triangles(o.max_triangles);
    if let Some(f) = o.tolerance {
        t = t.with_tolerance(f * size);
    }
    if let Some(f) = o.max_edge {
        t = t.with_max_edge(f * size);
    }
    t
}

fn bits(m: &Mesh) -> Vec<u64> {
    let f = |x: &f64| x.to_bits();
    let mut v: Vec<u64> = m.positions.iter().flatten().map(f).collect();
    v.extend(m.normals.iter().flatten().map(f));
    v.extend(m.uvs.iter().flatten().map(f));
    v.extend(m.indices.iter().map(|&i| u64::from(i)));
    v.extend([m.max_deviation.to_bits(), m.tolerance.to_bits()]);
    v
}

/// Tessellates twice and checks every invariant.
pub fn tessellation(json: &str, o: &GenOptions) -> Result<Outcome, String> {
    let Some(patch) = read(json)? else { return Ok(Outcome::Invalid) };
    let opts = library_options(&patch, o);
    let first = tessellate_with_region(&patch, &opts);
    let again = tessellate_with_region(&patch, &opts);
    match (first, again) {
        (Ok((mesh, region)), Ok((mesh2, _))) => {
            if bits(&mesh) != bits(&mesh2) {
                return Err("two tessellations of the same patch differ".into());
            }
            check_mesh(&patch, &mesh, &opts)?;
            for k in 0..mesh.triangle_count() {
                let [a, b, c] = mesh.triangle(k).map(|i| DVec2::from(mesh.uvs[i as usize]));
                if !region.contains((a + b + c) / 3.0) {
                    return Err(format!("triangle {k}'s centroid is not in the kept region"));
                }
            }
            Ok(Outcome::Mesh(mesh.triangle_count()))
        }
        (Err(e), Err(e2)) => {
            if e != e2 {
                return Err(format!("two runs fail differently: {e} / {e2}"));
            }
            named(&e, &opts)?;
            Ok(Outcome::Refused)
        }
        (a, b) => Err(format!("two runs disagree: {:?} / {:?}", a.is_ok(), b.is_ok())),
    }
}

/// A tessellation error must be one the options explain: a bad option value, the budget, or a
/// tolerance the tessellator names as out of reach (`ToleranceNotReached`, `ParameterResolution`:
/// no mesh over its tolerance, the "or a named error"), or a range too narrow for f64 to
/// keep the vertices apart (`VerticesTooClose`).
fn named(e: &TessellateError, opts: &TessellateOptions) -> Result<(), String> {
    match e {
        TessellateError::Internal { .. } => Err(format!("internal error: {e}")),
        TessellateError::ToleranceNotReached { tolerance, .. }
        | TessellateError::ParameterResolution { tolerance, .. }
            if *tolerance > 0.0 && e.option() == Some("tolerance") =>
        {
            Ok(())
        }
        TessellateError::VerticesTooClose { .. } => Ok(()),
        TessellateError::TooManyTriangles { limit, .. } if *limit == opts.max_triangles => Ok(()),
        TessellateError::TooManyTriangles { .. } => {
            Err(format!("budget error with the wrong limit: {e}"))
        }
        _ if opts.check().is_err() => Ok(()),
        _ => Err(format!("{e} for options that pass TessellateOptions::check")),
    }
}

/// `Mesh::check`, finiteness, vertices on the surface, and the deviation within the tolerance
/// at sample points of every triangle (measured here, not taken from the mesh).
pub fn check_mesh(patch: &Patch, mesh: &Mesh, opts: &TessellateOptions) -> Result<(), String> {
    let defects = mesh.check();
    if !defects.is_empty() {
        return Err(format!("Mesh::check: {:?}", &defects[..defects.len().min(5)]));
    }
    let t = mesh.tolerance;
    if let Some(want) = opts.tolerance {
        if t != want {
            return Err(format!("mesh tolerance {t} but {want} asked"));
        }
    }
    if mesh.max_deviation.is_nan() || mesh.max_deviation > t {
        return Err(format!(
            "reported max deviation {} over the tolerance {t}",
            mesh.max_deviation
        ));
    }
    if mesh.triangle_count() > opts.max_triangles {
        return Err(format!(
            "{} triangles over the budget {}",
            mesh.triangle_count(),
            opts.max_triangles
        ));
    }
    let s = patch.surface();
    let (lo, hi) = s.control_bounds();
    // Rounding of a surface point at this scale (de Boor vs the mesh's own evaluation).
    let noise = 1e-9 * lo.abs().max(hi.abs()).max_element();
    let (ur, vr) = (s.u_range(), s.v_range());
    for (k, (p, uv)) in mesh.positions.iter().zip(&mesh.uvs).enumerate() {
        if !(ur.contains(uv[0]) && vr.contains(uv[1])) {
            return Err(format!("vertex {k} at {uv:?} outside the active range"));
        }
        let exact = s.point_unchecked(uv[0], uv[1]);
        if exact.distance(DVec3::from(*p)) > noise {
            return Err(format!("vertex {k} is {} off S(uv)", exact.distance(DVec3::from(*p))));
        }
    }
    // Barycentric samples: edge quarter and mid points, centroid, and inner points.
    const B: [[f64; 3]; 10] = [
        [0.5, 0.5, 0.0],
        [0.0, 0.5, 0.5],
        [0.5, 0.0, 0.5],
        [0.25, 0.75, 0.0],
        [0.75, 0.25, 0.0],
        [0.0, 0.25, 0.75],
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [0.6, 0.2, 0.2],
        [0.2, 0.6, 0.2],
        [0.2, 0.2, 0.6],
    ];
    let step = (mesh.triangle_count() / 4000).max(1);
    for k in (0..mesh.triangle_count()).step_by(step) {
        let tri = mesh.triangle(k).map(|i| i as usize);
        let (p, q) =
            (tri.map(|i| DVec3::from(mesh.positions[i])), tri.map(|i| DVec2::from(mesh.uvs[i])));
        for b in B {
            let uv = q[0] * b[0] + q[1] * b[1] + q[2] * b[2];
            let lin = p[0] * b[0] + p[1] * b[1] + p[2] * b[2];
            let d = lin.distance(
                s.point_unchecked(uv.x.clamp(ur.min, ur.max), uv.y.clamp(vr.min, vr.max)),
            );
            if d > t * (1.0 + 1e-9) + noise {
                return Err(format!(
                    "triangle {k} deviates {d:e} at {b:?} (tolerance {t:e}, {}x)",
                    d / t
                ));
            }
        }
    }
    Ok(())
}

/// Draws the diagram twice (of the valid patch, or best effort of an invalid one when
/// `draw_invalid`), checks the scene is finite, the PNG well formed and the same both times.
pub fn diagram(json: &str, options: &DiagramOptions, draw_invalid: bool) -> Result<bool, String> {
    let draw = || -> Result<Option<(diagram::Scene, Vec<u8>)>, String> {
        let scene = match read(json)? {
            Some(patch) => diagram::build_scene(&patch, options),
            None if draw_invalid => match nurbs_patch::json::raw_from_json_str(json) {
                Ok((raw, _)) => diagram::build_raw_scene(&raw, options),
                Err(_) => return Ok(None),
            },
            None => return Ok(None),
        };
        let scene = match scene {
            Ok(s) => s,
            Err(e) if options.validate().is_err() && e.option().is_some() => return Ok(None),
            Err(e) => return Err(format!("diagram error for valid options: {e}")),
        };
        let png = diagram::render_scene(&scene)
            .and_then(|p| diagram::encode(&p))
            .map_err(|e| format!("render: {e}"))?;
        Ok(Some((scene, png)))
    };
    let (Some((scene, png)), Some((_, png2))) = (draw()?, draw()?) else { return Ok(false) };
    if png != png2 {
        return Err("two renderings differ".into());
    }
    if !png.starts_with(b"\x89PNG\r\n\x1a\n") || !png.ends_with(b"IEND\xaeB`\x82") {
        return Err("not a PNG".into());
    }
    let ok = |p: &DVec2| p.is_finite();
    for item in &scene.items {
        let fine = match &item.shape {
            Shape::Triangles { triangles, .. } => triangles.iter().flatten().all(ok),
            Shape::Rect { min, max, .. } => ok(min) && ok(max),
            Shape::Polyline { points, .. } => points.iter().all(ok),
            Shape::Segments { segments, .. } => segments.iter().flatten().all(ok),
            Shape::Marker { at, .. } | Shape::Label { at, .. } => ok(at),
            Shape::Arrow { at, direction, .. } => ok(at) && ok(direction),
            _ => true,
        };
        if !fine {
            return Err(format!("non-finite geometry in {:?}", item.layer));
        }
    }
    Ok(true)
}

/// Evaluates a grid and a batch of `(u, v)` and compares with pointwise evaluation: finite,
/// unit normals, the same points (to rounding), out-of-range parameters named.
pub fn eval_grid(json: &str, us: &[f64], vs: &[f64]) -> Result<bool, String> {
    let Some(patch) = read(json)? else { return Ok(false) };
    let s = patch.surface();
    let n = us.len() * vs.len();
    let (mut pts, mut nrm) = (vec![0.0; 3 * n], vec![0.0; 3 * n]);
    let inside = |t: &[f64], r: nurbs_patch::Interval| t.iter().all(|&x| r.contains(x));
    let ok_range = inside(us, s.u_range()) && inside(vs, s.v_range());
    match s.evaluate_grid_flat(us, vs, &mut pts, Some(&mut nrm)) {
        Err(e) if ok_range => return Err(format!("grid in range refused: {e}")),
        Err(e) => {
            let msg = e.to_string();
            if !(msg.starts_with('u') || msg.starts_with('v')) {
                return Err(format!("out-of-range grid error names neither u nor v: {msg}"));
            }
            return Ok(false);
        }
        Ok(()) if !ok_range => return Err("grid outside the range accepted".into()),
        Ok(()) => {}
    }
    let (lo, hi) = s.control_bounds();
    let noise = 1e-9 * lo.abs().max(hi.abs()).max_element();
    let mut uvs = Vec::with_capacity(n);
    for (j, &v) in vs.iter().enumerate() {
        for (i, &u) in us.iter().enumerate() {
            let k = j * us.len() + i;
            let (p, nm) = (DVec3::from_slice(&pts[3 * k..]), DVec3::from_slice(&nrm[3 * k..]));
            let e = s.evaluate(u, v).map_err(|e| format!("pointwise at ({u}, {v}): {e}"))?;
            if !(p.is_finite() && nm.is_finite()) || (nm.length() - 1.0).abs() > 1e-9 {
                return Err(format!("grid point {k} not finite or normal not unit: {p} {nm}"));
            }
            if p.distance(e.point) > noise {
                return Err(format!(
                    "grid point {k} at ({u}, {v}) is {} off pointwise",
                    p.distance(e.point)
                ));
            }
            uvs.push(DVec2::new(u, v));
        }
    }
    let (mut bp, mut bn) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
    s.evaluate_batch(&uvs, &mut bp, Some(&mut bn)).map_err(|e| format!("batch: {e}"))?;
    for k in 0..n {
        let e = s.evaluate(uvs[k].x, uvs[k].y).map_err(|e| e.to_string())?;
        if bp[k] != e.point || bn[k] != e.normal {
            return Err(format!("batch point {k} differs from pointwise evaluation"));
        }
    }
    Ok(true)
}

/// The two readers (JSON text, and the value tree the JS reader shares, `ReadValue`) must agree
/// byte for byte: the same `RawPatch` and the same errors, and then the same validation result.
pub fn readers(value: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string(value).map_err(|e| e.to_string())?;
    let a = nurbs_patch::json::raw_from_json_str(&text);
    let b = nurbs_patch::json::raw_from_value(value);
    match (&a, &b) {
        (Ok((ra, ea)), Ok((rb, eb))) => {
            if ra != rb {
                return Err(format!("the readers read different patches:\n{ra:?}\n{rb:?}"));
            }
            let (ma, mb): (Vec<String>, Vec<String>) = (
                ea.iter().map(ToString::to_string).collect(),
                eb.iter().map(ToString::to_string).collect(),
            );
            if ma != mb {
                return Err(format!("the readers' errors differ:\n{ma:?}\n{mb:?}"));
            }
            if ea.iter().any(|e| e.attribute.is_empty()) {
                return Err(format!("an error names no attribute: {ma:?}"));
            }
        }
        (Err(x), Err(y)) if x.to_string() == y.to_string() => {}
        _ => {
            return Err(format!(
                "one reader fails, the other not: {:?} / {:?}",
                a.is_ok(),
                b.is_ok()
            ))
        }
    }
    let (va, vb) = (nurbs_patch::validate_json(&text), nurbs_patch::validate_value(value));
    let show = |r: &Result<nurbs_patch::Report, nurbs_patch::ParseError>| match r {
        Ok(rep) => rep
            .errors
            .iter()
            .map(ToString::to_string)
            .chain(rep.warnings.iter().map(ToString::to_string))
            .collect::<Vec<_>>(),
        Err(e) => vec![e.to_string()],
    };
    if show(&va) != show(&vb) {
        return Err(format!("validation differs:\n{:?}\n{:?}", show(&va), show(&vb)));
    }
    Ok(())
}

/// A scene file in `format`: read twice (the same scene), validate every patch (named errors,
/// each message starting with the patch's name where it has one), and write it back: in its own
/// format the scene must read back to the same patches (the attribute formats, JSON and ɴsɪ,
/// write every patch as read; RIB and OBJ write the validated geometry of a valid scene), and a
/// valid scene converted to every other format must read back to the same validated patches.
/// Returns whether the scene read and every patch validated.
pub fn scene(text: &str, format: nurbs_patch::formats::Format) -> Result<bool, String> {
    use nurbs_patch::formats::{read_scene, write_scene, Format, WriteOptions};
    let first = read_scene(text, format);
    if first != read_scene(text, format) {
        return Err("two readings differ".into());
    }
    let scene = match first {
        Ok(s) => s,
        Err(e) if e.to_string().is_empty() => return Err("an unnamed reading error".into()),
        Err(_) => return Ok(false),
    };
    let report = scene.validate();
    let mut valid = Vec::new();
    for r in &report.patches {
        match &r.result {
            Ok(p) => valid.push(p.clone()),
            Err(rep) if rep.errors.is_empty() => {
                return Err(format!("{}: invalid without an error", r.patch.name))
            }
            Err(_) => {}
        }
    }
    for line in report.error_lines() {
        let named = report.patches.iter().any(|r| !r.patch.name.is_empty());
        if named && !report.patches.iter().any(|r| line.starts_with(&r.patch.name)) {
            return Err(format!("an error without its patch's name: {line}"));
        }
    }
    let all_valid = valid.len() == scene.patches.len();
    let attribute_format = matches!(format, Format::Json | Format::Nsi);
    if attribute_format || all_valid {
        match write_scene(&scene, format, &WriteOptions::DEFAULT) {
            Ok(w) => same_scene(&scene, &w.text, format, attribute_format)?,
            // Only a value without a text form (not finite) may stop the attribute formats.
            Err(e) if attribute_format && e.errors.iter().all(|m| m.contains("no text form")) => {}
            Err(e) => return Err(format!("the scene read cannot be written back: {e}")),
        }
    }
    if all_valid && !valid.is_empty() {
        for to in Format::ALL.into_iter().filter(|&f| f != format) {
            let w = write_scene(&scene, to, &WriteOptions::DEFAULT)
                .map_err(|e| format!("a valid scene cannot be written as {to}: {e}"))?;
            same_scene(&scene, &w.text, to, false)?;
        }
    }
    Ok(all_valid)
}

/// `text` (written from `scene` in `format`) reads back to the same patches: the identical raw
/// patches when `raw`, else the same validated patches (naming aside) in the same order.
/// A raw patch with how it was spelled forgotten where nothing shows it: the naming form of a
/// patch with no values (an empty patch is written as `{}`), the trim tuple form of one with no
/// trim points.
fn spelled(raw: &nurbs_patch::RawPatch) -> nurbs_patch::RawPatch {
    let mut r = raw.clone();
    if r.trim.u.is_none() && r.trim.v.is_none() && r.trim.w.is_none() {
        r.trim_tuples = None;
    }
    let mut bare = r.clone();
    bare.naming = nurbs_patch::Naming::Seed;
    if bare == nurbs_patch::RawPatch::default() {
        r.naming = nurbs_patch::Naming::Seed;
    }
    r
}

fn same_scene(
    scene: &nurbs_patch::scene::Scene,
    text: &str,
    format: nurbs_patch::formats::Format,
    raw: bool,
) -> Result<(), String> {
    let back = nurbs_patch::formats::read_scene(text, format)
        .map_err(|e| format!("the written {format} does not read: {e}\n{text}"))?;
    if back.patches.len() != scene.patches.len() {
        return Err(format!(
            "{format}: {} patches written, {} read back\n{text}",
            scene.patches.len(),
            back.patches.len()
        ));
    }
    for (a, b) in scene.patches.iter().zip(&back.patches) {
        if raw {
            let (x, y) = (spelled(&a.raw), spelled(&b.raw));
            if x != y {
                return Err(format!(
                    "{format}: {}: another raw patch read back\n{x:?}\n{y:?}\n{text}",
                    a.name
                ));
            }
            continue;
        }
        let (Ok(p), q) = (a.validate(), b.validate()) else { continue };
        let q = q.map_err(|e| format!("{format}: {}: reads back invalid: {e}\n{text}", a.name))?;
        let (mut x, mut y) = (p.raw().clone(), q.raw().clone());
        // How the file spelled the patch (naming form, trim tuples) is not the patch.
        for r in [&mut x, &mut y] {
            r.naming = nurbs_patch::Naming::Seed;
            r.trim_tuples = None;
        }
        if x != y {
            return Err(format!("{format}: {}: another patch read back\n{x:?}\n{y:?}", a.name));
        }
    }
    Ok(())
}
