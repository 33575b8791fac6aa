//! Times welded and per-patch scene tessellation of the corpus scenes (tests/fixtures/scenes/)
//! on one thread: `cargo run --release --example weld_time [-- model...]`. Prints per model and
//! tolerance (1e-3 and 1e-4 of the size) the rounds, patch meshings, triangles, open edges and
//! the median of a few runs of each.

use std::time::Instant;

use nurbs_patch::formats::{read_scene, Format};
use nurbs_patch::weld::{tessellate_scene, SceneOptions};
use nurbs_patch::TessellateOptions;

mod corpus {
    include!("../tests/fixtures/scenes/models.rs");
}
use corpus::MODELS;

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

fn main() {
    let only: Vec<String> = std::env::args().skip(1).collect();
    for (model, size) in MODELS {
        if !only.is_empty() && !only.iter().any(|m| m == model) {
            continue;
        }
        let path = format!("{}/tests/fixtures/scenes/{model}.json", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("fixture scene");
        let scene = read_scene(&text, Format::Json).expect("readable scene");
        for f in [1e-3, 1e-4] {
            let tess = TessellateOptions::DEFAULT.with_tolerance(f * size);
            let welded = SceneOptions::DEFAULT.with_tessellate(tess).with_threads(1);
            let alone = welded.with_weld(false);
            let t = tessellate_scene(&scene, &welded).expect("meshes");
            let a = tessellate_scene(&scene, &alone).expect("meshes");
            let runs = if f > 5e-4 { 9 } else { 3 };
            let tw = median_ms(runs, || drop(tessellate_scene(&scene, &welded)));
            let ta = median_ms(runs, || drop(tessellate_scene(&scene, &alone)));
            let worst =
                t.deviations.iter().zip(&t.mesh.patches).map(|(d, _)| *d).fold(0.0, f64::max);
            println!(
                "{model} {f:e}: {} rounds, {} meshings ({} resumed), {} tris ({} alone), {} open, dev/T {:.4}, welded {tw:.2} ms, alone {ta:.2} ms",
                t.stats.rounds,
                t.stats.tessellations,
                t.stats.resumed,
                t.mesh.mesh.triangle_count(),
                a.mesh.mesh.triangle_count(),
                t.topology.open_edges.len(),
                worst / (f * size),
            );
        }
    }
}
