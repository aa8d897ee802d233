"""The glass panels of a polygon mesh: one frame per panel, the cut plane of every panel edge
(the joints), and each panel's faces and outline. Numpy only.

    planes = panel_planes(mesh)                  # best-fit plane and frame of every face
    cuts = panel_cuts(mesh, planes, gap=10.0, thickness=10.0)
    cuts.bottom[f], cuts.top[f]                  # (k, 2) corners of panel f's two faces
    outlines = panel_outlines(mesh, planes, gap=10.0, thickness=10.0)   # cuts.blank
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

Joints: a panel is bounded by its plane (its bottom face), the plane `thickness` above it
along the normal (its top face) and one cut plane per edge. An edge shared with a
neighbouring panel is cut on the plane through the edge's midpoint that contains the edge
and the mean of the two panel normals: the plane that bisects the two panel planes (for
panels whose planes meet along the edge, exactly the bisector through their intersection).
Both panels use the same plane, computed from the same numbers, each moved gap / 2 away
from it to its own side, so neighbouring solids never overlap for any gap >= 0 (at gap 0
they touch in one face; beside a reflex corner of a non-convex panel the plane parts them
along the edge only, and the node cuts below do the rest). Panels that share only a node
are not kept apart by these planes: where the node has torsion (the joints' cut planes
there do not meet in one line, as on any PQ mesh that is not conical or circular), their
corners can reach into each other near the node within the glass thickness, at small
gaps. Such a corner is clipped (node cuts, node_cuts): by a plane normal to the panel
across the corner's bisector, just deep enough (CLIP_MARGIN beyond the deepest point of
overlap) that the panel misses every panel across the node; only corners that overlap are
clipped (none at the default gap on the sample shells: docs/benchmarks/step_overlaps.md).
A clip whose legs along the corner's edges would be longer than MAX_CLIP_FRACTION of
either edge, or that cannot part the panels at all, is not made, nor is one at a reflex
corner (its legs would point out of the panel); where neither corner of two overlapping
panels is clipped, both are listed in unclipped_corners.
A boundary edge is cut on the plane through it that contains the
panel normal (boundary_cut "normal": a square edge) or the vertical, z (boundary_cut
"vertical": a plumb edge, where the edge is not itself near vertical), moved gap / 2
inwards. The joint gap is the width of the joint measured normal to the cut plane.
Each face's corners are where its plane meets the cut planes of two consecutive edges (or
an edge's and a corner clip's). An
edge that this turns round on either face (a short edge of a trimmed polygon) is dropped
from both, as a CAD offset does, so a panel can have fewer corners than its face. The
panel's outline (its blank, what the cutting table cuts before the edges are ground) is
per edge the outer of the two faces' edges: the panel projected onto its plane.

Edge angles: the dihedral angle of a joint is the angle between the two panels measured on
the side their normals point away from (180 degrees: coplanar; below 180 across a ridge, so
all over a dome whose normals point up); the bevel of a cut face is its angle to the panel
normal (0: a square edge); a bisecting cut gives each side |180 - dihedral| / 2.
"""

import functools
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidMeshError
from .planarize import check_length

BOUNDARY_CUTS = ("normal", "vertical")
DEFAULT_BOUNDARY_CUT = "normal"
# With boundary_cut "vertical", a boundary edge is still cut normal to the panel where no
# vertical plane through it is a usable cut: the edge within this sine of the vertical, or
# the plumb plane more than MAX_VERTICAL_CUT_BEVEL_DEG off the panel normal (a steep panel).
MIN_VERTICAL_CUT_SINE = 1e-3
MAX_VERTICAL_CUT_BEVEL_DEG = 60.0
# Node cuts (_clip_corners, node_cuts): a corner clip's legs along the panel's two edges at
# the node are at most this fraction of each edge, or the corner is listed as unclipped;
# the clip goes this fraction of the glass thickness beyond the deepest point of overlap
# (clipped panels then miss each other by a margin, not by rounding); overlaps thinner than
# CLIP_INTERIOR times the thickness are touching, not overlapping.
MAX_CLIP_FRACTION = 0.25
CLIP_MARGIN = 1e-3
CLIP_INTERIOR = 1e-8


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


