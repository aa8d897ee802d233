"""Splitting panels into triangles where no planar panel can stay on the shell.

    from sspq_workbench._native import helper
    reference = helper.ReferenceTree(reference_V, reference_F)
    mesh, split_from = split_into_triangles(quads, faces=[103, 113], reference)

Where a shell curves too sharply for the panel size (the L-shape's re-entrant corner, where
the shell rises with unbounded slope, z ~ r^(2/3)), a planar quad cannot keep its corners
on the surface: the planariser moves them off it by far more than the panel's own
deviation. A triangle is always planar, so such a panel is cut into triangles along
diagonals that lie close to the surface. No vertex is added or moved.

Numbering: the first triangle of a split face keeps the face's index (its panel id); the
others are appended after the last face, in the order of the split faces. split_from[f] is
the input face that face f of the result comes from.
"""

import numpy as np

from ..mesh.polygon_mesh import PolygonMesh


def _signed_area(P, normal, a, b, c):
    return float(np.dot(np.cross(P[b] - P[a], P[c] - P[a]), normal))


def _triangulation(P, midpoint_distance):
    """Triangles (corner index triples) of the simple polygon P (k, 3), by ear clipping: at
    each step the valid ear whose closing diagonal has the smallest midpoint_distance[(i, j)]
    (an ear is a corner turning the polygon's way with no other corner inside it)."""
    centred = P - P.mean(axis=0)
    normal = np.sum(np.cross(centred, np.roll(centred, -1, axis=0)), axis=0)
    corners = list(range(len(P)))
    triangles = []
    while len(corners) > 3:
        best = None
        for n, b in enumerate(corners):
            a, c = corners[n - 1], corners[(n + 1) % len(corners)]
            if _signed_area(P, normal, a, b, c) <= 0:
                continue
            inside = any(_signed_area(P, normal, a, b, x) >= 0 and
                         _signed_area(P, normal, b, c, x) >= 0 and
                         _signed_area(P, normal, c, a, x) >= 0
                         for x in corners if x not in (a, b, c))
            if inside:
                continue
            cost = midpoint_distance[(min(a, c), max(a, c))]
            if best is None or cost < best[0]:
                best = (cost, n, (a, b, c))
        if best is None:  # numerically flat: fall back to the fan of the remaining corners
            triangles += [(corners[0], corners[i], corners[i + 1])
                          for i in range(1, len(corners) - 1)]
            return triangles
        triangles.append(best[2])
        del corners[best[1]]
    triangles.append(tuple(corners))
    return triangles


def split_into_triangles(mesh, faces, reference):
    """The PolygonMesh `mesh` with each face in `faces` (indices of faces of four or more
    corners) cut into triangles (see the module docstring), and split_from (per face of the
    result, the face of `mesh` it comes from). reference: the helper's ReferenceTree of the
    shell (same length unit), which the diagonals should stay close to."""
    polygons = mesh.faces()
    faces = sorted({int(f) for f in faces if len(polygons[f]) > 3})
    diagonals = [(f, i, j) for f in faces for i in range(len(polygons[f]))
                 for j in range(i + 2, len(polygons[f])) if (i, j) != (0, len(polygons[f]) - 1)]
    midpoints = np.array([0.5 * (mesh.V[polygons[f][i]] + mesh.V[polygons[f][j]])
                          for f, i, j in diagonals]).reshape(-1, 3)
    distance = reference.distances(midpoints)[0] if len(midpoints) else np.empty(0)
    by_face = {f: {} for f in faces}
    for (f, i, j), d in zip(diagonals, distance):
        by_face[f][(i, j)] = d
    result = [list(p) for p in polygons]
    split_from = list(range(len(polygons)))
    for f in faces:
        corners = np.asarray(polygons[f])
        triangles = [corners[list(t)].tolist()
                     for t in _triangulation(mesh.V[corners], by_face[f])]
        result[f] = triangles[0]
        result += triangles[1:]
        split_from += [f] * (len(triangles) - 1)
    return PolygonMesh.from_faces(mesh.V, result), np.asarray(split_from)
