#!/usr/bin/env python3
"""Writes the tessellation workloads to examples/patches/ (run from the repo root):

- w3-trimmed-8x8.json: W3, the benchmark patch: an 8x8 bicubic with clamped non-uniform knots,
  an outer quadrilateral loop (sense 0) and an exact rational circle hole (sense 1).
- untrimmed-8x8.json: the same surface without trim curves.
- trimmed-10x10-3loops.json: a 10x10 bicubic with an outer loop, a circle hole and an island
  inside the hole (three loops, three nesting levels).
"""
import json, math, os

OUT = "examples/patches"
S = math.sqrt(0.5)


def dump(name, d):
    with open(os.path.join(OUT, name), "w") as f:
        json.dump(d, f, indent=1)
        f.write("\n")


def circle(cx, cy, r):
    """Exact rational quadratic circle, 9 control points, homogeneous (u*w, v*w, w)."""
    pts = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1), (1, 0)]
    ws = [1, S, 1, S, 1, S, 1, S, 1]
    u = [(cx + r * x) * w for (x, _), w in zip(pts, ws)]
    v = [(cy + r * y) * w for (_, y), w in zip(pts, ws)]
    knot = [0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1]
    return dict(n=9, order=3, knot=knot, min=0, max=1, u=u, v=v, w=ws)


def polygon(pts):
    pts = pts + [pts[0]]
    n = len(pts)
    knot = [0] + list(range(n)) + [n - 1]
    return dict(n=n, order=2, knot=knot, min=0, max=n - 1,
                u=[p[0] for p in pts], v=[p[1] for p in pts], w=[1] * n)


def trims(loops):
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


def greville(knots, order, n):
    return [sum(knots[i + 1:i + order]) / (order - 1) for i in range(n)]


def surface(n, uknot, vknot, f):
    gu, gv = greville(uknot, 4, n), greville(vknot, 4, n)
    P = []
    for i in range(n):
        for j in range(n):
            P.extend(f(gu[j], gv[i]))
    return {"nu": n, "nv": n, "uorder": 4, "vorder": 4, "uknot": uknot, "vknot": vknot, "P": P}


def bumps(x, y):
    z = 1.1 * math.sin(3.1 * x + 0.4) * math.cos(2.7 * y - 0.3) + 0.25 * x * y
    return [round(4 * x, 6), round(3 * y + 0.3 * x, 6), round(z, 6)]


def main():
    uk = [0, 0, 0, 0, 0.12, 0.3, 0.55, 0.8, 1, 1, 1, 1]
    vk = [0, 0, 0, 0, 0.2, 0.4, 0.65, 0.85, 1, 1, 1, 1]
    base = surface(8, uk, vk, bumps)
    dump("untrimmed-8x8.json", base)
    w3 = dict(base)
    w3.update(trims([
        (0, [polygon([(0.04, 0.06), (0.95, 0.03), (0.97, 0.92), (0.07, 0.96)])]),
        (1, [circle(0.52, 0.47, 0.22)]),
    ]))
    dump("w3-trimmed-8x8.json", w3)
    uk10 = [0, 0, 0, 0, 0.1, 0.22, 0.35, 0.5, 0.62, 0.75, 1, 1, 1, 1]
    big = surface(10, uk10, uk10, lambda x, y: [6 * x, 6 * y, 0.8 * math.sin(3 * x) * math.sin(2.5 * y + 0.5)])
    big.update(trims([
        (0, [polygon([(0.02, 0.02), (0.98, 0.05), (0.96, 0.97), (0.5, 0.9), (0.03, 0.95)])]),
        (1, [circle(0.5, 0.48, 0.3)]),
        (0, [circle(0.5, 0.48, 0.12)]),
    ]))
    dump("trimmed-10x10-3loops.json", big)


if __name__ == "__main__":
    main()
