"""Markdown tables of the corpus run (results.json from `corpus.py run`, solids.json from
`corpus.py solids`), as they appear in benches/compare/README.md.

A face passes (ours) when the CLI exits 0 and its mesh has: dense deviation <= T, the boundary
within T of the exact trimmed edges both ways, no zero-area triangle, no duplicate vertex, no
inverted triangle, and a 3D area within lower_bound.area_allowance of BRepGProp's. The codes in
the tables say what failed: exit, >T (dense), bnd, zero, dup, inv, area; for OCCT also floor (its
deflection floor, twice the face's largest edge/vertex tolerance, is above T: no deflection
reaches T) and exc (OCCT threw on the face; the message is in results.json).
"""

import collections

import lower_bound


def failures(r, side="ours"):
    o = r.get(side) or {}
    if o.get("exit"):
        return ["exit"]
    if o.get("status") == "exception":
        return ["exc"]
    if "triangles" not in o:
        return ["none"]
    T, out = r["T"], []
    if o["dense_deviation_over_T"] > 1:
        out.append(">T")
    b = max(o["boundary_mesh_to_exact_edge_over_T"] or 0, o["boundary_exact_edge_to_mesh_over_T"] or 0)
    if b > 1:
        out.append("bnd")
    if o["zero_area_uv"] or o["zero_area_3d"]:
        out.append("zero")
    if o["duplicate_vertices"]:
        out.append("dup")
    if o["inverted_triangles"]:
        out.append("inv")
    lb = r["lower_bound"]
    exact = o["area_3d"] / (1 + o["area_3d_rel_error"]) if o.get("area_3d_rel_error") is not None else None
    if exact and abs(o["area_3d"] - exact) > 2 * lower_bound.area_allowance(exact, lb["kappa_max"],
                                                                             lb["boundary_length"], T):
        out.append("area")
    if o.get("status") == "floor_above_T":  # OCCT: its deflection floor (2 x the edge tolerance) is above T
        out.append("floor")
    return out


def _fmt_ms(x):
    return "–" if x is None else (f"{x:.2f}" if x < 10 else f"{x:.0f}")


def _ratio(a, b):
    return f"{a / b:.2f}" if a and b else "–"


def _worst_dev(rows, side):
    return max((r[side].get("dense_deviation_over_T", 0) for r in rows if r.get(side)), default=0)


