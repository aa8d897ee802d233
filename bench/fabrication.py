"""Planarisation and glass panels on the sample shells (issue 5), against libigl.

    bash bench/setup_venv.sh                          # once, for the libigl peer
    /usr/bin/python3 bench/fabrication.py             # all six shells: docs/benchmarks/fabrication.md
    /usr/bin/python3 bench/fabrication.py --quick     # dome and square only: out/bench/

Shells: sspq_workbench.sample(name, faces=20000), every default shell (10 m span; rect 20 m x
10 m). Three inputs per shell, each about 2000 panels, in mm:
  near-PQ    what the remesh stage should deliver (planar quads, trimmed boundary polygons,
             gamma ~1e-4 from noise): the lifted grid below planarised to 0.02 mm by SSPQ
             with closeness and boundary nearly off (gamma 3e-5), so that it settles on a
             nearby surface that carries it (within 31 mm of the dome, up to 0.9 m from the
             vaults), each face split into triangles as the reference surface, then every
             vertex moved by N(0, sigma^2) noise with sigma chosen so that the noise adds
             1e-4 to gamma. Distances are to that reference.
  remesh     sspq_workbench.remesh.remesh(V, F, panel_size) of the shell as the remesh stage stands,
             its boundary slivers collapsed (sspq_workbench.remesh.boundary_cleanup; the few left
             are counted in out/bench/fabrication.json). Distances are to the shell.
  lifted     a plan grid laid over the shell and lifted onto it (tests/lifted_quad_grids.py),
             plus 0.1 mm noise. Not a conjugate net except on the dome, so on the vaults it is
             far from any planar-quad mesh. Distances are to the shell.
SSPQ: sspq_workbench.fabrication.planarize (tolerance 0.5 mm, then 0.1 mm; on the remesh input with its
default distance limit, span / 500, beyond which panels are split into triangles, "split" in
the table; the synthetic inputs without a limit) and the FreeCAD panel solids
(sspq_workbench.fabrication.panel_solids, 10 mm glass, joints cut at gap 0) timed separately (median of --repeats
runs; the solids once, without FreeCAD's import), and the STEP file of those solids
(sspq_workbench.fabrication.panel_export.export_step, one named product per panel) once. libigl:
igl.planarize_quad_mesh (2.6.3, Shape-Up without closeness) in bench/.venv through
bench/peers/libigl_planarize.py, on the quads only (it takes no other polygons), threshold
2 * tolerance / mean diagonal (the diagonals of a twisted quad are twice its deviation
apart), at most 1000 iterations; its deviation is measured like ours (largest corner
distance from the least-squares plane, over the quads). Raw results: out/bench/fabrication.json.

    /usr/bin/python3 bench/fabrication.py --nesting   # the Nesting section only (issue 15)

Nesting: the glass outlines (10 mm joint gap, 10 mm glass, joints cut on the bisecting
planes) of the bundled dome at convert's default panel size (what `make demo` makes) and of
the six remesh inputs above (about 2000 panels each), nested on 6000 x 3210 mm sheets with
20 mm margins and 10 mm kerf by: SSPQ's cut_sheets (minimal-area orientation, pairs,
MaxRects; time = cut_sheets.nest_panels with the panel areas, median of 3, and the whole
layout with the label points); the same with mirroring allowed (mirror=True: a panel may
pair with one of the other hand, uncoated glass only); the same without pairs (every panel's own rectangle packed
by cut_sheets.maxrects_pack: what SSPQ did before panel_pairs); the row packer of issue 5
(bench/nesting_peers.py: id order, never turned, 20 mm between
panels); libnest2d (python3-pynest2d, NFP placer, 4 turns) on the dome only (on 200 random
quads it took 30 s). Utilisation: glass area / area of the sheets used.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import sspq_workbench as sspq  # noqa: E402
from lifted_quad_grids import lifted_quad_grid, perturb  # noqa: E402
from machine import kept_tail, load_summary, machine_info, machine_summary  # noqa: E402
from sspq_workbench._native import helper  # noqa: E402
from sspq_workbench.fabrication.panel_geometry import (is_simple_polygon, panel_cuts, panel_planes,  # noqa: E402
                                                       polygon_area)
from sspq_workbench.fabrication.planarize import PlanarizeWeights, planarize  # noqa: E402
from sspq_workbench.remesh.remesh import remesh  # noqa: E402

VENV_PYTHON = ROOT / "bench" / ".venv" / "bin" / "python"
PEER = ROOT / "bench" / "peers" / "libigl_planarize.py"
SHELLS = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
QUICK_SHELLS = ("dome", "square")
# Panel sizes (mm) for about 2000 panels: remesh panel size, lifted-grid spacing.
REMESH_SIZE = {"dome": 214, "square": 254, "rect": 345, "lshape": 240, "holes": 265,
               "anisotropic": 256}
GRID_SPACING = {"dome": 10000 / 50, "square": 10000 / 45, "rect": 10000 / 32,
                "lshape": 5000 / 26, "holes": 10000 / 47, "anisotropic": 10000 / 45}
SPAN = {"rect": 20000.0}  # mm; the others 10 m
TOLERANCES = (0.5, 0.1)
NEAR_PQ_GAMMA = 1e-4
NEAR_PQ_BASE = 0.02  # mm: the planar-quad mesh the near-PQ input starts from
# planarity pinned at the start value the near-PQ bases were made with (the default grew to
# 1000, which leaves the holes base 1.1 mm off planar after 3000 iterations)
NEAR_PQ_WEIGHTS = PlanarizeWeights(planarity=100.0, closeness=1e-3, boundary=1e-3,
                                   position=0.0)
LIFTED_NOISE = 0.1  # mm
TARGET = {"share": 1.0, "distance_of_span": 0.002, "seconds": 5.0}


def fan_triangles(mesh):
    """Each face of the PolygonMesh split into a fan from its first corner."""
    F = [(f[0], f[c], f[c + 1]) for f in mesh.faces() for c in range(1, len(f) - 1)]
    return np.array(F, dtype=np.int32)


def gamma(mesh):
    return helper.quad_mesh_measures(mesh.V, mesh.start, mesh.index)["gamma"]


def inputs(name):
    """{family: (quads, reference_V, reference_F, note, split_distance)} for the shell `name`:
    the remesh family with planarize's default distance limit (what convert does), the
    synthetic ones without (they measure the planariser)."""
    V, F = sspq.sample(name, faces=20000)
    remeshed = remesh(V, F, panel_size=REMESH_SIZE[name])
    lifted = lifted_quad_grid(V, F, GRID_SPACING[name])
    planar = planarize(lifted, V, F, tolerance=NEAR_PQ_BASE, max_iterations=3000,
                       weights=NEAR_PQ_WEIGHTS).mesh
    ref_V, ref_F = planar.V, fan_triangles(planar)
    unit = gamma(perturb(planar, 1.0, seed=11)) - gamma(planar)  # gamma added per mm of noise
    sigma = NEAR_PQ_GAMMA / unit
    near = perturb(planar, sigma, seed=11)
    lifted = perturb(lifted, LIFTED_NOISE, seed=12)
    return {"near-PQ": (near, ref_V, ref_F, f"sigma {sigma:.3g} mm", math.inf),
            "remesh": (remeshed.quads, V, F,
                       f"panel size {REMESH_SIZE[name]} mm, slivers collapsed "
                       f"{remeshed.measures['slivers_removed']}, left "
                       f"{remeshed.measures['slivers_left']}", None),
            "lifted": (lifted, V, F, f"spacing {GRID_SPACING[name]:.0f} mm", math.inf)}


def flat_outlines(mesh, planes):
    """Each face's corners in its plane's frame (panel_outlines without its checks)."""
    out = []
    for f, (a, b) in enumerate(zip(mesh.start[:-1], mesh.start[1:])):
        P = mesh.V[mesh.index[a:b]] - planes.origin[f]
        out.append(np.c_[P @ planes.e1[f], P @ planes.e2[f]])
    return out


def quads_only(mesh):
    """(V, Q) of the mesh's quads, unreferenced vertices dropped."""
    quads = mesh.subset(mesh.corner_counts() == 4)
    return quads.V, quads.index.reshape(-1, 4)


