"""Task panels of the SSPQ workbench (FreeCAD's Tasks tab), built from Qt Designer files in
resources/ui/ with FreeCADGui.PySideUic.loadUi.

Each panel makes a stage's parametric object from its input, or edits an existing one
(double-click on it):
- FieldTaskPanel: the conjugate field of a mesh (field mode, free-face threshold eps,
  smoothing strength = alignment, curvature method; field_object.make_field);
- RemeshTaskPanel: the PQ mesh of a mesh (panel size h, with a live estimate of the panel
  count, shell area / h^2; field mode; eps; smoothing strength = alignment; reference
  surface, smooth or facets; remesh_object.make_remesh);
- PanelsTaskPanel: the glass panels of a PQ mesh (thickness, joint gap, planarity
  tolerance, split distance (0: the span / 500), boundary cut; the stock sheet of the cut
  sheets: width, height, margin, kerf, mirrored panels allowed; panel_object.make_panels). The joint gap, boundary
  cut and sheet start from the preferences page (sspq_workbench.freecad.preferences).
Lengths are shown and stored in mm, FreeCAD's internal unit.

The panel opens an undo transaction when it is shown; OK runs the stage with FreeCAD's
progress bar and commits it, Cancel aborts it, so the document is left exactly as it was.
Errors and cancellation are one line in the Report view. StagePanel owns the transaction,
the progress bar and the error reporting; ParametricStagePanel adds the new-or-edit logic,
and a stage's class only names its widgets, its object's properties and its functions.
"""

import os

import FreeCAD
import FreeCADGui

from sspq_workbench.curvature.curvature import METHODS as CURVATURE_METHODS
from sspq_workbench.field.conjugate_field import MODES
from sspq_workbench.freecad import field_object, panel_object, preferences, remesh_object
from sspq_workbench.gui.progress import FreeCADProgress
from sspq_workbench.gui.transactions import ANTICIPATED, abort, report_error
from sspq_workbench.mesh.reference_surface import SURFACES
from sspq_workbench.resource_dir import RESOURCE_DIR

UI_DIR = os.path.join(RESOURCE_DIR, "ui")


def ui_path(name):
    return os.path.join(UI_DIR, name)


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

        buttons = QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel
        try:
            return int(buttons)
        except TypeError:  # PySide6 (FreeCAD 1.x on Qt6): flags are enums, not ints
            return buttons.value

    def accept(self):
        progress = FreeCADProgress(f"SSPQ {self.title.lower()}")
        try:
            self.result = self.run(self.parameters(), progress)
        except ANTICIPATED as exc:
            self._abort()
            self.error = report_error(self.title, exc)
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
            abort(self.doc)

    # Subclasses provide these.
    def parameters(self):
        raise NotImplementedError

    def run(self, parameters, progress):
        raise NotImplementedError


def _value(prop):
    """A property's value as a widget shows it: lengths (Quantity) in mm."""
    return getattr(prop, "Value", prop)


class ParametricStagePanel(StagePanel):
    """A stage panel for a new object made from `input_obj`, or for the existing object
    `edited_obj`. A subclass gives:
      properties  {parameter: (widget name, property of the object)}, in order
      choices     {widget name: list of texts} for its combo boxes
      defaults()  {parameter: value} for a new object
      make(parameters, progress)  the new object (the stage's make_* factory)
      update(obj, progress)       recompute the edited object from its properties
      summary(obj)                (static) one line for the Report view
      describe(source, edited)    the panel's first line, naming its input
      is_dependent(obj)           objects made from the edited one, rebuilt after it
    """

    properties = {}
    choices = {}

    def __init__(self, input_obj=None, edited_obj=None):
        if (input_obj is None) == (edited_obj is None):
            raise ValueError(f"{self.title}: give either the input object or the object to edit")
        self.input_obj = input_obj
        self.edited_obj = edited_obj
        super().__init__((input_obj or edited_obj).Document)
        self.form.setWindowTitle(self.window_title)
        for name, texts in self.choices.items():
            getattr(self.form, name).addItems(list(texts))
        if edited_obj is None:
            values = self.defaults()
        else:
            values = {key: _value(getattr(edited_obj, prop))
                      for key, (_widget, prop) in self.properties.items()}
        for key, (widget, _prop) in self.properties.items():
            box = getattr(self.form, widget)
            if hasattr(box, "findText"):
                box.setCurrentIndex(max(0, box.findText(str(values[key]))))
            elif hasattr(box, "setChecked"):
                box.setChecked(bool(values[key]))
            else:
                box.setValue(float(values[key]))
        self.form.sourceLabel.setText(self.describe())

    def parameters(self):
        values = {}
        for key, (widget, _prop) in self.properties.items():
            box = getattr(self.form, widget)
            if hasattr(box, "currentText"):
                values[key] = box.currentText()
            elif hasattr(box, "isChecked"):
                values[key] = bool(box.isChecked())
            else:
                values[key] = box.value()
        return values

    def run(self, parameters, progress):
        if self.edited_obj is None:
            obj = self.make(parameters, progress)
            show_result(obj, self.input_obj)
        else:
            obj = self.edited_obj
            for key, (_widget, prop) in self.properties.items():
                setattr(obj, prop, parameters[key])
            self.update(obj, progress)
            obj.purgeTouched()   # recomputed above: rebuild only what was made from it
            for dependent in obj.InList:
                if self.is_dependent(dependent):
                    dependent.touch()
            self.doc.recompute()
        FreeCAD.Console.PrintMessage(f"{self.title}: {self.summary(obj)}\n")
        return obj

    def is_dependent(self, obj):
        return False


