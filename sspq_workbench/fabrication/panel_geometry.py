"""The glass panels of a polygon mesh as planar outlines: one frame per panel, its corners
laid into the plane, and the outline shrunk for a joint gap. Numpy only.

    planes = panel_planes(mesh)                  # best-fit plane and frame of every face
    outlines = panel_outlines(mesh, planes, gap=6.0)   # (k, 2) corners per panel, mm
    corners = planes.to_3d(f, outlines[f])       # (k, 3) corners of panel f on its plane
    names = panel_names(mesh.face_count)         # "P0000", "P0001", ...

Panel ids: a panel's id is the index of its face in the PQ mesh (0-based, the order of the
mesh file), its name "P" and the id zero-padded to the width of the largest id; the same
in the reports, the STEP file and the cut sheets.

Frame of face f: origin the centroid of its corners, normal the least-squares plane's
normal oriented along the face's vector area (counter-clockwise corners: for the sample
shells, upwards), e1 the face's first edge (corner 0 to corner 1) projected into the plane,
e2 = normal x e1. An outline is counter-clockwise in (e1, e2). The corners of a panel are
its mesh corners projected onto its plane: a polygon that is not exactly planar cannot be a
glass face (nor a FreeCAD face). Lengths in the mesh's unit (mm).

Joint gap: every edge of a panel moves inwards, in the panel's plane, by gap / 2, so two
coplanar neighbours end up `gap` apart; each corner is where its two moved edges meet, and an
edge that this turns round (a short edge of a trimmed polygon) is dropped, so an outline can
have fewer corners than its face.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidMeshError


@dataclass(frozen=True)
class PanelPlanes:
    """Per face (m rows): origin (centroid), unit normal, in-plane unit axes e1, e2, and the
    deviation (largest corner distance from the plane), all in the mesh's unit."""

    origin: np.ndarray
    normal: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    deviation: np.ndarray

    def to_3d(self, f, outline):
        """(k, 3) points of the (k, 2) outline given in the frame of face f."""
        outline = np.asarray(outline, dtype=np.float64)
        return self.origin[f] + outline[:, :1] * self.e1[f] + outline[:, 1:2] * self.e2[f]


def panel_planes(mesh):
    """The PanelPlanes of the PolygonMesh `mesh`. Raises InvalidMeshError for an invalid
    mesh or a degenerate face (collinear corners)."""
    from .._native import helper
    origin, normal, deviation = helper.polygon_planes(mesh.V, mesh.start, mesh.index)
    first = mesh.V[mesh.index[mesh.start[:-1] + 1]] - mesh.V[mesh.index[mesh.start[:-1]]]
    e1 = first - np.einsum("ij,ij->i", first, normal)[:, None] * normal
    length = np.linalg.norm(e1, axis=1)
    if np.any(length <= 0):
        f = int(np.flatnonzero(length <= 0)[0])
        raise InvalidMeshError(f"face {f} has its first edge along its normal or of length 0")
    e1 /= length[:, None]
    return PanelPlanes(origin, normal, e1, np.cross(normal, e1), deviation)


def panel_names(count):
    """Names of `count` panels: "P" and the face index, zero-padded to equal width."""
    width = len(str(max(count - 1, 0)))
    return [f"P{f:0{width}d}" for f in range(count)]


