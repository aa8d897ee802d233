"""Quad meshes for the fabrication tests and benchmark (a fixture, not product code).

- `quad_grid(nu, nv, width, height, z)`: an nu x nv grid of quads over [0, width] x
  [0, height] lifted by z(x, y); vertex (i, j) is j * (nu + 1) + i, counter-clockwise seen
  from +z. `grid_triangles(...)`: the same rectangle, finer, as triangles (a reference).
- `lifted_quad_grid(V, F, spacing)`: a plan grid laid over a height-field shell (the
  sample shells), trimmed at the shell's boundary loops and lifted onto it: grid nodes by
  barycentric interpolation of z in the shell's plan triangulation, boundary points by
  linear interpolation along the boundary edge they lie on. Cells crossed by the boundary
  become trimmed polygons (3 to 5 corners) with two corners on the boundary (their outer edge
  a chord; a corner of the plan is cut off, leaving a triangle); grid
  nodes closer than SNAP * spacing to a crossing are moved onto it, so that no sliver is
  left, crossings close to one outer node are merged into one point, and the few faces
  still smaller than 2% of a cell are dropped. Every vertex lies on the shell.
- `perturb(mesh, sigma, seed)`: adds independent N(0, sigma^2) noise to every coordinate.
- `folded_sliver(fold_deg, width)`: an 800 x 500 panel and a sliver triangle on one edge,
  folded against it.
- Nodes (node cuts): `twisted_node(scale)`, four planar quads round a node with torsion;
  `triangle_fan(k)`, k triangles round a node of large torsion (like the L-shape's split
  fan); `rotational_quads()`, a quad mesh of a surface of revolution along meridians and
  parallels (a conical mesh: every node free of torsion); `dart_node()`, a dart whose
  reflex corner is at a node of torsion, three triangles filling the rest round it.

Lengths in the shells' unit (mm).
"""

import numpy as np
from matplotlib.tri import Triangulation

from sspq_workbench import PolygonMesh
from sspq_workbench._native import helper

SNAP = 0.2


def quad_grid(nu, nv, width, height, z=lambda x, y: 0.0 * x):
    x, y = np.meshgrid(np.linspace(0, width, nu + 1), np.linspace(0, height, nv + 1))
    V = np.c_[x.ravel(), y.ravel(), z(x.ravel(), y.ravel())]
    i, j = np.meshgrid(np.arange(nu), np.arange(nv))
    a = (j * (nu + 1) + i).ravel()
    quads = np.c_[a, a + 1, a + nu + 2, a + nu + 1]
    return PolygonMesh(V, np.arange(0, 4 * len(quads) + 1, 4), quads.ravel())


def grid_triangles(n, width, height, z=lambda x, y: 0.0 * x):
    """(V, F): the rectangle as 2 n^2 triangles, normals up."""
    grid = quad_grid(n, n, width, height, z)
    q = grid.index.reshape(-1, 4)
    return grid.V, np.r_[q[:, [0, 1, 2]], q[:, [0, 2, 3]]]


def perturb(mesh, sigma, seed=1):
    noise = np.random.default_rng(seed).normal(0.0, sigma, mesh.V.shape)
    return PolygonMesh(mesh.V + noise, mesh.start, mesh.index)


def folded_sliver(fold_deg=12.0, width=0.3):
    """An 800 x 500 mm panel and a triangle `width` mm wide on its right edge, folded up by
    fold_deg: a valley, where the glass's top faces lean towards each other (a remesh sliver
    at a plan corner, as on the square sample)."""
    angle = np.radians(fold_deg)
    V = np.array([[0, 0, 0], [800, 0, 0], [800, 500, 0], [0, 500, 0],
                  [800 + width * np.cos(angle), 250, width * np.sin(angle)]])
    return PolygonMesh.from_faces(V, [[0, 1, 2, 3], [1, 4, 2]])


