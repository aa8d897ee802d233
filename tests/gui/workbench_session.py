"""A FreeCAD GUI session that exercises the SSPQ workbench as a person would; run by
test_workbench_gui.py through tools/run_freecad_gui.sh (not collected by pytest).

Prints one "SSPQ-CHECK ok|FAILED: ..." line per check, saves a screenshot of the main
window to $SSPQ_SCREENSHOT when that is set (and, with $SSPQ_SCREENSHOT_DIR, the field task
panel and the self-support colouring as task_panel_field.png and self_support_dome.png),
and exits with 0 only if every check passed.
os._exit ends the session: closing FreeCAD's main window under Xvfb can hang.
"""

import os
import sys
import tempfile

import FreeCAD
import FreeCADGui
from PySide import QtGui

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_checks import (answer_next_dialog, check, grab_main_window,  # noqa: E402
                        grab_with_selected, report_text, run_session,
                        run_with_aborted_progress_bar, show_only, task_button, wait_ms)

EXPECTED_FACES = (3000, 5000)  # SSPQ_SampleShell's default dome has about 4000 faces


def meshes_of(doc):
    return [obj for obj in doc.Objects if obj.isDerivedFrom("Mesh::Feature")]


def check_registration():
    check("SSPQWorkbench" in FreeCADGui.listWorkbenches(), "SSPQWorkbench is listed")
    FreeCADGui.activateWorkbench("SSPQWorkbench")
    check(FreeCADGui.activeWorkbench().name() == "SSPQWorkbench", "SSPQWorkbench activates")

    import sspq_workbench

    installed = os.path.join(FreeCAD.getUserAppDataDir(), "Mod", "SSPQ")
    check(os.path.dirname(os.path.dirname(os.path.realpath(sspq_workbench.__file__)))
          == os.path.realpath(installed),
          f"sspq_workbench is loaded from the user Mod folder ({sspq_workbench.__file__})")
    toolbar = FreeCADGui.getMainWindow().findChild(QtGui.QToolBar, "SSPQ")
    actions = [a.text() for a in toolbar.actions()] if toolbar else []
    check(actions == ["Sample shell", "Import mesh", "Curvature", "Conjugate field",
                      "Check self-support", "PQ remesh", "Build panels", "Planarity report",
                      "Export panels"],
          f"the SSPQ toolbar holds the nine commands ({actions})")
    check(all(not a.icon().isNull() for a in toolbar.actions()) if toolbar else False,
          "every toolbar button has its icon")
    from sspq_workbench.freecad import preferences
    from sspq_workbench.gui import task_panels

    page = FreeCADGui.PySideUic.loadUi(task_panels.ui_path(preferences.PAGE_UI))
    boxes = {w.objectName(): w for w in page.findChildren(QtGui.QWidget)}
    check({"JointGapBox", "BoundaryCutBox", "KerfBox", "MirrorPanelsBox"} <= set(boxes)
          and not boxes["MirrorPanelsBox"].isChecked(),
          "the preferences page loads, with the sheet options and mirroring off")


def check_commands_with_defaults(doc):
    """SSPQ_SampleShell and SSPQ_Curvature as a script runs them: no dialogs."""
    from sspq_workbench.gui import commands

    commands.ask_for_options = False
    FreeCADGui.runCommand("SSPQ_SampleShell")
    meshes = meshes_of(doc)
    check(len(meshes) == 1, f"SSPQ_SampleShell added one mesh object ({len(meshes)})")
    if not meshes:
        return None
    shell = meshes[0]
    faces = shell.Mesh.CountFacets
    check(EXPECTED_FACES[0] <= faces <= EXPECTED_FACES[1],
          f"the sample dome has about 4000 faces ({faces})")

    FreeCADGui.Selection.clearSelection()
    check(not FreeCADGui.isCommandActive("SSPQ_Curvature"),
          "SSPQ_Curvature is inactive with nothing selected")
    FreeCADGui.Selection.addSelection(shell)
    check(FreeCADGui.isCommandActive("SSPQ_Curvature"),
          "SSPQ_Curvature is active with a mesh selected")
    FreeCADGui.runCommand("SSPQ_Curvature")
    colors = getattr(shell, "FaceColors", [])
    check(len(colors) == faces, f"SSPQ_Curvature gave one colour per face ({len(colors)})")
    check(len(set(colors)) > 10, f"the face colours vary ({len(set(colors))} distinct)")
    check(shell.ViewObject.Coloring, "the view shows the face colours (Coloring is on)")
    check(doc.UndoNames[:2] == ["Curvature", "Sample shell"],
          f"each command is one undo step ({doc.UndoNames})")
    from sspq_workbench.curvature.curvature import DEFAULT_METHOD
    check(f"Curvature ({DEFAULT_METHOD}): dome: {faces} faces; min/median/max k1 " in report_text(),
          "SSPQ_Curvature printed its summary to the Report view")
    FreeCADGui.Selection.clearSelection()
    return shell


