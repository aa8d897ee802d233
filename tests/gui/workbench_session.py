"""A FreeCAD GUI session that exercises the SSPQ workbench as a person would; run by
test_workbench_gui.py through tools/run_freecad_gui.sh (not collected by pytest).

Prints one "SSPQ-CHECK ok|FAILED: ..." line per check, saves a screenshot of the main
window to $SSPQ_SCREENSHOT when that is set, and exits with 0 only if every check passed.
os._exit ends the session: closing FreeCAD's main window under Xvfb can hang.
"""

import os
import sys
import tempfile
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

EXPECTED_FACES = (3000, 5000)  # SSPQ_SampleShell's default dome has about 4000 faces
failures = []


def check(condition, what):
    print(f"SSPQ-CHECK {'ok' if condition else 'FAILED'}: {what}")
    if not condition:
        failures.append(what)


def answer_next_dialog(respond, attempts=100):
    """Call respond(dialog) on the next modal dialog once it is shown; respond must close it."""
    def poll(remaining):
        dialog = QtGui.QApplication.activeModalWidget()
        if dialog is not None:
            respond(dialog)
        elif remaining:
            QtCore.QTimer.singleShot(50, lambda: poll(remaining - 1))
    QtCore.QTimer.singleShot(0, lambda: poll(attempts))


def report_text():
    """What the Report view shows; it receives messages through Qt events, so let them in."""
    FreeCADGui.updateGui()
    report = FreeCADGui.getMainWindow().findChild(QtGui.QDockWidget, "Report view")
    return report.findChild(QtGui.QTextEdit).toPlainText()


def meshes_of(doc):
    return [obj for obj in doc.Objects if obj.isDerivedFrom("Mesh::Feature")]


def save_screenshot(path, shown):
    """The main window as the X server shows it (QWidget.grab() leaves the 3D view blank),
    with only the object `shown` visible, seen from the front at an angle."""
    main_window = FreeCADGui.getMainWindow()
    main_window.findChild(QtGui.QDockWidget, "Report view").show()
    for obj in shown.Document.Objects:
        obj.ViewObject.Visibility = obj is shown
    view = FreeCADGui.ActiveDocument.ActiveView
    view.setAnimationEnabled(False)
    view.viewIsometric()
    FreeCADGui.updateGui()
    view.fitAll()
    FreeCADGui.updateGui()
    image = QtGui.QApplication.primaryScreen().grabWindow(main_window.winId())
    check(image.save(path), f"screenshot saved to {path}")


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
    check(actions == ["Sample shell", "Import mesh", "Curvature"],
          f"the SSPQ toolbar holds the three commands ({actions})")
    check(all(not a.icon().isNull() for a in toolbar.actions()) if toolbar else False,
          "every toolbar button has its icon")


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
    from sspq_workbench.curvature import DEFAULT_METHOD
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


def session():
    check_registration()
    doc = FreeCAD.newDocument("SSPQSession")
    dome = check_commands_with_defaults(doc)
    # The mesh files go to the session's HOME, a fresh folder that the runner removes.
    check_commands_through_dialogs(doc, tempfile.mkdtemp(dir=os.path.expanduser("~")))
    if dome is not None and os.environ.get("SSPQ_SCREENSHOT"):
        save_screenshot(os.environ["SSPQ_SCREENSHOT"], dome)


try:
    session()
except Exception:
    traceback.print_exc()
    failures.append("the session raised an exception")
print(f"SSPQ-RESULT: {len(failures)} failed check(s)")
sys.stdout.flush()
sys.stderr.flush()
os._exit(1 if failures else 0)
