"""From a PQ mesh to glass panels: planarisation, panel outlines and solids, reports, STEP and
cut sheets, in one call (issue 5). The `panels` command and, after remeshing, `convert` use it.

    import sspq_workbench as sspq
    result = sspq.fabricate(quads, V, F, out_dir="out/panels", thickness=10, gap=6,
                            tolerance=0.5)
    result.mesh                       # planarised PolygonMesh (mm)
    result.panels.records()           # per panel: id, name, area, deviations, distance, ...
    result.summary["within_tolerance"], result.summary["glass_mass_kg"]
    result.files["step"]              # out_dir/panels.step

With out_dir, it writes there: quads.obj (the planarised mesh), panels.step (one named solid
per panel: panel_step), report.json, report.csv, joints.csv and nodes.csv (joint_table:
per edge its length, bevels and dihedral angle, per node its panels and torsion),
report.html, cutsheets.dxf, cutsheets.svg; all or none of them (output_folder.staged_output:
on an error out_dir is as it was). FreeCAD is not needed. The panels are nested on stock
sheets (cut_sheets) in either case: result.layout, and summary["cut_sheets"] with the
utilisation and the oversize panels (larger than a sheet in every orientation: listed, left
off the sheets, never an error). Every output is in mm
whatever `units` the input is given in ("mm" or "m": both quads and reference).

The planariser keeps the panels near the reference surface: with surface="smooth" (the
default) the interpolating Loop surface through the vertices of (V, F)
(sspq_workbench.mesh.reference_surface, refined for the quads' median edge as panel size), with
"facets" the triangles of (V, F) themselves; or the ReferenceSurface the remesh stage used
(RemeshResult.reference, built from the same V, F). Distances are reported to both the
reference surface and the input's facets.
"""

import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidMeshError
from ..mesh.mesh_arrays import as_triangle_mesh
from .cut_sheets import (DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET, check_mirror,
                         check_sheet_options, layout_cut_sheets, write_cut_sheets_dxf,
                         write_cut_sheets_svg)
from .joint_table import (JOINT_COLUMNS, NODE_COLUMNS, corner_clip_summary, joint_summary,
                          joint_table, write_table_csv)
from .output_folder import staged_output
from .panel_geometry import DEFAULT_BOUNDARY_CUT, check_gap, panel_cuts, panel_planes
from .panel_report import (GLASS_DENSITY, fabrication_summary, panel_table, write_report_csv,
                           write_report_html, write_report_json)
from .panel_solids import DEFAULT_GAP, DEFAULT_THICKNESS, check_thickness
from .panel_step import write_panels_step
from .planarize import (DEFAULT_MAX_ITERATIONS, DEFAULT_TOLERANCE, PlanarizeWeights,
                        check_positive_length, planarize)
from ..mesh.polygon_mesh import PolygonMesh, write_polygon_mesh
from ..mesh.reference_surface import ReferenceSurface, reference_surface
from ..progress import as_progress
from ..self_support.check import check_positive

MM_PER_UNIT = {"mm": 1.0, "m": 1000.0}
# The quads must lie on the reference: a vertex farther than this share of the reference's
# bounding-box diagonal means the two are not the same shell (or not in the same units).
MAX_START_DISTANCE = 0.05
STAGES = ("planarize", "measures", "cut_sheets", "step", "report")

OUTPUT_FILES = {"quads": "quads.obj", "step": "panels.step", "json": "report.json",
                "csv": "report.csv", "joints": "joints.csv", "nodes": "nodes.csv",
                "html": "report.html", "dxf": "cutsheets.dxf", "svg": "cutsheets.svg"}


@dataclass(frozen=True)
class FabricationResult:
    """mesh: the planarised PolygonMesh (mm); panels: the PanelTable; summary: the report's
    summary (dict, JSON-safe, with timings_s); planarization: the Planarization; planes and
    outlines: the panels' frames and glass outlines; cuts: their PanelCuts; joints, nodes:
    the JointTable and NodeTable (joint_table); layout: the CutSheetLayout of the outlines; files: what was written (key -> path, keys of OUTPUT_FILES)."""

    mesh: PolygonMesh
    panels: object
    summary: dict
    planarization: object
    planes: object
    outlines: list
    cuts: object
    joints: object
    nodes: object
    layout: object
    files: dict = field(default_factory=dict)


