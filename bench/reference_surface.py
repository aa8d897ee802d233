"""The smooth reference surface of coarse shells (issue 13, items 1 and 2).

    /usr/bin/python3 bench/reference_surface.py            # writes docs/benchmarks/reference_surface.md
                                                           # and out/bench/reference_surface.json
    /usr/bin/python3 bench/reference_surface.py --quick    # accuracy table and the default
                                                           # panel size only, to out/bench/

Accuracy: the interpolating Loop surface (sspq_workbench.mesh.reference_surface) against OpenMesh's
interpolating modified butterfly (bench/peers/openmesh_butterfly.cpp, compiled here with g++
against Debian's OpenMesh) and the input facets themselves, on the coarse (~500 faces) sphere,
cylinder and torus samples and a 2k-face torus with a jittered grid, both schemes subdivided
LEVELS times: largest distance of the fine mesh's vertices to the exact surface (/ radius),
the mean curvature averaged over the faces (/ exact - 1), and per face
|k - k_exact| / max(|k1|, |k2|) exact for both principal curvatures (mean and max). Thrust
networks: the spread of the mean curvature (standard deviation / mean over the faces within
0.6 of the radius) of the Loop surface through the dome sample at 400 and 2000 faces, against
the 32k-face dome itself: how bumpy the smooth surface through a coarse network is. Curvature: sspq_workbench.curvature (the "ring" method) on the fine mesh, the
exact one at the face centroids; the cylinder's faces within a radius of its ends are left out.

Pipeline: every sample shell at COARSE_FACES faces, in metres (V / 1000, units="m"), at the
default panel size (about 500 panels) and at about 300 and 1500 panels, remeshed and
fabricated (planarised, split where needed; no files) once with surface="smooth" and once
with surface="facets" (the input's triangles, as before issue 13): quads share of the final
panels, share within the tolerance, gamma before and after planarisation, the largest corner
distance to the reference surface, to the input's facets and to the smooth surface (mm and
span / distance), panels split, time. Each run is a fresh process; a failure is recorded with its message.
"""

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine import machine_summary  # noqa: E402

# (name, sample parameters, faces): the coarse analytic samples, and a torus whose grid is
# jittered by 20% of a cell (irregular spacing, as in the thrust networks' lattices)
ANALYTIC = (("sphere", {}, 500), ("cylinder", {}, 500), ("torus", {}, 500),
            ("torus", {"jitter": 0.2}, 2000))
LEVELS = 3
SHELLS = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
COARSE_FACES = 2000
PANEL_COUNTS = (None, 300, 1500)   # None: convert's default panel size
SURFACES = ("smooth", "facets")
QUADS_TARGET = 0.95                # issue 13: share of quads among the final panels
SPAN_PER_DISTANCE = 500.0          # issue 13: every corner within span / 500
PEER_SOURCE = ROOT / "bench" / "peers" / "openmesh_butterfly.cpp"
PEER_BINARY = ROOT / "out" / "bench" / "openmesh_butterfly"


def butterfly(V, F, levels):
    """OpenMesh's modified butterfly subdivision of (V, F), `levels` steps."""
    if not PEER_BINARY.exists():
        PEER_BINARY.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(["g++", "-O2", "-std=c++17", "-o", str(PEER_BINARY), str(PEER_SOURCE),
                        "-lOpenMeshCore"], check=True)
    folder = PEER_BINARY.parent
    source, target = folder / "butterfly_in.txt", folder / "butterfly_out.txt"
    with open(source, "w") as out:
        out.write(f"{len(V)} {len(F)}\n")
        np.savetxt(out, V, "%.17g")
        np.savetxt(out, F, "%d")
    subprocess.run([str(PEER_BINARY), str(source), str(levels), str(target)], check=True)
    n, m = map(int, target.read_text().split("\n", 1)[0].split())
    values = np.loadtxt(target, skiprows=1, max_rows=n)
    faces = np.loadtxt(target, skiprows=1 + n, dtype=np.int64)
    return values, faces


