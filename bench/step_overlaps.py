"""Panel solids in the STEP file: valid, and no two neighbours overlapping; glass use of the
cut sheets (issue 15, "What it must show").

    /usr/bin/python3 bench/step_overlaps.py      # every shell: docs/benchmarks/step_overlaps.md
    /usr/bin/python3 bench/step_overlaps.py --shells bundled lshape --outdir out/bench

Shells: the bundled dome (resources/samples/dome.obj, what `make demo` converts) and the six
sample shells sspq_workbench.sample(name, faces=20000), each at convert's default panel size
(about 500 panels) and every other option at its default (10 mm glass). Per shell, in a
fresh process: sspq_workbench.convert at the default joint gap (10 mm), then fabricate on the
same remeshed quads and reference surface at gap 0 (what convert would do with gap=0: the
remesh does not depend on the gap), both with the STEP file. Each STEP file is read back
by OCCT (Part.read); every solid must be valid (Shape.isValid, OCCT's BRepCheck_Analyzer)
and have the faces of its panel (bottom, top, one per side: kept edge or corner clip), and
every pair of neighbouring panels, two faces of the planarised panel mesh that share an
edge or only a vertex, must have a boolean common (Shape.common: BRepAlgoAPI_Common) of volume below
1e-6 mm^3. Glass use: report.json's cut_sheets utilisation (glass area / area of the sheets
used) at the default sheet (6000 x 3210 mm, 20 mm margins, 10 mm kerf). Node cuts: the
panel corners clipped so that panels across a node do not overlap (panel_geometry, node_cuts),
the panels they are on, the deepest clip (mm, from the node along the corner's bisector),
the corners that overlap but are not clipped (unclipped_corners), and the glass the clips
take (the outlines' area against the same panels cut without node cuts). Raw results:
OUTDIR/step_overlaps.json; a re-run keeps the hand-written `## Discussion` of the table.
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "tests"))

from isolated_run import run_isolated  # noqa: E402
from machine import kept_tail, load_summary, machine_info, machine_summary  # noqa: E402
from step_checks import MAX_COMMON_VOLUME, common_volumes, neighbour_pairs  # noqa: E402

SAMPLES = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
SHELLS = ("bundled",) + SAMPLES
SAMPLE_FACES = 20000
MIN_GLASS_USE = 0.70
TIME_LIMIT = 3600.0        # s per shell


def check_step(path, cuts, mesh):
    """The figures of one STEP file (module docstring)."""
    import Part
    clock = time.perf_counter()
    solids = Part.read(str(path)).Solids
    read_s = time.perf_counter() - clock
    row = {"panels": int(mesh.face_count), "solids": len(solids), "read_s": read_s}
    if len(solids) != mesh.face_count:
        return dict(row, error=f"{len(solids)} solids for {mesh.face_count} panels")
    clock = time.perf_counter()
    row["invalid"] = [f for f, s in enumerate(solids) if not s.isValid()]
    row["wrong_faces"] = [f for f, s in enumerate(solids)
                          if len(s.Faces) != len(cuts.sides[f]) + 2]
    row["valid_s"] = time.perf_counter() - clock
    edge_pairs, vertex_pairs = neighbour_pairs(mesh.faces())
    clock = time.perf_counter()
    for key, pairs in (("edge", edge_pairs), ("vertex", vertex_pairs)):
        row[f"{key}_overlaps"], row[f"{key}_max_common_mm3"] = common_volumes(solids, pairs)
        row[f"{key}_pairs"] = len(pairs)
    row["common_s"] = time.perf_counter() - clock
    return row


def corner_clips(result, gap):
    """The node cuts of a FabricationResult made at `gap`: clipped and unclipped corners, the
    deepest clip (mm) and the glass the clips take (mm^2: the outlines' area against the
    same panels cut without node cuts)."""
    import numpy as np
    from sspq_workbench.fabrication.panel_geometry import panel_cuts, polygon_area
    from sspq_workbench.fabrication.panel_solids import DEFAULT_THICKNESS

    cuts = result.cuts
    clipped = np.isfinite(cuts.clip_depth)
    face = np.repeat(np.arange(result.mesh.face_count), result.mesh.corner_counts())
    plain = panel_cuts(result.mesh, result.planes, gap, DEFAULT_THICKNESS, node_cuts=False)
    area = sum(polygon_area(o) for o in cuts.blank)
    lost = sum(polygon_area(o) for o in plain.blank) - area
    return {"clipped_corners": int(clipped.sum()),
            "clipped_panels": len(np.unique(face[clipped])),
            "largest_clip_mm": float(cuts.clip_depth[clipped].max()) if clipped.any() else 0.0,
            "unclipped_corners": len(cuts.unclipped_corners),
            "clip_glass_mm2": float(lost), "glass_mm2": float(area)}


def run_shell(name):
    """convert at the default gap, fabricate at gap 0 on the same quads; both checked."""
    import sspq_workbench as sspq
    from sspq_workbench.fabrication.fabrication import fabricate
    from sspq_workbench.fabrication.panel_solids import DEFAULT_GAP
    from sspq_workbench.samples import bundled_sample_path

    source = bundled_sample_path("dome") if name == "bundled" else \
        sspq.sample(name, faces=SAMPLE_FACES)
    out = {"shell": name}
    with tempfile.TemporaryDirectory() as tmp:
        clock = time.perf_counter()
        job = sspq.convert(source, Path(tmp) / "default")
        out["convert_s"] = time.perf_counter() - clock
        V, F = (sspq.read_mesh(source) if name == "bundled" else source)
        runs = {DEFAULT_GAP: (job.fabricated, job.files)}
        clock = time.perf_counter()
        gap0 = fabricate(job.remeshed.quads, V, F, out_dir=Path(tmp) / "gap0", gap=0.0,
                         surface=job.remeshed.reference)
        runs[0.0] = (gap0, gap0.files)
        out["fabricate_gap0_s"] = time.perf_counter() - clock
        out["panel_size_mm"] = job.summary["panel_size_mm"]
        for gap, (result, files) in runs.items():
            summary = json.loads(Path(files["json"]).read_text())
            row = check_step(files["step"], result.cuts, result.mesh)
            row["glass_use"] = summary["cut_sheets"]["utilisation"]
            row["sheets"] = summary["cut_sheets"]["sheets"]
            row["oversize"] = len(summary["cut_sheets"]["oversize_panels"])
            row["flush_panels"] = len(result.cuts.flush_panels)
            row["square_panels"] = len(result.cuts.square_panels)
            row.update(corner_clips(result, gap))
            row["sheet_utilisation"] = summary["cut_sheets"]["sheet_utilisation"]
            row["solids_s"] = summary["timings_s"].get("solids")
            row["measures_s"] = summary["timings_s"]["measures"]
            out[f"gap {gap:g}"] = row
    return out


def missed(row):
    """The targets the row misses (list of str)."""
    if "error" in row:
        return [row["error"]]
    out = []
    if row["invalid"] or row["wrong_faces"]:
        out.append("invalid solids")
    if row["unclipped_corners"]:
        out.append("unclipped corners")
    out += [f"{key} pairs" for key in ("edge", "vertex") if row[f"{key}_overlaps"]]
    if row["glass_use"] < MIN_GLASS_USE:
        out.append("glass use")
    return out


def write_markdown(path, results, info):
    lines = ["# Panel solids in the STEP file: validity, overlaps, glass use (issue 15)", "",
             "Generated by `bench/step_overlaps.py` (the sections above *Discussion* are "
             "rewritten on every run; method in its docstring).", "",
             f"Machine: {machine_summary(info)}; {load_summary(info)}; {info['date']}, "
             f"commit {info['commit']}.", "",
             f"Targets: every solid valid, no neighbouring pair (sharing an edge, or only a "
             f"vertex) with a common volume of {MAX_COMMON_VOLUME:g} mm^3 or more, at gap 0 and "
             f"at the default gap; glass use at least {100 * MIN_GLASS_USE:.0f}%.", "",
             "| shell | panel size (mm) | gap (mm) | panels | invalid solids | edge pairs: "
             "overlapping (largest common, mm^3) | vertex pairs: overlapping (largest common, "
             "mm^3) | flush / square panels | corner clips: corners / panels (deepest, mm) / "
             "unclipped | glass the clips take | sheets | glass use (last sheet) | solids / read + "
             "check (s) | targets missed |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        if "error" in r:
            lines.append(f"| {r['shell']} | | | | | | | | | | | | | failed: {r['error']} |")
            continue
        for key in sorted(k for k in r if k.startswith("gap ")):
            g = r[key]
            if "error" in g:
                lines.append(f"| {r['shell']} | | {key[4:]} | | | | | | | | | | | "
                             f"{g['error']} |")
                continue
            miss = missed(g)
            lines.append(
                f"| {r['shell']} | {r['panel_size_mm']:.0f} | {key[4:]} | {g['panels']} | "
                f"{len(g['invalid']) + len(g['wrong_faces'])} | {g['edge_pairs']}: "
                f"{len(g['edge_overlaps'])} ({g['edge_max_common_mm3']:.2g}) | "
                f"{g['vertex_pairs']}: {len(g['vertex_overlaps'])} "
                f"({g['vertex_max_common_mm3']:.2g}) | {g['flush_panels']} / "
                f"{g['square_panels']} | {g['clipped_corners']} / {g['clipped_panels']} "
                f"({g['largest_clip_mm']:.2g}) / {g['unclipped_corners']} | "
                f"{g['clip_glass_mm2']:.3g} mm^2 "
                f"({100 * g['clip_glass_mm2'] / g['glass_mm2']:.2g}%) | {g['sheets']} | "
                f"{100 * g['glass_use']:.1f}% "
                f"({100 * g['sheet_utilisation'][-1]:.0f}%) | {g['solids_s']:.1f} / "
                f"{g['read_s'] + g['valid_s'] + g['common_s']:.0f} | "
                f"{', '.join(miss) if miss else 'none'} |")
    path.write_text("\n".join(lines) + "\n\n" + kept_tail(path, "## Discussion"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shells", nargs="+", choices=SHELLS, default=list(SHELLS))
    parser.add_argument("--outdir", type=Path, default=ROOT / "docs" / "benchmarks")
    parser.add_argument("--one", choices=SHELLS, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(run_shell(args.one)))
        return
    info = machine_info()
    results = []
    args.outdir.mkdir(parents=True, exist_ok=True)
    raw = (ROOT / "out" / "bench" if args.outdir.name == "benchmarks" else args.outdir) / \
        "step_overlaps.json"
    raw.parent.mkdir(parents=True, exist_ok=True)
    for name in args.shells:
        row = run_isolated([__file__, "--one", name], timeout=TIME_LIMIT)
        results.append(dict(row, shell=name))
        print(name, {k: (v if not isinstance(v, dict) else
                         {kk: vv for kk, vv in v.items() if not isinstance(vv, list)
                          or len(vv) < 6}) for k, v in row.items()}, flush=True)
        raw.write_text(json.dumps({"machine": info, "results": results}, indent=1))
    info["load_after"] = [round(x, 2) for x in __import__("os").getloadavg()]
    write_markdown(args.outdir / "step_overlaps.md", results, info)


if __name__ == "__main__":
    main()
