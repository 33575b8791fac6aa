//! Property test (issue #18 item 5): random trimmed patches from the fuzz targets' generator,
//! fed seeded pseudo-random bytes (a fixed seed, a bounded count), always give either a mesh
//! that passes `Mesh::check` within its tolerance (measured independently, at ten points of
//! every triangle), deterministic and classified by the trim region, or a named error.

mod fuzz_support;

use arbitrary::Unstructured;
use fuzz_support::check::{self, Outcome};
use fuzz_support::gen;

/// xorshift64*: the bytes of case `k`.
fn bytes(seed: u64, len: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 56) as u8
        })
        .collect()
}

/// Tiny parameter ranges are left out (tessellating a range ulps wide does not finish today: the
/// issue's "range 1e-13 wide" finding, robust's); the fuzz targets make every class.
const CLASSES: gen::Classes = gen::Classes { tiny_ranges: false, ..gen::Classes::ALL };

/// 120 cases by default; `FUZZ_PROPS_CASES=300` passes too. Its finds are regression tests in
/// tests/regressions_fuzz.rs: the 12 `NormalDisagrees` of 2eb5906 (`tess_plane_collinear_sliver`,
/// `tess_pole_normal_disagrees`) and the `MeshDefect::ZeroArea` of cases 41, 162 and 298 at 300
/// cases (`tess_speck_circle_below_tolerance`, `tess_loop_thinner_than_merge_distance`,
/// `tess_thin_loop_across_hole`; 64 of adf0fc4's three passed already).
#[test]
fn random_trimmed_patches_mesh_within_tolerance_or_fail_by_name() {
    let cases: u64 =
        std::env::var("FUZZ_PROPS_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(120);
    let (mut meshes, mut invalid, mut refused, mut triangles) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for k in 0..cases {
        let data = bytes(k + 1, 2048);
        let mut u = Unstructured::new(&data);
        let (Ok(p), Ok(o)) = (gen::patch_of(&mut u, CLASSES), gen::options(&mut u)) else {
            continue;
        };
        if let Ok(dir) = std::env::var("FUZZ_PROPS_WRITE") {
            // Write every case (patch JSON, options) instead of running it.
            let _ = std::fs::write(format!("{dir}/case-{k}.json"), &p.json);
            let _ = std::fs::write(format!("{dir}/case-{k}.options"), format!("{o:?}"));
            continue;
        }
        let t0 = std::time::Instant::now();
        let verbose = std::env::var_os("FUZZ_PROPS_VERBOSE").is_some();
        if verbose {
            eprint!("case {k} ... ");
        }
        let outcome = check::tessellation(&p.json, &o);
        if verbose {
            eprintln!(
                "{:?} {:.2} s",
                outcome.as_ref().map_err(|_| "FAIL"),
                t0.elapsed().as_secs_f64()
            );
        }
        match outcome {
            Ok(Outcome::Mesh(n)) => {
                meshes += 1;
                triangles += n;
            }
            Ok(Outcome::Invalid) => invalid += 1,
            Ok(Outcome::Refused) => refused += 1,
            Err(e) => failures.push(format!("case {k}: {e}\noptions {o:?}\npatch {}", p.json)),
        }
    }
    if let Ok(dir) = std::env::var("FUZZ_PROPS_DUMP") {
        for (i, f) in failures.iter().enumerate() {
            let _ = std::fs::write(format!("{dir}/failure-{i}.txt"), f);
        }
    }
    let short: Vec<&str> = failures.iter().map(|f| f.lines().next().unwrap_or("")).collect();
    assert!(
        failures.is_empty(),
        "{} failures:\n{}\n\nfirst:\n{}",
        failures.len(),
        short.join("\n"),
        failures[0]
    );
    eprintln!("{cases} cases: {meshes} meshes ({triangles} triangles), {refused} named errors, {invalid} invalid");
    // The generator must mostly make valid patches that mesh, or the test proves little.
    assert!(meshes * 3 >= cases as usize, "only {meshes} of {cases} cases meshed");
}

/// Triage helper: prints what the `tessellate`/`eval_grid` (patch, `us`, `vs`)/`diagram` generators make of a fuzz input,
/// `FUZZ_DECODE=fuzz/artifacts/tessellate/crash-... cargo test --test fuzz_props decode -- --ignored --nocapture`.
#[test]
#[ignore = "a tool: set FUZZ_DECODE"]
fn decode() {
    let Ok(path) = std::env::var("FUZZ_DECODE") else { return };
    let data = std::fs::read(&path).expect("read FUZZ_DECODE");
    let mut u = Unstructured::new(&data);
    if let Ok(p) = gen::patch(&mut u) {
        println!("patch {}", p.json);
        let mut u2 = Unstructured::new(&data);
        let _ = gen::patch(&mut u2);
        println!("options {:?}", gen::options(&mut u2));
        println!("us {:?}", gen::params(&mut u, [p.range[0], p.range[1]]));
        println!("vs {:?}", gen::params(&mut u, [p.range[2], p.range[3]]));
        // As the `diagram` target reads it: the patch, its options, one mutation.
        let mut u3 = Unstructured::new(&data);
        let _ = gen::patch(&mut u3);
        if let Ok((options, draw_invalid)) = gen::diagram_options(&mut u3) {
            let json = gen::mutate(&mut u3, &p.json).ok().flatten().unwrap_or(p.json);
            println!("diagram {options:?} draw_invalid {draw_invalid}\ndiagram patch {json}");
        }
    }
}

/// The `js_reader` check on 400 seeded values: the value-tree reader (shared by the package's
/// JS reader) and the JSON text reader agree byte for byte.
#[test]
fn readers_agree_on_random_values() {
    for k in 0..400u64 {
        let data = bytes(10_000 + k, 1024);
        let Ok(value) = gen::reader_value(&mut Unstructured::new(&data)) else { continue };
        if let Err(e) = check::readers(&value) {
            panic!("case {k}: {e}\nvalue {value}");
        }
    }
}

/// The `eval_grid` check on 150 seeded patches and grids (no tiny ranges: see `CLASSES`).
#[test]
fn grids_agree_with_pointwise_evaluation() {
    let mut evaluated = 0;
    for k in 0..150u64 {
        let data = bytes(20_000 + k, 2048);
        let mut u = Unstructured::new(&data);
        let Ok(p) = gen::patch_of(&mut u, CLASSES) else { continue };
        let (Ok(us), Ok(vs)) = (
            gen::params(&mut u, [p.range[0], p.range[1]]),
            gen::params(&mut u, [p.range[2], p.range[3]]),
        ) else {
            continue;
        };
        match check::eval_grid(&p.json, &us, &vs) {
            Ok(done) => evaluated += usize::from(done),
            Err(e) => panic!("case {k}: {e}\nus {us:?}\nvs {vs:?}\npatch {}", p.json),
        }
    }
    assert!(evaluated >= 20, "only {evaluated} grids evaluated");
}

/// Triage helper: decodes every `tessellate` find in `FUZZ_TRIAGE` (a folder) into a fixture of
/// tests/fixtures/regressions' form in `FUZZ_TRIAGE_OUT` (named for the find's file) and prints
/// what the check says of each and how long it took,
/// `FUZZ_TRIAGE=fuzz/open/tessellate FUZZ_TRIAGE_OUT=/tmp/t cargo test --release --test fuzz_props triage -- --ignored --nocapture`.
#[test]
#[ignore = "a tool: set FUZZ_TRIAGE"]
fn triage() {
    let Ok(dir) = std::env::var("FUZZ_TRIAGE") else { return };
    let out = std::env::var("FUZZ_TRIAGE_OUT").ok();
    let mut names: Vec<_> = std::fs::read_dir(&dir).expect("FUZZ_TRIAGE").flatten().collect();
    names.sort_by_key(std::fs::DirEntry::file_name);
    for e in names {
        let data = std::fs::read(e.path()).expect("read");
        let mut u = Unstructured::new(&data);
        let (Ok(p), Ok(o)) = (gen::patch(&mut u), gen::options(&mut u)) else { continue };
        let name = e.file_name().to_string_lossy().into_owned();
        if let Some(out) = &out {
            let patch: serde_json::Value = serde_json::from_str(&p.json).expect("patch json");
            let f = serde_json::json!({"target": "tessellate", "find": name, "options": {
                "tolerance": o.tolerance, "max_edge": o.max_edge, "min_angle": o.min_angle,
                "max_triangles": o.max_triangles}, "patch": patch});
            let _ = std::fs::write(format!("{out}/{name}.json"), f.to_string());
        }
        let t0 = std::time::Instant::now();
        let r = check::tessellation(&p.json, &o);
        let msg = match r {
            Ok(x) => format!("{x:?}"),
            Err(e) => e.chars().take(160).collect(),
        };
        println!("{name}\t{:.3} s\t{msg}", t0.elapsed().as_secs_f64());
    }
}
