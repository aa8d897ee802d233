"""The command line: `/usr/bin/python3 -m sspq_workbench COMMAND ...`.

Each command is a `configure_<name>(parser)` that declares its options and a
`run_<name>(args)` that does the work; `main` wires them up. Errors of the input become one
line on stderr and exit status 2, never a traceback.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

from .errors import SSPQError


def configure_sample(parser):
    parser.add_argument("name", nargs="?", help="sample name (see --list)")
    parser.add_argument("-o", "--output", help="mesh file to write (.obj, .ply, .off, .stl)")
    parser.add_argument("--faces", type=int, default=None,
                        help="approximate number of triangles (default: the sample's own)")
    parser.add_argument("--list", action="store_true", help="list the samples and exit")


def run_sample(args):
    from .mesh_io import write_mesh
    from .samples import sample, sample_descriptions

    if args.list:
        for name, description in sample_descriptions().items():
            print(f"{name:12s} {description}")
        return 0
    if not args.name or not args.output:
        raise SSPQError("give a sample NAME and -o FILE, or --list")
    options = {} if args.faces is None else {"faces": args.faces}
    V, F = sample(args.name, **options)
    write_mesh(args.output, V, F)
    print(f"{args.name}: {len(V)} vertices, {len(F)} faces -> {args.output}")
    return 0


def configure_curvature(parser):
    from .curvature import DEFAULT_METHOD, METHODS

    parser.add_argument("mesh", help="triangle mesh (.obj, .ply, .off, .stl)")
    parser.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD,
                        help=f"estimator (default: {DEFAULT_METHOD})")
    parser.add_argument("-o", "--output", required=True,
                        help="result file (.npz with k1, k2, d1, d2 per face)")


def run_curvature(args):
    from .mesh_io import read_mesh

    V, F = read_mesh(args.mesh)
    summary, seconds = _curvature_to_file(V, F, args.method, args.output)
    _print_curvature_summary(args.mesh, summary, seconds)
    return 0


def _curvature_to_file(V, F, method, path):
    """Computes the curvature, writes it as .npz and returns (summary dict, seconds)."""
    from . import _native  # noqa: F401  (load the helper before the clock starts)
    from .curvature import curvature

    start = time.perf_counter()
    k1, k2, d1, d2 = curvature(V, F, method=method)
    seconds = time.perf_counter() - start
    np.savez(path, k1=k1, k2=k2, d1=d1, d2=d2, method=method)
    summary = {"faces": int(len(F)), "method": method}
    for name, k in (("k1", k1), ("k2", k2)):
        summary[name] = {"min": float(k.min()), "median": float(np.median(k)),
                         "max": float(k.max())}
    return summary, seconds


def _print_curvature_summary(source, summary, seconds):
    print(f"{source}: {summary['faces']} faces, method {summary['method']}, "
          f"{seconds * 1e3:.1f} ms")
    print("curvature in 1/(length unit of the mesh):   min       median    max")
    for name in ("k1", "k2"):
        s = summary[name]
        print(f"  {name}  {s['min']:12.4e} {s['median']:12.4e} {s['max']:12.4e}")


def configure_demo(parser):
    parser.add_argument("-o", "--output", default="out/demo", help="folder for the results")
    parser.add_argument("--sample", default="dome",
                        help="bundled sample shell to run on (resources/samples)")


def run_demo(args):
    """The main job on a bundled sample shell: what the pipeline can do so far."""
    from .curvature import DEFAULT_METHOD
    from .mesh_io import read_mesh, write_mesh
    from .samples import bundled_sample_path

    source = bundled_sample_path(args.sample)
    os.makedirs(args.output, exist_ok=True)
    V, F = read_mesh(source)
    mesh_path = os.path.join(args.output, "shell.obj")
    write_mesh(mesh_path, V, F)
    summary, seconds = _curvature_to_file(V, F, DEFAULT_METHOD, os.path.join(args.output, "curvature.npz"))
    _print_curvature_summary(source, summary, seconds)
    summary["source"] = source
    summary["units"] = {"length": "mm", "curvature": "1/mm"}
    summary["timings_s"] = {"curvature": seconds}
    with open(os.path.join(args.output, "summary.json"), "w") as out:
        json.dump(summary, out, indent=2)
    print(f"results in {os.path.abspath(args.output)}: shell.obj, curvature.npz, summary.json")
    return 0


def configure_check(parser):
    from .self_support import DEFAULT_TOLERANCE, MATERIALS, METRES_PER_UNIT

    parser.add_argument("mesh", help="triangle or polygon mesh (.obj, .off, .ply, .stl)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--supports-below", type=float, metavar="Z",
                       help="support the vertices with z <= Z (default: the boundary vertices)")
    where.add_argument("--supports-file", metavar="FILE",
                       help="text file of supported vertex indices (0-based, whitespace-separated)")
    parser.add_argument("--material", choices=sorted(MATERIALS), default="shell",
                        help="self-weight defaults: " + "; ".join(
                            f"{name}: {m.description}" for name, m in sorted(MATERIALS.items())))
    parser.add_argument("--thickness", type=float, help="thickness in the mesh's length unit "
                                                        "(default: the material's)")
    parser.add_argument("--density", type=float, help="density in kg/m^3 (default: the material's)")
    parser.add_argument("--length-unit", choices=sorted(METRES_PER_UNIT), default="mm",
                        help="length unit of the mesh (default: mm)")
    parser.add_argument("--max-force-density", type=float, metavar="W",
                        help="upper bound of the force densities, N per length unit")
    parser.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE,
                        help="largest relative residual at a vertex that still counts as "
                             f"self-supporting (default: {DEFAULT_TOLERANCE})")
    parser.add_argument("--json", metavar="OUT.json", help="write the summary as JSON")


def run_check(args):
    from .polygon_mesh import read_polygon_mesh
    from .self_support import check_self_supporting, vertices_below

    mesh = read_polygon_mesh(args.mesh)
    V, faces = mesh.V, mesh.faces()
    supports = "boundary"
    if args.supports_below is not None:
        supports = vertices_below(V, args.supports_below)
    elif args.supports_file is not None:
        supports = _read_vertex_indices(args.supports_file)
    result = check_self_supporting(V, faces, supports=supports, thickness=args.thickness,
                                   density=args.density, material=args.material,
                                   length_unit=args.length_unit,
                                   max_force_density=args.max_force_density,
                                   tolerance=args.tolerance)
    print(f"{args.mesh}: {len(V)} vertices, {len(faces)} faces: {result.report_line()}")
    if args.json:
        summary = dict(result.to_dict(), source=args.mesh)
        with open(args.json, "w") as out:
            json.dump(summary, out, indent=2)
    return 0


def _read_vertex_indices(path):
    """The integers in the text file `path`, as an int64 array; SSPQError if it holds
    anything else."""
    with open(path) as stream:
        fields = stream.read().split()
    try:
        return np.array([int(field) for field in fields], dtype=np.int64)
    except ValueError as exc:
        raise SSPQError(f"{path}: supported vertices must be integers ({exc})") from None


def configure_field(parser):
    from .conjugate_field import (DEFAULT_ALIGNMENT, DEFAULT_CANCEL_DISTANCE, DEFAULT_EPS,
                                  DEFAULT_MODE, MODES)
    from .curvature import DEFAULT_METHOD, METHODS

    parser.add_argument("mesh", help="triangle mesh (.obj, .ply, .off, .stl)")
    parser.add_argument("-o", "--output", required=True,
                        help="result file (.npz with u, v, free, matching, singularities, "
                             "the curvature, measures and timings)")
    parser.add_argument("--mode", choices=MODES, default=DEFAULT_MODE,
                        help=f"field on free faces (default: {DEFAULT_MODE})")
    parser.add_argument("--eps", type=float, default=DEFAULT_EPS,
                        help="largest max|k|/min|k| of a free face (default: sqrt(3))")
    parser.add_argument("--alignment", type=float, default=DEFAULT_ALIGNMENT,
                        help=f"pull towards the principal directions (default: "
                             f"{DEFAULT_ALIGNMENT:g})")
    parser.add_argument("--cancel-distance", type=float, default=DEFAULT_CANCEL_DISTANCE,
                        help="cancel opposite singularity pairs closer than this fraction of "
                             f"the bounding-box diagonal (default: {DEFAULT_CANCEL_DISTANCE}; "
                             "0: off)")
    parser.add_argument("--curvature-method", choices=METHODS, default=DEFAULT_METHOD,
                        help=f"curvature estimator (default: {DEFAULT_METHOD})")


def run_field(args):
    from .conjugate_field import conjugate_field
    from .mesh_io import read_mesh

    V, F = read_mesh(args.mesh)
    field = conjugate_field(V, F, eps=args.eps, mode=args.mode, alignment=args.alignment,
                            cancel_distance=args.cancel_distance,
                            curvature_method=args.curvature_method)
    field.save(args.output)
    m, t = field.measures, field.timings
    print(f"{args.mesh}: {m['faces']} faces, mode {field.mode}, eps {field.eps:.4g}, "
          f"{m['free_faces']} free ({100 * m['free_share']:.1f}%)")
    print(f"singularities: raw {m['raw_singularities']} ({m['raw_interior_singularities']} "
          f"interior), after smoothing {m['solved_singularities']}, after "
          f"{m['cancelled_pairs']} pair cancellations {m['singularities']} "
          f"({m['interior_singularities']} interior); index sum {m['index_sum']:g}, "
          f"Euler characteristic {m['euler_characteristic']}")
    print(f"conjugacy error |u'Cv|/(|C||u||v|): mean {m['conjugacy_error_mean']:.3e}, "
          f"max {m['conjugacy_error_max']:.3e}, max on free faces "
          f"{m['conjugacy_error_max_free']:.3e}")
    print(f"alignment to the principal directions on fixed faces: mean "
          f"{m['alignment_error_fixed_mean_deg']:.2f}, 95% {m['alignment_error_fixed_p95_deg']:.2f}"
          f", max {m['alignment_error_fixed_max_deg']:.2f} degrees")
    print(f"smoothness energy: raw {m['raw_smoothness_energy']:.4g}, field "
          f"{m['smoothness_energy']:.4g}")
    print(f"time: curvature {t['curvature'] * 1e3:.1f} ms, smoothing {t['smoothing'] * 1e3:.1f} "
          f"ms, conjugate {t['conjugate'] * 1e3:.1f} ms -> {args.output}")
    return 0


COMMANDS = {
    "sample": (configure_sample, run_sample, "write a sample shell or test surface"),
    "curvature": (configure_curvature, run_curvature, "per-face principal curvatures"),
    "demo": (configure_demo, run_demo, "the main job on a bundled sample shell"),
    "check": (configure_check, run_check, "is a triangle or polygon mesh self-supporting?"),
    "field": (configure_field, run_field, "conjugate direction field (smoothed cross, stretch)"),
}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m sspq_workbench",
                                     description="SSPQ: planar quad panels for shells.")
    commands = parser.add_subparsers(dest="command", required=True)
    for name, (configure, _run, help_text) in COMMANDS.items():
        configure(commands.add_parser(name, help=help_text, description=help_text))
    args = parser.parse_args(argv)
    try:
        return COMMANDS[args.command][1](args)
    except (SSPQError, ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
