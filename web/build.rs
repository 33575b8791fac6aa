//! Bundles every `examples/patches/*.json` into the editor's examples menu, and every scene of
//! `examples/scenes/` (JSON, nsi, RIB, OBJ, USD `.usda`; not gallery.nsi, the same scene as
//! gallery.json) into its scenes.
use std::fmt::Write as _;
use std::path::PathBuf;

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap()).join("..");
    let mut src = String::new();
    for (konst, what, dir, exts) in [
        ("EXAMPLES", "example", "examples/patches", &["json"][..]),
        (
            "SCENE_EXAMPLES",
            "example scene",
            "examples/scenes",
            &["json", "nsi", "rib", "obj", "usda"],
        ),
    ] {
        let dir = root.join(dir);
        println!("cargo:rerun-if-changed={}", dir.display());
        let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| exts.iter().any(|e| x == *e)))
                    // The module's 1.5 MB budget: the ɴsɪ gallery is the same scene as
                    // gallery.json (bundled), and File > Open reads any .nsi file.
                    .filter(|p| !p.ends_with("gallery.nsi"))
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        writeln!(src, "/// Every bundled {what}: (file name, text).").unwrap();
        writeln!(src, "pub const {konst}: &[(&str, &str)] = &[").unwrap();
        for p in &names {
            println!("cargo:rerun-if-changed={}", p.display());
            let name = p.file_name().unwrap().to_string_lossy();
            let abs = p.canonicalize().unwrap_or_else(|_| p.clone());
            writeln!(src, "    ({name:?}, include_str!({:?})),", abs.display().to_string())
                .unwrap();
        }
        src.push_str("];\n");
    }
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap()).join("examples.rs");
    std::fs::write(out, src).unwrap();
}
