"""Physical and geometric measures of the sample shells, in the columns of the paper's
Table 3, written to docs/benchmarks/physical.md.

    /usr/bin/python3 bench/physical.py [--faces 20000] [--repeat 3] [--output FILE]

For every sample shell four rows: the input triangle mesh (checked with the shell's
self-weight), the PQ mesh before and after planarisation and the PQ mesh of the plain
principal field (MIQ), each checked as glass panels. The PQ meshes come from the remesh
stage, which does not exist yet: their rows say so. Adding them is one call per kind,
`register_pq_mesh(kind, builder)`, with a builder (V, F) -> PQMesh.
"""

import argparse
import datetime
import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from sspq_workbench import samples  # noqa: E402
from sspq_workbench.self_support import check_self_supporting  # noqa: E402

SHELLS = ["dome", "square", "rect", "lshape", "holes", "anisotropic"]
PQ_KINDS = {
    "pq_before": "PQ mesh, before planarisation",
    "pq_after": "PQ mesh, after planarisation",
    "pq_miq": "PQ mesh, principal field (plain MIQ)",
}
NOT_AVAILABLE = "not available: remesh stage not implemented"
DEFAULT_OUTPUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                              "benchmarks", "physical.md")


@dataclass(frozen=True)
class PQMesh:
    """What the remesh stage hands to this benchmark for one shell: the panel mesh
    (V (n, 3) mm, faces: list of index lists), its planarity gamma (Eq. 9, x 1e-5 as in
    the paper) and smoothness phi (Eq. 8), and the seconds spent on the conjugate direction
    field (t_CDF) and on extracting the PQ mesh (t_P)."""
    V: np.ndarray
    faces: list
    gamma: float
    phi: float
    t_cdf: float
    t_p: float


PQ_MESH_BUILDERS: dict = {}


def register_pq_mesh(kind, builder: Callable[[np.ndarray, np.ndarray], PQMesh]):
    """Make the rows of `kind` (a key of PQ_KINDS) real: builder(V, F) -> PQMesh."""
    if kind not in PQ_KINDS:
        raise ValueError(f"kind must be one of {', '.join(PQ_KINDS)}, got {kind!r}")
    PQ_MESH_BUILDERS[kind] = builder


def timed_check(V, faces, repeat, **options):
    """check_self_supporting(V, faces, **options) run `repeat` times: (result of the last
    run, minimum seconds, median seconds)."""
    seconds = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = check_self_supporting(V, faces, **options)
        seconds.append(time.perf_counter() - start)
    return result, min(seconds), float(np.median(seconds))


def measure_row(model, mesh_name, V, faces, repeat, pq=None, **options):
    """One table row (dict of formatted cells) for the mesh (V, faces), checked with
    check_self_supporting(V, faces, **options)."""
    result, fastest, median = timed_check(V, faces, repeat, **options)
    theta = "undefined" if result.theta is None else f"{result.theta:.3g}"
    row = {"Model": model, "Mesh": mesh_name, "theta (per mille)": theta,
           "sigma_D (%)": f"{result.sigma_D:.3g}", "sigma_S (%)": f"{result.sigma_S:.3g}",
           "#quads": "-", "gamma (1e-5)": "-", "phi": "-", "t_CDF (s)": "-", "t_P (s)": "-",
           "faces": f"{len(faces):,}", "max rel. residual": f"{result.max_rel_residual:.2g}",
           "stands": "yes" if result.self_supporting else "no",
           "IPM steps": str(result.iterations),
           "t_check (s)": f"{fastest:.2f} / {median:.2f}"}
    if pq is not None:
        row.update({"#quads": f"{len(pq.faces):,}", "gamma (1e-5)": f"{pq.gamma:.3g}",
                    "phi": f"{pq.phi:.3g}", "t_CDF (s)": f"{pq.t_cdf:.3g}",
                    "t_P (s)": f"{pq.t_p:.3g}"})
    return row


