"""Cutting the trimmed boundary polygons of a panel mesh into quads along diagonals: those with
an even number of corners (6, 8, ...) alone, those with an odd number two at a time, across an
edge or on either side of a quad.

    from sspq_workbench.remesh.boundary_quadrangulation import quadrangulate_boundary_polygons
    mesh, cut_alone, groups_cut = quadrangulate_boundary_polygons(mesh, panel_size=1600.0)

Why: where an opening is smaller than about two panels, or a grid cell's corner is cut off by
an opening, the extraction leaves trimmed cells of 5 to 11 corners: an opening's outline is a
coarse polygon that turns by more than the extraction's corner angle at each of its vertices,
so a cell keeps every opening vertex in it (on the perforated corpus shell at its default
1.6 m panels 132 of 594 panels, on lattice_holes 191 of 650; docs/benchmarks/corpus.md, "Where
the non-quads are"). No collapse makes them quads without cutting the opening's corners off,
and the planariser splits most of them into 3 to 9 triangles. A polygon of 2k + 2 corners is k
quads joined along k - 1 diagonals; two polygons of odd corner counts that share an edge are,
without that edge, one polygon of an even count (so are two on either side of a quad, with
it). Each quad is a smaller, flatter panel than the polygon it comes from, and the outline (the
opening's) is kept.

Method, in three passes, each taking its groups flattest cut first and each panel in one
group at most:
1. Pairs: for every edge shared by two panels with odd corner counts, at least one of them
   with a corner on the mesh boundary, the union of the two (the edge removed; they may share
   no other edge nor vertex) is cut into quads as below.
2. The panels with a corner on the boundary and 6, 8, ... corners, alone.
3. Triples: two panels with odd corner counts (one on the boundary) that each share an edge
   with one quad, the union of the three.
Cuts: a polygon of 2k + 2 corners (k >= 1 for a group, k >= 2 alone, at most MAX_CORNERS) is
cut into k quads whose corners are its corners, choosing among all such cuts (by repeatedly
cutting off four consecutive corners) the one whose most twisted quad is least twisted
(twist: corner distance from the least-squares plane over the largest corner distance). A
quad is valid if it is simple and turns like the polygon (seen along its vector area), every
corner turns by at least the extraction's corner angle BOUNDARY_CORNER_DEG, either way (no
straight corner: a quad with a corner at 180 degrees is a triangle; a re-entrant corner is
allowed, as on the trimmed panels around openings), it is at least MIN_WIDTH_RATIO x h wide
(no new sliver), no wider than MAX_SPAN_RATIO x h corner to corner (or than the panels it
comes from), and no more twisted than max(QUAD_TWIST_RATIO, the twist of the panels it comes
from); a diagonal must be at least MIN_EDGE_RATIO x h long and not an edge of the mesh
already. A polygon with no valid cut is left as it is.
The edges a group's union removed may be diagonals of its cut again. No vertex is added or
moved; the mesh stays manifold (each new edge is in two quads of one polygon).

Inputs: a PolygonMesh (manifold, counter-clockwise faces), the panel size h in its unit.
Output: the PolygonMesh (the first quad of a cut polygon keeps the index of its first panel,
the others are appended; panels merged away leave no gap: faces are renumbered in order), the
number of panels cut alone and of groups (pairs and triples) cut.
"""

import math

import numpy as np

from ..mesh.polygon_mesh import PolygonMesh
from .quad_extraction import BOUNDARY_CORNER_DEG

MIN_WIDTH_RATIO = 1.0 / 3.0   # no quad narrower than this x h (boundary_cleanup's sliver)
MIN_EDGE_RATIO = 0.05         # no diagonal shorter than this x h (boundary_cleanup's edge)
MAX_SPAN_RATIO = 2.5          # no quad wider than this x h corner to corner (issue 13 item 3)
QUAD_TWIST_RATIO = 0.001      # no quad more twisted than this or than its panels were
MAX_CORNERS = 14              # larger polygons are left (the cuts to search grow fast)