def twisted_node(scale=1.0):
    """Four planar 1000 x 1000 mm (in plan) quads round node 0 at the origin: the four edge
    ends at heights 120, -80, 60 and 150 mm, each outer corner where the plane of the node
    and its two edge ends puts it; lengths times `scale`. The node has torsion: the cut
    planes of its four joints do not meet in one line."""
    ends = {(1, 0): 120.0, (0, 1): -80.0, (-1, 0): 60.0, (0, -1): 150.0}
    points = {(0, 0): np.zeros(3)}
    points.update({(i, j): np.array([1000.0 * i, 1000.0 * j, z]) for (i, j), z in ends.items()})
    quadrants = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    for i, j in quadrants:
        n = np.cross(points[(i, 0)], points[(0, j)])
        x, y = 1000.0 * i, 1000.0 * j
        points[(i, j)] = np.array([x, y, -(n[0] * x + n[1] * y) / n[2]])
    keys = list(points)
    faces = []
    for i, j in quadrants:
        quad = [(0, 0), (i, 0), (i, j), (0, j)]
        faces.append([keys.index(q) for q in (quad if i * j > 0 else quad[::-1])])
    return PolygonMesh.from_faces(np.array([points[k] for k in keys]) * scale, faces)


def triangle_fan(k=7, radius=500.0):
    """k triangles round node 0 at the origin, their outer corners on a circle of `radius`
    mm at heights 150 sin(3a) + 40 cos(a) mm (a: the corner's polar angle): a node whose
    joints' cut planes are far from meeting in one line."""
    a = np.linspace(0.0, 2 * np.pi, k, endpoint=False)
    V = np.r_[np.zeros((1, 3)), np.c_[radius * np.cos(a), radius * np.sin(a),
                                      150.0 * np.sin(3 * a) + 40.0 * np.cos(a)]]
    return PolygonMesh.from_faces(V, [[0, 1 + i, 1 + (i + 1) % k] for i in range(k)])


def rotational_quads(rings=4, sectors=12):
    """Quads between `rings` parallels and 12 meridians of an ellipsoid of revolution (radius
    5000 mm, height 3500 mm), polar angles 0.25 to 1.2 rad: planar isosceles trapezoids, a
    conical mesh."""
    phi = np.linspace(0.25, 1.2, rings)[:, None]
    theta = np.linspace(0.0, 2 * np.pi, sectors, endpoint=False)[None, :]
    V = np.stack([5000.0 * np.sin(phi) * np.cos(theta), 5000.0 * np.sin(phi) * np.sin(theta),
                  np.broadcast_to(3500.0 * np.cos(phi), (rings, sectors))], axis=-1)
    faces = [[i * sectors + j, i * sectors + (j + 1) % sectors,
              (i + 1) * sectors + (j + 1) % sectors, (i + 1) * sectors + j]
             for i in range(rings - 1) for j in range(sectors)]
    return PolygonMesh.from_faces(V.reshape(-1, 3), faces)


def dart_node():
    """Node 0 at the origin, panel 0 a planar dart (arrowhead) with its reflex corner there,
    round three quarters of the node (corners at (0, 1000), (-1000, -1000), (1000, 0) mm in
    plan), and three triangles in the quarter left, their outer corners at heights 90, -60,
    120 and 40 mm: panel 0 and the middle triangle meet only at the node."""
    a, c = np.array([1000.0, 0.0, 90.0]), np.array([0.0, 1000.0, 40.0])
    tip = np.array([-1000.0, -1000.0, -a[2] - c[2]])       # on the plane of 0, a and c
    arc = [np.array([1000.0 * np.cos(t), 1000.0 * np.sin(t), z])
           for t, z in ((np.pi / 6, -60.0), (np.pi / 3, 120.0))]
    V = np.array([np.zeros(3), a, *arc, c, tip])
    return PolygonMesh.from_faces(V, [[0, 4, 5, 1], [0, 1, 2], [0, 2, 3], [0, 3, 4]])


