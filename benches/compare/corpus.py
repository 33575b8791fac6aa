#!/usr/bin/env python3
"""The real-face corpus (#14 item 5, #17 item 5): B-rep models built with OCCT, every face in our
attribute form, each mesh (ours and OCCT's) measured independently.

Subcommands (run from anywhere with the venv's python; see README.md beside this file):
  export    build the models, convert and verify every face, write target/corpus/faces/MODEL/fNN.json
            (+ meta.json per model) and the scenes (target/corpus/scenes/MODEL.{nsi,json})
  run       mesh every face with our CLI and with OCCT (tuned to stay within T) at T = 1e-3 and
            1e-4 of the face's control box diagonal; measure both; write target/corpus/results.json
            (OCCT's figures carry tune()'s status: within_T, floor_above_T, not_within_T,
            no_triangulation; an OCCT exception on a face is recorded as status "exception" with
            its message, and the run goes on)
  solids    whole models at 1e-3 / 1e-4 of the model's size (bounding box diagonal): OCCT on the
            solid (tuned to T) and our per-patch meshes of the scene concatenated (no weld yet),
            both through scene_check.py; writes target/corpus/solids.json
  bounds    recompute the triangle-count estimates (lower_bound.py) of results.json in place
  table     print the README tables from results.json and solids.json
  scenes    copy the small models' scenes to benches/compare/scenes/ (+ README.md)
  fixtures  copy the chosen hard faces to tests/fixtures/faces/ with manifest.json
"""

import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(ROOT, "target", "corpus")
FACTORS = (1e-3, 1e-4)


def face_path(model, k):
    return os.path.join(OUT, "faces", model, f"f{k:02d}.json")


def dump(obj, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f)
        f.write("\n")


def load(path):
    with open(path) as f:
        return json.load(f)


def selected(names):
    import models

    all_names = [n for n, _ in models.MODELS]
    for n in names or []:
        if n not in all_names:
            raise SystemExit(f"unknown model {n!r}; the models are: {', '.join(all_names)}")
    return names or all_names


# --- export -------------------------------------------------------------------------------------


def export_model(name, keep_trims):
    import convert
    import models
    import scenes

    shape = models.build(name)
    converted, edge_map, recs = convert.convert_shape(shape)
    meta = {"model": name, "description": models.describe(name), "faces": [], "edges": edge_map.Size(),
            "size": scenes.model_size(shape)}
    bad = 0
    for r in recs:
        k = r["info"]["index"]
        check = convert.verify_face(r, seed=k)
        bad += not check["ok"]
        dump(r["attrs"], face_path(name, k))
        info = {x: r["info"][x] for x in ("index", "surface_type", "reversed", "range_bounded", "area")}
        meta["faces"].append({**info, "size": check["size"], "verify": check})
    dump(meta, os.path.join(OUT, "faces", name, "meta.json"))
    scenes.write_scene(name, recs, os.path.join(OUT, "scenes"), keep_trims)
    return len(recs), bad


def cmd_export(a):
    total = bad = 0
    for name in selected(a.models):
        t = time.time()
        n, b = export_model(name, a.keep_trims)
        total, bad = total + n, bad + b
        print(f"{name}: {n} faces, {b} failed verification ({time.time() - t:.1f} s)", flush=True)
    print(f"{total} faces, {bad} failed verification; written to {os.path.relpath(OUT)}")
    return 1 if bad else 0


# --- run ----------------------------------------------------------------------------------------


def _occt_figures(o, surface, mesh, T, with_normals):
    """Add OCCT's measure (occt_measure.surface_distance) and, for a mesh with normals,
    NormalDisagrees to the figures `o` of `mesh`."""
    import numpy as np

    import check_mesh
    import occt_measure

    P, UV, I = check_mesh.mesh_arrays(mesh)
    d, n = occt_measure.surface_distance(surface, P, UV, I, precision=1e-3 * T)
    o["occt_measure_over_T"], o["occt_measure_points"] = d / T, n
    if with_normals and mesh.get("normals"):
        o["normal_disagrees"] = occt_measure.normal_disagrees(P, np.array(mesh["normals"], float).reshape(-1, 3), I)


