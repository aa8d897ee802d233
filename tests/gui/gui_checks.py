"""What the FreeCAD GUI sessions of tests/gui share (imported by the session scripts, which
FreeCAD runs; not collected by pytest): checks that print "SSPQ-CHECK ok|FAILED: ...", the
Report view's text, waiting on the event loop, the Tasks tab's buttons, screenshots, and
the end of a session ("SSPQ-RESULT: N failed", then os._exit: closing FreeCAD's main window
under Xvfb can hang)."""

import os
import sys
import time
import traceback

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

failures = []


def check(condition, what):
    print(f"SSPQ-CHECK {'ok' if condition else 'FAILED'}: {what}")
    if not condition:
        failures.append(what)


def report_text():
    """What the Report view shows; it receives messages through Qt events, so let them in."""
    FreeCADGui.updateGui()
    report = FreeCADGui.getMainWindow().findChild(QtGui.QDockWidget, "Report view")
    return report.findChild(QtGui.QTextEdit).toPlainText()


def report_lines(containing):
    return [line for line in report_text().splitlines() if containing in line]


def wait_ms(ms):
    loop = QtCore.QEventLoop()
    QtCore.QTimer.singleShot(ms, loop.quit)
    loop.exec_()


def answer_next_dialog(respond, seconds=5.0):
    """Call respond(dialog) on the next modal dialog shown within `seconds` (wall clock);
    respond must close it. The deadline is in time, not in polls: polls run only while
    events are processed, so under load a count of polls could outlive its check and answer
    a later check's dialog."""
    deadline = time.monotonic() + seconds

    def poll():
        if time.monotonic() > deadline:
            return
        dialog = QtGui.QApplication.activeModalWidget()
        if dialog is not None:
            respond(dialog)
        else:
            QtCore.QTimer.singleShot(50, poll)
    QtCore.QTimer.singleShot(0, poll)


def task_button(which):
    """The visible OK or Cancel button of the Tasks tab."""
    FreeCADGui.updateGui()
    for box in FreeCADGui.getMainWindow().findChildren(QtGui.QDialogButtonBox):
        button = box.button(which)
        if button is not None and button.isVisible():
            return button
    return None


def click_task_button(which):
    """Click the Tasks tab's OK or Cancel; False when there is none."""
    button = task_button(which)
    name = "OK" if which == QtGui.QDialogButtonBox.Ok else "Cancel"
    check(button is not None, f"the task panel has its {name} button")
    if button is None:
        return False
    button.click()
    FreeCADGui.updateGui()
    return True


def grab_main_window(path):
    """The main window as the X server shows it (QWidget.grab() leaves the 3D view blank)."""
    FreeCADGui.updateGui()
    image = QtGui.QApplication.primaryScreen().grabWindow(FreeCADGui.getMainWindow().winId())
    check(image.save(path), f"screenshot saved to {path}")


def show_only(doc, shown):
    """Only the objects `shown` visible, seen isometric and fitted."""
    for obj in doc.Objects:
        if obj.ViewObject is not None:
            obj.ViewObject.Visibility = obj in shown
    view = FreeCADGui.ActiveDocument.ActiveView
    view.setAnimationEnabled(False)
    view.viewIsometric()
    FreeCADGui.updateGui()
    view.fitAll()
    FreeCADGui.updateGui()


def grab_with_selected(path, shown):
    """The main window as the X server shows it (QWidget.grab() leaves the 3D view blank),
    with only the object `shown` visible, seen from the front at an angle."""
    main_window = FreeCADGui.getMainWindow()
    main_window.findChild(QtGui.QDockWidget, "Report view").show()
    show_only(shown.Document, [shown])
    # Selected, so that every command's button is enabled; not selectable in the 3D view, so
    # that it is drawn in its own colours rather than the selection's.
    selectable = shown.ViewObject.Selectable
    shown.ViewObject.Selectable = False
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(shown)
    wait_ms(800)   # FreeCAD updates the toolbar buttons' state from a timer
    image = QtGui.QApplication.primaryScreen().grabWindow(main_window.winId())
    check(image.save(path), f"screenshot saved to {path}")
    FreeCADGui.Selection.clearSelection()
    shown.ViewObject.Selectable = selectable


class AbortedProgressBar:
    """FreeCAD's progress bar after the user aborted it: its next() raises."""

    def start(self, text, steps):
        pass

    def next(self):
        raise RuntimeError("abort progress indicator")

    def stop(self):
        pass


def run_with_aborted_progress_bar(command):
    """Run the command `command` while the user aborts every progress bar it shows."""
    real = FreeCAD.Base.ProgressIndicator
    FreeCAD.Base.ProgressIndicator = AbortedProgressBar
    try:
        FreeCADGui.runCommand(command)
    finally:
        FreeCAD.Base.ProgressIndicator = real


def run_session(session):
    """Run session(), count the failed checks, end the process."""
    try:
        session()
    except Exception:
        traceback.print_exc()
        failures.append("the session raised an exception")
    print(f"SSPQ-RESULT: {len(failures)} failed check(s)")
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(1 if failures else 0)
