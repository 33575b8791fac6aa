//! Replays the fuzz corpus (`fuzz/corpus/validate/`) and every regression (`fuzz/regressions/`)
//! through parse + validate with the same checks as the fuzz target: no panic, an invalid patch
//! has errors, a valid patch round-trips through its attribute form.

use std::path::Path;

fn replay(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match nurbs_patch::Patch::from_json(text) {
        Ok(patch) => {
            let again = nurbs_patch::Patch::from_json(&patch.to_json()).expect("round trip");
            assert_eq!(again, patch);
        }
        Err(nurbs_patch::Error::Invalid(report)) => {
            assert!(!report.errors.is_empty());
            for e in &report.errors {
                assert!(!e.attribute.is_empty(), "{e}");
            }
        }
        Err(_) => {}
    }
}

fn files(dir: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_none_or(|x| x != "md"))
        .collect();
    v.sort();
    v
}

#[test]
fn fuzz_corpus_replays() {
    let corpus = files("fuzz/corpus/validate");
    assert!(corpus.len() >= 100, "corpus missing");
    for path in corpus {
        replay(&std::fs::read(&path).expect("read"));
    }
}

#[test]
fn fuzz_regressions_replay() {
    for path in files("fuzz/regressions") {
        let data = std::fs::read(&path).expect("read");
        let r = std::panic::catch_unwind(|| replay(&data));
        assert!(r.is_ok(), "regression {} fails", path.display());
    }
}
