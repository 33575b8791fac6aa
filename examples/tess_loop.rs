//! Profiling aid: tessellates a patch N times (`cargo run --release --example tess_loop -- PATCH N`).
use nurbs_patch::{tessellate, Patch, TessellateOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let patch = Patch::from_json(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    let n: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let mut tris = 0;
    for _ in 0..n {
        tris += tessellate(&patch, &TessellateOptions::DEFAULT).unwrap().triangle_count();
    }
    println!("{tris}");
}
