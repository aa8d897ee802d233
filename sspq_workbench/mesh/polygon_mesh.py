"""Polygon meshes (quads, trimmed boundary panels) as arrays, and their files.

A PolygonMesh holds V, an (n, 3) float64 array of vertex positions (mm unless stated), and
its faces in CSR form: the corners of face f are `index[start[f]:start[f + 1]]`, 0-based,
counter-clockwise around the face normal. Files are written and read by the helper (OBJ and
OFF exactly, PLY in single precision; STL holds triangles only).
"""

import os
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidMeshError


@dataclass(frozen=True)
class PolygonMesh:
    V: np.ndarray
    start: np.ndarray
    index: np.ndarray

    def __post_init__(self):
        try:
            V = np.ascontiguousarray(self.V, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidMeshError(f"vertices are not an array of numbers: {exc}") from None
        start, index = (np.asarray(a) for a in (self.start, self.index))
        if start.dtype.kind not in "iu" or (index.size and index.dtype.kind not in "iu"):
            raise InvalidMeshError("face indices must be integers")
        start = np.ascontiguousarray(start, dtype=np.int32)
        index = np.ascontiguousarray(index, dtype=np.int32)
        if V.ndim != 2 or V.shape[1] != 3:
            raise InvalidMeshError(f"vertices must have shape (n, 3), got {V.shape}")
        if len(V) == 0:
            raise InvalidMeshError("the mesh has no vertices")
        bad = ~np.isfinite(V).all(axis=1)
        if bad.any():
            raise InvalidMeshError(f"vertex {int(np.flatnonzero(bad)[0])} has a NaN or infinite "
                                   f"coordinate ({int(bad.sum())} such vertices)")
        if start.ndim != 1 or len(start) < 2 or start[0] != 0 or start[-1] != len(index):
            raise InvalidMeshError("the mesh has no faces" if len(start) < 2 else
                                   "face offsets must run from 0 to the number of corners")
        corners = np.diff(start)
        if np.any(corners < 3):
            f = int(np.flatnonzero(corners < 3)[0])
            raise InvalidMeshError(f"face {f} has {corners[f]} corners; a face needs at least three")
        face_of_corner = np.repeat(np.arange(len(corners)), corners)
        out_of_range = (index < 0) | (index >= len(V))
        if out_of_range.any():
            k = int(np.flatnonzero(out_of_range)[0])
            raise InvalidMeshError(f"face {face_of_corner[k]} refers to vertex {index[k]}, but the "
                                   f"mesh has {len(V)} vertices (valid indices 0..{len(V) - 1})")
        # A vertex twice in one face: sort the corners by (face, vertex), compare neighbours.
        order = np.lexsort((index, face_of_corner))
        twice = (np.diff(index[order]) == 0) & (np.diff(face_of_corner[order]) == 0)
        if twice.any():
            k = order[np.flatnonzero(twice)[0]]
            raise InvalidMeshError(f"face {face_of_corner[k]} uses vertex {index[k]} twice")
        for name, value in (("V", V), ("start", start), ("index", index)):
            object.__setattr__(self, name, value)

    @classmethod
    def from_faces(cls, V, faces):
        """From V and faces given as an (m, k) integer array (all faces with k corners) or
        as a sequence of index sequences (polygons of any size)."""
        if isinstance(faces, np.ndarray):
            if faces.ndim != 2:
                raise InvalidMeshError(f"faces must have shape (m, k) or be a list of index "
                                       f"lists, got shape {faces.shape}")
            if faces.dtype.kind == "f" and np.all(faces == np.round(faces)):
                faces = faces.astype(np.int64)
            start = faces.shape[1] * np.arange(len(faces) + 1)
            return cls(V, start, faces.ravel())
        try:
            faces = [list(face) for face in faces]
        except TypeError:
            raise InvalidMeshError("faces must be an (m, k) array or a list of index lists, "
                                   f"got {type(faces).__name__}") from None
        start = np.zeros(len(faces) + 1, dtype=np.int64)
        start[1:] = np.cumsum([len(face) for face in faces])
        index = np.array([i for face in faces for i in face])
        return cls(V, start, index if index.size else np.zeros(0, dtype=np.int64))

    @property
    def face_count(self):
        return len(self.start) - 1

    def corner_counts(self):
        """(m,) number of corners of each face."""
        return np.diff(self.start)

    def faces(self):
        """The faces as a list of lists of vertex indices."""
        return [self.index[a:b].tolist() for a, b in zip(self.start[:-1], self.start[1:])]

    def subset(self, keep):
        """The mesh of the faces with keep[f] (an (m,) bool array), in their order, with only
        the vertices they use (renumbered in their order). Raises InvalidMeshError if none."""
        counts = self.corner_counts()[keep]
        used, index = np.unique(self.index[np.repeat(keep, self.corner_counts())],
                                return_inverse=True)
        return PolygonMesh(self.V[used], np.r_[0, np.cumsum(counts)], index)

    def _next_corner(self):
        """Per corner, the position in `index` of the next corner of the same face."""
        following = np.arange(1, len(self.index) + 1)
        following[self.start[1:] - 1] = self.start[:-1]
        return following

    def vector_areas(self):
        """(m, 3) half the sum of P_i x P_i+1 over each face's corners: the area times the
        unit normal for a planar face, the area-weighted mean normal otherwise."""
        P = self.V[self.index]
        cross = np.cross(P, P[self._next_corner()])
        return 0.5 * np.add.reduceat(cross, self.start[:-1], axis=0)

    def areas(self):
        """(m,) face areas (the norms of vector_areas), in the mesh's unit squared."""
        return np.linalg.norm(self.vector_areas(), axis=1)

    def edge_lengths(self):
        """(len(index),) per corner, the length of the edge to the next corner of its face
        (interior edges appear once per side), in the mesh's unit."""
        return np.linalg.norm(self.V[self.index[self._next_corner()]] - self.V[self.index],
                              axis=1)

    def longest_diagonals(self):
        """(m,) largest distance between two corners of a face that are not neighbours (a
        triangle's longest edge), in the mesh's unit."""
        corners = self.corner_counts()
        out = np.zeros(self.face_count)
        for k in np.unique(corners):
            faces = np.flatnonzero(corners == k)
            P = self.V[self.index[self.start[faces][:, None] + np.arange(k)]]  # (f, k, 3)
            if k == 3:
                i, j = np.array([0, 1, 2]), np.array([1, 2, 0])
            else:
                i, j = np.triu_indices(k, 2)
                keep = (j - i) != k - 1  # corners 0 and k - 1 are neighbours
                i, j = i[keep], j[keep]
            out[faces] = np.linalg.norm(P[:, i] - P[:, j], axis=2).max(axis=1)
        return out


def read_polygon_mesh(path):
    """Read a mesh file as written (no triangulation): a PolygonMesh. Raises MeshIOError for
    a missing, unreadable or malformed file, InvalidMeshError for unusable faces."""
    from .._native import helper
    V, start, index = helper.read_polygon_mesh(os.fspath(path))
    return PolygonMesh(V, start, index)


def write_polygon_mesh(path, mesh):
    """Write a PolygonMesh; the format follows the extension (.obj, .off, .ply; .stl for
    triangles only). The mesh is checked first, so no invalid file is written."""
    from .._native import helper
    helper.write_polygon_mesh(os.fspath(path), mesh.V, mesh.start, mesh.index)
