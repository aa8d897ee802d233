"""Old module paths of the flat package (before issue 12), kept importable.

FreeCAD stores each Python proxy by its module path and class name, so a document saved
before the package was split into stage folders names e.g. `sspq_workbench.field_object`.
A meta-path finder, registered by the package's __init__, answers an import of an old path
with the module at its new path: the same module object (classes, constants and state are
shared), entered in sys.modules under both names. Only paths that no longer exist are
listed; `sspq_workbench.curvature`, `.remesh` and `.fabrication` are now the stage packages
(their drivers are `.curvature.curvature`, `.remesh.remesh`, `.fabrication.fabrication`).
Old paths whose last name is also a function of the console API (`conjugate_field`,
`planarize`) are not listed: importing a submodule sets the package's attribute of that
name, which would hide `sspq.conjugate_field` behind the module; no proxy lived there.
"""

import importlib
import importlib.abc
import importlib.util
import sys

MOVED = {f"sspq_workbench.{old}": f"sspq_workbench.{new}" for old, new in {
    "mesh_arrays": "mesh.mesh_arrays",
    "mesh_io": "mesh.mesh_io",
    "polygon_mesh": "mesh.polygon_mesh",
    "freecad_mesh": "mesh.freecad_mesh",
    "cut_graph": "remesh.cut_graph",
    "integer_grid_map": "remesh.integer_grid_map",
    "quad_extraction": "remesh.quad_extraction",
    "boundary_cleanup": "remesh.boundary_cleanup",
    "panel_geometry": "fabrication.panel_geometry",
    "panel_splitting": "fabrication.panel_splitting",
    "panel_report": "fabrication.panel_report",
    "panel_export": "fabrication.panel_export",
    "cut_sheets": "fabrication.cut_sheets",
    "freecad_import": "fabrication.freecad_import",
    "document": "freecad.document",
    "feature_proxy": "freecad.feature_proxy",
    "proxy_state": "freecad.proxy_state",
    "field_object": "freecad.field_object",
    "remesh_object": "freecad.remesh_object",
    "panel_object": "freecad.panel_object",
    "panels": "freecad.panels",
    "field_display": "freecad.field_display",
    "self_support_display": "freecad.self_support_display",
    "remesh_document": "freecad.remesh_document",
}.items()}


class _AliasLoader(importlib.abc.Loader):
    """Loads an old path as the already imported module at its new path."""

    def __init__(self, new_name):
        self.new_name = new_name
        self.new_spec = None

    def create_module(self, spec):
        module = importlib.import_module(self.new_name)
        self.new_spec = module.__spec__
        return module

    def exec_module(self, module):
        # The import machinery set the module's __spec__ to the alias's; give it back its
        # own, so that it still reports (and reloads from) where it lives.
        module.__spec__ = self.new_spec


class MovedModuleFinder(importlib.abc.MetaPathFinder):
    """Finds the old paths in MOVED (after the regular finders, which know the new ones)."""

    def find_spec(self, fullname, path=None, target=None):
        new_name = MOVED.get(fullname)
        if new_name is None:
            return None
        return importlib.util.spec_from_loader(fullname, _AliasLoader(new_name))


def install():
    """Register the finder once (the package's __init__ calls it)."""
    if not any(isinstance(finder, MovedModuleFinder) for finder in sys.meta_path):
        sys.meta_path.append(MovedModuleFinder())
