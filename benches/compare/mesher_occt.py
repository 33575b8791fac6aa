"""OCCT's BRepMesh_IncrementalMesh on a face (or a whole solid) of the original B-rep model.

OCCT meshes the original face (its analytic surfaces: OCCT has dedicated meshers for planes,
cylinders, cones, spheres, tori); its mesh carries the face's own parameters, which the checker
evaluates with surface_eval (numpy closed forms). `tuned()` reduces the linear deflection until
OCCT's own mesh stays within T by the same dense check as ours: start at d = T and, while the
dense deviation D exceeds T, set d <- d * clamp(0.95 T / D, 0.5, 0.9) (at most 12 rounds), then
bisect 4 times between the last failing and the passing d for the largest passing one (details
in tune()). It never asks for a deflection BRepMesh refuses, and says so (a status) when OCCT
cannot reach T: a face whose edges or vertices have a tolerance above T / 2 is meshed at no less
than twice that tolerance whatever deflection is asked (deflection_floor()).
Angular deflection 0.5 rad (BRepMesh's default), relative off, single-threaded.
"""

import math
import statistics
import time

from OCP.BRep import BRep_Tool
from OCP.BRepMesh import BRepMesh_IncrementalMesh, BRepMesh_ShapeTool
from OCP.BRepTools import BRepTools
from OCP.Precision import Precision
from OCP.TopLoc import TopLoc_Location

from occ import faces_of

ANGULAR = 0.5
# BRepMesh_IncrementalMesh::initParameters throws Standard_NumericError ("invalid parameter value")
# for a linear deflection below Precision::Confusion() (1e-7, absolute): tune() stays above twice it.
MIN_DEFLECTION = 2.0 * Precision.Confusion_s()


def mesh_shape(shape, deflection, angular=ANGULAR):
    """Mesh from scratch; returns (wall, process CPU) seconds of the mesher call alone."""
    BRepTools.Clean_s(shape)
    t0, c0 = time.perf_counter(), time.process_time()
    BRepMesh_IncrementalMesh(shape, deflection, False, angular, False)
    return time.perf_counter() - t0, time.process_time() - c0


def face_mesh(face):
    """The face's triangulation as our mesh dict (positions, uvs in the face's own parameters,
    indices counter-clockwise in (u, v) as ours: for a face REVERSED in the model that is
    inward); None if OCCT made none."""
    loc = TopLoc_Location()
    tri = BRep_Tool.Triangulation_s(face, loc)
    if tri is None:
        return None
    trsf = loc.Transformation()
    positions, uvs, indices = [], [], []
    for i in range(1, tri.NbNodes() + 1):
        positions += tri.Node(i).Transformed(trsf).Coord()
        uv = tri.UVNode(i)
        uvs += [uv.X(), uv.Y()]
    for i in range(1, tri.NbTriangles() + 1):
        a, b, c = tri.Triangle(i).Get()
        indices += [a - 1, b - 1, c - 1]
    # OCCT stores triangles counter-clockwise in the surface's (u, v) whatever the face's
    # orientation (a consumer flips a REVERSED face's); check it rather than assume it.
    area = 0.0
    for t in range(0, len(indices), 3):
        a, b, c = indices[t], indices[t + 1], indices[t + 2]
        area += (uvs[2 * b] - uvs[2 * a]) * (uvs[2 * c + 1] - uvs[2 * a + 1]) - (uvs[2 * c] - uvs[2 * a]) * (
            uvs[2 * b + 1] - uvs[2 * a + 1])
    if area < 0:
        for t in range(0, len(indices), 3):
            indices[t + 1], indices[t + 2] = indices[t + 2], indices[t + 1]
    return {"positions": positions, "uvs": uvs, "indices": indices}


def timed(shape, deflection, runs):
    """{ms, ms_min, cpu_ms}: median and minimum wall ms and median CPU ms of `runs` fresh
    meshings at this deflection (wall, like our CLI's figure; CPU beside it)."""
    ts = [mesh_shape(shape, deflection) for _ in range(max(1, runs))]
    return {"ms": statistics.median(w for w, _ in ts) * 1e3, "ms_min": min(w for w, _ in ts) * 1e3,
            "cpu_ms": statistics.median(c for _, c in ts) * 1e3}


def deflection_floor(shape):
    """The smallest linear deflection OCCT applies inside a face of `shape` (the largest over its
    faces): BRepMesh_Deflection::ComputeDeflection sets a face's deflection to max(the requested
    one averaged over its wires, 2 x BRepMesh_ShapeTool::MaxFaceTolerance), the largest tolerance
    of the face, its edges and its vertices. A requested deflection below it refines the edges,
    not the face's interior."""
    return max((2.0 * BRepMesh_ShapeTool.MaxFaceTolerance_s(f) for f in faces_of(shape)), default=0.0)


def _next_deflection(d, tol, dev):
    """d <- d * clamp(0.95 tol / dev, 0.5, 0.9); halved when dev is no number (inf: no
    triangulation, NaN); never below MIN_DEFLECTION."""
    f = min(0.9, max(0.5, 0.95 * tol / dev)) if math.isfinite(dev) and dev > 0 else 0.5
    return max(d * f, MIN_DEFLECTION)