def summary(results):
    """One row per model and tolerance, and the corpus totals."""
    by = collections.OrderedDict()
    for r in results:
        by.setdefault((r["model"], r["factor"]), []).append(r)
    lines = ["| model | T | faces | ours pass | fails (faces) | worst dev / T ours | ours triangles | OCCT "
             "triangles | ours / OCCT | estimate | ours / estimate | ours ms | OCCT ms |",
             "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    totals = collections.defaultdict(lambda: collections.Counter())
    for (model, factor), rows in by.items():
        fails = [failures(r) for r in rows]
        codes = collections.Counter(c for f in fails for c in f)
        ours = sum(r["ours"].get("triangles", 0) for r in rows)
        occt = sum(r.get("occt", {}).get("triangles", 0) for r in rows)
        bound = sum(r["lower_bound"]["bound"] for r in rows)
        ms = sum(r["ours"].get("ms_min") or 0 for r in rows)
        oms = sum(r.get("occt", {}).get("ms_min") or 0 for r in rows)
        passed = sum(1 for f in fails if not f)
        t = totals[factor]
        t.update({"faces": len(rows), "pass": passed, "ours": ours, "occt": occt, "bound": bound, "ms": ms, "oms": oms})
        t["worst"] = max(t["worst"], _worst_dev(rows, "ours"))
        lines.append(f"| {model} | {factor:g} | {len(rows)} | {passed} | "
                     f"{', '.join(f'{c} {n}' for c, n in sorted(codes.items())) or '–'} | "
                     f"{_worst_dev(rows, 'ours'):.2f} | {ours} | {occt or '–'} | {_ratio(ours, occt)} | "
                     f"{bound:.0f} | {_ratio(ours, bound)} | {_fmt_ms(ms)} | {_fmt_ms(oms or None)} |")
    for factor, t in totals.items():
        lines.append(f"| **all** | {factor:g} | {t['faces']} | {t['pass']} | | {t['worst']:.2f} | {t['ours']} | "
                     f"{t['occt'] or '–'} | {_ratio(t['ours'], t['occt'])} | {t['bound']:.0f} | "
                     f"{_ratio(t['ours'], t['bound'])} | {_fmt_ms(t['ms'])} | {_fmt_ms(t['oms'] or None)} |")
    return "\n".join(lines)


def _max(rows, side, key):
    vals = [r[side][key] for r in rows if r.get(side) and r[side].get(key) is not None]
    return max(vals) if vals else None


def _f2(x):
    return "–" if x is None else f"{x:.2f}"


def per_class(results):
    """One row per surface class (the original face's OCCT surface type) and tolerance, and the
    totals: triangles (ours, OCCT, estimate), worst deviation / T of each mesher by check_mesh's
    dense same-(u, v) check and by OCCT's projection (occt_measure.py), zero-area and
    NormalDisagrees triangles of ours, failures of both."""
    by = collections.OrderedDict()
    for r in sorted(results, key=lambda r: (r["factor"] < 1e-3, r["kind"])):
        by.setdefault((r["kind"], r["factor"]), []).append(r)
    for factor in sorted({r["factor"] for r in results}, reverse=True):
        by[("**all**", factor)] = [r for r in results if r["factor"] == factor]
    lines = ["| class | T | faces | ours pass | ours fails (faces) | ours tri | OCCT tri | ours / OCCT | "
             "worst face ours / OCCT | estimate | ours dense / T | ours OCCT-measure / T | OCCT dense / T | "
             "OCCT OCCT-measure / T | ours zero-area tri | ours NormalDisagrees tri | OCCT fails | "
             "ours ms | OCCT ms |",
             "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|"]
    for (kind, factor), rows in by.items():
        fails = [failures(r) for r in rows]
        codes = collections.Counter(c for f in fails for c in f)
        ofails = collections.Counter(c for r in rows for c in failures(r, "occt") if r.get("occt"))
        ours = sum(r["ours"].get("triangles", 0) for r in rows)
        occt = sum((r.get("occt") or {}).get("triangles", 0) for r in rows)
        worst = max((r["ours"]["triangles"] / r["occt"]["triangles"] for r in rows
                     if r["ours"].get("triangles") and (r.get("occt") or {}).get("triangles")), default=None)
        bound = sum(r["lower_bound"]["bound"] for r in rows)
        zero = sum((r["ours"].get("zero_area_uv") or 0) + (r["ours"].get("zero_area_3d") or 0) for r in rows)
        nd = sum(r["ours"].get("normal_disagrees") or 0 for r in rows)
        ms = sum(r["ours"].get("ms_min") or 0 for r in rows)
        oms = sum((r.get("occt") or {}).get("ms_min") or 0 for r in rows)
        lines.append(
            f"| {kind} | {factor:g} | {len(rows)} | {sum(1 for f in fails if not f)} | "
            f"{', '.join(f'{c} {n}' for c, n in sorted(codes.items())) or '–'} | {ours} | {occt or '–'} | "
            f"{_ratio(ours, occt)} | {_f2(worst)} | {bound:.0f} | {_f2(_max(rows, 'ours', 'dense_deviation_over_T'))} | "
            f"{_f2(_max(rows, 'ours', 'occt_measure_over_T'))} | {_f2(_max(rows, 'occt', 'dense_deviation_over_T'))} | "
            f"{_f2(_max(rows, 'occt', 'occt_measure_over_T'))} | {zero} | {nd} | "
            f"{', '.join(f'{c} {n}' for c, n in sorted(ofails.items())) or '–'} | {_fmt_ms(ms)} | {_fmt_ms(oms or None)} |")
    return "\n".join(lines)


def _occt_d(c):
    """OCCT's deflection / T, and why when it did not reach T (tune()'s status)."""
    st = c.get("status", "within_T")
    if st == "exception":
        return "exception"
    d = f"{c.get('deflection_over_T', 0):.2f}" if c.get("deflection_over_T", 0) >= 0.005 else f"{c.get('deflection_over_T', 0):.1e}"
    if st == "floor_above_T":
        return f"{d} (not within T: floor {c['deflection_floor_over_T']:.1f} T)"
    return d if st == "within_T" else f"{d} ({st.replace('_', ' ')})"


def per_face(results):
    """Per model, one row per face and tolerance (in a <details> block)."""
    out = []
    by = collections.OrderedDict()
    for r in results:
        by.setdefault(r["model"], []).append(r)
    head = ("| face | kind | T | ours | dev / T | bnd / T | zero | ours tri | OCCT tri | OCCT d / T | "
            "ours / OCCT | estimate | ours ms | OCCT ms |\n|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for model, rows in by.items():
        body = []
        for r in rows:
            o, c = r["ours"], r.get("occt") or {}
            f = failures(r)
            b = max(o.get("boundary_mesh_to_exact_edge_over_T") or 0, o.get("boundary_exact_edge_to_mesh_over_T") or 0)
            body.append(f"| {r['face']} | {r['kind']} | {r['factor']:g} | {' '.join(f) or 'pass'} | "
                        f"{o.get('dense_deviation_over_T', 0):.2f} | {b:.2f} | "
                        f"{(o.get('zero_area_uv') or 0) + (o.get('zero_area_3d') or 0)} | {o.get('triangles', '–')} | "
                        f"{c.get('triangles', '–')} | {_occt_d(c)} | "
                        f"{_ratio(o.get('triangles'), c.get('triangles'))} | {r['lower_bound']['bound']:.0f} | "
                        f"{_fmt_ms(o.get('ms_min'))} | {_fmt_ms(c.get('ms_min'))} |")
        out.append(f"<details><summary>{model}: {len(rows) // 2} faces</summary>\n\n{head}\n" + "\n".join(body)
                   + "\n\n</details>")
    return "\n\n".join(out)


def _scene_cells(sc):
    if not sc:
        return "– | – | – | – | –"
    if sc.get("exit"):
        return f"exit {sc['exit']} | – | – | – | –"
    return (f"{sc['triangles']} | {sc['worst_face_over_T']:.2f} | {_fmt_ms(sc['ms'])} | {sc['open_edges']} | "
            f"{sc['winding_conflicts']}")


def solids_table(solids):
    lines = ["| model | faces | edges | T | OCCT triangles | OCCT d / T | OCCT worst face / T | OCCT ms (CPU) | "
             "OCCT open edges | ours per-face triangles | ours worst face / T | ours ms | ours open edges "
             "(faces alone) "
             "| ours scene (CLI) triangles | scene worst face / T | scene ms | scene open edges | scene winding "
             "conflicts | stitching |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for s in solids:
        st = s["stitching"]
        st_text = ("ok" if not st["same_direction_pairs"] else f"{len(st['same_direction_pairs'])} same-direction")
        for a in s["at"]:
            o, u = a["occt"], a["ours_per_face"]
            errs = f" ({len(u['errors'])} errors)" if u["errors"] else ""
            occt = (f"{o['triangles']} | {o['deflection_over_T']:.2f} | {o['worst_face_over_T']:.2f}"
                    f"{'' if o.get('status', 'within_T') == 'within_T' else ' (' + o['status'] + ')'} | "
                    f"{_fmt_ms(o['ms'])} ({_fmt_ms(o.get('cpu_ms'))}) | {o['open_edges']}"
                    if "triangles" in o else f"{o.get('status', '–')} | – | – | – | –")
            lines.append(f"| {s['model']} | {s['faces']} | {s['edges']} | {a['factor']:g} | {occt} | {u['triangles']}{errs} | "
                         f"{u['worst_face_over_T']:.2f} | {_fmt_ms(u['ms'])} | {u['open_edges']} | "
                         f"{_scene_cells(a.get('ours_scene'))} | {st_text} |")
    return "\n".join(lines)


def render(results, solids=None):
    parts = ["### Summary per surface class\n", per_class(results), "\n### Summary per model\n", summary(results),
             "\n### Per face\n", per_face(results)]
    if solids:
        parts += ["\n### Whole models\n", solids_table(solids)]
    return "\n".join(parts) + "\n"