class FieldTaskPanel(ParametricStagePanel):
    """Parameters of a new Field of a mesh, or of an existing Field."""

    ui_name = "field_task_panel.ui"
    title = "Field"
    window_title = "SSPQ conjugate field"
    properties = {"mode": ("modeBox", "Mode"), "eps": ("epsBox", "Eps"),
                  "alignment": ("alignmentBox", "Alignment"),
                  "curvature_method": ("curvatureBox", "CurvatureMethod")}
    choices = {"modeBox": MODES, "curvatureBox": CURVATURE_METHODS}

    def defaults(self):
        return {"mode": field_object.DEFAULT_MODE, "eps": field_object.DEFAULT_EPS,
                "alignment": field_object.DEFAULT_ALIGNMENT,
                "curvature_method": field_object.DEFAULT_CURVATURE_METHOD}

    def describe(self):
        source = self.input_obj if self.edited_obj is None else self.edited_obj.Source
        faces = source.Mesh.CountFacets if source is not None else 0
        what = "new field of" if self.edited_obj is None else f"{self.edited_obj.Label}, on"
        return f"Mesh: {what} {getattr(source, 'Label', '(none)')} ({faces} faces)"

    def make(self, parameters, progress):
        return field_object.make_field(self.doc, self.input_obj, progress=progress,
                                       **parameters)

    def update(self, obj, progress):
        field_object.update_field(obj, progress)

    @staticmethod
    def summary(obj):
        return obj.Summary

    def is_dependent(self, obj):
        return obj in field_object.faces_of(self.edited_obj)


class RemeshTaskPanel(ParametricStagePanel):
    """Parameters of a new PQ mesh of a shell, or of an existing remesh object; the
    estimate of the panel count follows the panel size as it is typed."""

    ui_name = "remesh_task_panel.ui"
    title = "PQ remesh"
    window_title = "SSPQ PQ remesh"
    properties = {"panel_size": ("panelSizeBox", "PanelSize"), "field": ("fieldBox", "Field"),
                  "eps": ("epsBox", "Eps"), "alignment": ("alignmentBox", "Alignment"),
                  "surface": ("surfaceBox", "Surface")}
    choices = {"fieldBox": MODES, "surfaceBox": SURFACES}

    def __init__(self, input_obj=None, edited_obj=None):
        shell = input_obj if edited_obj is None else edited_obj.Source
        self.area = remesh_object.shell_area(shell) if shell is not None else 0.0
        super().__init__(input_obj, edited_obj)
        self.form.panelSizeBox.valueChanged.connect(self.show_estimate)
        self.show_estimate(self.form.panelSizeBox.value())

    def show_estimate(self, panel_size):
        count = remesh_object.estimated_panel_count(self.area, panel_size) if panel_size else 0
        self.form.estimateLabel.setText(f"about {count:.0f}")

    def defaults(self):
        return {"panel_size": remesh_object.default_panel_size(self.area),
                "field": remesh_object.DEFAULT_FIELD, "eps": remesh_object.DEFAULT_EPS,
                "alignment": remesh_object.DEFAULT_ALIGNMENT, "surface": SURFACES[0]}

    def describe(self):
        shell = self.input_obj if self.edited_obj is None else self.edited_obj.Source
        what = "new PQ mesh of" if self.edited_obj is None else f"{self.edited_obj.Label}, of"
        return (f"Shell: {what} {getattr(shell, 'Label', '(none)')} "
                f"({self.area / 1e6:.1f} m\u00b2)")

    def make(self, parameters, progress):
        return remesh_object.make_remesh(self.doc, self.input_obj, progress=progress,
                                         **parameters)

    def update(self, obj, progress):
        remesh_object.update_remesh(obj, progress)

    @staticmethod
    def summary(obj):
        return obj.Status

    def is_dependent(self, obj):
        return panel_object.is_panels(obj)


