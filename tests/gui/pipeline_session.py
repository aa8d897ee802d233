"""A FreeCAD GUI session that runs the pipeline commands of the SSPQ workbench as a person
would: PQ remesh and Build panels through their task panels, a PanelSize change that
rebuilds the chain, Planarity report and Export into a folder, errors, Undo, and the
document saved and reopened. Run by test_pipeline_gui.py through tools/run_freecad_gui.sh
(not collected by pytest).

With $SSPQ_SCREENSHOT_DIR set it saves there workbench_pipeline.png (the toolbar with the
pipeline commands, the panels coloured by deviation, the report's line) and
task_panel_remesh.png; tools/panels_screenshot.py makes panels_planarity.png.
"""

import csv
import json
import os
import sys
import tempfile
import xml.etree.ElementTree as ElementTree

import FreeCAD
import FreeCADGui
from PySide import QtGui

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_checks import (check, click_task_button, grab_main_window,  # noqa: E402
                        grab_with_selected, report_lines, report_text, run_session,
                        run_with_aborted_progress_bar, show_only, wait_ms)

OK, CANCEL = QtGui.QDialogButtonBox.Ok, QtGui.QDialogButtonBox.Cancel
PIPELINE = ("SSPQ_Remesh", "SSPQ_Panels", "SSPQ_PlanarityReport", "SSPQ_Export")


def active(names):
    FreeCADGui.updateGui()
    return [name for name in names if FreeCADGui.isCommandActive(name)]


def select(*objects):
    FreeCADGui.Selection.clearSelection()
    for obj in objects:
        FreeCADGui.Selection.addSelection(obj)


def objects_of(doc, kind):
    return [obj for obj in doc.Objects if kind(obj)]


def state_of(doc):
    return sorted(o.Name for o in doc.Objects), list(doc.UndoNames)


def follows(panels, remesh_obj):
    """The panel object is built on the remesh's current faces, one solid per panel (more
    panels than faces where planarize split some into triangles)."""
    faces = remesh_obj.Quads + remesh_obj.OtherFaces
    return (len(panels.FaceStart) - 1 == faces and
            len(panels.Shape.Solids) == len(panels.PanelNames) == len(panels.PanelStart) - 1
            >= faces)


def check_activation(shell):
    select()
    check(active(PIPELINE) == [], f"no pipeline command is active with nothing selected "
          f"({active(PIPELINE)})")
    select(shell)
    check(active(PIPELINE) == ["SSPQ_Remesh"],
          f"with a mesh selected only PQ remesh is active ({active(PIPELINE)})")


