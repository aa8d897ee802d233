"""A FreeCAD GUI session with the compiled helper hidden, as a user has it after the Addon
Manager's clone: activating the workbench offers to build the helper (declined here), the
commands that need it are disabled with the reason in their tooltip, Sample shell still
works, and a build that CMake cannot configure (CGAL hidden from it) ends
in a message naming the package to install. Run by test_workbench_gui.py through
tools/run_freecad_gui.sh (not collected by pytest)."""

import importlib.abc
import os
import sys
import tempfile

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_checks import (answer_next_dialog, check, report_lines, report_text,  # noqa: E402
                        run_session, wait_ms)

HELPER = "sspq_workbench._sspq"
NEEDS_HELPER = ("SSPQ_ImportMesh", "SSPQ_Curvature", "SSPQ_Field", "SSPQ_CheckSelfSupport",
                "SSPQ_Remesh", "SSPQ_Panels", "SSPQ_PlanarityReport", "SSPQ_Export")


class HideHelper(importlib.abc.MetaPathFinder):
    """Makes `import sspq_workbench._sspq` fail as it does when the helper is not built."""

    def find_spec(self, name, path, target=None):
        if name == HELPER:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None


def click(dialog, text, seen):
    """Note the message box's texts in `seen`, then press its button labelled `text`."""
    seen.update(text=dialog.text(), informative=dialog.informativeText(),
                buttons=[button.text() for button in dialog.buttons()])
    for button in dialog.buttons():
        if button.text() == text:
            button.click()
            return
    dialog.reject()


def wait_for(condition, seconds):
    for _ in range(int(seconds * 10)):
        if condition():
            return True
        wait_ms(100)
    return condition()


def tooltip_of(name):
    actions = FreeCADGui.Command.get(name).getAction()
    return actions[0].toolTip() if actions else ""


def check_offer():
    from sspq_workbench.gui import helper_offer

    seen = {}
    answer_next_dialog(lambda dialog: click(dialog, helper_offer.LATER_TEXT, seen))
    FreeCADGui.activateWorkbench("SSPQWorkbench")
    check(FreeCADGui.activeWorkbench().name() == "SSPQWorkbench",
          "the workbench activates without the helper")
    wait_for(lambda: seen, 5)
    python = "%d.%d" % sys.version_info[:2]
    text = seen.get("text", "")
    check(text == f"The compiled helper of SSPQ is not built (Python {python}).",
          f"a dialog says in one sentence that the helper is missing ({text!r})")
    check(seen.get("buttons") == [helper_offer.BUILD_TEXT, helper_offer.LATER_TEXT],
          f"and offers to build it ({seen.get('buttons')})")
    lines = report_lines("SSPQ: The compiled helper of SSPQ is not built")
    check(len(lines) == 1 and "disabled" in lines[0],
          f"declined, the Report view says the commands that need it are disabled ({lines})")

    seen.clear()
    answer_next_dialog(lambda dialog: click(dialog, helper_offer.LATER_TEXT, seen), seconds=0.7)
    FreeCADGui.activateWorkbench("StartWorkbench")
    FreeCADGui.activateWorkbench("SSPQWorkbench")
    wait_ms(700)
    check(not seen, "the offer is not made again in the same session")


def check_commands():
    from sspq_workbench.gui import commands

    commands.ask_for_options = False
    doc = FreeCAD.newDocument("NoHelper")
    FreeCADGui.runCommand("SSPQ_SampleShell")
    meshes = [obj for obj in doc.Objects if obj.isDerivedFrom("Mesh::Feature")]
    check(len(meshes) == 1 and meshes[0].Mesh.CountFacets > 1000,
          f"Sample shell works without the helper ({[m.Mesh.CountFacets for m in meshes]})")
    if not meshes:
        return
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(meshes[0])
    FreeCADGui.updateGui()
    inactive = [name for name in NEEDS_HELPER if not FreeCADGui.isCommandActive(name)]
    check(inactive == list(NEEDS_HELPER),
          f"with a mesh selected, the commands that need the helper are disabled ({inactive})")
    tips = [tooltip_of(name) for name in NEEDS_HELPER]
    check(all("Disabled: The compiled helper of SSPQ is not built" in tip for tip in tips),
          f"their tooltips say why ({tips[1]!r})")
    FreeCADGui.Selection.clearSelection()


def check_failed_build():
    """Build, with CGAL hidden from CMake: the output goes to the Report view, and the
    message names the Debian package to install."""
    from sspq_workbench.gui import helper_offer

    # The build folder of this run is the session's own: a configure that failed must not
    # leave its cache in the checkout's build folder.
    os.environ["SKBUILD_BUILD_DIR"] = tempfile.mkdtemp(dir=os.path.expanduser("~"))
    os.environ["CMAKE_ARGS"] = "-DCMAKE_DISABLE_FIND_PACKAGE_CGAL=TRUE"
    seen, result = {}, {}
    answer_next_dialog(lambda dialog: click(dialog, helper_offer.BUILD_TEXT, seen))
    helper_offer.ask()
    check(seen.get("buttons", [None])[0] == helper_offer.BUILD_TEXT, "the offer is made again "
          "on request, and Build is pressed")
    build = helper_offer._state["build"]
    check(build is not None and build.dialog is not None and build.dialog.isVisible(),
          "the build shows a progress dialog")

    def answer_result():   # the result's message box is modal: answered from a timer
        dialog = QtGui.QApplication.activeModalWidget()
        if isinstance(dialog, QtGui.QMessageBox) and not result:
            result["text"] = dialog.text()
            dialog.accept()

    poll = QtCore.QTimer()
    poll.timeout.connect(answer_result)
    poll.start(100)
    finished = wait_for(lambda: bool(result), 300)
    poll.stop()
    check(finished and build.outcome == "failed", f"the build ends as failed ({build.outcome})")
    message = result.get("text", "")
    check("CGAL" in message and "libcgal-dev" in message,
          f"its message names the missing library and the package to install ({message!r})")
    check(len(report_lines("SSPQ is missing: CGAL")) >= 1,
          "the build's output (CMake's lines) is in the Report view")
    check(not build.dialog.isVisible(), "the progress dialog is closed")
    check(not FreeCADGui.isCommandActive("SSPQ_Curvature"),
          "the commands that need the helper stay disabled")


def session():
    sys.meta_path.insert(0, HideHelper())
    check(HELPER not in sys.modules, "the helper was not loaded before the session")
    check_offer()
    check_commands()
    check_failed_build()
    check("Traceback" not in report_text(), "the Report view shows no Python trace-back")


run_session(session)
