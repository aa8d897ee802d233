"""Checks of panel solids for the tests and bench/step_overlaps.py (a fixture, not product
code): which panels are neighbours, and which neighbouring solids overlap (OCCT's boolean
common, Shape.common: BRepAlgoAPI_Common).

    edge_pairs, vertex_pairs = neighbour_pairs(mesh.faces())
    overlaps, largest = common_volumes(solids, edge_pairs)    # pairs with volume >= bound
"""

from itertools import combinations

import numpy as np

MAX_COMMON_VOLUME = 1e-6  # mm^3 per pair: no overlap (issue 15)


def neighbour_pairs(faces):
    """(edge_pairs, vertex_pairs): sorted lists of face pairs (f, g), f < g, of the faces
    (lists of vertex ids) that share an edge, and that share a vertex but no edge."""
    by_edge, by_vertex = {}, {}
    for f, face in enumerate(faces):
        for a, b in zip(face, face[1:] + face[:1]):
            by_edge.setdefault((min(a, b), max(a, b)), set()).add(f)
            by_vertex.setdefault(a, set()).add(f)
    edge = {pair for group in by_edge.values() for pair in combinations(sorted(group), 2)}
    vertex = {pair for group in by_vertex.values() for pair in combinations(sorted(group), 2)}
    return sorted(edge), sorted(vertex - edge)


def common_volumes(solids, pairs, bound=MAX_COMMON_VOLUME):
    """([(f, g, volume)] of the pairs whose solids' common volume is `bound` or more, the
    largest common volume over all pairs (0 if none))."""
    volumes = np.array([solids[f].common(solids[g]).Volume for f, g in pairs])
    over = [(f, g, float(v)) for (f, g), v in zip(pairs, volumes) if v >= bound]
    return over, float(volumes.max()) if len(volumes) else 0.0
