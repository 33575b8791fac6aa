//! Unit tests of the JSON reader and writer.

use super::*;

fn errs(text: &str) -> Vec<ValidationError> {
    raw_from_json_str(text).expect("parses").1
}

#[test]
fn overflowing_literal_names_its_attribute() {
    let e = errs(r#"{"P": [0, 1e999, -2e400], "umin": 1E+999, "s": "1e999"}"#);
    let k: Vec<_> = e.iter().map(|e| (e.attribute.as_str(), e.index)).collect();
    assert_eq!(
        k,
        [("P", Some(1)), ("P", Some(2)), ("umin", None), ("s", None)]
    );
    assert!(matches!(&e[0].kind, K::NumberOverflow { literal } if literal == "1e999"));
}

#[test]
fn not_json_or_not_object_is_a_parse_error() {
    for t in [
        "",
        "{",
        "[1,2]",
        "4",
        "null",
        "\"x\"",
        "{\"nu\": 1e999",
        "{} {}",
    ] {
        assert!(raw_from_json_str(t).is_err(), "{t:?}");
    }
    assert!(matches!(
        raw_from_json_str("[1]"),
        Err(ParseError::NotAnObject { found: "an array" })
    ));
}

#[test]
fn byte_order_mark_is_ignored() {
    assert!(raw_from_json_str("\u{feff}{\"nu\": 2}").is_ok());
}

#[test]
fn duplicate_key_is_reported() {
    let e = errs(r#"{"nu": 2, "nu": 3}"#);
    assert_eq!(e.len(), 1);
    assert_eq!((e[0].attribute.as_str(), &e[0].kind), ("nu", &K::Duplicate));
}

#[test]
fn suggestions() {
    assert_eq!(suggest("uknots"), Some("uknot"));
    assert_eq!(suggest("nloops"), Some("trimcurves.nloops"));
    assert_eq!(suggest("trimcurves.sence"), Some("trimcurves.sense"));
    assert_eq!(suggest("p"), Some("P"));
    assert_eq!(suggest("PW"), Some("Pw"));
    assert_eq!(suggest("U_ORDER"), Some("uorder"));
    assert_eq!(suggest("colour"), None);
    assert_eq!(suggest("x"), None);
    assert_eq!(suggest("nx"), Some("nu"));
    assert_eq!(suggest("trim.nloops"), Some("trimcurves.nloops"));
    assert_eq!(suggest("vknots"), Some("vknot"));
    assert_eq!(suggest("u_min"), Some("umin"));
}

#[test]
fn value_and_text_agree() {
    let text = r#"{"nu": 2, "P": [1, "x", [2]], "Pw": 3, "umin": [0.5], "foo": null}"#;
    let v: Value = serde_json::from_str(text).unwrap();
    assert_eq!(
        raw_from_json_str(text).unwrap(),
        raw_from_value(&v).unwrap()
    );
}

#[test]
fn round_trip_in_canonical_order() {
    let text = r#"{"vknot": [0, 0, 1, 1], "nu": 2, "P": [0.5, 1e-7, 3]}"#;
    let (raw, e) = raw_from_json_str(text).unwrap();
    assert!(e.is_empty());
    let out = raw_to_json_string(&raw);
    assert!(out.find("\"nu\"").unwrap() < out.find("\"vknot\"").unwrap());
    assert!(out.find("\"vknot\"").unwrap() < out.find("\"P\"").unwrap());
    assert_eq!(raw_from_json_str(&out).unwrap().0, raw);
}
