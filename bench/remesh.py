"""Remeshing into quad panels on every sample shell (paper Table 2; issue 4).

    /usr/bin/python3 bench/remesh.py            # Table 2 at 20k and 50k faces, timings at
                                                # 20k and 200k faces (conjugate), writes
                                                # docs/benchmarks/remesh.md and
                                                # out/bench/remesh.json, ~15 min
    /usr/bin/python3 bench/remesh.py --quick    # 20k faces only, writes out/bench/remesh.md

Per sample shell and size: sspq_workbench.remesh.remesh with the panel size
h = default_panel_size(V, F, 2000) (about 2,000 panels at every input resolution) in the
VARIANTS below. Table 2 compares the paper's baseline, "principal plain MIQ" (the smoothed
principal cross with the plain MIQ energy, direction_weight=1), with "conjugate" (the
paper's field, the defaults: direction-weighted energy); ratio = gamma of the baseline /
gamma of conjugate, against the issue's 3x target. Also: "principal weighted" (the principal
cross with the default weight: the field alone), "conjugate plain energy" (the conjugate
field with weight 1: the energy alone) and, at 20k faces only, both fields smooth
(alignment 100, closer to MIQ's own cross field, which follows the curvature only where it
is strongly anisotropic). Reported: gamma (Eq. 9) and phi (Eq. 8), quads and other faces,
flipped triangles before and after the repair, the same ratio over the interior quads
(gamma_interior: the quads with no corner on the boundary, the grid's own cells; a quad
touching the boundary is a cell trimmed by it), the weight the conjugate map ended with, the
largest per-panel planarity deviation over the panel's diagonal, the area covered, time per
stage and peak memory (max RSS of a fresh process per run: each run is a subprocess).
"""

import argparse
import datetime
import json
import resource
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine import machine_summary  # noqa: E402

SHELLS = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
STAGES = ("refine", "field", "cut_graph", "parameterisation", "extraction", "measures", "total")
PANELS = 2000
TARGETS = {20000: 2.0, 200000: 60.0}  # seconds, whole remesh, conjugate field
RATIO_TARGET = 3.0  # issue 4: gamma of plain MIQ / gamma of the conjugate field
BASELINE, METHOD = "principal plain MIQ", "conjugate"
# name: remesh keywords besides the panel size (the rest at their defaults)
VARIANTS = {
    BASELINE: {"field": "principal", "direction_weight": 1.0},
    METHOD: {},
    "principal weighted": {"field": "principal"},
    "conjugate plain energy": {"direction_weight": 1.0},
    "principal smooth": {"field": "principal", "alignment": 100.0},
    "conjugate smooth": {"alignment": 100.0},
}
SMOOTH = ("principal smooth", "conjugate smooth")
# input faces: variants run (Table 2 at 20k and 50k; the timing table at 20k and 200k)
RUNS = {20000: tuple(VARIANTS),
        50000: tuple(v for v in VARIANTS if v not in SMOOTH),
        200000: (METHOD,)}
TABLE2_SIZES = (20000, 50000)


def one_run(name, faces, variant):
    from sspq_workbench import sample
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.remesh.remesh import remesh

    V, F = sample(name, faces=faces)
    result = remesh(V, F, panel_size=default_panel_size(V, F, PANELS), **VARIANTS[variant])
    out = dict(result.measures)
    out["timings"] = result.timings
    out["faces"] = int(len(F))
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return out


