"""The whole job on realistic shells: `convert` on the corpus and the samples (issue 13).

    /usr/bin/python3 bench/corpus.py --label before        # every shell, three panel sizes:
                                                            #   docs/benchmarks/corpus_before.json
                                                            #   and docs/benchmarks/corpus.md
    /usr/bin/python3 bench/corpus.py --label after --subset cross_vault tripod dome@2000
    /usr/bin/python3 bench/corpus.py --render               # corpus.md from the JSON files only

Shells: every shell of sspq_workbench.samples.corpus_names() (coarse exact thrust networks in
metres, written to an OBJ in metres and converted with units="m", as a user would) and the
six sample shells at 2000 and 20000 faces (sspq.sample, in mm). Panel sizes: the default
(convert's, about 500 panels) and h = sqrt(area / N) for N = 300 and 1500 panels. Each run is
`convert(..., step=False)` (no FreeCAD solids or STEP file; cut sheets and reports are
written) in its own subprocess with a timeout (--timeout, 600 s), so that a failure, a crash
or a blow-up is one row of the table. Recorded per run:

  error       the exception's type and message, and where it was raised (file:line), or
              "timeout"; a helper crash is its exit status
  panels      final panels, quads among them (share), panels split into triangles
  within      share of the panels within the planarity tolerance (0.5 mm)
  gamma       paper Eq. 9 over the panels before and after planarisation (report.json
              gamma_before, gamma), and over the interior quads of the remeshed mesh
  distance    largest corner distance after planarisation, in mm and in % of the span (the
              largest bounding-box extent): "to reference" is report.json's max_distance_mm
              (the distance to whatever surface the pipeline uses as its reference; today the
              input's triangles), "to facets" is measured here, from quads.obj to the input
              triangles (helper.reference_distances)
  diag / h    longest diagonal of the interior quads (no corner on the boundary) of the final
              mesh over the panel size: 99th percentile and max; also the shortest edge / h
              (1st percentile) of the same quads
  plates      panels as rigid plates (diagonals as bars), max relative residual of the
              self-supporting check: report.json's (supports: the panels' boundary) and, for
              corpus shells supported on part of the boundary, with the shell's own supports
              carried over to the panels (a panel boundary vertex within one mean input edge
              of a supported input vertex, and the panel vertex nearest each supported input
              vertex)
  time        convert's stages remesh, fabricate, self_support and their total with read
              (wall clock, s), and the CPU time of the whole run's process (user + system,
              s; on a shared machine the wall times grow with the load, the CPU time less)

Raw results go to docs/benchmarks/corpus_LABEL.json (written after every run, so that a
partial run keeps what finished); corpus.md shows every label found (before, after, ...):
the headline numbers of each, and one table of every run whose cells hold the labels' values
one under the other. A re-run keeps the hand-written `## Discussion` of corpus.md. The runs
of a single branch against its base, once written up, move to docs/benchmarks/corpus_runs/
(kept, not shown in the table), so that the table holds the states of main only.
"""

import argparse
import json
import math
import os
import resource
import sys
import tempfile
import traceback
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from isolated_run import run_isolated  # noqa: E402
from machine import machine_info, machine_summary  # noqa: E402

DOCS = ROOT / "docs" / "benchmarks"
SAMPLES = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
SAMPLE_FACES = (2000, 20000)
PANEL_COUNTS = (None, 300, 1500)     # None: convert's default panel size
TIMEOUT_S = 600.0
LABELS = ("before", "after")         # shown in this order; other labels follow
LABEL_BREAK = "<br>"                 # between the labels' values in one table cell


def shell_names():
    """Every shell of the table, as 'corpus_name' or 'sample@faces'."""
    from sspq_workbench.samples import corpus_names
    return corpus_names() + [f"{name}@{faces}" for faces in SAMPLE_FACES for name in SAMPLES]


