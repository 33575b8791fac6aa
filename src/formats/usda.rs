//! USD's text form, `.usda` (docs/FORMAT.md "USD"): every defined `NurbsPatch` prim becomes a
//! patch named by its prim path (without the leading `/`: `World/wing`).
//!
//! UsdGeomNurbsPatch follows RiNuPatch: `uVertexCount`, `uOrder`, `uKnots`, `uRange` (and v),
//! `points` with u varying fastest (Pixar's UsdImaging builds the control hull as
//! `row * uVertexCount + col`), `pointWeights` apart, the points *not* pre-weighted (so `Pw` is
//! `(w·x, w·y, w·z, w)`), and `trimCurve:counts`, `:orders`, `:vertexCounts`, `:knots`,
//! `:ranges` and `:points` (homogeneous `(u, v, w)`, as D3). The schema has no trim sense:
//! Pixar's usdMaya reads a counter-clockwise loop as an outer boundary (keep its inside) and a
//! clockwise one as a hole, so each loop's orientation is its D6 sense; the writer reverses
//! loops (exactly) to say it, and records them in `nurbs:trimCurve:reversedLoops`.
//!
//! `points` are `point3f` (single precision): the writer adds the exact doubles as
//! `custom double3[] nurbs:points` (or `double4[] nurbs:pointsWeighted`) where single precision
//! loses something, and the reader takes them when they still agree with `points`.
//! The stitching ids travel as `nurbs:trimCurve:edgeIds`, `nurbs:trimCurve:edgeOrientations`,
//! `nurbs:stitch:edgeIds`, `nurbs:stitch:edgeOrientations`.
//!
//! The reader is our own, for the syntax the schema needs ([`parse`]); composition (references,
//! payloads, `over`, `class`, variants) is not resolved, and transforms are not applied.

use std::collections::HashMap;

mod parse;

use super::loops::{analyse, reverse_loop};
use super::{Format, ReadError, WriteOptions, Written};
use crate::attr::Attr;
use crate::error::{ValidationError, ValidationErrorKind as K, Warning, WarningKind};
use crate::model::{Patch, RawPatch, Slot};
use crate::read::RawSink;
use crate::scene::{Scene, ScenePatch};
use parse::{Parser, Prim, Property, V};

/// The attributes that map one to one: `(USD name, attribute)`.
const DIRECT: [(&str, Attr); 13] = [
    ("uVertexCount", Attr::Nu),
    ("vVertexCount", Attr::Nv),
    ("uOrder", Attr::UOrder),
    ("vOrder", Attr::VOrder),
    ("uKnots", Attr::UKnot),
    ("vKnots", Attr::VKnot),
    ("trimCurve:orders", Attr::TrimOrder),
    ("trimCurve:vertexCounts", Attr::TrimN),
    ("trimCurve:knots", Attr::TrimKnot),
    ("nurbs:trimCurve:edgeIds", Attr::TrimEdgeId),
    ("nurbs:trimCurve:edgeOrientations", Attr::TrimEdgeOrientation),
    ("nurbs:stitch:edgeIds", Attr::StitchEdgeId),
    ("nurbs:stitch:edgeOrientations", Attr::StitchEdgeOrientation),
];

/// Where a loop's orientation and the even-odd rule part.
const ORIENTATION_RULE: &str = "each loop's sense is its orientation (counter-clockwise keeps the \
    inside, clockwise is a hole: Pixar's usdMaya reads USD trim curves so); a reader that goes by \
    the even-odd rule of the schema's RiTrimCurve lineage (inside an odd number of loops is kept) \
    reads these loops the other way";

