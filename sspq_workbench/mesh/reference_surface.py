"""The smooth reference surface of a coarse shell: interpolating Loop subdivision.

    from sspq_workbench.mesh.reference_surface import reference_surface
    ref = reference_surface(V, F, panel_size=800.0)        # mm, like V
    ref.V, ref.F        # fine triangle mesh, every vertex on the smooth limit surface
    ref.levels          # subdivision steps taken (0: the input itself)

A thrust network's equilibrium is carried by its vertices, not its facets; the shell the
designer means is a smooth surface through those vertices. This is Loop's subdivision
surface made interpolating: control points C are solved from one sparse linear system
L C = V, L being Loop's limit-position masks on the input's connectivity, so that the limit
surface passes through every input vertex (Halstead, Kass and DeRose 1993 did the same for
Catmull-Clark). C is then subdivided `levels` times and every vertex pushed to its limit
position: a fine triangle mesh whose vertices lie on the limit surface and which passes
through the input's vertices (to rounding, ~1e-13 of the span).

Rules (Loop 1987; boundary and corner rules of Hoppe et al. 1994):
  interior vertex of valence n:   (1 - n b) v + b sum(ring),  b = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n
  interior edge:                  3/8 (ends) + 1/8 (the two opposite vertices)
  boundary vertex:                3/4 v + 1/8 (its two boundary neighbours)
  boundary edge:                  1/2 (ends)
  corner:                         stays (a boundary vertex where the boundary turns by more
                                  than CORNER_ANGLE_DEG, or where two boundary loops meet)
  limit, interior:                (1 - n x) v + x sum(ring),  x = 1 / (3 / (8 b) + n)
  limit, boundary:                2/3 v + 1/6 (its two boundary neighbours)
So the boundary is the cubic B-spline through the input's boundary vertices, kept sharp at
its corners (supports at the corners of a vault). Crease edges of the input
(sspq_workbench.mesh.crease_edges: the groins of a cross vault) take the boundary rules too
(Hoppe et al.'s sharp edges): the surface is a cubic B-spline along them and meets itself
there at an angle instead of rounding the crease into a strip of very high curvature; a
vertex where creases meet each other or the boundary is a corner, and so is a crease's free
end inside the surface (C0 at that point only).

Levels: an input whose mean edge is longer than panel_size / COARSE_EDGE_RATIO (facets
about the panel size) gets the number of steps (at least one) that brings the mean edge
nearest to panel_size / EDGE_RATIO on a log scale (h / 4.2 to h / 2.1: each further step
makes the map 4x larger and slower for no better panels), but no more than keep the fine
mesh within MAX_FACES triangles (each step has 4x the faces); a finer input gets 0 steps and is its own
reference (its facets are already small against the panels, and the interpolant's curvature
ripple then costs more than the facets' creases).
Limits: like every uniform interpolating scheme it ripples where the vertices are unevenly
spaced, and through a coarse thrust network it keeps the network's own vertex-scale
undulation; figures, and why Loop rather than the modified butterfly:
docs/benchmarks/reference_surface.md.
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .crease_edges import crease_edges
from .mesh_arrays import as_triangle_mesh
from .polygon_mesh import check_coordinate_range

SURFACES = ("smooth", "facets")
COARSE_EDGE_RATIO = 1.5     # an input whose mean edge exceeds panel_size / this is coarse
EDGE_RATIO = 3.0            # a coarse input is refined to a mean edge of about panel_size / this
MAX_FACES = 200_000         # the fine mesh never exceeds this (or the input's own count)
CORNER_ANGLE_DEG = 50.0     # a boundary turning more than this at a vertex is a corner


@dataclass(frozen=True)
class ReferenceSurface:
    """V, F: the fine triangle mesh on the limit surface (the input's length unit);
    input_V, input_F: the input mesh (its facets); levels: subdivision steps (0: V, F is the
    input); corners: input vertices kept as sharp boundary corners; surface: "smooth" or
    "facets" (then V, F is the input and levels is 0); creases, fine_creases: the input's
    crease edges (kept sharp) and the edges of V, F along them, vertex pairs i < j;
    rounded_V: the same fine mesh on the interpolating surface that rounds the creases (V
    where there are none), on which the field and the map are made: its directions are
    defined across a crease, and a panel corner at (face, barycentric) of it is placed at
    the same (face, barycentric) of V."""

    V: np.ndarray
    F: np.ndarray
    input_V: np.ndarray
    input_F: np.ndarray
    levels: int
    corners: np.ndarray
    surface: str
    creases: np.ndarray        # (k, 2) crease edges of the input (crease_edges), kept sharp
    fine_creases: np.ndarray   # (j, 2) the edges of V, F along them
    rounded_V: np.ndarray      # V on the surface with the creases rounded (same F)

    def scaled(self, factor):
        """The same surface with every length multiplied by factor (the scheme is linear)."""
        return ReferenceSurface(self.V * factor, self.F, self.input_V * factor, self.input_F,
                                self.levels, self.corners, self.surface, self.creases,
                                self.fine_creases, self.rounded_V * factor)


def reference_surface(V, F, panel_size, surface="smooth", max_faces=MAX_FACES):
    """The reference surface of the triangle mesh (V, F) for panels of `panel_size` (same
    length unit): surface="smooth" is the interpolating Loop surface of the module docstring,
    "facets" the input itself. Raises InvalidMeshError for an unusable mesh, ValueError for
    a bad option."""
    if surface not in SURFACES:
        raise ValueError(f"surface must be one of {', '.join(SURFACES)}, got {surface!r}")
    V, F = as_triangle_mesh(V, F)
    check_coordinate_range(V)
    from .._native import helper
    helper.validate_mesh(V, F)
    if surface == "facets":
        none = np.empty((0, 2), dtype=np.int64)
        return ReferenceSurface(V, F, V, F, 0, np.empty(0, dtype=np.int64), surface, none, none,
                                V)
    levels = subdivision_levels(V, F, panel_size, max_faces)
    corners = boundary_corners(V, F)
    creases = crease_edges(V, F)
    if levels == 0:
        return ReferenceSurface(V, F, V, F, 0, corners, surface, creases, creases, V)
    fine_V, fine_F, fine_creases = _subdivided(V, F, levels, corners, creases)
    rounded_V = _subdivided(V, F, levels, corners, creases, sharp=False)[0] if len(
        creases) else fine_V
    return ReferenceSurface(fine_V, fine_F, V, F, levels, corners, surface, creases,
                            fine_creases, rounded_V)


def subdivision_levels(V, F, panel_size, max_faces=MAX_FACES):
    """The number of Loop steps for panels of panel_size (module docstring)."""
    edge = float(np.linalg.norm(V[F] - V[F[:, [1, 2, 0]]], axis=2).mean())
    if edge <= panel_size / COARSE_EDGE_RATIO:
        return 0
    wanted = max(1, math.floor(math.log2(edge * EDGE_RATIO / panel_size) + 0.5))
    allowed = 0
    while len(F) * 4 ** (allowed + 1) <= max_faces:
        allowed += 1
    return min(wanted, allowed)


def parent_faces(face_count, levels, fine_face_count):
    """(fine_face_count,) the input face each face of a `levels`-step subdivision of a mesh
    of face_count faces lies in (each step puts the 4 children of face f at f + i m)."""
    return np.arange(fine_face_count) % face_count


def interpolating_loop(V, F, levels, corners=None, creases=None):
    """(V', F'): the Loop surface through the vertices of (V, F), sampled by `levels`
    subdivision steps with every vertex at its limit position; the first len(V) vertices of
    V' are the input's (equal to rounding). corners: boundary vertices kept sharp (default
    boundary_corners); creases: (k, 2) interior edges kept sharp (default none)."""
    return _subdivided(V, F, levels, corners, creases)[:2]


def _subdivided(V, F, levels, corners, creases, sharp=True):
    """interpolating_loop's (V', F') and the edges of F' along the creases, (k, 2) i < j;
    sharp=False rounds the creases (they are only followed)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    if corners is None:
        corners = boundary_corners(V, F)
    topology = _Topology(F, corners, creases, sharp)
    # Solve about the centroid, in units of the span: the residual is relative.
    centre, span = V.mean(axis=0), float(np.ptp(V, axis=0).max()) or 1.0
    limit = topology.limit_matrix().tocsc()
    solve = spla.splu(limit)
    C = solve.solve((V - centre) / span)
    C += solve.solve((V - centre) / span - limit @ C)  # one step of iterative refinement
    for _ in range(levels):
        subdivision, F = topology.subdivision_matrix()
        C = subdivision @ C
        topology = _Topology(F, topology.corner_mask_after_split(),
                             topology.creases_after_split(), sharp)
    fine = topology.limit_matrix() @ C
    return fine * span + centre, F.astype(np.int32), topology.crease_edges()


def boundary_corners(V, F):
    """Boundary vertices of (V, F) kept sharp: where the boundary polyline turns by more than
    CORNER_ANGLE_DEG, or where more than two boundary edges meet. (k,) int64, sorted."""
    F = np.asarray(F, dtype=np.int64)
    edges = _boundary_edges(F)
    if len(edges) == 0:
        return np.empty(0, dtype=np.int64)
    count = np.bincount(edges.ravel(), minlength=len(V))
    corner = count > 2
    ok = np.flatnonzero(count == 2)
    # With a consistent orientation each boundary vertex has one edge in and one out.
    incoming = np.full(len(V), -1)
    outgoing = np.full(len(V), -1)
    incoming[edges[:, 1]] = edges[:, 0]
    outgoing[edges[:, 0]] = edges[:, 1]
    a = V[ok] - V[incoming[ok]]
    b = V[outgoing[ok]] - V[ok]
    cos = np.einsum("ij,ij->i", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    corner[ok[cos < math.cos(math.radians(CORNER_ANGLE_DEG))]] = True
    return np.flatnonzero(corner)


def _boundary_edges(F):
    """(b, 2) directed boundary edges (as in their faces) of the triangles F."""
    half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    _, inverse, counts = _unique_edges(half)
    return half[counts[inverse] == 1]


def _edge_mask(edges, pairs):
    """(e,) bool: which rows of the sorted unique edges (e, 2) are among the vertex pairs
    `pairs` (k, 2), in either order (None: none)."""
    if pairs is None or len(pairs) == 0:
        return np.zeros(len(edges), dtype=bool)
    pairs = np.sort(np.asarray(pairs, dtype=np.int64), axis=1)
    base = int(max(edges.max(), pairs.max())) + 1
    return np.isin(edges[:, 0] * base + edges[:, 1], pairs[:, 0] * base + pairs[:, 1])


def _unique_edges(half):
    """(edges (e, 2) sorted, inverse (h,), counts (e,)) of the directed edges `half` (h, 2),
    an edge being its unordered vertex pair (integer keys: far faster than rows)."""
    low, high = np.minimum(half[:, 0], half[:, 1]), np.maximum(half[:, 0], half[:, 1])
    base = int(high.max()) + 1
    keys, inverse, counts = np.unique(low * base + high, return_inverse=True,
                                      return_counts=True)
    return np.column_stack((keys // base, keys % base)), inverse.ravel(), counts


class _Topology:
    """Edges of a triangle mesh and the Loop masks on it."""

    def __init__(self, F, corners, creases=None, sharp=True):
        F = np.asarray(F, dtype=np.int64)
        self.F = F
        self.n = int(F.max()) + 1
        half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])      # (3m, 2)
        opposite = np.concatenate([F[:, 2], F[:, 0], F[:, 1]])
        self.edges, inverse, counts = _unique_edges(half)
        self.half_edge = inverse                       # half-edge -> edge
        self.opposite = opposite
        self.edge_boundary = counts == 1
        self.edge_crease = _edge_mask(self.edges, creases)
        # Sharp edges (boundary, and crease unless sharp is False) take the curve rules.
        self.edge_sharp = self.edge_boundary | (self.edge_crease if sharp else False)
        boundary_count = np.bincount(self.edges[self.edge_boundary].ravel(), minlength=self.n)
        sharp_count = np.bincount(self.edges[self.edge_sharp].ravel(), minlength=self.n)
        corner = np.zeros(self.n, dtype=bool)
        corner[np.asarray(corners, dtype=np.int64)] = True
        # A crease meeting the boundary or another crease makes a corner, and so does its
        # free end inside (a dart): with the smooth rule there the limit masks would not be
        # those of the subdivision, and the surface would miss that input vertex.
        crease_count = sharp_count - boundary_count
        self.corner = corner | (boundary_count > 2) | (sharp_count > 2) | (crease_count == 1)
        self.on_curve = (sharp_count == 2) | (boundary_count > 0)
        self.valence = np.bincount(self.edges.ravel(), minlength=self.n)

    def corner_mask_after_split(self):
        """Corner vertex indices of the subdivided mesh (old vertices keep their index)."""
        return np.flatnonzero(self.corner)

    def creases_after_split(self):
        """(k, 2) crease edges of the subdivided mesh: both halves of every crease edge."""
        e = np.flatnonzero(self.edge_crease)
        mid = self.n + e
        return np.concatenate([np.column_stack((self.edges[e, 0], mid)),
                               np.column_stack((mid, self.edges[e, 1]))])

    def crease_edges(self):
        """(k, 2) int64: the crease edges of this mesh, i < j, sorted."""
        return self.edges[self.edge_crease]

    def _vertex_masks(self, centre_weight, ring_weight, boundary_centre, boundary_ring):
        """Sparse (n, n) matrix: interior vertex i -> centre_weight[i] i + ring_weight[i] per
        neighbour; vertex on a boundary or crease curve -> boundary_centre i + boundary_ring
        per neighbour along the curve; corner -> i."""
        e0, e1 = self.edges[:, 0], self.edges[:, 1]
        interior = ~self.on_curve & ~self.corner
        smooth_curve = self.on_curve & ~self.corner
        rows, cols, vals = [], [], []
        # interior rings: both directions of every edge
        for a, b in ((e0, e1), (e1, e0)):
            keep = interior[a]
            rows.append(a[keep]), cols.append(b[keep]), vals.append(ring_weight[a[keep]])
            keep = smooth_curve[a] & self.edge_sharp
            rows.append(a[keep]), cols.append(b[keep])
            vals.append(np.full(int(keep.sum()), boundary_ring))
        centre = np.where(interior, centre_weight, np.where(smooth_curve, boundary_centre, 1.0))
        rows.append(np.arange(self.n)), cols.append(np.arange(self.n)), vals.append(centre)
        return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(self.n, self.n))

    def _beta(self):
        n = np.maximum(self.valence, 1).astype(np.float64)
        return (5.0 / 8.0 - (3.0 / 8.0 + 0.25 * np.cos(2.0 * np.pi / n)) ** 2) / n

    def limit_matrix(self):
        """(n, n) Loop limit-position masks."""
        n = self.valence.astype(np.float64)
        chi = 1.0 / (3.0 / (8.0 * self._beta()) + n)
        return self._vertex_masks(1.0 - n * chi, chi, 2.0 / 3.0, 1.0 / 6.0)

    def subdivision_matrix(self):
        """(S, F'): the (n + edges, n) Loop subdivision matrix and the 4m triangles of the
        subdivided mesh (vertex n + e is the point of edge e)."""
        beta = self._beta()
        vertex = self._vertex_masks(1.0 - self.valence * beta, beta, 0.75, 0.125)
        e = len(self.edges)
        # Edge points: 3/8 per end and 1/8 per opposite vertex (interior), 1/2 per end (boundary
        # and crease).
        ends = np.where(self.edge_sharp, 0.5, 0.375)
        rows = [np.arange(e), np.arange(e)]
        cols = [self.edges[:, 0], self.edges[:, 1]]
        vals = [ends, ends]
        inner = ~self.edge_sharp[self.half_edge]
        rows.append(self.half_edge[inner]), cols.append(self.opposite[inner])
        vals.append(np.full(int(inner.sum()), 0.125))
        edge = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(e, self.n))
        m = len(self.F)
        mid = self.n + self.half_edge.reshape(3, m).T   # (m, 3): points of edges 01, 12, 20
        a, b, c = self.F[:, 0], self.F[:, 1], self.F[:, 2]
        ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
        fine = np.concatenate([np.column_stack(t) for t in
                               ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))])
        return sp.vstack([vertex, edge]).tocsr(), fine