class PanelsTaskPanel(ParametricStagePanel):
    """Glass parameters of new panels of a remesh object, or of an existing panel object."""

    ui_name = "panels_task_panel.ui"
    title = "Build panels"
    window_title = "SSPQ glass panels"
    properties = {"thickness": ("thicknessBox", "Thickness"), "gap": ("gapBox", "JointGap"),
                  "tolerance": ("toleranceBox", "Tolerance"),
                  "split_distance": ("splitDistanceBox", "SplitDistance"),
                  "boundary_cut": ("boundaryCutBox", "BoundaryCut"),
                  "sheet_width": ("sheetWidthBox", "SheetWidth"),
                  "sheet_height": ("sheetHeightBox", "SheetHeight"),
                  "sheet_margin": ("sheetMarginBox", "SheetMargin"),
                  "kerf": ("kerfBox", "Kerf"), "mirror": ("mirrorBox", "MirrorPanels")}
    choices = {"boundaryCutBox": panel_object.BOUNDARY_CUTS}

    def defaults(self):
        return {"thickness": panel_object.DEFAULT_THICKNESS,
                "tolerance": panel_object.DEFAULT_TOLERANCE, "split_distance": 0.0,
                **preferences.panel_defaults()}  # gap, boundary cut, sheet

    def describe(self):
        source = self.input_obj if self.edited_obj is None else self.edited_obj.Source
        panels = max(len(getattr(source, "FaceStart", [])) - 1, 0)
        what = "new panels of" if self.edited_obj is None else f"{self.edited_obj.Label}, of"
        return f"PQ mesh: {what} {getattr(source, 'Label', '(none)')} ({panels} panels)"

    def make(self, parameters, progress):
        return build_panels(self.doc, self.input_obj, progress, **parameters)

    def update(self, obj, progress):
        panel_object.rebuild_panels(obj, progress)

    @staticmethod
    def summary(obj):
        return panels_summary(obj)


def build_panels(doc, remesh_obj, progress, **parameters):
    """panel_object.make_panels with FreeCAD's progress bar shown while it runs."""
    with progress.run(["panels"]):
        progress.stage("panels")
        return panel_object.make_panels(doc, remesh_obj, **parameters)


def panels_summary(obj):
    """One line: how many panels, how flat, against which tolerance."""
    deviation = list(obj.Deviation)
    tolerance = obj.Tolerance.Value
    within = sum(d <= tolerance for d in deviation)
    return (f"{obj.Label}: {len(deviation)} panels, {within} within the tolerance of "
            f"{tolerance:g} mm, largest deviation {max(deviation, default=0.0):.3g} mm; "
            f"{obj.Status}")


def show_result(obj, input_obj):
    """The new object `obj` replaces its input on screen, and the view fits it."""
    input_obj.ViewObject.Visibility = False
    obj.ViewObject.Visibility = True
    FreeCADGui.SendMsgToActiveView("ViewFit")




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
    return show(lambda: FieldTaskPanel(edited_obj=field_obj)) is not None


def edit_stage(obj):
    """Open the task panel of the Field, remesh or panel object `obj` on it; True when it
    opened."""
    if field_object.is_field(obj):
        return edit_field(obj)
    if remesh_object.is_remesh(obj):
        return show(lambda: RemeshTaskPanel(edited_obj=obj)) is not None
    if panel_object.is_panels(obj):
        return show(lambda: PanelsTaskPanel(edited_obj=obj)) is not None
    return False