def _input(shell, workdir):
    """(source for convert, units, V in mm, F, supported mask or None) of a shell name."""
    from sspq_workbench import sample
    from sspq_workbench.mesh.mesh_io import write_mesh
    from sspq_workbench.samples import corpus_shell

    if "@" in shell:
        name, faces = shell.split("@")
        V, F = sample(name, faces=int(faces))
        return (V, F), "mm", V, F, None
    corpus = corpus_shell(shell)
    path = os.path.join(workdir, f"{shell}.obj")
    write_mesh(path, corpus.V, corpus.F)   # metres, as a user's file would be
    return path, "m", corpus.V * 1000.0, corpus.F, corpus.supported


def _interior_quads(mesh):
    """(m,) bool: the quads of a PolygonMesh with no corner on its boundary."""
    from sspq_workbench.self_support.polygon_geometry import boundary_vertices

    on_boundary = boundary_vertices(mesh.index.astype(np.int64), mesh.start.astype(np.int64),
                                    len(mesh.V))
    touches = np.logical_or.reduceat(on_boundary[mesh.index], mesh.start[:-1])
    return (mesh.corner_counts() == 4) & ~touches, on_boundary


def _shortest_edges(mesh):
    """(m,) shortest side of each face."""
    following = np.arange(1, len(mesh.index) + 1)
    following[mesh.start[1:] - 1] = mesh.start[:-1]
    sides = np.linalg.norm(mesh.V[mesh.index[following]] - mesh.V[mesh.index], axis=1)
    return np.minimum.reduceat(sides, mesh.start[:-1])


def carried_supports(mesh, on_boundary, V, F, supported):
    """The shell's supports carried over to the panel mesh (see the module docstring):
    (n,) bool over mesh.V."""
    from scipy.spatial import cKDTree

    edge = np.linalg.norm(V[F] - V[F[:, [1, 2, 0]]], axis=2).mean()
    tree = cKDTree(mesh.V)
    distance, _ = cKDTree(V[supported]).query(mesh.V)
    carried = on_boundary & (distance <= edge)
    carried[tree.query(V[supported])[1]] = True
    return carried


def one_run(shell, panels, workdir):
    """convert on one shell at one panel count (None: the default); the row's numbers."""
    from sspq_workbench import check_self_supporting, convert
    from sspq_workbench._native import helper
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.fabrication.panel_report import GLASS_DENSITY
    from sspq_workbench.fabrication.panel_solids import DEFAULT_THICKNESS

    source, units, V, F, supported = _input(shell, workdir)
    panel_size = None if panels is None else default_panel_size(V, F, panels)
    row = {"faces": int(len(F)), "units": units,
           "span_mm": float(np.ptp(V, axis=0).max())}
    try:
        result = convert(source, os.path.join(workdir, "out"), panel_size=panel_size,
                         units=units, step=False)
    except Exception as exc:  # every failure is a row of the table
        frame = traceback.extract_tb(exc.__traceback__)[-1]
        row["error"] = (f"{type(exc).__name__}: {exc} "
                        f"[{os.path.relpath(frame.filename, ROOT)}:{frame.lineno}]")
        return row
    s = result.summary
    mesh = result.fabricated.mesh
    h = s["panel_size_mm"]
    interior, on_boundary = _interior_quads(mesh)
    diagonal = mesh.longest_diagonals()[interior] / h
    shortest = _shortest_edges(mesh)[interior] / h
    to_facets, _ = helper.reference_distances(mesh.V, V, F)
    checks = s["self_support"]
    row.update({
        "panel_size_mm": h, "panels": s["panels"], "quads": int(np.sum(mesh.corner_counts() == 4)),
        "split_panels": len(s["split_panels"]), "within_tolerance": s["within_tolerance"],
        "gamma_before": s["gamma_before"], "gamma": s["gamma"],
        "gamma_interior_remesh": s["remesh"].get("gamma_interior"),
        "max_deviation_before_mm": s["max_deviation_before_mm"],
        "max_distance_reference_mm": s["max_distance_mm"],
        "max_distance_facets_mm": float(to_facets.max()),
        "max_boundary_distance_mm": s["max_boundary_distance_mm"],
        "interior_quads": int(interior.sum()),
        "diagonal_over_h_p99": float(np.percentile(diagonal, 99)) if len(diagonal) else None,
        "diagonal_over_h_max": float(diagonal.max()) if len(diagonal) else None,
        "shortest_edge_over_h_p1": float(np.percentile(shortest, 1)) if len(shortest) else None,
        "plates_residual": checks["panels_as_plates"]["max_rel_residual"],
        "joints_residual": checks["panels"]["max_rel_residual"],
        "input_remeshed": s["remesh"].get("input_remeshed"),
        "direction_weight": s["remesh"].get("direction_weight"),
        "stop_reason": s["planarization"]["stop_reason"],
        "timings_s": s["timings_s"],
    })
    if supported is not None and not _boundary_supported(V, F, supported):
        carried = carried_supports(mesh, on_boundary, V, F, supported)
        own = check_self_supporting(mesh.V, mesh.faces(), supports=carried, material="glass",
                                    thickness=DEFAULT_THICKNESS, density=GLASS_DENSITY,
                                    panel_diagonals=True)
        row["plates_residual_own_supports"] = own.max_rel_residual
        row["own_supports_vertices"] = int(carried.sum())
    return row


