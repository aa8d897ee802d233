"""Pairs of glass panels that share one rectangle on a cut sheet: two triangles or
trapezoids, one turned against the other and laid along it, waste far less than their two
bounding rectangles (two equal right triangles, the second turned half a turn, make one
rectangle). Numpy and scipy; no FreeCAD.

    pairs, turns, shifts, mirrored, boxes = pair_panels(outlines, areas, single_boxes, kerf,
                                                        usable, mirror=False)

Which pairs are tried: each panel with its PAIR_NEIGHBOURS nearest panels in the size of
their smallest bounding rectangles (single_boxes, from cut_sheets.panel_orientations; log
width and height), PAIR_NEIGHBOURS_POOR for a panel whose glass fills less than PAIR_FILL
of that rectangle (triangles, trapezoids: most of the waste), fewer if that makes more
than MAX_PARTNERS in all (thousands of triangles). How: panel B is turned so
that an edge of its convex hull runs along an edge of A's hull the other way round, B on
the far side of that edge's line, one kerf beyond it (so the two are a kerf apart: each
lies on its own side of the line), the edges' starts, ends or midpoints level; of A's and
B's PAIR_EDGES longest hull edges, every such placement is tried, and of each the smallest
bounding rectangle with a side along an edge of either hull (it holds both; the smallest
of all may have its side along an edge of the pair's common hull instead). Pairs are then
taken greedily, the largest saving first: the area the two rectangles, each grown by the
kerf, lose against the pair's rectangle grown by the kerf (what the packer places); the
pair must fit the usable sheet. With `mirror` (uncoated glass only: a coated pane has a
coated side), B is also tried mirrored (x -> -x in its frame, before the turn), so that a
panel can pair with one of the other hand; a mirrored pose is taken only where its
rectangle is MIRROR_GAIN smaller than the best pose without (a mirrored panel is work for
the glazier: it is cut from the other side). docs/benchmarks/fabrication.md has the figures.
"""

import numpy as np
from scipy.spatial import cKDTree


PAIR_NEIGHBOURS = 4      # partners tried per panel, nearest in bounding-rectangle size,
PAIR_NEIGHBOURS_POOR = 24  # and per panel that fills less than PAIR_FILL of its rectangle
PAIR_FILL = 0.8
MAX_PARTNERS = 16000     # partners tried in all, at most (unless 4 each is more)
PAIR_EDGES = 3           # the longest hull edges of each panel along which they are joined
CHUNK = 4096             # placements evaluated at once (memory)
MIRROR_GAIN = 0.01       # a mirrored pose must save this share of the pair's rectangle


