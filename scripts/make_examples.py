#!/usr/bin/env python3
"""Writes the bundled example patches in examples/patches/ (run from the repo root)."""
import json, math, os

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


if __name__ == "__main__":
    main()
