"""The panels in a FreeCAD document (non-GUI): the panel document object's factory, the
compound of the panel solids (fabrication.panel_solids), colours by deviation and the report
spreadsheet.

    obj = make_panels(doc, quads, source=shell_object, thickness=10, gap=0, tolerance=0.5)
    sheet = make_report_spreadsheet(doc, table, summary)
    joint_sheet = make_joint_spreadsheet(doc, joints, nodes)  # joint_table
    color_panels_by_deviation(obj)        # only when FreeCAD.GuiUp

The compound holds solid f for panel f (panel_geometry.panel_names), in that order, each
with k + 2 faces for k kept edges (fabrication.panel_solids); face_colors repeats each
panel's deviation colour over its faces. Lengths in mm.
"""

import numpy as np

from ..errors import InvalidMeshError
from ..fabrication.cut_sheets import (DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET,
                                      check_mirror, check_sheet_options)
from ..fabrication.freecad_import import freecad_modules
from ..fabrication.panel_geometry import DEFAULT_BOUNDARY_CUT, panel_cuts, panel_planes
from ..fabrication.panel_report import deviation_colors
from ..fabrication.panel_solids import (DEFAULT_GAP, DEFAULT_THICKNESS, check_thickness,
                                        panel_solids)


def make_panels(doc, quads, source=None, thickness=DEFAULT_THICKNESS, gap=DEFAULT_GAP,
                tolerance=None, split_distance=None, boundary_cut=DEFAULT_BOUNDARY_CUT,
                sheet_size=DEFAULT_SHEET, sheet_margin=DEFAULT_MARGIN, kerf=DEFAULT_KERF,
                mirror=False, name="Panels"):
    """Add a panel object (panel_object.PanelSet) for the PolygonMesh `quads` (mm) to the
    document `doc` and recompute it. `source`: the shell (a Mesh::Feature) the panels are
    for; with it the object planarises `quads` against the shell's mesh to its Tolerance on
    every recompute, without it the panels are made from `quads` as they are. split_distance:
    see planarize (None or 0: the shell's span / 500). boundary_cut, sheet_size,
    sheet_margin, kerf, mirror (MirrorPanels): see panel_object's properties. Returns the object; its Shape is the
    compound of the panel solids. Raises ValueError for bad sheet options."""
    from .panel_object import PanelSet, set_quads
    from ..fabrication.planarize import DEFAULT_TOLERANCE

    sheet = check_sheet_options(sheet_size, sheet_margin, kerf)
    mirror = check_mirror(mirror)
    obj = doc.addObject("Part::FeaturePython", name)
    PanelSet(obj)
    set_quads(obj, quads)
    obj.Source = source
    obj.Thickness = check_thickness(thickness)
    obj.JointGap = float(gap)
    obj.Tolerance = DEFAULT_TOLERANCE if tolerance is None else float(tolerance)
    obj.SplitDistance = float(split_distance or 0.0)
    obj.BoundaryCut = boundary_cut
    obj.SheetWidth, obj.SheetHeight, obj.SheetMargin, obj.Kerf = sheet
    obj.MirrorPanels = mirror
    doc.recompute()
    if "Invalid" in obj.State or obj.Status.startswith("error:"):
        raise InvalidMeshError(f"{obj.Label}: {obj.Status}")
    return obj


def build_panel_shape(quads, thickness, gap, boundary_cut=DEFAULT_BOUNDARY_CUT):
    """(compound of the panel solids, PanelPlanes) of the PolygonMesh `quads`."""
    _, Part = freecad_modules("FreeCAD", "Part")
    planes = panel_planes(quads)
    cuts = panel_cuts(quads, planes, gap, thickness, boundary_cut)
    return Part.makeCompound(panel_solids(planes, cuts)), planes


def face_colors(deviation, tolerance, faces_per_panel):
    """One (r, g, b) per face of the panel compound: each panel's deviation colour
    (panel_report.deviation_colors) repeated over its faces (its outline's corners + 2)."""
    rgb = deviation_colors(deviation, tolerance)
    return [tuple(c) for c, k in zip(rgb.tolist(), faces_per_panel) for _ in range(int(k))]


def color_panels_by_deviation(obj):
    """Colour the panel object's faces by each panel's deviation from its plane (before the
    corners are projected onto it), when FreeCAD's GUI is up; returns the colour list (one
    per face of the compound) either way."""
    FreeCAD, = freecad_modules("FreeCAD")
    colors = face_colors(np.array(obj.Deviation), obj.Tolerance.Value,
                         [len(solid.Faces) for solid in obj.Shape.Solids])
    if FreeCAD.GuiUp and getattr(obj, "ViewObject", None) is not None:
        obj.ViewObject.DiffuseColor = colors
    return colors


def make_report_spreadsheet(doc, table, summary, name="PanelReport"):
    """A Spreadsheet::Sheet with one row per panel (the columns of report.csv) and the
    summary to their right; returns it."""
    from ..fabrication.panel_report import CSV_COLUMNS

    sheet = doc.addObject("Spreadsheet::Sheet", name)
    _fill_columns(sheet, 0, CSV_COLUMNS, table.records())
    summary_column = _column_letters(len(CSV_COLUMNS) + 1)
    value_column = _column_letters(len(CSV_COLUMNS) + 2)
    rows = [(k, v) for k, v in summary.items() if isinstance(v, (int, float, str)) and v is not None]
    rows += [(f"time {k} (s)", v) for k, v in summary.get("timings_s", {}).items()]
    for row, (key, value) in enumerate(rows, start=1):
        sheet.set(f"{summary_column}{row}", "'" + str(key))
        sheet.set(f"{value_column}{row}", _cell(value))
    doc.recompute()
    return sheet


def make_joint_spreadsheet(doc, joints, nodes, name="JointReport"):
    """A Spreadsheet::Sheet with one row per joint (the columns of joints.csv) and, after an
    empty column, one row per node (nodes.csv); returns it."""
    from ..fabrication.joint_table import JOINT_COLUMNS, NODE_COLUMNS

    sheet = doc.addObject("Spreadsheet::Sheet", name)
    _fill_columns(sheet, 0, JOINT_COLUMNS, joints.records())
    _fill_columns(sheet, len(JOINT_COLUMNS) + 1, NODE_COLUMNS, nodes.records())
    doc.recompute()
    return sheet


def _column_letters(i):
    """Spreadsheet column name of the 0-based column i: A, ..., Z, AA, AB, ..."""
    letters = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        letters = chr(ord("A") + r) + letters
    return letters


def _cell(value):
    """A value as spreadsheet cell text; a leading apostrophe keeps names and booleans as
    text, None an empty cell."""
    if value is None:
        return ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return "'" + str(value)
    return f"{value:.9g}" if isinstance(value, float) else str(value)


def _fill_columns(sheet, first, columns, records):
    """Headers in row 1 and one record per row below, from the 0-based column `first`."""
    letters = [_column_letters(first + i) for i in range(len(columns))]
    for letter, column in zip(letters, columns):
        sheet.set(f"{letter}1", column)
    for row, record in enumerate(records, start=2):
        for letter, column in zip(letters, columns):
            sheet.set(f"{letter}{row}", _cell(record[column]))