def deviations(V, Q):
    out = []
    for q in Q:
        C = V[q] - V[q].mean(axis=0)
        n = np.linalg.svd(C)[2][-1]
        out.append(np.abs(C @ n).max())
    return np.array(out)


def run_libigl(V, Q, tolerance, repeats):
    diagonals = np.r_[np.linalg.norm(V[Q[:, 2]] - V[Q[:, 0]], axis=1),
                      np.linalg.norm(V[Q[:, 3]] - V[Q[:, 1]], axis=1)].mean()
    with tempfile.TemporaryDirectory() as tmp:
        inp, outp = os.path.join(tmp, "in.npz"), os.path.join(tmp, "out.npz")
        np.savez(inp, V=V, Q=Q, max_iter=1000, threshold=2 * tolerance / diagonals,
                 repeats=repeats)
        subprocess.run([str(VENV_PYTHON), str(PEER), inp, outp], check=True)
        out = np.load(outp)
        return out["V"], float(out["time_s"]), str(out["libigl_version"])


def measure(case, tolerance, repeats, with_solids, with_libigl):
    quads, ref_V, ref_F, note, split_distance = case
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = planarize(quads, ref_V, ref_F, tolerance=tolerance, split_distance=split_distance)
        times.append(time.perf_counter() - t0)
    after = result.mesh
    _, _, dev_before = helper.polygon_planes(quads.V, quads.start, quads.index)
    planes = panel_planes(after)
    distance, to_boundary = helper.reference_distances(after.V, ref_V, ref_F)
    held = result.held_boundary
    span = SPAN.get(case_name[0], 10000.0)
    row = {
        "panels": int(after.face_count), "quads": int(np.count_nonzero(after.corner_counts() == 4)),
        "note": note, "tolerance_mm": tolerance,
        "gamma_before": gamma(quads), "gamma_after": gamma(after),
        "max_deviation_before_mm": float(dev_before.max()),
        "max_deviation_after_mm": float(planes.deviation.max()),
        "share_within_0.5": float(np.mean(planes.deviation <= 0.5)),
        "share_within_0.1": float(np.mean(planes.deviation <= 0.1)),
        "max_distance_mm": float(distance.max()), "mean_distance_mm": float(distance.mean()),
        "max_distance_of_span": float(distance.max() / span),
        "max_boundary_distance_mm": float(to_boundary[held].max()) if held.any() else 0.0,
        "max_displacement_mm": float(np.linalg.norm(after.V - quads.V, axis=1).max()),
        "iterations": result.iterations, "stop": result.stop_reason,
        "split_panels": int(len(result.split_faces)),
        "time_helper_s": float(np.median(times)), "times_helper_s": times,
    }
    row["crossed_panels"] = int(sum(not is_simple_polygon(o) for o in flat_outlines(after, planes)))
    if with_solids and row["crossed_panels"] == 0:
        from sspq_workbench.fabrication.freecad_import import freecad_modules
        from sspq_workbench.fabrication.panel_solids import panel_solids
        freecad_modules()
        cuts = panel_cuts(after, planes, gap=0.0, thickness=10.0)
        t0 = time.perf_counter()
        solids = panel_solids(planes, cuts)
        row["time_solids_s"] = time.perf_counter() - t0
        assert len(solids) == after.face_count
        from sspq_workbench.fabrication.panel_export import export_step
        from sspq_workbench.fabrication.panel_geometry import panel_names
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            export_step(os.path.join(tmp, "panels.step"), solids, panel_names(len(solids)))
            row["time_step_s"] = time.perf_counter() - t0
    if with_libigl:
        V, Q = quads_only(quads)
        W, seconds, version = run_libigl(V, Q, tolerance, 1)  # a single run: it can take 30 s
        dev = deviations(W, Q)
        d, _ = helper.reference_distances(W, ref_V, ref_F)
        row["libigl"] = {"version": version, "time_s": seconds, "quads": int(len(Q)),
                         "max_deviation_after_mm": float(dev.max()),
                         "share_within_0.5": float(np.mean(dev <= 0.5)),
                         "share_within_0.1": float(np.mean(dev <= 0.1)),
                         "max_distance_mm": float(d.max()), "mean_distance_mm": float(d.mean())}
    return row