def check_remesh_panel(doc, shell, shots):
    """Cancel leaves the document as it was; the live estimate follows the panel size; OK
    adds the remesh object. Returns it."""
    from sspq_workbench.gui import task_panels
    from sspq_workbench.freecad.remesh_object import is_remesh

    area = shell.Mesh.Area
    before = state_of(doc)
    select(shell)
    FreeCADGui.runCommand("SSPQ_Remesh")
    panel = task_panels.current_panel
    check(FreeCADGui.Control.activeDialog() and isinstance(panel, task_panels.RemeshTaskPanel),
          "PQ remesh opens its task panel")
    panel.form.panelSizeBox.setValue(1000.0)
    check(panel.form.estimateLabel.text() == f"about {area / 1000.0 ** 2:.0f}",
          f"the estimate follows the panel size: 1000 mm -> {panel.form.estimateLabel.text()} "
          f"(area {area / 1e6:.1f} m^2)")
    check(panel.form.panelSizeBox.suffix().strip() == "mm", "the panel size is shown in mm")
    click_task_button(CANCEL)
    check(not FreeCADGui.Control.activeDialog() and state_of(doc) == before,
          "Cancel closes the remesh panel and leaves the document as it was")

    FreeCADGui.runCommand("SSPQ_Remesh")
    panel = task_panels.current_panel
    panel.form.panelSizeBox.setValue(800.0)
    check(panel.form.estimateLabel.text() == f"about {area / 800.0 ** 2:.0f}",
          f"800 mm -> {panel.form.estimateLabel.text()}")
    panel.form.fieldBox.setCurrentIndex(panel.form.fieldBox.findText("conjugate"))
    panel.form.alignmentBox.setValue(5000.0)
    if shots:
        select()
        show_only(doc, [shell])
        combo = FreeCADGui.getMainWindow().findChild(QtGui.QDockWidget, "Combo View")
        combo.setMinimumWidth(400)
        grab_main_window(os.path.join(shots, "task_panel_remesh.png"))
        combo.setMinimumWidth(0)
    click_task_button(OK)
    remeshes = objects_of(doc, is_remesh)
    check(len(remeshes) == 1 and not FreeCADGui.Control.activeDialog(),
          f"OK adds one remesh object ({len(remeshes)})")
    if not remeshes:
        return None
    obj = remeshes[0]
    count = obj.Quads + obj.OtherFaces
    check(obj.Source == shell and obj.PanelSize.Value == 800.0 and obj.Alignment == 5000.0
          and 120 <= count <= 180,
          f"the remesh is of the shell at 800 mm: {obj.Quads} quads + {obj.OtherFaces} "
          f"others (estimate {area / 800.0 ** 2:.0f})")
    check(len(obj.Shape.Faces) == count and 0 < obj.Gamma < 0.01,
          f"its shape has one face per panel, gamma {obj.Gamma:.3g}")
    check(not shell.ViewObject.Visibility and obj.ViewObject.Visibility,
          "the shell is hidden once the PQ mesh appears")
    check(doc.UndoNames[0] == "PQ remesh", f"PQ remesh is one undo step ({doc.UndoNames[:2]})")
    check(len(report_lines("PQ remesh: dome: ")) == 1, "PQ remesh printed its summary")
    check(type(obj.ViewObject.Proxy).__name__ == "ViewProviderRemesh",
          "the remesh object has its view provider (icon, double-click)")
    return obj


def check_remesh_error(doc, shell):
    from sspq_workbench.gui import task_panels

    before = state_of(doc)
    shell.ViewObject.Visibility = True
    select(shell)
    FreeCADGui.runCommand("SSPQ_Remesh")
    task_panels.current_panel.form.panelSizeBox.setValue(9000.0)
    click_task_button(OK)
    lines = report_lines("PQ remesh: panel size 9000 is larger than half the shell's extent")
    check(len(lines) == 1 and state_of(doc) == before and shell.ViewObject.Visibility,
          f"a panel size the shell cannot hold is one line and changes nothing ({lines})")
    shell.ViewObject.Visibility = False


def legend_texts(panels):
    """The labels of the colour scale drawn for `panels`, or None when none is drawn."""
    legend = getattr(panels.ViewObject.Proxy, "legend", None)
    if legend is None or panels.ViewObject.RootNode.findChild(legend) < 0:
        return None
    texts = []
    for i in range(legend.getNumChildren()):
        child = legend.getChild(i)
        if child.getTypeId().getName() == "Separator":
            texts.extend(child.getChild(child.getNumChildren() - 1).string.getValues())
    return texts


def check_legend(panels, work_dir, what):
    """The colour scale is drawn, labelled for the tolerance; its lowest band is the colour
    of a flat panel (sampled from an image of the view)."""
    import numpy as np
    from sspq_workbench.gui import stage_views
    from sspq_workbench.fabrication.panel_report import deviation_colors

    tolerance = panels.Tolerance.Value
    expected = [text for _height, text in stage_views.legend_labels(tolerance)]
    check(legend_texts(panels) == expected,
          f"{what}: the colour scale is drawn, labelled {legend_texts(panels)}")
    path = os.path.join(work_dir, "legend.png")
    width, height = 800, 600
    FreeCADGui.ActiveDocument.ActiveView.saveImage(path, width, height, "White")
    image = QtGui.QImage(path)
    x = (stage_views.LEGEND_LEFT + stage_views.LEGEND_WIDTH / 2 + 1) / 2 * width
    y = (1 - (stage_views.LEGEND_BOTTOM + stage_views.LEGEND_STEP / 2 + 1) / 2) * height
    pixel = QtGui.QColor(image.pixel(int(x), int(y)))
    flat = deviation_colors(np.array([tolerance / 20]), tolerance)[0]
    seen = (pixel.redF(), pixel.greenF(), pixel.blueF())
    check(max(abs(a - b) for a, b in zip(seen, flat)) < 0.05,
          f"{what}: the scale's lowest band is drawn in a flat panel's colour "
          f"({[round(c, 2) for c in seen]})")