/// Reads a `.usda` layer's `NurbsPatch` prims.
pub(crate) fn read(text: &str) -> Result<Scene, ReadError> {
    let parsed = Parser::layer(text).map_err(|e| ReadError::syntax(Format::Usda, e))?;
    let mut notes = super::nsi::Notes::default();
    for (what, line) in &parsed.skipped {
        notes.add(what.clone(), *line);
    }
    let mut patches = Vec::new();
    for prim in &parsed.prims {
        let is_patch = prim.type_name.as_deref() == Some("NurbsPatch");
        if is_patch && !prim.abstract_or_over {
            patches.push(patch(prim));
            continue;
        }
        if is_patch {
            let what = format!("a NurbsPatch in an `over` or `class` ({})", prim.path);
            notes.add(format!("{what}: composition is not resolved,"), prim.line);
        } else if let Some(t) = prim.type_name.as_deref().filter(|t| !GROUPS.contains(t)) {
            notes.add(format!("`{t}` prim"), prim.line);
        }
        if let Some(x) = prim.properties.iter().find(|q| q.name.starts_with("xformOp:")) {
            notes.add(
                "a transform (xformOp; not applied: patches are read in their own space),".into(),
                x.line,
            );
        }
    }
    Ok(Scene { patches, notes: notes.finish() })
}

/// Prim types that only group others.
const GROUPS: [&str; 2] = ["Xform", "Scope"];

fn find<'p>(prim: &'p Prim, name: &str) -> Option<&'p Property> {
    prim.properties.iter().find(|q| q.name == name && !matches!(&q.value, None | Some(V::Ident(_))))
}

/// Whether values of a type are single precision (`point3f`, `float3`, `color3f`, `half`).
fn single(type_name: &str) -> bool {
    type_name.starts_with("float")
        || type_name.starts_with("half")
        || type_name.ends_with(['f', 'h'])
}

/// A property's numbers, flattened: a number, a tuple of `width`, or a list of either.
fn numbers(q: &Property, width: usize) -> Result<Vec<f64>, String> {
    let round = single(&q.type_name);
    let mut out = Vec::new();
    let num = |v: &V, out: &mut Vec<f64>| match v {
        V::Num(x) => {
            out.push(if round { *x as f32 as f64 } else { *x });
            Ok(())
        }
        other => Err(format!("{} where a number belongs", describe(other))),
    };
    let item = |v: &V, out: &mut Vec<f64>| match v {
        V::Tuple(t) if t.len() == width && width > 1 => t.iter().try_for_each(|x| num(x, out)),
        V::Tuple(t) => Err(format!("a tuple of {} where {} belong", t.len(), what(width))),
        V::Num(_) if width == 1 => num(v, out),
        other => Err(format!("{} where {} belong", describe(other), what(width))),
    };
    match q.value.as_ref() {
        Some(V::List(items)) => items.iter().try_for_each(|v| item(v, &mut out))?,
        Some(v) => item(v, &mut out)?,
        None => {}
    }
    Ok(out)
}

fn what(width: usize) -> String {
    if width == 1 {
        "numbers".into()
    } else {
        format!("tuples of {width} numbers")
    }
}

fn describe(v: &V) -> String {
    match v {
        V::Num(x) => format!("the number {x}"),
        V::Str(s) => format!("the string {:?}", crate::read::cut(s, 24)),
        V::Ident(w) => format!("`{}`", crate::read::cut(w, 24)),
        V::Tuple(_) => "a tuple".into(),
        V::List(_) => "a list".into(),
        V::Other => "a path, asset or dictionary".into(),
    }
}

/// A prim's name: its path, or `nurbs:name` when the path is that name made a valid prim path.
fn prim_name(prim: &Prim) -> String {
    match find(prim, "nurbs:name").and_then(|q| q.value.as_ref()) {
        Some(V::Str(name)) if prim_path(name) == prim.path => name.clone(),
        _ => prim.path.clone(),
    }
}

/// Reads attributes into the sink, recording their lines and the mapping's problems.
struct Reading<'a> {
    p: &'a mut ScenePatch,
    sink: RawSink,
}

