"""Removing the thin trimmed panels along the boundary of an extracted panel mesh, and making
its trimmed boundary polygons quads.

    from sspq_workbench.remesh.boundary_cleanup import remove_boundary_slivers
    cleaned = remove_boundary_slivers(quads, panel_size=200.0, face=face, barycentric=bary)
    cleaned.mesh, cleaned.face, cleaned.barycentric, cleaned.collapsed_vertices

Why: quad extraction trims the grid cells that the shell's boundary crosses, so where an
iso-line runs close to the boundary the trimmed cells between them are slivers a few mm wide.
A sliver is nearly collapsed already, so planarisation folds it (a collapsed panel is
planar), and a glass panel a few mm wide cannot be cut anyway.

Method (edge collapses, repeated until no sliver is left or none can be removed): a boundary
panel (one with a corner on the mesh boundary) is a sliver when its width, the smallest
extent of its corners perpendicular to one of its edges (exact for convex panels), is below
min_width_ratio x panel_size. Its edges that join an interior vertex to a boundary vertex,
shortest first and at most max_snap_ratio x panel_size long, are collapsed by replacing the
interior vertex with the boundary vertex: the grid vertex is snapped onto the boundary, the
sliver shrinks to nothing and its neighbour towards the interior takes its place, now with
two corners on the boundary. An edge along the boundary between two boundary vertices is
collapsed likewise (into a shell corner if one end is one: corners stay). A collapse is
made only if
- it keeps the mesh a manifold (the faces holding both ends hold them as an edge; no other
  common neighbour, which would pinch the surface; every vertex it touches keeps one fan of
  faces, which a disappearing face could split);
- every changed panel stays a simple polygon turning the way it did (no fold, orientation
  kept) and twists by at most MAX_TWIST_RATIO of its size or twice its twist before (in a
  corner region a collapse can make a kite with two far corners: gamma 0.08 for one quad
  of the L-shape; a vault's corner panel, in the plane of its supports after
  planarisation, starts near 1%);
- no panel gets a third corner on a curved stretch of the boundary or at a shell corner:
  three such corners fix the panel's plane (on a dome's circular support, the horizontal
  plane). Corners on straight support lines are free: the panels along one are coplanar
  whatever their corner count; so are boundary vertices that the collapse leaves in that
  panel alone (they are dissolved, below).
Faces reduced to two corners disappear. Then the short edges: an edge with an end on the
boundary shorter than min_edge_ratio x panel_size (a grid line that meets the boundary a
fraction of a millimetre from a shell corner or from another grid line leaves such an edge on
a panel that is not thin: the square vault at 20000 faces had one of 0.3 mm at h = 487 mm,
which no bevelled joint can be cut along) is collapsed the same way and under the same
conditions, however wide its panel. Then the trimmed boundary polygons that are not quads
(where the boundary cuts a grid cell's corner off: a triangle, or a pentagon where it cuts
one corner away; 6 to 12% of the panels on the corpus shells and samples, in a sawtooth
where the grid runs oblique to the boundary) are made quads by the same collapses, each made
only if it lowers the number of panels that are not quads (counting a boundary vertex left
in one panel as dissolved, below), leaves no changed panel wider than MAX_SPAN_RATIO x h
corner to corner, nor more twisted than it was or than QUAD_TWIST_RATIO of its size (the
planariser flattens a twisted wide panel by pulling its corners off the shell and then splits
it): a pentagon's short boundary edge goes (it becomes a quad, its neighbour
keeps its corner count); a triangle's boundary edge goes, either end (the triangle
disappears into its neighbour, which takes the kept end in place of the other: a quad
stays a quad), or its interior corner is snapped onto one of its boundary corners, at most
max_snap_ratio x h away (the triangle disappears, the neighbour pentagon on that side loses
that corner, the one on the other side its boundary corner left in it alone: the grid
line is moved onto the boundary and the row of polygons becomes quads). Candidates are
taken most quads gained first, then shortest. Vertices the collapses left with two edges
are dropped from their faces, as the extraction does: an interior one would join two panels
along a kinked edge and so force them into one plane (on the holes shell such vertices held
four panels 0.55 to 0.86 mm off planar).
Last, the boundary panels that cross themselves in their own plane: the extraction joins
the corners of a trimmed cell by straight edges, so where the boundary (an opening smaller
than a panel, above all) runs within a few percent of h of a grid line and bulges past
its chord, a boundary vertex lies beyond the panel's straight edge and the polygon
crosses itself (the perforated shell at ~300 panels: 2 panels, 36 mm past an edge of
1450 mm). No glass panel has such an outline, and splitting it into triangles inverts one.
Such a panel loses boundary vertices by collapses along the boundary, shortest edge first,
each under the checks above (the panel must come out simple), until it is simple; a shell
corner goes only if nothing else does and it lies within max_snap_ratio x h of the chord
of its boundary neighbours (the vertex beyond the edge is most often the corner of a
polygonal opening: the panel's edge then cuts that corner, by 36 mm in the case above,
where the job would otherwise stop). Those that stay crossed are counted (crossed_left).
Thin boundary triangles whose short edge joins two interior vertices (the fan of the
singular vertex at the L-shape's re-entrant corner) are left and counted: merging two
interior vertices turns interior quads into triangles.
Then the trimmed polygons that no collapse makes quads (around openings smaller than a
panel or two, whose every vertex is a corner) are cut into quads along diagonals where that
is valid: those with 6, 8, ... corners alone, those with odd counts two at a time across an
edge or a quad (boundary_quadrangulation; it adds edges, no vertex).
Vertices are only removed, never moved: every remaining vertex keeps its position and its
(face, barycentric) point on the input surface, so the mesh stays on the surface, has no
duplicate vertices and no T-junctions, and covers what it covered up to chords of the
boundary between kept boundary vertices (as in the extraction).

Inputs: a PolygonMesh (positions in model units, mm for the workbench; faces
counter-clockwise, manifold), the target panel size h in the same unit, and optionally
(face (n,), barycentric (n, 3)) of its vertices on the input surface.
Output: a SliverCleanup with the cleaned PolygonMesh, the kept vertices' face and
barycentric rows (None if none were given), kept_vertices (old index of each new vertex),
the numbers of collapsed (and among them, collapsed to make boundary quads) and dissolved
vertices, of removed panels and of polygons (and groups of two odd ones) cut into quads, and
the slivers and the panels with short edges that are left.
"""

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidMeshError
from ..fabrication.panel_geometry import is_simple_polygon
from ..mesh.polygon_mesh import PolygonMesh
from .boundary_quadrangulation import quadrangulate_boundary_polygons
from .quad_extraction import BOUNDARY_CORNER_DEG   # turning more than this: a shell corner

