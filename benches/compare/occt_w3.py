#!/usr/bin/env python3
"""Mesh a trimmed NURBS patch (our JSON attribute form) with Open CASCADE's BRepMesh.

Builds a Geom_BSplineSurface from the patch (D2 layout: P[i*nu + j] is row i along v, column j
along u), one Geom2d_BSplineCurve pcurve per trim curve (homogeneous u, v, w as in the spec), a
wire per loop oriented so that OCCT's "material on the left" agrees with the loop's sense
(0: kept inside -> counter-clockwise in (u, v); 1: a hole -> clockwise), and a face. Meshes it
with BRepMesh_IncrementalMesh at an absolute linear deflection (default T = 1e-3 of the control
points' bounding-box diagonal, our default_tolerance) and the angular deflection given, times the
meshing (median over fresh runs, BRepTools.Clean_s between them), and writes the triangulation in
our mesh JSON format: {"positions", "normals", "uvs", "indices"}, flat arrays, uvs in the patch's
own parameter units, triangles counter-clockwise in (u, v). An untrimmed patch (no trim loops)
becomes the face over the surface's whole range.

Usage: occt_w3.py PATCH.json -o OUT.json [--angular 0.5] [--deflection T] [--runs 41]
Prints one line of figures (JSON) on stdout.
"""

import argparse
import json
import math
import statistics
import sys
import time

from OCP.BRep import BRep_Tool
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeEdge,
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakeWire,
)
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepLib import BRepLib
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.BRepTools import BRepTools
from OCP.Geom import Geom_BSplineSurface
from OCP.Geom2d import Geom2d_BSplineCurve
from OCP.gp import gp_Pnt, gp_Pnt2d, gp_Vec
try:  # OCP 7.x: the TCol* typedefs
    from OCP.TColgp import TColgp_Array1OfPnt2d, TColgp_Array2OfPnt
    from OCP.TColStd import TColStd_Array1OfInteger, TColStd_Array1OfReal, TColStd_Array2OfReal
except ImportError:  # OCP 8.x (OCCT 8): the NCollection templates, in OCP.collections
    from OCP.OCP.collections import (
        Array1_double as TColStd_Array1OfReal,
        Array1_gp_Pnt2d as TColgp_Array1OfPnt2d,
        Array1_int as TColStd_Array1OfInteger,
        Array2_double as TColStd_Array2OfReal,
        Array2_gp_Pnt as TColgp_Array2OfPnt,
    )
from OCP.TopAbs import TopAbs_REVERSED
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS

TO_WIRE = getattr(TopoDS, "Wire_s", None) or TopoDS.Wire  # OCCT 7 class / OCCT 8 namespace


def knots_and_mults(knot):
    """Distinct knot values and their multiplicities (exact equality, as the file gives them)."""
    values, mults = [], []
    for k in knot:
        if values and k == values[-1]:
            mults[-1] += 1
        else:
            values.append(float(k))
            mults.append(1)
    return values, mults


def real_array(xs):
    a = TColStd_Array1OfReal(1, len(xs))
    for i, x in enumerate(xs):
        a.SetValue(i + 1, float(x))
    return a


def int_array(xs):
    a = TColStd_Array1OfInteger(1, len(xs))
    for i, x in enumerate(xs):
        a.SetValue(i + 1, int(x))
    return a


def default_tolerance(patch):
    """1e-3 of the control points' bounding-box diagonal (our default_tolerance)."""
    pts = control_points(patch)
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    d = math.dist(lo, hi)
    return 1e-3 * d if d > 0 and math.isfinite(d) else 1e-3


