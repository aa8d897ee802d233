"""The conjugate direction field on every sample, at about 20k and 200k faces (paper
Secs. 3.3 to 3.5; issue 3).

    /usr/bin/python3 bench/field.py             # full: 20k and 200k faces, writes
                                                # docs/benchmarks/field.md, out/bench/field.json
    /usr/bin/python3 bench/field.py --quick     # 20k faces only, writes out/bench/field.md

Per sample (sspq_workbench.samples.sample(name, faces=...)) and size, with the defaults of
sspq_workbench.field.conjugate_field (curvature "ring", eps = sqrt(3), alignment 1e4, pair moves
within 5% of the bounding-box diagonal):
  - free-face share;
  - singularities: of the raw principal field, after the global smoothing, after the pair
    moves (total and interior), and with the paper's estimator (Algorithm 2 as printed,
    whose noisy principal field is the paper's Fig. 4 situation);
  - Poincare-Hopf: sum of indices against the Euler characteristic;
  - conjugacy error |u^T C v| / (|C| |u| |v|): largest on free faces, mean on fixed faces;
  - alignment of the field to the principal directions on fixed faces (mean, 95th pct.);
  - smoothness energy of the raw and of the smoothed cross field;
  - time per stage (curvature, smoothing, conjugate): median and minimum of --repeats runs
    of the public function, with its input checks and mesh validation.
"""

import argparse
import json
import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sspq_workbench import samples  # noqa: E402
from machine import machine_info  # noqa: E402
from sspq_workbench.field.conjugate_field import conjugate_field  # noqa: E402

STAGES = ("curvature", "smoothing", "conjugate", "field", "total")
TARGETS = {20000: 0.1, 200000: 1.5}  # seconds for the field (smoothing + conjugate)


def run(name, faces, repeats):
    V, F = samples.sample(name, faces=faces)
    runs = [conjugate_field(V, F) for _ in range(repeats)]
    m = dict(runs[0].measures)
    m["timings_median"] = {s: statistics.median(r.timings[s] for r in runs) for s in STAGES}
    m["timings_min"] = {s: min(r.timings[s] for r in runs) for s in STAGES}
    paper = conjugate_field(V, F, curvature_method="paper").measures
    m["paper_raw_singularities"] = paper["raw_singularities"]
    m["paper_singularities"] = paper["singularities"]
    m["name"] = name
    return m


def table(results, faces):
    rows = [r for r in results if abs(r["faces"] - faces) < 0.2 * faces]
    lines = [
        f"### About {faces // 1000}k faces",
        "",
        "| sample | faces | free | singularities raw → solved → moved (interior) | paper's "
        "estimator raw → moved | index sum / χ | conj. err. max free | conj. err. mean fixed "
        "| align. fixed mean / 95% (°) | energy raw → field |",
        "|---|---:|---:|---|---|---|---:|---:|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['name']} | {r['faces']} | {100 * r['free_share']:.0f}% "
            f"| {r['raw_singularities']} ({r['raw_interior_singularities']}) → "
            f"{r['solved_singularities']} → {r['singularities']} ({r['interior_singularities']}) "
            f"| {r['paper_raw_singularities']} → {r['paper_singularities']} "
            f"| {r['index_sum']:g} / {r['euler_characteristic']} "
            f"| {r['conjugacy_error_max_free']:.1e} | {r['conjugacy_error_mean_fixed']:.1e} "
            f"| {r['alignment_error_fixed_mean_deg']:.2f} / {r['alignment_error_fixed_p95_deg']:.2f} "
            f"| {r['raw_smoothness_energy']:.0f} → {r['smoothness_energy']:.0f} |")
    lines += [
        "",
        "| sample | curvature | smoothing | conjugate | field (smoothing + conjugate) | total |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        med, low = r["timings_median"], r["timings_min"]
        lines.append(f"| {r['name']} | " + " | ".join(
            f"{1e3 * med[s]:.0f} ms ({1e3 * low[s]:.0f})" for s in STAGES) + " |")
    worst = max(r["timings_median"]["field"] for r in rows)
    target = TARGETS.get(faces)
    if target:
        lines += ["", f"Slowest field (median): {1e3 * worst:.0f} ms; target {1e3 * target:.0f} ms."]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="20k faces only, to out/bench/")
    parser.add_argument("--sizes", type=int, nargs="+", default=None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--samples", nargs="+", default=samples.sample_names())
    args = parser.parse_args(argv)
    sizes = args.sizes or ([20000] if args.quick else [20000, 200000])
    info = machine_info()
    results = []
    for faces in sizes:
        for name in args.samples:
            results.append(run(name, faces, args.repeats))
            r = results[-1]
            print(f"{name:12s} {r['faces']:7d} faces: singularities {r['raw_singularities']} -> "
                  f"{r['singularities']}, field {1e3 * r['timings_median']['field']:.0f} ms",
                  flush=True)
    info["load_average_after"] = os.getloadavg()
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "field.json", "w") as f:
        json.dump({"machine": info, "results": results}, f, indent=1)

    report = [
        "# Conjugate direction field: benchmark",
        "",
        "Generated by `bench/field.py` (" + ("--quick" if args.quick else "full") + "); the "
        "definitions of every column are in that file's docstring and in "
        "`sspq_workbench/field/conjugate_field.py`. Defaults: curvature `ring`, eps = sqrt(3), "
        "alignment 1e4, pair moves within 5% of the bounding-box diagonal.",
        "",
        f"Machine: {info['cpu']}, {info['cores']} cores; load average "
        f"{info['load_average'][0]:.2f} before, {info['load_average_after'][0]:.2f} after "
        "(the machine is shared, so times vary by up to about 2x between runs); Python "
        f"{info['python']}, numpy {info['numpy']}; {info['date']}, commit {info['commit']}. "
        f"Times: median of {args.repeats} runs (minimum in parentheses).",
        "",
        "Singularity counts include the boundary vertices, whose index counts the boundary's "
        "turning (a field aligned with a square's sides has +1/4 at each corner); the "
        "interior ones, in parentheses, are the paper's Fig. 4 measure.",
        "",
    ]
    for faces in sizes:
        report += [table(results, faces), ""]
    path = (out / "field.md") if args.quick else (ROOT / "docs" / "benchmarks" / "field.md")
    discussion = ""
    if path.exists():
        text = path.read_text()
        if "\n## Discussion" in text:
            discussion = text[text.index("\n## Discussion"):]
    path.write_text("\n".join(report) + discussion)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
