"""The main job: a self-supporting shell (triangle mesh) in, cut-ready glass panels out.

    import sspq_workbench as sspq
    result = sspq.convert("shell.obj", "out/shell", panel_size=800, thickness=10, gap=6)
    result = sspq.convert(mesh_feature, "out/shell")        # a FreeCAD Mesh object works too
    result.summary["within_tolerance"], result.summary["self_support"]

Stages: remesh (sspq_workbench.remesh.remesh: field, cut graph, integer-grid map, quad extraction),
fabricate (planarisation, panel solids, reports, STEP, cut sheets) and the self-support
check of the input shell and of the panels, side by side in report.json (paper Table 3):
"input", "panels" (bars on the joints only) and "panels_as_plates" (each panel's diagonals
are bars too: rigid glass plates carry in-plane shear; docs/self_support.md says why a PQ
mesh rarely stands on its joints alone). The input shell's check needs neither the remesh
nor the panels: where the loaded BLAS allows it, it runs on a worker thread beside them
(see `overlap` and overlap_rule; with Debian's serial OpenBLAS it runs after them).
Every output is in millimetres; `units` names the input's length unit. The reference surface
(surface="smooth": the interpolating Loop surface through the input's vertices; "facets":
the input's triangles) is made once by the remesh stage and used by the planariser too.
"""

import contextlib
import math
import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

from .blas_threads import blas_thread_safety
from .errors import ResourceLimitError
from .fabrication.cut_sheets import (DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET,
                                      check_mirror, check_sheet_options)
from .fabrication.fabrication import MM_PER_UNIT, fabricate
from .fabrication.output_folder import staged_output
from .fabrication.panel_report import GLASS_DENSITY, write_report_json
from .fabrication.panel_solids import DEFAULT_GAP, DEFAULT_THICKNESS
from .fabrication.planarize import DEFAULT_TOLERANCE
from .mesh.mesh_arrays import as_triangle_mesh
from .mesh.polygon_mesh import PolygonMesh
from .progress import as_progress
from .remesh.remesh import remesh
from .self_support import check_self_supporting

# Without a panel size, aim at this many panels: h = sqrt(surface area / count).
DEFAULT_PANEL_COUNT = 500
STAGES = ("read", "remesh", "fabricate", "self_support")


@dataclass(frozen=True)
class ConvertResult:
    """remeshed: the RemeshResult (mm); fabricated: the FabricationResult; summary: the
    contents of report.json (JSON-safe); files: what was written (key -> path)."""

    remeshed: object
    fabricated: object
    summary: dict
    files: dict


def default_panel_size(V, F, panel_count=DEFAULT_PANEL_COUNT):
    """Panel edge length (V's unit) for about `panel_count` square panels on (V, F)."""
    return math.sqrt(PolygonMesh.from_faces(V, F).areas().sum() / panel_count)


# The most triangles convert takes. The remesh works at the resolution of a fine input
# (it is its own reference surface) and the self-support check of the shell on all of it,
# both growing faster than linearly (docs/benchmarks/convert.md: time ~ faces^1.2 to 1.7).
# Measured (AMD EPYC, 2 cores): at 200,000 triangles a convert took 119 s of CPU and 0.9 GB
# (L-shape; 73 s of it in the three self-support checks); the 998,611-triangle dome peaked
# at 3.7 GB in the remesh and was still in the self-support check of the shell when stopped
# after 20 minutes (106 s of CPU until then, at nice 19 on a loaded machine). Within this
# limit a convert stays within about 5 minutes and 4 GB on such a machine; a finer mesh is
# refused before the remesh, with a ResourceLimitError saying how to coarsen it (a few
# triangles per panel are enough: the reference surface is refined where it is coarse).
MAX_INPUT_FACES = 300_000

# The spans convert accepts, in mm: a glass shell is metres to a few hundred metres across;
# outside these bounds the input's unit is almost certainly wrong, and near the limits of
# double precision (1e-84 or 1e156) areas and weights would under- or overflow.
MIN_SPAN_MM, MAX_SPAN_MM = 1.0, 1e8


def _check_span(V, units):
    """ValueError unless the shell's largest extent (mm) is within [MIN_SPAN_MM, MAX_SPAN_MM]."""
    span = float((V.max(axis=0) - V.min(axis=0)).max())
    if not MIN_SPAN_MM <= span <= MAX_SPAN_MM:
        raise ValueError(
            f"the shell is {span:.3g} mm across (read in {units}); convert takes shells "
            f"{MIN_SPAN_MM:g} mm to {MAX_SPAN_MM / 1e6:g} km across: check the length unit "
            "(units='m' for a mesh in metres) or rescale the mesh")