def fabricate(quads, reference_V, reference_F, out_dir=None, thickness=DEFAULT_THICKNESS,
              gap=DEFAULT_GAP, tolerance=DEFAULT_TOLERANCE, units="mm",
              density=GLASS_DENSITY, max_iterations=DEFAULT_MAX_ITERATIONS,
              weights=PlanarizeWeights(), split_distance=None, sheet_size=DEFAULT_SHEET,
              sheet_margin=DEFAULT_MARGIN, kerf=DEFAULT_KERF, mirror=False,
              boundary_cut=DEFAULT_BOUNDARY_CUT, step=True, surface="smooth", progress=None):
    """Planarise the PolygonMesh `quads` near the shell (reference_V, reference_F) to
    `tolerance` (mm), make its glass panels (thickness and joint gap in mm, density in
    kg/m^3) and, with out_dir, write the files of the module docstring (the STEP file only
    if `step`). `units`: the length unit of quads and reference ("mm" or "m").
    split_distance (mm): panels that cannot be planar with their corners this close to the
    shell are split into triangles (planarize; None: the span / 500). sheet_size (w, h),
    sheet_margin (trim along the sheet's edges) and kerf (between panels), mm: the stock
    sheets the panels are nested on (cut_sheets); mirror: whether a panel may be laid
    mirrored on them (uncoated glass only; cut_sheets). boundary_cut: "normal" or "vertical",
    how the panels' boundary edges are cut (panel_geometry; joints are always cut on the
    plane that bisects the two panels).
    surface: "smooth", "facets" or a ReferenceSurface of (reference_V, reference_F) in the
    same units (module docstring).
    `progress`: a progress.Progress (stages STAGES). Returns a FabricationResult.
    Raises InvalidMeshError for unusable meshes or quads that are not on the reference,
    ValueError for a bad parameter (non-positive thickness, negative gap, a gap larger than
    a panel, a bad sheet). With out_dir, nothing is written into it unless every file is."""
    if not isinstance(quads, PolygonMesh):
        raise TypeError(f"quads must be a PolygonMesh, got {type(quads).__name__}")
    if units not in MM_PER_UNIT:
        raise ValueError(f"units must be one of {', '.join(MM_PER_UNIT)}, got {units!r}")
    thickness = check_thickness(thickness)
    gap = check_gap(gap)
    tolerance = check_positive_length(tolerance, "tolerance")
    check_positive(density=density)
    *sheet_size, sheet_margin, kerf = check_sheet_options(sheet_size, sheet_margin, kerf)
    mirror = check_mirror(mirror)
    scale = MM_PER_UNIT[units]
    reference_V, reference_F = as_triangle_mesh(reference_V, reference_F)
    before = PolygonMesh(quads.V * scale, quads.start, quads.index)
    reference = _reference(surface, reference_V, reference_F, quads)
    reference, reference_V = reference.scaled(scale), reference_V * scale
    progress = as_progress(progress)
    timings = {}
    files = {}

    from .._native import helper
    with progress.run(STAGES):
        progress.stage("planarize")
        clock = time.perf_counter()
        tree = helper.ReferenceTree(reference.V, reference.F)  # for every query below
        start_distance, _ = tree.distances(before.V)
        _check_on_reference(start_distance, reference.V)
        planarization = planarize(before, reference.V, reference.F, tolerance, max_iterations,
                                  weights, split_distance, progress=progress,
                                  reference_tree=tree)
        after = planarization.mesh
        before = PolygonMesh(before.V, after.start, after.index)  # the faces split, if any
        timings["planarize"] = time.perf_counter() - clock

        progress.stage("measures")
        clock = time.perf_counter()
        planes = panel_planes(after)
        cuts = panel_cuts(after, planes, gap, thickness, boundary_cut)
        outlines = cuts.blank
        distance, boundary_distance = tree.distances(after.V)
        facet_distance = (distance if np.array_equal(reference.F, reference_F) and
                          np.array_equal(reference.V, reference_V) else
                          helper.reference_distances(after.V, reference_V, reference_F)[0])
        table = panel_table(before, after, planes, outlines, distance, tolerance)
        summary = fabrication_summary(table, before, after, distance, boundary_distance,
                                      facet_distance, planarization, tolerance, thickness,
                                      gap, density)
        summary["surface"] = reference.surface
        summary["reference_levels"] = reference.levels
        joints, nodes = joint_table(after, cuts, planes, gap)
        summary["joints"] = joint_summary(joints, nodes)
        summary["flush_panels"] = cuts.flush_panels
        summary["square_panels"] = cuts.square_panels
        summary["corner_clips"] = corner_clip_summary(cuts, table.names, after)
        summary["unclipped_corners"] = cuts.unclipped_corners
        timings["measures"] = time.perf_counter() - clock

        progress.stage("cut_sheets")
        clock = time.perf_counter()
        layout = layout_cut_sheets(outlines, table.names, sheet_size, sheet_margin, kerf,
                                   mirror)
        summary["cut_sheets"] = layout.summary()
        timings["cut_sheets"] = time.perf_counter() - clock
        summary["timings_s"] = timings
        if out_dir is not None:
            with staged_output(out_dir) as staging:
                files = _write_files(staging, after, planes, cuts, layout, table, joints,
                                     nodes, summary, step, progress)
            files = {key: os.path.join(out_dir, os.path.basename(path))
                     for key, path in files.items()}
    return FabricationResult(after, table, summary, planarization, planes, outlines, cuts,
                             joints, nodes, layout, files)


