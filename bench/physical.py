"""Physical and geometric measures of the sample shells and their PQ meshes, in the columns
of the paper's Table 3, written to docs/benchmarks/physical.md (issue 6).

    /usr/bin/python3 bench/physical.py            # the whole benchmark, about 5 min on
                                                  # 2 shared cores; rewrites everything
                                                  # above "## Discussion" in physical.md
    /usr/bin/python3 bench/physical.py --faces 3000 --repeat 1 --output /tmp/physical.md
                                                  # a quick look

For every sample shell (sspq_workbench.sample(name, faces=20000)) and, as in `convert`,
for the bundled dome (resources/samples/dome.obj, about DEFAULT_PANEL_COUNT panels):

- the input triangle mesh, checked with the shell's self-weight (material "shell":
  2400 kg/m^3, 100 mm);
- the PQ mesh before planarisation: sspq_workbench.remesh.remesh(V, F, panel_size=h,
  field="conjugate"), h = sqrt(area / 2000) for about 2000 panels (bench/remesh.py);
- the PQ mesh after planarisation: sspq_workbench.fabrication.planarize.planarize(before, V, F,
  tolerance=0.5 mm) with fabricate's defaults (max_iterations, weights);
- the PQ mesh of the principal field with the plain MIQ energy (field="principal",
  direction_weight=1: the paper's MIQ), not planarised.

Each PQ mesh is checked as glass panels (material "glass": 2500 kg/m^3, 10 mm, as convert
does) in two readings of its thrust network: the joints only (the polygon sides: the
check's default, Vouga et al. 2012's reading) and the joints plus every panel diagonal
(check_self_supporting(..., panel_diagonals=True): each panel a rigid glass plate that
carries in-plane shear). Supports: the mesh's boundary. Columns: theta, sigma_D, sigma_S
(docs/self_support.md), panel count, gamma (Eq. 9, x 1e-5) and phi (Eq. 8, rad) of the mesh
as it is checked, t_CDF (remesh stage "field"), t_P (stages cut_graph + parameterisation +
extraction: the whole MIQ step that makes the PQ mesh from the field), t_planarise, and the
check time (fastest and median of --repeat runs). Where the residuals are: vertices next to
a support (sharing a joint with a supported vertex) against the others.
"""

import argparse
import datetime
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine import machine_info, machine_summary  # noqa: E402
from sspq_workbench import read_mesh, samples  # noqa: E402
from sspq_workbench._native import helper  # noqa: E402
from sspq_workbench.convert import default_panel_size  # noqa: E402
from sspq_workbench.remesh.integer_grid_map import DIRECTION_WEIGHT  # noqa: E402
from sspq_workbench.fabrication.planarize import DEFAULT_MAX_ITERATIONS, planarize  # noqa: E402
from sspq_workbench.remesh.remesh import remesh  # noqa: E402
from sspq_workbench.self_support import check_self_supporting  # noqa: E402

SHELLS = ["dome", "square", "rect", "lshape", "holes", "anisotropic"]
BUNDLED_DOME = ROOT / "resources" / "samples" / "dome.obj"
PANELS = 2000                 # about this many panels per sample shell, as bench/remesh.py
PLANARITY_TOLERANCE = 0.5     # mm, the panels' tolerance in convert and fabricate
READINGS = {False: "joints", True: "joints + panel diagonals"}
RESIDUAL_BINS = [0.0, 1e-6, 1e-3, 0.01, 0.05, 0.1, 0.3, 1.0, np.inf]
DEFAULT_OUTPUT = ROOT / "docs" / "benchmarks" / "physical.md"


@dataclass(frozen=True)
class PQMesh:
    """A panel mesh made from one shell: the mesh (V (n, 3) mm, faces: list of index
    lists), its planarity gamma (Eq. 9, x 1e-5 as in the paper) and smoothness phi (Eq. 8,
    rad), and the seconds spent on the direction field (t_cdf), on the parameterisation and
    extraction (t_p) and on planarisation (t_planarise, None if not planarised)."""
    title: str
    V: np.ndarray
    faces: list
    gamma: float
    phi: float
    t_cdf: float
    t_p: float
    t_planarise: object = None


def mesh_measures(mesh):
    """(gamma x 1e-5, phi) of a PolygonMesh, the remesh stage's measures (helper)."""
    m = helper.quad_mesh_measures(mesh.V, mesh.start, mesh.index)
    return 1e5 * float(m["gamma"]), float(m["phi"])