case_name = [None]


def share(x):
    """A share as a percentage that shows 100% only when it is all."""
    return "100%" if x >= 1.0 else f"{np.floor(1000 * x) / 10:.1f}%"


def fmt(x, digits=3):
    return f"{x:.{digits}g}"


def write_markdown(path, results, info):
    lines = ["# Planarisation and glass panels (issue 5)", "",
             "Generated by `bench/fabrication.py` (the sections above *Discussion* are rewritten "
             "on every run).", "",
             f"Machine: {machine_summary(info)}; {load_summary(info)}; {info['date']}.", "",
             "Inputs and method: see the docstring of `bench/fabrication.py`. Deviation: largest "
             "distance of a panel corner from its least-squares plane. Distance: of the "
             "vertices to the reference surface. Boundary: largest distance of a boundary vertex "
             "that started on the reference's boundary from it. Times: helper = "
             "`sspq_workbench.fabrication.planarize` (median), solids = the FreeCAD panel solids, STEP = "
             "writing them to a STEP file (not part of the targets).", ""]
    targets = (f"Targets (0.5 mm tolerance): {100 * TARGET['share']:.0f}% of panels within "
               f"0.5 mm, max distance below {100 * TARGET['distance_of_span']:.1f}% of the span, "
               f"helper + solids under {TARGET['seconds']:g} s.")
    lines += ["## Tolerance 0.5 mm", "", targets, "",
              "| shell | input | panels (quads; split) | gamma before / after | max deviation before / "
              "after (mm) | within 0.5 / 0.1 mm | distance max / mean (mm) | max / span | "
              "boundary (mm) | crossed panels | iterations | helper + solids (s) | STEP (s) | "
              "targets |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for (shell, family), rows in results.items():
        r = rows["0.5"]
        total = r["time_helper_s"] + r.get("time_solids_s", 0.0)
        ok = (r["share_within_0.5"] >= TARGET["share"] and r["crossed_panels"] == 0 and
              r["max_distance_of_span"] < TARGET["distance_of_span"] and total < TARGET["seconds"])
        solids = f"{r['time_solids_s']:.2f}" if "time_solids_s" in r else "n/a"
        step = f"{r['time_step_s']:.2f}" if "time_step_s" in r else "n/a"
        lines.append(
            f"| {shell} | {family} | {r['panels']} ({r['quads']}; {r['split_panels']}) | "
            f"{r['gamma_before']:.2e} / "
            f"{r['gamma_after']:.2e} | {fmt(r['max_deviation_before_mm'])} / "
            f"{fmt(r['max_deviation_after_mm'])} | {share(r['share_within_0.5'])} / "
            f"{share(r['share_within_0.1'])} | {fmt(r['max_distance_mm'])} / "
            f"{fmt(r['mean_distance_mm'])} | {100 * r['max_distance_of_span']:.3f}% | "
            f"{fmt(r['max_boundary_distance_mm'])} | {r['crossed_panels']} | "
            f"{r['iterations']} ({r['stop']}) | {r['time_helper_s']:.2f} + {solids} | {step} | "
            f"{'met' if ok else 'not met'} |")
    lines += ["", "## Tolerance 0.1 mm (helper only)", "",
              "| shell | input | max deviation after (mm) | within 0.1 mm | distance max / mean (mm) "
              "| boundary (mm) | iterations | helper (s) |", "|---|---|---|---|---|---|---|---|"]
    for (shell, family), rows in results.items():
        r = rows["0.1"]
        lines.append(f"| {shell} | {family} | {fmt(r['max_deviation_after_mm'])} | "
                     f"{share(r['share_within_0.1'])} | {fmt(r['max_distance_mm'])} / "
                     f"{fmt(r['mean_distance_mm'])} | {fmt(r['max_boundary_distance_mm'])} | "
                     f"{r['iterations']} ({r['stop']}) | {r['time_helper_s']:.2f} |")
    if any("libigl" in rows["0.5"] for rows in results.values()):
        version = next(rows["0.5"]["libigl"]["version"] for rows in results.values()
                       if "libigl" in rows["0.5"])
        lines += ["", f"## libigl {version} `planarize_quad_mesh`, tolerance 0.5 mm (quads only)",
                  "", "| shell | input | quads | max deviation after (mm) | within 0.5 / 0.1 mm | "
                  "distance max / mean (mm) | time (s) | SSPQ helper (s) |",
                  "|---|---|---|---|---|---|---|---|"]
        for (shell, family), rows in results.items():
            r = rows["0.5"]
            g = r.get("libigl")
            if g:
                lines.append(f"| {shell} | {family} | {g['quads']} | "
                             f"{fmt(g['max_deviation_after_mm'])} | "
                             f"{share(g['share_within_0.5'])} / {share(g['share_within_0.1'])} "
                             f"| {fmt(g['max_distance_mm'])} / {fmt(g['mean_distance_mm'])} | "
                             f"{g['time_s']:.2f} | {r['time_helper_s']:.2f} |")
    # the Nesting section (written by --nesting) and the Discussion are kept
    tail = kept_tail(path, "## Nesting (issue 15)", "## Discussion")
    path.write_text("\n".join(lines) + "\n\n" + tail)


NESTING_SHEET = (6000.0, 3210.0)
NESTING_MARGIN, NESTING_KERF = 20.0, 10.0
NESTING_TARGET = {"utilisation": 0.70, "seconds_2000": 10.0}


def nesting_inputs(shells):
    """{name: outlines}: the bundled dome at convert's default panel size, then the remesh
    input of each shell, planarised, cut with a 10 mm gap and 10 mm glass."""
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.samples import bundled_sample_path

    V, F = sspq.read_mesh(bundled_sample_path("dome"))
    size = default_panel_size(V, F)
    cases = {f"dome (bundled, make demo, {size:.0f} mm)": (V, F, size)}
    for name in shells:
        V, F = sspq.sample(name, faces=20000)
        cases[f"{name} ({REMESH_SIZE[name]} mm)"] = (V, F, REMESH_SIZE[name])
    out = {}
    for label, (V, F, size) in cases.items():
        quads = remesh(V, F, panel_size=size).quads
        mesh = planarize(quads, V, F, tolerance=0.5).mesh
        planes = panel_planes(mesh)
        out[label] = panel_cuts(mesh, planes, gap=10.0, thickness=10.0).blank
        print(f"  {label}: {len(out[label])} panels", flush=True)
    return out


def measure_nesting(outlines, with_pynest2d):
    from nesting_peers import pynest2d_sheet_count, row_pack_sheet_count
    from sspq_workbench.fabrication import cut_sheets

    sheet_area = NESTING_SHEET[0] * NESTING_SHEET[1]
    glass = sum(polygon_area(o) for o in outlines)
    usable = np.array(NESTING_SHEET) - 2 * NESTING_MARGIN
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        areas = np.array([polygon_area(o) for o in outlines])
        cut_sheets.nest_panels(outlines, areas, usable, NESTING_KERF)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    layout = cut_sheets.layout_cut_sheets(outlines, [str(i) for i in range(len(outlines))],
                                          NESTING_SHEET, NESTING_MARGIN, NESTING_KERF)
    row = {"panels": len(outlines), "glass_m2": glass * 1e-6,
           "sspq": {"sheets": layout.sheet_count, "utilisation": layout.utilisation,
                    "oversize": len(layout.oversize), "nesting_s": float(np.median(times)),
                    "layout_s": time.perf_counter() - t0}}
    mirrored = cut_sheets.layout_cut_sheets(outlines, [str(i) for i in range(len(outlines))],
                                            NESTING_SHEET, NESTING_MARGIN, NESTING_KERF,
                                            mirror=True)
    row["mirror"] = {"sheets": mirrored.sheet_count, "utilisation": mirrored.utilisation,
                     "mirrored": len(mirrored.mirrored_panels)}
    _, boxes, fits = cut_sheets.panel_orientations(outlines, usable)  # no pairs
    alone = int(cut_sheets.maxrects_pack(boxes[fits] + NESTING_KERF, usable + NESTING_KERF)[0].max()) + 1
    row["alone"] = {"sheets": alone, "utilisation": glass / (alone * sheet_area)}
    rows = row_pack_sheet_count(outlines, NESTING_SHEET, NESTING_MARGIN)
    row["rows"] = {"sheets": rows, "utilisation": glass / (rows * sheet_area) if rows else None}
    if with_pynest2d:
        sheets, seconds = pynest2d_sheet_count(outlines, NESTING_SHEET, NESTING_MARGIN,
                                               NESTING_KERF)
        row["pynest2d"] = {"sheets": sheets, "utilisation": glass / (sheets * sheet_area),
                           "seconds": seconds}
    return row


def write_nesting(path, results, info):
    """Replace (or add, before Discussion) the Nesting section of the markdown file."""
    def pct(x):
        return "n/a" if x is None else f"{100 * x:.1f}%"

    lines = ["## Nesting (issue 15)", "",
             f"Machine: {machine_summary(info)}; {load_summary(info)}; {info['date']}. "
             "Method: see the docstring of `bench/fabrication.py` (`--nesting`). Targets: at "
             f"least {100 * NESTING_TARGET['utilisation']:.0f}% glass use on the bundled dome; "
             f"nesting 2000 panels in under {NESTING_TARGET['seconds_2000']:g} s.", "",
             "| input | panels | glass (m^2) | SSPQ sheets | SSPQ use | SSPQ nesting (s) | "
             "SSPQ layout with labels (s) | mirroring allowed: sheets, use (panels mirrored) | "
             "no pairs: sheets | no pairs: use | row packer sheets "
             "| row packer use | libnest2d sheets | libnest2d use | libnest2d (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, r in results.items():
        n = r.get("pynest2d")
        n_time = f"{n['seconds']:.1f}" if n else ""
        lines.append(
            f"| {label} | {r['panels']} | {r['glass_m2']:.1f} | {r['sspq']['sheets']} | "
            f"{pct(r['sspq']['utilisation'])} | {r['sspq']['nesting_s']:.2f} | "
            f"{r['sspq']['layout_s']:.2f} | {r['mirror']['sheets']}, "
            f"{pct(r['mirror']['utilisation'])} ({r['mirror']['mirrored']}) | "
            f"{r['alone']['sheets']} | "
            f"{pct(r['alone']['utilisation'])} | {r['rows']['sheets'] or 'aborts'} | "
            f"{pct(r['rows']['utilisation'])} | {n['sheets'] if n else 'not run'} | "
            f"{pct(n['utilisation']) if n else ''} | {n_time} |")
    section = "\n".join(lines) + "\n\n"
    old = path.read_text() if path.exists() else "## Discussion\n\n(to be written)\n"
    if "## Nesting (issue 15)" in old:
        start = old.index("## Nesting (issue 15)")
        end = old.index("## Discussion", start)
        old = old[:start] + old[end:]
    at = old.index("## Discussion")
    path.write_text(old[:at] + section + old[at:])


def run_nesting(args):
    info = machine_info()
    shells = args.shells or SHELLS
    print("nesting: making the inputs ...", flush=True)
    inputs_ = nesting_inputs(shells)
    results = {}
    for i, (label, outlines) in enumerate(inputs_.items()):
        results[label] = measure_nesting(outlines, with_pynest2d=(i == 0 and not args.no_pynest2d))
        r = results[label]
        print(f"  {label}: SSPQ {r['sspq']['sheets']} sheets {100 * r['sspq']['utilisation']:.1f}% "
              f"in {r['sspq']['nesting_s']:.2f} s; rows {r['rows']['sheets']}"
              + (f"; libnest2d {r['pynest2d']['sheets']} in {r['pynest2d']['seconds']:.1f} s"
                 if "pynest2d" in r else ""), flush=True)
    info["load_after"] = os.getloadavg()
    outdir = Path(args.outdir) if args.outdir else ROOT / "out" / "bench"
    outdir.mkdir(parents=True, exist_ok=True)
    with open(outdir / "nesting.json", "w") as out:
        json.dump({"machine": info, "results": results}, out, indent=1)
    doc = ROOT / "docs" / "benchmarks" / "fabrication.md"
    write_nesting(doc, results, info)
    print(f"written {doc} and {outdir / 'nesting.json'}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="dome and square only, to out/bench/")
    parser.add_argument("--shells", nargs="+", choices=SHELLS)
    parser.add_argument("--no-libigl", action="store_true")
    parser.add_argument("--no-solids", action="store_true", help="skip the FreeCAD solids")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--outdir", default=None)
    parser.add_argument("--nesting", action="store_true",
                        help="only the nesting comparison (the Nesting section)")
    parser.add_argument("--no-pynest2d", action="store_true")
    args = parser.parse_args(argv)
    if args.nesting:
        try:
            import pynest2d  # noqa: F401
        except ImportError:
            print("python3-pynest2d is missing (apt-get install python3-pynest2d): libnest2d skipped")
            args.no_pynest2d = True
        return run_nesting(args)
    shells = args.shells or (QUICK_SHELLS if args.quick else SHELLS)
    with_libigl = not args.no_libigl and VENV_PYTHON.exists()
    if not args.no_libigl and not with_libigl:
        print("bench/.venv is missing: libigl skipped (bash bench/setup_venv.sh)")
    info = machine_info()
    results = {}
    for shell in shells:
        print(f"{shell}: making the inputs ...", flush=True)
        for family, case in inputs(shell).items():
            case_name[0] = shell
            rows = {}
            for tolerance in TOLERANCES:
                first = tolerance == TOLERANCES[0]
                rows[f"{tolerance:g}"] = measure(case, tolerance, args.repeats,
                                                 first and not args.no_solids,
                                                 first and with_libigl)
            results[(shell, family)] = rows
            r = rows["0.5"]
            print(f"  {family:8s} {r['panels']} panels: deviation {r['max_deviation_before_mm']:.3g} -> "
                  f"{r['max_deviation_after_mm']:.3g} mm, {r['iterations']} iterations, distance max "
                  f"{r['max_distance_mm']:.3g} mm, {r['time_helper_s']:.2f} s", flush=True)
    info["load_after"] = os.getloadavg()
    outdir = Path(args.outdir) if args.outdir else ROOT / "out" / "bench"
    outdir.mkdir(parents=True, exist_ok=True)
    with open(outdir / "fabrication.json", "w") as out:
        json.dump({"machine": info, "results": {f"{s}/{f}": r for (s, f), r in results.items()}},
                  out, indent=1)
    doc = (outdir / "fabrication.md") if (args.quick or args.shells) else \
        ROOT / "docs" / "benchmarks" / "fabrication.md"
    write_markdown(doc, results, info)
    print(f"written {doc} and {outdir / 'fabrication.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
