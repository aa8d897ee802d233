"""Polygon meshes (quads, trimmed boundary panels) as arrays, and their files.

A PolygonMesh holds V, an (n, 3) float64 array of vertex positions (mm unless stated), and
its faces in CSR form: the corners of face f are `index[start[f]:start[f + 1]]`, 0-based,
counter-clockwise around the face normal. Files are written and read by the helper (OBJ and
OFF exactly, PLY in single precision; STL holds triangles only).
"""

import os
from dataclasses import dataclass

import numpy as np

from .errors import InvalidMeshError


@dataclass(frozen=True)
class PolygonMesh:
    V: np.ndarray
    start: np.ndarray
    index: np.ndarray

    def __post_init__(self):
        V = np.ascontiguousarray(self.V, dtype=np.float64)
        start = np.ascontiguousarray(self.start, dtype=np.int32)
        index = np.ascontiguousarray(self.index, dtype=np.int32)
        if V.ndim != 2 or V.shape[1] != 3:
            raise InvalidMeshError(f"vertices must have shape (n, 3), got {V.shape}")
        if start.ndim != 1 or len(start) < 2 or start[0] != 0 or start[-1] != len(index):
            raise InvalidMeshError("face offsets must run from 0 to the number of corners")
        corners = np.diff(start)
        if np.any(corners < 3):
            f = int(np.flatnonzero(corners < 3)[0])
            raise InvalidMeshError(f"face {f} has {corners[f]} corners; a face needs at least three")
        if index.size and (index.min() < 0 or index.max() >= len(V)):
            k = int(np.flatnonzero((index < 0) | (index >= len(V)))[0])
            f = int(np.searchsorted(start, k, side="right") - 1)
            raise InvalidMeshError(f"face {f} refers to vertex {index[k]}, but the mesh has "
                                   f"{len(V)} vertices")
        for name, value in (("V", V), ("start", start), ("index", index)):
            object.__setattr__(self, name, value)

    @classmethod
    def from_faces(cls, V, faces):
        """From V and a sequence of faces, each a sequence of vertex indices."""
        faces = [list(face) for face in faces]
        start = np.zeros(len(faces) + 1, dtype=np.int32)
        start[1:] = np.cumsum([len(face) for face in faces])
        index = np.fromiter((i for face in faces for i in face), dtype=np.int32, count=start[-1])
        return cls(V, start, index)

    @property
    def face_count(self):
        return len(self.start) - 1

    def corner_counts(self):
        """(m,) number of corners of each face."""
        return np.diff(self.start)

    def faces(self):
        """The faces as a list of lists of vertex indices."""
        return [self.index[a:b].tolist() for a, b in zip(self.start[:-1], self.start[1:])]


def read_polygon_mesh(path):
    """Read a mesh file as written (no triangulation): a PolygonMesh. Raises MeshIOError for
    a missing, unreadable or malformed file, InvalidMeshError for unusable faces."""
    from ._native import helper
    V, start, index = helper.read_polygon_mesh(os.fspath(path))
    return PolygonMesh(V, start, index)


def write_polygon_mesh(path, mesh):
    """Write a PolygonMesh; the format follows the extension (.obj, .off, .ply; .stl for
    triangles only). The mesh is checked first, so no invalid file is written."""
    from ._native import helper
    helper.write_polygon_mesh(os.fspath(path), mesh.V, mesh.start, mesh.index)