def _boundary_segments(V, F):
    """(a, b) index arrays of the boundary edges of the triangle mesh (V, F)."""
    across = helper.validate_mesh(V, F)["face_across"]
    f, c = np.nonzero(across < 0)
    return F[f, c], F[f, (c + 1) % 3]


def _segment_crossings(p, q, A, B):
    """For plan segments p -> q (k, 2) and boundary segments A -> B (s, 2): the parameter t
    along p -> q of the first crossing, the boundary segment hit and the parameter along it;
    t = nan where there is none."""
    d = q - p
    e = B - A
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    w = A[None, :, :] - p[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[None, :, 1] - w[..., 1] * e[None, :, 0]) / denom
        u = (w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / denom
    hit = (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    t = np.where(hit, t, np.inf)
    seg = np.argmin(t, axis=1)
    rows = np.arange(len(p))
    t_first, u_first = t[rows, seg], u[rows, seg]
    t_first[~np.isfinite(t_first)] = np.nan
    return t_first, seg, u_first


def lifted_quad_grid(V, F, spacing):
    """A PolygonMesh: the plan grid of `spacing` through the reference's lowest x and y,
    trimmed at its boundary and lifted onto the height-field shell (V, F)."""
    V = np.asarray(V, dtype=np.float64)
    plan = Triangulation(V[:, 0], V[:, 1], F)
    finder = plan.get_trifinder()
    a, b = _boundary_segments(V, F)
    A, B = V[a, :2], V[b, :2]
    lo = V[:, :2].min(axis=0)
    nx, ny = np.ceil((V[:, :2].max(axis=0) - lo) / spacing + 1e-9).astype(int)
    gx, gy = np.meshgrid(lo[0] + spacing * np.arange(nx + 1), lo[1] + spacing * np.arange(ny + 1))
    nodes = np.c_[gx.ravel(), gy.ravel()]
    node = lambda i, j: j * (nx + 1) + i  # noqa: E731

    # Node state: inside, or on the boundary (within round-off; then at a known boundary point).
    tri = finder(nodes[:, 0], nodes[:, 1])
    inside = tri >= 0
    position = {}  # node or crossing key -> 3D point
    # Distance of each node to the boundary segments, for the nodes the grid puts on it.
    e = B - A
    t = np.clip(np.einsum("nsk,sk->ns", nodes[:, None] - A[None], e) / np.einsum("sk,sk->s", e, e), 0, 1)
    foot = A[None] + t[..., None] * e[None]
    dist = np.linalg.norm(nodes[:, None] - foot, axis=2)
    s_near = np.argmin(dist, axis=1)
    on = dist[np.arange(len(nodes)), s_near] < 1e-6 * spacing

    def boundary_point(s, u):
        return (1 - u) * V[a[s]] + u * V[b[s]]

    for k in np.flatnonzero(on):
        position[("n", k)] = boundary_point(s_near[k], t[k, s_near[k]])
    for k in np.flatnonzero(inside & ~on):
        corners = plan.triangles[tri[k]]
        P = V[corners]
        T = np.c_[P[:, :2], np.ones(3)]
        bary = np.linalg.solve(T.T, np.r_[nodes[k], 1.0])
        position[("n", k)] = np.r_[nodes[k], bary @ P[:, 2]]
    kept = inside | on

    # Grid edges between a kept node and a dropped one cross the boundary: find the points.
    edges = [(node(i, j), node(i + 1, j)) for j in range(ny + 1) for i in range(nx)]
    edges += [(node(i, j), node(i, j + 1)) for j in range(ny) for i in range(nx + 1)]
    edges = np.array(edges)
    crossing = edges[kept[edges[:, 0]] != kept[edges[:, 1]]]
    crossing = crossing[~on[crossing].any(axis=1)]
    inner = np.where(kept[crossing[:, 0]], crossing[:, 0], crossing[:, 1])
    outer = np.where(kept[crossing[:, 0]], crossing[:, 1], crossing[:, 0])
    tc, sc, uc = _segment_crossings(nodes[inner], nodes[outer], A, B)
    edge_point = {}  # grid edge -> key of the point where it crosses the boundary
    for (p, q), i_node, o_node, t_k, s_k, u_k in zip(crossing, inner, outer, tc, sc, uc):
        if np.isnan(t_k):
            continue
        point = boundary_point(s_k, u_k)
        if t_k < SNAP:  # the inner node moves onto the boundary: no sliver beyond it
            position[("n", i_node)] = point
            on[i_node] = True
        else:
            # Crossings near one outer node (the boundary passing close by it) become one
            # point, so that no sliver edge is left between them.
            key = ("o", o_node) if t_k > 1 - SNAP else ("c", min(p, q), max(p, q))
            position.setdefault(key, point)
            edge_point[(min(p, q), max(p, q))] = key

    # Walk each cell's edges counter-clockwise: its kept nodes and the crossings on its edges.
    polygons = []
    for j in range(ny):
        for i in range(nx):
            ring = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]
            polygon = []
            for p, q in zip(ring, ring[1:] + ring[:1]):
                if kept[p]:
                    polygon.append(("n", p))
                key = edge_point.get((min(p, q), max(p, q)))
                if key is not None and key not in polygon:
                    polygon.append(key)
            polygon = _chord_boundary_runs(polygon, lambda k: k[0] != "n" or on[k[1]])
            if len(polygon) >= 3:
                polygons.append(polygon)

    keys = sorted({k for polygon in polygons for k in polygon}, key=str)
    # A crossing can land on a node snapped to the boundary: merge equal points.
    rounded = np.round(np.array([position[k] for k in keys]) / (1e-6 * spacing))
    _, first, merged = np.unique(rounded, axis=0, return_index=True, return_inverse=True)
    points = np.array([position[keys[i]] for i in first])
    ids = {k: int(merged[n]) for n, k in enumerate(keys)}
    faces = []
    for polygon in polygons:
        face = [ids[k] for k in polygon]
        face = [v for c, v in enumerate(face) if v != face[c - 1]]
        if len(face) >= 3:
            faces.append(face)
    # Drop faces outside the plan (cells along a concave corner with all corners on the
    # boundary) and faces too small to be panels (a crossing next to a snapped node).
    centroids = np.array([points[f, :2].mean(axis=0) for f in faces])
    inside_plan = finder(centroids[:, 0], centroids[:, 1]) >= 0
    good = [f for f, ok in zip(faces, inside_plan)
            if ok and _polygon_area(points[f]) > 0.02 * spacing ** 2]
    used = sorted({v for f in good for v in f})
    renumber = {v: n for n, v in enumerate(used)}
    return PolygonMesh.from_faces(points[used], [[renumber[v] for v in f] for f in good])


def _chord_boundary_runs(polygon, on_boundary):
    """The polygon with every run of three or more consecutive boundary corners reduced to
    its two ends: three corners on a curved (or cornered) boundary would fix the panel's
    plane to the boundary's (for the sample shells z = 0); two make its outer edge a chord."""
    k = len(polygon)
    flags = [on_boundary(key) for key in polygon]
    if all(flags) or k < 4:
        return polygon
    start = next(c for c in range(k) if not flags[c])
    order = polygon[start:] + polygon[:start]
    flags = flags[start:] + flags[:start]
    kept, c = [], 0
    while c < k:
        if not flags[c]:
            kept.append(order[c])
            c += 1
            continue
        run = c
        while c < k and flags[c]:
            c += 1
        kept += [order[run]] + ([order[c - 1]] if c - 1 > run else [])
    return kept


def _polygon_area(P):
    return 0.5 * np.linalg.norm(np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0))
