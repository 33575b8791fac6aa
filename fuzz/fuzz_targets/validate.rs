//! bytes -> parse -> validate: must never panic, and a valid patch must round-trip.
//!
//! Run: `cargo +nightly fuzz run validate fuzz/corpus/validate` (from the repo root). Copy any
//! crash into `fuzz/regressions/` with a descriptive name: `tests/validate_fuzz_corpus.rs`
//! replays every file there (and the corpus) under plain `cargo test`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match nurbs_patch::Patch::from_json(text) {
        Ok(patch) => {
            // The canonical attribute form of a valid patch reads back to the same patch.
            let again = nurbs_patch::Patch::from_json(&patch.to_json()).expect("round trip");
            assert_eq!(again, patch);
        }
        Err(nurbs_patch::Error::Invalid(report)) => {
            assert!(!report.errors.is_empty());
            for e in &report.errors {
                let _ = e.to_string();
            }
        }
        Err(_) => {}
    }
});
