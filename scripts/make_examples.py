#!/usr/bin/env python3
"""Writes the bundled example patches in examples/patches/ and the validation test fixtures in
tests/fixtures/ (run from the repo root)."""
import copy, json, math, os, shutil

OUT = "examples/patches"
S = math.sqrt(0.5)


def dump(name, d):
    with open(os.path.join(OUT, name), "w") as f:
        json.dump(d, f, indent=1)
        f.write("\n")


def clamped(n, order, lo=0.0, hi=1.0):
    inner = n - order
    return [lo] * order + [lo + (hi - lo) * (k + 1) / (inner + 1) for k in range(inner)] + [hi] * order


def circle(cx, cy, r):
    """Exact rational quadratic circle, 9 control points, homogeneous (u*w, v*w, w), CCW."""
    pts = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1), (1, 0)]
    ws = [1, S, 1, S, 1, S, 1, S, 1]
    u = [(cx + r * x) * w for (x, _), w in zip(pts, ws)]
    v = [(cy + r * y) * w for (_, y), w in zip(pts, ws)]
    knot = [0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1]
    return dict(n=9, order=3, knot=knot, min=0, max=1, u=u, v=v, w=ws)


def polygon(pts):
    """A closed polyline as one order-2 curve."""
    pts = pts + [pts[0]]
    n = len(pts)
    knot = [0] + list(range(n)) + [n - 1]
    return dict(n=n, order=2, knot=knot, min=0, max=n - 1,
                u=[p[0] for p in pts], v=[p[1] for p in pts], w=[1] * n)


def trims(loops):
    """loops: list of (sense, [curve dicts])."""
    t = {k: [] for k in ["ncurves", "n", "order", "knot", "min", "max", "u", "v", "w", "sense"]}
    for sense, curves in loops:
        t["ncurves"].append(len(curves))
        t["sense"].append(sense)
        for c in curves:
            for k in ["n", "order", "min", "max"]:
                t[k].append(c[k])
            for k in ["knot", "u", "v", "w"]:
                t[k].extend(c[k])
    d = {"trimcurves.nloops": len(loops)}
    d.update({"trimcurves." + k: v for k, v in t.items()})
    return d


def grid(nu, nv, f):
    P = []
    for i in range(nv):
        for j in range(nu):
            P.extend(f(j / (nu - 1), i / (nv - 1)))
    return P


def wavy(x, y):
    return [x * 4, y * 4, 0.6 * math.sin(math.pi * x) * math.cos(math.pi * (y - 0.3))]


def main():
    dump("bilinear.json", {
        "nu": 2, "nv": 2, "uorder": 2, "vorder": 2,
        "uknot": [0, 0, 1, 1], "vknot": [0, 0, 1, 1],
        "P": [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1],
    })
    bicubic = {
        "nu": 6, "nv": 6, "uorder": 4, "vorder": 4,
        "uknot": clamped(6, 4), "vknot": clamped(6, 4),
        "P": [round(x, 6) for x in grid(6, 6, wavy)],
    }
    dump("bicubic.json", bicubic)
    # Exact quarter cylinder, radius 1, height 2: rational quadratic in u, linear in v.
    pw = []
    for z in (0.0, 2.0):
        for (x, y), w in zip([(1, 0), (1, 1), (0, 1)], [1, S, 1]):
            pw.extend([x * w, y * w, z * w, w])
    dump("quarter-cylinder.json", {
        "nu": 3, "nv": 2, "uorder": 3, "vorder": 2,
        "uknot": [0, 0, 0, 1, 1, 1], "vknot": [0, 0, 1, 1], "Pw": pw,
    })
    trimmed = dict(bicubic)
    trimmed.update(trims([
        (0, [polygon([(0.05, 0.05), (0.95, 0.08), (0.92, 0.95), (0.08, 0.9)])]),
        (1, [circle(0.5, 0.5, 0.2)]),
    ]))
    dump("trimmed-bicubic.json", trimmed)


# ---------------------------------------------------------------------------------------------
# Validation fixtures: tests/fixtures/valid/*.json must validate; each tests/fixtures/invalid/*.json
# breaks exactly one rule, and tests/fixtures/invalid/expected.tsv says which attribute (index,
# error kind) must be named. tests/fixtures/unreadable/* must exit 2 (not JSON / not an object).

FIX = "tests/fixtures"