def accuracy_rows():
    from sspq_workbench import sample
    from sspq_workbench.curvature.curvature import curvature
    from sspq_workbench.mesh.reference_surface import interpolating_loop
    from sspq_workbench.samples import analytic_surface

    schemes = {"interpolating Loop": lambda V, F: interpolating_loop(V, F, LEVELS),
               "modified butterfly (OpenMesh)": lambda V, F: butterfly(V, F, LEVELS),
               "input facets": lambda V, F: (V, F)}
    rows = []
    for name, params, faces in ANALYTIC:
        V, F = sample(name, faces=faces, **params)
        surface = analytic_surface(name)
        for scheme, make in schemes.items():
            start = time.perf_counter()
            W, G = make(V, F)
            seconds = time.perf_counter() - start
            k1, k2, _, _ = curvature(W, G)
            centroid = W[G].mean(axis=1)
            e1, e2, _, _ = surface.principal_curvature(centroid)
            keep = (np.abs(centroid[:, 2]) < 2.0 - 1.0 if name == "cylinder"
                    else np.ones(len(G), dtype=bool))
            scale = np.maximum(np.abs(e1), np.abs(e2))[keep]
            d1 = np.abs(k1 - e1)[keep] / scale
            d2 = np.abs(k2 - e2)[keep] / scale
            mean_h = np.mean((k1 + k2)[keep]) / np.mean((e1 + e2)[keep]) - 1.0
            distance = np.linalg.norm(surface.closest_point(W) - W, axis=1).max()
            label = name + "".join(f", {k} {v:g}" for k, v in params.items())
            rows.append({"name": label, "scheme": scheme, "input_faces": int(len(F)),
                         "faces": int(len(G)), "distance": float(distance),
                         "mean_H_error": float(mean_h), "k1_mean": float(d1.mean()),
                         "k1_max": float(d1.max()), "k2_mean": float(d2.mean()),
                         "k2_max": float(d2.max()), "seconds": seconds})
    return rows


NETWORK_FACES = ((400, 3), (2000, 2), (32000, 0))   # (dome sample faces, Loop steps)


def network_rows():
    from sspq_workbench import sample
    from sspq_workbench.curvature.curvature import curvature
    from sspq_workbench.mesh.reference_surface import interpolating_loop

    rows = []
    for faces, levels in NETWORK_FACES:
        V, F = sample("dome", faces=faces)
        W, G = interpolating_loop(V, F, levels) if levels else (V, F)
        k1, k2, _, _ = curvature(W, G)
        centroid = W[G].mean(axis=1)
        radius = np.ptp(V[:, 0]) / 2
        keep = np.linalg.norm(centroid[:, :2], axis=1) < 0.6 * radius
        H = 0.5 * (k1 + k2)[keep]
        rows.append({"input_faces": int(len(F)), "levels": levels, "faces": int(len(G)),
                     "H_mean": float(H.mean()), "H_spread": float(H.std() / H.mean())})
    return rows


def coarse_shells():
    """name -> (V in m, F): the coarse samples."""
    from sspq_workbench import sample
    shells = {}
    for name in SHELLS:
        V, F = sample(name, faces=COARSE_FACES)
        shells[f"{name} {COARSE_FACES // 1000}k"] = (V / 1000.0, F)
    return shells


