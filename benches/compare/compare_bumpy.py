#!/usr/bin/env python3
"""The issue's bumpy W3-like workload (#14): the 8x8 bicubic of scripts/bench-workloads.mjs (the
"bumpier variant" of W3 that scripts/bench-node.mjs and benches/pkg_native.rs tessellate:
z = 1.5 sin(0.9 j) cos(0.7 i) over [0, 10]^2, clamped non-uniform knots), trimmed as W3 (a
quadrilateral outer loop and an exact rational circle hole, `w3()`) and untrimmed
(`bicubic8x8()`), T = 1e-3 of the control box diagonal (`w3Tolerance()`, our default tolerance).

- ours: the release CLI at T (`--runs` processes; the tessellate() wall time from its stderr line);
- OCCT (occt_w3.build_face: the same B-spline surface, pcurves, face), angular 0.5, linear
  deflection tuned by mesher_occt.tune until check_mesh's dense deviation is within T, and at
  deflection T as is (BRepMesh's own meaning of T) for reference; median of `--runs` meshings;
- every mesh measured by check_mesh.measure (numpy, independent of both meshers): the dense
  deviation |lerp(P) - S(lerp(uv))| (what our tolerance bounds, and what OCCT's own
  Poly_Triangulation::Deflection() reports) and, beside it, projected_deviation() (the distance
  from the same points to the surface itself, through their foot points), and OCCT tuned by
  either; tune() with stall=True (it stops once 3 rounds improved the deviation by less than
  10 %: on the untrimmed patch the dense check never passes, and 12 halvings of d ran out of
  memory at 20 GB).

Usage: compare_bumpy.py [--bin target/release/nurbs-patch] [--out target/compare/bumpy] [--runs 41]
Run from the repository root with the venv's python (node writes the patches). Prints a table.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)

import check_mesh  # noqa: E402
import mesher_occt  # noqa: E402
import occt_w3  # noqa: E402

CASES = [("W3 bumpier, trimmed (quad + circle hole)", "w3.json"), ("same bicubic, untrimmed", "bicubic8x8.json")]


def write_patches(out):
    """scripts/bench-workloads.mjs's writeWorkloads(out): w3.json, bicubic8x8.json, w3.tolerance, ..."""
    mod = "file://" + os.path.join(ROOT, "scripts", "bench-workloads.mjs")
    subprocess.run(["node", "--input-type=module", "-e",
                    f"const m = await import({json.dumps(mod)}); m.writeWorkloads({json.dumps(out)});"], check=True)
    with open(os.path.join(out, "w3.tolerance")) as f:
        return float(f.read())


def projected_deviation(surf, mesh, grid=16, iters=8):
    """The geometric counterpart of check_mesh.dense_deviation: the same barycentric grid, but the
    distance from each interpolated 3D point to the surface (its foot point by Gauss-Newton from
    S(lerped uv), finite-difference derivatives, (u, v) kept in the range), not to S(lerped uv).
    It differs from the dense check where the parametrisation is not linear along a triangle
    (a straight boundary edge with non-uniform speed deviates 0 here, its chord's parametric
    offset there)."""
    import numpy as np

    P, UV, I = check_mesh.mesh_arrays(mesh)
    (u0, u1), (v0, v1) = (surf.uk[surf.p], surf.uk[surf.nu]), (surf.vk[surf.q], surf.vk[surf.nv])
    bary = np.array([(i, j, grid - i - j) for i in range(grid + 1) for j in range(grid + 1 - i)], float) / grid
    worst, h = 0.0, 1e-6
    for start in range(0, I.shape[0], 512):
        tri = I[start : start + 512]
        uv = np.einsum("gk,tkd->tgd", bary, UV[tri]).reshape(-1, 2)
        x = np.einsum("gk,tkd->tgd", bary, P[tri]).reshape(-1, 3)
        for _ in range(iters):
            s = surf.evaluate(uv[:, 0], uv[:, 1])
            su = (surf.evaluate(np.minimum(uv[:, 0] + h, u1), uv[:, 1]) - surf.evaluate(np.maximum(uv[:, 0] - h, u0), uv[:, 1])) / (
                np.minimum(uv[:, 0] + h, u1) - np.maximum(uv[:, 0] - h, u0))[:, None]
            sv = (surf.evaluate(uv[:, 0], np.minimum(uv[:, 1] + h, v1)) - surf.evaluate(uv[:, 0], np.maximum(uv[:, 1] - h, v0))) / (
                np.minimum(uv[:, 1] + h, v1) - np.maximum(uv[:, 1] - h, v0))[:, None]
            r = s - x
            a, b, c = np.sum(su * su, 1), np.sum(su * sv, 1), np.sum(sv * sv, 1)
            gu, gv = np.sum(su * r, 1), np.sum(sv * r, 1)
            det = a * c - b * b
            ok = det > 1e-300
            du = np.where(ok, -(c * gu - b * gv) / np.where(ok, det, 1), 0)
            dv = np.where(ok, -(a * gv - b * gu) / np.where(ok, det, 1), 0)
            uv = np.stack([np.clip(uv[:, 0] + du, u0, u1), np.clip(uv[:, 1] + dv, v0, v1)], 1)
        d = np.linalg.norm(surf.evaluate(uv[:, 0], uv[:, 1]) - x, axis=1)
        worst = max(worst, float(d.max()))
    return worst


