"""Polygon meshes as flat arrays: validation, edges, vector areas and normals.

A polygon mesh is V, an (n, 3) float64 array of vertex positions (any length unit), and
its faces, kept as `corners`, the vertex index of every face corner in face order, one
face after the other (int64), and `starts`, the offset of each face's first corner in
`corners`, with a last entry len(corners) (int64, m + 1 entries). Face f has the corners
corners[starts[f]:starts[f + 1]]. A triangle mesh is the case of three corners per face.
"""

import numpy as np

from ..errors import InvalidMeshError
from ..mesh.polygon_mesh import PolygonMesh


def as_polygon_mesh(V, faces):
    """Validate a mesh given as V (n, 3) and faces, either an (m, k) integer array (all
    faces with k >= 3 corners) or a sequence of index sequences (polygons of any size).

    Returns (V (n, 3) float64, corners (c,) int64, starts (m + 1,) int64), see the module
    docstring. Raises InvalidMeshError naming the first bad vertex or face: every check of
    sspq_workbench.PolygonMesh, and vertices used by no face (the equilibrium of a vertex
    without edges is undefined)."""
    mesh = PolygonMesh.from_faces(V, faces)
    unused = np.flatnonzero(np.bincount(mesh.index, minlength=len(mesh.V)) == 0)
    if len(unused):
        raise InvalidMeshError(f"vertex {int(unused[0])} is used by no face ({len(unused)} such "
                               "vertices); remove unreferenced vertices first")
    return mesh.V, mesh.index.astype(np.int64), mesh.start.astype(np.int64)


def face_corner_pairs(corners, starts):
    """The directed boundary edges of every face: (tail (c,), head (c,)) int64, corner k of
    face f to corner k + 1 (the last corner to the first), in the order of `corners`."""
    sizes = np.diff(starts)
    position = np.arange(len(corners)) - np.repeat(starts[:-1], sizes)
    head = corners[np.repeat(starts[:-1], sizes) + (position + 1) % np.repeat(sizes, sizes)]
    return corners, head


def face_diagonals(corners, starts):
    """Every chord between two non-adjacent corners of every face: the two diagonals of a
    quad, five of a pentagon, none of a triangle.

    Returns (pairs (d, 2) int64, each row sorted; face (d,) int64, the face of each)."""
    sizes = np.diff(starts)
    pairs, face = [np.zeros((0, 2), dtype=np.int64)], [np.zeros(0, dtype=np.int64)]
    for size in np.unique(sizes[sizes > 3]):
        # corner positions a < b that are not neighbours around the polygon
        a, b = np.triu_indices(size, 2)
        chord = b - a <= size - 2
        of_size = np.flatnonzero(sizes == size)
        first = starts[of_size][:, None]
        ends = np.stack((corners[first + a[chord]], corners[first + b[chord]]), axis=-1)
        pairs.append(np.sort(ends.reshape(-1, 2), axis=1))
        face.append(np.repeat(of_size, int(chord.sum())))
    return np.concatenate(pairs), np.concatenate(face)


def network_members(corners, starts, panel_diagonals=False):
    """The bars of the thrust network and the faces they belong to: every polygon side,
    and with panel_diagonals also every diagonal of every face (face_diagonals), which
    models each face as a plate that carries in-plane shear.

    Returns (edges (k, 2) int64 with edges[:, 0] < edges[:, 1], sorted; member_face (q,)
    and member_edge (q,) int64, one entry per (face, bar of that face), sorted by face;
    is_diagonal (k,) bool, the edges that are a diagonal of some face and a side of none)."""
    tail, head = face_corner_pairs(corners, starts)
    pairs = np.sort(np.column_stack((tail, head)), axis=1)
    face = np.repeat(np.arange(len(starts) - 1), np.diff(starts))
    is_side = np.ones(len(pairs), dtype=bool)
    if panel_diagonals:
        chords, chord_face = face_diagonals(corners, starts)
        pairs = np.concatenate((pairs, chords))
        face = np.concatenate((face, chord_face))
        is_side = np.concatenate((is_side, np.zeros(len(chords), dtype=bool)))
    # One int64 key per pair, in the pairs' lexicographic order: np.unique on it is several
    # times faster than np.unique(pairs, axis=0), with the same result.
    n = int(pairs.max(initial=0)) + 1
    keys, member_edge = np.unique(pairs[:, 0] * n + pairs[:, 1], return_inverse=True)
    edges = np.column_stack((keys // n, keys % n))
    is_diagonal = np.ones(len(edges), dtype=bool)
    is_diagonal[member_edge[is_side]] = False
    order = np.argsort(face, kind="stable")
    return edges, face[order], member_edge[order], is_diagonal


def boundary_vertices(corners, starts, n_vertices):
    """Boolean (n,): the vertices on an edge that only one face has."""
    edges, _, side_of_corner, _ = network_members(corners, starts)
    on_boundary = np.zeros(n_vertices, dtype=bool)
    on_boundary[edges[np.bincount(side_of_corner) == 1].ravel()] = True
    return on_boundary


def face_vector_areas(V, corners, starts):
    """(m, 3) float64: per face, half the sum of p_k x p_(k+1) over its corners (squared
    length unit). Its length is the area of a planar polygon (for a non-planar one, the
    area of its projection on the best plane) and its direction the face normal, by the
    right-hand rule of the corner order."""
    tail, head = face_corner_pairs(corners, starts)
    # Relative to each face's first corner, so that far-from-origin meshes keep their digits.
    origin = V[np.repeat(corners[starts[:-1]], np.diff(starts))]
    cross = np.cross(V[tail] - origin, V[head] - origin)
    return 0.5 * np.add.reduceat(cross, starts[:-1], axis=0)


def vertex_normals(V, corners, starts, vector_areas):
    """(n, 3) float64 unit normals: the sum of the vector areas of the faces around each
    vertex, normalised (a vertex whose faces cancel gets the zero vector)."""
    summed = np.zeros_like(V)
    np.add.at(summed, corners, np.repeat(vector_areas, np.diff(starts), axis=0))
    length = np.linalg.norm(summed, axis=1)
    return np.divide(summed, length[:, None], out=np.zeros_like(summed), where=length[:, None] > 0)