def check_commands_through_dialogs(doc, work_dir):
    """The commands as a person runs them: each dialog answered, then checked."""
    import sspq_workbench as sspq
    from sspq_workbench.gui import commands

    commands.ask_for_options = True

    def choose_saddle(dialog):
        dialog.findChild(QtGui.QComboBox).setCurrentIndex(
            dialog.findChild(QtGui.QComboBox).findText("saddle"))
        dialog.findChild(QtGui.QSpinBox).setValue(1000)
        dialog.accept()

    answer_next_dialog(choose_saddle)
    FreeCADGui.runCommand("SSPQ_SampleShell")
    saddles = [obj for obj in meshes_of(doc) if obj.Label == "saddle"]
    check(len(saddles) == 1 and 700 <= saddles[0].Mesh.CountFacets <= 1300,
          "the sample dialog added a saddle of about 1000 faces "
          f"({[o.Mesh.CountFacets for o in saddles]})")

    if saddles:
        def choose_anisotropy(dialog):
            quantity, method = dialog.findChildren(QtGui.QComboBox)
            quantity.setCurrentIndex(quantity.findData("anisotropy"))
            method.setCurrentIndex(method.findText("rusinkiewicz"))
            dialog.accept()

        FreeCADGui.Selection.addSelection(saddles[0])
        answer_next_dialog(choose_anisotropy)
        FreeCADGui.runCommand("SSPQ_Curvature")
        FreeCADGui.Selection.clearSelection()
        check("Curvature (rusinkiewicz): saddle: " in report_text()
              and "anisotropy |k2 - k1|, viridis" in report_text(),
              "the curvature dialog's choices were used")

    def open_file(path):
        def respond(dialog):
            dialog.selectFile(path)
            dialog.accept()
        return respond

    V, F = sspq.sample("torus", faces=800)
    good = os.path.join(work_dir, "ring shell.ply")
    sspq.write_mesh(good, V, F)
    answer_next_dialog(open_file(good))
    FreeCADGui.runCommand("SSPQ_ImportMesh")
    imported = [obj for obj in meshes_of(doc) if obj.Label == "ring shell"]
    check(len(imported) == 1 and imported[0].Mesh.CountFacets == len(F),
          f"SSPQ_ImportMesh added the file's mesh, named after it ({len(F)} faces)")

    broken = os.path.join(work_dir, "broken.off")
    with open(broken, "w") as stream:
        stream.write("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    before = len(doc.Objects)
    answer_next_dialog(open_file(broken))
    FreeCADGui.runCommand("SSPQ_ImportMesh")
    errors = [line for line in report_text().splitlines() if "Import mesh: " in line]
    check(len(doc.Objects) == before and len(errors) == 1 and "broken.off" in errors[0]
          and "Traceback" not in report_text(),
          f"a bad file is reported in one line and adds nothing ({errors})")


def fields_of(doc):
    from sspq_workbench.freecad.field_object import is_field
    return [obj for obj in doc.Objects if is_field(obj)]


def check_field_colors(field, what):
    from sspq_workbench.freecad.field_display import U_COLOR, V_COLOR
    from sspq_workbench.freecad.field_object import faces_of
    vobj = field.ViewObject
    n = field.SegmentCount
    colors = vobj.LineColorArray

    def near(rgba, rgb):   # colours are saved with 8 bits per channel
        return max(abs(a - b) for a, b in zip(rgba[:3], rgb)) < 0.003

    check(n > 0 and len(colors) == len(field.Shape.Edges) and near(colors[0], U_COLOR)
          and near(colors[n - 1], U_COLOR) and near(colors[n], V_COLOR)
          and near(colors[2 * n - 1], V_COLOR),
          f"{what}: u segments orange, v segments blue ({n} each, {len(colors)} colours)")
    check(len(vobj.DiffuseColor) == field.SingularityCount > 0,
          f"{what}: one colour per singularity marker ({len(vobj.DiffuseColor)})")
    faces = faces_of(field)
    check(len(faces) == 1 and faces[0].ViewObject.Coloring
          and len(faces[0].FaceColors) == faces[0].Mesh.CountFacets == len(field.FreeFaces),
          f"{what}: the free/fixed faces are coloured per face")
    check(vobj.claimChildren() == faces if hasattr(vobj, "claimChildren") else True,
          f"{what}: the field claims its faces object in the tree")


def check_field_and_self_support(doc, work_dir, shots):
    """SSPQ_Field (defaults, then through its task panel: Cancel, OK), the Field object's
    recompute, SSPQ_CheckSelfSupport, and the document saved and reopened."""
    from sspq_workbench.gui import commands, task_panels

    from sspq_workbench.freecad.document import make_sample_shell

    commands.ask_for_options = False
    shell = make_sample_shell(doc, "square", faces=2500)
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    check(not FreeCADGui.isCommandActive("SSPQ_Field")
          and not FreeCADGui.isCommandActive("SSPQ_CheckSelfSupport"),
          "SSPQ_Field and SSPQ_CheckSelfSupport are inactive with nothing selected")
    FreeCADGui.Selection.addSelection(shell)
    check(FreeCADGui.isCommandActive("SSPQ_Field")
          and FreeCADGui.isCommandActive("SSPQ_CheckSelfSupport"),
          "SSPQ_Field and SSPQ_CheckSelfSupport are active with one mesh selected")
    FreeCADGui.runCommand("SSPQ_Field")
    fields = fields_of(doc)
    check(len(fields) == 1, f"SSPQ_Field added one Field object ({len(fields)})")
    if not fields:
        return
    field = fields[0]
    check(field.Source == shell and field.Mode == "conjugate" and 0 < sum(field.FreeFaces)
          < len(field.FreeFaces), "the field is on the mesh, with free and fixed faces")
    check(not shell.ViewObject.Visibility, "the input mesh is hidden once the field appears")
    check(doc.UndoNames[0] == "Field", f"SSPQ_Field is one undo step ({doc.UndoNames[:2]})")
    check(f"Field: {shell.Label}: {shell.Mesh.CountFacets} faces" in report_text(),
          "SSPQ_Field printed its summary")
    check_field_colors(field, "new field")

    # The user aborts FreeCAD's progress bar (its next() raises then): one line, and the
    # document is left as it was.
    names = sorted(o.Name for o in doc.Objects)
    undo = list(doc.UndoNames)
    shell.ViewObject.Visibility = True
    run_with_aborted_progress_bar("SSPQ_Field")
    lines = [l for l in report_text().splitlines() if "Field: cancelled by the user" in l]
    check(len(lines) == 1 and sorted(o.Name for o in doc.Objects) == names
          and list(doc.UndoNames) == undo and shell.ViewObject.Visibility,
          f"aborting the progress bar cancels SSPQ_Field and changes nothing ({lines})")
    shell.ViewObject.Visibility = False

    # A parameter of the Field changes: it recomputes, with its faces.
    from sspq_workbench.freecad.field_display import FIXED_COLOR
    from sspq_workbench.freecad.field_object import faces_of
    field.Eps = 1.0
    doc.recompute()
    check(sum(field.FreeFaces) == 0 and all(max(abs(a - b) for a, b in zip(rgba, FIXED_COLOR))
                                             < 1e-6 for rgba in faces_of(field)[0].FaceColors),
          "eps = 1 recomputes the field: every face fixed (brown)")
    field.Eps = 0.5
    doc.recompute()
    errors = [line for line in report_text().splitlines() if "eps must be" in line]
    check(len(errors) == 1 and field.Summary.startswith("error:"),
          f"a bad parameter is one line in the Report view ({errors})")
    field.Eps = 1.5
    doc.recompute()
    check(0 < sum(field.FreeFaces), "eps = 1.5 brings the free faces back")

    # The task panel: Cancel leaves the document as it was, OK adds a principal field.
    commands.ask_for_options = True
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(shell)
    names = sorted(o.Name for o in doc.Objects)
    undo = list(doc.UndoNames)
    FreeCADGui.runCommand("SSPQ_Field")
    panel = task_panels.current_panel
    check(FreeCADGui.Control.activeDialog() and panel is not None,
          "SSPQ_Field opens its task panel")
    panel.form.modeBox.setCurrentIndex(panel.form.modeBox.findText("principal"))
    panel.form.epsBox.setValue(1.2)
    cancel = task_button(QtGui.QDialogButtonBox.Cancel)
    check(cancel is not None, "the task panel has a Cancel button")
    if cancel is not None:
        cancel.click()
    FreeCADGui.updateGui()
    check(not FreeCADGui.Control.activeDialog()
          and sorted(o.Name for o in doc.Objects) == names and list(doc.UndoNames) == undo,
          "Cancel closes the panel and leaves the document as it was")

    FreeCADGui.runCommand("SSPQ_Field")
    panel = task_panels.current_panel
    panel.form.modeBox.setCurrentIndex(panel.form.modeBox.findText("principal"))
    panel.form.epsBox.setValue(1.2)
    panel.form.alignmentBox.setValue(2000.0)
    panel.form.curvatureBox.setCurrentIndex(panel.form.curvatureBox.findText("rusinkiewicz"))
    if shots:
        FreeCADGui.Selection.clearSelection()
        from sspq_workbench.freecad.field_object import faces_of
        show_only(doc, [field] + faces_of(field))
        combo = FreeCADGui.getMainWindow().findChild(QtGui.QDockWidget, "Combo View")
        if combo is not None:
            combo.setMinimumWidth(400)
        grab_main_window(os.path.join(shots, "task_panel_field.png"))
        if combo is not None:
            combo.setMinimumWidth(0)
    ok = task_button(QtGui.QDialogButtonBox.Ok)
    check(ok is not None, "the task panel has an OK button")
    if ok is not None:
        ok.click()
    FreeCADGui.updateGui()
    fields = fields_of(doc)
    check(not FreeCADGui.Control.activeDialog() and len(fields) == 2
          and (fields[1].Mode, round(fields[1].Eps, 3), fields[1].Alignment,
               fields[1].CurvatureMethod) == ("principal", 1.2, 2000.0, "rusinkiewicz"),
          "OK adds a field with the panel's parameters")
    check(doc.UndoNames[0] == "Field", "the panel's field is one undo step")
    if len(fields) == 2:
        doc.undo()
        check(len(fields_of(doc)) == 1, "Undo removes the panel's field")
        doc.redo()
        check(len(fields_of(doc)) == 2, "Redo brings it back")
        check_field_colors(fields_of(doc)[1], "field after redo")
    # Double-click on a Field: the same panel edits it in place; OK recomputes it.
    field = fields_of(doc)[0]
    free_before = sum(field.FreeFaces)
    field.ViewObject.Proxy.doubleClicked(field.ViewObject)
    panel = task_panels.current_panel
    check(FreeCADGui.Control.activeDialog() and panel is not None
          and panel.edited_obj == field and panel.form.epsBox.value() == round(field.Eps, 3),
          "double-clicking a Field opens its panel with its parameters")
    panel.form.epsBox.setValue(1.0)
    ok = task_button(QtGui.QDialogButtonBox.Ok)
    if ok is not None:
        ok.click()
    FreeCADGui.updateGui()
    check(field.Eps == 1.0 and sum(field.FreeFaces) == 0 and doc.UndoNames[0] == "Field",
          "OK in the edit panel recomputes the field (eps 1: no free face), as one undo step")
    doc.undo()
    doc.recompute()
    check(abs(field.Eps - 1.5) < 1e-9 and sum(field.FreeFaces) == free_before,
          f"Undo restores the earlier parameters and field ({sum(field.FreeFaces)} free)")
    commands.ask_for_options = False

    # The self-support check of the dome made earlier.
    dome = doc.getObject("dome")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(dome)
    before = len(doc.Objects)
    FreeCADGui.runCommand("SSPQ_CheckSelfSupport")
    lines = [l for l in report_text().splitlines() if "Self-support check of dome: " in l]
    check(len(lines) == 1 and "self-supporting (max relative residual" in lines[0],
          f"SSPQ_CheckSelfSupport printed one summary line ({lines})")
    residual = [o for o in doc.Objects if o.Name.startswith("SelfSupportResidual")]
    forces = [o for o in doc.Objects if o.Name.startswith("SelfSupportForces")]
    check(len(doc.Objects) > before and len(residual) == 1 and len(forces) >= 1
          and len(residual[0].FaceColors) == residual[0].Mesh.CountFacets
          and residual[0].ViewObject.Coloring,
          "the check colours the faces by residual and adds the edges by force density")
    check(doc.UndoNames[0] == "Check self-support", "the check is one undo step")
    check(not dome.ViewObject.Visibility, "the checked mesh is hidden")

    # A dome with a dent does not stand: the check says so, and shows where.
    import numpy as np
    from sspq_workbench.mesh.freecad_mesh import add_mesh_object, mesh_to_arrays
    V, F = mesh_to_arrays(dome)
    centre = V.mean(axis=0) + np.array([0.2, 0.1, 0.0]) * np.ptp(V, axis=0)
    r2 = ((V[:, :2] - centre[:2]) ** 2).sum(axis=1) / (0.12 * np.ptp(V[:, 0])) ** 2
    V[:, 2] -= 0.15 * np.ptp(V[:, 2]) * np.exp(-r2)
    dented = add_mesh_object(doc, V, F, name="dented", label="dented dome")
    doc.recompute()
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(dented)
    FreeCADGui.runCommand("SSPQ_CheckSelfSupport")
    FreeCADGui.Selection.clearSelection()
    lines = [l for l in report_text().splitlines()
             if "Self-support check of dented dome: NOT self-supporting" in l]
    check(len(lines) == 1, "a dented dome is reported NOT self-supporting")
    if shots:
        shown = [o for o in doc.Objects if o.Name.startswith("SelfSupport")
                 and o.Label.startswith("dented dome")]
        show_only(doc, shown)
        grab_main_window(os.path.join(shots, "self_support_dome.png"))

    # Save, close, reopen: the Field objects, their parameters and colours come back.
    path = os.path.join(work_dir, "session.FCStd")
    state = [(f.Name, f.Mode, f.Eps, len(f.Shape.Edges), list(f.FreeFaces),
              list(f.SingularIndices)) for f in fields_of(doc)]
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    FreeCADGui.updateGui()
    reopened = FreeCAD.openDocument(path)
    wait_ms(300)   # the observer redraws the colours from the event loop
    fields = fields_of(reopened)
    check([(f.Name, f.Mode, f.Eps, len(f.Shape.Edges), list(f.FreeFaces),
            list(f.SingularIndices)) for f in fields] == state,
          f"the Field objects are restored with their parameters and results ({len(fields)})")
    for f in fields:
        check(type(f.ViewObject.Proxy).__name__ == "ViewProviderField",
              f"{f.Name} has its view provider back")
        check_field_colors(f, f"{f.Name} after reopening")
    # The dome's curvature colours are drawn (red: positive mean curvature), not its plain
    # grey: sample the middle of the 3D view, where the dome is.
    show_only(reopened, [reopened.getObject("dome")])
    wait_ms(200)
    show_only(reopened, [reopened.getObject("dome")])
    main_window = FreeCADGui.getMainWindow()
    central = main_window.centralWidget()
    middle = central.mapTo(main_window, central.rect().center())
    image = QtGui.QApplication.primaryScreen().grabWindow(main_window.winId()).toImage()
    pixel = QtGui.QColor(image.pixel(middle.x(), middle.y() - 20))
    check(pixel.red() > pixel.green() + 40 and pixel.red() > pixel.blue() + 40,
          "the stored face colours are drawn after reopening (pixel "
          f"{pixel.red()}, {pixel.green()}, {pixel.blue()})")
    if os.environ.get("SSPQ_REOPENED_SCREENSHOT"):   # to look at the redrawn colours
        grab_main_window(os.environ["SSPQ_REOPENED_SCREENSHOT"])
    check(reopened.getObject("dome").ViewObject.Coloring
          and len(reopened.getObject("dome").FaceColors) > 0,
          "the curvature colours of the dome are stored and drawn after reopening")
    if fields:
        fields[0].touch()
        reopened.recompute()
        check(list(fields[0].FreeFaces) == state[0][4] and len(fields[0].Shape.Edges) == state[0][3],
              "a recompute after reopening gives the same field")
        fields[0].Mode = "principal"
        reopened.recompute()
        check(fields[0].Mode == "principal" and fields[0].Summary.find("principal") > 0,
              "a reopened Field still follows its parameters")
    return reopened


HEADLESS_SCRIPT = """
import FreeCAD
from sspq_workbench.freecad.document import make_sample_shell
from sspq_workbench.freecad.field_object import make_field
from sspq_workbench.freecad.panel_object import make_panels
from sspq_workbench.freecad.remesh_object import make_remesh
doc = FreeCAD.newDocument("headless")
shell = make_sample_shell(doc, "dome", faces=1500)
doc.recompute()
make_field(doc, shell)
make_panels(doc, make_remesh(doc, shell, panel_size=1500.0))
doc.saveAs({path!r})
"""


def check_headless_document(work_dir):
    """A Field made by a script without the GUI gets its view provider and colours when
    the document is opened in the GUI."""
    import subprocess
    from sspq_workbench.freecad.field_object import faces_of

    path = os.path.join(work_dir, "headless.FCStd")
    script = os.path.join(work_dir, "make_headless.py")
    with open(script, "w") as stream:
        stream.write(HEADLESS_SCRIPT.format(path=path))
    subprocess.run(["freecadcmd", script], check=False, capture_output=True, timeout=60)
    check(os.path.exists(path), "freecadcmd saved a document with a Field")
    if not os.path.exists(path):
        return
    doc = FreeCAD.openDocument(path)
    wait_ms(300)
    fields = fields_of(doc)
    check(len(fields) == 1 and type(fields[0].ViewObject.Proxy).__name__ == "ViewProviderField"
          and type(faces_of(fields[0])[0].ViewObject.Proxy).__name__ == "ViewProviderFieldFaces",
          "a Field made without the GUI gets its view providers when opened")
    if fields:
        check_field_colors(fields[0], "headless field")
    remesh_obj, panels = doc.getObject("Remesh"), doc.getObject("Panels")
    check(type(remesh_obj.ViewObject.Proxy).__name__ == "ViewProviderRemesh"
          and type(panels.ViewObject.Proxy).__name__ == "ViewProviderPanels",
          "a PQ mesh and panels made without the GUI get their view providers when opened")
    colors = panels.ViewObject.DiffuseColor
    check(len(colors) == len(panels.Shape.Faces)
          and len({tuple(round(v, 2) for v in c[:3]) for c in colors}) > 1,
          f"and the panels their colours by deviation ({len(colors)} face colours)")
    FreeCAD.closeDocument(doc.Name)


def session():
    check_registration()
    doc = FreeCAD.newDocument("SSPQSession")
    dome = check_commands_with_defaults(doc)
    # The mesh files go to the session's HOME, a fresh folder that the runner removes.
    work_dir = tempfile.mkdtemp(dir=os.path.expanduser("~"))
    check_commands_through_dialogs(doc, work_dir)
    if dome is not None and os.environ.get("SSPQ_SCREENSHOT"):
        grab_with_selected(os.environ["SSPQ_SCREENSHOT"], dome)
    if dome is not None:
        check_field_and_self_support(doc, work_dir, os.environ.get("SSPQ_SCREENSHOT_DIR"))
    check_headless_document(work_dir)
    output = report_text()
    check("Traceback" not in output, "the Report view shows no Python trace-back")


run_session(session)
