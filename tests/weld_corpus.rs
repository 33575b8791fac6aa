//! Welded scene tessellation of real models (#17): eleven closed OCCT solids exported as scenes
//! with edge ids from their B-rep (tests/fixtures/scenes/, from corpus). At 1e-3 (and, in a
//! release run of the ignored test, 1e-4) of each model's size every model meshes closed (no
//! open, non-manifold or misoriented edge by exact position), every patch within the tolerance
//! (dense samples on its own surface), no warning; meshed without welding the same models are
//! open along their edges.

mod tess_support;

use nurbs_patch::formats::{read_scene, Format};
use nurbs_patch::weld::{tessellate_scene, SceneOptions, SceneTessellation};
use nurbs_patch::{Patch, TessellateOptions};

/// The models and their sizes (bounding-box diagonals, tests/fixtures/scenes/README.md).
mod corpus {
    include!("fixtures/scenes/models.rs");
}
use corpus::MODELS;

fn load(model: &str) -> nurbs_patch::scene::Scene {
    let path = format!("{}/tests/fixtures/scenes/{model}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    read_scene(&text, Format::Json).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn mesh(model: &str, tol: f64, weld: bool) -> (Vec<Patch>, SceneTessellation) {
    let scene = load(model);
    let patches: Vec<Patch> = scene.patches.iter().map(|p| p.validate().expect("valid")).collect();
    let opts = SceneOptions::DEFAULT
        .with_tessellate(TessellateOptions::DEFAULT.with_tolerance(tol))
        .with_weld(weld);
    let t = tessellate_scene(&scene, &opts).unwrap_or_else(|e| panic!("{model}: {e}"));
    (patches, t)
}

#[test]
fn every_corpus_model_meshes_closed_and_within_the_tolerance() {
    check_closed_and_within(1e-3);
}

/// The same at 1e-4 of each model's size (#17's second tolerance): ~400,000 triangles, minutes
/// in a debug build; run with `cargo test --release --test weld_corpus -- --ignored`.
#[test]
#[ignore = "slow in debug builds: run with --release -- --ignored"]
fn every_corpus_model_meshes_closed_and_within_the_tolerance_at_1e_4() {
    check_closed_and_within(1e-4);
}

fn check_closed_and_within(fraction: f64) {
    let mut failures = Vec::new();
    for (model, size) in MODELS {
        let tol = fraction * size;
        let (patches, t) = mesh(model, tol, true);
        if !t.topology.is_closed() || !t.warnings.is_empty() {
            let topo = &t.topology;
            failures.push(format!(
                "{model}: {} open, {} non-manifold, {} misoriented edges; warnings {:?}",
                topo.open_edges.len(),
                topo.non_manifold_edges,
                topo.misoriented_edges,
                t.warnings.iter().map(ToString::to_string).collect::<Vec<_>>()
            ));
        }
        assert_eq!(t.stats.welded_edges, t.stats.edges, "{model}");
        for (k, p) in patches.iter().enumerate() {
            let dev = tess_support::dense_deviation(p, &t.patch_mesh(k), 4);
            if !(dev <= tol && t.deviations[k] <= tol) {
                failures.push(format!(
                    "{model} {}: deviation {dev:e} (reported {:e}) over {tol:e}",
                    t.mesh.patches[k], t.deviations[k]
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn without_welding_the_corpus_models_are_open() {
    for (model, size) in MODELS {
        let (_, t) = mesh(model, 1e-3 * size, false);
        // Each face meshed alone samples its shared edges on its own: every model cracks (the
        // fewest are long_fillet_bar's 4 since the metric-scaled triangulation, c5f46c1).
        assert!(!t.topology.open_edges.is_empty(), "{model}: no open edges without welding");
        assert_eq!(t.stats.rounds, 1);
    }
}

/// Directed edges of an indexed mesh that lack their reverse or repeat (0 for a closed,
/// consistently wound mesh by index).
fn index_defects(indices: &[u32]) -> usize {
    let mut dir = std::collections::HashMap::<(u32, u32), i32>::new();
    for t in indices.chunks_exact(3) {
        for k in 0..3 {
            *dir.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    dir.iter().filter(|(&(a, b), &n)| n != 1 || dir.get(&(b, a)) != Some(&1)).count()
}

/// The index buffer of a GLB written by `to_glb` (accessor 3), and the positions' count.
fn glb_indices(glb: &[u8]) -> (Vec<u32>, usize) {
    let word = |at: usize| u32::from_le_bytes(glb[at..at + 4].try_into().unwrap()) as usize;
    let json_len = word(12);
    let gltf: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin = &glb[20 + json_len + 8..];
    let view = &gltf["bufferViews"][3];
    let (off, len) = (view["byteOffset"].as_u64().unwrap(), view["byteLength"].as_u64().unwrap());
    let idx = bin[off as usize..(off + len) as usize]
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    (idx, gltf["accessors"][0]["count"].as_u64().unwrap() as usize)
}

#[test]
fn a_welded_model_exports_as_one_closed_glb() {
    for (model, size) in MODELS {
        let (_, t) = mesh(model, 1e-3 * size, true);
        // The patches' own vertices: closed by position only.
        let (idx, _) = glb_indices(&t.mesh.encode(nurbs_patch::export::Format::Glb));
        assert!(index_defects(&idx) > 0, "{model}: the default export keeps each patch's vertices");
        let merged = t.mesh.merge_positions();
        assert_eq!(merged.mesh.vertex_count(), t.topology.positions, "{model}");
        assert_eq!(merged.triangle_patch.len(), merged.mesh.triangle_count(), "{model}");
        assert_eq!(merged.mesh.normals.len(), merged.mesh.vertex_count());
        for n in &merged.mesh.normals {
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((len - 1.0).abs() < 1e-9, "{model}: normal {n:?}");
        }
        let (idx, count) = glb_indices(&merged.encode(nurbs_patch::export::Format::Glb));
        assert_eq!(count, t.topology.positions, "{model}");
        assert_eq!(idx, merged.mesh.indices, "{model}");
        assert_eq!(index_defects(&idx), 0, "{model}: the merged GLB is one closed mesh by index");
        // What is left out are the pole triangles only (no area).
        let dropped = t.mesh.mesh.triangle_count() - merged.mesh.triangle_count();
        let zero: usize = t
            .mesh
            .mesh
            .indices
            .chunks_exact(3)
            .filter(|f| {
                let p = |k: usize| t.mesh.mesh.positions[f[k] as usize];
                p(0) == p(1) || p(1) == p(2) || p(2) == p(0)
            })
            .count();
        assert_eq!(dropped, zero, "{model}");
    }
}

#[test]
fn the_biggest_models_mesh_to_the_same_bytes_on_any_thread_count() {
    for model in ["box_fillet_all", "drilled_plate", "boss_fillet"] {
        let scene = load(model);
        let bytes = |threads: usize| {
            let opts = SceneOptions::DEFAULT.with_threads(threads);
            let t = tessellate_scene(&scene, &opts).unwrap_or_else(|e| panic!("{model}: {e}"));
            (t.mesh.encode(nurbs_patch::export::Format::Json), t.stats, t.warnings)
        };
        let one = bytes(1);
        for threads in [2, 3, 0] {
            assert!(bytes(threads) == one, "{model}: {threads} threads differ from 1");
        }
    }
}
