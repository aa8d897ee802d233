"""The SSPQ workbench's commands, registered with FreeCADGui on import.

Each command asks for its options (a dialog, a task panel, or a folder), then calls a
non-GUI factory (sspq_workbench.freecad.document, field_object, self_support_display,
remesh_object, panel_object) inside one undo transaction (gui.transactions). Errors that
SSPQ anticipates (SSPQError: invalid meshes, unreadable files, a missing helper, a failed
parameterisation, Cancelled; ValueError: a bad parameter) go to the Report view as one line
and undo the partial changes. Long stages show FreeCAD's progress bar (gui.progress).

The pipeline: SSPQ_Remesh (a mesh -> a parametric PQ mesh), SSPQ_Panels (the PQ mesh ->
glass panels coloured by planarity deviation), SSPQ_PlanarityReport (report.json/.csv/.html
in a folder and a spreadsheet) and SSPQ_Export (panels.step, cutsheets.dxf/.svg).
"""

import warnings

import FreeCAD
import FreeCADGui

from sspq_workbench import CURVATURE_METHODS, sample_names
from sspq_workbench.freecad import document
from sspq_workbench.gui import dialogs, helper_offer
from sspq_workbench.gui import progress as gui_progress
from sspq_workbench.gui.resources import icon_path
from sspq_workbench.gui.transactions import run_in_transaction

# False: commands open no dialog and use their defaults (SSPQ_ImportMesh, which has none,
# still asks for its file). GUI tests and scripted sessions set it, so that
# FreeCADGui.runCommand never waits for a person.
ask_for_options = True
# A folder: SSPQ_PlanarityReport and SSPQ_Export write there without asking for one
# (GUI tests and scripted sessions set it).
output_folder = None


def _target_document():
    return FreeCAD.ActiveDocument or FreeCAD.newDocument()


def _show_new_object():
    FreeCADGui.SendMsgToActiveView("ViewFit")


def _is_mesh(obj):
    return obj.isDerivedFrom("Mesh::Feature")


def _selected_meshes():
    return [obj for obj in FreeCADGui.Selection.getSelection() if _is_mesh(obj)]


def _single_selected(is_kind):
    """The one selected object for which is_kind(obj) holds, or None."""
    chosen = [obj for obj in FreeCADGui.Selection.getSelection() if is_kind(obj)]
    return chosen[0] if len(chosen) == 1 else None


def _run_stage(title, input_obj, action, summary):
    """One pipeline stage on `input_obj` as one undo step: action(progress) with FreeCAD's
    progress bar; then the input is hidden and summary(result) goes to the Report view.
    Returns the result, or None after an error (reported in one line)."""
    progress = gui_progress.FreeCADProgress(f"SSPQ {title.lower()}")
    result = run_in_transaction(input_obj.Document, title, lambda: action(progress))
    if result is not None:
        input_obj.ViewObject.Visibility = False
        FreeCAD.Console.PrintMessage(f"{summary(result)}\n")
    return result


class SampleShellCommand:
    """Add one of the bundled sample shells as a mesh."""

    def GetResources(self):
        return {
            "Pixmap": icon_path("SSPQ_SampleShell.svg"),
            "MenuText": "Sample shell",
            "ToolTip": "Add one of SSPQ's self-supporting sample shells as a mesh object",
        }

    def IsActive(self):
        return True  # a new document is made when none is open

    def Activated(self):
        options = (document.DEFAULT_SAMPLE, document.DEFAULT_SAMPLE_FACES)
        if ask_for_options:
            options = dialogs.ask_sample_shell(sample_names(), *options)
            if options is None:
                return
        name, faces = options
        doc = _target_document()
        obj = run_in_transaction(doc, "Sample shell",
                                  lambda: document.make_sample_shell(doc, name, faces))
        if obj is not None:
            FreeCAD.Console.PrintMessage(
                f"Sample shell {name}: {obj.Mesh.CountFacets} faces, "
                f"{obj.Mesh.CountPoints} vertices\n")
            _show_new_object()


