"""Small modal dialogs that ask for a command's options. Each returns None when cancelled."""

import FreeCADGui
from PySide import QtGui  # FreeCAD's PySide shim: QtGui also holds the widgets on Qt 5 and 6


def _main_window():
    return FreeCADGui.getMainWindow()


def ask_sample_shell(names, default_name, default_faces):
    """Ask which sample shell to add and with about how many faces: (name, faces)."""
    dialog = QtGui.QDialog(_main_window())
    dialog.setWindowTitle("SSPQ sample shell")
    form = QtGui.QFormLayout(dialog)
    name_box = QtGui.QComboBox(dialog)
    name_box.addItems(list(names))
    name_box.setCurrentIndex(max(0, name_box.findText(default_name)))
    faces_box = QtGui.QSpinBox(dialog)
    faces_box.setRange(100, 1_000_000)
    faces_box.setSingleStep(1000)
    faces_box.setValue(default_faces)
    faces_box.setToolTip("Approximate number of triangles of the generated mesh")
    form.addRow("Shell:", name_box)
    form.addRow("Faces (about):", faces_box)
    if not _run_with_buttons(dialog, form):
        return None
    return name_box.currentText(), faces_box.value()


def ask_curvature_options(quantities, methods, default_method):
    """Ask what to colour by and which curvature estimator to use: (quantity, method).
    `quantities` maps each quantity's key to the text shown for it."""
    dialog = QtGui.QDialog(_main_window())
    dialog.setWindowTitle("SSPQ curvature")
    form = QtGui.QFormLayout(dialog)
    quantity_box = QtGui.QComboBox(dialog)
    for key, text in quantities.items():
        quantity_box.addItem(text, key)
    method_box = QtGui.QComboBox(dialog)
    method_box.addItems(list(methods))
    method_box.setCurrentIndex(max(0, method_box.findText(default_method)))
    form.addRow("Colour by:", quantity_box)
    form.addRow("Method:", method_box)
    if not _run_with_buttons(dialog, form):
        return None
    return quantity_box.currentData(), method_box.currentText()


def ask_mesh_file():
    """Ask for a mesh file to import; its path, or None."""
    path, _filter = QtGui.QFileDialog.getOpenFileName(
        _main_window(), "Import a triangle mesh", "",
        "Meshes (*.obj *.ply *.off *.stl);;All files (*)")
    return path or None


def ask_folder(title):
    """Ask for a folder to write files into; its path, or None."""
    path = QtGui.QFileDialog.getExistingDirectory(_main_window(), title, "")
    return path or None


def _run_with_buttons(dialog, form):
    """Add OK and Cancel below the form, run the dialog; True if OK was pressed."""
    buttons = QtGui.QDialogButtonBox(
        QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel, parent=dialog)
    buttons.accepted.connect(dialog.accept)
    buttons.rejected.connect(dialog.reject)
    form.addRow(buttons)
    run = getattr(dialog, "exec", None) or dialog.exec_  # exec_ is deprecated in PySide6
    return bool(run())  # QDialog.Accepted is 1 (a Python enum, not an int, in PySide6)