def plane_axes(axis):
    """(x, y): per unit normal in `axis` (n, 3), unit in-plane axes with x x y = axis."""
    helper = np.zeros_like(axis)
    helper[np.arange(len(axis)), np.argmin(np.abs(axis), axis=1)] = 1.0
    x = np.cross(helper, axis)
    x /= np.linalg.norm(x, axis=1)[:, None]
    return x, np.cross(axis, x)


def panel_names(count):
    """Names of `count` panels: "P" and the face index, zero-padded to equal width."""
    width = len(str(max(count - 1, 0)))
    return [f"P{f:0{width}d}" for f in range(count)]


@dataclass(frozen=True)
class PanelCuts:
    """The cut planes of every panel edge and the panels' faces (module docstring).

    Per corner of the mesh (CSR like mesh.index; corner c of face f is edge c -> c + 1):
    twin (the corner of the face across that edge, edge_twins; -1 on the boundary),
    neighbour (that face, -1 on the boundary), cut_normal (unit, outwards
    from the panel), cut_point (a point of the cut plane before the gap: the edge's
    midpoint), bevel_deg (the cut plane's angle to the panel normal), dihedral_deg (of the
    joint; nan on the boundary), length (of the mesh edge, mm), clip_depth (the depth of
    the corner clip at the corner's node, from the node along the corner's bisector, mm;
    nan where the corner is not clipped).
    Per face f: first_corner[f] (mesh.start[f]), edges (the edge ids c - start[f] kept),
    sides ((k, 3) the unit outward normals of the panel's k side faces in order round it:
    the kept edges' cut planes and, before an edge, the clip of the corner it starts at),
    bottom and top ((k, 2) corners of the two faces in f's frame, counter-clockwise, corner
    i where sides i - 1 and i meet), blank (the outline), thickness; flush_panels: the
    names of the panels too narrow for the joint gap, cut without it on their own side;
    square_panels: the names of the panels too narrow for the bevels of their joints, cut
    square (panel_cuts); unclipped_corners: "P0012 at node 345" for each corner that
    overlaps a panel across its node where neither of the two is clipped (module
    docstring)."""

    twin: np.ndarray
    neighbour: np.ndarray
    cut_normal: np.ndarray
    cut_point: np.ndarray
    bevel_deg: np.ndarray
    dihedral_deg: np.ndarray
    length: np.ndarray
    first_corner: np.ndarray
    edges: list
    sides: list
    bottom: list
    top: list
    blank: list
    thickness: float
    clip_depth: np.ndarray
    flush_panels: list
    square_panels: list
    unclipped_corners: list


def edge_twins(mesh):
    """(corners,) per corner c (edge c -> its next corner) the corner of the face across
    that edge that runs the other way, -1 on the boundary or at an edge of more than two
    faces."""
    a = mesh.index
    b = mesh.index[mesh._next_corner()]
    key = np.minimum(a, b).astype(np.int64) * len(mesh.V) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    k = key[order]
    first = np.r_[True, k[1:] != k[:-1]]
    count = np.bincount(np.cumsum(first) - 1)
    lead = np.flatnonzero(first)[count == 2]  # sorted positions of two-face edges
    twin = np.full(len(a), -1)
    twin[order[lead]], twin[order[lead + 1]] = order[lead + 1], order[lead]
    return twin


