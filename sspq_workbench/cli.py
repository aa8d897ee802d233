"""The command line: `/usr/bin/python3 -m sspq_workbench COMMAND ...`.

Each command is a `configure_<name>(parser)` that declares its options and a
`run_<name>(args)` that does the work; `main` wires them up. Errors of the input become one
line on stderr and exit status 2, never a traceback.

Exit status: 0 done (warnings, such as panels too large for every sheet, are printed as
lines starting with "warning:"); 2 an error of the input or the options; 3 (`panels` and
`convert` with --strict) done and every file written, but some panels fit no sheet.
"""

import argparse
import os
import sys
import time

import numpy as np

from .errors import SSPQError
from .json_output import write_json

EXIT_ERROR = 2
EXIT_OVERSIZE = 3  # with --strict: some panels fit no sheet (the files are written)


def configure_sample(parser):
    parser.add_argument("name", nargs="?", help="sample name (see --list)")
    parser.add_argument("-o", "--output", help="mesh file to write (.obj, .ply, .off, .stl)")
    parser.add_argument("--faces", type=int, default=None,
                        help="approximate number of triangles (default: the sample's own)")
    parser.add_argument("--list", action="store_true", help="list the samples and exit")


def run_sample(args):
    from .mesh.mesh_io import write_mesh
    from .samples import corpus_descriptions, corpus_names, sample, sample_descriptions

    if args.list:
        for name, description in sample_descriptions().items():
            print(f"{name:12s} {description}")
        for name, description in corpus_descriptions().items():
            print(f"{name:12s} corpus, in metres: {description}")
        return 0
    if not args.name or not args.output:
        raise SSPQError("give a sample NAME and -o FILE, or --list")
    if args.name in corpus_names():
        return _write_corpus_shell(args)
    options = {} if args.faces is None else {"faces": args.faces}
    V, F = sample(args.name, **options)
    write_mesh(args.output, V, F)
    print(f"{args.name}: {len(V)} vertices, {len(F)} faces -> {args.output}")
    return 0


def _write_corpus_shell(args):
    """`sample` for a corpus shell: the mesh in metres and its supported vertices beside it
    (FILE.supports.txt, 0-based indices, for `check --supports-file`)."""
    from .mesh.mesh_io import write_mesh
    from .samples import corpus_shell

    if args.faces is not None:
        raise SSPQError(f"{args.name} is a corpus shell of fixed resolution: no --faces")
    shell = corpus_shell(args.name)
    write_mesh(args.output, shell.V, shell.F)
    supports = os.path.splitext(args.output)[0] + ".supports.txt"
    with open(supports, "w") as out:
        out.write("\n".join(str(i) for i in np.flatnonzero(shell.supported)) + "\n")
    print(f"{args.name}: {len(shell.V)} vertices, {len(shell.F)} faces, in metres (span "
          f"{shell.span:g} m) -> {args.output}; {int(shell.supported.sum())} supported vertices "
          f"({shell.supports}) -> {supports}")
    return 0


def configure_curvature(parser):
    from .curvature.curvature import DEFAULT_METHOD, METHODS

    parser.add_argument("mesh", help="triangle mesh (.obj, .ply, .off, .stl)")
    parser.add_argument("--method", choices=METHODS, default=DEFAULT_METHOD,
                        help=f"estimator (default: {DEFAULT_METHOD})")
    parser.add_argument("-o", "--output", required=True,
                        help="result file (.npz with k1, k2, d1, d2 per face)")


def run_curvature(args):
    from . import _native  # noqa: F401  (load the helper before the clock starts)
    from .curvature.curvature import curvature
    from .mesh.mesh_io import read_mesh

    V, F = read_mesh(args.mesh)
    start = time.perf_counter()
    k1, k2, d1, d2 = curvature(V, F, method=args.method)
    seconds = time.perf_counter() - start
    np.savez(args.output, k1=k1, k2=k2, d1=d1, d2=d2, method=args.method)
    print(f"{args.mesh}: {len(F)} faces, method {args.method}, {seconds * 1e3:.1f} ms")
    print("curvature in 1/(length unit of the mesh):   min       median    max")
    for name, k in (("k1", k1), ("k2", k2)):
        print(f"  {name}  {k.min():12.4e} {np.median(k):12.4e} {k.max():12.4e}")
    return 0


