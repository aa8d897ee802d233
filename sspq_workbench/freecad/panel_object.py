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
  Thickness  glass thickness (default 10 mm); JointGap  joint width between neighbouring
             panels (default 10 mm; each panel edge is cut on the plane that bisects the two
             panels, half the gap to each side; panel_geometry);
  Tolerance  largest allowed corner distance from a panel's plane (default 0.5 mm);
  SplitDistance  largest corner distance from the shell before a panel is split into triangles
             (default 0: the shell's span / 500; planarize).
  BoundaryCut  how boundary edges are cut: "normal" (square to the panel) or "vertical".
  SheetWidth, SheetHeight, SheetMargin, Kerf  the stock glass sheets the cut sheets nest
             the panels on (cut_sheets; default 6000 x 3210 mm, 20 mm margin, 10 mm kerf).
  MirrorPanels  whether a panel may be laid mirrored on the sheets (default False: coated
             glass has a coated side; cut_sheets).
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
    result, paths, sheets = write_planarity_report(doc, panels, "out/report")
        # report.json, .csv, .html, joints.csv, nodes.csv and two spreadsheets (panels;
        # joints and nodes); result.summary, ...
    paths = export_panels(panels, "out/export")   # panels.step, cutsheets.dxf, .svg
"""

import numpy as np

from ..errors import SSPQError
from ..fabrication.cut_sheets import DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET
from ..fabrication.panel_geometry import BOUNDARY_CUTS, DEFAULT_BOUNDARY_CUT
from ..fabrication.panel_solids import DEFAULT_GAP, DEFAULT_THICKNESS
from ..fabrication.planarize import DEFAULT_TOLERANCE
from . import view_providers
from .feature_proxy import RESULT, RecomputedFeature, add_property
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
                     "Joint width between neighbouring panels; each edge is cut on the plane "
                     "that bisects the two panels, half of the gap to each side")
        add_property(obj, "App::PropertyLength", "Tolerance", "Panels",
                     "Largest allowed distance of a panel corner from the panel's best-fit "
                     "plane")
        add_property(obj, "App::PropertyLength", "SplitDistance", "Panels",
                     "Largest distance of a panel corner from the shell: panels that cannot "
                     "be planar that close to it, or not within the tolerance at all, are split "
                     "into triangles (0: the shell's span / 500)")
        add_property(obj, "App::PropertyEnumeration", "BoundaryCut", "Panels",
                     "How the boundary edges are cut: normal (square to the panel) or "
                     "vertical; joints are cut on the plane that bisects the two panels",
                     value=list(BOUNDARY_CUTS), default=DEFAULT_BOUNDARY_CUT)
        for name, doc, default in (
                ("SheetWidth", "Width of the stock glass sheet", DEFAULT_SHEET[0]),
                ("SheetHeight", "Height of the stock glass sheet", DEFAULT_SHEET[1]),
                ("SheetMargin", "Trim along the sheet's edges", DEFAULT_MARGIN),
                ("Kerf", "Spacing between panels on a sheet", DEFAULT_KERF)):
            add_property(obj, "App::PropertyLength", name, "Cut sheets", doc, default=default)
        add_property(obj, "App::PropertyBool", "MirrorPanels", "Cut sheets",
                     "Let panels be laid mirrored on the sheets, marked (M): uncoated glass "
                     "only", default=False)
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
        shape, planes = build_panel_shape(mesh, obj.Thickness.Value, obj.JointGap.Value,
                                          obj.BoundaryCut)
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
                tolerance=DEFAULT_TOLERANCE, split_distance=None,
                boundary_cut=DEFAULT_BOUNDARY_CUT, sheet_width=DEFAULT_SHEET[0],
                sheet_height=DEFAULT_SHEET[1], sheet_margin=DEFAULT_MARGIN, kerf=DEFAULT_KERF,
                mirror=False, name="Panels"):
    """Add the glass panels of the remesh object `remesh_obj` (remesh_object.make_remesh)
    to `doc`, linked to it, and recompute them; returns the panel object. Lengths in mm;
    split_distance None or 0: the shell's span / 500 (planarize); boundary_cut and the
    sheet: the properties of the module docstring.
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
            tolerance=tolerance, split_distance=split_distance, boundary_cut=boundary_cut,
            sheet_size=(sheet_width, sheet_height), sheet_margin=sheet_margin, kerf=kerf,
            mirror=mirror, name=name)
    except BaseException:
        for added in {o.Name for o in doc.Objects} - before:
            doc.removeObject(added)
        raise
    view_providers.attach(obj, PROXY_TYPE)
    obj.Label = f"{getattr(remesh_obj.Source, 'Label', remesh_obj.Label)} glass panels"
    return obj


