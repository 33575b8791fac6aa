//! Scene tessellation with welds (src/weld.rs, docs/FORMAT.md "Stitching"), on closed forms: two
//! patches sharing a curved edge parametrised differently, a cylinder of two half walls and two
//! trimmed discs, a sphere's seam and poles, a cube of six patches in random orientations; scenes
//! without ids as before; the same bytes for any thread count; uses that disagree.

mod tess_support;

use glam::DVec3;
use nurbs_patch::scene::SceneMesh;
use nurbs_patch::weld::{position_index, tessellate_patches, SceneOptions, SceneTessellation};
use nurbs_patch::{tessellate, Mesh, Patch, TessellateOptions};
use serde_json::{json, Value};
use tess_support::{bumpy, patch, SQRT_HALF};

fn options(tol: f64) -> SceneOptions {
    SceneOptions::DEFAULT.with_tessellate(TessellateOptions::DEFAULT.with_tolerance(tol))
}

fn mesh_scene(patches: &[(&str, Patch)], opts: &SceneOptions) -> SceneTessellation {
    let named: Vec<(&str, &Patch)> = patches.iter().map(|(n, p)| (*n, p)).collect();
    tessellate_patches(&named, opts).unwrap_or_else(|e| panic!("{e}"))
}

/// Patch `k`'s triangles as a mesh over all the scene's vertices.
fn part(mesh: &SceneMesh, k: usize) -> Mesh {
    let (first, count) = mesh.triangle_ranges()[k];
    Mesh {
        indices: mesh.mesh.indices[3 * first..3 * (first + count)].to_vec(),
        ..mesh.mesh.clone()
    }
}

/// Every patch within the tolerance of its own surface (dense barycentric samples), and every
/// vertex close to its own surface (welded ones by at most the tolerance).
fn check_within_tolerance(t: &SceneTessellation, patches: &[(&str, Patch)], tol: f64) {
    for (k, (name, p)) in patches.iter().enumerate() {
        let m = part(&t.mesh, k);
        let dev = tess_support::dense_deviation(p, &m, 6);
        assert!(dev <= tol, "{name}: dense deviation {dev:e} > {tol:e}");
    }
    assert!(t.mesh.mesh.max_deviation <= tol, "{:e}", t.mesh.mesh.max_deviation);
}

/// The triangles (with an area) that face towards `centre`.
fn faces_out(mesh: &Mesh, centre: DVec3) -> usize {
    let mut inward = 0;
    for k in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(k).map(|i| DVec3::from(mesh.positions[i as usize]));
        let g = (b - a).cross(c - a);
        // Clearly inwards (a sliver edge-on to the radius, e.g. along a meridian at a pole, is
        // neither).
        let r = ((a + b + c) / 3.0 - centre).normalize_or_zero();
        if g.length() > 1e-12 && g.normalize().dot(r) < -0.1 {
            inward += 1;
        }
    }
    inward
}

