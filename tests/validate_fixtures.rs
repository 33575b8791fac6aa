//! Every fixture of `tests/fixtures/`, through the library and through the real CLI binary:
//! valid patches validate (exit 0), each invalid one gives exactly one error naming the expected
//! attribute, index and kind (exit 1, stderr names the attribute), unreadable input exits 2.

mod validate_support;

use validate_support::{cli, expected_invalid, fixture_files, kind_name, summary};

#[test]
fn valid_fixtures_validate() {
    let files = fixture_files("valid");
    assert!(files.len() >= 20, "fixtures missing: run scripts/make_examples.py");
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/patches");
    let mut all = files;
    all.extend(std::fs::read_dir(examples).expect("examples").map(|e| e.expect("entry").path()));
    for path in all {
        let text = std::fs::read_to_string(&path).expect("read");
        let report = nurbs_patch::validate_json(&text).expect("parses");
        assert!(report.is_valid(), "{}: {:?}", path.display(), summary(&report));
        let run = cli(&["validate", path.to_str().expect("utf-8 path")], None);
        assert_eq!(run.code, 0, "{}: {}", path.display(), run.stderr);
        assert!(!run.stderr.contains("error"), "{}: {}", path.display(), run.stderr);
        assert!(run.stdout.contains("valid"), "{}", run.stdout);
    }
}

#[test]
fn each_invalid_fixture_names_its_attribute() {
    let expected = expected_invalid();
    assert!(expected.len() >= 100);
    let files = fixture_files("invalid");
    assert_eq!(files.len(), expected.len(), "every invalid fixture needs a line in expected.tsv");
    let mut failures = Vec::new();
    for ex in &expected {
        let text = std::fs::read_to_string(&ex.path).expect("read");
        let report = nurbs_patch::validate_json(&text).expect("parses");
        let got = summary(&report);
        let want = (ex.attribute.clone(), ex.index, ex.kind.clone());
        if got != [want.clone()] {
            failures.push(format!("{}: want {want:?}, got {got:?}", ex.path.display()));
        }
    }
    assert!(failures.is_empty(), "{} fixtures:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn cli_exits_1_and_names_the_attribute() {
    for ex in expected_invalid() {
        let run = cli(&["validate", ex.path.to_str().expect("utf-8 path")], None);
        let name = ex.path.display();
        assert_eq!(run.code, 1, "{name}: {}", run.stderr);
        let needle = match ex.index {
            Some(i) => format!("error: {}[{i}]: ", ex.attribute),
            None => format!("error: {}: ", ex.attribute),
        };
        assert!(run.stderr.contains(&needle), "{name}: want {needle:?} in {:?}", run.stderr);
        assert!(run.stdout.is_empty(), "{name}: stdout {:?}", run.stdout);
    }
}

#[test]
fn unreadable_input_exits_2() {
    let files = fixture_files("unreadable");
    assert!(files.len() >= 10);
    for path in files {
        let bytes = std::fs::read(&path).expect("read");
        let text = String::from_utf8(bytes).expect("utf-8");
        assert!(nurbs_patch::validate_json(&text).is_err(), "{}", path.display());
        let run = cli(&["validate", path.to_str().expect("utf-8 path")], None);
        assert_eq!(run.code, 2, "{}: {}", path.display(), run.stderr);
        assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
        assert!(run.stderr.starts_with("error: "), "{}", run.stderr);
    }
}

#[test]
fn kind_names_are_variant_names() {
    let r = nurbs_patch::validate_json(r#"{"nu": 4.5}"#).expect("parses");
    assert_eq!(kind_name(&r.errors[0]), "NotAnInteger");
}