def pq_meshes(V, F, panel_size):
    """The three PQ meshes of the shell (V, F) at `panel_size` (mm): conjugate field before
    and after planarisation, principal field with the plain MIQ energy (the paper's MIQ)."""
    meshes = []
    for field, weight in (("conjugate", DIRECTION_WEIGHT), ("principal", 1.0)):
        made = remesh(V, F, panel_size=panel_size, field=field, direction_weight=weight)
        t_cdf = made.timings["field"]
        t_p = sum(made.timings[stage] for stage in ("cut_graph", "parameterisation", "extraction"))
        title = ("PQ mesh, conjugate field, before planarisation" if field == "conjugate"
                 else "PQ mesh, principal field (plain MIQ)")
        meshes.append(PQMesh(title, made.quads.V, made.quads.faces(), *mesh_measures(made.quads),
                             t_cdf, t_p))
        if field == "conjugate":
            start = time.perf_counter()
            planar = planarize(made.quads, V, F, tolerance=PLANARITY_TOLERANCE,
                               max_iterations=DEFAULT_MAX_ITERATIONS).mesh
            t_planarise = time.perf_counter() - start
            meshes.append(PQMesh(f"PQ mesh, conjugate field, after planarisation "
                                 f"({PLANARITY_TOLERANCE} mm)", planar.V, planar.faces(),
                                 *mesh_measures(planar), t_cdf, t_p, t_planarise))
    return meshes


def timed_check(V, faces, repeat, **options):
    """check_self_supporting(V, faces, **options) run `repeat` times: (result of the last
    run, fastest seconds, median seconds)."""
    seconds = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = check_self_supporting(V, faces, **options)
        seconds.append(time.perf_counter() - start)
    return result, min(seconds), float(np.median(seconds))


def next_to_supports(result):
    """(n,) bool: the free vertices that share a bar (not a diagonal) with a support."""
    joints = result.edges[~result.is_diagonal]
    touching = result.supported[joints[:, ::-1]] & ~result.supported[joints]
    mask = np.zeros(len(result.supported), dtype=bool)
    mask[joints[touching]] = True
    return mask


def measure_row(model, mesh_name, V, faces, repeat, pq=None, **options):
    """One table row (dict of formatted cells) for the mesh (V, faces), checked with
    check_self_supporting(V, faces, **options)."""
    result, fastest, median = timed_check(V, faces, repeat, **options)
    free = ~result.supported
    near = next_to_supports(result)
    inner = free & ~near
    rel = result.relative_residual
    theta = "undefined" if result.theta is None else f"{result.theta:.3g}"
    row = {"Model": model, "Mesh": mesh_name, "bars": READINGS[result.panel_diagonals]
           if pq is not None else "triangle edges",
           "theta (per mille)": theta, "sigma_D (%)": f"{result.sigma_D:.3g}",
           "sigma_S (%)": f"{result.sigma_S:.3g}", "#quads": "-", "gamma (1e-5)": "-",
           "phi": "-", "t_CDF (s)": "-", "t_P (s)": "-", "t_planarise (s)": "-",
           "faces": f"{len(faces):,}", "max rel. residual": f"{result.max_rel_residual:.2g}",
           "mean rel. residual": f"{result.mean_rel_residual:.2g}",
           "next to supports: max / mean": f"{rel[near].max():.2g} / {rel[near].mean():.2g}"
           if near.any() else "-",
           "interior: max / mean": f"{rel[inner].max():.2g} / {rel[inner].mean():.2g}"
           if inner.any() else "-",
           "over 5%": f"{int((rel[free] > result.tolerance).sum())} of {int(free.sum())}",
           "stands": "yes" if result.self_supporting else "no",
           "IPM steps": str(result.iterations),
           "t_check (s)": f"{fastest:.2f} / {median:.2f}",
           "histogram": np.histogram(rel[free], bins=RESIDUAL_BINS)[0]}
    if pq is not None:
        row.update({"#quads": f"{sum(len(f) == 4 for f in faces):,}",
                    "gamma (1e-5)": f"{pq.gamma:.3g}", "phi": f"{pq.phi:.3g}",
                    "t_CDF (s)": f"{pq.t_cdf:.2f}", "t_P (s)": f"{pq.t_p:.2f}",
                    "t_planarise (s)": "-" if pq.t_planarise is None else f"{pq.t_planarise:.2f}"})
    return row


def shell_rows(model, V, F, panel_size, repeat, log):
    """The rows of one shell: the input, then each PQ mesh in both readings."""
    log(f"{model}: input, {len(F)} triangles")
    rows = [measure_row(model, "input triangle mesh", V, F, repeat, material="shell")]
    for pq in pq_meshes(V, F, panel_size):
        for panel_diagonals in READINGS:
            log(f"{model}: {pq.title}, {READINGS[panel_diagonals]}")
            rows.append(measure_row(model, pq.title, pq.V, pq.faces, repeat, pq,
                                    material="glass", panel_diagonals=panel_diagonals))
    return rows


def control_rows(faces, repeat):
    """Shells that must be reported as not standing, with their check times."""
    V, F = samples.sample("dome", faces=faces)
    upside_down = measure_row("dome", "upside down (hanging: needs tension)", V * [1, 1, -1],
                              F[:, ::-1], repeat)
    V, F = samples.sample("saddle", faces=faces)
    ends = np.abs(V[:, 0]) >= np.abs(V[:, 0]).max() - 1e-12
    saddle = measure_row("saddle", "supported at the two ends x = +-1 only", V, F, repeat,
                         supports=ends)
    return [upside_down, saddle]


