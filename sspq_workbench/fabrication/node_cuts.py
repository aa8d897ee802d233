"""Node cuts: how deep each glass panel's corner must be clipped so that panels meeting only
at a node (no shared edge) never overlap. Numpy only; used by panel_geometry.panel_cuts.

    pairs, shares_edge = node_pairs(corner_vertex, corner_face, edge_neighbours)
    depth, overlapping = overlap_depths(halfspaces, offsets, pairs, bisector, node, reach,
                                        interior)

Why: each joint is cut on the plane that bisects its two panels, so panels sharing an edge
are kept apart by one plane. At a node the cut planes of its joints all pass through the
node but meet in one line (the node axis) only where the node is free of torsion (a
conical mesh). Elsewhere, within the glass thickness above and below the node, the corners
of two panels across the node reach into each other (docs/benchmarks/step_overlaps.md).
A real node fitting clips the glass corners anyway; here a corner is clipped by a plane
normal to its panel, across the corner bisector, just far enough in that the clipped panel
misses every panel across the node.

Model: near a node, a panel's solid is the convex polytope of four half-spaces
normal . x <= offset: its bottom face, its top face (the glass thickness above), and the
cut planes of its two edges at the corner, with the joint gap (exactly the planes
panel_solids bounds the solid by; near a reflex corner the panel is the union of two such
polytopes, each checked: panel_geometry). Two panels A and C that meet at node v overlap
where the polytopes' intersection has an interior. Every point x of it has
u_A . (x - v) <= r_A, with u_A A's corner bisector (unit, in A's plane, into A) and r_A
the largest value of u_A . (x - v) over the intersection (a 3-variable linear programme,
solved here by enumerating the vertices of the intersection: 8 half-spaces and a box,
every triple of planes, for all pairs at once). So A clipped to u_A . (x - v) > r_A misses
C, whatever C's own clip: a pair is parted once either of its corners is clipped. The box
(half-size `reach` about the node) keeps the programme bounded; an intersection that
reaches it is not confined near the node, and its depth is reported as +inf (no corner
clip can part the two panels there).
Lengths in the mesh's unit (mm for fabricate); the result scales with it.
"""

from itertools import combinations

import numpy as np

# Triples of planes whose normals are this close to dependent have no vertex.
MIN_DETERMINANT = 1e-12
# A vertex is inside a half-space it misses by at most this fraction of the box (rounding of
# the coordinates, taken about the node).
ROUNDING = 1e-13
PAIRS_PER_BATCH = 1024


def node_pairs(corner_vertex, corner_face, edge_neighbours):
    """(pairs (p, 2) int, shares_edge (p,) bool): every pair (i, j), i < j, of corners at
    the same vertex whose faces differ, and whether the two faces share an edge.
    corner_vertex, corner_face (n,): per corner its vertex and its face; edge_neighbours
    (e, 2): the pairs of faces that share an edge."""
    corner_vertex = np.asarray(corner_vertex)
    corner_face = np.asarray(corner_face)
    order = np.argsort(corner_vertex, kind="stable")
    sorted_vertex = corner_vertex[order]
    pairs = []
    for step in range(1, len(order)):
        same = sorted_vertex[step:] == sorted_vertex[:-step]
        if not same.any():
            break
        i, j = order[:-step][same], order[step:][same]
        pairs.append(np.c_[np.minimum(i, j), np.maximum(i, j)])
    if not pairs:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=bool)
    pairs = np.concatenate(pairs)
    f, g = corner_face[pairs[:, 0]], corner_face[pairs[:, 1]]
    faces = max(int(corner_face.max()) + 1, 1)
    neighbours = np.asarray(edge_neighbours, dtype=np.int64).reshape(-1, 2)
    shared = np.r_[neighbours[:, 0] * faces + neighbours[:, 1],
                   neighbours[:, 1] * faces + neighbours[:, 0]]
    keep = f != g
    return pairs[keep], np.isin(f[keep].astype(np.int64) * faces + g[keep], shared)


