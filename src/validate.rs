//! Validation: [`RawPatch`] to [`Patch`], every rule of the specification and of DECISIONS.md,
//! every problem collected at once.
//!
//! One check function per rule. Checks that depend on an earlier one (the range needs the knot
//! vector, a loop's closure needs its curves) run only when that earlier one passed, so a single
//! mistake gives a single error, not a cascade.

use glam::{DVec3, DVec4};

use crate::error::{
    ParseError, Report, ValidationError, ValidationErrorKind as K, Warning, WarningKind,
};
use crate::limits;
use crate::model::{Interval, KnotVector, Patch, RawPatch, Sense, Surface, TrimCurve, TrimLoop};

/// The D6 closure tolerance, relative to the active range's diagonal.
pub const LOOP_CLOSURE_TOLERANCE: f64 = 1e-6;

impl Patch {
    /// Parses and validates JSON text in the attribute form.
    ///
    /// # Errors
    /// [`crate::Error::Parse`] if the text is not a JSON object; [`crate::Error::Invalid`] with
    /// every problem otherwise.
    pub fn from_json(text: &str) -> Result<Patch, crate::Error> {
        let (raw, errors) = crate::json::raw_from_json_str(text)?;
        Ok(validate_raw(raw, errors)?)
    }

    /// Validates an already-parsed JSON value in the attribute form.
    ///
    /// # Errors
    /// As [`Patch::from_json`].
    pub fn from_value(value: &serde_json::Value) -> Result<Patch, crate::Error> {
        let (raw, errors) = crate::json::raw_from_value(value)?;
        Ok(validate_raw(raw, errors)?)
    }

    /// Validates a raw patch.
    ///
    /// # Errors
    /// A [`Report`] with every problem.
    pub fn from_raw(raw: RawPatch) -> Result<Patch, Report> {
        validate_raw(raw, Vec::new())
    }

    /// The attribute form as pretty JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        crate::json::raw_to_json_string(&self.raw)
    }
}

/// Parses and validates JSON text, returning the full report (valid or not).
///
/// # Errors
/// [`ParseError`] only when the text is not a JSON object.
pub fn validate_json(text: &str) -> Result<Report, ParseError> {
    let (raw, errors) = crate::json::raw_from_json_str(text)?;
    Ok(report_of(validate_raw(raw, errors)))
}

/// Validates an already-parsed JSON value, returning the full report.
///
/// # Errors
/// [`ParseError`] only when the value is not an object.
pub fn validate_value(value: &serde_json::Value) -> Result<Report, ParseError> {
    let (raw, errors) = crate::json::raw_from_value(value)?;
    Ok(report_of(validate_raw(raw, errors)))
}

fn report_of(r: Result<Patch, Report>) -> Report {
    match r {
        Ok(p) => Report { errors: Vec::new(), warnings: p.warnings },
        Err(r) => r,
    }
}

/// Runs every rule on `raw`; `errors` holds problems already found while reading it.
///
/// # Errors
/// A [`Report`] with every problem (and the warnings found so far).
pub fn validate_raw(raw: RawPatch, errors: Vec<ValidationError>) -> Result<Patch, Report> {
    let mut v = Validator { errors, warnings: Vec::new() };
    let surface = v.surface(&raw);
    let loops = v.trims(&raw, surface.as_ref());
    if !v.errors.is_empty() {
        return Err(Report { errors: v.errors, warnings: v.warnings });
    }
    let (Some(surface), Some(loops)) = (surface, loops) else {
        // Unreachable in practice: a missing part always records an error.
        return Err(Report { errors: v.errors, warnings: v.warnings });
    };
    let mut patch = Patch { surface, loops, raw, warnings: v.warnings };
    let (errs, warns) = crate::trim::check_loops(&patch);
    patch.warnings.extend(warns);
    if !errs.is_empty() {
        return Err(Report { errors: errs, warnings: patch.warnings });
    }
    Ok(patch)
}

struct Validator {
    errors: Vec<ValidationError>,
    warnings: Vec<Warning>,
}

impl Validator {
    fn err(&mut self, attr: &str, index: Option<usize>, kind: K) {
        self.errors.push(ValidationError::new(attr, index, kind));
    }