class ImportMeshCommand:
    """Import an OBJ, PLY, OFF or STL file as a mesh."""

    def GetResources(self):
        return {
            "Pixmap": icon_path("SSPQ_ImportMesh.svg"),
            "MenuText": "Import mesh",
            "ToolTip": "Import a triangle mesh (OBJ, PLY, OFF, STL) as a mesh object, checked "
                       "for the problems SSPQ cannot handle",
        }

    def IsActive(self):
        return True

    def Activated(self):
        path = dialogs.ask_mesh_file()
        if path is None:
            return
        doc = _target_document()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            obj = run_in_transaction(doc, "Import mesh",
                                      lambda: document.make_imported_mesh(doc, path))
        for warning in caught:
            FreeCAD.Console.PrintWarning(f"Import mesh: {warning.message}\n")
        if obj is not None:
            FreeCAD.Console.PrintMessage(
                f"Imported {path}: {obj.Mesh.CountFacets} faces, "
                f"{obj.Mesh.CountPoints} vertices\n")
            _show_new_object()


class CurvatureCommand:
    """Colour the selected meshes by a per-face curvature quantity."""

    def GetResources(self):
        return {
            "Pixmap": icon_path("SSPQ_Curvature.svg"),
            "MenuText": "Curvature",
            "ToolTip": "Estimate the principal curvatures of the selected meshes per face, "
                       "colour the faces by mean curvature or anisotropy and report the ranges",
        }

    def IsActive(self):
        return bool(_selected_meshes())

    def Activated(self):
        options = ("mean", document.DEFAULT_CURVATURE_METHOD)
        if ask_for_options:
            quantities = {key: text for key, (text, _cmap)
                          in document.CURVATURE_QUANTITIES.items()}
            options = dialogs.ask_curvature_options(
                quantities, CURVATURE_METHODS, document.DEFAULT_CURVATURE_METHOD)
            if options is None:
                return
        quantity, method = options
        meshes = _selected_meshes()
        summaries = run_in_transaction(
            meshes[0].Document, "Curvature",
            lambda: [document.color_by_curvature(obj, quantity, method) for obj in meshes])
        for summary in summaries or []:
            FreeCAD.Console.PrintMessage(f"Curvature ({method}): {summary.report_line()}\n")


def _single_selected_mesh():
    return _single_selected(_is_mesh)


def _is_remesh(obj):
    from sspq_workbench.freecad.remesh_object import is_remesh
    return is_remesh(obj)


def _is_panels(obj):
    from sspq_workbench.freecad.panel_object import is_panels
    return is_panels(obj)


class _SelectionCommand:
    """A command on the one selected object for which `is_input(obj)` holds, active only
    then; its icon file, menu text and tooltip are class attributes."""

    icon = menu_text = tooltip = None

    def GetResources(self):
        return {"Pixmap": icon_path(self.icon), "MenuText": self.menu_text,
                "ToolTip": self.tooltip}

    def IsActive(self):
        return _single_selected(self.is_input) is not None


class _StageCommand(_SelectionCommand):
    """A command that makes a stage's parametric object from the one selected input: through
    the stage's task panel, or with its defaults when ask_for_options is False. A subclass
    gives the resources, `title`, `is_input(obj)`, `panel` (the name of its class in
    gui.task_panels, whose static `summary(obj)` reports the result) and
    `make(input_obj, progress)`."""

    title = panel = None

    def Activated(self):
        from sspq_workbench.gui import task_panels

        input_obj = _single_selected(self.is_input)
        if input_obj is None:
            return
        panel_class = getattr(task_panels, self.panel)
        if ask_for_options:
            task_panels.show(lambda: panel_class(input_obj=input_obj))
            return
        obj = _run_stage(self.title, input_obj, lambda progress: self.make(input_obj, progress),
                         lambda obj: f"{self.title}: {panel_class.summary(obj)}")
        if obj is not None:
            task_panels.show_result(obj, input_obj)