MIN_WIDTH_RATIO = 1.0 / 3.0   # a boundary panel narrower than this x h is a sliver
MAX_SNAP_RATIO = 0.5          # the longest edge collapsed, x h: no vertex jumps farther
COLLINEAR_RATIO = 1e-3        # a boundary vertex this close (x h) to its neighbours' chord
                              # is on a straight stretch
MAX_TWIST_RATIO = 0.01        # no collapse leaves a panel farther than this x its size from
TWIST_GROWTH = 2.0            # planar, or than TWIST_GROWTH times as far as it was
QUAD_TWIST_RATIO = 0.001      # the same for the collapses that make boundary quads, with no
                              # growth: a triangle merged into its neighbour makes a wider
                              # panel, which the planariser flattens by pulling corners off
                              # the shell, then splits (docs/benchmarks/corpus.md)
MIN_EDGE_RATIO = 0.05         # an edge with a boundary end shorter than this x h goes
MAX_SPAN_RATIO = 2.5          # no collapse that makes a boundary polygon a quad leaves a
                              # panel wider than this x h, corner to corner (the layout
                              # bound of the interior quads' diagonals, issue 13 item 3)
MAX_PASSES = 10


@dataclass(frozen=True)
class SliverCleanup:
    mesh: PolygonMesh
    face: np.ndarray            # (k,) input triangle of each kept vertex, or None
    barycentric: np.ndarray     # (k, 3) its barycentric coordinates there, or None
    kept_vertices: np.ndarray   # (k,) index of each kept vertex in the input mesh
    collapsed_vertices: int     # vertices removed by the collapses
    dissolved_vertices: int     # vertices left with two edges, dropped from their faces
    quad_collapses: int         # of the collapsed vertices, those that made boundary quads
    polygons_cut: int           # boundary polygons of 6, 8, ... corners cut into quads
    groups_cut: int             # two odd polygons (and a quad between) cut into quads
    removed_faces: int          # panels that the collapses reduced to nothing
    slivers_left: int           # boundary panels still narrower than the threshold
    short_edges_left: int       # panels with an edge (a boundary end) still below min_edge
    crossed_fixed: int          # boundary panels that crossed themselves, made simple
    crossed_left: int           # boundary panels that still cross themselves in their plane