def panel_cuts(mesh, planes, gap=0.0, thickness=0.0, boundary_cut=DEFAULT_BOUNDARY_CUT,
               node_cuts=True):
    """The PanelCuts of the PolygonMesh `mesh` with PanelPlanes `planes`, for a joint gap and
    a glass thickness in mm (module docstring). Raises InvalidMeshError for a face whose
    corners cross themselves when laid into its plane, ValueError for a negative or
    non-finite gap or thickness, an unknown boundary_cut, or a gap so large that a panel
    would vanish (the message names the panel and its shortest edge). A panel narrower than
    the gap while the gap is below half the median panel's shortest edge (a sliver along the
    boundary, not a wrong gap) is cut flush on its own side instead, its neighbours keeping
    their half of the gap, so solids still never overlap; it is named in flush_panels. A
    panel that cannot be cut even so, because its cut planes lean over it by more than its
    width within the glass thickness (a sliver folded against its neighbour), is cut square
    instead: each of its joints on the plane through the edge that contains the sliver's own
    normal, shared with the neighbour, which takes the whole fold as its bevel (square
    boundary edges too); it is named in square_panels. With node_cuts (and a thickness >
    0), the corners that would reach into a panel across their node are clipped (module
    docstring; PanelCuts.clip_depth, unclipped_corners)."""
    gap = check_gap(gap)
    thickness = float(thickness)
    if not np.isfinite(thickness) or thickness < 0:
        raise ValueError(f"the glass thickness must be a length in mm >= 0, got {thickness!r}")
    if boundary_cut not in BOUNDARY_CUTS:
        raise ValueError(f"boundary_cut must be one of {', '.join(BOUNDARY_CUTS)}, got "
                         f"{boundary_cut!r}")
    names = panel_names(mesh.face_count)
    _check_simple(mesh, planes, names)
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    a, b = mesh.V[mesh.index], mesh.V[mesh.index[mesh._next_corner()]]
    length = np.linalg.norm(b - a, axis=1)
    t = (b - a) / length[:, None]
    midpoint = 0.5 * (a + b)
    twin = edge_twins(mesh)
    inner = twin >= 0
    neighbour = np.where(inner, face[twin], -1)
    normal = planes.normal[face]
    # the plane through the edge that contains `within`: the mean normal at a joint, the
    # panel normal or the vertical on the boundary
    within = normal.copy()
    within[inner] += planes.normal[neighbour[inner]]
    if boundary_cut == "vertical":
        vertical = np.array([0.0, 0.0, 1.0])
        across = np.cross(t, vertical)
        size = np.linalg.norm(across, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            tilt = np.abs(np.einsum("ij,ij->i", across, normal)) / size
        plumb = (~inner & (size > MIN_VERTICAL_CUT_SINE) &
                 (tilt < np.sin(np.radians(MAX_VERTICAL_CUT_BEVEL_DEG))))
        within[plumb] = vertical
    shortest = np.minimum.reduceat(length, mesh.start[:-1])
    sliver_gap = 0.5 * float(np.median(shortest))

    def cut(f, m):
        """(kept edges, faces, flush) of panel f with cut normals m: with the gap, else
        (a sliver) flush on its own side; ValueError if neither can be cut."""
        s, e = mesh.start[f], mesh.start[f + 1]
        try:
            return (*_panel_faces(planes, f, m[s:e], midpoint[s:e], gap, thickness, names[f],
                                  length[s:e]), False)
        except ValueError:
            if gap == 0 or gap > sliver_gap:
                raise
        return (*_panel_faces(planes, f, m[s:e], midpoint[s:e], 0.0, thickness, names[f],
                              length[s:e]), True)

    m = _cut_normals(t, within, normal)
    panels = [None] * mesh.face_count
    # First every panel with the gap, its outlines tested at once; cut() again (the same
    # result, or flush, square or the error) where that fails.
    for f in range(mesh.face_count):
        s, e = mesh.start[f], mesh.start[f + 1]
        try:
            panels[f] = (*_panel_faces(planes, f, m[s:e], midpoint[s:e], gap, thickness,
                                       names[f], length[s:e], check=False), False)
        except ValueError:
            pass
    done = [f for f, p in enumerate(panels) if p is not None]
    simple = simple_polygons([q for f in done for q in panels[f][1]]).reshape(-1, 3).all(axis=1)
    for f in np.array(done, dtype=int)[~simple].tolist():
        panels[f] = None
    square = []
    for f in [f for f, p in enumerate(panels) if p is None]:
        try:
            panels[f] = cut(f, m)
        except ValueError:
            if gap > sliver_gap:
                raise
            square.append(f)
    if square:
        # Panels too narrow for the lean of their cut planes over the glass thickness (a
        # sliver folded against its neighbour) are cut square: each of their joints on the
        # plane through the edge that contains the sliver's own normal, shared with the
        # neighbour, which takes the whole fold as its bevel.
        is_square = np.zeros(mesh.face_count, bool)
        is_square[square] = True
        own = is_square[face] & ~(inner & is_square[np.maximum(neighbour, 0)])
        across = inner & is_square[np.maximum(neighbour, 0)] & ~is_square[face]
        within[own] = normal[own]
        within[across] = planes.normal[neighbour[across]]
        m = _cut_normals(t, within, normal)
        for f in sorted(set(square) | set(neighbour[is_square[face] & inner].tolist())):
            panels[f] = cut(f, m)
    sides = [m[mesh.start[f] + p[0]] for f, p in enumerate(panels)]
    clip_depth = np.full(len(a), np.nan)
    unclipped = []
    if node_cuts and thickness > 0:
        clip_depth, unclipped = _clip_corners(mesh, planes, face, m, midpoint, length, inner,
                                              neighbour, panels, sides, gap, thickness, names)
    cos_bevel = np.abs(np.einsum("ij,ij->i", m, normal))
    bevel = np.degrees(np.arcsin(np.clip(cos_bevel, 0.0, 1.0)))
    dihedral = np.full(len(a), np.nan)
    fold = np.einsum("ij,ij->i", normal[inner], planes.normal[neighbour[inner]])
    # on the side away from the normals: 180 minus the angle between them across a ridge
    # (the neighbour's centroid below this panel's plane), plus it across a valley
    side = np.einsum("ij,ij->i", planes.origin[neighbour[inner]] - midpoint[inner], normal[inner])
    angle = np.degrees(np.arccos(np.clip(fold, -1.0, 1.0)))
    dihedral[inner] = 180.0 + np.where(side > 0, angle, -angle)
    edges = [p[0] for p in panels]
    bottom, top, blank = ([p[1][i] for p in panels] for i in range(3))
    flush = [names[f] for f, p in enumerate(panels) if p[2]]
    return PanelCuts(twin, neighbour, m, midpoint, bevel, dihedral, length,
                     mesh.start[:-1].copy(), edges, sides, bottom, top, blank, thickness,
                     clip_depth, flush, [names[f] for f in square], unclipped)


def _clip_corners(mesh, planes, face, m, midpoint, length, inner, neighbour, panels, sides,
                  gap, thickness, names):
    """Clip the corners of the panels that overlap a panel across their node (node_cuts),
    replacing their entries of `panels` and `sides`. Returns (clip_depth (corners,): the
    depth of each corner's clip from its node along its bisector, nan where none;
    unclipped_corners: "P0012 at node 345" for each corner that overlaps a panel across
    its node where neither of the two is clipped)."""
    from .node_cuts import node_pairs, overlap_depths

    V = mesh.V
    n = len(face)
    nxt = mesh._next_corner()
    prev = np.empty(n, dtype=nxt.dtype)
    prev[nxt] = np.arange(n)
    normal = planes.normal[face]
    node = V[mesh.index]
    # the corner's bisector: the sum of its two edges' inward normals, in the panel's plane
    t_out = (V[mesh.index[nxt]] - node) / length[:, None]
    t_in = (node - V[mesh.index[prev]]) / length[prev][:, None]
    bisector = np.cross(normal, t_in) + np.cross(normal, t_out)
    bisector -= np.einsum("ij,ij->i", bisector, normal)[:, None] * normal
    size = np.linalg.norm(bisector, axis=1)
    bisector /= np.where(size > 0, size, 1.0)[:, None]
    # the clip's legs along the two edges must stay within MAX_CLIP_FRACTION of each
    limit = MAX_CLIP_FRACTION * np.minimum(length[prev] * np.einsum("ij,ij->i", bisector, -t_in),
                                           length * np.einsum("ij,ij->i", bisector, t_out))
    limit[size <= 0] = -np.inf
    halfspaces = np.empty((n, 4, 3))
    offsets = np.empty((n, 4))
    corner_depth = np.empty(n)       # of the panel's bottom and top corners, along bisector
    for f, (kept, (bottom, top, _), flush) in enumerate(panels):
        s = mesh.start[f]
        c = np.arange(s, mesh.start[f + 1])
        i = np.searchsorted(kept, c - s) % len(kept)   # the solid's corner at mesh corner c
        before, after = s + kept[i - 1], s + kept[i]
        n_f, o_f = planes.normal[f], planes.origin[f]
        halfspaces[c, 0], offsets[c, 0] = -n_f, -n_f @ o_f
        halfspaces[c, 1], offsets[c, 1] = n_f, n_f @ o_f + thickness
        inset = 0.0 if flush else gap / 2
        for column, e in ((2, before), (3, after)):
            halfspaces[c, column] = m[e]
            offsets[c, column] = np.einsum("ij,ij->i", m[e], midpoint[e]) - inset
        low = planes.to_3d(f, bottom[i]) - node[c]
        high = planes.to_3d(f, top[i]) + thickness * n_f - node[c]
        corner_depth[c] = np.maximum(np.einsum("ij,ij->i", low, bisector[c]),
                                     np.einsum("ij,ij->i", high, bisector[c]))
    # Near a reflex corner the panel is the union of two such polytopes, one per edge
    # plane (each edge's plane twice): both are checked, against the panels that share an
    # edge with it too (the joint plane keeps them apart only along the edge), and the
    # corner's own clip, whose legs would point out of the panel, is refused.
    reflex = np.flatnonzero(np.einsum("ij,ij->i", np.cross(t_in, t_out), normal) < 0)
    owner = np.r_[np.arange(n), reflex]          # the corner of each polytope
    halfspaces = np.concatenate([halfspaces, halfspaces[reflex]])
    offsets = np.concatenate([offsets, offsets[reflex]])
    halfspaces[reflex, 3], offsets[reflex, 3] = halfspaces[reflex, 2], offsets[reflex, 2]
    halfspaces[n:, 2], offsets[n:, 2] = halfspaces[n:, 3], offsets[n:, 3]
    second = np.full(n, -1)
    second[reflex] = n + np.arange(len(reflex))
    pairs, shares_edge = node_pairs(mesh.index, face, np.c_[face[inner], neighbour[inner]])
    pairs = pairs[~shares_edge | (second[pairs[:, 0]] >= 0) | (second[pairs[:, 1]] >= 0)]
    p0, p1 = pairs[:, 0], pairs[:, 1]
    split0, split1 = second[p0] >= 0, second[p1] >= 0
    pairs = np.concatenate([pairs, np.c_[second[p0], p1][split0],
                            np.c_[p0, second[p1]][split1],
                            np.c_[second[p0], second[p1]][split0 & split1]])
    a, c = owner[pairs[:, 0]], owner[pairs[:, 1]]
    reach = 2.0 * (np.maximum(np.maximum(length[a], length[prev[a]]),
                              np.maximum(length[c], length[prev[c]])) + thickness)
    depths, overlapping = overlap_depths(halfspaces, offsets, pairs, bisector[owner],
                                         node[owner], reach, CLIP_INTERIOR * thickness)
    overlap = np.full(n, -np.inf)
    np.maximum.at(overlap, owner, depths)
    needed = overlap > -np.inf
    depth = np.maximum(overlap, corner_depth) + CLIP_MARGIN * thickness
    clip = needed & (depth <= limit)
    for f in np.unique(face[clip]).tolist():
        s, e = mesh.start[f], mesh.start[f + 1]
        clipped = _cut_with_clips(planes, f, panels[f], clip[s:e], -bisector[s:e],
                                  node[s:e] + depth[s:e, None] * bisector[s:e], m[s:e],
                                  midpoint[s:e], gap, thickness, names[f], length[s:e])
        if clipped is None:          # not every clip holds: the panel is left as it was
            clip[s:e] = False
        else:
            panels[f], sides[f] = clipped
    # a pair that overlaps stays so where neither of its corners is clipped
    left = overlapping & ~clip[a] & ~clip[c]
    clip_depth = np.where(clip, depth, np.nan)
    unclipped = [f"{names[face[k]]} at node {mesh.index[k]}"
                 for k in np.unique(np.r_[a[left], c[left]]).tolist()]
    return clip_depth, unclipped


def _cut_with_clips(planes, f, panel, clip, clip_normal, clip_point, m, point, gap, thickness,
                    name, lengths):
    """((kept edges, faces, flush), sides) of face f (panel: its entry of panel_cuts without
    clips) cut by its kept edges' planes (normals m, through `point`, per corner) and, before
    the edge of each corner where `clip`, that corner's clip plane (outward normal
    clip_normal, through clip_point, normal to the panel); None if a clip would not hold
    (the outline would vanish, or a clip be cut away by the others)."""
    kept, _, flush = panel
    normals, points, insets, edge_of = [], [], [], []   # edge_of: -1 for a clip
    for j in range(len(m)):
        if clip[j]:
            normals.append(clip_normal[j])
            points.append(clip_point[j])
            insets.append(0.0)
            edge_of.append(-1)
        if j in kept:
            normals.append(m[j])
            points.append(point[j])
            insets.append(0.0 if flush else gap / 2)
            edge_of.append(j)
    edge_of, normals = np.array(edge_of), np.array(normals)
    try:
        active, polygons = _panel_faces(planes, f, normals, np.array(points),
                                        0.0 if flush else gap, thickness, name, lengths,
                                        np.array(insets))
    except ValueError:
        return None
    if np.count_nonzero(edge_of[active] < 0) < np.count_nonzero(edge_of < 0):
        return None
    return (edge_of[active][edge_of[active] >= 0], polygons, flush), normals[active]


def panel_outlines(mesh, planes, gap=0.0, thickness=0.0, boundary_cut=DEFAULT_BOUNDARY_CUT):
    """Per face, the (k, 2) corners of its glass outline in its frame (mm): panel_cuts'
    blank. With thickness 0 (or coplanar neighbours and square edges) it is the mesh
    corners projected onto the plane with each edge moved inwards by gap / 2. Raises as
    panel_cuts."""
    return panel_cuts(mesh, planes, gap, thickness, boundary_cut).blank


def _cut_normals(t, within, normal):
    """(corners, 3) unit normals, outwards from the panel (normal: its panel's normal), of
    the cut planes through the edges along t that contain `within`."""
    m = np.cross(t, within)
    m /= np.linalg.norm(m, axis=1)[:, None]
    # outwards from the panel: t x n points out of a counter-clockwise face
    m[np.einsum("ij,ij->i", m, np.cross(t, normal)) < 0] *= -1
    return m


def _check_simple(mesh, planes, names):
    outlines = []
    for f, (a, b) in enumerate(zip(mesh.start[:-1], mesh.start[1:])):
        P = mesh.V[mesh.index[a:b]] - planes.origin[f]
        outlines.append(np.c_[P @ planes.e1[f], P @ planes.e2[f]])
    crossed = [names[f] for f in np.flatnonzero(~simple_polygons(outlines))]
    if crossed:
        raise InvalidMeshError(
            f"{len(crossed)} panels cross themselves when laid into their planes ("
            f"{', '.join(crossed[:5])}{', ...' if len(crossed) > 5 else ''}): no glass panel "
            "can have such an outline; where a PQ mesh is far from planar, planarisation can "
            "fold narrow panels")


def _panel_faces(planes, f, m, point, gap, thickness, name, lengths, inset=None, check=True):
    """(kept cut ids, (bottom, top, blank)) of face f: its cut planes (unit outward normals
    m (k, 3) through `point` (k, 3)) met with its plane at heights 0 and thickness, each
    moved inwards by `inset` (k,) (default gap / 2), as lines in f's frame. ValueError if
    the outline vanishes or (with `check`) the three are not all simple polygons."""
    e1, e2, n, o = planes.e1[f], planes.e2[f], planes.normal[f], planes.origin[f]
    q = np.c_[m @ e1, m @ e2]     # the lines' normals in the frame (not unit: cos of the bevel)
    size = np.linalg.norm(q, axis=1)
    q /= size[:, None]
    u = np.c_[-q[:, 1], q[:, 0]]  # counter-clockwise along the outline
    inset = np.full(len(m), gap / 2) if inset is None else inset
    r = (np.einsum("ij,ij->i", m, point - o) - inset) / size
    lift = (m @ n) / size         # the line's outward shift per mm of height
    offsets = (r, r - thickness * lift, np.maximum(r, r - thickness * lift))
    active = list(range(len(m)))
    while True:
        polygons = [_meet_lines(q * d[:, None], u, active) for d in offsets]
        kept = [np.einsum("ij,ij->i", np.roll(p, -1, axis=0) - p, u[active])
                for p in polygons]
        worst = np.min(kept, axis=0)
        i = int(np.argmin(worst))
        if worst[i] > 1e-9 * lengths.max():
            break
        if len(active) == 3:
            polygons = None
            break
        del active[i]
    if polygons is None or (check and not simple_polygons(polygons).all()):
        raise ValueError(f"a joint gap of {gap:g} mm is too large for panel {name}: its "
                         f"outline would vanish (its shortest edge is {lengths.min():.1f} mm)")
    return np.array(active), polygons


def _meet_lines(base, u, active):
    """Corners of the polygon of the lines (base[i], u[i]), i in `active`: corner j where
    line active[j - 1] meets line active[j]."""
    return np.array([_meet(base[a], u[a], base[b], u[b])
                     for a, b in zip(active[-1:] + active[:-1], active)])


def is_simple_polygon(outline):
    """True if no two non-neighbouring edges of the closed (k, 2) outline meet and it turns
    counter-clockwise."""
    return bool(simple_polygons([outline])[0])


def simple_polygons(outlines):
    """(len(outlines),) bool: is_simple_polygon of each closed (k, 2) outline of the sequence,
    tested together per corner count (thousands of panels in a few array operations)."""
    simple = np.zeros(len(outlines), dtype=bool)
    counts = np.array([len(o) for o in outlines], dtype=int)
    for k in np.unique(counts):
        which = np.flatnonzero(counts == k)
        a = np.stack([np.asarray(outlines[w], dtype=float) for w in which])   # (g, k, 2)
        following, i, j = _edge_pairs(int(k))
        b = a[:, following]

        def side(p, q, r):
            return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - \
                   (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])

        ai, bi, aj, bj = a[:, i], b[:, i], a[:, j], b[:, j]
        crosses = ((side(ai, bi, aj) * side(ai, bi, bj) <= 0) &
                   (side(aj, bj, ai) * side(aj, bj, bi) <= 0)).any(axis=1)
        twice_area = (a[..., 0] * b[..., 1]).sum(axis=1) - (a[..., 1] * b[..., 0]).sum(axis=1)
        simple[which] = ~crosses & (twice_area > 0)
    return simple