def _boundary_supported(V, F, supported):
    """Whether `supported` is exactly the boundary vertices of (V, F)."""
    from sspq_workbench.self_support.polygon_geometry import boundary_vertices

    corners = F.ravel().astype(np.int64)
    starts = 3 * np.arange(len(F) + 1, dtype=np.int64)
    return bool(np.array_equal(boundary_vertices(corners, starts, len(V)), supported))


def run(shell, panels, timeout):
    """one_run in a fresh process with a timeout; a crash or timeout is recorded."""
    return run_isolated([__file__, "--one", shell, str(panels or 0)], timeout)


def children_cpu_s():
    """User + system CPU seconds of the finished child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


# ---- the report ------------------------------------------------------------------------

def _fmt(value, spec):
    return "-" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else format(value, spec)


def _size_label(panels):
    return "default" if panels is None else f"~{panels}"


def _distance(row, key):
    """'mm (% of the span)' of the distance row[key] (mm)."""
    return f"{row[key]:.1f} ({100 * row[key] / row['span_mm']:.2f})"


def _stage_times(row):
    """'remesh / fabricate / check / total' wall seconds of convert's stages."""
    t = row["timings_s"]
    total = sum(t[k] for k in ("read", "remesh", "fabricate", "self_support"))
    return " / ".join(f"{t[k]:.1f}" for k in ("remesh", "fabricate", "self_support")) \
        + f" / {total:.1f}"


CELLS = {  # column: formatter of a successful row
    "panels": lambda r: f"{r['panels']}",
    "quads %": lambda r: f"{100 * r['quads'] / r['panels']:.0f}",
    "split": lambda r: f"{r['split_panels']}",
    "within tol. %": lambda r: f"{100 * r['within_tolerance'] / r['panels']:.0f}",
    "gamma before": lambda r: _fmt(r["gamma_before"], ".2e"),
    "gamma after": lambda r: _fmt(r["gamma"], ".2e"),
    "dist. reference mm (% span)": lambda r: _distance(r, "max_distance_reference_mm"),
    "dist. facets mm (% span)": lambda r: _distance(r, "max_distance_facets_mm"),
    "diag/h p99 / max": lambda r: (f"{_fmt(r['diagonal_over_h_p99'], '.2f')} / "
                                   f"{_fmt(r['diagonal_over_h_max'], '.2f')}"),
    "edge/h p1": lambda r: _fmt(r["shortest_edge_over_h_p1"], ".2f"),
    "plates residual (own supports)": lambda r: (
        _fmt(r["plates_residual"], ".2g")
        + (f" ({r['plates_residual_own_supports']:.2g})" if "plates_residual_own_supports" in r
           else "")),
    "time remesh / fabricate / check / total s": _stage_times,
    "CPU s": lambda r: _fmt(r.get("cpu_s"), ".0f"),
}