    /// An integer-valued count >= `min` and <= `max`.
    fn count(&mut self, attr: &str, index: Option<usize>, value: f64, min: usize, max: usize) -> Option<usize> {
        if !value.is_finite() {
            self.err(attr, index, K::NotFinite);
            return None;
        }
        if value.fract() != 0.0 {
            self.err(attr, index, K::NotAnInteger { value });
            return None;
        }
        if value < min as f64 {
            self.err(attr, index, K::TooSmall { value, min });
            return None;
        }
        if value > max as f64 {
            self.err(
                attr,
                index,
                K::LimitExceeded { what: "for this count", value: value as u128, limit: max as u128 },
            );
            return None;
        }
        Some(value as usize)
    }

    fn required_count(&mut self, attr: &str, value: Option<f64>, min: usize, max: usize) -> Option<usize> {
        match value {
            None => {
                self.err(attr, None, K::Missing);
                None
            }
            Some(x) => self.count(attr, None, x, min, max),
        }
    }

    /// Finite, non-decreasing, multiplicity <= order. Reports with `base` added to indices.
    fn knots(&mut self, attr: &str, base: usize, knots: &[f64], order: usize) -> bool {
        let mut ok = true;
        for (i, &k) in knots.iter().enumerate() {
            if !k.is_finite() {
                self.err(attr, Some(base + i), K::NotFinite);
                ok = false;
            }
        }
        if !ok {
            return false;
        }
        for i in 1..knots.len() {
            if knots[i] < knots[i - 1] {
                self.err(attr, Some(base + i), K::KnotsDecreasing { value: knots[i], previous: knots[i - 1] });
                ok = false;
            }
        }
        if !ok {
            return false;
        }
        let mut i = 0;
        while i < knots.len() {
            let mut j = i + 1;
            while j < knots.len() && knots[j] == knots[i] {
                j += 1;
            }
            if j - i > order {
                self.err(
                    attr,
                    Some(base + i),
                    K::KnotMultiplicity { value: knots[i], multiplicity: j - i, order },
                );
                ok = false;
            }
            i = j;
        }
        ok
    }

    fn surface(&mut self, raw: &RawPatch) -> Option<Surface> {
        let nu = self.required_count("nu", raw.nu, 2, limits::MAX_COUNT);
        let nv = self.required_count("nv", raw.nv, 2, limits::MAX_COUNT);
        let uorder = self.required_count("uorder", raw.uorder, 2, limits::MAX_ORDER);
        let vorder = self.required_count("vorder", raw.vorder, 2, limits::MAX_ORDER);
        if let (Some(nu), Some(nv)) = (nu, nv) {
            if nu.checked_mul(nv).is_none_or(|c| c > limits::MAX_CONTROL_POINTS) {
                self.err(
                    "nu",
                    None,
                    K::LimitExceeded {
                        what: "control points (nu * nv)",
                        value: nu as u128 * nv as u128,
                        limit: limits::MAX_CONTROL_POINTS as u128,
                    },
                );
                return None;
            }
        }
        let uk = self.axis("u", nu, uorder, raw.uknot.as_deref(), raw.umin, raw.umax);
        let vk = self.axis("v", nv, vorder, raw.vknot.as_deref(), raw.vmin, raw.vmax);
        let ctrl = self.control_points(raw, nu, nv);
        let ((u, urange), (v, vrange), (ctrl, rational)) = (uk?, vk?, ctrl?);
        Some(Surface { u, v, ctrl, rational, urange, vrange })
    }