def _occt_side(occt_face, patch, meta_face, T, runs, previous):
    """OCCT on the face: tuned (mesher_occt.tuned), or, when `previous` (the same face and T in an
    earlier results.json) holds a deflection that passed, meshed again at that deflection, checked
    once with the full grid (re-tuned if it no longer passes) and timed now, beside ours."""
    import check_mesh
    import mesher_occt
    from OCP.BRep import BRep_Tool
    from surface_eval import FaceSurface

    fs = FaceSurface(occt_face)

    def deviation(m, grid):
        return check_mesh.dense_deviation(fs.evaluate, *check_mesh.mesh_arrays(m), grid, size=meta_face["size"])[0]

    omesh, same = None, False
    if previous and previous.get("within_T") and previous.get("deflection_over_T"):
        d = previous["deflection_over_T"] * T
        mesher_occt.mesh_shape(occt_face, d)
        omesh = mesher_occt.face_mesh(occt_face)
        # BRepMesh is deterministic: the same triangles and nodes are the same mesh, whose figures
        # the earlier run measured already.
        same = (omesh is not None and len(omesh["indices"]) == 3 * previous.get("triangles", -1)
                and len(omesh["uvs"]) == 2 * previous.get("vertices", -1) and "dense_deviation_over_T" in previous)
        if omesh and omesh["indices"] and (same or deviation(omesh, 16) <= T):
            ofigs = {"deflection_over_T": d / T, "rounds": 0, "reused_deflection": True, "within_T": True,
                     **mesher_occt.timed(occt_face, d, runs)}
        else:
            omesh, same = None, False
    if omesh is None:
        omesh, ofigs = mesher_occt.tuned(occt_face, T, deviation, runs=runs)
    if omesh is not None and same:
        timing = ("deflection_over_T", "rounds", "reused_deflection", "within_T", "ms", "ms_min", "cpu_ms")
        ofigs.update({k: v for k, v in previous.items() if k not in timing})
    elif omesh is not None:
        ofigs.update(check_mesh.measure(patch, omesh, tol=T, surface=fs, area_3d=meta_face["area"]))
        ofigs.pop("dense_worst_uv", None)
    if omesh is not None and "occt_measure_over_T" not in ofigs:
        _occt_figures(ofigs, BRep_Tool.Surface_s(occt_face), omesh, T, with_normals=False)
    return ofigs