def _stalled(devs, rounds=3, gain=0.9):
    """The last `rounds` deviations improve on the best one before them by less than 1 - gain."""
    if len(devs) <= rounds:
        return False
    return min(devs[-rounds:]) >= gain * min(devs[:-rounds])


def tune(shape, tol, deviation_of, rounds=12, bisections=4, stall=None):
    """The largest linear deflection found (of the ones tried) at which OCCT's mesh of `shape`
    stays within tol by deviation_of(grid) (the dense check with that barycentric grid): d = tol
    first; while the deviation D exceeds the target, d <- d * clamp(0.95 tol / D, 0.5, 0.9); then
    `bisections` geometric bisection steps between the last failing and the passing d (OCCT's
    deviation is not monotonic in d: this finds a good d, not necessarily the best). The search
    uses the 8-step grid against 0.985 tol (3.4x fewer points); the d found is then confirmed
    with the full 16-step grid against tol (d x 0.95 until it holds, at most 8 times).

    No d below MIN_DEFLECTION is tried (BRepMesh_IncrementalMesh throws Standard_NumericError
    under Precision::Confusion()). When OCCT's own deflection floor (deflection_floor: twice the
    largest tolerance of a face's vertices and edges) is above the target, the search also stops
    once 3 more rounds improved the deviation by less than 10 %: the face's interior no longer
    gets finer (stall=True applies that rule whatever the floor, stall=False never). Returns a
    dict: d, rounds (meshings), dev (16-step grid at d), floor, status:
    - "within_T": dev <= tol;
    - "floor_above_T": no d tried reached the target and the floor is above tol;
    - "not_within_T": no d tried reached it (or the confirmation failed), floor below tol;
    - "no_triangulation": OCCT made no triangle at any d tried.
    When the target was not reached, d is the tried deflection whose mesh deviates least (the
    largest of those within 2 % of that), reported as it is."""
    target = 0.985 * tol
    floor = deflection_floor(shape)
    d, fail, k, dev, passed = max(tol, MIN_DEFLECTION), None, 0, None, False
    tried = []
    for k in range(1, rounds + 1):
        mesh_shape(shape, d)
        dev = deviation_of(8)
        tried.append((d, dev))
        if dev <= target:
            passed = True
            break
        nxt = _next_deflection(d, tol, dev)
        if nxt >= d or ((floor >= target if stall is None else stall) and _stalled([x for _, x in tried])):
            break
        fail, d = d, nxt
    if not passed:
        finite = [(x, e) for x, e in tried if math.isfinite(e)]
        if not finite:
            return {"d": d, "rounds": k, "dev": math.inf, "floor": floor, "status": "no_triangulation"}
        best = min(e for _, e in finite)
        d = max(x for x, e in finite if e <= 1.02 * best)
        mesh_shape(shape, d)
        dev = deviation_of(16)
        return {"d": d, "rounds": k + 1, "dev": dev, "floor": floor,
                "status": "within_T" if dev <= tol else "floor_above_T" if floor > tol else "not_within_T"}
    good = d
    for _ in range(bisections if fail is not None else 0):
        mid = (good * fail) ** 0.5
        mesh_shape(shape, mid)
        k += 1
        if deviation_of(8) <= target:
            good = mid
        else:
            fail = mid
    for _ in range(8):
        mesh_shape(shape, good)
        k += 1
        dev = deviation_of(16)
        if dev <= tol or good <= MIN_DEFLECTION:
            break
        good = max(good * 0.95, MIN_DEFLECTION)
    status = "within_T" if dev <= tol else "floor_above_T" if floor > tol else "not_within_T"
    return {"d": good, "rounds": k, "dev": dev, "floor": floor, "status": status}


def tuned(face, tol, deviation_of, runs=5):
    """OCCT on one face, deflection tuned (tune()) until deviation_of(mesh, grid) <= tol.
    Returns (mesh, figures); figures carry tune()'s status (and within_T = status is
    "within_T"), the deflection and OCCT's floor over T; mesh None when OCCT made none."""

    def current(grid):
        mesh = face_mesh(face)
        return deviation_of(mesh, grid) if mesh and mesh["indices"] else float("inf")

    r = tune(face, tol, current)
    figs = {"deflection_over_T": r["d"] / tol, "rounds": r["rounds"], "status": r["status"],
            "deflection_floor_over_T": r["floor"] / tol, "within_T": r["status"] == "within_T"}
    if r["status"] == "no_triangulation":
        return None, {**figs, "error": "no triangulation"}
    times = timed(face, r["d"], runs)
    mesh_shape(face, r["d"])
    mesh = face_mesh(face)
    if mesh is None or not mesh["indices"]:
        return None, {**figs, "status": "no_triangulation", "error": "no triangulation"}
    return mesh, {**figs, **times}


def solid_meshes(shape, deflection, runs=3):
    """OCCT on the whole model at one deflection: per-face meshes (in MapShapes face order) and
    the times of the whole call (as timed())."""
    times = timed(shape, deflection, runs)
    mesh_shape(shape, deflection)
    return [face_mesh(f) for f in faces_of(shape)], times