def overlap_depths(halfspaces, offsets, pairs, bisector, node, reach, interior):
    """(depth (n,), overlapping (p,)): per corner the largest depth u . (x - node) (u its
    `bisector`) of a point x common to its panel's polytope and that of a panel across the
    node, over all its `pairs` (-inf where no pair's intersection has an interior, +inf
    where one reaches the box); per pair whether the intersection has an interior.

    halfspaces (n, 4, 3), offsets (n, 4): per corner the polytope {x: halfspaces . x <=
    offsets} of its panel near its node (module docstring). pairs (p, 2): corners at the
    same node (node_pairs). bisector (n, 3): unit, in the panel's plane, into the panel.
    node (n, 3): the node of each corner. reach (p,): half-size of the box about the node
    per pair. interior: an intersection counts only if it still has a point after every
    half-space is moved this far inwards (a length > 0; panels that touch along a face,
    line or point do not overlap)."""
    n = len(halfspaces)
    depth = np.full(n, -np.inf)
    overlapping = np.zeros(len(pairs), dtype=bool)
    triples = np.array(list(combinations(range(14), 3)))
    for s in range(0, len(pairs), PAIRS_PER_BATCH):
        batch = pairs[s:s + PAIRS_PER_BATCH]
        a, c = batch[:, 0], batch[:, 1]
        box = np.broadcast_to(np.r_[np.eye(3), -np.eye(3)], (len(batch), 6, 3))
        planes = np.concatenate([halfspaces[a], halfspaces[c], box], axis=1)
        size = reach[s:s + PAIRS_PER_BATCH]
        # about the node (the origin here), so that rounding is relative to the panel size
        bound = np.concatenate([
            offsets[a] - np.einsum("phk,pk->ph", halfspaces[a], node[a]),
            offsets[c] - np.einsum("phk,pk->ph", halfspaces[c], node[a]),
            np.repeat(size[:, None], 6, axis=1)], axis=1)
        points, shift = _vertices(planes, bound, triples)
        tolerance = ROUNDING * size[:, None]
        feasible, on_box = _inside(planes, bound, points, tolerance)
        # the vertices with every half-space moved `interior` inwards, of the pairs whose
        # intersection has a point at all (the shrunk one lies inside it)
        met = feasible.any(axis=1)
        inner, _ = _inside(planes[met], bound[met] - interior,
                           points[met] - interior * shift[met], tolerance[met])
        overlapping[s:s + PAIRS_PER_BATCH][met] = inner.any(axis=1)
        for corner in (a, c):
            value = np.einsum("ptk,pk->pt", points, bisector[corner])
            value = np.where(feasible, value, -np.inf).max(axis=1)
            value[(feasible & on_box).any(axis=1)] = np.inf
            value[~overlapping[s:s + PAIRS_PER_BATCH]] = -np.inf
            np.maximum.at(depth, corner, value)
    return depth, overlapping


def _vertices(planes, bound, triples):
    """(points (p, t, 3), shift (p, t, 3)): per pair p, where each triple of its planes
    (normals . x = bound) meets, by Cramer's rule, and the inverse of the triple's normals
    times (1, 1, 1): moving the three planes inwards by d moves the point by -d shift
    (nan for a triple without a point)."""
    a, b, c = (planes[:, triples[:, k]] for k in range(3))        # (p, t, 3) each
    da, db, dc = (bound[:, triples[:, k]][..., None] for k in range(3))
    bc, ca, ab = np.cross(b, c), np.cross(c, a), np.cross(a, b)
    det = np.einsum("ptk,ptk->pt", a, bc)[..., None]
    det = np.where(np.abs(det) > MIN_DETERMINANT, det, np.nan)
    return (da * bc + db * ca + dc * ab) / det, (bc + ca + ab) / det


def _inside(planes, bound, points, tolerance):
    """(feasible (p, t), on_box (p, t)): whether each point satisfies all its pair's
    half-spaces (within `tolerance` (p, 1)), and whether one of the last six (the box)
    passes through it."""
    slack = bound[:, None, :] - np.einsum("phk,ptk->pth", planes, points)
    feasible = (slack >= -tolerance[..., None]).all(axis=2)    # nan (no point): False
    on_box = (np.abs(slack[..., 8:]) <= tolerance[..., None]).any(axis=2)
    return feasible, on_box
