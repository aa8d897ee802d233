"""The folder of the workbench's resources (icons, task panel forms, bundled sample shells):
resources/ beside the package in a checkout (and so in FreeCAD's Mod folder), or
sspq_workbench/resources where pip installed the package (pyproject.toml puts it there)."""

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent
_INSTALLED = _PACKAGE_DIR / "resources"

RESOURCE_DIR = _INSTALLED if _INSTALLED.is_dir() else _PACKAGE_DIR.parent / "resources"