def _stage_printer():
    """A Progress that prints each stage's name once, as it begins."""
    from .progress import CallbackProgress

    shown = []

    def report(stage, _fraction):
        if stage is not None and stage not in shown:
            shown.append(stage)
            print(f"  {stage} ...", flush=True)

    return CallbackProgress(report)


def _add_panel_options(parser, inputs):
    """The glass options of `panels` and `convert`: thickness, gap, tolerance, max distance,
    units, whether to write the STEP file."""
    from .fabrication.cut_sheets import DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET
    from .fabrication.fabrication import MM_PER_UNIT
    from .fabrication.panel_solids import DEFAULT_GAP, DEFAULT_THICKNESS
    from .fabrication.planarize import DEFAULT_TOLERANCE, SPAN_PER_SPLIT_DISTANCE

    parser.add_argument("--thickness", type=float, default=DEFAULT_THICKNESS,
                        help=f"glass thickness in mm (default: {DEFAULT_THICKNESS:g})")
    parser.add_argument("--gap", type=float, default=DEFAULT_GAP,
                        help=f"joint gap between panels in mm (default: {DEFAULT_GAP:g})")
    parser.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE,
                        help="largest distance of a panel corner from its plane, mm "
                             f"(default: {DEFAULT_TOLERANCE:g})")
    parser.add_argument("--split-distance", type=float,
                        help="largest distance of a panel corner from the shell, mm; panels "
                             "that cannot be planar that close are split into triangles "
                             f"(default: the span / {SPAN_PER_SPLIT_DISTANCE:g}; inf: never)")
    parser.add_argument("--units", choices=sorted(MM_PER_UNIT), default="mm",
                        help=f"length unit of {inputs} (default: mm); outputs are in mm")
    parser.add_argument("--no-step", action="store_true",
                        help="do not write panels.step")
    parser.add_argument("--sheet", type=float, nargs=2, metavar=("WIDTH", "HEIGHT"),
                        default=DEFAULT_SHEET,
                        help="stock glass sheet the panels are nested on, mm (default: "
                             f"{DEFAULT_SHEET[0]:g} {DEFAULT_SHEET[1]:g})")
    parser.add_argument("--sheet-margin", type=float, default=DEFAULT_MARGIN,
                        help=f"trim along the sheet's edges, mm (default: {DEFAULT_MARGIN:g})")
    parser.add_argument("--kerf", type=float, default=DEFAULT_KERF,
                        help=f"spacing between panels on a sheet, mm (default: {DEFAULT_KERF:g})")
    parser.add_argument("--mirror", action="store_true",
                        help="let panels be laid mirrored on the sheets, marked (M): uncoated "
                             "glass only (default: never mirrored)")
    parser.add_argument("--strict", action="store_true",
                        help=f"exit with status {EXIT_OVERSIZE} when a panel fits no sheet "
                             "(default: a warning, status 0)")


def _sheet_options(args):
    return {"sheet_size": tuple(args.sheet), "sheet_margin": args.sheet_margin,
            "kerf": args.kerf, "mirror": args.mirror}


def _warn_special_cuts(summary):
    """A line on the corners clipped at their nodes, and a warning line per kind of panel
    (or corner) not cut as the joints' bisecting planes and node cuts ask, naming the first
    ten."""
    from .fabrication.panel_geometry import MAX_CLIP_FRACTION

    clips = summary.get("corner_clips") or {}
    if clips:
        print(f"node cuts: {sum(c['corners'] for c in clips.values())} corners of "
              f"{len(clips)} panels clipped so that panels across a node do not overlap, "
              f"the deepest {max(c['largest_mm'] for c in clips.values()):.3g} mm "
              "(report.json, corner_clips)")
    for key, what in (("flush_panels", "panels are narrower than the joint gap and are cut "
                       "without it on their side"),
                      ("square_panels", "panels are too narrow for their bevels and are cut "
                       "square, their neighbours taking the whole fold"),
                      ("unclipped_corners", "panel corners overlap a panel across their node "
                       "and neither is clipped (a clip deep enough would take more than "
                       f"{100 * MAX_CLIP_FRACTION:g}% of an edge, or the corner is reflex)")):
        names = summary.get(key) or []
        if names:
            print(f"warning: {len(names)} {what}: {', '.join(names[:10])}"
                  f"{', ...' if len(names) > 10 else ''} (report.json, {key})")