def one_run(name, count, surface):
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.fabrication.fabrication import fabricate
    from sspq_workbench._native import helper
    from sspq_workbench.mesh.reference_surface import reference_surface
    from sspq_workbench.remesh.remesh import remesh

    V, F = coarse_shells()[name]
    V = V * 1000.0  # convert(units="m") works in mm
    h = default_panel_size(V, F) if count is None else default_panel_size(V, F, count)
    start = time.perf_counter()
    remeshed = remesh(V, F, panel_size=h, surface=surface)
    remesh_seconds = time.perf_counter() - start
    fabricated = fabricate(remeshed.quads, V, F, surface=remeshed.reference, step=False)
    s = fabricated.summary
    span = float(np.ptp(V, axis=0).max())
    smooth = (remeshed.reference if surface == "smooth"
              else reference_surface(V, F, h, surface="smooth"))
    to_smooth, _ = helper.reference_distances(fabricated.mesh.V, smooth.V, smooth.F)
    return {"input_faces": int(len(F)), "span_mm": span, "panel_size_mm": h,
            "levels": remeshed.measures["reference_levels"],
            "map_faces": remeshed.measures["map_faces"],
            "remesh_quads": remeshed.measures["quads"],
            "remesh_other": remeshed.measures["other_faces"],
            "panels": s["panels"], "quads": s["quads"],
            "within": s["within_tolerance"], "gamma_before": s["gamma_before"],
            "gamma_after": s["gamma"], "max_distance_mm": s["max_distance_mm"],
            "max_facet_distance_mm": s["max_facet_distance_mm"],
            "max_smooth_distance_mm": float(to_smooth.max()),
            "split": len(s["split_panels"]), "stop": fabricated.planarization.stop_reason,
            "remesh_s": remesh_seconds, "fabricate_s": sum(s["timings_s"].values())}