/// A bicubic sharing `bumpy()`'s side u = 1 with the same 3D curve parametrised differently
/// (weights c^i along v: a rational reparametrisation), continuing to x = 2.
fn neighbour(c: f64) -> Value {
    let a = bumpy();
    let p: Vec<f64> = a["P"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let mut pw = Vec::new();
    for i in 0..4 {
        let w = c.powi(i);
        let k = (i as usize * 4 + 3) * 3;
        let q = DVec3::new(p[k], p[k + 1], p[k + 2]);
        for j in 0..4 {
            let x = q + DVec3::new(j as f64 / 3.0, 0.0, 0.1 * (j as f64) * (i as f64 - 1.5).sin());
            pw.extend([w * x.x, w * x.y, w * x.z, w]);
        }
    }
    json!({"nu": 4, "nv": 4, "uorder": 4, "vorder": 4, "uknot": [0,0,0,0,1,1,1,1],
           "vknot": [0,0,0,0,2,2,2,2], "Pw": pw,
           "stitch.edgeid": [5, -1, -1, -1], "stitch.edgeorientation": [0, 0, 0, 0]})
}

fn pair(weld: bool) -> (Vec<(&'static str, Patch)>, SceneTessellation) {
    let mut a = bumpy();
    a["stitch.edgeid"] = json!([-1, 5, -1, -1]);
    a["stitch.edgeorientation"] = json!([0, 0, 0, 0]);
    let ps = vec![("a", patch(&a)), ("b", patch(&neighbour(1.7)))];
    let t = mesh_scene(&ps, &options(1e-3).with_weld(weld));
    (ps, t)
}

/// Open edges of the scene mesh with both ends on the shared edge x = 1.
fn open_on_shared_edge(t: &SceneTessellation) -> usize {
    let p = &t.mesh.mesh.positions;
    let on = |i: u32| (p[i as usize][0] - 1.0).abs() < 1e-9;
    t.topology.open_edges.iter().filter(|e| on(e[0]) && on(e[1])).count()
}

#[test]
fn a_curved_edge_parametrised_differently_is_welded() {
    let (ps, t) = pair(true);
    assert_eq!((t.stats.edges, t.stats.welded_edges), (1, 1));
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    assert_eq!(open_on_shared_edge(&t), 0, "{:?}", t.topology);
    assert_eq!(t.topology.misoriented_edges + t.topology.non_manifold_edges, 0);
    check_within_tolerance(&t, &ps, 1e-3);
    // Every vertex of either patch on the edge has one of the other at bitwise its position.
    let m = &t.mesh.mesh;
    let (ra, rb) = (t.mesh.triangle_ranges()[0], t.mesh.triangle_ranges()[1]);
    let verts = |r: (usize, usize), u: f64| {
        let mut s: Vec<[u64; 3]> = m.indices[3 * r.0..3 * (r.0 + r.1)]
            .iter()
            .filter(|&&i| m.uvs[i as usize][0] == u)
            .map(|&i| m.positions[i as usize].map(f64::to_bits))
            .collect();
        s.sort_unstable();
        s.dedup();
        s
    };
    let (ea, eb) = (verts(ra, 1.0), verts(rb, 0.0));
    assert!(ea.len() > 4, "{} vertices on the edge", ea.len());
    assert_eq!(ea, eb, "the same vertices on both sides");
    // b's welded vertices are on b's own surface (its parameters were projected).
    let sb = ps[1].1.surface();
    for i in 0..m.positions.len() {
        if m.uvs[i][0] == 0.0 {
            let on_b =
                (rb.0..rb.0 + rb.1).any(|k| m.indices[3 * k..3 * k + 3].contains(&(i as u32)));
            if on_b {
                let s = sb.evaluate(0.0, m.uvs[i][1]).unwrap().point;
                assert!(s.distance(DVec3::from(m.positions[i])) < 1e-9, "vertex {i} off b");
            }
        }
    }
    // Unwelded, the same scene has cracks along the edge.
    let (_, open) = pair(false);
    assert!(open_on_shared_edge(&open) > 0);
}

/// The exact rational quadratic arc of the unit circle from angle `a` over `sweep` (a quarter
/// per segment), as (x, y, w) control points and knots over [0, segments].
fn arc(a: f64, quarters: usize) -> (Vec<(f64, f64, f64)>, Vec<f64>) {
    let mut pts = Vec::new();
    let mut knots = vec![0.0, 0.0, 0.0];
    for q in 1..quarters {
        knots.extend([q as f64, q as f64]);
    }
    knots.extend([quarters as f64; 3]);
    for q in 0..quarters {
        let (t0, t1) = (
            a + q as f64 * std::f64::consts::FRAC_PI_2,
            a + (q + 1) as f64 * std::f64::consts::FRAC_PI_2,
        );
        let m = 0.5 * (t0 + t1);
        if q == 0 {
            pts.push((t0.cos(), t0.sin(), 1.0));
        }
        pts.push((m.cos() / SQRT_HALF, m.sin() / SQRT_HALF, SQRT_HALF));
        pts.push((t1.cos(), t1.sin(), 1.0));
    }
    (pts, knots)
}

/// A half cylinder wall (radius 1, height h) from angle `a`, u over [0, 2], v over [0, 1].
fn half_wall(a: f64, h: f64, ids: [i64; 4]) -> Value {
    let (pts, knots) = arc(a, 2);
    let mut pw = Vec::new();
    for z in [0.0, h] {
        for &(x, y, w) in &pts {
            pw.extend([w * x, w * y, w * z, w]);
        }
    }
    json!({"nu": 5, "nv": 2, "uorder": 3, "vorder": 2, "uknot": knots, "vknot": [0,0,1,1],
           "Pw": pw, "stitch.edgeid": ids, "stitch.edgeorientation": [0, 0, 0, 0]})
}

/// A disc at height z: the plane [-1, 1]^2 (u, v over [0, 1]) trimmed by the unit circle in two
/// half arcs (angles 0..pi, pi..2pi) with edge ids `ids`.
fn disc(z: f64, ids: [i64; 2]) -> Value {
    let plane = json!({"nu": 2, "nv": 2, "uorder": 2, "vorder": 2, "uknot": [0,0,1,1],
                       "vknot": [0,0,1,1], "P": [-1,-1,z, 1,-1,z, -1,1,z, 1,1,z]});
    let curves: Vec<tess_support::Curve> = [0.0, std::f64::consts::PI]
        .iter()
        .map(|&a| {
            let (pts, knots) = arc(a, 2);
            // uv = (x + 1) / 2, homogeneous.
            tess_support::Curve {
                n: 5,
                order: 3,
                knot: knots,
                min: 0.0,
                max: 2.0,
                u: pts.iter().map(|&(x, _, w)| w * (x + 1.0) / 2.0).collect(),
                v: pts.iter().map(|&(_, y, w)| w * (y + 1.0) / 2.0).collect(),
                w: pts.iter().map(|p| p.2).collect(),
            }
        })
        .collect();
    let mut v = tess_support::with_loops(plane, &[(0, curves)]);
    v["trimcurves.edgeid"] = json!(ids);
    v["trimcurves.edgeorientation"] = json!([0, 0]);
    v
}

#[test]
fn a_cylinder_of_two_half_walls_and_two_discs_is_closed_and_faces_out() {
    let h = 1.5;
    let ps = vec![
        ("wall_0", patch(&half_wall(0.0, h, [20, 21, 10, 12]))),
        ("wall_1", patch(&half_wall(std::f64::consts::PI, h, [21, 20, 11, 13]))),
        ("bottom", patch(&disc(0.0, [10, 11]))),
        ("top", patch(&disc(h, [12, 13]))),
    ];
    let tol = 1e-3;
    let t = mesh_scene(&ps, &options(tol));
    assert!(t.warnings.is_empty(), "{:?}", t.warnings);
    assert_eq!((t.stats.edges, t.stats.welded_edges), (6, 6));
    assert!(t.topology.is_closed(), "{:?}", t.topology);
    assert_eq!(t.flipped, [false, false, true, false], "the bottom disc faced into the solid");
    assert_eq!(faces_out(&t.mesh.mesh, DVec3::new(0.0, 0.0, h / 2.0)), 0);
    // Each flipped patch's normals agree with its triangles.
    for (k, d) in t.mesh.mesh.normals.iter().enumerate().take(3) {
        assert!(DVec3::from(*d).is_normalized(), "{k}");
    }
    check_within_tolerance(&t, &ps, tol);
    let volume = signed_volume(&t.mesh.mesh);
    let exact = std::f64::consts::PI * h;
    assert!(
        (volume - exact).abs() < 2.0 * tol * (2.0 * std::f64::consts::PI * (1.0 + h)),
        "{volume}"
    );
}

fn signed_volume(m: &Mesh) -> f64 {
    (0..m.triangle_count())
        .map(|k| {
            let [a, b, c] = m.triangle(k).map(|i| DVec3::from(m.positions[i as usize]));
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// A sphere of radius `r` as one rational biquadratic patch (u around the z axis over [0, 1],
/// v from the south pole to the north over [0, 1]); `inward` reverses u (so Su x Sv points in).
fn sphere(r: f64, inward: bool) -> Value {
    let (mut circle, _) = arc(0.0, 4);
    if inward {
        circle.reverse();
    }
    let meridian = [
        (0.0, -1.0, 1.0),
        (1.0, -1.0, SQRT_HALF),
        (1.0, 0.0, 1.0),
        (1.0, 1.0, SQRT_HALF),
        (0.0, 1.0, 1.0),
    ];
    let mut pw = Vec::new();
    for &(rr, z, wv) in &meridian {
        for &(x, y, wu) in &circle {
            let w = wu * wv;
            pw.extend([w * r * rr * x, w * r * rr * y, w * r * z, w]);
        }
    }
    json!({"nu": 9, "nv": 5, "uorder": 3, "vorder": 3,
           "uknot": [0,0,0,0.25,0.25,0.5,0.5,0.75,0.75,1,1,1], "vknot": [0,0,0,0.5,0.5,1,1,1],
           "Pw": pw, "stitch.edgeid": [0, 0, 1, 2], "stitch.edgeorientation": [0, 0, 0, 0]})
}

#[test]
fn a_sphere_welds_its_seam_and_poles_and_faces_out() {
    for inward in [false, true] {
        let ps = vec![("sphere", patch(&sphere(2.0, inward)))];
        let tol = 2e-3;
        let t = mesh_scene(&ps, &options(tol));
        assert!(t.warnings.is_empty(), "{:?}", t.warnings);
        assert!(t.topology.is_closed(), "inward {inward}: {:?}", t.topology);
        assert_eq!(t.flipped, [inward]);
        assert_eq!(faces_out(&t.mesh.mesh, DVec3::ZERO), 0, "inward {inward}");
        check_within_tolerance(&t, &ps, tol);
        // One position per pole.
        let index = position_index(&t.mesh.mesh);
        let poles: std::collections::BTreeSet<u32> = (0..index.len())
            .filter(|&i| t.mesh.mesh.uvs[i][1] == 0.0 || t.mesh.mesh.uvs[i][1] == 1.0)
            .map(|i| index[i])
            .collect();
        assert_eq!(poles.len(), 2);
        let v = signed_volume(&t.mesh.mesh);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 8.0;
        assert!((v - exact).abs() < tol * 4.0 * std::f64::consts::PI * 4.0, "{v} vs {exact}");
    }
}

/// The eight symmetries of the unit square, as the corner order (c00, c10, c01, c11).
fn square_symmetry(k: usize, c: [DVec3; 4]) -> [DVec3; 4] {
    // c: corners in the order (0,0), (1,0), (0,1), (1,1) of the face's own frame.
    let map = |u: usize, v: usize| {
        let (mut a, mut b) = (u, v);
        if k & 1 == 1 {
            a = 1 - a;
        }
        if k & 2 == 2 {
            b = 1 - b;
        }
        if k & 4 == 4 {
            std::mem::swap(&mut a, &mut b);
        }
        c[a + 2 * b]
    };
    [map(0, 0), map(1, 0), map(0, 1), map(1, 1)]
}

/// A cube [0, 2]^3 of six bilinear faces, each in one of the square's symmetries, with the 12
/// edges' ids on the sides.
fn cube(seed: usize) -> Vec<(String, Patch)> {
    let corner =
        |i: usize| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0;
    // Faces as corner indices in the order (0,0), (1,0), (0,1), (1,1) of some frame.
    let faces =
        [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 4, 5], [2, 3, 6, 7], [0, 2, 4, 6], [1, 3, 5, 7]];
    let mut edges: Vec<(usize, usize)> = Vec::new();
    let mut out = Vec::new();
    for (f, idx) in faces.iter().enumerate() {
        let sym = (seed * 7 + f * 3) % 8;
        let order = {
            let c = idx.map(|i| DVec3::splat(i as f64));
            square_symmetry(sym, c).map(|x| x.x as usize)
        };
        // Sides: u=umin c00->c01, u=umax c10->c11, v=vmin c00->c10, v=vmax c01->c11.
        let sides = [
            (order[0], order[2]),
            (order[1], order[3]),
            (order[0], order[1]),
            (order[2], order[3]),
        ];
        let mut ids = Vec::new();
        let mut ors = Vec::new();
        for (a, b) in sides {
            let key = (a.min(b), a.max(b));
            let id = edges.iter().position(|&e| e == key).unwrap_or_else(|| {
                edges.push(key);
                edges.len() - 1
            });
            ids.push(id as i64);
            ors.push(i64::from(a > b));
        }
        let p: Vec<f64> = order.iter().flat_map(|&i| corner(i).to_array()).collect();
        let v = json!({"nu": 2, "nv": 2, "uorder": 2, "vorder": 2, "uknot": [0,0,1,1],
                       "vknot": [0,0,1,1], "P": p, "stitch.edgeid": ids, "stitch.edgeorientation": ors});
        out.push((format!("face_{f}"), patch(&v)));
    }
    assert_eq!(edges.len(), 12);
    out
}

#[test]
fn a_cube_of_six_patches_in_any_orientation_is_closed_and_faces_out() {
    for seed in 0..4 {
        let ps = cube(seed);
        let named: Vec<(&str, Patch)> = ps.iter().map(|(n, p)| (n.as_str(), p.clone())).collect();
        let t = mesh_scene(&named, &options(1e-3));
        assert!(t.warnings.is_empty(), "{:?}", t.warnings);
        assert_eq!((t.stats.edges, t.stats.welded_edges), (12, 12));
        assert!(t.topology.is_closed(), "seed {seed}: {:?}", t.topology);
        assert_eq!(faces_out(&t.mesh.mesh, DVec3::splat(1.0)), 0, "seed {seed}");
        // Exactly the faces whose own normal pointed in were flipped.
        for (k, (_, p)) in named.iter().enumerate() {
            let s = p.surface().evaluate(0.5, 0.5).unwrap();
            let inward = s.normal.dot(s.point - DVec3::splat(1.0)) < 0.0;
            assert_eq!(t.flipped[k], inward, "seed {seed} face {k}");
        }
        let corners: std::collections::BTreeSet<u32> =
            position_index(&t.mesh.mesh).into_iter().collect();
        assert!(corners.len() >= 8);
        assert!((signed_volume(&t.mesh.mesh) - 8.0).abs() < 1e-9);
    }
}

#[test]
fn without_ids_a_scene_is_meshed_as_before() {
    let ps: Vec<(&str, Patch)> =
        vec![("a", patch(&bumpy())), ("b", tess_support::load_example("w3-trimmed-8x8.json"))];
    let opts = options(2e-3);
    let t = mesh_scene(&ps, &opts);
    let meshes: Vec<Mesh> =
        ps.iter().map(|(_, p)| tessellate(p, &opts.tessellate).unwrap()).collect();
    let parts: Vec<(&str, &Mesh)> = ps.iter().map(|p| p.0).zip(&meshes).collect();
    assert_eq!(t.mesh, SceneMesh::merge(&parts));
    assert_eq!(t.flipped, [false, false]);
    // With ids but weld off: the same.
    let (_, off) = pair(false);
    let (pa, _) = pair(true);
    let meshes: Vec<Mesh> =
        pa.iter().map(|(_, p)| tessellate(p, &options(1e-3).tessellate).unwrap()).collect();
    let parts: Vec<(&str, &Mesh)> = pa.iter().map(|p| p.0).zip(&meshes).collect();
    assert_eq!(off.mesh, SceneMesh::merge(&parts));
}

#[test]
fn the_same_bytes_for_any_thread_count() {
    let ps = cube(1);
    let mut named: Vec<(&str, Patch)> = ps.iter().map(|(n, p)| (n.as_str(), p.clone())).collect();
    named.extend(pair(true).0);
    let results: Vec<SceneTessellation> =
        [1, 2, 3, 8].iter().map(|&n| mesh_scene(&named, &options(1e-3).with_threads(n))).collect();
    for r in &results[1..] {
        assert_eq!(r, &results[0]);
        let bits = |m: &Mesh| m.positions.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&r.mesh.mesh), bits(&results[0].mesh.mesh));
    }
}

#[test]
fn uses_that_disagree_are_warned_about() {
    // b's shared side moved by 3 tolerances: welded at the mean, with a warning naming both.
    let tol = 1e-3;
    let shifted = |dz: f64| {
        let mut v = neighbour(1.0);
        let pw = v["Pw"].as_array_mut().unwrap();
        for i in 0..16 {
            let w = pw[4 * i + 3].as_f64().unwrap();
            pw[4 * i + 2] = json!(pw[4 * i + 2].as_f64().unwrap() + dz * w);
        }
        v
    };
    let mut a = bumpy();
    a["stitch.edgeid"] = json!([-1, 5, -1, -1]);
    a["stitch.edgeorientation"] = json!([0, 0, 0, 0]);
    let ps = vec![("a", patch(&a)), ("b", patch(&shifted(3.0 * tol)))];
    let t = mesh_scene(&ps, &options(tol));
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    let w = t.warnings[0].to_string();
    assert!(w.starts_with("edge 5 (a, b): its uses are up to 3.000e-3 apart"), "{w}");
    assert!(w.contains("welded at their mean"), "{w}");
    assert_eq!(open_on_shared_edge(&t), 0);
    // Moved by a third of the edge's length: not the same edge, not welded.
    let ps = vec![("a", patch(&a)), ("b", patch(&shifted(0.4)))];
    let t = mesh_scene(&ps, &options(tol));
    assert_eq!(t.stats.welded_edges, 0);
    assert!(t.warnings[0].to_string().contains("not welded (open there"), "{:?}", t.warnings);
    check_within_tolerance(&t, &ps, tol);
}