def _report_cut_sheets(summary, args):
    """Print the cut sheets' line (and a warning for oversize panels); the exit status."""
    c = summary["cut_sheets"]
    print(f"cut sheets: {c['sheets']} sheets of {c['sheet_size_mm'][0]:g} x "
          f"{c['sheet_size_mm'][1]:g} mm, {100 * c['utilisation']:.1f}% glass")
    if not c["oversize_panels"]:
        return 0
    names = c["oversize_panels"]
    print(f"warning: {len(names)} panels fit no sheet of {c['sheet_size_mm'][0]:g} x "
          f"{c['sheet_size_mm'][1]:g} mm with {c['margin_mm']:g} mm margins in any "
          f"orientation and are not on the cut sheets: {', '.join(names[:10])}"
          f"{', ...' if len(names) > 10 else ''} (listed in report.json, oversize_panels)")
    return EXIT_OVERSIZE if args.strict else 0


def _add_surface_option(parser):
    from .mesh.reference_surface import SURFACES

    parser.add_argument("--surface", choices=SURFACES, default=SURFACES[0],
                        help="reference surface: smooth (the interpolating Loop surface "
                             "through the mesh's vertices; default) or facets (its triangles "
                             "themselves, e.g. a faceted gridshell)")


def configure_convert(parser):
    from .convert import DEFAULT_PANEL_COUNT

    parser.add_argument("mesh", nargs="?",
                        help="the shell's triangle mesh (.obj, .ply, .off, .stl); default: the "
                             "bundled sample shell resources/samples/dome.obj")
    parser.add_argument("-o", "--output", required=True, help="folder for the results")
    parser.add_argument("--panel-size", type=float,
                        help=f"target panel edge length in mm (default: about "
                             f"{DEFAULT_PANEL_COUNT} panels)")
    _add_panel_options(parser, "the input mesh")
    parser.add_argument("--field", choices=("conjugate", "principal"), default="conjugate",
                        help="direction field of the panels (default: conjugate)")
    _add_surface_option(parser)


def run_convert(args):
    from .convert import convert
    from .samples import bundled_sample_path

    source = args.mesh or bundled_sample_path("dome")
    result = convert(source, args.output, panel_size=args.panel_size, thickness=args.thickness,
                     gap=args.gap, tolerance=args.tolerance, split_distance=args.split_distance,
                     units=args.units, field=args.field, surface=args.surface,
                     step=not args.no_step, progress=_stage_printer(),
                     **_sheet_options(args))
    s = result.summary
    checks = s["self_support"]
    print(f"{source}: {s['panels']} panels of about {_shown(s['panel_size_mm'], '.0f')} mm "
          f"({s['quads']} quads, {s['panels'] - s['quads']} other); "
          f"{s['within_tolerance']} within {_shown(s['tolerance_mm'], 'g')} mm (largest "
          f"deviation {_shown(s['max_deviation_mm'])} mm); gamma {_shown(s['gamma'])}, phi "
          f"{_shown(s['phi'])}; distance to the {s['surface']} surface max "
          f"{_shown(s['max_distance_mm'])} mm (to the input's facets "
          f"{_shown(s['max_facet_distance_mm'])} mm); glass "
          f"{_shown(s['glass_area_m2'], '.2f')} m^2, {_shown(s['glass_mass_kg'], '.0f')} kg")
    if s["split_panels"]:
        reasons = {}
        for reason in s["split_reasons"].values():
            reasons[reason] = reasons.get(reason, 0) + 1
        print(f"{len(s['split_panels'])} panels split into triangles: no planar panel there "
              f"keeps within the tolerance and {_shown(s['split_distance_mm'])} mm of the shell "
              f"({', '.join(f'{n} {reason}' for reason, n in sorted(reasons.items()))}; "
              "report.json, split_reasons)")
    if s["less_flat_panels"]:
        print(f"{len(s['less_flat_panels'])} panels end less flat than they came by more than "
              "a tenth of the tolerance, held by the boundary or near the surface "
              "(report.json, less_flat_panels)")
    _warn_special_cuts(s)
    print("self-supporting (max relative residual): " + ", ".join(
        f"{label} {checks[key]['self_supporting']} "
        f"({_shown(checks[key]['max_rel_residual'], '.2g')})"
        for key, label in (("input", "input"), ("panels", "panels on their joints"),
                           ("panels_as_plates", "panels as rigid plates"))))
    print("time: " + ", ".join(f"{stage} {_shown(s['timings_s'][stage], '.2f')} s"
                               for stage in ("read", "remesh", "fabricate", "self_support")))
    status = _report_cut_sheets(s, args)
    print(f"results in {os.path.abspath(args.output)}: "
          + ", ".join(os.path.basename(p) for p in result.files.values()))
    return status