def _twist(P):
    C = P - P.mean(axis=0)
    normal = np.linalg.svd(C)[2][-1]
    return float(np.abs(C @ normal).max() / _span(P))


def _span(P):
    return float(np.linalg.norm(P[:, None] - P[None], axis=2).max())


def _vector_area(P):
    return 0.5 * np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0)


def _valid_quad(Q, normal, limits):
    """Whether the quad Q (4, 3) is a valid piece of a polygon with unit normal `normal`
    (module docstring); limits = (min width, max span, max twist)."""
    from .boundary_cleanup import _is_simple_about, panel_width

    min_width, max_span, max_twist = limits
    if _vector_area(Q) @ normal <= 0 or not _is_simple_about(Q, normal):
        return False
    e_in, e_out = Q - np.roll(Q, 1, axis=0), np.roll(Q, -1, axis=0) - Q
    turn = np.arctan2(np.cross(e_in, e_out) @ normal, np.einsum("ij,ij->i", e_in, e_out))
    if np.abs(turn).min() < math.radians(BOUNDARY_CORNER_DEG):
        return False
    return panel_width(Q) >= min_width and _span(Q) <= max_span and _twist(Q) <= max_twist


def best_cut(P, is_edge, limits, min_edge):
    """(largest twist, quads as lists of corner positions into P) of the least twisted valid
    cut of the polygon P (k, 3), k even, into quads (module docstring), or None.
    is_edge(i, j): whether corners i and j are joined by a mesh edge already (no diagonal
    there); limits: (min width, max span, max twist); min_edge: the shortest diagonal."""
    area = _vector_area(P)
    if np.linalg.norm(area) == 0:
        return None
    normal = area / np.linalg.norm(area)
    memo = {}

    def quad_ok(quad):
        if quad not in memo:
            memo[quad] = _valid_quad(P[list(quad)], normal, limits)
        return memo[quad]

    def diagonal_ok(i, j):
        return np.linalg.norm(P[i] - P[j]) >= min_edge and not is_edge(i, j)

    best = {}

    def search(corners):
        if corners in best:
            return best[corners]
        if len(corners) == 4:
            result = (_twist(P[list(corners)]), [list(corners)]) if quad_ok(corners) else None
            best[corners] = result
            return result
        result = None
        for n in range(len(corners)):
            quad = tuple(corners[(n + d) % len(corners)] for d in range(4))
            if not diagonal_ok(quad[0], quad[3]) or not quad_ok(quad):
                continue
            rest = search(tuple(c for c in corners if c not in quad[1:3]))
            if rest is None:
                continue
            cost = max(_twist(P[list(quad)]), rest[0])
            if result is None or cost < result[0]:
                result = (cost, [list(quad)] + rest[1])
        best[corners] = result
        return result

    return search(tuple(range(len(P))))


def _sides(loop):
    return {(min(x, y), max(x, y)) for x, y in zip(loop, loop[1:] + loop[:1])}


def _merged(p_loop, q_loop):
    """The polygon of two faces without their common edge, or None unless they share
    exactly one edge and no other vertex."""
    p_directed = set(zip(p_loop, p_loop[1:] + p_loop[:1]))
    common = [(x, y) for x, y in zip(q_loop, q_loop[1:] + q_loop[:1]) if (y, x) in p_directed]
    if len(common) != 1:
        return None
    b, a = common[0]                         # a -> b in p, b -> a in q
    i = p_loop.index(b)
    p_r = p_loop[i:] + p_loop[:i]            # b ... a
    j = q_loop.index(a)
    q_r = q_loop[j:] + q_loop[:j]            # a ... b
    merged = p_r + q_r[1:-1]
    return merged if len(set(merged)) == len(merged) else None