def check_commands_with_defaults(doc, shell):
    """PQ remesh and Build panels as a script runs them (no task panel): the defaults, one
    undo step each; an aborted progress bar cancels and changes nothing."""
    from sspq_workbench.gui import commands
    from sspq_workbench.freecad.panel_object import DEFAULT_THICKNESS, is_panels
    from sspq_workbench.freecad.remesh_object import default_panel_size, is_remesh

    commands.ask_for_options = False
    before = state_of(doc)
    shell.ViewObject.Visibility = True
    select(shell)
    run_with_aborted_progress_bar("SSPQ_Remesh")
    lines = report_lines("PQ remesh: cancelled")
    check(len(lines) == 1 and state_of(doc) == before and shell.ViewObject.Visibility,
          f"aborting the progress bar cancels PQ remesh and changes nothing ({lines})")

    FreeCADGui.runCommand("SSPQ_Remesh")
    added = [o for o in objects_of(doc, is_remesh) if o.Name not in before[0]]
    h = default_panel_size(shell.Mesh.Area)
    check(len(added) == 1 and added[0].PanelSize.Value == h
          and 160 <= added[0].Quads + added[0].OtherFaces <= 240,
          f"PQ remesh without its panel: the default panel size {h:g} mm gives about 200 "
          f"panels ({[o.Quads + o.OtherFaces for o in added]})")
    if added:
        select(added[0])
        FreeCADGui.runCommand("SSPQ_Panels")
        panels = [o for o in objects_of(doc, is_panels) if o.Source == added[0]]
        check(len(panels) == 1 and panels[0].Thickness.Value == DEFAULT_THICKNESS
              and follows(panels[0], added[0]),
              "Build panels without its panel: default glass, one solid per panel")
        check(doc.UndoNames[:2] == ["Build panels", "PQ remesh"],
              f"each is one undo step ({doc.UndoNames[:2]})")
        doc.undo()
        doc.undo()
        check(state_of(doc)[0] == before[0], "two Undo steps remove both")
    shell.ViewObject.Visibility = False
    commands.ask_for_options = True