def panel_outlines(mesh, planes, gap=0.0):
    """Per face, the (k, 2) corners of its glass outline in its frame (mm): the mesh corners
    projected onto the plane, each edge moved inwards by gap / 2. Raises InvalidMeshError for
    a face whose outline crosses itself, ValueError for a negative or non-finite gap, or one
    so large that an edge of some panel would vanish or turn round (the message names the
    panel and its shortest edge)."""
    gap = check_gap(gap)
    names = panel_names(mesh.face_count)
    flat = []
    for f, (a, b) in enumerate(zip(mesh.start[:-1], mesh.start[1:])):
        P = mesh.V[mesh.index[a:b]] - planes.origin[f]
        flat.append(np.c_[P @ planes.e1[f], P @ planes.e2[f]])
    crossed = [names[f] for f, corners in enumerate(flat) if not is_simple_polygon(corners)]
    if crossed:
        raise InvalidMeshError(
            f"{len(crossed)} panels cross themselves when laid into their planes ("
            f"{', '.join(crossed[:5])}{', ...' if len(crossed) > 5 else ''}): no glass panel "
            "can have such an outline; where a PQ mesh is far from planar, planarisation can "
            "fold narrow panels")
    if gap == 0:
        return flat
    return [_shrink(corners, gap / 2, names[f]) for f, corners in enumerate(flat)]


def is_simple_polygon(outline):
    """True if no two non-neighbouring edges of the closed (k, 2) outline meet and it turns
    counter-clockwise."""
    a = outline
    b = np.roll(outline, -1, axis=0)
    k = len(a)
    i, j = np.triu_indices(k, 2)
    keep = (j - i) != k - 1
    i, j = i[keep], j[keep]

    def side(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - \
               (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])

    crosses = ((side(a[i], b[i], a[j]) * side(a[i], b[i], b[j]) <= 0) &
               (side(a[j], b[j], a[i]) * side(a[j], b[j], b[i]) <= 0))
    return not crosses.any() and polygon_area(outline) > 0


def polygon_area(outline):
    """Area of a (k, 2) counter-clockwise outline (shoelace)."""
    x, y = outline[:, 0], outline[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def edge_lengths(points):
    """(k,) lengths of the closed polygon's edges, corner c to corner c + 1; points (k, 2)
    or (k, 3)."""
    return np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)


def check_gap(gap):
    """gap as a float; ValueError unless it is a finite length >= 0 (mm)."""
    try:
        gap = float(gap)
    except (TypeError, ValueError):
        raise ValueError(f"the joint gap must be a length in mm >= 0, got {gap!r}") from None
    if not np.isfinite(gap) or gap < 0:
        raise ValueError(f"the joint gap must be a length in mm >= 0, got {gap!r}")
    return gap


def _shrink(corners, inset, name):
    """The outline `corners` (k, 2, counter-clockwise) with every edge moved `inset` to its
    left. An edge that the move turns round (a short edge between two that converge) is
    dropped and its neighbours meet instead, as a CAD offset does; ValueError if fewer than
    three edges are left or the outline would cross itself."""
    edges = np.roll(corners, -1, axis=0) - corners
    lengths = np.linalg.norm(edges, axis=1)
    u = edges / lengths[:, None]
    inward = np.c_[-u[:, 1], u[:, 0]]
    base = corners + inset * inward  # a point on each moved edge's line
    active = list(range(len(corners)))
    while True:
        shrunk = np.array([_meet(base[a], u[a], base[b], u[b])
                           for a, b in zip(active[-1:] + active[:-1], active)])
        kept = np.einsum("ij,ij->i", np.roll(shrunk, -1, axis=0) - shrunk, u[active])
        worst = int(np.argmin(kept))
        if kept[worst] > 1e-9 * lengths.max():
            break
        if len(active) == 3:
            shrunk = None
            break
        del active[worst]
    if shrunk is None or not is_simple_polygon(shrunk):
        raise ValueError(f"a joint gap of {2 * inset:g} mm is too large for panel {name}: its "
                         f"outline would vanish (its shortest edge is {lengths.min():.1f} mm, "
                         f"its size about {np.ptp(corners, axis=0).min():.0f} mm)")
    return shrunk


def _meet(pa, a, pb, b):
    """Where the line through pa along a meets the line through pb along b (pb if they are
    parallel: the two edges continue each other)."""
    cross = a[0] * b[1] - a[1] * b[0]
    if abs(cross) < 1e-9:
        return pb
    d = pb - pa
    return pa + (d[0] * b[1] - d[1] * b[0]) / cross * a