impl Reading<'_> {
    fn put(&mut self, attr: Attr, line: usize, xs: Vec<f64>) {
        let name = attr.seed_name();
        self.p.lines.retain(|(k, _)| k != name);
        self.p.lines.push((name.to_string(), line));
        if let Some(a) = self.sink.key(name) {
            let field = if a.kind().is_scalar() {
                let x = if xs.len() == 1 { xs[0] } else { f64::NAN };
                crate::read::Field::Number(x)
            } else {
                let mut arr = self.sink.begin_array(Some(xs.len()));
                arr.set_values(xs);
                crate::read::Field::Array(arr)
            };
            self.sink.value(a, field);
        }
    }

    fn fail(&mut self, attr: &str, line: usize, detail: String) {
        self.p.lines.retain(|(k, _)| k != attr);
        self.p.lines.push((attr.to_string(), line));
        self.p.read_errors.push(ValidationError::new(attr, None, K::Format { detail }));
    }

    fn warn(&mut self, attr: &str, detail: String) {
        self.p.read_warnings.push(Warning::new(attr, None, WarningKind::Format { detail }));
    }

    /// `usd`'s numbers in tuples of `width`, or the failure recorded under `attr`.
    fn get(
        &mut self,
        prim: &Prim,
        usd: &str,
        width: usize,
        attr: Attr,
    ) -> Option<(Vec<f64>, usize)> {
        let q = find(prim, usd)?;
        if let Some((n, t)) = q.samples {
            let s = if n == 1 { "" } else { "s" };
            self.warn(
                attr.seed_name(),
                format!("{usd}: read the sample at time {t} (of {n} time sample{s})"),
            );
        }
        match numbers(q, width) {
            Ok(xs) => Some((xs, q.line)),
            Err(e) => {
                self.fail(
                    attr.seed_name(),
                    q.line,
                    format!("{usd} ({}{}): {e}", q.type_name, if q.array { "[]" } else { "" }),
                );
                None
            }
        }
    }
}

/// One `NurbsPatch` prim as a patch.
fn patch(prim: &Prim) -> ScenePatch {
    let mut p = ScenePatch::new(prim_name(prim), prim.line);
    let mut r = Reading { p: &mut p, sink: RawSink::new() };
    for (usd, attr) in DIRECT {
        if let Some((xs, line)) = r.get(prim, usd, 1, attr) {
            let scalar = attr.kind().is_scalar();
            r.put(attr, line, if scalar && xs.is_empty() { vec![f64::NAN] } else { xs });
        }
    }
    for (usd, lo, hi) in [("uRange", Attr::UMin, Attr::UMax), ("vRange", Attr::VMin, Attr::VMax)] {
        if let Some((xs, line)) = r.get(prim, usd, 2, lo) {
            if let [a, b] = xs[..] {
                r.put(lo, line, vec![a]);
                r.put(hi, line, vec![b]);
            }
        }
    }
    points(prim, &mut r);
    let trimmed = trims(prim, &mut r);
    let (raw, errors) = r.sink.finish();
    p.raw = raw;
    p.read_errors.splice(0..0, errors);
    if trimmed {
        // The writer's reversals are undone first, so that the loops validated and analysed
        // are the original ones (the writer's); a reversed loop's written orientation is the
        // opposite of what the analysis then finds.
        let n = p.raw.trim.ncurves.as_ref().map_or(0, Vec::len);
        let mut reversed = vec![false; n];
        if let Some(rev) =
            find(prim, "nurbs:trimCurve:reversedLoops").and_then(|q| numbers(q, 1).ok())
        {
            for lp in rev {
                if lp >= 0.0 && lp.fract() == 0.0 && (lp as usize) < n {
                    reversed[lp as usize] ^= true;
                    reverse_loop(&mut p.raw, lp as usize);
                }
            }
        }
        let given = find(prim, "nurbs:trimCurve:senses").and_then(|q| numbers(q, 1).ok());
        senses(&mut p, given, &reversed);
    }
    let given = find(prim, "nurbs:rangeGiven").and_then(|q| numbers(q, 1).ok());
    super::geometry::leave_out_default_ranges(&mut p, given.as_deref());
    prim_warnings(prim, &mut p);
    p
}