def _check_size(F, panel_size):
    """ResourceLimitError for a shell of more than MAX_INPUT_FACES triangles."""
    if len(F) > MAX_INPUT_FACES:
        edge = (f"about {panel_size / 3:.4g} mm (a third of the panel size)"
                if isinstance(panel_size, (int, float)) and math.isfinite(panel_size)
                else "a third of the panel size")
        raise ResourceLimitError(
            f"the shell has {len(F):,} triangles, more than convert's limit of "
            f"{MAX_INPUT_FACES:,} (a convert of 200,000 takes about 2 minutes of CPU and "
            "1 GB on 2 cores, and the time grows faster than linearly): coarsen the mesh "
            f"first, to edges of {edge} or longer (FreeCAD: Meshes > Decimation); the panels "
            "need only a few triangles each")


def overlap_rule():
    """(overlap, reason): whether convert, left to choose (overlap=None), checks the input
    shell on a worker thread beside the remesh and fabricate. Only where the BLAS may be
    called from two threads at once (blas_threads) and this process may use two CPUs or
    more (os.sched_getaffinity: a job pinned to one core gains nothing and the two
    branches would take turns)."""
    safe, reason = blas_thread_safety()
    if not safe:
        return False, reason
    cpus = (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
            else os.cpu_count() or 1)
    if cpus < 2:
        return False, f"this process may use {cpus} CPU"
    return True, f"{reason}, and {cpus} CPUs"


def _choose_overlap(overlap):
    """The overlap convert uses for the argument `overlap` (None, True or False)."""
    if overlap is None:
        return overlap_rule()[0]
    if overlap is not True and overlap is not False:
        raise TypeError(f"overlap must be None, True or False, got {overlap!r}")
    if overlap:
        safe, reason = blas_thread_safety()
        if not safe:
            raise ValueError(f"overlap=True needs a BLAS that two threads may call at once: "
                             f"{reason}; use overlap=None or False, or a threaded OpenBLAS")
    return overlap


@contextlib.contextmanager
def _input_check(V, F, overlap):
    """Yields a function that returns the self-support check of the input shell (V, F):
    with `overlap`, the check starts now on a worker thread (on copies of V and F, so
    nothing the caller does can change its input) and the function waits for it; without,
    the function computes it in the calling thread. The check reports no progress (the
    worker calls nothing of the caller's: FreeCAD's progress bar is GUI code) and cannot be
    interrupted, so on leaving, also by an exception or a cancel of the caller's work, the
    worker has finished; its own exception is raised by the function, as the sequential
    order would raise it, and is dropped when the caller's work failed first (the
    sequential order would not have checked)."""
    if not overlap:
        yield lambda: check_self_supporting(V, F, material="shell")
        return
    executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="sspq-input-check")
    future = executor.submit(check_self_supporting, V.copy(), F.copy(), material="shell")
    try:
        yield future.result
    finally:
        future.cancel()              # not started yet: never starts
        executor.shutdown(wait=True)


def _read_shell(source):
    """(V, F) of a mesh file path, a FreeCAD mesh (Mesh.Mesh or Mesh::Feature) or a (V, F)
    pair."""
    if isinstance(source, (str, os.PathLike)):
        from .mesh.mesh_io import read_mesh
        return read_mesh(source)
    if isinstance(source, (tuple, list)) and len(source) == 2:
        return as_triangle_mesh(*source)
    if not hasattr(source, "TypeId") and type(source).__module__ not in ("Mesh", "MeshPart"):
        raise TypeError("source must be a mesh file path, a (V, F) pair or a FreeCAD mesh "
                        f"(Mesh.Mesh or Mesh::Feature), got {type(source).__name__}")
    from .mesh.freecad_mesh import mesh_to_arrays
    return mesh_to_arrays(source)