    /// Knot vector and active range along one direction (`dir` is "u" or "v").
    fn axis(
        &mut self,
        dir: &str,
        n: Option<usize>,
        order: Option<usize>,
        knots: Option<&[f64]>,
        min: Option<f64>,
        max: Option<f64>,
    ) -> Option<(KnotVector, Interval)> {
        let kattr = format!("{dir}knot");
        let (nattr, oattr) = (format!("n{dir}"), format!("{dir}order"));
        let (minattr, maxattr) = (format!("{dir}min"), format!("{dir}max"));
        for (attr, x) in [(&minattr, min), (&maxattr, max)] {
            if let Some(x) = x {
                if !x.is_finite() {
                    self.err(attr, None, K::NotFinite);
                }
            }
        }
        let Some(knots) = knots else {
            self.err(&kattr, None, K::Missing);
            return None;
        };
        let (n, order) = (n?, order?);
        let expected = n + order;
        if knots.len() != expected {
            self.err(
                &kattr,
                None,
                K::WrongLength { expected, actual: knots.len(), rule: format!("{nattr} + {oattr}") },
            );
            return None;
        }
        if !self.knots(&kattr, 0, knots, order) {
            return None;
        }
        let kv = KnotVector::from_declared(n, order, knots);
        if n < order {
            self.warnings.push(Warning::new(
                nattr.clone(),
                None,
                WarningKind::ReducedOrder { declared: order, effective: n },
            ));
        }
        let valid = kv.valid_range();
        let p = kv.order - 1;
        if valid.min >= valid.max {
            self.err(
                &kattr,
                None,
                K::BadRange {
                    detail: format!(
                        "the valid parameter range [{kattr}[{p}], {kattr}[{n}]] = [{}, {}] is empty{}",
                        valid.min,
                        valid.max,
                        if n < order { " (with the reduced order of DECISIONS D5)" } else { "" }
                    ),
                },
            );
            return None;
        }
        let lo = min.filter(|x| x.is_finite()).unwrap_or(valid.min);
        let hi = max.filter(|x| x.is_finite()).unwrap_or(valid.max);
        if min.is_some_and(|x| !x.is_finite()) || max.is_some_and(|x| !x.is_finite()) {
            return None;
        }
        let mut ok = true;
        if min.is_some() && lo < valid.min {
            self.err(
                &minattr,
                None,
                K::BadRange { detail: format!("{minattr} = {lo} must be at least {kattr}[{p}] = {}", valid.min) },
            );
            ok = false;
        }
        if max.is_some() && hi > valid.max {
            self.err(
                &maxattr,
                None,
                K::BadRange { detail: format!("{maxattr} = {hi} must be at most {kattr}[{n}] = {}", valid.max) },
            );
            ok = false;
        }
        if ok && lo >= hi {
            let attr = if min.is_some() { &minattr } else { &maxattr };
            self.err(
                attr,
                None,
                K::BadRange { detail: format!("{minattr} = {lo} must be less than {maxattr} = {hi}") },
            );
            ok = false;
        }
        ok.then_some((kv, Interval::new(lo, hi)))
    }