def ours(binary, patch_path, T, out, runs):
    times, cpu = [], []
    for _ in range(runs):
        r = subprocess.run([binary, "mesh", patch_path, "--tolerance", repr(T), "--format", "json", "-o", out],
                           capture_output=True, text=True, check=True)
        times += [float(x) for x in re.findall(r"([0-9.]+) ms", r.stderr)[-1:]]
    with open(out) as f:
        mesh = json.load(f)
    return mesh, {"ms": statistics.median(times), "ms_min": min(times), "stderr": r.stderr.strip()}


def occt_timed(face, d, runs):
    walls, cpus = [], []
    for _ in range(runs):
        w, c = mesher_occt.mesh_shape(face, d)
        walls.append(w)
        cpus.append(c)
    return {"ms": statistics.median(walls) * 1e3, "ms_min": min(walls) * 1e3,
            "cpu_ms": statistics.median(cpus) * 1e3, "cpu_ms_min": min(cpus) * 1e3}


def row(label, patch, mesh, T, timing, extra=""):
    m = check_mesh.measure(patch, mesh, tol=T)
    m["projected_over_T"] = projected_deviation(check_mesh.Surface(patch), mesh) / T
    sides = [x for x in (m["boundary_mesh_to_exact_edge_over_T"], m["boundary_exact_edge_to_mesh_over_T"]) if x is not None]
    b = f"{max(sides):.3f}" if sides else "–"  # untrimmed: no trim edges to measure against
    cpu = f"{timing['cpu_ms']:.2f} / {timing['cpu_ms_min']:.2f}" if "cpu_ms" in timing else "–"
    return (f"| {label} | {m['triangles']} | {m['dense_deviation_over_T']:.3f} | {m['projected_over_T']:.3f} | "
            f"{b} | {m['inverted_triangles']} | {timing['ms']:.2f} / {timing['ms_min']:.2f} | {cpu} |{extra}"), m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "nurbs-patch"))
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "compare", "bumpy"))
    ap.add_argument("--runs", type=int, default=41)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    T_js = write_patches(a.out)
    with open("/proc/loadavg") as f:
        load_before = " ".join(f.read().split()[:3])
    lines, figures = [], {}
    for label, name in CASES:
        path = os.path.join(a.out, name)
        with open(path) as f:
            patch = json.load(f)
        T = occt_w3.default_tolerance(patch)
        assert abs(T - T_js) <= 1e-15 * T_js, (T, T_js)
        surf = check_mesh.Surface(patch)
        mesh, t = ours(a.bin, path, T, os.path.join(a.out, name.replace(".json", "-ours.json")), a.runs)
        line, m = row(f"{label}: ours at T", patch, mesh, T, t, f" CLI: {t['stderr']} |")
        lines.append(line)
        print(line, file=sys.stderr, flush=True)
        figures[name] = {"T": T, "ours": {**m, **t}}
        surface, face, valid = occt_w3.build_face(patch)
        assert valid, "BRepCheck_Analyzer: face not valid"

        def dense(grid):
            om = mesher_occt.face_mesh(face)
            if not om or not om["indices"]:
                return float("inf")
            return check_mesh.dense_deviation(surf.evaluate, *check_mesh.mesh_arrays(om), grid)[0]

        def projected(grid):
            om = mesher_occt.face_mesh(face)
            return projected_deviation(surf, om, grid) if om and om["indices"] else float("inf")

        runs = [("OCCT at deflection T", None, None)]
        for what, crit in (("OCCT tuned by the dense check", dense), ("OCCT tuned by the projected check", projected)):
            t0 = time.perf_counter()
            r = mesher_occt.tune(face, T, crit, stall=True)
            runs.append((what, r, time.perf_counter() - t0))
            print(f"{name}: {what}: {r['status']} at {r['d'] / T:.4f} T, {r['rounds']} meshings, "
                  f"{runs[-1][2]:.1f} s", file=sys.stderr, flush=True)
        for what, r, tune_s in runs:
            d = T if r is None else r["d"]
            tt = occt_timed(face, d, a.runs)
            mesher_occt.mesh_shape(face, d)
            om, reported = occt_w3.extract(surface, face)
            with open(os.path.join(a.out, name.replace(".json", f"-occt-{d / T:.4f}T.json")), "w") as f:
                json.dump(om, f)
            note = (f" d = {d / T:.4f} T, OCCT's Deflection() {reported / T:.3f} T"
                    + (f"; tune: {r['status']}, {r['rounds']} meshings, {tune_s:.1f} s" if r else "") + " |")
            line, m = row(f"{label}: {what}", patch, om, T, tt, note)
            lines.append(line)
            print(line, file=sys.stderr, flush=True)
            figures[name][what] = {**m, **tt, "deflection_over_T": d / T, "tune": r}
    with open("/proc/loadavg") as f:
        load_after = " ".join(f.read().split()[:3])
    with open(os.path.join(a.out, "figures.json"), "w") as f:
        json.dump(figures, f, indent=1, default=float)
    print(f"T = {T_js!r}; load before {load_before}, after {load_after} (nproc {os.cpu_count()}); {a.runs} runs each")
    print()
    print("| mesher | triangles | dense dev / T | projected dev / T | boundary dev / T | inverted | "
          "wall ms, median / min | CPU ms, median / min | notes |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