/// What the patch's prim says that the patch cannot: transforms, a left-handed orientation.
fn prim_warnings(prim: &Prim, p: &mut ScenePatch) {
    let mut warn = |attr: &str, detail: String| {
        p.read_warnings.push(Warning::new(attr, None, WarningKind::Format { detail }));
    };
    if let Some(x) = prim.properties.iter().find(|q| q.name.starts_with("xformOp:")) {
        let detail = format!(
            "the prim's transform ({}, line {}) is not applied: the patch is read in its own space",
            x.name, x.line
        );
        warn("P", detail);
    }
    if let Some(q) = find(prim, "orientation") {
        if q.value == Some(V::Str("leftHanded".into())) {
            let detail = format!(
                "orientation \"leftHanded\" (line {}): USD turns this surface's normals the \
                 other way round; nurbs-patch's normals are ∂u × ∂v",
                q.line
            );
            warn("P", detail);
        }
    }
}

/// `points` and `pointWeights` as `P` or homogeneous `Pw`, the exact doubles when they agree.
fn points(prim: &Prim, r: &mut Reading<'_>) {
    let weights = r.get(prim, "pointWeights", 1, Attr::Pw);
    let attr = if weights.is_some() { Attr::Pw } else { Attr::P };
    let Some((pts, line)) = r.get(prim, "points", 3, attr) else {
        if let Some((_, wl)) = weights {
            r.fail("Pw", wl, "pointWeights without points".into());
        }
        return;
    };
    let Some((w, _)) = weights else {
        let exact = find(prim, "nurbs:points").and_then(|q| numbers(q, 3).ok());
        let pts = match exact {
            Some(e) if agrees(&e, &pts, None) => e,
            Some(_) => {
                r.warn(
                    "P",
                    "nurbs:points disagrees with points (edited by another tool?): points read"
                        .into(),
                );
                pts
            }
            None => pts,
        };
        return r.put(Attr::P, line, pts);
    };
    if w.len() * 3 != pts.len() {
        let detail = format!("pointWeights has {} values for {} points", w.len(), pts.len() / 3);
        return r.fail("Pw", line, detail);
    }
    let exact = find(prim, "nurbs:pointsWeighted").and_then(|q| numbers(q, 4).ok());
    if let Some(e) = exact {
        if agrees(&e, &pts, Some(&w)) {
            return r.put(Attr::Pw, line, e);
        }
        let detail = "nurbs:pointsWeighted disagrees with points and pointWeights (edited by \
                      another tool?): those read";
        r.warn("Pw", detail.into());
    }
    let pw = pts.chunks_exact(3).zip(&w).flat_map(|(c, &w)| [c[0] * w, c[1] * w, c[2] * w, w]);
    r.put(Attr::Pw, line, pw.collect());
}

/// Whether exact doubles (Euclidean, or homogeneous with the weights `w`) round to the single
/// precision `points` (within one unit in the last place: the writer's quotient may differ from
/// a plain division in the last bit of a double).
fn agrees(exact: &[f64], points: &[f64], w: Option<&[f64]>) -> bool {
    let close = |a: f32, b: f32| {
        a == b || a.signum() == b.signum() && a.to_bits().abs_diff(b.to_bits()) <= 1
    };
    match w {
        None => {
            exact.len() == points.len()
                && exact.iter().zip(points).all(|(&e, &p)| close(e as f32, p as f32))
        }
        Some(w) => {
            exact.len() == w.len() * 4
                && exact.chunks_exact(4).zip(points.chunks_exact(3)).zip(w).all(|((e, p), &w)| {
                    e[3] == w && (0..3).all(|k| close((e[k] / w) as f32, p[k] as f32))
                })
        }
    }
}

