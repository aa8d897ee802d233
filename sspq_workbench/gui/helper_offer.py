"""The workbench without a usable compiled helper: the offer to build it, and the commands
that need it disabled with the reason in their tooltip.

When the workbench is activated and the helper is missing, does not load, or was built for
another Python or NumPy (sspq_workbench.helper_status), a dialog says so in one sentence
and offers to build it. The build is `python -m sspq_workbench.helper_build` run by
FreeCAD's own interpreter in a QProcess: its output goes to the Report view, its progress
to a progress dialog (Cancel stops it), and its failure to a message that names the system
packages to install when CMake cannot find a library. Once declined, the offer is not made
again until FreeCAD restarts; the commands that need the helper stay disabled.
"""

import re

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from sspq_workbench import helper_build, helper_status

TITLE = "SSPQ: compiled helper"
BUILD_TEXT = "Build"
LATER_TEXT = "Not now"

_state = {"problem": None, "checked": False, "offered": False, "build": None}
_needing_helper = []   # names of the commands that need it


def problem():
    """The reason the helper cannot be used (one sentence), or None; checked once, and again
    after a build."""
    if not _state["checked"]:
        refresh()
    return _state["problem"]


def refresh():
    _state["problem"] = helper_status.problem()
    _state["checked"] = True
    for name in _needing_helper:
        _update_tooltip(name)


class NeedsHelper:
    """A command that needs the helper: inactive, with the reason in its tooltip, while the
    helper cannot be used; otherwise the command itself."""

    def __init__(self, name, command):
        self.name = name
        self.command = command
        _needing_helper.append(name)

    def GetResources(self):
        resources = dict(self.command.GetResources())
        resources["ToolTip"] = tooltip(resources["ToolTip"])
        return resources

    def IsActive(self):
        return problem() is None and self.command.IsActive()

    def Activated(self):
        if problem() is None:
            self.command.Activated()


DISABLED = "\n\nDisabled: "
# FreeCAD ends a command's tooltip with "<br><i>(SSPQ_Curvature)</i>": the reason goes before.
_REASON = re.compile(re.escape(DISABLED) + r".*?(?=<br><i>|$)", re.DOTALL)


def tooltip(text):
    """`text` with the reason the helper cannot be used, if any, in place of an earlier one."""
    text = _REASON.sub("", text)
    reason = problem()
    if reason is None:
        return text
    head, italic, tail = text.partition("<br><i>")
    return f"{head}{DISABLED}{reason}{italic}{tail}"


def _update_tooltip(name):
    """Sets the tooltip of the command's toolbar and menu actions (made from GetResources
    when the workbench was first activated) to the helper's current state."""
    command = FreeCADGui.Command.get(name) if hasattr(FreeCADGui, "Command") else None
    if command is None:
        return
    for action in command.getAction():
        action.setToolTip(tooltip(action.toolTip()))


def offer_once():
    """Called when the workbench is activated: shows the offer (after the activation has
    drawn the toolbar) when the helper cannot be used and it was not declined already."""
    if _state["offered"] or problem() is None:
        return
    _state["offered"] = True
    QtCore.QTimer.singleShot(0, ask)


def ask():
    reason = problem()
    if reason is None:
        return
    box = QtGui.QMessageBox(FreeCADGui.getMainWindow())
    box.setIcon(QtGui.QMessageBox.Warning)
    box.setWindowTitle(TITLE)
    box.setText(reason)
    box.setInformativeText(
        "Build it now? pip compiles it with FreeCAD's Python (a few minutes; it needs a C++ "
        "compiler and the libraries Eigen, CGAL, OpenMesh and SuiteSparse, and fetches "
        "pybind11 from PyPI). Until then Sample shell and Check self-support work; the "
        "other SSPQ commands are disabled.")
    build = box.addButton(BUILD_TEXT, QtGui.QMessageBox.AcceptRole)
    box.addButton(LATER_TEXT, QtGui.QMessageBox.RejectRole)
    box.setDefaultButton(build)
    (getattr(box, "exec", None) or box.exec_)()   # exec_ is deprecated in PySide6
    if box.clickedButton() is build:
        start_build()
    else:
        FreeCAD.Console.PrintWarning(
            f"SSPQ: {reason} The commands that need it are disabled. {helper_status.HOW_TO_BUILD}\n")


