"""Triangle meshes as numpy arrays: the checks done in Python before the helper is called.

V is an (n, 3) float64 array of vertex positions (millimetres unless stated otherwise),
F an (m, 3) integer array of vertex indices per triangle, counter-clockwise seen from the
side the normal points to. The helper repeats every check and adds the topological ones
(degenerate, duplicate and non-manifold faces, orientation); the cheap ones are done here
too so that a bad array never reaches C++ in a form it would have to guess about.
"""

import numpy as np

from ..errors import InvalidMeshError


def as_triangle_mesh(V, F):
    """Return (V, F) as C-contiguous float64 (n, 3) and int32 (m, 3) arrays, or raise
    InvalidMeshError saying what is wrong."""
    try:
        V = np.asarray(V, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidMeshError(f"vertices are not an array of numbers: {exc}") from None
    try:
        F_in = np.asarray(F)
    except (TypeError, ValueError) as exc:
        raise InvalidMeshError(f"faces are not an array of indices: {exc}") from None
    if V.ndim != 2 or V.shape[1] != 3:
        raise InvalidMeshError(f"vertices must have shape (n, 3), got {V.shape}")
    if F_in.ndim != 2 or F_in.shape[1] != 3:
        raise InvalidMeshError(f"faces must have shape (m, 3) (triangles), got {F_in.shape}")
    if V.shape[0] == 0:
        raise InvalidMeshError("the mesh has no vertices")
    if F_in.shape[0] == 0:
        raise InvalidMeshError("the mesh has no faces")
    if F_in.dtype.kind not in "iu":
        if F_in.dtype.kind != "f" or not np.all(np.isfinite(F_in)) or np.any(F_in != np.round(F_in)):
            raise InvalidMeshError(f"face indices must be integers, got dtype {F_in.dtype}")
    bad = ~np.isfinite(V).all(axis=1)
    if bad.any():
        raise InvalidMeshError(
            f"vertex {int(np.flatnonzero(bad)[0])} has a NaN or infinite coordinate "
            f"({int(bad.sum())} such vertices)")
    out_of_range = (F_in < 0) | (F_in >= V.shape[0])
    if out_of_range.any():
        f, c = np.argwhere(out_of_range)[0]
        raise InvalidMeshError(
            f"face {int(f)} refers to vertex {int(F_in[f, c])}, but the mesh has "
            f"{V.shape[0]} vertices (valid indices 0..{V.shape[0] - 1})")
    return np.ascontiguousarray(V), np.ascontiguousarray(F_in, dtype=np.int32)
