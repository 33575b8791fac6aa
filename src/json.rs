//! The attribute form as JSON (DECISIONS D1): JSON text or an already-parsed
//! [`serde_json::Value`] to a [`RawPatch`], and back.
//!
//! Reading collects type errors (a string where a count belongs, a nested array, an unknown key)
//! as [`ValidationError`]s naming the attribute; only text that is not JSON, or whose top level is
//! not an object, is a [`ParseError`].

use serde_json::{Map, Number, Value};

use crate::error::{ParseError, ValidationError, ValidationErrorKind};
use crate::limits;
use crate::model::{RawPatch, RawTrim};

/// Every attribute name of the `nurbs` node, in canonical order.
pub const ATTRIBUTE_NAMES: [&str; 23] = [
    "nu",
    "nv",
    "uorder",
    "vorder",
    "uknot",
    "vknot",
    "umin",
    "umax",
    "vmin",
    "vmax",
    "P",
    "Pw",
    "trimcurves.nloops",
    "trimcurves.ncurves",
    "trimcurves.n",
    "trimcurves.order",
    "trimcurves.knot",
    "trimcurves.min",
    "trimcurves.max",
    "trimcurves.u",
    "trimcurves.v",
    "trimcurves.w",
    "trimcurves.sense",
];

/// Whether an attribute holds a single number (as opposed to a flat array).
fn is_scalar(name: &str) -> bool {
    matches!(
        name,
        "nu" | "nv" | "uorder" | "vorder" | "umin" | "umax" | "vmin" | "vmax" | "trimcurves.nloops"
    )
}

/// Parses JSON text into a raw patch plus the type errors found on the way.
///
/// # Errors
/// [`ParseError`] if the text is too large, not JSON, or not a JSON object.
pub fn raw_from_json_str(text: &str) -> Result<(RawPatch, Vec<ValidationError>), ParseError> {
    if text.len() > limits::MAX_INPUT_BYTES {
        return Err(ParseError::TooLarge { bytes: text.len(), limit: limits::MAX_INPUT_BYTES });
    }
    let value: Value = serde_json::from_str(text).map_err(|e| ParseError::Json {
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    raw_from_value(&value)
}

/// Converts an already-parsed JSON value into a raw patch plus the type errors found on the way.
///
/// # Errors
/// [`ParseError::NotAnObject`] if the value is not an object.
pub fn raw_from_value(value: &Value) -> Result<(RawPatch, Vec<ValidationError>), ParseError> {
    let map = match value {
        Value::Object(m) => m,
        other => return Err(ParseError::NotAnObject { found: type_name(other) }),
    };
    let mut raw = RawPatch::default();
    let mut errors = Vec::new();
    for (key, val) in map {
        let Some(name) = ATTRIBUTE_NAMES.iter().copied().find(|n| *n == key) else {
            errors.push(ValidationError::new(
                key.clone(),
                None,
                ValidationErrorKind::UnknownAttribute { suggestion: suggest(key) },
            ));
            continue;
        };
        if is_scalar(name) {
            if let Some(x) = scalar(name, val, &mut errors) {
                *scalar_slot(&mut raw, name) = Some(x);
            }
        } else if let Some(xs) = array(name, val, &mut errors) {
            *array_slot(&mut raw, name) = Some(xs);
        }
    }
    Ok((raw, errors))
}

fn scalar(name: &str, val: &Value, errors: &mut Vec<ValidationError>) -> Option<f64> {
    match val {
        Value::Number(n) => match n.as_f64() {
            Some(x) => Some(x),
            None => {
                errors.push(ValidationError::new(name, None, ValidationErrorKind::NotFinite));
                None
            }
        },
        Value::Array(a) if a.len() == 1 && a[0].is_number() => {
            errors.push(ValidationError::new(
                name,
                None,
                ValidationErrorKind::WrongType {
                    expected: "a single number",
                    found: "an array of one number".to_string(),
                },
            ));
            None
        }
        other => {
            errors.push(ValidationError::new(
                name,
                None,
                ValidationErrorKind::WrongType {
                    expected: "a number",
                    found: type_phrase(other),
                },
            ));
            None
        }
    }
}

fn array(name: &str, val: &Value, errors: &mut Vec<ValidationError>) -> Option<Vec<f64>> {
    let Value::Array(items) = val else {
        errors.push(ValidationError::new(
            name,
            None,
            ValidationErrorKind::WrongType {
                expected: "a flat array of numbers",
                found: type_phrase(val),
            },
        ));
        return None;
    };
    if items.len() > limits::MAX_ARRAY_LEN {
        errors.push(ValidationError::new(
            name,
            None,
            ValidationErrorKind::LimitExceeded {
                what: "array values",
                value: items.len() as u128,
                limit: limits::MAX_ARRAY_LEN as u128,
            },
        ));
        return None;
    }
    let mut out = Vec::with_capacity(items.len());
    let mut bad = 0usize;
    for (i, item) in items.iter().enumerate() {
        match item {
            Value::Number(n) if n.as_f64().is_some() => out.push(n.as_f64().unwrap_or(0.0)),
            other => {
                // Report the first few bad entries; a million strings need not be a million lines.
                if bad < 8 {
                    let kind = if matches!(other, Value::Array(_)) {
                        ValidationErrorKind::WrongType {
                            expected: "a number (arrays are flat: no nested arrays)",
                            found: type_phrase(other),
                        }
                    } else {
                        ValidationErrorKind::WrongType {
                            expected: "a number",
                            found: type_phrase(other),
                        }
                    };
                    errors.push(ValidationError::new(name, Some(i), kind));
                }
                bad += 1;
            }
        }
    }
    (bad == 0).then_some(out)
}

fn scalar_slot<'a>(raw: &'a mut RawPatch, name: &str) -> &'a mut Option<f64> {
    match name {
        "nu" => &mut raw.nu,
        "nv" => &mut raw.nv,
        "uorder" => &mut raw.uorder,
        "vorder" => &mut raw.vorder,
        "umin" => &mut raw.umin,
        "umax" => &mut raw.umax,
        "vmin" => &mut raw.vmin,
        "vmax" => &mut raw.vmax,
        _ => &mut raw.trim.nloops,
    }
}

