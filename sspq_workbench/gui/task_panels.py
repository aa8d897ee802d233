"""Task panels of the SSPQ workbench (FreeCAD's Tasks tab), built from Qt Designer files in
resources/ui/ with FreeCADGui.PySideUic.loadUi.

FieldTaskPanel asks for the conjugate field's parameters (field mode, free-face threshold
eps, smoothing strength = alignment, curvature method), for a new Field of a mesh or to
edit an existing Field (double-click on it). The panel opens an undo transaction when it
is shown; OK runs the stage with FreeCAD's progress bar and commits it, Cancel aborts it, so
the document is left exactly as it was. Errors and cancellation are one line in the
Report view.

Design note for the stages that follow (remesh, panels). Each stage gets its own .ui file
and its own panel class built on StagePanel below: StagePanel owns the transaction, the
progress bar and the error reporting, and a subclass only provides `ui_name`, `title`,
`read_defaults()`, `parameters()` (a dict read from the widgets) and `run(parameters,
progress)`. Planned widgets of the remesh/panel panel: panel size h (a QuantitySpinBox or
QDoubleSpinBox with the document's length unit), and next to it a label with the live
estimate of the panel count, surface area / h^2, updated from the spin box's valueChanged
signal (the area is the source mesh's `Mesh.Area`, known when the panel opens); glass
thickness, joint gap and planarity tolerance (lengths, same unit handling); and the unit
shown (FreeCAD stores millimetres; FreeCAD.Units.Quantity formats them in the user's
unit schema). Those widgets belong in that stage's own .ui file, added with its parameters,
not in this one.
"""

import os

import FreeCAD
import FreeCADGui

import sspq_workbench
from sspq_workbench import field_object
from sspq_workbench.conjugate_field import MODES
from sspq_workbench.curvature import METHODS as CURVATURE_METHODS
from sspq_workbench.errors import Cancelled, SSPQError
from sspq_workbench.gui.progress import FreeCADProgress

UI_DIR = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(sspq_workbench.__file__))),
    "resources", "ui")


def ui_path(name):
    return os.path.join(UI_DIR, name)


def one_line(exc):
    return " ".join(str(exc).split())


class StagePanel:
    """A task panel that runs one pipeline stage inside one undo transaction."""

    ui_name = None
    title = None

    def __init__(self, doc):
        self.doc = doc
        self.form = FreeCADGui.PySideUic.loadUi(ui_path(self.ui_name))
        self.result = None      # what run() returned, after OK
        self.error = None       # the one-line message, after a failure
        doc.openTransaction(self.title)
        self._open = True

    def getStandardButtons(self):
        from PySide import QtGui

        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        progress = FreeCADProgress(f"SSPQ {self.title.lower()}")
        try:
            self.result = self.run(self.parameters(), progress)
        except (SSPQError, ValueError) as exc:
            self._abort()
            self.error = f"{self.title}: {one_line(exc)}"
            if isinstance(exc, Cancelled):
                FreeCAD.Console.PrintWarning(self.error + "\n")
            else:
                FreeCAD.Console.PrintError(self.error + "\n")
        except BaseException:
            self._abort()
            raise
        else:
            self._close_transaction(commit=True)
        FreeCADGui.Control.closeDialog()
        return True

    def reject(self):
        self._abort()
        FreeCADGui.Control.closeDialog()
        return True

    def _abort(self):
        self._close_transaction(commit=False)

    def _close_transaction(self, commit):
        if not self._open:
            return
        self._open = False
        if commit:
            self.doc.commitTransaction()
        else:
            self.doc.abortTransaction()
            self.doc.recompute()

    # Subclasses provide these.
    def parameters(self):
        raise NotImplementedError

    def run(self, parameters, progress):
        raise NotImplementedError


class FieldTaskPanel(StagePanel):
    """Parameters of a new Field of `mesh_obj`, or of the existing Field `field_obj`."""

    ui_name = "field_task_panel.ui"
    title = "Field"

    def __init__(self, mesh_obj=None, field_obj=None):
        if (mesh_obj is None) == (field_obj is None):
            raise ValueError("give either a mesh object or a Field object")
        self.mesh_obj = mesh_obj
        self.field_obj = field_obj
        source = mesh_obj if field_obj is None else field_obj.Source
        super().__init__((mesh_obj or field_obj).Document)
        form = self.form
        form.setWindowTitle("SSPQ conjugate field")
        form.modeBox.addItems(list(MODES))
        form.curvatureBox.addItems(list(CURVATURE_METHODS))
        if field_obj is not None:
            values = (str(field_obj.Mode), float(field_obj.Eps), float(field_obj.Alignment),
                      str(field_obj.CurvatureMethod))
        else:
            values = (field_object.DEFAULT_MODE, field_object.DEFAULT_EPS,
                      field_object.DEFAULT_ALIGNMENT, field_object.DEFAULT_CURVATURE_METHOD)
        mode, eps, alignment, method = values
        form.modeBox.setCurrentIndex(max(0, form.modeBox.findText(mode)))
        form.epsBox.setValue(eps)
        form.alignmentBox.setValue(alignment)
        form.curvatureBox.setCurrentIndex(max(0, form.curvatureBox.findText(method)))
        faces = source.Mesh.CountFacets if source is not None else 0
        what = "new field of" if field_obj is None else f"{field_obj.Label}, on"
        form.sourceLabel.setText(
            f"Mesh: {what} {source.Label if source is not None else '(none)'} "
            f"({faces} faces)")

    def parameters(self):
        form = self.form
        return {"mode": form.modeBox.currentText(), "eps": form.epsBox.value(),
                "alignment": form.alignmentBox.value(),
                "curvature_method": form.curvatureBox.currentText()}

    def run(self, parameters, progress):
        if self.field_obj is None:
            obj = field_object.make_field(self.doc, self.mesh_obj, progress=progress,
                                          **parameters)
            self.mesh_obj.ViewObject.Visibility = False
        else:
            obj = self.field_obj
            obj.Mode = parameters["mode"]
            obj.Eps = parameters["eps"]
            obj.Alignment = parameters["alignment"]
            obj.CurvatureMethod = parameters["curvature_method"]
            field_object.update_field(obj, progress)
            obj.purgeTouched()
            for faces in field_object.faces_of(obj):
                faces.touch()
            self.doc.recompute()
        FreeCAD.Console.PrintMessage(f"Field: {obj.Summary}\n")
        return obj


# The panel shown last (tests and scripts answer it through this).
current_panel = None


def show(make_panel):
    """Show make_panel() in the Tasks tab and return it; None (and one line in the Report
    view) when another task panel is open, which has to be closed first: closing it from
    here would skip its own OK or Cancel."""
    global current_panel
    if FreeCADGui.Control.activeDialog():
        FreeCAD.Console.PrintError("SSPQ: another task panel is open; close it (OK or "
                                   "Cancel) first\n")
        return None
    current_panel = make_panel()
    FreeCADGui.Control.showDialog(current_panel)
    return current_panel


def edit_field(field_obj):
    """Open the field task panel on an existing Field object; True when it opened."""
    return show(lambda: FieldTaskPanel(field_obj=field_obj)) is not None