def run_face(model, k, meta_face, binary, factor, occt_face, runs, previous=None):
    import check_mesh
    import lower_bound
    import mesher_ours
    import occt_w3

    patch = load(face_path(model, k))
    T = factor * meta_face["size"]
    row = {"model": model, "face": k, "kind": meta_face["surface_type"], "factor": factor, "T": T}
    out = os.path.join(OUT, "meshes", model, f"f{k:02d}-{factor:g}.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    mesh, figs = mesher_ours.mesh(binary, face_path(model, k), T, out, runs)
    row["ours"] = figs
    if mesh is not None:
        row["ours"].update(check_mesh.measure(patch, mesh, tol=T, area_3d=meta_face["area"]))
        row["ours"].pop("dense_worst_uv", None)
        _occt_figures(row["ours"], occt_w3.build_surface(patch), mesh, T, with_normals=True)
    if occt_face is not None:
        try:
            row["occt"] = _occt_side(occt_face, patch, meta_face, T, runs, (previous or {}).get("occt"))
        except Exception as e:  # an OCCT exception (Standard_Failure) on this face: recorded, the run goes on
            row["occt"] = {"status": "exception", "error": f"{type(e).__name__}: {e}", "within_T": False}
    row["lower_bound"] = (previous or {}).get("lower_bound") or lower_bound.estimate(patch, T)
    return row


def cmd_run(a):
    import mesher_ours
    import models
    from occ import faces_of

    binary = mesher_ours.find_binary(a.bin)
    path = os.path.join(OUT, a.results)
    earlier = load(os.path.join(OUT, a.reuse)) if a.reuse and os.path.exists(os.path.join(OUT, a.reuse)) else []
    previous = {(r["model"], r["face"], r["factor"]): r for r in earlier}
    rows = [r for r in (load(path) if os.path.exists(path) and a.models else [])
            if r["model"] not in set(a.models or [])]
    for name in selected(a.models):
        meta = load(os.path.join(OUT, "faces", name, "meta.json"))
        faces = faces_of(models.build(name)) if not a.no_occt else None
        t = time.time()
        for mf in meta["faces"]:
            if a.faces and mf["index"] not in a.faces:
                continue
            for factor in a.factors:
                occt_face = faces[mf["index"]] if faces is not None else None
                rows.append(run_face(name, mf["index"], mf, binary, factor, occt_face, a.runs,
                                     previous.get((name, mf["index"], factor))))
                o, c = rows[-1]["ours"], rows[-1].get("occt") or {}
                if a.verbose:
                    print(json.dumps(rows[-1]), flush=True)
                elif o.get("exit"):
                    print(f"  {name} f{mf['index']:02d} at {factor:g}: exit {o['exit']}: {o['error']}", flush=True)
                if not a.verbose and c.get("status", "within_T") != "within_T":
                    print(f"  {name} f{mf['index']:02d} at {factor:g}: OCCT {c['status']}"
                          + (f": {c['error']}" if c.get("error") else
                             f" (dense {c.get('dense_deviation_over_T', float('nan')):.2f} T at deflection "
                             f"{c['deflection_over_T']:.3g} T, OCCT's floor {c['deflection_floor_over_T']:.3g} T)"),
                          flush=True)
        print(f"{name}: {len(meta['faces'])} faces ({time.time() - t:.1f} s)", flush=True)
        dump(rows, path)
    return 0


def cmd_solids(a):
    import solids

    rows = []
    for name in selected(a.models):
        t = time.time()
        rows.append(solids.run_model(name, a.factors, OUT, a.runs))
        print(f"{name}: {time.time() - t:.1f} s", flush=True)
    dump(rows, os.path.join(OUT, "solids.json"))
    return 0


def cmd_bounds(a):
    import lower_bound

    path = os.path.join(OUT, a.results)
    rows = load(path)
    for r in rows:
        r["lower_bound"] = lower_bound.estimate(load(face_path(r["model"], r["face"])), r["T"])
    dump(rows, path)
    return 0


def cmd_table(a):
    import tables

    solids_path = os.path.join(OUT, "solids.json")
    print(tables.render(load(os.path.join(OUT, a.results)), load(solids_path) if os.path.exists(solids_path) else None))
    return 0


def cmd_scenes(a):
    import scenes

    return scenes.store(OUT, os.path.join(HERE, "scenes"))


def cmd_fixtures(a):
    import fixtures

    return fixtures.write(OUT, os.path.join(ROOT, "tests", "fixtures", "faces"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("export", help="build, convert, verify, write faces and scenes")
    p.add_argument("models", nargs="*")
    p.add_argument("--keep-trims", action="store_true",
                   help="scenes: keep the trim loops of range-bounded faces (no stitch.* sides)")
    p.set_defaults(fn=cmd_export)
    for name, fn, hlp in (("run", cmd_run, "mesh and measure every face"),
                          ("solids", cmd_solids, "whole models: OCCT and our per-patch meshes")):
        p = sub.add_parser(name, help=hlp)
        p.add_argument("models", nargs="*")
        p.add_argument("--factors", type=float, nargs="+", default=list(FACTORS))
        p.add_argument("--runs", type=int, default=3, help="timing runs per mesh (median)")
        p.add_argument("--bin", help="our CLI (default: target/release/nurbs-patch)")
        p.add_argument("--results", default="results.json")
        p.set_defaults(fn=fn)
        if name == "run":
            p.add_argument("--faces", type=int, nargs="+", help="only these face indices")
            p.add_argument("--no-occt", action="store_true")
            p.add_argument("-v", "--verbose", action="store_true")
            p.add_argument("--reuse", metavar="RESULTS",
                           help="an earlier results file (in target/corpus/): OCCT's tuned deflections and the "
                                "estimates are taken from it where it has the face (OCCT re-meshed, checked, "
                                "timed now; re-tuned if it no longer passes)")
    p = sub.add_parser("bounds", help="recompute the estimates in the results")
    p.add_argument("--results", default="results.json")
    p.set_defaults(fn=cmd_bounds)
    p = sub.add_parser("table", help="README tables from the results")
    p.add_argument("--results", default="results.json")
    p.set_defaults(fn=cmd_table)
    p = sub.add_parser("scenes", help="copy the small models' scenes to benches/compare/scenes/")
    p.set_defaults(fn=cmd_scenes)
    p = sub.add_parser("fixtures", help="write tests/fixtures/faces/")
    p.set_defaults(fn=cmd_fixtures)
    a = ap.parse_args()
    sys.exit(a.fn(a))


if __name__ == "__main__":
    main()