fn array_slot<'a>(raw: &'a mut RawPatch, name: &str) -> &'a mut Option<Vec<f64>> {
    let t: &mut RawTrim = &mut raw.trim;
    match name {
        "uknot" => &mut raw.uknot,
        "vknot" => &mut raw.vknot,
        "P" => &mut raw.p,
        "Pw" => &mut raw.pw,
        "trimcurves.ncurves" => &mut t.ncurves,
        "trimcurves.n" => &mut t.n,
        "trimcurves.order" => &mut t.order,
        "trimcurves.knot" => &mut t.knot,
        "trimcurves.min" => &mut t.min,
        "trimcurves.max" => &mut t.max,
        "trimcurves.u" => &mut t.u,
        "trimcurves.v" => &mut t.v,
        "trimcurves.w" => &mut t.w,
        _ => &mut t.sense,
    }
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn type_phrase(v: &Value) -> String {
    match v {
        Value::String(s) if s.len() <= 20 => format!("the string {s:?}"),
        other => type_name(other).to_string(),
    }
}

/// The nearest attribute name to `key`, if it is close enough to be a likely typo.
#[must_use]
pub fn suggest(key: &str) -> Option<&'static str> {
    let lower = key.to_ascii_lowercase();
    let mut best: Option<(usize, &'static str)> = None;
    for name in ATTRIBUTE_NAMES {
        let d = levenshtein(&lower, &name.to_ascii_lowercase());
        // Also accept a missing "trimcurves." prefix, e.g. `nloops`.
        let d = d.min(
            name.strip_prefix("trimcurves.")
                .map(|s| levenshtein(&lower, s) + 1)
                .unwrap_or(usize::MAX),
        );
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, name));
        }
    }
    let (d, name) = best?;
    let allowed = (name.len().max(key.len()) / 3).max(2);
    (d <= allowed).then_some(name)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != *cb);
            cur[j + 1] = (prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

fn num(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::Number(Number::from(x as i64))
    } else {
        Number::from_f64(x).map_or(Value::Null, Value::Number)
    }
}

fn arr(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| num_float(x)).collect())
}

/// Floats keep their shortest round-trip form; integral floats are written without `.0`.
fn num_float(x: f64) -> Value {
    num(x)
}

/// The attribute form of a raw patch as a JSON object, keys in canonical order.
#[must_use]
pub fn raw_to_value(raw: &RawPatch) -> Value {
    let mut m = Map::new();
    let scalars = [
        ("nu", raw.nu),
        ("nv", raw.nv),
        ("uorder", raw.uorder),
        ("vorder", raw.vorder),
    ];
    for (k, v) in scalars {
        if let Some(x) = v {
            m.insert(k.into(), num(x));
        }
    }
    for (k, v) in [("uknot", &raw.uknot), ("vknot", &raw.vknot)] {
        if let Some(xs) = v {
            m.insert(k.into(), arr(xs));
        }
    }
    for (k, v) in [("umin", raw.umin), ("umax", raw.umax), ("vmin", raw.vmin), ("vmax", raw.vmax)] {
        if let Some(x) = v {
            m.insert(k.into(), num(x));
        }
    }
    for (k, v) in [("P", &raw.p), ("Pw", &raw.pw)] {
        if let Some(xs) = v {
            m.insert(k.into(), arr(xs));
        }
    }
    let t = &raw.trim;
    if let Some(x) = t.nloops {
        m.insert("trimcurves.nloops".into(), num(x));
    }
    let arrays = [
        ("trimcurves.ncurves", &t.ncurves),
        ("trimcurves.n", &t.n),
        ("trimcurves.order", &t.order),
        ("trimcurves.knot", &t.knot),
        ("trimcurves.min", &t.min),
        ("trimcurves.max", &t.max),
        ("trimcurves.u", &t.u),
        ("trimcurves.v", &t.v),
        ("trimcurves.w", &t.w),
        ("trimcurves.sense", &t.sense),
    ];
    for (k, v) in arrays {
        if let Some(xs) = v {
            m.insert(k.into(), arr(xs));
        }
    }
    Value::Object(m)
}

/// The attribute form of a raw patch as pretty JSON text.
#[must_use]
pub fn raw_to_json_string(raw: &RawPatch) -> String {
    serde_json::to_string_pretty(&raw_to_value(raw)).unwrap_or_default()
}