def convert(source, out_dir, panel_size=None, thickness=DEFAULT_THICKNESS, gap=DEFAULT_GAP,
            tolerance=DEFAULT_TOLERANCE, split_distance=None, units="mm", field="conjugate",
            surface="smooth", sheet_size=DEFAULT_SHEET, sheet_margin=DEFAULT_MARGIN,
            kerf=DEFAULT_KERF, mirror=False, step=True, progress=None, overlap=None):
    """Turn the shell `source` (see _read_shell) into glass panels written to `out_dir`:
    quads.obj, panels.step, report.json, report.csv, report.html, cutsheets.dxf and
    cutsheets.svg, all in mm. panel_size: target panel edge length in mm (default: about
    DEFAULT_PANEL_COUNT panels); thickness, gap, tolerance in mm; split_distance (mm): panels
    that cannot be planar with their corners this close to the shell are split into
    triangles (None: the span / 500; see planarize); units: the input's length
    unit ("mm" or "m"); field: "conjugate" or "principal"; surface: "smooth" or "facets"
    (the reference surface, see sspq_workbench.remesh); sheet_size (w, h), sheet_margin and
    kerf (mm): the stock glass sheets of the cut sheets (fabricate); mirror: whether a
    panel may be laid mirrored on them (uncoated glass only); overlap: check the input shell
    on a worker thread while the remesh and fabricate run (True; ValueError if the loaded
    BLAS may not be called from two threads), in order after them (False), or where
    overlap_rule() allows (None); the results are the same, bit for bit. Returns a
    ConvertResult. Raises InvalidMeshError, ParameterisationError, ValueError, TypeError (a
    source of another kind) or ResourceLimitError (a shell of more than
    MAX_INPUT_FACES triangles, refused before the remesh) with a message that says what to
    change;
    the files appear in out_dir all together at the end, and on an error out_dir is as it
    was."""
    if units not in MM_PER_UNIT:
        raise ValueError(f"units must be one of {', '.join(MM_PER_UNIT)}, got {units!r}")
    check_sheet_options(sheet_size, sheet_margin, kerf)  # before the work, not after it
    check_mirror(mirror)
    overlap = _choose_overlap(overlap)
    progress = as_progress(progress)
    timings = {}
    with progress.run(STAGES):
        progress.stage("read")
        clock = time.perf_counter()
        V, F = _read_shell(source)
        V = V * MM_PER_UNIT[units]
        _check_span(V, units)
        if panel_size is None:
            panel_size = default_panel_size(V, F)
        _check_size(F, panel_size)       # before the remesh, not after it
        timings["read"] = time.perf_counter() - clock

        with _input_check(V, F, overlap) as shell_check:
            progress.stage("remesh")
            clock = time.perf_counter()
            remeshed = remesh(V, F, panel_size=panel_size, field=field, surface=surface)
            timings["remesh"] = time.perf_counter() - clock

            progress.stage("fabricate")
            clock = time.perf_counter()
            with staged_output(out_dir) as staging:
                fabricated = fabricate(remeshed.quads, V, F, out_dir=staging,
                                       thickness=thickness, gap=gap, tolerance=tolerance,
                                       split_distance=split_distance, sheet_size=sheet_size,
                                       sheet_margin=sheet_margin, kerf=kerf, mirror=mirror,
                                       step=step, surface=remeshed.reference)
                timings["fabricate"] = time.perf_counter() - clock
                summary = _checked_summary(shell_check, fabricated, remeshed, panel_size,
                                           field, thickness, overlap, progress, timings)
                # fabricate wrote the panels' report; add the remesh and the checks to it.
                write_report_json(fabricated.files["json"], summary, fabricated.panels,
                                  fabricated.joints, fabricated.nodes)
    files = {key: os.path.join(out_dir, os.path.basename(path))
             for key, path in fabricated.files.items()}
    return ConvertResult(remeshed, fabricated, summary, files)


def _checked_summary(shell_check, fabricated, remeshed, panel_size, field, thickness,
                     overlap, progress, timings):
    """report.json's contents: the fabrication summary with the remesh measures and the
    self-support checks of the shell (shell_check() gives it, see _input_check) and of the
    panels."""
    progress.stage("self_support")
    clock = time.perf_counter()
    shell_check = shell_check()
    panel_checks = {
        key: check_self_supporting(fabricated.mesh.V, fabricated.mesh.faces(),
                                   material="glass", thickness=thickness,
                                   density=GLASS_DENSITY, panel_diagonals=plates)
        for key, plates in (("panels", False), ("panels_as_plates", True))}
    timings["self_support"] = time.perf_counter() - clock

    summary = dict(fabricated.summary)
    summary["panel_size_mm"] = float(panel_size)
    summary["field"] = field
    summary["overlap"] = overlap
    summary["remesh"] = {key: value for key, value in remeshed.measures.items()
                         if isinstance(value, (int, float, str, bool))}
    summary["self_support"] = {"input": shell_check.to_dict(),
                               **{key: check.to_dict() for key, check in panel_checks.items()}}
    summary["timings_s"] = dict(fabricated.summary["timings_s"],
                                **{f"remesh_{k}": v for k, v in remeshed.timings.items()},
                                **timings)
    return summary
