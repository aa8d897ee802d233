"""The glass panel document object: a Part::FeaturePython whose Shape is the compound of the
panel solids (panels.build_panel_shape) of a PQ mesh, rebuilt on every recompute.

    from sspq_workbench.freecad.remesh_object import make_remesh
    from sspq_workbench.freecad.panel_object import make_panels
    quads = make_remesh(doc, shell, panel_size=800)
    panels = make_panels(doc, quads, thickness=10, gap=0, tolerance=0.5)
    quads.PanelSize = 1000; doc.recompute()      # remeshes, then rebuilds the panels

Properties (lengths in mm):
  Source     the input. A remesh object (remesh_object): recompute takes its panel mesh
             (copied into the Quads properties) and planarises it against the remesh's shell
             to Tolerance, so a change of the remesh rebuilds the panels. A shell (a
             Mesh::Feature): the Quads properties are the input PQ mesh, planarised against
             the shell. The reference surface is the remesh's (its Surface property, for its
             PanelSize), or for a shell the smooth one (reference_surface). Empty: the panels are made from the Quads as they are.
  Thickness  glass thickness (default 10 mm); JointGap  gap between neighbouring panels
             (default 0; each panel shrinks by half of it along its edges);
  Tolerance  largest allowed corner distance from a panel's plane (default 0.5 mm);
  SplitDistance  largest corner distance from the shell before a panel is split into triangles
             (default 0: the shell's span / 500; planarize).
  InputVertices, FaceStart, FaceCorners  the input PQ mesh (PolygonMesh in CSR form).
  Outputs: Vertices, PanelStart, PanelCorners (the planarised mesh: the input's faces, some
  maybe split into triangles, see SplitDistance), Deviation (mm per panel, after
  planarisation, before the corners are projected onto the planes), PanelNames, Status.

The proxy keeps no state (feature_proxy.RecomputedFeature): everything is in the
properties, so the document saves and reopens on FreeCAD 0.20 (__getstate__/__setstate__)
and 0.21+ (dumps/loads). A failed recompute keeps the previous panels and says why in Status
and in one line of the Report view.

Reports and files of a panel object (what the workbench's Planarity report and Export
commands call):
    result, paths, sheet = write_planarity_report(doc, panels, "out/report")
        # report.json, report.csv, report.html and a spreadsheet; result.summary, ...
    paths = export_panels(panels, "out/export")   # panels.step, cutsheets.dxf, .svg
"""

import numpy as np

from ..errors import SSPQError
from . import view_providers
from .feature_proxy import RESULT, RecomputedFeature, add_property
from ..fabrication.panel_solids import DEFAULT_GAP, DEFAULT_THICKNESS
from ..fabrication.planarize import DEFAULT_TOLERANCE
from .remesh_object import is_remesh, remesh_quads, store_polygon_mesh, stored_polygon_mesh

PROXY_TYPE = "SSPQ::PanelSet"
INPUT_PROPERTIES = ("InputVertices", "FaceStart", "FaceCorners")
PANEL_PROPERTIES = ("Vertices", "PanelStart", "PanelCorners")
class PanelSet(RecomputedFeature):
    """Proxy of the panel object (see the module docstring)."""

    Type = PROXY_TYPE
    kept = "the previous panels"

    @staticmethod
    def add_properties(obj):
        add_property(obj, "App::PropertyLink", "Source", "Panels",
                     "A remesh object (its panel mesh and its shell are the input), or the "
                     "shell (Mesh::Feature) the Quads are for: the shell is the reference "
                     "surface of the planarisation")
        add_property(obj, "App::PropertyLength", "Thickness", "Panels", "Glass thickness")
        add_property(obj, "App::PropertyLength", "JointGap", "Panels",
                     "Gap between neighbouring panels; each panel shrinks by half of it along "
                     "its edges, in its plane")
        add_property(obj, "App::PropertyLength", "Tolerance", "Panels",
                     "Largest allowed distance of a panel corner from the panel's best-fit "
                     "plane")
        add_property(obj, "App::PropertyLength", "SplitDistance", "Panels",
                     "Largest distance of a panel corner from the shell: panels that cannot "
                     "be planar that close to it, or not within the tolerance at all, are split "
                     "into triangles (0: the shell's span / 500)")
        add_property(obj, "App::PropertyVectorList", "InputVertices", "Quads",
                     "Vertices of the input PQ mesh")
        add_property(obj, "App::PropertyIntegerList", "FaceStart", "Quads",
                     "Offset of each face's first corner in FaceCorners (faces + 1 entries)")
        add_property(obj, "App::PropertyIntegerList", "FaceCorners", "Quads",
                     "Vertex index of every face corner, face after face")
        add_property(obj, "App::PropertyVectorList", "Vertices", "Result",
                     "Planarised vertices", RESULT)
        add_property(obj, "App::PropertyIntegerList", "PanelStart", "Result",
                     "Offset of each panel's first corner in PanelCorners (panels + 1 "
                     "entries)", RESULT)
        add_property(obj, "App::PropertyIntegerList", "PanelCorners", "Result",
                     "Vertex index of every panel corner, panel after panel: the input faces, "
                     "some split into triangles (SplitDistance)", RESULT)
        add_property(obj, "App::PropertyFloatList", "Deviation", "Result",
                     "Per panel: largest corner distance from its best-fit plane (mm)", RESULT)
        add_property(obj, "App::PropertyStringList", "PanelNames", "Result",
                     "Per panel: its name", RESULT)
        add_property(obj, "App::PropertyString", "Status", "Result",
                     "What the last recompute did", RESULT)

    def update(self, obj, progress):
        rebuild_panels(obj, progress)

    def onDocumentRestored(self, obj):
        super().onDocumentRestored(obj)
        if not obj.PanelStart and obj.Vertices:  # saved before panels could be split
            obj.PanelStart, obj.PanelCorners = obj.FaceStart, obj.FaceCorners


