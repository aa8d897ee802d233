"""Reading and writing triangle meshes: OBJ, PLY, OFF and STL (in the helper).

Coordinates are stored as given: SSPQ does not rescale on I/O. Every format is read in
double precision by the helper's own readers. OBJ and OFF are written with the shortest
decimal that reads back exactly, PLY as text through OpenMesh in single precision; STL is
written binary, in single precision, and has no shared vertices (equal points are merged on
reading).
"""

import os
import warnings

from ..errors import TriangulationWarning
from .mesh_arrays import as_triangle_mesh


def read_mesh(path):
    """Read a mesh file; returns (V (n, 3) float64, F (m, 3) int32).

    Faces with more than three corners are triangulated, with a TriangulationWarning.
    Raises MeshIOError for a missing, unreadable, malformed, truncated or unknown file (a
    header count the file cannot hold, NaN, a token that is not a number: naming the line),
    and InvalidMeshError for faces that cannot be used (every check of the helper's
    validate_mesh, done by the reader; a polygon's triangles are named by the polygon, the
    face as numbered in the file)."""
    from .._native import helper
    path = os.fspath(path)
    V, F, triangulated = helper.read_mesh(path)
    if triangulated:
        warnings.warn(f"{path}: {triangulated} polygons with more than three corners were "
                      "split into triangles", TriangulationWarning, stacklevel=2)
    return as_triangle_mesh(V, F)


def write_mesh(path, V, F):
    """Write (V, F) to path; the format follows the extension (.obj, .ply, .off, .stl).
    The mesh is validated first, so no invalid file is written."""
    from .._native import helper
    V, F = as_triangle_mesh(V, F)
    helper.write_mesh(os.fspath(path), V, F)