def pair_panels(outlines, areas, single_boxes, kerf, usable, mirror=False):
    """Pairs of the (k, 2) outlines (mm) that nest as one rectangle (module docstring).
    areas (n,): the outlines' areas; single_boxes (n, 2): each outline's smallest bounding
    rectangle (w, h); usable (w, h): the sheet inside its margins; mirror: whether a panel
    may be mirrored. Returns (pairs (p, 2) int: panel ids; turns (p, 2) rad, shifts
    (p, 2, 2) mm and mirrored (p, 2) bool: panel pairs[q, m]'s corner c goes to
    R(turns[q, m]) S c + shifts[q, m] (R counter-clockwise, S = diag(-1, 1) where mirrored,
    else 1) in the pair's frame, in which the pair lies inside [0, W] x [0, H]; boxes
    (p, 2): (W, H), W >= H)."""
    empty = (np.zeros((0, 2), dtype=int), np.zeros((0, 2)), np.zeros((0, 2, 2)),
             np.zeros((0, 2), dtype=bool), np.zeros((0, 2)))
    ids = np.flatnonzero((np.asarray(areas) > 0) & (np.min(single_boxes, axis=1) > 0))
    if len(ids) < 2:  # outlines without area are no glass to pair
        return empty
    outlines = [outlines[f] for f in ids]
    areas, single_boxes, n = np.asarray(areas)[ids], np.asarray(single_boxes)[ids], len(ids)
    poor = areas < PAIR_FILL * single_boxes[:, 0] * single_boxes[:, 1]
    partners = np.where(poor, PAIR_NEIGHBOURS_POOR, PAIR_NEIGHBOURS)
    if partners.sum() > MAX_PARTNERS and poor.any():  # bounded work: fewer for the poor
        spare = MAX_PARTNERS - PAIR_NEIGHBOURS * (n - poor.sum())
        partners[poor] = max(PAIR_NEIGHBOURS, spare // poor.sum())
    size = np.log(single_boxes)
    k = min(partners.max() + 1, n)
    _, near = cKDTree(size).query(size, k=k)
    tried = np.arange(k)[None] <= partners[:, None]
    i = np.repeat(np.arange(n), k)[tried.ravel()]
    j = near.ravel()[tried.ravel()]
    i, j = np.unique(np.sort(np.c_[i, j][i != j], axis=1), axis=0).T
    hulls = [_hull(np.asarray(o, dtype=np.float64)) for o in outlines]
    corners = np.array([len(h) for h in hulls])
    K = corners.max()
    # hulls and, with mirror, their mirror images (x -> -x, corners reversed:
    # counter-clockwise again): (n, 1 or 2, K, 2)
    H = np.array([[_padded(h, K)] + ([_padded(mirrored_outline(h)[::-1], K)] if mirror else [])
                  for h in hulls])
    edges = np.stack([_longest_edges(H[:, m], corners) for m in range(H.shape[1])],
                     axis=1)                                        # (n, 1 or 2, PAIR_EDGES)
    grown = (single_boxes + kerf).prod(axis=1)
    combos = np.array(np.meshgrid(np.arange(PAIR_EDGES), np.arange(PAIR_EDGES), np.arange(3),
                                  np.arange(2 if mirror else 1),
                                  indexing="ij")).reshape(4, -1).T
    # (27 or 54, 4): A's edge, B's edge, alignment, B mirrored
    by_size = np.argsort(np.maximum(corners[i], corners[j]), kind="stable")
    pi = np.repeat(by_size, len(combos))   # chunks of pairs with as few corners as can be
    ci = np.tile(np.arange(len(combos)), len(i))
    pair_area = np.empty((len(i), len(combos)))
    for start in range(0, len(pi), CHUNK):
        p, c = pi[start:start + CHUNK], ci[start:start + CHUNK]
        a, b, flip = i[p], j[p], combos[c, 3]
        k = max(corners[a].max(), corners[b].max())  # the hulls padded to k corners
        B, _, _ = _joined(H[a, 0, :k], H[b, flip, :k], corners[a], corners[b],
                          edges[a, 0, combos[c, 0]], edges[b, flip, combos[c, 1]],
                          combos[c, 2], kerf)
        _, w, h = _smallest_box(np.concatenate([H[a, 0, :k], B], axis=1), k, usable)
        ok = (np.maximum(w, h) <= max(usable)) & (np.minimum(w, h) <= min(usable))
        pair_area[p, c] = np.where(ok, (w + kerf) * (h + kerf), np.inf)
    if mirror:  # a mirrored pose only where it is MIRROR_GAIN better than the best plain one
        flipped = combos[:, 3] == 1
        plain_best = pair_area[:, ~flipped].min(axis=1)
        pair_area[:, flipped] = np.where(
            pair_area[:, flipped] < (1.0 - MIRROR_GAIN) * plain_best[:, None],
            pair_area[:, flipped], np.inf)
    pose = np.argmin(pair_area, axis=1)
    best = pair_area[np.arange(len(i)), pose]
    saving = grown[i] + grown[j] - best
    order = np.argsort(-saving, kind="stable")
    order = order[saving[order] > 1e-6 * (grown[i] + grown[j])[order]]  # not two rectangles
    used = np.zeros(n, dtype=bool)
    chosen = []
    for p in order:
        if not (used[i[p]] or used[j[p]]):
            used[i[p]] = used[j[p]] = True
            chosen.append(p)
    if not chosen:
        return empty
    chosen = np.array(chosen)
    pairs = np.c_[i[chosen], j[chosen]]
    a, b, (ea, eb, align, flip) = i[chosen], j[chosen], combos[pose[chosen]].T
    B, turn, shift = _joined(H[a, 0], H[b, flip], corners[a], corners[b], edges[a, 0, ea],
                             edges[b, flip, eb], align, kerf)
    theta = _smallest_box(np.concatenate([H[a, 0], B], axis=1), K, usable)[0]
    turns = np.c_[theta, theta + turn]
    shifts = np.stack([np.zeros_like(shift), _turn_many(shift[:, None], theta)[:, 0]], axis=1)
    mirrored = np.c_[np.zeros(len(pairs), dtype=bool), flip.astype(bool)]
    boxes = np.zeros((len(pairs), 2))
    for q, members in enumerate(pairs):
        placed = []
        for f, t, s, m in zip(members, turns[q], shifts[q], mirrored[q]):
            outline = np.asarray(outlines[f], dtype=np.float64)
            placed.append(_turn(mirrored_outline(outline) if m else outline, t) + s)
        lo = np.minimum(*(c.min(axis=0) for c in placed))
        W, Hh = np.maximum(*(c.max(axis=0) for c in placed)) - lo
        shifts[q] -= lo
        if W < Hh:  # long side along x: a quarter turn, (x, y) -> (Hh - y, x)
            turns[q] += np.pi / 2
            shifts[q] = _turn(shifts[q], np.pi / 2) + (Hh, 0.0)
            W, Hh = Hh, W
        boxes[q] = W, Hh
    return ids[pairs], turns, shifts, mirrored, boxes


def mirrored_outline(points):
    """(k, 2) points mirrored in the y-axis: x -> -x (the corner order kept, so a polygon's
    orientation is reversed)."""
    return np.asarray(points, dtype=np.float64) * (-1.0, 1.0)


def _padded(hull, K):
    """The (k, 2) hull padded to K corners with copies of its last one."""
    return np.vstack([hull, np.repeat(hull[-1:], K - len(hull), axis=0)])


def _hull(points):
    """Corners of the convex hull of (k, 2) points, counter-clockwise, none on a straight
    line between its neighbours (Andrew's monotone chain; an outline has a few corners)."""
    P = sorted(map(tuple, points))

    def chain(points):
        out = []
        for q in points:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (q[1] - out[-2][1]) -
                                     (out[-1][1] - out[-2][1]) * (q[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(q)
        return out[:-1]

    return np.array(chain(P) + chain(P[::-1]))


def _longest_edges(H, corners):
    """(c, PAIR_EDGES): the indices of the PAIR_EDGES longest edges (corner e to e + 1) of
    each hull (c, K, 2) of corners (c,) corners, padded with copies of its last one; longest
    first; a hull with fewer edges repeats its longest."""
    e = np.arange(H.shape[1])[None]
    nxt = np.where(e + 1 < corners[:, None], e + 1, 0)
    lengths = np.linalg.norm(np.take_along_axis(H, nxt[..., None], axis=1) - H, axis=2)
    lengths[e >= corners[:, None]] = -1.0                          # padding
    order = np.argsort(-lengths, axis=1, kind="stable")[:, :PAIR_EDGES]
    return np.where(np.take_along_axis(lengths, order, axis=1) >= 0, order, order[:, :1])


def _joined(HA, HB, na, nb, ea, eb, align, kerf):
    """Hull B (m, K, 2) turned and moved against edge ea of hull A (module docstring):
    (moved corners (m, K, 2), turn (m,) rad, shift (m, 2)); B's corner q goes to
    R(turn) q + shift. na, nb (m,): the hulls' corner counts (padded with copies of the
    last corner); edge e runs from corner e to the next."""
    m = len(HA)
    rows = np.arange(m)
    a0, a1 = HA[rows, ea], HA[rows, (ea + 1) % na]
    b0, b1 = HB[rows, eb], HB[rows, (eb + 1) % nb]
    da, db = a1 - a0, b1 - b0
    la, lb = np.linalg.norm(da, axis=1), np.linalg.norm(db, axis=1)
    d = da / la[:, None]
    outward = np.c_[d[:, 1], -d[:, 0]]
    turn = np.arctan2(-da[:, 1], -da[:, 0]) - np.arctan2(db[:, 1], db[:, 0])
    slide = np.choose(align, [np.zeros(m), la - lb, (la - lb) / 2])
    target = a1 + kerf * outward - slide[:, None] * d
    shift = target - _turn_many(b0[:, None], turn)[:, 0]
    return _turn_many(HB, turn) + shift[:, None], turn, shift


def _smallest_box(points, K, usable):
    """(angle (m,), w (m,), h (m,)): of the directions of the edges of the two padded hulls
    (corners 0..K-1 and K..2K-1 of points (m, 2K, 2)), the one whose turn to the x-axis
    gives the smallest bounding box of the points that fits the usable sheet (w, h) in one
    of its two directions, and that box (if none fits, one that does not)."""
    nxt = np.r_[np.arange(1, K), 0, np.arange(K + 1, 2 * K), K]
    e = points[:, nxt] - points                                     # (m, 2K, 2)
    length = np.hypot(e[..., 0], e[..., 1])
    padding = length == 0                      # not a direction
    length[padding] = 1.0
    c = np.where(padding, 1.0, e[..., 0] / length)   # the turn of e onto the x-axis
    s = np.where(padding, 0.0, -e[..., 1] / length)
    lo_x = hi_x = lo_y = hi_y = None
    for q in range(points.shape[1]):  # corners one by one: (m, 2K) arrays, not (m, 2K, 2K)
        px, py = points[:, q, 0:1], points[:, q, 1:2]
        x, y = c * px - s * py, s * px + c * py
        if lo_x is None:
            lo_x, hi_x, lo_y, hi_y = x, x.copy(), y, y.copy()
        else:
            np.minimum(lo_x, x, out=lo_x)
            np.maximum(hi_x, x, out=hi_x)
            np.minimum(lo_y, y, out=lo_y)
            np.maximum(hi_y, y, out=hi_y)
    w, h = hi_x - lo_x, hi_y - lo_y
    fits = (np.maximum(w, h) <= max(usable)) & (np.minimum(w, h) <= min(usable)) & ~padding
    rows = np.arange(len(points))
    k = np.argmin(np.where(fits, w * h, np.inf), axis=1)
    return np.arctan2(s[rows, k], c[rows, k]), w[rows, k], h[rows, k]


def _turn(points, angle):
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def _turn_many(points, angle):
    """points (m, k, 2) each turned by its angle (m,) counter-clockwise."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return np.stack([c * points[..., 0] - s * points[..., 1],
                     s * points[..., 0] + c * points[..., 1]], axis=-1)