PANEL_STAGES = ("planarize", "solids")


def reference_shell(obj):
    """The shell (Mesh::Feature) the panel object is planarised against, or None: the
    remesh's shell when its Source is a remesh object, else its Source."""
    source = obj.Source
    return source.Source if is_remesh(source) else source


def reference_of(obj, quads):
    """The ReferenceSurface the panel object `obj` with input `quads` is planarised
    against (the module docstring), or None when it has no shell."""
    from ..mesh.freecad_mesh import mesh_to_arrays
    from ..mesh.reference_surface import reference_surface

    shell = reference_shell(obj)
    if shell is None:
        return None
    V, F = mesh_to_arrays(shell)
    if is_remesh(obj.Source):
        return reference_surface(V, F, obj.Source.PanelSize.Value,
                                 str(getattr(obj.Source, "Surface", "smooth")))
    return reference_surface(V, F, float(np.median(quads.edge_lengths())))


def rebuild_panels(obj, progress=None):
    """Rebuild the panel object `obj` from its inputs (the module docstring): planarise,
    make the solids, store the outputs, colour the panels by deviation (in the GUI). Raises
    SSPQError (Cancelled among them) or ValueError; `progress` sees PANEL_STAGES."""
    from ..fabrication.panel_geometry import panel_names
    from .panels import build_panel_shape, color_panels_by_deviation
    from ..fabrication.planarize import planarize
    from ..progress import as_progress

    progress = as_progress(progress)
    with progress.run(PANEL_STAGES):
        progress.stage("planarize")
        if is_remesh(obj.Source):
            set_quads(obj, remesh_quads(obj.Source))
        quads = input_quads(obj)
        reference = reference_of(obj, quads)
        if reference is not None:
            planarization = planarize(quads, reference.V, reference.F, obj.Tolerance.Value,
                                      split_distance=split_distance(obj))
            mesh, status = planarization.mesh, planarization.report_line()
        else:
            mesh, status = quads, "no Source shell: panels made from the input quads as they are"
        progress.stage("solids")
        shape, planes = build_panel_shape(mesh, obj.Thickness.Value, obj.JointGap.Value)
        progress.check()
    obj.Status = status
    obj.Shape = shape
    store_polygon_mesh(obj, mesh, PANEL_PROPERTIES)
    obj.Deviation = planes.deviation.tolist()
    obj.PanelNames = panel_names(mesh.face_count)
    color_panels_by_deviation(obj)


def split_distance(obj):
    """The object's SplitDistance for planarize: None (the default) when it is 0."""
    return obj.SplitDistance.Value or None


def set_quads(obj, quads):
    """Store the PolygonMesh `quads` (mm) as the object's input PQ mesh."""
    store_polygon_mesh(obj, quads, INPUT_PROPERTIES)


def input_quads(obj):
    """The object's input PQ mesh as a PolygonMesh."""
    return stored_polygon_mesh(obj, INPUT_PROPERTIES)


def output_quads(obj):
    """The object's planarised PQ mesh as a PolygonMesh."""
    return stored_polygon_mesh(obj, PANEL_PROPERTIES)