def _cell(row, column):
    if row is None:
        return "not run"
    if "error" in row:
        return "FAILED" if column == "panels" else ""
    return CELLS[column](row)


def _headline(rows):
    """Counts and ranges of one label's runs (a list of lines)."""
    done = [r for r in rows if "error" not in r]
    failed = [r for r in rows if "error" in r]
    if not done:
        return [f"- {len(rows)} runs, none succeeded"]
    quads = [r["quads"] / r["panels"] for r in done]
    within = [r["within_tolerance"] / r["panels"] for r in done]
    gamma = [r["gamma_before"] for r in done if r["gamma_before"] is not None]
    corpus = [r for r in done if "@" not in r["shell"]]
    lines = [f"- {len(rows)} runs: {len(done)} succeeded, {len(failed)} failed"
             + (f" ({sum('timeout' in r['error'] for r in failed)} timeouts)" if failed else ""),
             f"- quads share of the final panels: {100 * min(quads):.0f}% to "
             f"{100 * max(quads):.0f}% (median {100 * np.median(quads):.0f}%); at least 95% in "
             f"{sum(q >= 0.95 for q in quads)} of {len(done)} runs",
             f"- within the tolerance: {100 * min(within):.0f}% to {100 * max(within):.0f}%",
             f"- gamma before planarisation: {min(gamma):.2e} to {max(gamma):.2e}"]
    if corpus:
        g = [r["gamma_before"] for r in corpus]
        d = [r["diagonal_over_h_max"] for r in corpus if r["diagonal_over_h_max"] is not None]
        lines.append(f"- corpus shells only ({len(corpus)} runs): gamma before {min(g):.2e} to "
                     f"{max(g):.2e} (median {np.median(g):.2e}); longest interior diagonal up "
                     f"to {max(d):.2f} h")
    return lines


def report(results):
    """corpus.md from {label: {"machine": ..., "rows": [...]}}."""
    labels = [l for l in LABELS if l in results] + sorted(set(results) - set(LABELS))
    lines = ["# Realistic shells: the whole job on the corpus and the samples (issue 13)", "",
             "Generated by `bench/corpus.py` (see its docstring for every column). Shells: the "
             "corpus (`sspq_workbench.samples.corpus`, coarse exact thrust networks in metres, "
             "converted from an OBJ in metres with `--units m`) and the six samples at 2k and "
             "20k faces (mm). Panel sizes: convert's default (about 500 panels) and about 300 "
             "and 1500 panels. Each run is `convert(..., step=False)` in its own process "
             f"(timeout {TIMEOUT_S:g} s).", ""]
    for label in labels:
        info, note = results[label]["machine"], results[label].get("note")
        lines += [f"## {label}", "",
                  f"Commit {info.get('commit', '?')}, run {info.get('date', '?')}"
                  + (f" ({note.strip()})" if note else "")
                  + f"; machine: {machine_summary(info)}, load average at the start "
                  f"{info.get('load_average')}.", ""] + _headline(results[label]["rows"]) + [""]
    keyed = {label: {(r["shell"], r["panel_count"]): r for r in results[label]["rows"]}
             for label in labels}
    runs = []
    for label in labels:
        for r in results[label]["rows"]:
            if (r["shell"], r["panel_count"]) not in runs:
                runs.append((r["shell"], r["panel_count"]))
    lines += ["## Every run", "",
              (f"Each cell holds {', '.join(labels)}, one under the other. " if len(labels) > 1
               else "") + "dist.: largest panel corner distance after planarisation; diag/h: the "
              "longest diagonal of the interior quads over h; edge/h: the shortest edge of the "
              "interior quads over h, 1st percentile; plates residual: the panels as rigid "
              "plates, boundary supported (in brackets: with the shell's own supports). "
              "Failures are listed under the table.", "",
              "| shell | faces | panels asked | h mm | " + " | ".join(CELLS) + " |",
              "|---|---|---|---|" + "---|" * len(CELLS)]
    failures = []
    for shell, count in runs:
        rows = [keyed[label].get((shell, count)) for label in labels]
        first = next(r for r in rows if r is not None)
        h = LABEL_BREAK.join(_fmt(r.get("panel_size_mm") if r else None, ".0f") for r in rows)
        lines.append(f"| {shell} | {first['faces']} | {_size_label(count)} | {h} | "
                     + " | ".join(LABEL_BREAK.join(_cell(r, c) for r in rows) for c in CELLS)
                     + " |")
        for label, r in zip(labels, rows):
            if r is not None and "error" in r:
                failures.append(f"- {label}, {shell}, {_size_label(count)} panels: `{r['error']}`")
    if failures:
        lines += ["", "### Failures", ""] + failures
    return "\n".join(lines) + "\n"