def _write_files(folder, mesh, planes, cuts, layout, table, joints, nodes, summary, step,
                 progress):
    """Write the files of the module docstring into `folder`; returns {key: path}. Adds the
    time of each stage to summary["timings_s"]."""
    timings = summary["timings_s"]
    files = {key: os.path.join(folder, name) for key, name in OUTPUT_FILES.items()}
    if not step:
        del files["step"]
    write_polygon_mesh(files["quads"], mesh)
    clock = time.perf_counter()
    write_cut_sheets_dxf(files["dxf"], layout)
    write_cut_sheets_svg(files["svg"], layout)
    timings["cut_sheets"] += time.perf_counter() - clock
    if step:
        progress.stage("step")
        clock = time.perf_counter()
        write_panels_step(files["step"], planes, cuts, table.names)
        timings["step"] = time.perf_counter() - clock
    progress.stage("report")
    clock = time.perf_counter()
    write_report_json(files["json"], summary, table, joints, nodes)
    write_report_csv(files["csv"], table)
    write_table_csv(files["joints"], joints.records(), JOINT_COLUMNS)
    write_table_csv(files["nodes"], nodes.records(), NODE_COLUMNS)
    write_report_html(files["html"], summary, table, mesh)
    timings["report"] = time.perf_counter() - clock
    return files


def _reference(surface, V, F, quads):
    """The ReferenceSurface of (V, F) that `surface` asks for (see fabricate)."""
    if isinstance(surface, ReferenceSurface):
        if surface.input_V.shape != V.shape or surface.input_F.shape != F.shape or not (
                np.array_equal(surface.input_F, F) and np.allclose(surface.input_V, V)):
            raise ValueError("the reference surface was not made from this shell (V, F)")
        return surface
    return reference_surface(V, F, float(np.median(quads.edge_lengths())), surface)


def _check_on_reference(distance, reference_V):
    diagonal = float(np.linalg.norm(np.ptp(reference_V, axis=0)))
    worst = int(np.argmax(distance))
    if distance[worst] > MAX_START_DISTANCE * diagonal:
        raise InvalidMeshError(
            f"the quad mesh is not on the reference surface: vertex {worst} is "
            f"{distance[worst]:.4g} mm from it, more than {100 * MAX_START_DISTANCE:g}% of the "
            f"reference's size ({diagonal:.4g} mm); are both in the same units?")