def is_panels(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == PROXY_TYPE


def make_panels(doc, remesh_obj, thickness=DEFAULT_THICKNESS, gap=DEFAULT_GAP,
                tolerance=DEFAULT_TOLERANCE, split_distance=None, name="Panels"):
    """Add the glass panels of the remesh object `remesh_obj` (remesh_object.make_remesh)
    to `doc`, linked to it, and recompute them; returns the panel object. Lengths in mm;
    split_distance None or 0: the shell's span / 500 (planarize).
    Raises SSPQError when remesh_obj is not a remesh object with a
    panel mesh, ValueError or InvalidMeshError for bad parameters (the object is removed
    again); the caller opens and commits the undo transaction."""
    from . import panels

    if not is_remesh(remesh_obj):
        raise SSPQError(f"the panels need a remesh object, got "
                        f"{getattr(remesh_obj, 'Label', type(remesh_obj).__name__)}")
    before = {o.Name for o in doc.Objects}
    try:
        obj = panels.make_panels(
            doc, remesh_quads(remesh_obj), source=remesh_obj, thickness=thickness, gap=gap,
            tolerance=tolerance, split_distance=split_distance, name=name)
    except BaseException:
        for added in {o.Name for o in doc.Objects} - before:
            doc.removeObject(added)
        raise
    view_providers.attach(obj, PROXY_TYPE)
    obj.Label = f"{getattr(remesh_obj.Source, 'Label', remesh_obj.Label)} glass panels"
    return obj


REPORT_FILES = ("report.json", "report.csv", "report.html")
EXPORT_FILES = ("panels.step", "cutsheets.dxf", "cutsheets.svg")


def planarity_report(obj):
    """The fabrication report of the panel object `obj` (fabrication.fabricate on its input
    PQ mesh, its shell and its parameters, writing nothing): a FabricationResult whose
    planarised mesh is the object's. Raises SSPQError when the panels have no shell."""
    from ..fabrication.fabrication import fabricate

    quads = input_quads(obj)
    reference = reference_of(obj, quads)
    if reference is None:
        raise SSPQError(f"{obj.Label} has no shell to report against: set its Source")
    return fabricate(quads, reference.input_V, reference.input_F,
                     thickness=obj.Thickness.Value, gap=obj.JointGap.Value,
                     tolerance=obj.Tolerance.Value, split_distance=split_distance(obj),
                     surface=reference)


def write_planarity_report(doc, obj, out_dir, progress=None):
    """Write report.json, report.csv and report.html of the panel object `obj` into
    `out_dir` (made if missing), add the per-panel table to `doc` as a spreadsheet and
    colour the panels by deviation. Returns (FabricationResult, {file name: path},
    spreadsheet). Raises SSPQError, ValueError or OSError; the caller opens and commits the
    undo transaction."""
    import os

    from ..fabrication.panel_report import write_report_csv, write_report_html, write_report_json
    from .panels import color_panels_by_deviation, make_report_spreadsheet
    from ..progress import as_progress

    progress = as_progress(progress)
    with progress.run(["planarize", "files", "spreadsheet"]):
        progress.stage("planarize")
        result = planarity_report(obj)
        progress.stage("files")
        os.makedirs(out_dir, exist_ok=True)
        paths = {name: os.path.join(out_dir, name) for name in REPORT_FILES}
        write_report_json(paths["report.json"], result.summary, result.panels)
        write_report_csv(paths["report.csv"], result.panels)
        write_report_html(paths["report.html"], result.summary, result.panels, result.mesh)
        progress.stage("spreadsheet")
        sheet = make_report_spreadsheet(doc, result.panels, result.summary)
        sheet.Label = f"{obj.Label}: planarity report"
        color_panels_by_deviation(obj)
    return result, paths, sheet


def export_panels(obj, out_dir, progress=None):
    """Write the panel object's solids to out_dir/panels.step (one named solid per panel)
    and its glass outlines, laid flat on sheets, to cutsheets.dxf and cutsheets.svg.
    Returns {file name: path}. Raises ValueError (a panel larger than a sheet) or OSError."""
    import os

    from ..fabrication.cut_sheets import layout_cut_sheets, write_cut_sheets_dxf, write_cut_sheets_svg
    from ..fabrication.panel_export import export_step
    from ..fabrication.panel_geometry import panel_outlines, panel_planes
    from ..progress import as_progress

    progress = as_progress(progress)
    names = list(obj.PanelNames)
    with progress.run(["cut_sheets", "step"]):
        progress.stage("cut_sheets")   # first: a panel too large for a sheet fails early
        mesh = output_quads(obj)
        planes = panel_planes(mesh)
        layout = layout_cut_sheets(panel_outlines(mesh, planes, obj.JointGap.Value), names)
        os.makedirs(out_dir, exist_ok=True)
        paths = {name: os.path.join(out_dir, name) for name in EXPORT_FILES}
        write_cut_sheets_dxf(paths["cutsheets.dxf"], layout)
        write_cut_sheets_svg(paths["cutsheets.svg"], layout)
        progress.stage("step")
        export_step(paths["panels.step"], obj.Shape.Solids, names)
    return paths
