"""Stability of the remesh against details of the input that must not matter (issues 13 and
14): the same shell in another unit, with its vertices and faces in another order, and with
its coordinates nudged by 1 ulp. Writes docs/benchmarks/stability.md.

    /usr/bin/python3 bench/stability.py                       # this tree, writes the table
    /usr/bin/python3 bench/stability.py --code /tmp/old --json /tmp/old.json   # another tree
    /usr/bin/python3 bench/stability.py --before /tmp/old.json --before-label "before (abc1234)"

Per case: the unperturbed run, the shell in the other unit (x 1000, panel size x 1000), and
RUNS reorderings (vertices permuted, faces permuted and each rotated, orientation kept) and
RUNS jitters (every coordinate moved to its neighbouring double up, down or not, at random),
seeded (sspq_workbench/samples/perturb.py). Per variant: quads, vertices, max_distance (to
the reference surface), largest facet distance, flipped faces left, and whether the panel
mesh is that of the unperturbed run (same faces, corners equal to 1e-9 of the span, in the
user's unit). --before FILE adds the figures of another tree (a --json output) beside this
one's; a re-run keeps the hand-written "## Discussion" of stability.md.
"""

import argparse
import importlib.util
import json
import math
import os
import sys
import time

import numpy as np

RUNS = int(os.environ.get("STABILITY_RUNS", 10))
CASES = (  # (name, shell, panels, surface)
    ("dome 300 faces, facets, ~400 panels", ("sample", "dome", 300), 400, "facets"),
    ("cross_vault, smooth, ~500 panels", ("corpus", "cross_vault"), 500, "smooth"),
    ("holes 8000 faces, smooth, ~600 panels", ("sample", "holes", 8000), 600, "smooth"),
)