def check_panels(doc, remesh_obj, work_dir):
    """Build panels through its task panel; the panels follow the remesh's PanelSize."""
    from sspq_workbench.gui import task_panels
    from sspq_workbench.freecad.panel_object import is_panels
    from sspq_workbench.freecad.panels import face_colors
    import numpy as np

    select(remesh_obj)
    check(active(PIPELINE) == ["SSPQ_Panels"],
          f"with a PQ mesh selected only Build panels is active ({active(PIPELINE)})")
    FreeCADGui.runCommand("SSPQ_Panels")
    panel = task_panels.current_panel
    check(isinstance(panel, task_panels.PanelsTaskPanel), "Build panels opens its task panel")
    check([b.suffix().strip() for b in (panel.form.thicknessBox, panel.form.gapBox,
                                        panel.form.toleranceBox,
                                        panel.form.splitDistanceBox)] == ["mm"] * 4
          and panel.form.splitDistanceBox.text() == "span / 500",
          "thickness, gap, tolerance and split distance are shown in mm (by default the "
          "split distance is the span / 500)")
    check(not panel.form.mirrorBox.isChecked(),
          "by default the panels may not be mirrored on the cut sheets (coated glass)")
    panel.form.thicknessBox.setValue(12.0)
    panel.form.gapBox.setValue(4.0)
    panel.form.toleranceBox.setValue(0.5)
    panel.form.mirrorBox.setChecked(True)
    click_task_button(OK)
    found = objects_of(doc, is_panels)
    check(len(found) == 1, f"OK adds one panel object ({len(found)})")
    if not found:
        return None
    panels = found[0]
    count = remesh_obj.Quads + remesh_obj.OtherFaces
    check(panels.Source == remesh_obj and follows(panels, remesh_obj)
          and (panels.Thickness.Value, panels.JointGap.Value) == (12.0, 4.0)
          and panels.MirrorPanels is True,
          f"one glass solid per panel of the PQ mesh ({len(panels.Shape.Solids)})")
    check(not remesh_obj.ViewObject.Visibility, "the PQ mesh is hidden once the panels appear")
    check(doc.UndoNames[0] == "Build panels", "Build panels is one undo step")
    colors = panels.ViewObject.DiffuseColor
    expected = face_colors(np.array(panels.Deviation), 0.5,
                           [len(s.Faces) for s in panels.Shape.Solids])
    check(len(colors) == len(panels.Shape.Faces)
          and all(max(abs(a - b) for a, b in zip(c[:3], e)) < 1e-3
                  for c, e in zip(colors, expected))
          and len({tuple(round(v, 2) for v in c[:3]) for c in colors}) > 3,
          f"the panels are coloured by their deviation ({len(colors)} face colours)")
    solids = len(panels.Shape.Solids)
    check(len(report_lines(f"Build panels: dome glass panels: {solids} panels, ")) == 1,
          "Build panels printed its summary")
    check_legend(panels, work_dir, "new panels")
    panels.ViewObject.Visibility = False
    check(legend_texts(panels) is None, "hidden panels draw no colour scale")
    panels.ViewObject.Visibility = True

    # The chain: a new panel size remeshes and rebuilds the panels.
    remesh_obj.PanelSize = 1200.0
    doc.recompute()
    new_count = remesh_obj.Quads + remesh_obj.OtherFaces
    check(55 <= new_count <= 85 and new_count < count and follows(panels, remesh_obj),
          f"PanelSize 800 -> 1200 mm: {count} -> {new_count} panels, the panel object "
          f"follows ({len(panels.Shape.Solids)})")
    check(len(panels.ViewObject.DiffuseColor) == len(panels.Shape.Faces),
          "the recoloured panels have one colour per face")
    return panels


def check_edit_and_undo(doc, remesh_obj, panels):
    """Double-click the PQ mesh: its panel edits it in place, the panels follow; Undo."""
    from sspq_workbench.gui import task_panels

    count = len(panels.Shape.Solids)
    remesh_obj.ViewObject.Proxy.doubleClicked(remesh_obj.ViewObject)
    panel = task_panels.current_panel
    check(isinstance(panel, task_panels.RemeshTaskPanel) and panel.edited_obj == remesh_obj
          and panel.form.panelSizeBox.value() == 1200.0,
          "double-clicking the PQ mesh opens its panel with its parameters")
    panel.form.panelSizeBox.setValue(1000.0)
    click_task_button(OK)
    edited = remesh_obj.Quads + remesh_obj.OtherFaces
    check(remesh_obj.PanelSize.Value == 1000.0 and follows(panels, remesh_obj)
          and len(panels.Shape.Solids) != count and doc.UndoNames[0] == "PQ remesh",
          f"OK remeshes at 1000 mm and rebuilds the panels ({count} -> {edited}), one undo step")
    doc.undo()
    doc.recompute()
    check(remesh_obj.PanelSize.Value == 1200.0 and len(panels.Shape.Solids) == count,
          f"Undo brings back 1200 mm and {count} panels ({len(panels.Shape.Solids)})")

    panels.ViewObject.Proxy.doubleClicked(panels.ViewObject)
    panel = task_panels.current_panel
    check(isinstance(panel, task_panels.PanelsTaskPanel) and panel.form.gapBox.value() == 4.0,
          "double-clicking the panels opens their panel with their parameters")
    volume = panels.Shape.Volume
    panel.form.thicknessBox.setValue(24.0)
    click_task_button(OK)
    # about twice: the joints' bevelled faces make the volume grow a little faster (0.17%)
    check(abs(panels.Shape.Volume / volume - 2.0) < 2e-2 and doc.UndoNames[0] == "Build panels",
          f"OK with twice the thickness about doubles the glass volume "
          f"({panels.Shape.Volume / volume:.4f})")


