"""Crease (feature) edges of a triangle mesh: the groins of a cross vault, the ridge of two
shells meeting at an angle. A coarse thrust network of such a shell turns its normal by 40 to
70 degrees across these edges and by a few degrees elsewhere; a smooth interpolant rounds
the crease into a strip of very high curvature about one input edge wide, which no panel can
straddle flat (docs/benchmarks/corpus.md, "The cross vault's split panels").

    from sspq_workbench.mesh.crease_edges import crease_edges
    E = crease_edges(V, F)          # (k, 2) int64 vertex pairs, i < j, sorted

An interior edge is a crease candidate when the dihedral angle between its two faces (the
angle between their normals) exceeds WEAK_ANGLE_DEG; the candidates form chains, and a chain
is kept when it holds at least MIN_STRONG_EDGES strong edges, above STRONG_ANGLE_DEG and
STRONG_PER_MEDIAN times the median dihedral angle of the mesh (hysteresis, as in Canny's
edge detector: the crease is found where it is sharp and followed where it fades, towards a
support; a single sharp edge, or a chain no sharper than a coarse, unevenly folded mesh
is elsewhere, is no crease).
Candidate chains branch only where creases meet (the crown of a cross vault); at a vertex
with more than two candidate edges all are kept. Angles in degrees; scale-free.
On the corpus and the samples only the cross vault has creases by these thresholds: its
groins from the crown to 4.4 m of the 8.5 m to each corner (30 to 68 degrees; nearer the
supports the groin flattens out, 4 to 18 degrees, and the crown's ridges reach 22); every
other shell's largest dihedral angle is 5 to 36 degrees, with at most 2 isolated edges above
30.
"""

import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph

STRONG_ANGLE_DEG = 30.0
STRONG_PER_MEDIAN = 6.0
WEAK_ANGLE_DEG = 25.0
MIN_STRONG_EDGES = 3


def dihedral_angles(V, F):
    """(edges (e, 2) int64 i < j, angles (e,) degrees) of the interior edges of (V, F):
    the angle between the unit normals of the two faces of each edge (0: flat)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(len(F)), 3)
    pair = np.sort(half, axis=1)
    key = pair[:, 0] * (int(F.max()) + 1) + pair[:, 1]
    order = np.argsort(key, kind="stable")
    key, pair, face = key[order], pair[order], face[order]
    shared = np.flatnonzero(key[1:] == key[:-1])
    a, b = face[shared], face[shared + 1]
    cos = np.clip(np.einsum("ij,ij->i", n[a], n[b]), -1.0, 1.0)
    return pair[shared], np.degrees(np.arccos(cos))


def crease_edges(V, F, strong_angle=STRONG_ANGLE_DEG, weak_angle=WEAK_ANGLE_DEG,
                 min_strong_edges=MIN_STRONG_EDGES, strong_per_median=STRONG_PER_MEDIAN):
    """(k, 2) int64: the crease edges of the triangle mesh (V, F) as sorted vertex pairs
    (i < j, rows in lexicographic order); empty when it has none (module docstring)."""
    if not 0.0 < weak_angle <= strong_angle < 180.0:
        raise ValueError(f"need 0 < weak_angle <= strong_angle < 180, got {weak_angle!r}, "
                         f"{strong_angle!r}")
    edges, angle = dihedral_angles(V, F)
    if len(angle) == 0:
        return np.empty((0, 2), dtype=np.int64)
    strong_angle = max(strong_angle, strong_per_median * float(np.median(angle)))
    candidate = angle > weak_angle
    if not candidate.any():
        return np.empty((0, 2), dtype=np.int64)
    E, strong = edges[candidate], angle[candidate] > strong_angle
    n = len(V)
    graph = sp.coo_matrix((np.ones(len(E)), (E[:, 0], E[:, 1])), shape=(n, n))
    _, label = csgraph.connected_components(graph, directed=False)
    chain = label[E[:, 0]]
    strong_per_chain = np.bincount(chain[strong], minlength=label.max() + 1)
    keep = strong_per_chain[chain] >= min_strong_edges
    out = E[keep]
    return out[np.lexsort((out[:, 1], out[:, 0]))]
