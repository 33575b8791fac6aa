//! Profiling aid: `cargo run --release --example tess_loop -- PATCH [N] [T_SCALE] [MIN_ANGLE]`
//! tessellates a patch N times at T_SCALE x the default tolerance (and the given
//! `TessellateOptions::min_angle`, degrees) and prints the figures (the dense-sampled
//! deviation is in `cargo bench --bench tessellate`).
#[path = "support/angles.rs"]
mod support;
use nurbs_patch::{tessellate, Patch, TessellateOptions};
use support::angles;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    let n: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2000);
    let scale: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let patch = Patch::from_json(&text).unwrap();
    let t = nurbs_patch::default_tolerance(patch.surface()) * scale;
    let mut opts = TessellateOptions::DEFAULT.with_tolerance(t);
    if let Some(a) = args.get(4) {
        opts = opts.with_min_angle(a.parse().unwrap());
    }
    let m = tessellate(&patch, &opts).unwrap();
    let (start, c0) = (std::time::Instant::now(), cpu());
    for _ in 0..n {
        std::hint::black_box(tessellate(&patch, &opts).unwrap());
    }
    let el = start.elapsed().as_secs_f64() / n as f64;
    let cpu_ms = (cpu() - c0) / n as f64 * 1e3;
    println!(
        "{} tris, {} verts, dev {:.3} T, wall {:.3} ms, thread CPU {cpu_ms:.3} ms",
        m.triangle_count(),
        m.vertex_count(),
        m.max_deviation / t,
        el * 1e3
    );
    let (amin, share) = angles(&m);
    println!("    smallest angle {amin:.1} deg, {:.1}% of triangles below 20 deg", share * 100.0);
}

/// CPU seconds of this thread (Linux; 0 elsewhere).
fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    let rest = s.rfind(')').map_or("", |i| &s[i + 2..]);
    let f: Vec<f64> = rest.split_whitespace().map(|x| x.parse().unwrap_or(0.0)).collect();
    (f.get(11).unwrap_or(&0.0) + f.get(12).unwrap_or(&0.0)) / 100.0
}