    fn control_points(&mut self, raw: &RawPatch, nu: Option<usize>, nv: Option<usize>) -> Option<(Vec<DVec4>, bool)> {
        let (attr, values, stride, rational) = match (&raw.p, &raw.pw) {
            (Some(_), Some(_)) => {
                self.err(
                    "Pw",
                    None,
                    K::ControlPoints { detail: "give exactly one of P and Pw, not both".into() },
                );
                return None;
            }
            (None, None) => {
                self.err(
                    "P",
                    None,
                    K::ControlPoints { detail: "control points are missing: give P (xyz) or Pw (xyzw)".into() },
                );
                return None;
            }
            (Some(p), None) => ("P", p, 3usize, false),
            (None, Some(pw)) => ("Pw", pw, 4usize, true),
        };
        let (nu, nv) = (nu?, nv?);
        let expected = nu * nv * stride;
        if values.len() != expected {
            let rule = if rational { "4 * nu * nv" } else { "3 * nu * nv" };
            self.err(attr, None, K::WrongLength { expected, actual: values.len(), rule: rule.into() });
            return None;
        }
        let mut ok = true;
        for (i, &x) in values.iter().enumerate() {
            if !x.is_finite() {
                self.err(attr, Some(i), K::NotFinite);
                ok = false;
            } else if rational && i % 4 == 3 && x <= 0.0 {
                self.err(attr, Some(i), K::NonPositiveWeight { value: x });
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let pts = values
            .chunks_exact(stride)
            .map(|c| if rational { DVec4::new(c[0], c[1], c[2], c[3]) } else { DVec4::new(c[0], c[1], c[2], 1.0) })
            .collect();
        Some((pts, rational))
    }

    fn trims(&mut self, raw: &RawPatch, surface: Option<&Surface>) -> Option<Vec<TrimLoop>> {
        let t = &raw.trim;
        if !t.any_present() {
            return Some(Vec::new());
        }
        let all: [(&'static str, bool); 11] = [
            ("trimcurves.nloops", t.nloops.is_some()),
            ("trimcurves.ncurves", t.ncurves.is_some()),
            ("trimcurves.n", t.n.is_some()),
            ("trimcurves.order", t.order.is_some()),
            ("trimcurves.knot", t.knot.is_some()),
            ("trimcurves.min", t.min.is_some()),
            ("trimcurves.max", t.max.is_some()),
            ("trimcurves.u", t.u.is_some()),
            ("trimcurves.v", t.v.is_some()),
            ("trimcurves.w", t.w.is_some()),
            ("trimcurves.sense", t.sense.is_some()),
        ];
        let missing: Vec<&'static str> = all.iter().filter(|(_, p)| !p).map(|(n, _)| *n).collect();
        if !missing.is_empty() {
            let attr = missing[0];
            self.err(attr, None, K::TrimIncomplete { missing });
            return None;
        }
        let (Some(nloops), Some(ncurves), Some(ns), Some(orders), Some(knots), Some(mins), Some(maxs), Some(us), Some(vs), Some(ws), Some(senses)) = (
            t.nloops, &t.ncurves, &t.n, &t.order, &t.knot, &t.min, &t.max, &t.u, &t.v, &t.w, &t.sense,
        ) else {
            return None;
        };
        let nloops = self.count("trimcurves.nloops", None, nloops, 0, limits::MAX_TRIM_LOOPS)?;
        let mut ok = true;
        // Per-loop arrays.
        if ncurves.len() != nloops {
            self.err(
                "trimcurves.ncurves",
                None,
                K::WrongLength { expected: nloops, actual: ncurves.len(), rule: "one per loop: trimcurves.nloops".into() },
            );
            ok = false;
        }
        let mut senses_ok = Vec::new();
        if senses.len() != nloops {
            self.err(
                "trimcurves.sense",
                None,
                K::WrongLength { expected: nloops, actual: senses.len(), rule: "one per loop: trimcurves.nloops".into() },
            );
            ok = false;
        } else {
            for (i, &s) in senses.iter().enumerate() {
                if s == 0.0 {
                    senses_ok.push(Sense::KeepInside);
                } else if s == 1.0 {
                    senses_ok.push(Sense::KeepOutside);
                } else if !s.is_finite() {
                    self.err("trimcurves.sense", Some(i), K::NotFinite);
                    ok = false;
                } else {
                    self.err("trimcurves.sense", Some(i), K::BadSense { value: s });
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        let mut counts = Vec::with_capacity(nloops);
        let mut total = 0usize;
        for (i, &c) in ncurves.iter().enumerate() {
            match self.count("trimcurves.ncurves", Some(i), c, 1, limits::MAX_TRIM_CURVES) {
                Some(c) => {
                    total = total.saturating_add(c);
                    counts.push(c);
                }
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        if total > limits::MAX_TRIM_CURVES {
            self.err(
                "trimcurves.ncurves",
                None,
                K::LimitExceeded { what: "trim curves", value: total as u128, limit: limits::MAX_TRIM_CURVES as u128 },
            );
            return None;
        }
        // Per-curve arrays.
        for (attr, arr) in [
            ("trimcurves.n", ns),
            ("trimcurves.order", orders),
            ("trimcurves.min", mins),
            ("trimcurves.max", maxs),
        ] {
            if arr.len() != total {
                self.err(
                    attr,
                    None,
                    K::WrongLength { expected: total, actual: arr.len(), rule: "one per curve: the sum of trimcurves.ncurves".into() },
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let mut cn = Vec::with_capacity(total);
        let mut co = Vec::with_capacity(total);
        for i in 0..total {
            cn.push(self.count("trimcurves.n", Some(i), ns[i], 2, limits::MAX_TRIM_CONTROL_POINTS));
            co.push(self.count("trimcurves.order", Some(i), orders[i], 2, limits::MAX_ORDER));
            for (attr, arr) in [("trimcurves.min", mins), ("trimcurves.max", maxs)] {
                if !arr[i].is_finite() {
                    self.err(attr, Some(i), K::NotFinite);
                    ok = false;
                }
            }
        }
        let (Some(cn), Some(co)) = (cn.into_iter().collect::<Option<Vec<usize>>>(), co.into_iter().collect::<Option<Vec<usize>>>()) else {
            return None;
        };
        let npts: usize = cn.iter().fold(0usize, |a, &b| a.saturating_add(b));
        let nknots: usize = cn.iter().zip(&co).fold(0usize, |a, (&n, &o)| a.saturating_add(n + o));
        if npts > limits::MAX_TRIM_CONTROL_POINTS {
            self.err(
                "trimcurves.n",
                None,
                K::LimitExceeded { what: "trim control points", value: npts as u128, limit: limits::MAX_TRIM_CONTROL_POINTS as u128 },
            );
            return None;
        }
        if knots.len() != nknots {
            self.err(
                "trimcurves.knot",
                None,
                K::WrongLength { expected: nknots, actual: knots.len(), rule: "the sum of trimcurves.n + trimcurves.order over curves".into() },
            );
            ok = false;
        }
        for (attr, arr) in [("trimcurves.u", us), ("trimcurves.v", vs), ("trimcurves.w", ws)] {
            if arr.len() != npts {
                self.err(
                    attr,
                    None,
                    K::WrongLength { expected: npts, actual: arr.len(), rule: "the sum of trimcurves.n".into() },
                );
                ok = false;
            } else {
                for (i, &x) in arr.iter().enumerate() {
                    if !x.is_finite() {
                        self.err(attr, Some(i), K::NotFinite);
                        ok = false;
                    } else if attr == "trimcurves.w" && x <= 0.0 {
                        self.err(attr, Some(i), K::NonPositiveWeight { value: x });
                        ok = false;
                    }
                }
            }
        }
        if !ok {
            return None;
        }
        // Build the curves.
        let mut curves = Vec::with_capacity(total);
        let (mut koff, mut poff) = (0usize, 0usize);
        for i in 0..total {
            let (n, o) = (cn[i], co[i]);
            let kslice = &knots[koff..koff + n + o];
            let good = self.knots("trimcurves.knot", koff, kslice, o);
            if good {
                let kv = KnotVector::from_declared(n, o, kslice);
                if n < o {
                    self.warnings.push(Warning::new(
                        "trimcurves.n",
                        Some(i),
                        WarningKind::ReducedOrder { declared: o, effective: n },
                    ));
                }
                let valid = kv.valid_range();
                let (tmin, tmax) = (mins[i], maxs[i]);
                let mut cok = true;
                if tmin >= tmax {
                    self.err(
                        "trimcurves.min",
                        Some(i),
                        K::BadRange { detail: format!("curve {i}: min = {tmin} must be less than max = {tmax}") },
                    );
                    cok = false;
                }
                if tmin < valid.min || tmin > valid.max {
                    self.err(
                        "trimcurves.min",
                        Some(i),
                        K::BadRange {
                            detail: format!("curve {i}: min = {tmin} lies outside the curve's valid range [{}, {}]", valid.min, valid.max),
                        },
                    );
                    cok = false;
                }
                if tmax < valid.min || tmax > valid.max {
                    self.err(
                        "trimcurves.max",
                        Some(i),
                        K::BadRange {
                            detail: format!("curve {i}: max = {tmax} lies outside the curve's valid range [{}, {}]", valid.min, valid.max),
                        },
                    );
                    cok = false;
                }
                if cok {
                    let ctrl = (0..n)
                        .map(|k| DVec3::new(us[poff + k], vs[poff + k], ws[poff + k]))
                        .collect();
                    curves.push(Some(TrimCurve { knots: kv, ctrl, range: Interval::new(tmin, tmax) }));
                } else {
                    curves.push(None);
                }
            } else {
                curves.push(None);
            }
            koff += n + o;
            poff += n;
        }
        let Some(curves) = curves.into_iter().collect::<Option<Vec<TrimCurve>>>() else {
            return None;
        };
        // Group into loops and check closure.
        let tol = surface.map(|s| LOOP_CLOSURE_TOLERANCE * s.range_diagonal());
        let mut loops = Vec::with_capacity(nloops);
        let mut it = curves.into_iter();
        for (l, &c) in counts.iter().enumerate() {
            let lc: Vec<TrimCurve> = it.by_ref().take(c).collect();
            if let Some(tol) = tol {
                for k in 0..lc.len() {
                    let next = (k + 1) % lc.len();
                    let end = lc[k].point(lc[k].range.max);
                    let start = lc[next].point(lc[next].range.min);
                    let gap = end.distance(start);
                    if !(gap <= tol) {
                        self.err(
                            "trimcurves",
                            None,
                            K::LoopGap {
                                lp: l,
                                curve: k,
                                next,
                                end: (end.x, end.y),
                                start: (start.x, start.y),
                                gap,
                                tolerance: tol,
                            },
                        );
                    }
                }
            }
            loops.push(TrimLoop { curves: lc, sense: senses_ok[l] });
        }
        Some(loops)
    }
}