@functools.lru_cache(maxsize=None)
def _edge_pairs(k):
    """(following corner per corner, i, j) of a closed outline of k corners: the pairs i < j
    of edges (corner c to following[c]) that are not neighbours."""
    i, j = np.triu_indices(k, 2)
    keep = (j - i) != k - 1
    return (np.arange(k) + 1) % k, i[keep], j[keep]


def polygon_area(outline):
    """Area of a (k, 2) counter-clockwise outline (shoelace)."""
    x, y = outline[:, 0], outline[:, 1]
    following = _edge_pairs(len(outline))[0]
    return 0.5 * float(np.dot(x, y[following]) - np.dot(y, x[following]))


def edge_lengths(points):
    """(k,) lengths of the closed polygon's edges, corner c to corner c + 1; points (k, 2)
    or (k, 3)."""
    return np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)


def check_gap(gap):
    """gap as a float; ValueError unless it is a finite length >= 0 (mm)."""
    return check_length(gap, "the joint gap")


def _meet(pa, a, pb, b):
    """Where the line through pa along a meets the line through pb along b (pb if they are
    parallel: the two edges continue each other)."""
    cross = a[0] * b[1] - a[1] * b[0]
    if abs(cross) < 1e-9:
        return pb
    d = pb - pa
    return pa + (d[0] * b[1] - d[1] * b[0]) / cross * a
