"""Quad extraction from a seamless integer-grid map (algorithm notes Sec. 6): the polygon mesh
whose edges are the integer iso-lines of (s, t) and the surface boundary.

Method (a per-triangle arrangement, stitched along the edges, as Directional's mesher, but
with the snapped floating-point values of integer_grid_map instead of exact rationals):
1. Per mesh edge, once, in the chart of its lower-index face: the points where an integer
   iso-line of s or t crosses it strictly between its ends, merged into one grid point where
   both are integer there. The other face reads them through the edge's transition
   (x_g = R^p x_f + T, T rounded to integers), so both sides name the same nodes.
2. Per triangle, in its chart, every integer iso-line s = k (and t = k) that meets it in a
   segment: its two ends (mesh vertices on the line, or crossing nodes of step 1), the grid
   points strictly inside (nodes of that triangle), chained into graph edges. An iso-line
   along a mesh edge runs through that edge's nodes (both faces give it; edges are merged).
3. The mesh boundary, split at its crossing nodes, joins the graph; all boundary vertices are
   nodes.
4. Faces: at every node the edges are ordered counter-clockwise about the surface normal
   (node positions projected onto the tangent plane); each half-edge's successor is the edge
   just clockwise of its reverse. Faces that run along the boundary backwards are the outside
   and are dropped. Interior nodes with two edges (a line passing through a mesh vertex or
   edge) are dropped from the faces; trimmed boundary faces keep the boundary vertices where
   the boundary turns by more than BOUNDARY_CORNER_DEG (elsewhere the trimmed edge is a
   chord of the boundary).
Every output vertex lies on the input surface: it is a barycentric point of an input triangle
(face, three weights). Faces are oriented like the input (counter-clockwise about its normals).
Units: positions in model units; (s, t) in panels.
"""

from dataclasses import dataclass
import math

import numpy as np

from .integer_grid_map import ROTATIONS

GRID_TOLERANCE = 1e-7  # other coordinate this close to an integer at a crossing: a grid point
BOUNDARY_CORNER_DEG = 15.0  # boundary vertices turning less than this are dropped from faces


@dataclass(frozen=True)
class ExtractedMesh:
    V: np.ndarray            # (k, 3) vertex positions
    faces: list              # lists of vertex indices, counter-clockwise
    face: np.ndarray         # (k,) input triangle holding each vertex
    barycentric: np.ndarray  # (k, 3) its barycentric coordinates in that triangle
    on_boundary: np.ndarray  # (k,) bool
    dropped_faces: int       # graph faces that could not be kept (fold-overs)


def _map_label(label, p, T):
    """Integer labels (s or None, t or None) of a point, from one chart to the next."""
    s, t = label
    if p == 0:
        ns, nt = s, t
    elif p == 1:
        ns, nt = t, (None if s is None else -s)
    elif p == 2:
        ns, nt = (None if s is None else -s), (None if t is None else -t)
    else:
        ns, nt = (None if t is None else -t), s
    return (None if ns is None else ns + T[0], None if nt is None else nt + T[1])