def shell_rows(name, faces, repeat):
    """The four rows of one sample shell: input, then the PQ kinds (real or marked)."""
    V, F = samples.sample(name, faces=faces)
    rows = [measure_row(name, "input triangle mesh (shell: 2400 kg/m^3, 100 mm)", V, F, repeat,
                        material="shell")]
    for kind, title in PQ_KINDS.items():
        builder = PQ_MESH_BUILDERS.get(kind)
        if builder is None:
            rows.append({"Model": name, "Mesh": f"{title}: **{NOT_AVAILABLE}**"})
            continue
        pq = builder(V, F)
        rows.append(measure_row(name, f"{title} (glass: 2500 kg/m^3, 10 mm)", pq.V, pq.faces,
                                repeat, pq, material="glass"))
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
    lines += ["| " + " | ".join(row.get(c, "") for c in columns) + " |" for row in rows]
    return "\n".join(lines)


def machine_description():
    """'model name, N cores' from lscpu and os.cpu_count()."""
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        model = next(line.split(":", 1)[1].strip() for line in lscpu.splitlines()
                     if line.startswith("Model name"))
    except (OSError, subprocess.CalledProcessError, StopIteration):
        model = platform.processor() or "unknown CPU"
    return f"{model}, {os.cpu_count()} cores"


TABLE_COLUMNS = ["Model", "Mesh", "theta (per mille)", "sigma_D (%)", "sigma_S (%)", "#quads",
                 "gamma (1e-5)", "phi", "t_CDF (s)", "t_P (s)"]
CHECK_COLUMNS = ["Model", "Mesh", "faces", "max rel. residual", "sigma_S (%)",
                 "theta (per mille)", "stands", "IPM steps", "t_check (s)"]


def report(faces, repeat):
    """The markdown text of docs/benchmarks/physical.md."""
    rows = [row for name in SHELLS for row in shell_rows(name, faces, repeat)]
    controls = control_rows(faces, repeat)
    measured = [row for row in rows if "faces" in row] + controls
    return f"""# Physical measures of the sample shells (paper Table 3 columns)

Generated by `/usr/bin/python3 bench/physical.py --faces {faces} --repeat {repeat}` on
{datetime.date.today().isoformat()}; machine: {machine_description()}; Python
{platform.python_version()}, numpy {np.__version__}.

theta, sigma_D and sigma_S are this project's measures (definitions and formulas in
[docs/self_support.md](../self_support.md)); they are *not* those of the paper (Ma et al.
2019's definitions are not available), so compare rows with each other, not with the
paper's numbers. theta is in per mille of the bounding-box diagonal, the sigmas in percent.
Every shell is a sample of about {faces:,} triangles (`sspq_workbench.sample(name,
faces={faces})`), an exact thrust network, checked with its boundary as supports; the
input is loaded as a 100 mm shell of 2400 kg/m^3, the PQ meshes as 10 mm glass
(2500 kg/m^3). sigma_D of an exact network is not 0: it is the anisotropy of the stress
carried per face, about 20-35% on these irregular isotropic meshes (discretisation noise
of the per-face tensor) and above 50% on the anisotropic shell (stress ratio 3:1, whose
continuous value is (3 - 1) / (3 + 1) = 50%).

## Table 3 columns

{markdown_table(rows, TABLE_COLUMNS)}

## The check itself: residual, verdict and time

Times are the fastest and the median of {repeat} runs of `check_self_supporting` (loads,
fit, measures), in seconds; the requirement is under 10 s for a 20k-face mesh. The last
two rows are controls that must not stand.

{markdown_table(measured, CHECK_COLUMNS)}
"""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--faces", type=int, default=20000, help="triangles per sample shell")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per check")
    parser.add_argument("--output", default=DEFAULT_OUTPUT, help="markdown file to write")
    args = parser.parse_args(argv)
    text = report(args.faces, args.repeat)
    with open(args.output, "w") as out:
        out.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