def check_report_and_export(doc, panels, work_dir):
    from sspq_workbench.gui import commands
    from sspq_workbench.fabrication.panel_export import ASSEMBLY_NAME, step_product_names
    import Part

    count = len(panels.Shape.Solids)
    select(panels)
    check(active(PIPELINE) == ["SSPQ_PlanarityReport", "SSPQ_Export"],
          f"with panels selected Planarity report and Export are active ({active(PIPELINE)})")
    report_dir = os.path.join(work_dir, "report")
    commands.output_folder = report_dir
    sheets_before = len(doc.findObjects("Spreadsheet::Sheet"))
    FreeCADGui.runCommand("SSPQ_PlanarityReport")
    summary = {}
    try:
        with open(os.path.join(report_dir, "report.json")) as stream:
            summary = json.load(stream)
        with open(os.path.join(report_dir, "report.csv")) as stream:
            rows = list(csv.DictReader(stream))
        with open(os.path.join(report_dir, "report.html")) as stream:
            page = stream.read()
    except (OSError, ValueError) as exc:
        check(False, f"the report files can be read ({exc})")
        return
    deviation = [float(r["deviation_after_mm"]) for r in rows]
    check(summary.get("panels") == count == len(rows) == len(summary.get("panel_records", []))
          and [r["name"] for r in rows] == list(panels.PanelNames),
          f"report.json and report.csv have one record per panel ({len(rows)})")
    check(max(abs(a - b) for a, b in zip(deviation, panels.Deviation)) < 1e-6,
          "the report's deviations are those of the panel object")
    check(page.startswith("<!DOCTYPE html>") and "<h1>Glass panels: planarity report</h1>"
          in page and page.count("<tr") >= count, "report.html holds the summary and the table")
    sheets = doc.findObjects("Spreadsheet::Sheet")
    check(len(sheets) == sheets_before + 2 and sheets[-2].get("B2") == panels.PanelNames[0]
          and sheets[-2].get("A1") == "id" and sheets[-1].get("B1") == "panel_a",
          "the panel table and the joint and node table are in two new spreadsheets")
    check(doc.UndoNames[0] == "Planarity report", "the report is one undo step")
    check(len(report_lines(f"Planarity report of {panels.Label}: ")) == 1,
          "the report printed its summary line with the colour legend")

    export_dir = os.path.join(work_dir, "export")
    commands.output_folder = export_dir
    FreeCADGui.runCommand("SSPQ_Export")
    step = os.path.join(export_dir, "panels.step")
    names = step_product_names(step) if os.path.exists(step) else []
    check(names == [ASSEMBLY_NAME] + list(panels.PanelNames),
          f"panels.step names one product per panel ({len(names)} products)")
    solids = Part.read(step).Solids if os.path.exists(step) else []
    check(len(solids) == count and abs(sum(s.Volume for s in solids) / panels.Shape.Volume
                                       - 1) < 1e-6,
          f"panels.step holds the panel solids ({len(solids)})")
    dxf = os.path.join(export_dir, "cutsheets.dxf")
    text = open(dxf).read() if os.path.exists(dxf) else ""
    check(text.count("POLYLINE") >= count and all(name in text for name in panels.PanelNames),
          "cutsheets.dxf has an outline and a name per panel")
    svg = ElementTree.parse(os.path.join(export_dir, "cutsheets.svg")).getroot()
    check(svg.tag.endswith("svg") and sum(1 for e in svg.iter() if e.tag.endswith("polygon")
                                          or e.tag.endswith("path")) >= count,
          "cutsheets.svg parses and draws the panels")
    check(len(report_lines(f"Exported {panels.Label}: {count} panels")) == 1,
          "Export printed one line")

    check(FreeCAD.ActiveDocument == doc and FreeCADGui.Selection.getSelection() == [panels],
          f"after the export the document is still active and the panels selected "
          f"({FreeCAD.ActiveDocument.Name if FreeCAD.ActiveDocument else None})")
    commands.output_folder = "/proc/sspq-cannot-write-here"
    FreeCADGui.runCommand("SSPQ_Export")
    check(len(report_lines("Export panels: ")) == 1,
          f"a folder that cannot be written is one line ({report_lines('Export panels: ')})")
    commands.output_folder = None