def extract_quads(V, F, across, twin, matching, uv):
    """The polygon mesh of the integer iso-lines (see the module docstring).

    V (n, 3), F (m, 3); across, twin (m, 3) the adjacency (cut_graph); matching (m, 3) the
    combed matching; uv (m, 3, 2) the snapped integer-grid map per corner.
    Returns an ExtractedMesh.
    """
    m = len(F)
    node_of = {}
    node_face, node_bary = [], []

    def node(key, face, bary):
        idx = node_of.get(key)
        if idx is None:
            idx = len(node_face)
            node_of[key] = idx
            node_face.append(face)
            node_bary.append(bary)
        return idx

    def vertex_node(f, c):
        bary = [0.0, 0.0, 0.0]
        bary[c] = 1.0
        return node(("V", int(F[f, c])), f, bary)

    # 1. Edge crossings, in the chart of the canonical (lower) face; only the edges whose
    # values straddle an integer have any.
    xa, xb = uv, uv[:, [1, 2, 0]]
    lo, hi = np.minimum(xa, xb), np.maximum(xa, xb)
    crossed = np.any(np.floor(lo) + 1 < np.ceil(hi), axis=2)
    crossed &= (across < 0) | (np.arange(m)[:, None] < across)
    edge_nodes = {}   # canonical (f, i) -> list of (lambda, (s, t) labels, node)
    for f, i in zip(*np.nonzero(crossed)):
        f, i = int(f), int(i)
        a, b = uv[f, i], uv[f, (i + 1) % 3]
        found = {}
        for c in (0, 1):
            for k in range(math.floor(min(a[c], b[c])) + 1, math.ceil(max(a[c], b[c]))):
                lam = (k - a[c]) / (b[c] - a[c])
                o = a[1 - c] + lam * (b[1 - c] - a[1 - c])
                label = [None, None]
                label[c] = k
                if abs(o - round(o)) < GRID_TOLERANCE:
                    label[1 - c] = int(round(o))
                found.setdefault(tuple(label), lam)
        nodes = []
        for r, (lam, label) in enumerate(sorted((lam, label) for label, lam in found.items())):
            bary = [0.0, 0.0, 0.0]
            bary[i] = 1.0 - lam
            bary[(i + 1) % 3] = lam
            nodes.append((lam, label, node(("E", f, i, r), f, bary)))
        edge_nodes[(f, i)] = nodes

    def nodes_on_edge(f, i):
        """(lambda along f's edge i, labels in f's chart, node) of the crossings."""
        g = int(across[f, i])
        if g < 0 or f < g:
            return edge_nodes.get((f, i), [])
        j = int(twin[f, i])
        nodes = edge_nodes.get((g, j), [])
        if not nodes:
            return nodes
        p = int(matching[g, j])
        T = np.round(uv[f, (i + 1) % 3] - ROTATIONS[p] @ uv[g, j]).astype(int)
        T = (int(T[0]), int(T[1]))
        return [(1.0 - lam, _map_label(label, p, T), n) for lam, label, n in reversed(nodes)]

    edges = set()
    boundary_half = set()

    def chain(points):
        for x, y in zip(points[:-1], points[1:]):
            if x != y:
                edges.add((min(x, y), max(x, y)))

    # 2. Iso-line segments per triangle.
    has_line = np.any(np.floor(uv.max(axis=1)) >= np.ceil(uv.min(axis=1)), axis=1)
    for f in np.flatnonzero(has_line).tolist():
        X = uv[f]
        on_edge = None
        for c in (0, 1):
            w = X[:, c]
            for k in range(int(math.ceil(w.min())), int(math.floor(w.max())) + 1):
                at = [q for q in range(3) if w[q] == k]
                if len(at) == 3:
                    continue
                if on_edge is None:
                    on_edge = [nodes_on_edge(f, i) for i in range(3)]
                if len(at) == 2:
                    q0, q1 = at
                    i = q0 if (q0 + 1) % 3 == q1 else q1
                    pts = [vertex_node(f, i)] + [n for _, _, n in on_edge[i]] + \
                          [vertex_node(f, (i + 1) % 3)]
                    chain(pts)
                    continue
                ends = []  # (node, other coordinate)
                for q in at:
                    ends.append((vertex_node(f, q), X[q, 1 - c]))
                for i in range(3):
                    a, b = w[i], w[(i + 1) % 3]
                    if min(a, b) < k < max(a, b):
                        for lam, label, n in on_edge[i]:
                            if label[c] == k:
                                o = label[1 - c]
                                if o is None:
                                    o = X[i, 1 - c] + lam * (X[(i + 1) % 3, 1 - c] - X[i, 1 - c])
                                ends.append((n, o))
                                break
                if len(ends) != 2:
                    continue
                (n0, o0), (n1, o1) = ends
                step = 1 if o1 >= o0 else -1
                first = math.floor(o0) + 1 if step > 0 else math.ceil(o0) - 1
                pts = [n0]
                kk = first
                while (kk < o1) if step > 0 else (kk > o1):
                    point = np.zeros(2)
                    point[c], point[1 - c] = k, kk
                    pts.append(node(("F", f, k if c == 0 else kk, kk if c == 0 else k), f,
                                    _barycentric(X, point)))
                    kk += step
                pts.append(n1)
                chain(pts)

    # 3. Boundary, split at its crossings; a -> b has the surface on its left.
    for f, i in zip(*np.nonzero(across < 0)):
        f, i = int(f), int(i)
        pts = [vertex_node(f, i)] + [n for _, _, n in nodes_on_edge(f, i)] + \
              [vertex_node(f, (i + 1) % 3)]
        chain(pts)
        for x, y in zip(pts[:-1], pts[1:]):
            boundary_half.add((x, y))

    # Node positions and normals (vertex: area-weighted; edge: the sum of both faces').
    node_face = np.asarray(node_face, dtype=np.int64)
    node_bary = np.asarray(node_bary, dtype=np.float64).reshape(-1, 3)
    P = np.einsum("ij,ijk->ik", node_bary, V[F[node_face]])
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    vn = np.zeros_like(V)
    for c in range(3):
        np.add.at(vn, F[:, c], fn)
    unit_fn = fn / np.linalg.norm(fn, axis=1, keepdims=True)
    kind = np.array([key[0] for key in node_of], dtype="<U1")
    ids = np.fromiter(node_of.values(), dtype=np.int64, count=len(node_of))
    normal = unit_fn[node_face]
    sel = ids[kind == "V"]
    normal[sel] = vn[np.array([key[1] for key in node_of if key[0] == "V"], dtype=np.int64)]
    e_keys = [key for key in node_of if key[0] == "E"]
    if e_keys:
        ef = np.array([key[1] for key in e_keys], dtype=np.int64)
        ei = np.array([key[2] for key in e_keys], dtype=np.int64)
        eg = across[ef, ei]
        normal[ids[kind == "E"]] = unit_fn[ef] + np.where((eg >= 0)[:, None], unit_fn[eg], 0.0)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)

    # 4. Rotation systems (edges counter-clockwise about the normal) and faces.
    k = len(P)
    pairs = np.array(sorted(edges), dtype=np.int64).reshape(-1, 2)
    tail = np.concatenate([pairs[:, 0], pairs[:, 1]])
    head = np.concatenate([pairs[:, 1], pairs[:, 0]])
    reference = np.where((np.abs(normal[:, 0]) < 0.9)[:, None], [[1.0, 0.0, 0.0]],
                         [[0.0, 1.0, 0.0]])
    t1 = reference - normal * np.einsum("ij,ij->i", reference, normal)[:, None]
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(normal, t1)
    d = P[head] - P[tail]
    angle = np.arctan2(np.einsum("ij,ij->i", d, t2[tail]), np.einsum("ij,ij->i", d, t1[tail]))
    sorted_half = np.lexsort((angle, tail))
    degree = np.bincount(tail, minlength=k)
    ring_start = np.concatenate([[0], np.cumsum(degree)])
    ring = head[sorted_half]
    order = [ring[ring_start[x]:ring_start[x + 1]].tolist() for x in range(k)]
    position = [{y: r for r, y in enumerate(o)} for o in order]
    visited = set()
    faces = []
    dropped = 0
    for x in range(k):
        for y in order[x]:
            if (x, y) in visited:
                continue
            loop = []
            outside = False
            a, b = x, y
            while (a, b) not in visited:  # the successor map is a permutation: loops close
                visited.add((a, b))
                loop.append(a)
                outside |= (b, a) in boundary_half
                a, b = b, order[b][position[b][a] - 1]
            if not outside:
                faces.append(loop)

    boundary_node = np.zeros(k, dtype=bool)
    for x, y in boundary_half:
        boundary_node[x] = boundary_node[y] = True
    # Boundary vertices with two edges stay where the boundary turns (corners).
    keep = degree != 2
    for x in np.flatnonzero(boundary_node & (degree == 2)):
        d0, d1 = P[order[x][0]] - P[x], P[order[x][1]] - P[x]
        cosine = d0 @ d1 / (np.linalg.norm(d0) * np.linalg.norm(d1))
        keep[x] = cosine > -math.cos(math.radians(BOUNDARY_CORNER_DEG))
    kept_faces = []
    for loop in faces:
        corners = [x for x in loop if keep[x]]
        if len(corners) >= 3 and len(set(corners)) == len(corners):
            kept_faces.append(corners)
        else:
            dropped += 1
    used = np.zeros(k, dtype=bool)
    for loop in kept_faces:
        used[loop] = True
    new_index = -np.ones(k, dtype=np.int64)
    new_index[used] = np.arange(int(used.sum()))
    return ExtractedMesh(V=P[used], faces=[new_index[loop].tolist() for loop in kept_faces],
                         face=node_face[used], barycentric=node_bary[used],
                         on_boundary=boundary_node[used], dropped_faces=dropped)


def _barycentric(X, point):
    """Barycentric coordinates of the 2D point in the parameter triangle X (3, 2)."""
    d1, d2, dp = X[1] - X[0], X[2] - X[0], point - X[0]
    det = d1[0] * d2[1] - d1[1] * d2[0]
    b1 = (dp[0] * d2[1] - dp[1] * d2[0]) / det
    b2 = (d1[0] * dp[1] - d1[1] * dp[0]) / det
    return [1.0 - b1 - b2, b1, b2]