def run(name, faces, variant):
    """One run in a fresh process; a failure is recorded with its message (last line)."""
    proc = subprocess.run([sys.executable, __file__, "--one", name, str(faces), variant],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        return {"error": (proc.stderr.strip().splitlines() or ["exit status %d" % proc.returncode])[-1]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def table2(rows, size):
    """Table 2 at `size` input faces: gamma per variant, the ratio against the 3x target."""
    variants = RUNS[size]
    lines = [f"## Table 2: principal (plain MIQ) against conjugate field, {size // 1000}k faces",
             "", "gamma x 1e-5 per variant (see the script's docstring); ratio = "
             f"{BASELINE} / {METHOD}; the other columns are of the conjugate field with the "
             "defaults.", "",
             "| shell | " + " | ".join(f"gamma {v}" for v in variants) + " | ratio | "
             f"{RATIO_TARGET:g}x target | interior gamma {BASELINE} / {METHOD} | interior "
             f"ratio | {RATIO_TARGET:g}x target (interior) | phi {BASELINE} | phi {METHOD} | "
             "weight used | quads (interior) | other | flips (before -> after) | max dev/diag "
             "| area |",
             "|---|" + "---|" * (len(variants) + 13)]
    by_run = {(r["name"], r["variant"]): r for r in rows if r["size"] == size}
    for name in SHELLS:
        runs = {v: by_run[(name, v)] for v in variants}
        failed = [f"{v}: {r['error']}" for v, r in runs.items() if "error" in r]
        if failed:
            lines.append(f"| {name} | failed: {'; '.join(failed)} |")
            continue
        b, c = runs[BASELINE], runs[METHOD]
        ratio = b["gamma"] / c["gamma"]
        interior = b["gamma_interior"] / c["gamma_interior"]
        lines.append(
            f"| {name} | " + " | ".join(f"{r['gamma'] * 1e5:.1f}" for r in runs.values())
            + f" | {ratio:.2f} | {'met' if ratio >= RATIO_TARGET else 'MISSED'} | "
            f"{b['gamma_interior'] * 1e5:.1f} / {c['gamma_interior'] * 1e5:.1f} | "
            f"{interior:.2f} | {'met' if interior >= RATIO_TARGET else 'MISSED'} | "
            f"{b['phi']:.4f} | {c['phi']:.4f} | {c['direction_weight']:g} | {c['quads']} "
            f"({c['interior_quads']}) | "
            f"{c['other_faces']} | {c['flipped_faces_initial']} -> {c['flipped_faces']} | "
            f"{c['max_planarity_deviation_ratio']:.4f} | {c['area_ratio']:.4f} |")
    return lines + [""]


def report(rows, quick):
    lines = ["# Remeshing into quad panels (issue 4)", "",
             f"Generated by `bench/remesh.py{' --quick' if quick else ''}` on "
             f"{datetime.date.today()}; machine: {machine_summary()}.", "",
             f"Panel size h = sqrt(area / {PANELS}) per shell (about {PANELS} panels at every "
             "input resolution). gamma (paper Eq. 9) is x 1e-5 as in the paper, phi (Eq. 8) "
             "in radians. No planarisation yet: these are the panels straight from the "
             "integer-grid map.", ""]
    sizes = {r["size"] for r in rows}
    for size in TABLE2_SIZES:
        if size in sizes:
            lines += table2(rows, size)
    lines += ["## Time per stage (s) and peak memory, conjugate field", "",
              "| shell | faces | map faces | " + " | ".join(STAGES) + " | peak RSS MB | target |",
              "|---|---|---|" + "---|" * len(STAGES) + "---|---|"]
    for r in rows:
        if r["variant"] != METHOD or r["size"] not in TARGETS:
            continue
        if "error" in r:
            lines.append(f"| {r['name']} | {r['size']} | FAILED: {r['error']} |")
            continue
        t = r["timings"]
        target = TARGETS[r["size"]]
        lines.append(f"| {r['name']} | {r['faces']} | {r['map_faces']} | "
                     + " | ".join(f"{t[s]:.2f}" for s in STAGES)
                     + f" | {r['peak_rss_mb']:.0f} | {target:g} s "
                       f"{'met' if t['total'] <= target else 'MISSED'} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--one", nargs=3, metavar=("NAME", "FACES", "VARIANT"))
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one_run(args.one[0], int(args.one[1]), args.one[2])))
        return
    rows = []
    sizes = [20000] if args.quick else list(RUNS)
    for size in sizes:
        for name in SHELLS:
            for variant in RUNS[size]:
                r = run(name, size, variant)
                r.update(name=name, size=size, variant=variant)
                rows.append(r)
                print(f"{name} {size} {variant}: "
                      + (r["error"] if "error" in r else
                         f"gamma {r['gamma']:.3e} phi {r['phi']:.4f} "
                         f"total {r['timings']['total']:.2f} s"), flush=True)
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "remesh.json").write_text(json.dumps(rows, indent=2))
    text = report(rows, args.quick)
    target = out / "remesh.md" if args.quick else ROOT / "docs" / "benchmarks" / "remesh.md"
    discussion = ""
    if target.exists() and "## Discussion" in target.read_text():
        discussion = target.read_text().split("## Discussion", 1)[1]
        discussion = "\n## Discussion" + discussion
    target.write_text(text + discussion)
    print(f"-> {target}")


if __name__ == "__main__":
    main()