def _is_manifold(mesh):
    """Whether every vertex of the PolygonMesh has one fan of faces and no edge is in more
    than two faces (the helper's vertex rings refuse anything else)."""
    from .._native import helper
    try:
        helper.polygon_vertex_rings(mesh.V, mesh.start, mesh.index)
    except InvalidMeshError:
        return False
    return True


def panel_width(P):
    """Smallest extent of the corners P (k, 3) perpendicular to one of the polygon's edges:
    the width of a convex panel (rotating calipers), an upper bound of it otherwise."""
    edges = np.roll(P, -1, axis=0) - P
    width = math.inf
    for c in range(len(P)):
        e = edges[c]
        length = np.linalg.norm(e)
        if length == 0:
            return 0.0
        rel = P - P[c]
        perpendicular = rel - np.outer(rel @ e / length ** 2, e)
        width = min(width, float(np.linalg.norm(perpendicular, axis=1).max()))
    return width


def _twist_ratio(P):
    """Largest corner distance of the polygon P (k, 3) from its least-squares plane, over
    its largest corner distance."""
    C = P - P.mean(axis=0)
    normal = np.linalg.svd(C)[2][-1]
    return float(np.abs(C @ normal).max() / np.linalg.norm(P[:, None] - P[None], axis=2).max())


def _unit(v):
    return v / np.linalg.norm(v)


def _vector_area(P):
    return 0.5 * np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0)


def _is_simple_about(P, normal):
    """Whether the polygon P (k, 3), seen along `normal`, is simple and counter-clockwise."""
    e1 = P[1] - P[0]
    e1 = e1 - (e1 @ normal) * normal
    if np.linalg.norm(e1) == 0:
        return False
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    Q = P - P.mean(axis=0)
    return is_simple_polygon(np.c_[Q @ e1, Q @ e2])