def base_trimmed():
    """A 4x4 bicubic with two loops: a square made of 4 linear curves (sense 0, curves 0-3,
    knots at offsets 0, 4, 8, 12) and a circular hole (sense 1, curve 4, knots at offset 16)."""
    d = {
        "nu": 4, "nv": 4, "uorder": 4, "vorder": 4,
        "uknot": [0, 0, 0, 0, 1, 1, 1, 1], "vknot": [0, 0, 0, 0, 1, 1, 1, 1],
        "P": grid(4, 4, lambda x, y: [x, y, 0.25 * x * y]),
    }
    sq = [(0.1, 0.1), (0.9, 0.1), (0.9, 0.9), (0.1, 0.9)]
    edges = []
    for k in range(4):
        (a, b), (c, e) = sq[k], sq[(k + 1) % 4]
        edges.append(dict(n=2, order=2, knot=[0, 0, 1, 1], min=0, max=1, u=[a, c], v=[b, e], w=[1, 1]))
    d.update(trims([(0, edges), (1, [circle(0.5, 0.5, 0.2)])]))
    return d


def base_plain():
    return {
        "nu": 4, "nv": 3, "uorder": 4, "vorder": 3,
        "uknot": [0, 0, 0, 0, 1, 1, 1, 1], "vknot": [0, 0, 0, 1, 1, 1],
        "P": grid(4, 3, lambda x, y: [x, y, x * x - y]),
    }


