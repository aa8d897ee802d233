"""The package outside FreeCAD: importing it, and the modules that talk to FreeCAD's App,
must not need FreeCAD, and nothing outside sspq_workbench.gui may import a GUI module."""

import ast
import pathlib
import subprocess
import sys

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "sspq_workbench"
GUI_MODULES = {"FreeCADGui", "PySide", "PySide2", "PySide6", "PyQt5", "PyQt6"}


def test_package_imports_without_freecad():
    code = ("import sys, sspq_workbench, sspq_workbench.mesh.freecad_mesh, sspq_workbench.freecad.document\n"
            "loaded = sorted(m for m in sys.modules if m.split('.')[0] in "
            "{'FreeCAD', 'Mesh', 'FreeCADGui', 'PySide', 'PySide2'})\n"
            "assert not loaded, loaded\n")
    result = subprocess.run([sys.executable, "-c", code], cwd=PACKAGE.parent,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_no_gui_imports_outside_the_gui_package():
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        if "gui" in path.relative_to(PACKAGE).parts:
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            offenders += [f"{path.relative_to(PACKAGE)}: {n}" for n in names
                          if n.split(".")[0] in GUI_MODULES]
    assert offenders == []