TREE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def perturb():
    """This tree's sspq_workbench/samples/perturb.py (--code may name a tree without it)."""
    spec = importlib.util.spec_from_file_location(
        "perturb", os.path.join(TREE, "sspq_workbench", "samples", "perturb.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def shell(spec):
    import sspq_workbench as sspq
    if spec[0] == "sample":
        return sspq.sample(spec[1], faces=spec[2])
    s = sspq.samples.corpus_shell(spec[1])
    return np.asarray(s.V, dtype=np.float64), np.asarray(s.F, dtype=np.int64)


def summary(result, span, unit=1.0):
    m = result.measures
    return {"quads": m["quads"], "vertices": m["vertices"], "faces": result.quads.face_count,
            "max_distance": m["max_distance"] / unit,
            "max_facet_distance": m["max_facet_distance"] / unit,
            "flipped": m["flipped_faces"], "V": result.quads.V / unit,
            "index": result.quads.index, "span": span}


def same_mesh(a, b):
    """Same faces, and corners equal to 1e-9 of the span, up to the order of the vertices."""
    from scipy.spatial import cKDTree

    if len(a["V"]) != len(b["V"]) or len(a["index"]) != len(b["index"]):
        return False
    distance, match = cKDTree(a["V"]).query(b["V"])
    if distance.max() > 1e-9 * a["span"] or len(np.unique(match)) != len(match):
        return False
    return _faces(a, np.arange(len(a["V"]))) == _faces(b, match)


def _faces(s, rank):
    """The faces of s on the vertex ids `rank`, each rotated to its smallest id, sorted."""
    out = []
    start = 0
    for count in s["counts"].tolist():
        f = rank[s["index"][start:start + count]]
        out.append(tuple(np.roll(f, -int(np.argmin(f))).tolist()))
        start += count
    return sorted(out)


def run_case(label, spec, panels, surface):
    import sspq_workbench as sspq
    from sspq_workbench.remesh.remesh import remesh

    V, F = shell(spec)
    span = float(np.ptp(V, axis=0).max())
    h = math.sqrt(sspq.PolygonMesh.from_faces(V, F).areas().sum() / panels)
    rng = np.random.default_rng(20261218)

    def one(V_, F_, unit=1.0):
        r = remesh(V_, F_, panel_size=h * unit, surface=surface)
        s = summary(r, span, unit)
        s["counts"] = r.quads.corner_counts()
        return s

    t = time.perf_counter()
    base = one(V, F)
    variants = [("unit", one(V * 1000.0, F, 1000.0))]
    p = perturb()
    variants += [("order", one(*p.reordered(V, F, rng))) for _ in range(RUNS)]
    variants += [("jitter", one(p.jittered(V, rng), F)) for _ in range(RUNS)]
    rows = []
    for kind, s in [("base", base)] + variants:
        rows.append({"kind": kind, "quads": s["quads"], "vertices": s["vertices"],
                     "max_distance": s["max_distance"],
                     "max_facet_distance": s["max_facet_distance"], "flipped": s["flipped"],
                     "same": kind == "base" or same_mesh(base, s)})
    return {"case": label, "h": h, "span": span, "rows": rows,
            "seconds": time.perf_counter() - t}


def spread(rows, key, kinds):
    values = [r[key] for r in rows if r["kind"] in kinds]
    centre = float(np.median(values))
    return min(values), max(values), (max(values) - min(values)) / centre if centre else 0.0


def table(results, title):
    lines = [f"**{title}**", "",
             "| case | variants | identical to the base run | quads min-max (spread) | "
             "largest corner distance to the input's facets (x h) min-max (spread) | "
             "flipped left (max) |",
             "|---|---|---|---|---|---|"]
    for res in results:
        rows, h = res["rows"], res["h"]
        for kinds, name in ((("unit",), "m / mm"), (("base", "order"), f"order x {RUNS} + base"),
                            (("base", "jitter"), f"1-ulp jitter x {RUNS} + base")):
            sel = [r for r in rows if r["kind"] in kinds]
            q0, q1, qs = spread(rows, "quads", kinds)
            d0, d1, ds = spread(rows, "max_facet_distance", kinds)
            if kinds == ("unit",):
                base = rows[0]
                q0, q1 = sorted((base["quads"], sel[0]["quads"]))
                qs = (q1 - q0) / base["quads"]
                d0, d1 = sorted((base["max_facet_distance"], sel[0]["max_facet_distance"]))
                ds = (d1 - d0) / base["max_facet_distance"]
            lines.append(
                f"| {res['case']} | {name} | {sum(r['same'] for r in sel)} of {len(sel)} | "
                f"{q0}-{q1} ({100 * qs:.1f}%) | {d0 / h:.2e}-{d1 / h:.2e} ({100 * ds:.0f}%) | "
                f"{max(r['flipped'] for r in sel)} |")
    return lines


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--code", help="source tree to import sspq_workbench from")
    parser.add_argument("--json", help="write the raw figures here instead of the table")
    parser.add_argument("--before", help="a --json file of another tree, shown beside")
    parser.add_argument("--before-label", default="before")
    parser.add_argument("--results", help="a --json file of this tree: the table from it, "
                        "without running")
    args = parser.parse_args()
    root = args.code or TREE
    sys.path.insert(0, root)
    results = []
    if args.results:
        with open(args.results) as f:
            results = json.load(f)
    for label, spec, panels, surface in CASES if not results else ():
        results.append(run_case(label, spec, panels, surface))
        print(f"{label}: {results[-1]['seconds']:.0f} s", file=sys.stderr, flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
        return
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from machine import machine_info, machine_summary
    info = machine_info()
    out = [
        "# Remesh stability: unit, order and 1-ulp changes of the input",
        "",
        f"Written by `bench/stability.py` on {info['date']} at commit {info['commit']}; "
        f"machine: {machine_summary(info)}, load average {info['load_average']}.",
        "", "The same shell in m and in mm, with its vertices and faces reordered, and with",
        "its coordinates moved by 1 ulp (issues 13 item 4 and 14 item 7). 'Identical': the",
        "same panel faces with corners equal to 1e-9 of the span. Spreads are (max - min) /",
        "median.", ""]
    if args.before:
        with open(args.before) as f:
            out += table(json.load(f), args.before_label) + [""]
    out += table(results, "this tree") + [""]
    path = os.path.join(TREE, "docs", "benchmarks", "stability.md")
    if os.path.exists(path):   # a re-run keeps the hand-written discussion
        with open(path) as f:
            text = f.read()
        if "## Discussion" in text:
            out.append("## Discussion" + text.split("## Discussion", 1)[1].rstrip("\n"))
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    print(path)


if __name__ == "__main__":
    main()
