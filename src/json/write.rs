//! Writing the attribute form: a [`RawPatch`] as JSON, keys in canonical order.

use serde_json::{Map, Number, Value};

use super::ATTRIBUTE_NAMES;
use crate::model::RawPatch;

/// A number as JSON: integral values without `.0` (so counts read `4`), others in their shortest
/// round-trip form; non-finite values (impossible in a validated patch) become `null`.
fn num(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::Number(Number::from(x as i64))
    } else {
        Number::from_f64(x).map_or(Value::Null, Value::Number)
    }
}

fn arr(xs: &[f64]) -> Value {
    Value::Array(xs.iter().map(|&x| num(x)).collect())
}

/// The attribute form of a raw patch as a JSON object, keys in canonical order
/// ([`ATTRIBUTE_NAMES`]); absent attributes are left out.
#[must_use]
pub fn raw_to_value(raw: &RawPatch) -> Value {
    let t = &raw.trim;
    let scalars = [
        ("nu", raw.nu),
        ("nv", raw.nv),
        ("uorder", raw.uorder),
        ("vorder", raw.vorder),
        ("umin", raw.umin),
        ("umax", raw.umax),
        ("vmin", raw.vmin),
        ("vmax", raw.vmax),
        ("trimcurves.nloops", t.nloops),
    ];
    let arrays = [
        ("uknot", &raw.uknot),
        ("vknot", &raw.vknot),
        ("P", &raw.p),
        ("Pw", &raw.pw),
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
    let mut m = Map::new();
    for name in ATTRIBUTE_NAMES {
        if let Some((_, Some(x))) = scalars.iter().find(|(k, _)| *k == name) {
            m.insert(name.into(), num(*x));
        } else if let Some((_, Some(xs))) = arrays.iter().find(|(k, _)| *k == name) {
            m.insert(name.into(), arr(xs));
        }
    }
    Value::Object(m)
}

/// The attribute form of a raw patch as pretty JSON text (keys in canonical order).
#[must_use]
pub fn raw_to_json_string(raw: &RawPatch) -> String {
    serde_json::to_string_pretty(&raw_to_value(raw)).unwrap_or_default()
}
