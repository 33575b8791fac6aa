#!/usr/bin/env python3
"""Side by side on one patch: our tessellator (the CLI) and OCCT's BRepMesh (occt_w3.py), both
measured by check_mesh.py; prints a markdown table.

Usage: compare_w3.py [--patch examples/patches/w3-trimmed-8x8.json] [--bin target/release/nurbs-patch]
                     [--out target/compare] [--runs 41]
Run from the repository root with the venv's python (see README.md beside this file).
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from check_mesh import measure  # noqa: E402

# (label, angular deflection in rad, linear deflection in units of T)
OCCT_CONFIGS = [
    ("OCCT, angular 0.5 (BRepMesh default)", 0.5, 1.0),
    ("OCCT, angular 1.0 (loose)", 1.0, 1.0),
    ("OCCT, angular 0.1 (CadQuery's default)", 0.1, 1.0),
    ("OCCT, angular 0.5, linear 0.9 T", 0.5, 0.9),
    ("OCCT, angular 0.5, linear 0.8 T", 0.5, 0.8),
]


def ours(patch_path, binary, out, runs):
    """Mesh with our CLI `runs` times; the stderr line gives the tessellate() wall time."""
    times = []
    path = os.path.join(out, "ours.json")
    for _ in range(runs):
        r = subprocess.run(
            [binary, "mesh", patch_path, "--format", "json", "-o", path],
            capture_output=True, text=True, check=True,
        )
        m = re.search(r"([0-9.]+) ms", r.stderr)
        if m:
            times.append(float(m.group(1)))
    return path, {"median_wall_ms": statistics.median(times) if times else None,
                  "min_wall_ms": min(times) if times else None}


def occt(patch_path, out, angular, factor, runs, tol):
    path = os.path.join(out, f"occt_a{angular}_d{factor}.json")
    cmd = [sys.executable, os.path.join(HERE, "occt_w3.py"), patch_path, "-o", path,
           "--angular", str(angular), "--runs", str(runs)]
    if factor != 1.0:  # at 1.0, occt_w3.py's own T (the last bit can change OCCT's count)
        cmd += ["--deflection", repr(tol * factor)]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return path, json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--patch", default="examples/patches/w3-trimmed-8x8.json")
    ap.add_argument("--bin", default="target/release/nurbs-patch")
    ap.add_argument("--out", default="target/compare")
    ap.add_argument("--runs", type=int, default=41)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with open(a.patch) as f:
        patch = json.load(f)
    with open("/proc/loadavg") as f:
        load_before = f.read().split()[:3]
    rows = []
    path, timing = ours(a.patch, a.bin, a.out, a.runs)
    with open(path) as f:
        m = measure(patch, json.load(f))
    rows.append(("ours (nurbs-patch, tolerance T)", m, timing))
    tol = m["tolerance"]
    for label, angular, factor in OCCT_CONFIGS:
        path, timing = occt(a.patch, a.out, angular, factor, a.runs, tol)
        with open(path) as f:
            m = measure(patch, json.load(f))
        rows.append((label, m, timing))
    with open("/proc/loadavg") as f:
        load_after = f.read().split()[:3]
    print(f"T = {tol:.6e}; exact kept uv area {rows[0][1]['exact_kept_area']:.12f}; "
          f"load before {' '.join(load_before)}, after {' '.join(load_after)} (nproc {os.cpu_count()})")
    print()
    print("| mesher | triangles | dense dev / T | boundary dev / T | uv area rel. error | "
          "median wall ms | median CPU ms |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for label, m, t in rows:
        cpu = t.get("median_cpu_ms")
        print(f"| {label} | {m['triangles']} | {m['dense_deviation_over_T']:.3f} | "
              f"{max(m['boundary_mesh_to_exact_edge_over_T'], m['boundary_exact_edge_to_mesh_over_T']):.3f} | "
              f"{m['uv_area_rel_error']:+.2e} | {t['median_wall_ms']:.2f} | "
              f"{'n/a' if cpu is None else f'{cpu:.2f}'} |")
    extra = [(label, t) for label, _, t in rows if "occt_reported_deflection_over_T" in t]
    print()
    for label, t in extra:
        print(f"- {label}: OCCT's own Poly_Triangulation::Deflection() = "
              f"{t['occt_reported_deflection_over_T']:.3f} T, face valid {t['face_valid']}, "
              f"OCCT vs numpy S(u,v) max diff {t['occt_vs_numpy_surface_max_diff']:.1e}")


if __name__ == "__main__":
    main()