def rational_plain():
    d = base_plain()
    P = d.pop("P")
    pw = []
    for k in range(0, len(P), 3):
        w = 0.5 + 0.25 * ((k // 3) % 3)
        pw.extend([P[k] * w, P[k + 1] * w, P[k + 2] * w, w])
    d["Pw"] = pw
    return d


def edit(d, **kw):
    """A copy of d with keys set (None deletes); '__' in a name stands for 'trimcurves.'."""
    d = copy.deepcopy(d)
    for k, v in kw.items():
        k = k.replace("__", "trimcurves.")
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return d


def setitem(d, key, index, value):
    d = copy.deepcopy(d)
    d[key.replace("__", "trimcurves.")][index] = value
    return d


def valid_fixtures():
    T, B = base_trimmed(), base_plain()
    unclamped = edit(B, uknot=[0, 1, 2, 3, 4, 5, 6, 7], vknot=[0, 0.5, 1, 1.5, 2, 2.5])
    yield "bilinear", {"nu": 2, "nv": 2, "uorder": 2, "vorder": 2, "uknot": [0, 0, 1, 1],
                       "vknot": [0, 0, 1, 1], "P": [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1]}
    yield "plain-bicubic-biquadratic", B
    yield "rational", rational_plain()
    yield "trimmed-square-and-hole", T
    yield "counts-as-floats", edit(B, nu=4.0, nv=3.0, uorder=4.0, vorder=3.0)
    yield "counts-as-floats-trim", edit(T, **{"__nloops": 2.0, "__ncurves": [4.0, 1.0],
                                              "__sense": [0.0, 1.0]})
    yield "unclamped-default-range", unclamped           # D4: [uknot[3], uknot[4]] = [3, 4]
    yield "unclamped-explicit-range", edit(unclamped, umin=3, umax=4, vmin=1, vmax=1.5)
    yield "non-uniform-knots", edit(B, uknot=[0, 0, 0, 0, 0.2, 1, 1, 1, 1], nu=5,
                                    P=grid(5, 3, lambda x, y: [x, y, 0]))
    yield "range-restricted", edit(B, umin=0.25, umax=0.75, vmin=0.1, vmax=0.9)
    yield "umin-alone", edit(B, umin=0.5)
    yield "vmax-alone", edit(B, vmax=0.5)
    yield "range-equal-to-knot-ends", edit(B, umin=0, umax=1, vmin=0, vmax=1)
    yield "interior-crease-order-minus-1", edit(B, nu=7, uknot=[0, 0, 0, 0, .5, .5, .5, 1, 1, 1, 1],
                                                P=grid(7, 3, lambda x, y: [x, y, abs(x - .5)]))
    yield "interior-multiplicity-equal-order", edit(B, nu=8, uknot=[0] * 4 + [.5] * 4 + [1] * 4,
                                                    P=grid(8, 3, lambda x, y: [x, y, 0]))
    yield "nu-less-than-uorder", edit(B, nu=2, uknot=[0, 0, 0, 0, 1, 1],   # D5: warning on nu
                                      P=grid(2, 3, lambda x, y: [x, y, 0]))
    yield "nu-and-nv-less-than-order", {"nu": 2, "nv": 3, "uorder": 5, "vorder": 4,
                                        "uknot": [0, 0, .3, .6, 1, 1, 1], "vknot": [0, 0, 0, .5, 1, 1, 1],
                                        "P": grid(2, 3, lambda x, y: [x, y, x * y])}
    yield "no-trim-nloops-zero", edit(B, **{"__nloops": 0, "__ncurves": [], "__n": [], "__order": [],
                                            "__knot": [], "__min": [], "__max": [], "__u": [], "__v": [],
                                            "__w": [], "__sense": []})
    c = circle(0.5, 0.5, 0.3)
    yield "trim-rational-circle-island", edit(B, **trims([(0, [c])]))
    lin = dict(n=2, order=4, knot=[0, 0, 0.5, 0.5, 1, 1], min=0, max=1)   # D5 on a trim curve
    tri = [dict(lin, u=[.2, .8], v=[.2, .2], w=[1, 1]), dict(lin, u=[.8, .5], v=[.2, .8], w=[1, 1]),
           dict(lin, u=[.5, .2], v=[.8, .2], w=[1, 1])]
    yield "trim-n-less-than-order", edit(B, **trims([(0, tri)]))
    yield "trim-clockwise-hole", edit(B, **trims([(1, [polygon([(.3, .3), (.3, .7), (.7, .7), (.7, .3)])])]))
    part = dict(n=3, order=2, knot=[0, 0, 1, 2, 2], min=0.5, max=2)        # starts mid-curve
    yield "trim-min-max-inside-knots", edit(B, **trims([(0, [
        dict(part, u=[0, .2, .8], v=[.2, .2, .2], w=[1, 1, 1]),
        dict(n=2, order=2, knot=[0, 0, 1, 1], min=0, max=1, u=[.8, .5], v=[.2, .8], w=[1, 1]),
        dict(n=2, order=2, knot=[0, 0, 1, 1], min=0, max=1, u=[1.0, .2], v=[1.6, .4], w=[2, 2])])]))
    # homogeneous: with w = 3 the point is (u/3, v/3), so scale u and v by 3 as well
    fix = edit(B, **trims([(0, [dict(polygon([(.6, .6), (2.4, .6), (1.5, 2.4)]), w=[3, 3, 3, 3])])]))
    yield "trim-homogeneous-coordinates", fix
    yield "trim-loop-reaching-outside-range", edit(B, **trims([(1, [polygon([(-.5, -.5), (.5, -.5), (.5, .5), (-.5, .5)])])]))
    yield "nested-islands", edit(B, **trims([(0, [polygon([(.05, .05), (.95, .05), (.95, .95), (.05, .95)])]),
                                             (1, [circle(.5, .5, .3)]), (0, [circle(.5, .5, .1)])]))
    yield "large-values-within-limits", edit(B, P=[x * 1e11 for x in B["P"]],
                                             uknot=[x * 1e11 for x in B["uknot"]])
    yield "gap-within-tolerance", setitem(T, "__u", 1, 0.9 + 1e-9)   # 1e-6 of the diagonal is 1.4e-6
    # Warnings only (D6): a lone sense-0 loop outside the range keeps nothing.
    yield "empty-kept-region", edit(B, **trims([(0, [polygon([(2, 2), (3, 2), (3, 3), (2, 3)])])]))
    yield "loops-crossing-each-other", edit(B, **trims([(1, [polygon([(.1, .1), (.6, .1), (.6, .6), (.1, .6)])]),
                                                        (1, [polygon([(.4, .4), (.9, .4), (.9, .9), (.4, .9)])])]))


def invalid_fixtures():
    """(name, patch or raw text, attribute, index or None, error kind)."""
    T, B, R = base_trimmed(), base_plain(), rational_plain()
    unclamped = edit(B, uknot=[0, 1, 2, 3, 4, 5, 6, 7])
    for label, v, kind in [("4.5", 4.5, "NotAnInteger"), ("negative", -5, "TooSmall"), ("1", 1, "TooSmall"),
                           ("0", 0, "TooSmall"), ("string", "4", "WrongType"), ("true", True, "WrongType"),
                           ("array", [4], "WrongType"), ("object", {"n": 4}, "WrongType"),
                           ("1e9", 1e9, "LimitExceeded"), ("1e300", 1e300, "NumberTooLarge")]:
        yield f"nu-{label}", edit(B, nu=v), "nu", None, kind
    yield "nu-missing", edit(B, nu=None), "nu", None, "Missing"
    yield "nu-null", B | {"nu": None}, "nu", None, "WrongType"
    yield "nv-4.5", edit(B, nv=4.5), "nv", None, "NotAnInteger"
    yield "uorder-1", edit(B, uorder=1), "uorder", None, "TooSmall"
    yield "uorder-2.5", edit(B, uorder=2.5), "uorder", None, "NotAnInteger"
    yield "uorder-too-large", edit(B, uorder=40), "uorder", None, "LimitExceeded"
    yield "vorder-missing", edit(B, vorder=None), "vorder", None, "Missing"
    yield "vorder-string", edit(B, vorder="3"), "vorder", None, "WrongType"
    yield "nu-nv-too-many-points", edit(B, nu=4096, nv=4096), "nu", None, "LimitExceeded"
    yield "uknot-missing", edit(B, uknot=None), "uknot", None, "Missing"
    yield "uknot-too-short", edit(B, uknot=[0, 0, 0, 0, 1, 1, 1]), "uknot", None, "WrongLength"
    yield "uknot-too-long", edit(B, uknot=[0, 0, 0, 0, .5, 1, 1, 1, 1]), "uknot", None, "WrongLength"
    yield "uknot-decreasing", edit(B, uknot=[0, 0, 0, 0.8, 0.7, 1, 1, 1]), "uknot", 4, "KnotsDecreasing"
    yield "vknot-decreasing", edit(B, vknot=[0, 0, 0, 1, 1, 0.9]), "vknot", 5, "KnotsDecreasing"
    yield "uknot-multiplicity-above-order", edit(B, uknot=[0, 0, 0, 0, 0, 1, 1, 1]), "uknot", 0, "KnotMultiplicity"
    yield "uknot-interior-multiplicity-above-order", edit(B, nu=9, uknot=[0] * 4 + [.5] * 5 + [1] * 4,
                                                          P=grid(9, 3, lambda x, y: [x, y, 0])), "uknot", 4, "KnotMultiplicity"
    yield "uknot-all-equal", edit(B, uknot=[1] * 8), "uknot", 0, "KnotMultiplicity"
    yield "uknot-empty-valid-range", edit(B, uknot=[0, 0, 0, .5, .5, 1, 1, 1]), "uknot", 4, "BadRange"
    yield "uknot-string-entry", setitem(B, "uknot", 2, "0"), "uknot", 2, "WrongType"
    yield "uknot-null-entry", setitem(B, "uknot", 5, None), "uknot", 5, "WrongType"
    yield "uknot-nested-array", setitem(B, "uknot", 1, [0]), "uknot", 1, "WrongType"
    yield "uknot-not-an-array", edit(B, uknot=0.5), "uknot", None, "WrongType"
    yield "uknot-too-large-value", edit(B, uknot=[0, 0, 0, 0, 1, 1, 1, 1e300]), "uknot", 7, "NumberTooLarge"
    yield "nu-disagrees-with-uknot-and-P", edit(B, nu=5), "nu", None, "CountMismatch"
    yield "nv-disagrees-with-vknot-and-P", edit(B, nv=2), "nv", None, "CountMismatch"
    yield "vknot-missing", edit(B, vknot=None), "vknot", None, "Missing"
    yield "umin-below-knot", edit(B, umin=-0.1), "umin", None, "BadRange"
    yield "umax-above-knot", edit(B, umax=1.5), "umax", None, "BadRange"
    yield "vmin-below-knot", edit(B, vmin=-1), "vmin", None, "BadRange"
    yield "vmax-above-knot", edit(B, vmax=2), "vmax", None, "BadRange"
    yield "umin-equals-umax", edit(B, umin=0.5, umax=0.5), "umin", None, "BadRange"
    yield "umin-greater-than-umax", edit(B, umin=0.7, umax=0.3), "umin", None, "BadRange"
    yield "vmin-greater-than-vmax", edit(B, vmin=0.7, vmax=0.3), "vmin", None, "BadRange"
    yield "umin-alone-at-end", edit(B, umin=1), "umin", None, "BadRange"
    yield "umax-alone-at-start", edit(B, umax=0), "umax", None, "BadRange"
    yield "umin-unclamped-full-extent", edit(unclamped, umin=0), "umin", None, "BadRange"   # D4
    yield "umax-unclamped-full-extent", edit(unclamped, umax=7), "umax", None, "BadRange"
    red = edit(B, nu=2, uknot=[0, .1, .2, .8, .9, 1], P=grid(2, 3, lambda x, y: [x, y, 0]))  # D5: [.1, .9]
    yield "umin-below-reduced-order-range", edit(red, umin=0.05), "umin", None, "BadRange"
    yield "umax-above-reduced-order-range", edit(red, umax=0.95), "umax", None, "BadRange"
    yield "umin-string", edit(B, umin="0"), "umin", None, "WrongType"
    yield "umax-array", edit(B, umax=[1]), "umax", None, "WrongType"
    yield "P-missing-and-Pw-missing", edit(B, P=None), "P", None, "ControlPoints"
    yield "P-and-Pw-both", edit(B, Pw=R["Pw"]), "Pw", None, "ControlPoints"
    yield "P-too-short", edit(B, P=B["P"][:-1]), "P", None, "WrongLength"
    yield "P-too-long", edit(B, P=B["P"] + [0, 0, 0]), "P", None, "WrongLength"
    yield "P-string-entry", setitem(B, "P", 4, "x"), "P", 4, "WrongType"
    yield "P-boolean-entry", setitem(B, "P", 0, False), "P", 0, "WrongType"
    yield "P-nested-points", edit(B, P=[B["P"][k:k + 3] for k in range(0, 36, 3)]), "P", None, "WrongType"
    yield "P-object", edit(B, P={"x": 1}), "P", None, "WrongType"
    yield "P-too-large-value", setitem(B, "P", 7, 1e200), "P", 7, "NumberTooLarge"
    yield "Pw-zero-weight", setitem(R, "Pw", 7, 0), "Pw", 7, "NonPositiveWeight"
    yield "Pw-negative-weight", setitem(R, "Pw", 19, -1), "Pw", 19, "NonPositiveWeight"
    yield "Pw-tiny-weight", setitem(R, "Pw", 3, 1e-300), "Pw", 3, "WeightTooSmall"
    yield "Pw-three-per-point", edit(R, Pw=B["P"]), "Pw", None, "WrongLength"
    yield "unknown-key-uknots", edit(B, uknots=B["uknot"]), "uknots", None, "UnknownAttribute"
    yield "unknown-key-nloops", edit(B, nloops=0), "nloops", None, "UnknownAttribute"
    yield "unknown-key-colour", edit(B, colour="red"), "colour", None, "UnknownAttribute"
    yield "unknown-key-case-pw", edit(B, P=None, pw=R["Pw"]), "pw", None, "UnknownAttribute"
    # Trim curves.
    yield "trim-only-nloops", edit(B, **{"__nloops": 1}), "trimcurves.ncurves", None, "TrimIncomplete"
    yield "trim-sense-missing", edit(T, **{"__sense": None}), "trimcurves.sense", None, "TrimIncomplete"
    yield "trim-nloops-missing", edit(T, **{"__nloops": None}), "trimcurves.nloops", None, "TrimIncomplete"
    yield "trim-nloops-1.5", edit(T, **{"__nloops": 1.5}), "trimcurves.nloops", None, "NotAnInteger"
    yield "trim-nloops-negative", edit(T, **{"__nloops": -1}), "trimcurves.nloops", None, "TooSmall"
    yield "trim-nloops-string", edit(T, **{"__nloops": "2"}), "trimcurves.nloops", None, "WrongType"
    yield "trim-nloops-huge", edit(T, **{"__nloops": 1e12}), "trimcurves.nloops", None, "LimitExceeded"
    yield "trim-nloops-disagrees", edit(T, **{"__nloops": 3}), "trimcurves.nloops", None, "CountMismatch"
    yield "trim-ncurves-too-long", edit(T, **{"__ncurves": [4, 1, 1]}), "trimcurves.ncurves", None, "WrongLength"
    yield "trim-sense-too-long", edit(T, **{"__sense": [0, 1, 1]}), "trimcurves.sense", None, "WrongLength"
    yield "trim-ncurves-zero-entry", edit(T, **{"__ncurves": [5, 0]}), "trimcurves.ncurves", 1, "TooSmall"
    yield "trim-ncurves-fraction", edit(T, **{"__ncurves": [4, 1.5]}), "trimcurves.ncurves", 1, "NotAnInteger"
    yield "trim-ncurves-sum-disagrees", edit(T, **{"__ncurves": [3, 1]}), "trimcurves.ncurves", None, "CountMismatch"
    yield "trim-n-entry-disagrees", setitem(T, "__n", 1, 3), "trimcurves.n", None, "CountMismatch"
    yield "trim-order-entry-changes-knot-count", setitem(T, "__order", 1, 3), "trimcurves.knot", None, "WrongLength"
    yield "trim-ncurves-huge", edit(T, **{"__ncurves": [1e6, 1]}), "trimcurves.ncurves", 0, "LimitExceeded"
    yield "trim-n-length", edit(T, **{"__n": [2, 2, 2, 2]}), "trimcurves.n", None, "WrongLength"
    yield "trim-n-one", setitem(T, "__n", 1, 1), "trimcurves.n", 1, "TooSmall"
    yield "trim-n-fraction", setitem(T, "__n", 4, 9.5), "trimcurves.n", 4, "NotAnInteger"
    yield "trim-n-string", setitem(T, "__n", 0, "2"), "trimcurves.n", 0, "WrongType"
    yield "trim-order-one", setitem(T, "__order", 2, 1), "trimcurves.order", 2, "TooSmall"
    yield "trim-order-too-large", setitem(T, "__order", 2, 33), "trimcurves.order", 2, "LimitExceeded"
    yield "trim-order-length", edit(T, **{"__order": [2, 2, 2, 2, 3, 3]}), "trimcurves.order", None, "WrongLength"
    yield "trim-knot-length", edit(T, **{"__knot": T["trimcurves.knot"][:-1]}), "trimcurves.knot", None, "WrongLength"
    yield "trim-knot-decreasing-curve-4", setitem(T, "__knot", 16 + 4, 0.1), "trimcurves.knot", 20, "KnotsDecreasing"
    yield "trim-knot-decreasing-curve-1", setitem(T, "__knot", 4 + 2, -1), "trimcurves.knot", 6, "KnotsDecreasing"
    yield "trim-knot-multiplicity", setitem(T, "__knot", 16 + 3, 0), "trimcurves.knot", 16, "KnotMultiplicity"
    yield "trim-knot-empty-range", edit(T, **{"__knot": T["trimcurves.knot"][:4] + [0, 0, 0, 0] + T["trimcurves.knot"][8:]}),\
        "trimcurves.knot", 4, "KnotMultiplicity"
    yield "trim-knot-string", setitem(T, "__knot", 3, "1"), "trimcurves.knot", 3, "WrongType"
    yield "trim-min-equals-max", setitem(T, "__min", 2, 1), "trimcurves.min", 2, "BadRange"
    yield "trim-min-greater-than-max", edit(T, **{"__min": [0, 0, 0, 0, 0.6], "__max": [1, 1, 1, 1, 0.4]}), "trimcurves.min", 4, "BadRange"
    yield "trim-min-below-knots", setitem(T, "__min", 1, -0.5), "trimcurves.min", 1, "BadRange"
    yield "trim-max-above-knots", setitem(T, "__max", 4, 1.5), "trimcurves.max", 4, "BadRange"
    yield "trim-min-length", edit(T, **{"__min": [0, 0, 0, 0]}), "trimcurves.min", None, "WrongLength"
    yield "trim-max-length", edit(T, **{"__max": [1] * 6}), "trimcurves.max", None, "WrongLength"
    yield "trim-u-length", edit(T, **{"__u": T["trimcurves.u"][:-1]}), "trimcurves.u", None, "WrongLength"
    yield "trim-v-length", edit(T, **{"__v": T["trimcurves.v"] + [0]}), "trimcurves.v", None, "WrongLength"
    yield "trim-w-length", edit(T, **{"__w": T["trimcurves.w"][:3]}), "trimcurves.w", None, "WrongLength"
    yield "trim-w-zero", setitem(T, "__w", 9, 0), "trimcurves.w", 9, "NonPositiveWeight"
    yield "trim-w-negative", setitem(T, "__w", 2, -1), "trimcurves.w", 2, "NonPositiveWeight"
    yield "trim-u-string", setitem(T, "__u", 0, "0.1"), "trimcurves.u", 0, "WrongType"
    yield "trim-u-too-large", setitem(T, "__u", 10, 1e300), "trimcurves.u", 10, "NumberTooLarge"
    yield "trim-sense-2", setitem(T, "__sense", 1, 2), "trimcurves.sense", 1, "BadSense"
    yield "trim-sense-negative", setitem(T, "__sense", 0, -1), "trimcurves.sense", 0, "BadSense"
    yield "trim-sense-half", setitem(T, "__sense", 1, 0.5), "trimcurves.sense", 1, "BadSense"
    yield "trim-sense-string", setitem(T, "__sense", 1, "1"), "trimcurves.sense", 1, "WrongType"
    yield "trim-sense-length", edit(T, **{"__sense": [0]}), "trimcurves.sense", None, "WrongLength"
    yield "trim-sense-not-array", edit(T, **{"__sense": 0}), "trimcurves.sense", None, "WrongType"
    yield "trim-loop-gap", setitem(T, "__u", 1, 0.91), "trimcurves", None, "LoopGap"
    yield "trim-loop-not-closed", setitem(T, "__v", 7, 0.8), "trimcurves", None, "LoopGap"
    open_circle = copy.deepcopy(T)
    open_circle["trimcurves.max"][4] = 0.75       # the circle stops at three quarters
    yield "trim-single-curve-loop-open", open_circle, "trimcurves", None, "LoopGap"
    yield "trim-loop-crosses-itself", edit(B, **trims([(0, [polygon([(.2, .2), (.8, .8), (.8, .2), (.2, .8)])])])), \
        "trimcurves", None, "SelfIntersection"
    yield "trim-gap-above-tolerance", setitem(T, "__u", 1, 0.9 + 1e-5), "trimcurves", None, "LoopGap"
    # Raw text fixtures (JSON that a dict cannot express).
    yield "duplicate-key", '{"nu": 4, "nu": 4, ' + json.dumps(B)[1:].replace('"nu": 4, ', '', 1), "nu", None, "Duplicate"
    yield "overflowing-number-1e999", json.dumps(edit(B, umax=1)).replace('"umax": 1', '"umax": 1e999'), \
        "umax", None, "NumberOverflow"
    yield "deeply-nested-array", json.dumps(B).replace('"P": [', '"P": [' + "[" * 300 + "]" * 300 + ", ", 1), "P", 0, "WrongType"
    yield "overflowing-number-in-array", json.dumps(B).replace('"uknot": [0, 0, 0, 0, 1', '"uknot": [0, 0, 0, 0, 1e400'), "uknot", 4, "NumberOverflow"


def unreadable_fixtures():
    yield "empty.json", ""
    yield "not-json.json", "nu = 4\n"
    yield "truncated.json", json.dumps(base_plain())[:-20]
    yield "trailing-comma.json", '{"nu": 4,}'
    yield "top-level-array.json", "[" + json.dumps(base_plain()) + "]"
    yield "top-level-number.json", "4"
    yield "top-level-string.json", '"nu"'
    yield "top-level-null.json", "null"
    yield "nan-literal.json", '{"nu": NaN}'
    yield "infinity-literal.json", '{"nu": Infinity}'
    yield "single-quotes.json", "{'nu': 4}"
    yield "two-objects.json", "{} {}"
    yield "comment.json", '// a patch\n{"nu": 4}'


def fixtures():
    for sub in ["valid", "invalid", "unreadable"]:
        d = os.path.join(FIX, sub)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
    for name, d in valid_fixtures():
        with open(os.path.join(FIX, "valid", name + ".json"), "w") as f:
            json.dump(d, f)
            f.write("\n")
    rows = ["# file\tattribute\tindex\tkind   (index '-' = none). Each file breaks exactly one rule."]
    for name, d, attr, index, kind in invalid_fixtures():
        with open(os.path.join(FIX, "invalid", name + ".json"), "w") as f:
            f.write(d if isinstance(d, str) else json.dumps(d))
            f.write("\n")
        rows.append(f"{name}.json\t{attr}\t{'-' if index is None else index}\t{kind}")
    with open(os.path.join(FIX, "invalid", "expected.tsv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    for name, text in unreadable_fixtures():
        with open(os.path.join(FIX, "unreadable", name), "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
    fixtures()
