"""A unit-free, order-free copy of a triangle mesh: the input the remesher's order- and
rounding-sensitive stages (reference surface, remeshing, field, cut graph, integer-grid map,
extraction) run on, so that their result does not depend on the mesh's length unit, its
position, the order of its vertices and faces, or the last bits of its coordinates.

    frame = canonical_frame(V, F)
    frame.V, frame.F              # the copy: normalised, snapped, canonically ordered
    frame.length(panel_size)      # a length of the user's unit in the copy's (snapped)
    frame.to_user(X)              # positions of the copy back in the user's frame and unit

Normalised: translated so that the centre of the bounding box is the origin and divided by
the box's largest extent (the span), so coordinates are within [-1/2, 1/2]. The same shell
in m and in mm, or moved, gives the same normalised coordinates to a few ulps.
Snapped: every normalised coordinate rounded to a multiple of 2^-SNAP_BITS (9.3e-10; a
vertex moves by at most 4.7e-10 of the span, 28 nm on a 60 m shell), so that those few
ulps vanish: two inputs differing by k ulps give bit-identical copies unless a coordinate
lies within k ulps of a rounding boundary (chance about k x 2e-16 x 2^SNAP_BITS, 1e-7, per
coordinate). Lengths given with the mesh (the panel size) are normalised and rounded
likewise, to SNAP_BITS significant bits.
Canonical order: vertices sorted by their snapped coordinates (x, then y, then z); each
face relabelled, rotated to start at its smallest vertex (orientation kept) and the faces
sorted by their three vertices. Only coincident vertices keep an order of the input's (ties
are broken by the input index).
Maps back: vertex_order[i] (face_order[f]) is the input vertex (face) of the copy's vertex
i (face f); face_shift[f] the rotation: frame.F[f, k] is the copy of F[face_order[f],
(k + face_shift[f]) % 3].
"""

from dataclasses import dataclass

import numpy as np

SNAP_BITS = 30


@dataclass(frozen=True)
class CanonicalFrame:
    V: np.ndarray            # (n, 3) normalised snapped coordinates, canonical order
    F: np.ndarray            # (m, 3) int32 faces on V, canonical order and rotation
    vertex_order: np.ndarray  # (n,) input vertex of each copy vertex
    face_order: np.ndarray   # (m,) input face of each copy face
    face_shift: np.ndarray   # (m,) rotation of each face against the input's (0, 1, 2)
    centre: np.ndarray       # (3,) centre of the input's bounding box (user's unit)
    scale: float             # the input's span (user's unit): one unit of the copy

    def length(self, value):
        """A length in the user's unit as a length of the copy, rounded to SNAP_BITS
        significant bits (so that it is the same for the same shell in any unit)."""
        mantissa, exponent = np.frexp(float(value) / self.scale)
        return float(np.ldexp(np.round(np.ldexp(mantissa, SNAP_BITS)), int(exponent) - SNAP_BITS))

    def to_user(self, X):
        """Positions (k, 3) of the copy in the user's frame and unit."""
        return np.asarray(X, dtype=np.float64) * self.scale + self.centre

    def face_rows_to_user(self, face, barycentric):
        """(face, barycentric) points on the copy's faces as points on the input's faces."""
        shift = self.face_shift[face]
        columns = (np.arange(3)[None, :] - shift[:, None]) % 3
        return self.face_order[face], np.take_along_axis(barycentric, columns, axis=1)


def snap(X):
    """X rounded to multiples of 2^-SNAP_BITS."""
    return np.ldexp(np.round(np.ldexp(X, SNAP_BITS)), -SNAP_BITS)


def canonical_frame(V, F):
    """The CanonicalFrame of the triangle mesh (V (n, 3) float64, F (m, 3) int) (module
    docstring). V must be finite and of a nonzero extent."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    low, high = V.min(axis=0), V.max(axis=0)
    centre = 0.5 * low + 0.5 * high   # no overflow near the largest doubles
    scale = float(np.max(high - low))
    X = snap((V - centre) / scale)
    vertex_order = np.lexsort((np.arange(len(V)), X[:, 2], X[:, 1], X[:, 0]))
    rank = np.empty(len(V), dtype=np.int64)
    rank[vertex_order] = np.arange(len(V))
    G = rank[F]
    shift = np.argmin(G, axis=1)
    G = np.take_along_axis(G, (shift[:, None] + np.arange(3)[None, :]) % 3, axis=1)
    face_order = np.lexsort((np.arange(len(F)), G[:, 2], G[:, 1], G[:, 0]))
    return CanonicalFrame(V=np.ascontiguousarray(X[vertex_order]),
                          F=np.ascontiguousarray(G[face_order], dtype=np.int32),
                          vertex_order=vertex_order, face_order=face_order,
                          face_shift=shift[face_order], centre=centre, scale=scale)