class FieldCommand(_StageCommand):
    """Add the conjugate direction field of the selected mesh as a parametric Field."""

    icon = "SSPQ_Field.svg"
    menu_text = "Conjugate field"
    tooltip = ("Compute the smoothed conjugate direction field of the selected mesh as a "
               "parametric Field object: u/v segments, free (green) and fixed (brown) faces, "
               "singularities coloured by index")
    title = "Field"

    is_input = staticmethod(_is_mesh)
    panel = "FieldTaskPanel"

    def make(self, mesh, progress):
        from sspq_workbench.freecad.field_object import make_field
        return make_field(mesh.Document, mesh, progress=progress)


class CheckSelfSupportCommand:
    """Check whether the selected mesh can stand in pure compression, and show where not."""

    def GetResources(self):
        return {
            "Pixmap": icon_path("SSPQ_CheckSelfSupport.svg"),
            "MenuText": "Check self-support",
            "ToolTip": "Fit a compression-only thrust network to the self-weight of the selected "
                       "mesh (supported along its boundary): faces coloured by relative "
                       "residual (green balanced, red twice the tolerance), edges by force "
                       "density; one summary line in the Report view",
        }

    def IsActive(self):
        return _single_selected_mesh() is not None

    def Activated(self):
        from sspq_workbench.freecad import self_support_display
        from sspq_workbench.mesh.freecad_mesh import mesh_to_arrays
        from sspq_workbench.self_support import check_self_supporting

        mesh = _single_selected_mesh()
        if mesh is None:
            return
        def action(progress):
            with progress.run(["thrust network fit", "display"]):
                progress.stage("thrust network fit")
                V, F = mesh_to_arrays(mesh)
                result = check_self_supporting(V, F)
                progress.stage("display")
                self_support_display.show_self_support(
                    mesh.Document, V, F, result, label=f"{mesh.Label}: self-support check")
            return result

        _run_stage("Check self-support", mesh, action,
                   lambda result: f"Self-support check of {mesh.Label}: "
                                  f"{result.report_line()}")


class RemeshCommand(_StageCommand):
    """Remesh the selected mesh into a parametric planar-quad panel mesh."""

    icon = "SSPQ_Remesh.svg"
    menu_text = "PQ remesh"
    tooltip = ("Remesh the selected shell into quad panels of a chosen size along its "
               "conjugate directions: a parametric PQ mesh object (change PanelSize and it "
               "remeshes), with gamma, phi and the panel counts as results")
    title = "PQ remesh"

    is_input = staticmethod(_is_mesh)
    panel = "RemeshTaskPanel"

    def make(self, mesh, progress):
        from sspq_workbench.freecad.remesh_object import make_remesh
        return make_remesh(mesh.Document, mesh, progress=progress)


class PanelsCommand(_StageCommand):
    """Build the glass panels of the selected PQ mesh."""

    icon = "SSPQ_Panels.svg"
    menu_text = "Build panels"
    tooltip = ("Planarise the selected PQ mesh (a PQ remesh object) near its shell to the "
               "tolerance and make one glass solid per panel, coloured by planarity deviation "
               "(green flat, red at the tolerance, magenta above); it follows changes of the "
               "PQ mesh")
    title = "Build panels"

    is_input = staticmethod(_is_remesh)
    panel = "PanelsTaskPanel"

    def make(self, remesh_obj, progress):
        from sspq_workbench.gui.task_panels import build_panels
        return build_panels(remesh_obj.Document, remesh_obj, progress)


class _PanelFilesCommand(_SelectionCommand):
    """A command that writes files of the one selected panel object into a folder (asked
    for, or output_folder). A subclass gives the resources, `folder_title` and
    `write(panels, folder)`."""

    folder_title = None
    is_input = staticmethod(_is_panels)

    def Activated(self):
        panels = _single_selected(_is_panels)
        if panels is None:
            return
        folder = output_folder or dialogs.ask_folder(self.folder_title)
        if folder is not None:
            self.write(panels, folder)