class _Mesh:
    """Faces as lists with the vertex -> faces map and boundary flags, for local edits."""

    def __init__(self, mesh, collinear_tolerance):
        self.V = mesh.V
        self.collinear_tolerance = collinear_tolerance
        self.faces = mesh.faces()
        self.vertex_faces = [set() for _ in range(len(self.V))]
        for f, loop in enumerate(self.faces):
            for x in loop:
                self.vertex_faces[x].add(f)
        count = {}
        for loop in self.faces:
            for x, y in zip(loop, loop[1:] + loop[:1]):
                key = (min(x, y), max(x, y))
                count[key] = count.get(key, 0) + 1
        if any(c > 2 for c in count.values()):
            raise InvalidMeshError("the panel mesh has an edge with more than two faces")
        self.boundary_next = {}   # boundary vertex -> next one along the boundary
        for loop in self.faces:
            for x, y in zip(loop, loop[1:] + loop[:1]):
                if count[(min(x, y), max(x, y))] == 1:
                    self.boundary_next[x] = y
        self.on_boundary = np.zeros(len(self.V), dtype=bool)
        self.on_boundary[list(self.boundary_next)] = True
        self.corner = np.zeros(len(self.V), dtype=bool)
        self.boundary_previous = {y: x for x, y in self.boundary_next.items()}
        cos_limit = math.cos(math.radians(BOUNDARY_CORNER_DEG))
        for x, y in self.boundary_next.items():
            d0, d1 = self.V[x] - self.V[self.boundary_previous[x]], self.V[y] - self.V[x]
            self.corner[x] = d0 @ d1 < cos_limit * np.linalg.norm(d0) * np.linalg.norm(d1)

    def boundary_corners_allowed(self, new, old, leaving):
        """At most two corners of the face `new` on curved stretches of the boundary or at
        shell corners (or no more than `old` had); corners on straight stretches are free,
        and so are those in `leaving` (left in this face only: dissolved at the end)."""
        def fixed(loop, skip=()):
            return sum(1 for x in loop if self.on_boundary[x] and x not in skip and
                       (self.corner[x] or self.on_curved_boundary(x)))
        return fixed(new, leaving) <= max(2, fixed(old))

    def on_curved_boundary(self, x):
        """Whether the boundary turns at x: farther than the collinear tolerance from the
        chord of its two boundary neighbours."""
        return self.chord_distance(x) > self.collinear_tolerance

    def is_boundary_edge(self, x, y):
        return self.boundary_next.get(x) == y or self.boundary_previous.get(x) == y

    def neighbours(self, x):
        out = set()
        for f in self.vertex_faces[x]:
            loop = self.faces[f]
            c = loop.index(x)
            out.update((loop[c - 1], loop[(c + 1) % len(loop)]))
        return out

    def collapse(self, gone, kept, max_twist=MAX_TWIST_RATIO, twist_growth=TWIST_GROWTH):
        """Replace vertex `gone` by its neighbour `kept` if that keeps the mesh valid (module
        docstring; no changed panel twisted by more than max_twist of its size or
        twist_growth times its twist before); returns whether it did."""
        shared = self.vertex_faces[gone] & self.vertex_faces[kept]
        removed_third = set()
        for f in shared:
            loop = self.faces[f]
            a, b = loop.index(gone), loop.index(kept)
            if (a - b) % len(loop) not in (1, len(loop) - 1):
                return False   # both in one face but not as an edge: the face would pinch
            if len(loop) == 3:
                removed_third.add(loop[3 - a - b])
        if self.neighbours(gone) & self.neighbours(kept) - removed_third - {gone, kept}:
            return False       # a common neighbour off the collapsed faces: non-manifold
        if self.on_boundary[gone] and self.boundary_next.get(gone) != kept and \
                self.boundary_next.get(kept) != gone:
            return False       # two boundary vertices not along the boundary: a pinch
        leaving = set()
        for w in removed_third:  # a triangle with its three edges on the boundary
            if self.is_boundary_edge(gone, w) and self.is_boundary_edge(kept, w):
                return False
            remaining = [f for f in self.vertex_faces[w] if f not in shared]
            if self.on_boundary[w] and not self.corner[w] and len(remaining) == 1:
                leaving.add(w)
        new_faces = {}
        for f in self.vertex_faces[gone]:
            loop = self.faces[f]
            if f in shared:
                new = [x for x in loop if x != gone]
                if len(new) < 3:
                    new_faces[f] = None
                    continue
            else:
                new = [kept if x == gone else x for x in loop]
            P_old, P_new = self.V[loop], self.V[new]
            normal = _vector_area(P_old)
            if np.linalg.norm(normal) == 0:
                return False
            normal /= np.linalg.norm(normal)
            if _vector_area(P_new) @ normal <= 0 or not _is_simple_about(P_new, normal):
                return False
            if not self.boundary_corners_allowed(new, loop, leaving):
                return False
            if _twist_ratio(P_new) > max(max_twist, twist_growth * _twist_ratio(P_old)):
                return False
            new_faces[f] = new
        old_faces = {f: self.faces[f] for f in new_faces}
        self._replace_faces(new_faces)
        # A face that disappears can leave a vertex between two fans that touch only there
        # (a bowtie on the holes shell): such a collapse is undone.
        touched = {x for f in new_faces for loop in (old_faces[f], new_faces[f]) if loop
                   for x in loop}
        if not all(self._is_single_fan(x) for x in touched):
            self._replace_faces(old_faces)
            return False
        if self.on_boundary[gone]:
            before, after = self.boundary_previous.pop(gone), self.boundary_next.pop(gone)
            if after == kept:
                self.boundary_next[before], self.boundary_previous[kept] = kept, before
            else:
                self.boundary_next[kept], self.boundary_previous[after] = after, kept
        self.on_boundary[gone] = False
        return True

    def _replace_faces(self, new_faces):
        """Set self.faces[f] = new (None: removed) for each item, with vertex_faces."""
        for f, new in new_faces.items():
            for x in self.faces[f] or ():
                self.vertex_faces[x].discard(f)
            self.faces[f] = new
            for x in new or ():
                self.vertex_faces[x].add(f)

    def _is_single_fan(self, x):
        """Whether the faces around x form one fan: each reachable from any other across
        edges that end at x."""
        faces = list(self.vertex_faces[x])
        if len(faces) <= 1:
            return True
        by_neighbour = {}
        for f in faces:
            loop = self.faces[f]
            c = loop.index(x)
            for y in (loop[c - 1], loop[(c + 1) % len(loop)]):
                by_neighbour.setdefault(y, []).append(f)
        reached, stack = {faces[0]}, [faces[0]]
        while stack:
            loop = self.faces[stack.pop()]
            c = loop.index(x)
            for y in (loop[c - 1], loop[(c + 1) % len(loop)]):
                for g in by_neighbour[y]:
                    if g not in reached:
                        reached.add(g)
                        stack.append(g)
        return len(reached) == len(faces)

    def dissolve_two_edge_vertices(self):
        """Drop the vertices that the collapses left with two edges from their faces, as the
        extraction does: an interior one joins two panels along a kinked edge, which makes
        them coplanar; a boundary one (not a shell corner) is in one panel only. Returns how
        many were dropped."""
        dropped = 0
        for x in range(len(self.V)):
            faces = self.vertex_faces[x]
            ends = self.neighbours(x)
            if not faces or len(ends) != 2 or \
                    len(faces) != (1 if self.on_boundary[x] else 2) or self.corner[x]:
                continue
            a, b = ends
            if b in self.neighbours(a):
                continue   # the new edge a-b is one already: it would get three faces
            new = {f: [y for y in self.faces[f] if y != x] for f in faces}
            if any(len(loop) < 3 for loop in new.values()):
                continue
            if not all(_is_simple_about(self.V[loop], _unit(_vector_area(self.V[self.faces[f]])))
                       for f, loop in new.items()):
                continue
            for f, loop in new.items():
                self.faces[f] = loop
            self.vertex_faces[x] = set()
            if self.on_boundary[x]:
                before, after = self.boundary_previous.pop(x), self.boundary_next.pop(x)
                self.boundary_next[before], self.boundary_previous[after] = after, before
                self.on_boundary[x] = False
            dropped += 1
        return dropped

    def collapse_candidates(self, loop, max_length, max_along=None):
        """(length, (gone, kept)) for the edges of the face `loop` that may be collapsed,
        shortest first: an edge from an interior vertex to a boundary vertex no longer than
        max_length (the interior end goes), or one along the boundary (the end that is not a
        shell corner goes). Edges along the boundary are offered up to max_along with either
        end going (each end that is not a shell corner), or, with max_along None, up to
        max_length with only the first such end in the face's order."""
        candidates = []
        for x, y in zip(loop, loop[1:] + loop[:1]):
            length = float(np.linalg.norm(self.V[x] - self.V[y]))
            bx, by = self.on_boundary[x], self.on_boundary[y]
            if bx != by:      # snap the interior end onto the boundary
                if length <= max_length:
                    candidates.append((length, (y, x) if bx else (x, y)))
            elif bx and by and self.is_boundary_edge(x, y):
                if length > (max_length if max_along is None else max_along):
                    continue
                ends = [(a, b) for a, b in ((x, y), (y, x)) if not self.corner[a]]
                candidates.extend((length, e) for e in
                                  (ends if max_along is not None else ends[:1]))
        return sorted(candidates)

    def effective_corners(self, loop, faces_of):
        """Corners of the face `loop` once the boundary vertices that are in no other face
        (faces_of(x): the faces holding x) and not shell corners are dissolved."""
        return len(loop) - sum(1 for x in loop if self.on_boundary[x] and not self.corner[x]
                               and len(faces_of(x)) == 1)

    def quad_gain(self, gone, kept):
        """(change in the number of panels that are not quads, largest corner distance of the
        changed panels before, after) should `gone` be replaced by `kept`, counting the
        corners as they are once dissolved (effective_corners); no check made."""
        shared = self.vertex_faces[gone] & self.vertex_faces[kept]
        new = {}
        for f in self.vertex_faces[gone]:
            loop = self.faces[f]
            loop = [x for x in loop if x != gone] if f in shared else \
                [kept if x == gone else x for x in loop]
            new[f] = loop if len(loop) >= 3 else None
        removed = {f for f, loop in new.items() if loop is None}

        def faces_after(x):
            faces = self.vertex_faces[x] | (self.vertex_faces[gone] if x == kept else set())
            return faces - removed

        before = sum(self.effective_corners(self.faces[f], self.vertex_faces.__getitem__) != 4
                     for f in new)
        after = sum(self.effective_corners(loop, faces_after) != 4
                    for loop in new.values() if loop is not None)

        def span(loops):
            return max((float(np.linalg.norm(self.V[loop][:, None] - self.V[loop][None],
                                             axis=2).max()) for loop in loops if loop),
                       default=0.0)
        return after - before, span(self.faces[f] for f in new), span(new.values())

    def make_boundary_quads(self, max_snap, max_span):
        """One pass of collapses that turn boundary panels that are not quads into quads
        (module docstring): per such panel, the first of its collapse candidates (interior
        ends moved at most max_snap, edges along the boundary of any length) that lowers the
        number of panels that are not quads, leaves no changed panel wider than max_span
        (or than it was) and passes collapse's checks with QUAD_TWIST_RATIO and no twist
        growth; most quads gained first, then the shortest. Returns how many collapses were
        made."""
        made = 0
        for f in range(len(self.faces)):
            loop = self.faces[f]
            if loop is None or not self.on_boundary[loop].any() or \
                    self.effective_corners(loop, self.vertex_faces.__getitem__) == 4:
                continue
            ranked = []
            for length, (gone, kept) in self.collapse_candidates(loop, max_snap, math.inf):
                gain, span_before, span_after = self.quad_gain(gone, kept)
                if gain < 0 and span_after <= max(max_span, span_before):
                    ranked.append((gain, length, gone, kept))
            for _, _, gone, kept in sorted(ranked):
                if self.collapse(gone, kept, QUAD_TWIST_RATIO, 1.0):
                    made += 1
                    break
        return made

    def is_crossed(self, f):
        """Whether face f crosses itself seen along its own normal (vector area)."""
        loop = self.faces[f]
        if loop is None:
            return False
        normal = _vector_area(self.V[loop])
        size = np.linalg.norm(normal)
        return size == 0 or not _is_simple_about(self.V[loop], normal / size)

    def uncross_boundary_panel(self, f, max_snap):
        """Collapses along the boundary that make the boundary panel f simple (module
        docstring): its boundary edges, shortest first, either end going (a shell corner
        only if no other collapse is made and it lies within max_snap of its boundary
        neighbours' chord), each under collapse's checks (which ask every changed panel to
        be simple); repeated while f crosses itself and some collapse is made. Returns the
        number of collapses made, and whether f is simple now."""
        made = 0
        while self.is_crossed(f):
            loop = self.faces[f]
            edges = sorted((float(np.linalg.norm(self.V[x] - self.V[y])), x, y)
                           for x, y in zip(loop, loop[1:] + loop[:1])
                           if self.boundary_next.get(x) == y)
            moves = [(gone, kept) for _, x, y in edges for gone, kept in ((x, y), (y, x))]
            plain = [(g, k) for g, k in moves if not self.corner[g]]
            corners = [(g, k) for g, k in moves if self.corner[g] and
                       self.chord_distance(g) <= max_snap]
            if not any(self.collapse(gone, kept) for gone, kept in plain + corners):
                return made, False
            made += 1
        return made, True

    def chord_distance(self, x):
        """Distance of the boundary vertex x from the chord of its boundary neighbours."""
        a, b = self.V[self.boundary_previous[x]], self.V[self.boundary_next[x]]
        axis, rel = b - a, self.V[x] - a
        return float(np.linalg.norm(rel - (rel @ axis) / (axis @ axis) * axis))

    def short_edges(self, min_edge):
        """The faces with an edge that has an end on the boundary and is shorter than
        min_edge."""
        out = []
        for f, loop in enumerate(self.faces):
            if loop is None:
                continue
            for x, y in zip(loop, loop[1:] + loop[:1]):
                if (self.on_boundary[x] or self.on_boundary[y]) and \
                        float(np.linalg.norm(self.V[x] - self.V[y])) < min_edge:
                    out.append(f)
                    break
        return out

    def is_sliver(self, f, min_width):
        loop = self.faces[f]
        return loop is not None and bool(self.on_boundary[loop].any()) and \
            panel_width(self.V[loop]) < min_width