def _shown(value, spec=".3g"):
    """A summary number for a terminal: `value` formatted, or "n/a" where report.json has
    null (a measure that is undefined for this result, e.g. gamma without quads)."""
    return "n/a" if value is None else format(value, spec)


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
    parser.add_argument("--panel-diagonals", action="store_true",
                        help="check the faces as rigid plates: their diagonals are bars too "
                             "(default: the polygon sides, the joints, only)")
    parser.add_argument("--json", metavar="OUT.json", help="write the summary as JSON")


def run_check(args):
    from .mesh.polygon_mesh import read_polygon_mesh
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
                                   tolerance=args.tolerance,
                                   panel_diagonals=args.panel_diagonals)
    print(f"{args.mesh}: {len(V)} vertices, {len(faces)} faces: {result.report_line()}")
    if args.json:
        summary = dict(result.to_dict(), source=args.mesh)
        write_json(args.json, summary, indent=2)
    return 0


def _read_vertex_indices(path):
    """The integers in the text file `path`, as an int64 array; SSPQError if it holds
    anything else."""
    with open(path) as stream:
        fields = stream.read().split()
    try:
        indices = [int(field) for field in fields]
    except ValueError as exc:
        raise SSPQError(f"{path}: supported vertices must be integers ({exc})") from None
    too_large = [i for i in indices if abs(i) > np.iinfo(np.int64).max]
    if too_large:
        raise SSPQError(f"{path}: supported vertex {too_large[0]} does not exist")
    return np.array(indices, dtype=np.int64)


def configure_field(parser):
    from .field.conjugate_field import (DEFAULT_ALIGNMENT, DEFAULT_CANCEL_DISTANCE, DEFAULT_EPS,
                                  DEFAULT_MODE, MODES)
    from .curvature.curvature import DEFAULT_METHOD, METHODS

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
    from .field.conjugate_field import conjugate_field
    from .mesh.mesh_io import read_mesh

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


def configure_remesh(parser):
    from .field.conjugate_field import DEFAULT_EPS, DEFAULT_MODE, MODES
    from .remesh.integer_grid_map import DIRECTION_WEIGHT

    parser.add_argument("mesh", help="triangle mesh (.obj, .ply, .off, .stl)")
    parser.add_argument("--panel-size", type=float, required=True,
                        help="target panel edge length (the mesh's unit, FreeCAD: mm)")
    parser.add_argument("-o", "--output", required=True,
                        help="polygon mesh to write (.obj, .off, .ply)")
    parser.add_argument("--field", choices=MODES, default=DEFAULT_MODE,
                        help=f"direction field (default: {DEFAULT_MODE}; principal: the smoothed "
                             "principal cross)")
    parser.add_argument("--direction-weight", type=float, default=DIRECTION_WEIGHT,
                        help="weight of the field's directions against its spacing in the "
                             f"parameterisation (default: {DIRECTION_WEIGHT:g}; 1: plain MIQ, "
                             "with --field principal the paper's MIQ baseline)")
    parser.add_argument("--eps", type=float, default=DEFAULT_EPS,
                        help="largest max|k|/min|k| of a free face (default: sqrt(3))")
    _add_surface_option(parser)
    parser.add_argument("--report", help="JSON file for the measures and timings")