def control_points(patch):
    """Euclidean control points and weights, flat in file order (D2, D3)."""
    if "Pw" in patch:
        pw = patch["Pw"]
        return [
            (pw[4 * k] / pw[4 * k + 3], pw[4 * k + 1] / pw[4 * k + 3], pw[4 * k + 2] / pw[4 * k + 3], pw[4 * k + 3])
            for k in range(len(pw) // 4)
        ]
    p = patch["P"]
    return [(p[3 * k], p[3 * k + 1], p[3 * k + 2], 1.0) for k in range(len(p) // 3)]


def build_surface(patch):
    nu, nv = patch["nu"], patch["nv"]
    pu, pv = patch["uorder"] - 1, patch["vorder"] - 1
    if nu < patch["uorder"] or nv < patch["vorder"]:
        sys.exit("occt_w3.py: nu < uorder or nv < vorder (D5) is not handled here")
    cps = control_points(patch)
    poles = TColgp_Array2OfPnt(1, nu, 1, nv)
    rational = any(c[3] != 1.0 for c in cps)
    w2 = TColStd_Array2OfReal(1, nu, 1, nv)
    for i in range(nv):  # row i: along v
        for j in range(nu):  # column j: along u
            x, y, z, w = cps[i * nu + j]
            poles.SetValue(j + 1, i + 1, gp_Pnt(x, y, z))
            w2.SetValue(j + 1, i + 1, w)
    uk, um = knots_and_mults(patch["uknot"])
    vk, vm = knots_and_mults(patch["vknot"])
    args = [poles]
    if rational:
        args.append(w2)
    args += [real_array(uk), real_array(vk), int_array(um), int_array(vm), pu, pv]
    return Geom_BSplineSurface(*args)


def trim_curves(patch):
    """Per loop: a list of (Geom2d_BSplineCurve, tmin, tmax)."""
    loops = []
    c = k = p = 0  # curve, knot and point offsets
    for loop in range(patch.get("trimcurves.nloops", 0)):
        curves = []
        for _ in range(patch["trimcurves.ncurves"][loop]):
            n, order = patch["trimcurves.n"][c], patch["trimcurves.order"][c]
            knot = patch["trimcurves.knot"][k : k + n + order]
            us = patch["trimcurves.u"][p : p + n]
            vs = patch["trimcurves.v"][p : p + n]
            ws = patch["trimcurves.w"][p : p + n]
            poles = TColgp_Array1OfPnt2d(1, n)
            for i in range(n):
                poles.SetValue(i + 1, gp_Pnt2d(us[i] / ws[i], vs[i] / ws[i]))
            kv, km = knots_and_mults(knot)
            if all(w == 1.0 for w in ws):
                curve = Geom2d_BSplineCurve(poles, real_array(kv), int_array(km), order - 1)
            else:
                curve = Geom2d_BSplineCurve(poles, real_array(ws), real_array(kv), int_array(km), order - 1)
            curves.append((curve, patch["trimcurves.min"][c], patch["trimcurves.max"][c]))
            c += 1
            k += n + order
            p += n
        loops.append(curves)
    return loops


def signed_area(curves, samples=256):
    """Signed (u, v) area of a closed loop by the shoelace formula on a fine polyline."""
    pts = []
    for curve, t0, t1 in curves:
        for s in range(samples):
            q = curve.Value(t0 + (t1 - t0) * s / samples)
            pts.append((q.X(), q.Y()))
    return 0.5 * sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, pts[1:] + pts[:1]))


def build_face(patch):
    surface = build_surface(patch)
    loops = trim_curves(patch)
    senses = patch.get("trimcurves.sense", [])
    if not loops:  # untrimmed: the face over the surface's whole range (its natural boundary)
        from OCP.Precision import Precision

        mf = BRepBuilderAPI_MakeFace(surface, Precision.Confusion_s())
        if not mf.IsDone():
            sys.exit(f"occt_w3.py: BRepBuilderAPI_MakeFace failed (error {mf.Error()})")
        face = mf.Face()
        return surface, face, BRepCheck_Analyzer(face).IsValid()
    wires = []
    for curves, sense in zip(loops, senses):
        mw = BRepBuilderAPI_MakeWire()
        for curve, t0, t1 in curves:
            me = BRepBuilderAPI_MakeEdge(curve, surface, t0, t1)
            if not me.IsDone():
                sys.exit(f"occt_w3.py: BRepBuilderAPI_MakeEdge failed (error {me.Error()})")
            edge = me.Edge()
            BRepLib.BuildCurves3d_s(edge)
            mw.Add(edge)
        if not mw.IsDone():
            sys.exit(f"occt_w3.py: BRepBuilderAPI_MakeWire failed (error {mw.Error()})")
        wire = mw.Wire()
        ccw = signed_area(curves) > 0
        want_ccw = sense == 0
        if ccw != want_ccw:
            wire = TO_WIRE(wire.Reversed())
        wires.append((sense, wire))
    # The outer boundary first (a sense-0 loop), the holes after it.
    wires.sort(key=lambda sw: sw[0])
    if not wires or wires[0][0] != 0:
        sys.exit("occt_w3.py: needs one sense-0 (outer) loop; others must be holes inside it")
    if sum(1 for s, _ in wires if s == 0) != 1:
        sys.exit("occt_w3.py: more than one sense-0 loop is not handled here")
    mf = BRepBuilderAPI_MakeFace(surface, wires[0][1], True)
    for _, wire in wires[1:]:
        mf.Add(wire)
    if not mf.IsDone():
        sys.exit(f"occt_w3.py: BRepBuilderAPI_MakeFace failed (error {mf.Error()})")
    face = mf.Face()
    valid = BRepCheck_Analyzer(face).IsValid()
    return surface, face, valid


def mesh_once(face, deflection, angular):
    BRepTools.Clean_s(face)
    t0w, t0c = time.perf_counter(), time.process_time()
    BRepMesh_IncrementalMesh(face, deflection, False, angular, False)
    return time.perf_counter() - t0w, time.process_time() - t0c


def extract(surface, face):
    loc = TopLoc_Location()
    tri = BRep_Tool.Triangulation_s(face, loc)
    if tri is None:
        sys.exit("occt_w3.py: no triangulation")
    trsf = loc.Transformation()
    positions, uvs, normals, indices = [], [], [], []
    p, du, dv = gp_Pnt(), gp_Vec(), gp_Vec()
    for i in range(1, tri.NbNodes() + 1):
        q = tri.Node(i).Transformed(trsf)
        positions += [q.X(), q.Y(), q.Z()]
        uv = tri.UVNode(i)
        uvs += [uv.X(), uv.Y()]
        surface.D1(uv.X(), uv.Y(), p, du, dv)
        nrm = du.Crossed(dv)
        m = nrm.Magnitude()
        normals += [nrm.X() / m, nrm.Y() / m, nrm.Z() / m] if m > 0 else [0.0, 0.0, 1.0]
    reversed_face = face.Orientation() == TopAbs_REVERSED
    for i in range(1, tri.NbTriangles() + 1):
        a, b, c = tri.Triangle(i).Get()
        if reversed_face:
            b, c = c, b
        indices += [a - 1, b - 1, c - 1]
    # Counter-clockwise in (u, v) (D7): flip every triangle if OCCT wound them the other way.
    area = 0.0
    for t in range(0, len(indices), 3):
        a, b, c = (indices[t + k] for k in range(3))
        area += (uvs[2 * b] - uvs[2 * a]) * (uvs[2 * c + 1] - uvs[2 * a + 1]) - (
            uvs[2 * c] - uvs[2 * a]
        ) * (uvs[2 * b + 1] - uvs[2 * a + 1])
    if area < 0:
        for t in range(0, len(indices), 3):
            indices[t + 1], indices[t + 2] = indices[t + 2], indices[t + 1]
    return {"positions": positions, "normals": normals, "uvs": uvs, "indices": indices}, tri.Deflection()


def cross_check(patch, surface, n=2000):
    """Largest distance between OCCT's S(u, v) and check_mesh.py's numpy evaluator at random points
    of the range: the two are independent, so agreement checks the layout (D2) of both."""
    try:
        import numpy as np

        sys.path.insert(0, __file__.rsplit("/", 1)[0])
        from check_mesh import Surface
    except ImportError:
        return None
    rng = np.random.default_rng(1)
    u0, u1, v0, v1 = surface.Bounds()
    u = rng.uniform(u0, u1, n)
    v = rng.uniform(v0, v1, n)
    ours = Surface(patch).evaluate(u, v)
    worst = 0.0
    for k in range(n):
        q = surface.Value(float(u[k]), float(v[k]))
        worst = max(worst, math.dist((q.X(), q.Y(), q.Z()), ours[k]))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("patch")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--angular", type=float, default=0.5, help="angular deflection, rad (OCCT's default 0.5)")
    ap.add_argument("--deflection", type=float, help="linear deflection (default: T)")
    ap.add_argument("--runs", type=int, default=41)
    a = ap.parse_args()
    with open(a.patch) as f:
        patch = json.load(f)
    tol = default_tolerance(patch)
    deflection = a.deflection if a.deflection is not None else tol
    surface, face, valid = build_face(patch)
    evaluator_diff = cross_check(patch, surface)
    walls, cpus, counts = [], [], set()
    for _ in range(max(1, a.runs)):
        w, c = mesh_once(face, deflection, a.angular)
        walls.append(w)
        cpus.append(c)
        counts.add(BRep_Tool.Triangulation_s(face, TopLoc_Location()).NbTriangles())
    mesh, reported = extract(surface, face)
    with open(a.output, "w") as f:
        json.dump(mesh, f)
    print(
        json.dumps(
            {
                "face_valid": valid,
                "occt_vs_numpy_surface_max_diff": evaluator_diff,
                "tolerance": tol,
                "linear_deflection": deflection,
                "angular_deflection": a.angular,
                "triangles": len(mesh["indices"]) // 3,
                "vertices": len(mesh["positions"]) // 3,
                "occt_reported_deflection_over_T": reported / tol,
                "triangles_over_runs": sorted(counts),
                "runs": len(walls),
                "median_wall_ms": statistics.median(walls) * 1e3,
                "median_cpu_ms": statistics.median(cpus) * 1e3,
                "min_wall_ms": min(walls) * 1e3,
                "min_cpu_ms": min(cpus) * 1e3,
            }
        )
    )


if __name__ == "__main__":
    main()