def quadrangulate_boundary_polygons(mesh, panel_size, min_width_ratio=MIN_WIDTH_RATIO,
                                    min_edge_ratio=MIN_EDGE_RATIO,
                                    max_span_ratio=MAX_SPAN_RATIO):
    """The PolygonMesh `mesh` with its boundary polygons cut into quads where that is valid
    (module docstring); returns (mesh, polygons cut alone, groups of two odd polygons cut)."""
    faces = mesh.faces()
    V = mesh.V
    edge_faces = {}
    for f, loop in enumerate(faces):
        for key in _sides(loop):
            edge_faces.setdefault(key, []).append(f)
    on_boundary = np.zeros(len(V), dtype=bool)
    for (x, y), fs in edge_faces.items():
        if len(fs) == 1:
            on_boundary[[x, y]] = True
    touches = [bool(on_boundary[loop].any()) for loop in faces]
    odd = [len(loop) % 2 == 1 for loop in faces]
    twist = {}

    def face_twist(f):
        if f not in twist:
            twist[f] = _twist(V[faces[f]])
        return twist[f]

    def cut(loop, sources, inner):
        """The least twisted valid cut of the polygon `loop` made of the faces `sources`
        without their common edges `inner` (which may be diagonals again)."""
        limits = (min_width_ratio * panel_size,
                  max(max_span_ratio * panel_size, max(_span(V[faces[f]]) for f in sources)),
                  max(QUAD_TWIST_RATIO, max(face_twist(f) for f in sources)))

        def is_edge(i, j):
            key = (min(loop[i], loop[j]), max(loop[i], loop[j]))
            return key in edge_faces and key not in inner
        found = best_cut(V[loop], is_edge, limits, min_edge_ratio * panel_size)
        return None if found is None else (found[0], [[loop[c] for c in q] for q in found[1]])

    def neighbours(f):
        return {g for key in _sides(faces[f]) for g in edge_faces[key] if g != f}

    def group(sources):
        """(cost, sources, quads, allowed edges) of the union of the faces `sources` (a
        chain, each sharing one edge with the next) cut into quads, or None."""
        loop = faces[sources[0]]
        for g in sources[1:]:
            loop = _merged(loop, faces[g])
            if loop is None or len(loop) > MAX_CORNERS:
                return None
        inner = set().union(*(_sides(faces[f]) for f in sources)) - _sides(loop)
        found = cut(loop, sources, inner)
        return None if found is None else (found[0], sources, found[1],
                                           _sides(loop) | inner)

    out = [list(loop) for loop in faces]
    used, appended = set(), []

    def place(candidates):
        """Cut the candidate groups, flattest first (then by face numbers), each face in one
        group at most; a diagonal that an earlier cut has made an edge since is re-checked.
        Returns how many were cut."""
        made = 0
        for _, sources, quads, allowed in sorted(candidates, key=lambda item: item[:2]):
            if used.intersection(sources):
                continue
            new = set().union(*(_sides(q) for q in quads)) - allowed
            if new & edge_faces.keys():
                continue
            for key in new:
                edge_faces[key] = []
            used.update(sources)
            out[sources[0]] = quads[0]
            for f in sources[1:]:
                out[f] = None
            appended.extend(quads[1:])
            made += 1
        return made

    # 1. two odd faces across an edge, one of them on the boundary
    pairs = {(f, g) for f in range(len(faces)) if odd[f] and touches[f]
             for g in neighbours(f) if odd[g]}
    grouped = place([c for c in (group((f, g)) for f, g in pairs) if c is not None])
    # 2. even boundary faces alone
    alone = place([c for c in (group((f,)) for f in range(len(faces))
                               if f not in used and not odd[f] and touches[f] and
                               6 <= len(faces[f]) <= MAX_CORNERS) if c is not None])
    # 3. two odd faces on either side of a quad
    triples = {(f, q, g) for f in range(len(faces)) if odd[f] and touches[f] and f not in used
               for q in neighbours(f) if len(faces[q]) == 4 and q not in used
               for g in neighbours(q) if g != f and odd[g] and g not in used}
    grouped += place([c for c in (group(t) for t in triples) if c is not None])
    if not (grouped or alone):
        return mesh, 0, 0
    return (PolygonMesh.from_faces(V, [loop for loop in out if loop is not None] + appended),
            alone, grouped)