def run(name, count, surface):
    """One run in a fresh process; a failure is recorded with its message (last line)."""
    proc = subprocess.run([sys.executable, __file__, "--one", name, str(count), surface],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines() or [f"exit status {proc.returncode}"]
        return {"error": lines[-1]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def network_table(rows):
    lines = ["## The smooth surface through a coarse thrust network", "",
             "Dome sample (exact thrust networks at each resolution); mean curvature H over the "
             "faces within 0.6 of the radius: mean (1/m) and spread (std / mean).", "",
             "| input faces | Loop steps | faces | H mean 1/m | H spread |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['input_faces']} | {r['levels']} | {r['faces']} | "
                     f"{r['H_mean'] * 1e3:.4f} | {100 * r['H_spread']:.1f}% |")
    return lines + [""]


def accuracy_table(rows):
    lines = ["## Accuracy: interpolating Loop against modified butterfly",
             "", "Coarse analytic samples (faces as given), "
             f"{LEVELS} subdivision "
             "steps; distance of the fine vertices to the exact surface / radius (torus: "
             "/ tube radius); mean H: the mean curvature averaged over the faces, / exact - 1; "
             "|dk|: per face |k - k_exact| / max(|k1|, |k2|) exact, mean and max.", "",
             "| surface | scheme | faces | max distance | mean H error | |dk1| mean / max | "
             "|dk2| mean / max | time s |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['name']} | {r['scheme']} | {r['input_faces']} -> {r['faces']} | "
                     f"{r['distance']:.2e} | {100 * r['mean_H_error']:+.2f}% | "
                     f"{100 * r['k1_mean']:.1f}% / {100 * r['k1_max']:.1f}% | "
                     f"{100 * r['k2_mean']:.1f}% / {100 * r['k2_max']:.1f}% | "
                     f"{r['seconds']:.2f} |")
    return lines + [""]


def pipeline_table(rows):
    lines = ["## Coarse shells in metres: quads, tolerance, gamma, distance",
             "", "Per shell and panel count (default: about 500), smooth (the interpolating "
             "Loop reference) against facets (the input's triangles, the pipeline before "
             "issue 13). quads: share of the final panels (target "
             f"{100 * QUADS_TARGET:.0f}%); distance: largest corner distance to the reference "
             f"surface (target span / {SPAN_PER_DISTANCE:g}), to the input's facets and to the smooth "
             "surface of the same panel size (for the facets runs: how far their corners are "
             "from the shell the vertices describe). levels 0: the input is not coarse at this "
             "panel size and is its own reference, so both runs are the same run.", "",
             "| shell | panels target | surface | h mm | levels | map faces | panels | quads | "
             "within tol. | gamma before | gamma after | max dist. ref mm (span /) | "
             "max dist. facets mm | max dist. smooth surface mm | split | remesh s | "
             "fabricate s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        head = f"| {r['name']} | {r['count'] or 'default'} | {r['surface']} |"
        if "error" in r:
            lines.append(f"{head} FAILED: {r['error']} |")
            continue
        lines.append(
            f"{head} {r['panel_size_mm']:.0f} | {r['levels']} | {r['map_faces']} | "
            f"{r['panels']} | {100 * r['quads'] / r['panels']:.1f}% | "
            f"{100 * r['within'] / r['panels']:.1f}% | {r['gamma_before']:.2e} | "
            f"{r['gamma_after']:.2e} | {r['max_distance_mm']:.1f} "
            f"({r['span_mm'] / r['max_distance_mm']:.0f}) | {r['max_facet_distance_mm']:.1f} | "
            f"{r['max_smooth_distance_mm']:.1f} | "
            f"{r['split']} | {r['remesh_s']:.1f} | {r['fabricate_s']:.1f} |")
    return lines + [""]


def summary_table(rows):
    """Per panel count, smooth against facets over the shells: the ratio of gamma before
    planarisation (facets / smooth), quads share."""
    lines = ["## Summary: smooth against facets", "",
             "| shell | panels target | gamma before facets / smooth | quads facets -> smooth "
             "| split facets -> smooth |", "|---|---|---|---|---|"]
    by = {(r["name"], r["count"], r["surface"]): r for r in rows}
    for (name, count, surface), r in by.items():
        if surface != "smooth":
            continue
        f = by.get((name, count, "facets"))
        if f is None or "error" in r or "error" in f:
            continue
        lines.append(f"| {name} | {count or 'default'} | "
                     f"{f['gamma_before'] / r['gamma_before']:.2f} | "
                     f"{100 * f['quads'] / f['panels']:.1f}% -> "
                     f"{100 * r['quads'] / r['panels']:.1f}% | {f['split']} -> {r['split']} |")
    return lines + [""]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--one", nargs=3, metavar=("NAME", "COUNT", "SURFACE"))
    args = parser.parse_args()
    if args.one:
        count = None if args.one[1] == "None" else int(args.one[1])
        print(json.dumps(one_run(args.one[0], count, args.one[2])))
        return
    accuracy = accuracy_rows()
    for r in accuracy:
        print(f"{r['name']} {r['scheme']}: mean H {r['mean_H_error']:+.4f}, "
              f"|dk2| mean {r['k2_mean']:.4f}", flush=True)
    rows = []
    counts = PANEL_COUNTS[:1] if args.quick else PANEL_COUNTS
    networks = network_rows()
    for name in coarse_shells():
        for count in counts:
            for surface in SURFACES:
                smooth = rows[-1] if surface == "facets" else None
                if smooth is not None and smooth.get("levels") == 0:
                    # not coarse at this panel size: the smooth run used the facets as well
                    r = dict(smooth, same_as_smooth=True)
                else:
                    r = run(name, count, surface)
                r.update(name=name, count=count, surface=surface)
                rows.append(r)
                print(f"{name} {count} {surface}: " + (r["error"] if "error" in r else
                      f"quads {r['quads']}/{r['panels']}, gamma before {r['gamma_before']:.3e}, "
                      f"max distance {r['max_distance_mm']:.1f} mm"), flush=True)
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "reference_surface.json").write_text(json.dumps(
        {"accuracy": accuracy, "networks": networks, "pipeline": rows}, indent=2))
    text = "\n".join(
        ["# Reference surface of coarse shells (issue 13)", "",
         f"Generated by `bench/reference_surface.py{' --quick' if args.quick else ''}`; "
         f"machine: {machine_summary()}.", ""]
        + accuracy_table(accuracy) + network_table(networks) + pipeline_table(rows) + summary_table(rows)) + "\n"
    target = (out / "reference_surface.md" if args.quick
              else ROOT / "docs" / "benchmarks" / "reference_surface.md")
    discussion = ""
    if target.exists() and "## Discussion" in target.read_text():
        discussion = "\n## Discussion" + target.read_text().split("## Discussion", 1)[1]
    target.write_text(text + discussion)
    print(f"-> {target}")


if __name__ == "__main__":
    main()