def check_save_and_reopen(doc, work_dir):
    from sspq_workbench.freecad.panel_object import is_panels
    from sspq_workbench.freecad.remesh_object import is_remesh

    remesh_obj = objects_of(doc, is_remesh)[0]
    panels = objects_of(doc, is_panels)[0]
    state = (remesh_obj.Name, list(remesh_obj.FaceStart), list(remesh_obj.FaceCorners),
             remesh_obj.Status, panels.Name, len(panels.Shape.Solids), list(panels.PanelNames))
    colors = len(panels.ViewObject.DiffuseColor)
    path = os.path.join(work_dir, "pipeline.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    FreeCADGui.updateGui()
    reopened = FreeCAD.openDocument(path)
    wait_ms(300)
    remesh_again = reopened.getObject(state[0])
    panels_again = reopened.getObject(state[4])
    check(remesh_again is not None and panels_again is not None
          and (remesh_again.Name, list(remesh_again.FaceStart), list(remesh_again.FaceCorners),
               remesh_again.Status, panels_again.Name, len(panels_again.Shape.Solids),
               list(panels_again.PanelNames)) == state,
          "the PQ mesh and the panels come back with their data")
    if remesh_again is None or panels_again is None:
        return reopened
    check(type(remesh_again.ViewObject.Proxy).__name__ == "ViewProviderRemesh"
          and type(panels_again.ViewObject.Proxy).__name__ == "ViewProviderPanels",
          "they have their view providers back")
    check(len(panels_again.ViewObject.DiffuseColor) == colors,
          f"the panels keep their deviation colours ({colors})")
    show_only(reopened, [panels_again])
    check_legend(panels_again, work_dir, "reopened panels")
    remesh_again.PanelSize = 800.0
    reopened.recompute()
    count = remesh_again.Quads + remesh_again.OtherFaces
    check(follows(panels_again, remesh_again) and len(panels_again.Shape.Solids) > state[5],
          f"the reopened chain still follows PanelSize ({state[5]} -> {count} panels)")
    return reopened


def check_report_after_reopening(doc, work_dir, shots):
    """The planarity report of the reopened panels, with a clean Report view: what the
    toolbar screenshot shows."""
    from sspq_workbench.gui import commands
    from sspq_workbench.freecad.panel_object import is_panels

    panels = objects_of(doc, is_panels)[0]
    FreeCADGui.getMainWindow().findChild(QtGui.QDockWidget, "Report view") \
        .findChild(QtGui.QTextEdit).clear()
    select(panels)
    commands.output_folder = os.path.join(work_dir, "report after reopening")
    FreeCADGui.runCommand("SSPQ_PlanarityReport")
    commands.output_folder = None
    path = os.path.join(work_dir, "report after reopening", "report.json")
    with open(path) as stream:
        summary = json.load(stream)
    check(summary["panels"] == len(panels.Shape.Solids),
          f"the reopened panels are reported ({summary['panels']} panels)")
    if shots:
        grab_with_selected(os.path.join(shots, "workbench_pipeline.png"), panels)


def session():
    from sspq_workbench.freecad.document import make_sample_shell
    from sspq_workbench.gui import commands

    FreeCADGui.activateWorkbench("SSPQWorkbench")
    commands.ask_for_options = True
    shots = os.environ.get("SSPQ_SCREENSHOT_DIR")
    work_dir = tempfile.mkdtemp(dir=os.path.expanduser("~"))
    doc = FreeCAD.newDocument("Pipeline")
    shell = make_sample_shell(doc, "dome", faces=2000)
    doc.recompute()
    check_activation(shell)
    remesh_obj = check_remesh_panel(doc, shell, shots)
    check_remesh_error(doc, shell)
    check_commands_with_defaults(doc, shell)
    if remesh_obj is None:
        return
    panels = check_panels(doc, remesh_obj, work_dir)
    if panels is None:
        return
    check_edit_and_undo(doc, remesh_obj, panels)
    check_report_and_export(doc, panels, work_dir)
    reopened = check_save_and_reopen(doc, work_dir)
    check_report_after_reopening(reopened, work_dir, shots)
    check("Traceback" not in report_text(), "the Report view shows no Python trace-back")


run_session(session)