REPORT_FILES = ("report.json", "report.csv", "joints.csv", "nodes.csv", "report.html")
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
                     boundary_cut=obj.BoundaryCut, surface=reference,
                     **sheet_options(obj))


def sheet_options(obj):
    """The panel object's stock sheet as fabricate's keyword arguments."""
    return {"sheet_size": (obj.SheetWidth.Value, obj.SheetHeight.Value),
            "sheet_margin": obj.SheetMargin.Value, "kerf": obj.Kerf.Value,
            "mirror": bool(obj.MirrorPanels)}


def write_planarity_report(doc, obj, out_dir, progress=None):
    """Write REPORT_FILES of the panel object `obj` into `out_dir` (all or none; made if
    missing), add the per-panel table and the joint and node tables to `doc` as two
    spreadsheets and colour the panels by deviation. Returns (FabricationResult,
    {file name: path}, (panel spreadsheet, joint spreadsheet)). Raises SSPQError, ValueError
    or OSError; the caller opens and commits the undo transaction."""
    import os

    from ..fabrication.joint_table import JOINT_COLUMNS, NODE_COLUMNS, write_table_csv
    from ..fabrication.output_folder import staged_output
    from ..fabrication.panel_report import write_report_csv, write_report_html, write_report_json
    from ..progress import as_progress
    from .panels import color_panels_by_deviation, make_joint_spreadsheet, make_report_spreadsheet

    progress = as_progress(progress)
    with progress.run(["planarize", "files", "spreadsheet"]):
        progress.stage("planarize")
        result = planarity_report(obj)
        progress.stage("files")
        with staged_output(out_dir) as staging:
            staged = {name: os.path.join(staging, name) for name in REPORT_FILES}
            write_report_json(staged["report.json"], result.summary, result.panels,
                              result.joints, result.nodes)
            write_report_csv(staged["report.csv"], result.panels)
            write_table_csv(staged["joints.csv"], result.joints.records(), JOINT_COLUMNS)
            write_table_csv(staged["nodes.csv"], result.nodes.records(), NODE_COLUMNS)
            write_report_html(staged["report.html"], result.summary, result.panels, result.mesh)
        paths = {name: os.path.join(out_dir, name) for name in REPORT_FILES}
        progress.stage("spreadsheet")
        sheet = make_report_spreadsheet(doc, result.panels, result.summary)
        sheet.Label = f"{obj.Label}: planarity report"
        joint_sheet = make_joint_spreadsheet(doc, result.joints, result.nodes)
        joint_sheet.Label = f"{obj.Label}: joints and nodes"
        color_panels_by_deviation(obj)
    return result, paths, (sheet, joint_sheet)


def export_panels(obj, out_dir, progress=None):
    """Write the panel object's solids to out_dir/panels.step (one named solid per panel)
    and its glass outlines, laid flat on sheets, to cutsheets.dxf and cutsheets.svg.
    Returns {file name: path}; panels larger than a sheet are drawn apart, in red (cut_sheets).
    Raises OSError."""
    import os

    from ..fabrication.cut_sheets import layout_cut_sheets, write_cut_sheets_dxf, write_cut_sheets_svg
    from ..fabrication.panel_export import export_step
    from ..fabrication.panel_geometry import panel_outlines, panel_planes
    from ..progress import as_progress

    progress = as_progress(progress)
    names = list(obj.PanelNames)
    with progress.run(["cut_sheets", "step"]):
        progress.stage("cut_sheets")
        mesh = output_quads(obj)
        planes = panel_planes(mesh)
        outlines = panel_outlines(mesh, planes, obj.JointGap.Value, obj.Thickness.Value,
                                  obj.BoundaryCut)
        options = sheet_options(obj)
        layout = layout_cut_sheets(outlines, names, options["sheet_size"],
                                   options["sheet_margin"], options["kerf"], options["mirror"])
        os.makedirs(out_dir, exist_ok=True)
        paths = {name: os.path.join(out_dir, name) for name in EXPORT_FILES}
        write_cut_sheets_dxf(paths["cutsheets.dxf"], layout)
        write_cut_sheets_svg(paths["cutsheets.svg"], layout)
        progress.stage("step")
        export_step(paths["panels.step"], obj.Shape.Solids, names)
    return paths