/// The trim curves (with provisional senses); whether the prim has any.
fn trims(prim: &Prim, r: &mut Reading<'_>) -> bool {
    let Some((counts, line)) = r.get(prim, "trimCurve:counts", 1, Attr::TrimNCurves) else {
        return false;
    };
    if counts.is_empty() {
        return false;
    }
    let nloops = counts.len();
    r.put(Attr::TrimNLoops, line, vec![nloops as f64]);
    r.put(Attr::TrimNCurves, line, counts);
    r.put(Attr::TrimSense, line, vec![0.0; nloops]);
    if let Some((xs, line)) = r.get(prim, "trimCurve:ranges", 2, Attr::TrimMin) {
        r.put(Attr::TrimMin, line, xs.iter().step_by(2).copied().collect());
        r.put(Attr::TrimMax, line, xs.iter().skip(1).step_by(2).copied().collect());
    }
    if let Some((xs, line)) = r.get(prim, "trimCurve:points", 3, Attr::TrimU) {
        for (k, attr) in [Attr::TrimU, Attr::TrimV, Attr::TrimW].into_iter().enumerate() {
            r.put(attr, line, xs.iter().skip(k).step_by(3).copied().collect());
        }
    }
    true
}

/// Each loop's sense: `nurbs:trimCurve:senses`, else its orientation as written (counter-clockwise
/// keeps the inside; a loop that encloses no area goes by its nesting depth); a warning where the
/// orientation and the nesting disagree. The loops in `p` are the unreversed ones: a loop of
/// `reversed` was written the other way round.
fn senses(p: &mut ScenePatch, given: Option<Vec<f64>>, reversed: &[bool]) {
    let nloops = p.raw.trim.ncurves.as_ref().map_or(0, Vec::len);
    if let Some(s) = given.filter(|s| s.len() == nloops) {
        p.raw.trim.sense = Some(s);
        return;
    }
    let Some(patch) = super::geometry::validated(p) else { return };
    let info = analyse(&patch);
    let written_ccw =
        |l: usize| info.ccw[l].map(|ccw| ccw != reversed.get(l).copied().unwrap_or(false));
    let hole = |l: usize| written_ccw(l).map_or(info.depth[l] % 2 == 1, |ccw| !ccw);
    p.raw.trim.sense = Some((0..nloops).map(|l| f64::from(u8::from(hole(l)))).collect());
    let against: Vec<String> = (0..nloops)
        .filter(|&l| info.ccw[l].is_some() && hole(l) != (info.depth[l] % 2 == 1))
        .map(|l| l.to_string())
        .collect();
    if !against.is_empty() {
        let detail = format!("loop(s) {}: {ORIENTATION_RULE}", against.join(", "));
        p.read_warnings.push(Warning::new("trimcurves", None, WarningKind::Format { detail }));
    }
}

/// A patch name as a prim path (without the leading `/`): each `/`-separated part made a
/// valid prim name (letters, digits and `_`, not starting with a digit; `_` for the others).
fn prim_path(name: &str) -> String {
    let parts: Vec<String> = name
        .split('/')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let mut out: String = s
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' })
                .collect();
            if out.starts_with(|c: char| c.is_ascii_digit()) {
                out.insert(0, '_');
            }
            out
        })
        .collect();
    if parts.is_empty() {
        "patch".into()
    } else {
        parts.join("/")
    }
}

/// A prim of the written layer: a patch, or a group (`Xform`) of others.
#[derive(Default)]
struct Node {
    name: String,
    patch: Option<usize>,
    children: Vec<usize>,
}