class PlanarityReportCommand(_PanelFilesCommand):
    """Write the planarity report of the selected panels and show it as a spreadsheet."""

    icon = "SSPQ_PlanarityReport.svg"
    menu_text = "Planarity report"
    tooltip = ("Write report.json, report.csv and report.html (per panel: area, deviation "
               "before and after planarisation, distance to the shell; heat map and "
               "histogram) of the selected panels into a folder, add the table as a "
               "spreadsheet and colour the panels by deviation")
    folder_title = "Folder for the planarity report"

    def write(self, panels, folder):
        from sspq_workbench.freecad.panel_object import write_planarity_report

        doc = panels.Document
        progress = gui_progress.FreeCADProgress("SSPQ planarity report")
        written = run_in_transaction(
            doc, "Planarity report",
            lambda: write_planarity_report(doc, panels, folder, progress))
        if written is None:
            return
        result, paths, (sheet, joint_sheet) = written
        summary = result.summary
        FreeCAD.Console.PrintMessage(
            f"Planarity report of {panels.Label}: {summary['within_tolerance']} of "
            f"{summary['panels']} panels within {summary['tolerance_mm']:g} mm, largest "
            f"deviation {summary['max_deviation_mm']:.3g} mm; colours green (flat) to red "
            f"(the tolerance), magenta above it; {', '.join(paths)} in {folder}, tables in "
            f"{sheet.Label} and {joint_sheet.Label}\n")


class ExportCommand(_PanelFilesCommand):
    """Export the selected panels: STEP solids and cut sheets."""

    icon = "SSPQ_Export.svg"
    menu_text = "Export panels"
    tooltip = ("Write the selected panels into a folder as panels.step (one named solid per "
               "panel) and cut sheets cutsheets.dxf and cutsheets.svg (the glass outlines "
               "laid flat on sheets, with their names), in mm")
    folder_title = "Folder for the panel files"

    def write(self, panels, folder):
        from sspq_workbench.gui.transactions import ANTICIPATED, report_error
        from sspq_workbench.freecad.panel_object import export_panels

        progress = gui_progress.FreeCADProgress("SSPQ export")
        try:   # writes files only: nothing to undo in the document
            paths = export_panels(panels, folder, progress)
        except ANTICIPATED as exc:
            report_error("Export panels", exc)
            return
        finally:
            # The STEP writer's temporary document clears the selection when it closes.
            FreeCADGui.Selection.clearSelection()
            FreeCADGui.Selection.addSelection(panels)
        FreeCAD.Console.PrintMessage(
            f"Exported {panels.Label}: {len(panels.PanelNames)} panels to "
            f"{', '.join(paths)} in {folder}\n")


# Sample shell is pure Python; the others need the compiled helper (the self-support check
# factorises with its CHOLMOD) and are disabled, with the reason in their tooltip, while it
# cannot be used.
FreeCADGui.addCommand("SSPQ_SampleShell", SampleShellCommand())
for _name, _command in (("SSPQ_ImportMesh", ImportMeshCommand()),
                        ("SSPQ_Curvature", CurvatureCommand()),
                        ("SSPQ_Field", FieldCommand()),
                        ("SSPQ_CheckSelfSupport", CheckSelfSupportCommand()),
                        ("SSPQ_Remesh", RemeshCommand()),
                        ("SSPQ_Panels", PanelsCommand()),
                        ("SSPQ_PlanarityReport", PlanarityReportCommand()),
                        ("SSPQ_Export", ExportCommand())):
    FreeCADGui.addCommand(_name, helper_offer.NeedsHelper(_name, _command))

# Recomputes of Field and remesh objects show FreeCAD's progress bar; stored colours are
# redrawn when a document is opened (field_view's observer).
gui_progress.install()
from sspq_workbench.gui import field_view  # noqa: E402,F401  (registers the observer)

TOOLBAR = ["SSPQ_SampleShell", "SSPQ_ImportMesh", "SSPQ_Curvature", "SSPQ_Field",
           "SSPQ_CheckSelfSupport", "SSPQ_Remesh", "SSPQ_Panels", "SSPQ_PlanarityReport",
           "SSPQ_Export"]
MENU = TOOLBAR