def run_remesh(args):
    from .mesh.mesh_io import read_mesh
    from .mesh.polygon_mesh import write_polygon_mesh
    from .remesh.remesh import remesh

    V, F = read_mesh(args.mesh)
    result = remesh(V, F, panel_size=args.panel_size, field=args.field, eps=args.eps,
                    direction_weight=args.direction_weight, surface=args.surface)
    write_polygon_mesh(args.output, result.quads)
    m, t = result.measures, result.timings
    print(f"{args.mesh}: {m['quads']} quads, {m['other_faces']} other faces, "
          f"{m['singularities']} singularities, gamma {m['gamma']:.3e} (interior quads "
          f"{m['gamma_interior']:.3e}), phi {m['phi']:.4f}, "
          f"max distance {m['max_distance']:.3g} (to the input's facets "
          f"{m['max_facet_distance']:.3g}), flipped {m['flipped_faces']}"
          + (f"; input remeshed to edges of {m['input_remesh_edge']:.3g} "
             f"({m['input_remesh_reason']})" if m["input_remeshed"] else "")
          + f"; {t['total']:.2f} s -> {args.output}")
    if args.report:
        report = dict(m)
        report["singularities"] = result.singularity_count
        report["timings_s"] = t
        report["source"] = args.mesh
        write_json(args.report, report, indent=2)
    return 0


def configure_panels(parser):
    parser.add_argument("quads", help="PQ mesh: quads and trimmed boundary polygons (.obj, .off, .ply)")
    parser.add_argument("--reference", required=True,
                        help="the shell's triangle mesh the quads approximate (.obj, .ply, .off, .stl)")
    parser.add_argument("-o", "--output", required=True, help="folder for the results")
    _add_panel_options(parser, "both input meshes")
    _add_surface_option(parser)


def run_panels(args):
    from .fabrication.fabrication import fabricate
    from .mesh.mesh_io import read_mesh
    from .mesh.polygon_mesh import read_polygon_mesh

    quads = read_polygon_mesh(args.quads)
    V, F = read_mesh(args.reference)
    print(f"{args.quads}: {quads.face_count} panels; reference {args.reference}: {len(F)} triangles")
    result = fabricate(quads, V, F, out_dir=args.output, thickness=args.thickness, gap=args.gap,
                       tolerance=args.tolerance, split_distance=args.split_distance,
                       units=args.units, step=not args.no_step, surface=args.surface,
                       progress=_stage_printer(), **_sheet_options(args))
    s = result.summary
    print(result.planarization.report_line())
    print(f"{s['within_tolerance']} of {s['panels']} panels within "
          f"{_shown(s['tolerance_mm'], 'g')} mm; largest deviation "
          f"{_shown(s['max_deviation_mm'])} mm; gamma {_shown(s['gamma_before'])} -> "
          f"{_shown(s['gamma'])}; distance to the shell max {_shown(s['max_distance_mm'])} mm; "
          f"glass {_shown(s['glass_area_m2'], '.2f')} m^2, {_shown(s['glass_mass_kg'], '.0f')} kg")
    if s["within_tolerance"] < s["panels"]:
        print(f"warning: {s['panels'] - s['within_tolerance']} panels are not within the "
              "tolerance (report.html marks them)")
    _warn_special_cuts(s)
    print("time: " + ", ".join(f"{k} {_shown(v, '.2f')} s" for k, v in s["timings_s"].items()))
    status = _report_cut_sheets(s, args)
    print(f"results in {os.path.abspath(args.output)}: "
          + ", ".join(os.path.basename(p) for p in result.files.values()))
    return status


COMMANDS = {
    "sample": (configure_sample, run_sample,
               "write a sample shell, a corpus shell (metres) or a test surface"),
    "curvature": (configure_curvature, run_curvature, "per-face principal curvatures"),
    "check": (configure_check, run_check, "is a triangle or polygon mesh self-supporting?"),
    "field": (configure_field, run_field, "conjugate direction field (smoothed cross, stretch)"),
    "remesh": (configure_remesh, run_remesh, "quad panel mesh (integer-grid map, quad extraction)"),
    "panels": (configure_panels, run_panels,
               "glass panels of a PQ mesh: planarise, solids, reports, STEP, cut sheets"),
    "convert": (configure_convert, run_convert,
                "the main job: shell mesh -> glass panels (remesh, panels, checks)"),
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
    except (SSPQError, ValueError, TypeError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except MemoryError as exc:
        print(f"error: out of memory: {exc or 'the input is too large for this machine'}",
              file=sys.stderr)
        return EXIT_ERROR