/// Writes a scene as a `.usda` layer: each patch a `NurbsPatch` prim at its name's path (the
/// parents `Xform` prims). Needs valid patches.
pub(crate) fn write(scene: &Scene, _options: &WriteOptions) -> Result<Written, Vec<String>> {
    let patches = super::geometry::valid_patches(scene)?;
    let mut warnings = Vec::new();
    let mut nodes = vec![Node::default()];
    let mut used: HashMap<String, ()> = HashMap::new();
    for (i, (name, _)) in patches.iter().enumerate() {
        let mut path = prim_path(name);
        if used.contains_key(&path) {
            let base = path.clone();
            let mut k = 1;
            while used.contains_key(&path) {
                path = format!("{base}_{k}");
                k += 1;
            }
        }
        used.insert(path.clone(), ());
        if path != *name {
            warnings.push(format!(
                "{name}: written as the prim </{path}> (prim names are letters, digits and _); \
                 nurbs:name keeps the patch's name"
            ));
        }
        let mut at = 0;
        for part in path.split('/') {
            at = match nodes[at].children.iter().find(|&&c| nodes[c].name == part) {
                Some(&c) => c,
                None => {
                    nodes.push(Node { name: part.to_string(), ..Node::default() });
                    let c = nodes.len() - 1;
                    nodes[at].children.push(c);
                    c
                }
            };
        }
        nodes[at].patch = Some(i);
    }
    let mut out = format!(
        "#usda 1.0\n(\n    doc = \"written by nurbs-patch {}: {} NurbsPatch prim(s); \
         docs/FORMAT.md, USD\"\n)\n",
        env!("CARGO_PKG_VERSION"),
        patches.len()
    );
    let mut order = Vec::new();
    for &c in &nodes[0].children {
        write_node(&mut out, &nodes, c, 0, &patches, &mut order, &mut warnings);
    }
    if order.windows(2).any(|w| w[0] > w[1]) {
        warnings.push(
            "the patches are written grouped under their parent prims, so their order changes"
                .into(),
        );
    }
    Ok(Written { text: out, warnings })
}

fn write_node(
    out: &mut String,
    nodes: &[Node],
    at: usize,
    depth: usize,
    patches: &[(String, Patch)],
    order: &mut Vec<usize>,
    warnings: &mut Vec<String>,
) {
    let pad = "    ".repeat(depth);
    let n = &nodes[at];
    let ty = if n.patch.is_some() { "NurbsPatch" } else { "Xform" };
    out.push_str(&format!("\n{pad}def {ty} {}\n{pad}{{\n", super::lex::quote(&n.name)));
    if let Some(i) = n.patch {
        order.push(i);
        let (name, patch) = &patches[i];
        let w = write_patch(out, &pad, patch);
        warnings.extend(w.into_iter().map(|w| format!("{name}: trimcurves: {w}")));
        let path = prim_path(name);
        if path != *name {
            out.push_str(&format!(
                "{pad}    custom string nurbs:name = {}\n",
                super::lex::quote(name)
            ));
        }
    }
    for &c in &n.children {
        write_node(out, nodes, c, depth + 1, patches, order, warnings);
    }
    out.push_str(&format!("{pad}}}\n"));
}

/// `TYPE NAME = [items]`, a few items per line.
fn attribute(out: &mut String, pad: &str, decl: &str, items: &[String], per_line: usize) {
    out.push_str(&format!("{pad}    {decl} = ["));
    for (k, item) in items.iter().enumerate() {
        if k > 0 && k % per_line == 0 {
            out.push_str(",\n");
            out.push_str(pad);
            out.push_str("        ");
        } else if k > 0 {
            out.push_str(", ");
        }
        out.push_str(item);
    }
    out.push_str("]\n");
}

fn f(x: f64) -> String {
    super::num::format(x)
}