def remove_boundary_slivers(mesh, panel_size, face=None, barycentric=None,
                            min_width_ratio=MIN_WIDTH_RATIO, max_snap_ratio=MAX_SNAP_RATIO,
                            min_edge_ratio=MIN_EDGE_RATIO, max_span_ratio=MAX_SPAN_RATIO):
    """The PolygonMesh `mesh` without boundary panels narrower than min_width_ratio x
    panel_size nor edges with a boundary end shorter than min_edge_ratio x panel_size, and
    with its trimmed boundary polygons made quads where a collapse can (no panel made wider
    than max_span_ratio x panel_size), by edge collapses (module docstring). face,
    barycentric: the vertices' points on the input surface, returned for the kept vertices.
    Returns a SliverCleanup.
    Raises InvalidMeshError for a mesh with an edge in more than two faces, ValueError for
    a panel size that is not a positive length."""
    if not isinstance(mesh, PolygonMesh):
        raise TypeError(f"mesh must be a PolygonMesh, got {type(mesh).__name__}")
    if not (isinstance(panel_size, (int, float, np.floating, np.integer)) and
            math.isfinite(panel_size) and panel_size > 0):
        raise ValueError(f"panel_size must be a positive length, got {panel_size!r}")
    min_width = min_width_ratio * panel_size
    max_snap = max_snap_ratio * panel_size
    work = _Mesh(mesh, COLLINEAR_RATIO * panel_size)
    collapsed = 0
    for _ in range(MAX_PASSES):
        slivers = [f for f in range(len(work.faces)) if work.is_sliver(f, min_width)]
        progress = False
        for f in sorted(slivers, key=lambda f: panel_width(work.V[work.faces[f]])):
            while work.is_sliver(f, min_width):
                for _, (gone, kept) in work.collapse_candidates(work.faces[f], max_snap):
                    if work.collapse(gone, kept):
                        collapsed += 1
                        progress = True
                        break
                else:
                    break
        if not progress:
            break
    min_edge = min_edge_ratio * panel_size
    for _ in range(MAX_PASSES):
        progress = False
        for f in work.short_edges(min_edge):
            if work.faces[f] is None:
                continue
            for length, (gone, kept) in work.collapse_candidates(work.faces[f], min_edge):
                if length < min_edge and work.collapse(gone, kept):
                    collapsed += 1
                    progress = True
                    break
        if not progress:
            break
    quad_collapses = dissolved = 0
    for _ in range(MAX_PASSES):   # a dissolved vertex can make the next collapse a gain
        made = work.make_boundary_quads(max_snap, max_span_ratio * panel_size)
        quad_collapses += made
        dissolved += work.dissolve_two_edge_vertices()
        if not made:
            break
    crossed = [f for f in range(len(work.faces)) if work.faces[f] is not None and
               work.on_boundary[work.faces[f]].any() and work.is_crossed(f)]
    uncrossed = 0
    for f in crossed:
        made, simple = work.uncross_boundary_panel(f, max_snap)
        collapsed += made
        uncrossed += simple
    collapsed += quad_collapses
    kept_faces = [loop for loop in work.faces if loop is not None]
    used = np.zeros(len(mesh.V), dtype=bool)
    for loop in kept_faces:
        used[loop] = True
    kept_vertices = np.flatnonzero(used)
    new_index = -np.ones(len(mesh.V), dtype=np.int64)
    new_index[kept_vertices] = np.arange(len(kept_vertices))
    cleaned = PolygonMesh.from_faces(mesh.V[kept_vertices],
                                     [new_index[loop].tolist() for loop in kept_faces])
    if not _is_manifold(cleaned):
        # Each collapse's local checks keep the mesh a manifold; should they miss a case, the
        # panels are returned as they came (fabrication cuts a sliver flush or square).
        warnings.warn("the boundary cleanup would have made the panel mesh non-manifold: "
                      "the panels are kept as the extraction made them", stacklevel=2)
        work, kept_vertices = _Mesh(mesh, COLLINEAR_RATIO * panel_size), np.arange(len(mesh.V))
        cleaned, collapsed, dissolved, quad_collapses, uncrossed = mesh, 0, 0, 0, 0
    removed = mesh.face_count - cleaned.face_count
    cut, polygons_cut, groups_cut = quadrangulate_boundary_polygons(cleaned, panel_size)
    if cut is not cleaned and not _is_manifold(cut):   # its checks keep it manifold; should
        polygons_cut = groups_cut = 0                   # they miss a case, no cut is kept
    else:
        cleaned = cut
    left = sum(work.is_sliver(f, min_width) for f in range(len(work.faces)))
    short_left = len(work.short_edges(min_edge))
    return SliverCleanup(
        mesh=cleaned,
        face=None if face is None else np.asarray(face)[kept_vertices],
        barycentric=None if barycentric is None else np.asarray(barycentric)[kept_vertices],
        kept_vertices=kept_vertices, collapsed_vertices=collapsed, dissolved_vertices=dissolved,
        quad_collapses=quad_collapses,
        polygons_cut=polygons_cut, groups_cut=groups_cut, removed_faces=removed,
        slivers_left=int(left),
        short_edges_left=short_left, crossed_fixed=uncrossed,
        crossed_left=sum(work.is_crossed(f) for f in range(len(work.faces))))
