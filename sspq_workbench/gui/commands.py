"""The SSPQ workbench's commands, registered with FreeCADGui on import.

Each command asks for its options (a dialog, or for the field a task panel), then calls a
non-GUI factory (sspq_workbench.document, field_object, self_support_display) inside one
undo transaction. Errors that SSPQ anticipates (SSPQError: invalid meshes, unreadable files,
a missing helper, Cancelled; ValueError: a bad parameter) go to the Report view as one line
and undo the partial changes. Long stages show FreeCAD's progress bar (gui.progress).
"""

import warnings

import FreeCAD
import FreeCADGui

from sspq_workbench import CURVATURE_METHODS, sample_names
from sspq_workbench import document
from sspq_workbench.errors import Cancelled, SSPQError
from sspq_workbench.gui import dialogs
from sspq_workbench.gui import progress as gui_progress
from sspq_workbench.gui.resources import icon_path

# False: commands open no dialog and use their defaults (SSPQ_ImportMesh, which has none,
# still asks for its file). GUI tests and scripted sessions set it, so that
# FreeCADGui.runCommand never waits for a person.
ask_for_options = True


def _run_in_transaction(doc, title, action):
    """Run action() inside the undo transaction `title` of `doc`, then recompute. An
    SSPQError is reported as one line and its partial changes are undone. Returns
    action()'s result, or None after an SSPQError."""
    doc.openTransaction(title)
    try:
        result = action()
        doc.recompute()
    except (SSPQError, ValueError) as exc:
        doc.abortTransaction()
        doc.recompute()
        # One line, whatever line breaks the message (e.g. from a file reader) carries.
        report = FreeCAD.Console.PrintWarning if isinstance(exc, Cancelled) else \
            FreeCAD.Console.PrintError
        report(f"{title}: {' '.join(str(exc).split())}\n")
        return None
    except BaseException:
        doc.abortTransaction()
        raise
    doc.commitTransaction()
    return result


def _target_document():
    return FreeCAD.ActiveDocument or FreeCAD.newDocument()


def _show_new_object():
    FreeCADGui.SendMsgToActiveView("ViewFit")


def _selected_meshes():
    return [obj for obj in FreeCADGui.Selection.getSelection()
            if obj.isDerivedFrom("Mesh::Feature")]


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
        obj = _run_in_transaction(doc, "Sample shell",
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
            obj = _run_in_transaction(doc, "Import mesh",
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
        summaries = _run_in_transaction(
            meshes[0].Document, "Curvature",
            lambda: [document.color_by_curvature(obj, quantity, method) for obj in meshes])
        for summary in summaries or []:
            FreeCAD.Console.PrintMessage(f"Curvature ({method}): {summary.report_line()}\n")


def _single_selected_mesh():
    meshes = _selected_meshes()
    return meshes[0] if len(meshes) == 1 else None


class FieldCommand:
    """Add the conjugate direction field of the selected mesh as a parametric Field."""

    def GetResources(self):
        return {
            "Pixmap": icon_path("SSPQ_Field.svg"),
            "MenuText": "Conjugate field",
            "ToolTip": "Compute the smoothed conjugate direction field of the selected mesh "
                       "as a parametric Field object: u/v segments, free (green) and fixed "
                       "(brown) faces, singularities coloured by index",
        }

    def IsActive(self):
        return _single_selected_mesh() is not None

    def Activated(self):
        from sspq_workbench import field_object
        from sspq_workbench.gui import task_panels

        mesh = _single_selected_mesh()
        if mesh is None:
            return
        if ask_for_options:
            task_panels.show(lambda: task_panels.FieldTaskPanel(mesh_obj=mesh))
            return
        doc = mesh.Document
        progress = gui_progress.FreeCADProgress("SSPQ field")
        obj = _run_in_transaction(
            doc, "Field", lambda: field_object.make_field(doc, mesh, progress=progress))
        if obj is not None:
            mesh.ViewObject.Visibility = False
            FreeCAD.Console.PrintMessage(f"Field: {obj.Summary}\n")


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
        from sspq_workbench import self_support_display
        from sspq_workbench.freecad_mesh import mesh_to_arrays
        from sspq_workbench.self_support import check_self_supporting

        mesh = _single_selected_mesh()
        if mesh is None:
            return
        doc = mesh.Document
        progress = gui_progress.FreeCADProgress("SSPQ self-support check")

        def action():
            with progress.run(["thrust network fit", "display"]):
                progress.stage("thrust network fit")
                V, F = mesh_to_arrays(mesh)
                result = check_self_supporting(V, F)
                progress.stage("display")
                self_support_display.show_self_support(
                    doc, V, F, result, label=f"{mesh.Label}: self-support check")
            return result

        result = _run_in_transaction(doc, "Check self-support", action)
        if result is not None:
            mesh.ViewObject.Visibility = False
            FreeCAD.Console.PrintMessage(
                f"Self-support check of {mesh.Label}: {result.report_line()}\n")


FreeCADGui.addCommand("SSPQ_SampleShell", SampleShellCommand())
FreeCADGui.addCommand("SSPQ_ImportMesh", ImportMeshCommand())
FreeCADGui.addCommand("SSPQ_Curvature", CurvatureCommand())
FreeCADGui.addCommand("SSPQ_Field", FieldCommand())
FreeCADGui.addCommand("SSPQ_CheckSelfSupport", CheckSelfSupportCommand())

# Recomputes of Field objects show FreeCAD's progress bar; stored colours are redrawn when
# a document is opened (field_view's observer).
gui_progress.install()
from sspq_workbench.gui import field_view  # noqa: E402,F401  (registers the observer)

TOOLBAR = ["SSPQ_SampleShell", "SSPQ_ImportMesh", "SSPQ_Curvature", "SSPQ_Field",
           "SSPQ_CheckSelfSupport"]
MENU = TOOLBAR