/// A single-precision number in its shortest form.
fn f32s(x: f32) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 || !x.is_finite() {
        return if x.is_finite() {
            plain
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    format!("{x:e}")
}

fn tuples(xs: &[f64], width: usize) -> Vec<String> {
    xs.chunks_exact(width)
        .map(|c| format!("({})", c.iter().map(|&x| f(x)).collect::<Vec<_>>().join(", ")))
        .collect()
}

fn ints(xs: &[f64]) -> (&'static str, Vec<String>) {
    let wide = xs.iter().any(|&x| x.abs() > f64::from(i32::MAX));
    (if wide { "int64" } else { "int" }, xs.iter().map(|&x| f(x)).collect())
}

/// One patch's attributes; returns the mapping's warnings.
fn write_patch(out: &mut String, pad: &str, patch: &Patch) -> Vec<String> {
    let mut raw = patch.raw().clone();
    let mut warnings = Vec::new();
    let mut custom: Vec<(String, Vec<String>)> = Vec::new(); // declaration, items
    if !patch.loops().is_empty() {
        let info = analyse(patch);
        let senses = raw.trim.sense.clone().unwrap_or_default();
        // The orientation says the sense: counter-clockwise keeps the inside.
        let reversed: Vec<usize> = (0..senses.len())
            .filter(|&l| info.ccw[l].is_some_and(|ccw| ccw == (senses[l] == 1.0)))
            .collect();
        for &l in &reversed {
            reverse_loop(&mut raw, l);
        }
        if !reversed.is_empty() {
            let xs: Vec<f64> = reversed.iter().map(|&l| l as f64).collect();
            custom.push(("int[] nurbs:trimCurve:reversedLoops".into(), ints(&xs).1));
        }
        if info.ccw.iter().any(Option::is_none) {
            custom.push(("int[] nurbs:trimCurve:senses".into(), ints(&senses).1));
        }
        let against: Vec<String> = (0..senses.len())
            .filter(|&l| info.ccw[l].is_some() && (senses[l] == 1.0) != (info.depth[l] % 2 == 1))
            .map(|l| l.to_string())
            .collect();
        if !against.is_empty() {
            warnings.push(format!("loop(s) {}: {ORIENTATION_RULE}", against.join(", ")));
        }
        if !info.crossing.is_empty() {
            let pairs: Vec<String> =
                info.crossing.iter().map(|(i, j)| format!("{i} and {j}")).collect();
            warnings.push(format!(
                "loops {} cross: tools that trim by an even-odd rule treat their overlap the \
                 other way",
                pairs.join(", ")
            ));
        }
    }
    surface(out, pad, patch, &raw, &mut custom);
    if !patch.loops().is_empty() {
        trim(out, pad, &raw);
    }
    for (decl, items) in custom {
        let per_line = if decl.contains("3[]") || decl.contains("4[]") { 4 } else { 12 };
        attribute(out, pad, &format!("custom {decl}"), &items, per_line);
    }
    warnings
}

/// The surface's attributes (and the custom ones it needs).
fn surface(
    out: &mut String,
    pad: &str,
    patch: &Patch,
    raw: &RawPatch,
    custom: &mut Vec<(String, Vec<String>)>,
) {
    let n = |x: Option<f64>| f(x.unwrap_or(0.0));
    for (name, x) in [
        ("uVertexCount", raw.nu),
        ("vVertexCount", raw.nv),
        ("uOrder", raw.uorder),
        ("vOrder", raw.vorder),
    ] {
        out.push_str(&format!("{pad}    int {name} = {}\n", n(x)));
    }
    for (name, k) in [("uKnots", &raw.uknot), ("vKnots", &raw.vknot)] {
        let items: Vec<String> = k.iter().flatten().map(|&x| f(x)).collect();
        attribute(out, pad, &format!("double[] {name}"), &items, 12);
    }
    let s = patch.surface();
    let ranges =
        [("uRange", s.u_range(), raw.umin, raw.umax), ("vRange", s.v_range(), raw.vmin, raw.vmax)];
    for (name, r, lo, hi) in ranges {
        if lo.is_some() || hi.is_some() {
            out.push_str(&format!("{pad}    double2 {name} = ({}, {})\n", f(r.min), f(r.max)));
        }
    }
    let (du, dv) = (s.u_knots().valid_range(), s.v_knots().valid_range());
    let given = [(raw.umin, du.min), (raw.umax, du.max), (raw.vmin, dv.min), (raw.vmax, dv.max)];
    if given.iter().any(|&(x, d)| x == Some(d)) {
        let flags = given.map(|(x, _)| f64::from(u8::from(x.is_some())));
        custom.push(("int[] nurbs:rangeGiven".into(), ints(&flags).1));
    }
    let (euclid, weights): (Vec<[f64; 3]>, Option<Vec<f64>>) = match (&raw.p, &raw.pw) {
        (Some(p), _) => (p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(), None),
        (None, Some(pw)) => (
            pw.chunks_exact(4).map(|c| [0, 1, 2].map(|k| super::num::divide(c[k], c[3]))).collect(),
            Some(pw.chunks_exact(4).map(|c| c[3]).collect()),
        ),
        (None, None) => (Vec::new(), None),
    };
    let single: Vec<[f32; 3]> = euclid.iter().map(|c| c.map(|x| x as f32)).collect();
    let items: Vec<String> =
        single.iter().map(|c| format!("({})", c.map(f32s).join(", "))).collect();
    attribute(out, pad, "point3f[] points", &items, 4);
    let lossy = match (&raw.p, &raw.pw, &weights) {
        (Some(p), _, _) => p.iter().zip(single.iter().flatten()).any(|(&x, &s)| f64::from(s) != x),
        (None, Some(pw), Some(w)) => pw
            .chunks_exact(4)
            .zip(&single)
            .zip(w)
            .any(|((c, s), &w)| (0..3).any(|k| f64::from(s[k]) * w != c[k])),
        _ => false,
    };
    if let Some(w) = &weights {
        attribute(
            out,
            pad,
            "double[] pointWeights",
            &w.iter().map(|&x| f(x)).collect::<Vec<_>>(),
            12,
        );
    }
    if let Some(lo) = single.iter().copied().reduce(|a, b| [0, 1, 2].map(|k| a[k].min(b[k]))) {
        let hi =
            single.iter().copied().reduce(|a, b| [0, 1, 2].map(|k| a[k].max(b[k]))).unwrap_or(lo);
        let t = |c: [f32; 3]| format!("({})", c.map(f32s).join(", "));
        out.push_str(&format!("{pad}    float3[] extent = [{}, {}]\n", t(lo), t(hi)));
    }
    if lossy {
        match (&raw.p, &raw.pw) {
            (Some(p), _) => custom.insert(0, ("double3[] nurbs:points".into(), tuples(p, 3))),
            (None, Some(pw)) => {
                custom.insert(0, ("double4[] nurbs:pointsWeighted".into(), tuples(pw, 4)))
            }
            _ => {}
        }
    }
    let stitching = [
        (Attr::TrimEdgeId, "nurbs:trimCurve:edgeIds"),
        (Attr::TrimEdgeOrientation, "nurbs:trimCurve:edgeOrientations"),
        (Attr::StitchEdgeId, "nurbs:stitch:edgeIds"),
        (Attr::StitchEdgeOrientation, "nurbs:stitch:edgeOrientations"),
    ];
    for (a, name) in stitching {
        if let Slot::Array(Some(xs)) = raw.slot(a) {
            let (ty, items) = ints(xs);
            custom.push((format!("{ty}[] {name}"), items));
        }
    }
}

/// The `trimCurve:*` attributes.
fn trim(out: &mut String, pad: &str, raw: &RawPatch) {
    let t = &raw.trim;
    let list = |xs: &Option<Vec<f64>>| xs.iter().flatten().map(|&x| f(x)).collect::<Vec<_>>();
    attribute(out, pad, "int[] trimCurve:counts", &list(&t.ncurves), 12);
    attribute(out, pad, "int[] trimCurve:orders", &list(&t.order), 12);
    attribute(out, pad, "int[] trimCurve:vertexCounts", &list(&t.n), 12);
    attribute(out, pad, "double[] trimCurve:knots", &list(&t.knot), 12);
    let (mins, maxs) = (t.min.as_deref().unwrap_or_default(), t.max.as_deref().unwrap_or_default());
    let ranges: Vec<String> =
        mins.iter().zip(maxs).map(|(&a, &b)| format!("({}, {})", f(a), f(b))).collect();
    attribute(out, pad, "double2[] trimCurve:ranges", &ranges, 6);
    let (u, v, w) = (
        t.u.as_deref().unwrap_or_default(),
        t.v.as_deref().unwrap_or_default(),
        t.w.as_deref().unwrap_or_default(),
    );
    let points: Vec<String> = (0..u.len().min(v.len()).min(w.len()))
        .map(|i| format!("({}, {}, {})", f(u[i]), f(v[i]), f(w[i])))
        .collect();
    attribute(out, pad, "double3[] trimCurve:points", &points, 4);
}