def markdown_table(rows, columns):
    """Rows (dicts) as a markdown table over `columns`; missing cells are blank."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(str(row.get(c, "")) for c in columns) + " |" for row in rows]
    return "\n".join(lines)


def histogram_table(rows):
    """Free vertices per relative-residual bin, one row per checked mesh."""
    labels = [f"{a:g}-{b:g}" if np.isfinite(b) else f">= {a:g}"
              for a, b in zip(RESIDUAL_BINS[:-1], RESIDUAL_BINS[1:])]
    body = [dict({"Mesh": row["Mesh"], "bars": row["bars"]},
                 **{label: str(count) for label, count in zip(labels, row["histogram"])})
            for row in rows]
    return markdown_table(body, ["Mesh", "bars"] + labels)


TABLE_COLUMNS = ["Model", "Mesh", "bars", "theta (per mille)", "sigma_D (%)", "sigma_S (%)",
                 "#quads", "gamma (1e-5)", "phi", "t_CDF (s)", "t_P (s)", "t_planarise (s)",
                 "t_check (s)"]
CHECK_COLUMNS = ["Model", "Mesh", "bars", "faces", "max rel. residual", "mean rel. residual",
                 "next to supports: max / mean", "interior: max / mean", "over 5%", "stands",
                 "IPM steps", "t_check (s)"]


def report(faces, repeat, log=print):
    """The markdown text of docs/benchmarks/physical.md above its Discussion."""
    info = machine_info()
    rows = []
    for name in SHELLS:
        V, F = samples.sample(name, faces=faces)
        rows += shell_rows(name, V, F, default_panel_size(V, F, PANELS), repeat, log)
    V, F = read_mesh(str(BUNDLED_DOME))
    bundled = shell_rows("dome.obj (convert)", V, F, default_panel_size(V, F), repeat, log)
    log("controls")
    controls = control_rows(faces, repeat)
    load_after = [round(x, 2) for x in os.getloadavg()]
    inputs = [row for row in rows if row["bars"] == "triangle edges"]
    slowest = max(inputs, key=lambda row: float(row["t_check (s)"].split(" / ")[1]))
    return f"""# Physical measures of the sample shells and their PQ meshes (paper Table 3 columns)

Generated by `/usr/bin/python3 bench/physical.py --faces {faces} --repeat {repeat}` on
{datetime.date.today().isoformat()}, commit {info['commit']} plus the working tree; machine:
{machine_summary(info)}; load average (1, 5, 15 min) {info['load_average']} at the start,
{load_after} at the end (the machine is shared: times may be up to about 2x off). What is
measured and how: the docstring of `bench/physical.py`.

theta, sigma_D and sigma_S are this project's measures (definitions and formulas in
[docs/self_support.md](../self_support.md)); they are *not* those of the paper (Ma et al.
2019's definitions are not available), so compare rows with each other, not with the
paper's numbers. theta is in per mille of the bounding-box diagonal, the sigmas in percent.
Every shell is a sample of about {faces:,} triangles (`sspq_workbench.sample(name,
faces={faces})`), an exact thrust network, checked with its boundary as supports; the input
is loaded as a 100 mm shell of 2400 kg/m^3, the PQ meshes as 10 mm glass (2500 kg/m^3).
The PQ meshes have about {PANELS} panels (h = sqrt(area / {PANELS})); "dome.obj (convert)"
is the bundled dome at convert's default panel size (about 500 panels). Each PQ mesh is
checked twice: *joints*, the polygon sides only (the check's default), and *joints + panel
diagonals* (`panel_diagonals=True`, every panel a rigid plate). #quads counts the
four-sided panels; the rest are trimmed boundary polygons. gamma and phi are those of the
mesh as checked (after planarisation for the planarised one).

## Table 3 columns

{markdown_table(rows + bundled, TABLE_COLUMNS)}

## The check itself: residual, where it is, verdict and time

"next to supports": free vertices that share a joint with a supported vertex; "interior":
the other free vertices. "over 5%": free vertices whose relative residual is above the
tolerance. Times are the fastest and the median of {repeat} runs of `check_self_supporting`
(loads, fit, measures), in seconds; the issue's target is under 10 s for a 20k-face mesh:
the slowest input shell ({slowest['Model']}, {slowest['faces']} triangles) took
{slowest['t_check (s)']} s. The last two rows are controls that must not stand.

{markdown_table(rows + bundled + controls, CHECK_COLUMNS)}

## The bundled dome (convert's case): relative residuals of the free vertices

Number of free vertices per bin of relative residual |r_i| / P_i.

{histogram_table(bundled)}
"""


def kept_discussion(path):
    """The '## Discussion' section of an existing report (written by hand), or ''."""
    if not path.exists():
        return ""
    text = path.read_text()
    return text[text.index("\n## Discussion"):] if "\n## Discussion" in text else ""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--faces", type=int, default=20000, help="triangles per sample shell")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per check")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help="markdown file")
    args = parser.parse_args(argv)
    text = report(args.faces, args.repeat, log=lambda line: print(line, flush=True))
    text += kept_discussion(args.output)
    args.output.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
