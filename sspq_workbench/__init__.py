"""SSPQ: planar quadrilateral glass panels for self-supporting shells (a FreeCAD workbench).

The console API; none of it needs FreeCAD's GUI, and all of it works in FreeCAD's Python
console and in /usr/bin/python3. Lengths are in the mesh's unit (FreeCAD: millimetres).

    import sspq_workbench as sspq
    V, F = sspq.sample("dome", faces=20000)          # a self-supporting shell, in mm
    k1, k2, d1, d2 = sspq.curvature(V, F)           # per-face principal curvatures (1/mm)
    field = sspq.conjugate_field(V, F)              # smoothed conjugate cross field
    print(sspq.check_self_supporting(V, F).report_line())  # does it still stand?
    sspq.write_mesh("dome.obj", V, F)
    quads = sspq.remesh(V, F, panel_size=400.0).quads   # PQ mesh, panels about 400 mm
    flat = sspq.planarize(quads, V, F, tolerance=0.5)   # planar to 0.5 mm, close to the shell
    result = sspq.convert("dome.obj", "out/dome")   # panels, reports, STEP, cut sheets
"""

from . import _moved_modules
from .field.conjugate_field import MODES as FIELD_MODES
from .field.conjugate_field import ConjugateField, conjugate_field
from .convert import ConvertResult, convert
from .curvature.curvature import METHODS as CURVATURE_METHODS
from .curvature.curvature import PrincipalCurvature, curvature
from .errors import (Cancelled, FreeCADMissingError, HelperNotBuiltError, InvalidMeshError,
                     MeshIOError, ParameterisationError, SSPQError, TriangulationWarning)
from .fabrication.fabrication import FabricationResult, fabricate
from .mesh.mesh_io import read_mesh, write_mesh
from .fabrication.planarize import Planarization, PlanarizeWeights, planarize
from .mesh.polygon_mesh import PolygonMesh, read_polygon_mesh, write_polygon_mesh
from .remesh.remesh import RemeshResult, remesh
from .samples import sample, sample_names
from .self_support import SelfSupportResult, check_self_supporting, vertices_below

_moved_modules.install()  # documents saved before the stage folders name the old paths

__version__ = "0.1.0"

__all__ = [
    "Cancelled", "check_self_supporting", "conjugate_field", "ConjugateField", "convert",
    "ConvertResult", "curvature", "CURVATURE_METHODS", "fabricate", "FabricationResult",
    "FIELD_MODES", "FreeCADMissingError", "HelperNotBuiltError", "InvalidMeshError",
    "MeshIOError", "ParameterisationError", "planarize", "Planarization", "PlanarizeWeights",
    "PolygonMesh", "PrincipalCurvature", "read_mesh",
    "read_polygon_mesh", "remesh", "RemeshResult", "sample", "sample_names",
    "SelfSupportResult", "SSPQError", "TriangulationWarning", "vertices_below",
    "write_mesh", "write_polygon_mesh",
]