def load_results():
    """{label: contents of docs/benchmarks/corpus_LABEL.json} for every such file."""
    return {path.stem[len("corpus_"):]: json.loads(path.read_text())
            for path in sorted(DOCS.glob("corpus_*.json"))}


def render():
    target = DOCS / "corpus.md"
    discussion = ""
    if target.exists() and "## Discussion" in target.read_text():
        discussion = "\n## Discussion" + target.read_text().split("## Discussion", 1)[1]
    target.write_text(report(load_results()) + discussion)
    print(f"-> {target}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--label", help="name of this run (before, after, ...): writes "
                                        "docs/benchmarks/corpus_LABEL.json")
    parser.add_argument("--subset", nargs="+", metavar="SHELL",
                        help="only these shells (corpus names, or sample@faces)")
    parser.add_argument("--panels", nargs="+", default=["default", "300", "1500"],
                        help="panel counts to run (default: default 300 1500)")
    parser.add_argument("--timeout", type=float, default=TIMEOUT_S, help="seconds per run")
    parser.add_argument("--render", action="store_true",
                        help="only write corpus.md from the JSON files")
    parser.add_argument("--one", nargs=2, metavar=("SHELL", "PANELS"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        with tempfile.TemporaryDirectory() as workdir:
            row = one_run(args.one[0], int(args.one[1]) or None, workdir)
        print(json.dumps(row))
        return
    if args.render:
        render()
        return
    if not args.label:
        parser.error("give --label (or --render)")
    shells = args.subset or shell_names()
    counts = [None if p == "default" else int(p) for p in args.panels]
    path = DOCS / f"corpus_{args.label}.json"
    results = {"machine": machine_info(), "rows": []}
    planned = len(shells) * len(counts)
    for count in counts:        # size by size: a run cut short still covers every shell
        for shell in shells:
            cpu = children_cpu_s()
            row = run(shell, count, args.timeout)
            row["cpu_s"] = children_cpu_s() - cpu   # the wall times depend on the load
            row.update(shell=shell, panel_count=count)
            results["rows"].append(row)
            done = len(results["rows"])
            results["note"] = "" if done == planned else f"{done} of {planned} runs"
            path.write_text(json.dumps(results, indent=1))
            print(f"[{done}/{planned}] {shell} {_size_label(count)}: "
                  + (row["error"] if "error" in row else
                     f"{row['panels']} panels, {row['quads']} quads, gamma "
                     f"{_fmt(row['gamma_before'], '.2e')} -> {_fmt(row['gamma'], '.2e')}, "
                     f"{row['wall_s']:.0f} s"), flush=True)
    render()


if __name__ == "__main__":
    main()