def start_build():
    """Starts the build (one at a time); returns the HelperBuild."""
    if _state["build"] is None or not _state["build"].running():
        _state["build"] = HelperBuild()
        _state["build"].start()
    return _state["build"]


class HelperBuild(QtCore.QObject):
    """One run of the helper's build in a QProcess, with its progress dialog."""

    def __init__(self):
        super().__init__()
        self.process = None
        self.pending = ""
        self.output = []
        self.outcome = None   # "built", "restart", "failed", "cancelled" once finished
        self.message = None
        self.dialog = None

    def running(self):
        return self.process is not None and self.outcome is None

    def start(self):
        try:
            helper_build.check_checkout()
            python = helper_build.interpreter()
        except helper_build.HelperBuildError as exc:
            self._finish("failed", str(exc))
            return
        FreeCAD.Console.PrintMessage(f"SSPQ: building the compiled helper with {python}\n")
        self.dialog = QtGui.QProgressDialog("Preparing the build (pip, CMake)...", "Cancel",
                                            0, 0, FreeCADGui.getMainWindow())
        self.dialog.setWindowTitle(TITLE)
        self.dialog.setMinimumDuration(0)
        self.dialog.canceled.connect(self.cancel)
        self.dialog.show()
        self.process = QtCore.QProcess(self)
        self.process.setProcessChannelMode(QtCore.QProcess.MergedChannels)
        self.process.setWorkingDirectory(helper_build.CHECKOUT_DIR)
        self.process.readyReadStandardOutput.connect(self._read)
        self.process.finished.connect(self._finished)
        self.process.errorOccurred.connect(self._error)
        self.process.start(python, ["-m", "sspq_workbench.helper_build"])

    def cancel(self):
        if self.running():
            self.process.kill()
            self._finish("cancelled", "The build of SSPQ's compiled helper was cancelled.")

    def _read(self):
        text = self.pending + bytes(self.process.readAllStandardOutput()).decode(
            "utf-8", "replace")
        lines = text.split("\n")
        self.pending = lines.pop()
        for line in lines:
            self._line(line.rstrip("\r"))

    def _line(self, line):
        self.output.append(line)
        FreeCAD.Console.PrintMessage(f"{line}\n")
        fraction = helper_build.progress_of(line)
        if fraction is not None and self.dialog is not None:
            if self.dialog.maximum() == 0:
                self.dialog.setRange(0, 100)
            self.dialog.setValue(int(100 * fraction))
            self.dialog.setLabelText(f"Compiling the helper: {line.split(']')[0].strip('[ ')}")

    def _error(self, error):
        if error == QtCore.QProcess.FailedToStart and self.outcome is None:
            self._finish("failed", f"The helper build could not start "
                                   f"({self.process.errorString()}).")

    def _finished(self, code, _status=None):
        if self.outcome is not None:
            return
        if self.pending:
            self._line(self.pending)
            self.pending = ""
        if code != 0:
            errors = [line[len("error: "):] for line in self.output if line.startswith("error: ")]
            self._finish("failed", errors[-1] if errors else
                         helper_build.failure_message(code, "\n".join(self.output)))
            return
        refresh()
        if problem() is None:
            self._finish("built", "SSPQ's compiled helper is built: every SSPQ command can "
                                  "be used now.")
        else:
            self._finish("restart", f"The helper was built, but this FreeCAD session cannot "
                                    f"load it ({problem()}): restart FreeCAD.")

    def _finish(self, outcome, message):
        self.outcome, self.message = outcome, message
        if self.dialog is not None:
            self.dialog.canceled.disconnect(self.cancel)
            self.dialog.close()
        if outcome == "built":
            FreeCAD.Console.PrintMessage(f"SSPQ: {message}\n")
            QtGui.QMessageBox.information(FreeCADGui.getMainWindow(), TITLE, message)
        else:
            FreeCAD.Console.PrintError(f"SSPQ: {message}\n")
            QtGui.QMessageBox.warning(FreeCADGui.getMainWindow(), TITLE, message)
