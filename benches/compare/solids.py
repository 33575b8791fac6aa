"""Whole models at one tolerance (#17 item 5): T = factor x the model's size (its bounding box
diagonal), the same T for every face.

- OCCT: `BRepMesh_IncrementalMesh` on the whole solid, single-threaded, angular 0.5, linear
  deflection tuned as in mesher_occt.tune until every face's dense deviation is within T;
  triangles, CPU time of the call, and the merged mesh's edges (scene_check.merge, exact
  positions; faces reversed in the model keep OCCT's own winding, which is outward).
- Ours, today: each patch of the model's scene (benches' JSON scene, stitching attributes
  included) meshed alone with the CLI at T and the meshes concatenated: what a user gets before
  `tessellate_scene` exists (open edges along every model edge). Our triangles wind
  counter-clockwise in (u, v); the faces reversed in the model are flipped for the winding count.
- Ours on the scene: the CLI's `mesh` of the whole JSON scene (welded by default once
  `tessellate_scene` lands), through scene_check (see ours_scene).
"""

import json
import os
import tempfile

import check_mesh
import mesher_occt
import mesher_ours
import models
import scene_check
from occ import faces_of, is_reversed
from surface_eval import FaceSurface


def occt_solid(shape, T, sizes, runs):
    faces = faces_of(shape)
    evals = [FaceSurface(f) for f in faces]

    def worst(grid):
        meshes = [mesher_occt.face_mesh(f) for f in faces]
        return max((check_mesh.dense_deviation(e.evaluate, *check_mesh.mesh_arrays(m), grid, size=z)[0]
                    for e, m, z in zip(evals, meshes, sizes) if m and m["indices"]), default=float("inf"))

    r = mesher_occt.tune(shape, T, worst)
    meshes, times = mesher_occt.solid_meshes(shape, r["d"], runs)
    flip = {i for i, f in enumerate(faces) if is_reversed(f)}
    _, I, _ = scene_check.merge([m for m in meshes if m], flip)
    return {"deflection_over_T": r["d"] / T, "rounds": r["rounds"], "worst_face_over_T": r["dev"] / T,
            "status": r["status"], "deflection_floor_over_T": r["floor"] / T, **times, **scene_check.edge_report(I)}


def ours_per_face(scene, reversed_idx, binary, T, runs):
    meshes, ms, worst, errors = [], 0.0, 0.0, []
    with tempfile.TemporaryDirectory() as tmp:
        for k, p in enumerate(scene["patches"]):
            src, out = os.path.join(tmp, "p.json"), os.path.join(tmp, "m.json")
            with open(src, "w") as f:
                json.dump(p["attributes"], f)
            mesh, figs = mesher_ours.mesh(binary, src, T, out, runs)
            if mesh is None:
                errors.append(f"{p['name']}: exit {figs['exit']}: {figs['error']}")
                continue
            ms += figs["ms"] or 0.0
            surf = check_mesh.Surface(p["attributes"])
            dev = check_mesh.dense_deviation(surf.evaluate, *check_mesh.mesh_arrays(mesh), size=1e3 * surf.tolerance())[0]
            worst = max(worst, dev)
            meshes.append(mesh)
    _, I, _ = scene_check.merge(meshes, reversed_idx)
    return {"ms": ms, "worst_face_over_T": worst / T, "errors": errors, **scene_check.edge_report(I)}


def ours_scene(scene_path, binary, T, runs):
    """The CLI on the whole scene (`nurbs-patch mesh SCENE --tolerance T --format json`: welded
    once `tessellate_scene` lands, per-patch meshes merged before): the merged mesh's edges as
    written (no flips: a welded mesh is wound consistently), every patch's dense deviation on its
    own surface, the CLI's tessellation wall time (ms of its stderr line)."""
    import re
    import statistics
    import subprocess

    with open(scene_path) as f:
        scene = json.load(f)
    attrs = {p["name"]: p["attributes"] for p in scene["patches"]}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "scene-mesh.json")
        times = []
        for _ in range(max(1, runs)):
            r = subprocess.run([binary, "mesh", scene_path, "--tolerance", repr(T), "--format", "json", "-o", out],
                               capture_output=True, text=True)
            if r.returncode != 0:
                return {"exit": r.returncode, "error": r.stderr.strip().splitlines()[-1:]}
            times += [float(x) for x in re.findall(r"([0-9.]+) ms", r.stderr)[-1:]]
        with open(out) as f:
            mesh = json.load(f)
    parts = scene_check.split_scene_mesh(mesh)
    worst = 0.0
    for m in parts:
        surf = check_mesh.Surface(attrs[m["name"]])
        worst = max(worst, check_mesh.dense_deviation(surf.evaluate, *check_mesh.mesh_arrays(m),
                                                      size=1e3 * surf.tolerance())[0])
    _, I, _ = scene_check.merge(parts)
    return {"exit": 0, "ms": statistics.median(times) if times else None, "stderr": r.stderr.strip().splitlines(),
            "worst_face_over_T": worst / T, **scene_check.edge_report(I)}


def run_model(name, factors, out_dir, runs):
    with open(os.path.join(out_dir, "faces", name, "meta.json")) as f:
        meta = json.load(f)
    with open(os.path.join(out_dir, "scenes", name + ".json")) as f:
        scene = json.load(f)
    reversed_idx = {f["index"] for f in meta["faces"] if f["reversed"]}
    reversed_names = {f"face_{k}" for k in reversed_idx}
    shape = models.build(name)
    binary = mesher_ours.find_binary()
    row = {"model": name, "faces": len(meta["faces"]), "edges": meta["edges"], "size": meta["size"],
           "stitching": scene_check.stitch_report(scene["patches"], reversed_names), "at": []}
    for factor in factors:
        T = factor * meta["size"]
        try:
            occt = occt_solid(shape, T, [f["size"] for f in meta["faces"]], runs)
        except Exception as e:  # an OCCT exception (Standard_Failure) is recorded, the run goes on
            occt = {"status": "exception", "error": f"{type(e).__name__}: {e}"}
        row["at"].append({"factor": factor, "T": T, "occt": occt,
                          "ours_per_face": ours_per_face(scene, reversed_idx, binary, T, runs),
                          "ours_scene": ours_scene(os.path.join(out_dir, "scenes", name + ".json"), binary, T, runs)})
    return row
