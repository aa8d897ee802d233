"""Cut sheets of the glass panels: each panel laid flat (its outline as from
panel_geometry.panel_outlines), turned to its smallest bounding rectangle, nested on stock
glass sheets with rotation, and written as DXF and SVG. Numpy and scipy; no FreeCAD.

    layout = layout_cut_sheets(outlines, names)        # on 6000 x 3210 mm sheets
    layout.utilisation, layout.sheet_utilisation, layout.oversize
    write_cut_sheets_dxf("cutsheets.dxf", layout)
    write_cut_sheets_svg("cutsheets.svg", layout)

Orientation: each outline is turned so that its minimal-area bounding rectangle (rotating
calipers over its convex hull's edges) is axis-parallel, long side along x; where that
rectangle fits no sheet in either direction, the smallest bounding rectangle over 1-degree
steps that does fit is taken. A panel that fits in no orientation is oversize: it is left
off the sheets and listed (`oversize`), the rest is laid out. The outline is only turned
and translated, so the edge lengths are those of the panel. It is never mirrored unless
`mirror` is asked for (off by default: coated glass has a coated side, and a mirrored
outline cut from it would put the coating on the wrong face); with `mirror` a panel may be
laid mirrored in a pair (below), its label then ends in MIRRORED_MARK, and the layout
lists it (`mirrored_panels`).

Pairs: two panels that waste less together than apart, triangles and trapezoids above all,
are joined into one item: one turned so that an edge of it runs along an edge of the other
the other way round (half a turn, for two equal panels), a kerf apart, in the smallest
rectangle that holds both (panel_pairs.pair_panels: two equal right triangles make one
rectangle; with `mirror`, the other may also be mirrored).

Nesting: the items' rectangles (pairs and the panels left alone), each grown by the kerf,
are packed sheet by sheet with MaxRects (Jylanki, "A thousand ways to pack the bin", 2010):
a sheet keeps the list of its maximal free rectangles, and the item placed next is, of the
PACK_WINDOW largest items left that fit and both of their 90-degree turns, the one whose
short-side leftover in some free rectangle is the smallest (best short side fit; the larger
one on ties). A new sheet starts when nothing left fits. docs/benchmarks/fabrication.md
compares it with libnest2d (python3-pynest2d) and the row packer it replaced.

`margin`: the trim along the sheet's edges; `kerf`: the spacing between neighbouring
panels (cut and break-out). Utilisation: glass area (outlines) / area of the sheets used.

DXF: R12 (AC1009) ASCII, millimetres: every outline a closed POLYLINE on layer PANELS, its
name a centred TEXT inside it on layer LABELS, each sheet's border a closed POLYLINE and its
title (number and utilisation) a TEXT on layer SHEETS; sheet s (0-based) has its lower-left
corner at (0, -s * (sheet height + SHEET_SPACING)). Oversize panels are drawn below the
sheets, under a red title, on layer OVERSIZE (red). FreeCAD's importDXF can write DXF
headless, but it goes through Draft objects in a document; R12 written here needs nothing
and every CAD and cutting program reads it. SVG: the same drawing, sheets one under the
other, lengths in mm.
"""

from dataclasses import dataclass

import numpy as np

from .panel_geometry import polygon_area
from .panel_pairs import mirrored_outline, pair_panels

DEFAULT_SHEET = (6000.0, 3210.0)  # mm: a "jumbo" float-glass sheet (EN 572-2 stock size)
DEFAULT_MARGIN = 20.0             # mm: trim along the sheet's edges
DEFAULT_KERF = 10.0               # mm: between neighbouring panels on a sheet
SHEET_SPACING = 500.0             # mm: between sheets in the DXF and SVG drawings
MIRRORED_MARK = " (M)"            # after the name of a panel laid mirrored
MAX_TEXT_HEIGHT = 50.0            # mm
ANGLE_STEP_DEG = 1.0              # orientations tried for a panel whose smallest box fits no sheet
PACK_WINDOW = 64                  # the largest panels left among which the next one is chosen


@dataclass(frozen=True)
class CutSheetLayout:
    """Where every panel goes. Per panel: its sheet index (-1: oversize, on no sheet), its
    outline (k, 2) in that sheet's coordinates (mm, origin at the sheet's lower-left corner;
    an oversize panel's relative to the lower-left corner of the oversize row), the turn
    from its frame to the sheet (degrees, counter-clockwise), the point inside it where its
    name is written, the text height, its area (mm^2) and whether it is laid mirrored (its
    outline mirrored, x -> -x in its frame, before the turn); `mirror`: whether that was
    allowed."""

    sheet_size: tuple
    margin: float
    kerf: float
    names: list
    sheet: np.ndarray
    outlines: list
    rotation_deg: np.ndarray
    label_points: np.ndarray
    text_heights: np.ndarray
    areas_mm2: np.ndarray
    mirror: bool
    mirrored: np.ndarray

    @property
    def sheet_count(self):
        return int(self.sheet.max()) + 1 if len(self.sheet) and self.sheet.max() >= 0 else 0

    @property
    def oversize(self):
        """Names of the panels that fit no sheet in any orientation."""
        return [self.names[f] for f in np.flatnonzero(self.sheet < 0)]

    @property
    def mirrored_panels(self):
        """Names of the panels laid mirrored (only with `mirror`)."""
        return [self.names[f] for f in np.flatnonzero(self.mirrored)]

    def label(self, f):
        """The text written on panel f: its name, marked if it is laid mirrored."""
        return self.names[f] + (MIRRORED_MARK if self.mirrored[f] else "")

    @property
    def sheet_utilisation(self):
        """(sheets,) glass area on each sheet / the sheet's area."""
        placed = self.sheet >= 0
        glass = np.bincount(self.sheet[placed], self.areas_mm2[placed],
                            minlength=self.sheet_count)
        return glass / (self.sheet_size[0] * self.sheet_size[1])

    @property
    def utilisation(self):
        """Glass area on the sheets / the area of all the sheets used (0 without sheets)."""
        return float(self.sheet_utilisation.mean()) if self.sheet_count else 0.0

    def summary(self):
        """The layout's figures for report.json (JSON-safe)."""
        return {"sheet_size_mm": [float(x) for x in self.sheet_size],
                "margin_mm": float(self.margin), "kerf_mm": float(self.kerf),
                "sheets": self.sheet_count, "utilisation": self.utilisation,
                "sheet_utilisation": self.sheet_utilisation.tolist(),
                "oversize_panels": self.oversize, "mirror": bool(self.mirror),
                "mirrored_panels": self.mirrored_panels}


def check_sheet_options(sheet_size, margin, kerf):
    """(width, height, margin, kerf) as floats; ValueError unless the sheet is two finite
    lengths > 0, margin and kerf finite lengths >= 0 and the margins leave room (mm)."""
    try:
        width, height = (float(x) for x in sheet_size)
    except (TypeError, ValueError):
        raise ValueError(f"the sheet size must be two lengths > 0 in mm, got {sheet_size!r}") from None
    if not (np.isfinite(width) and np.isfinite(height) and width > 0 and height > 0):
        raise ValueError(f"the sheet size must be two lengths > 0 in mm, got {sheet_size!r}")
    margin, kerf = float(margin), float(kerf)
    if not np.isfinite(margin) or margin < 0 or 2 * margin >= min(width, height):
        raise ValueError(f"the sheet margin must be >= 0 mm and leave room on the sheet, got {margin!r}")
    if not np.isfinite(kerf) or kerf < 0:
        raise ValueError(f"the kerf must be a length in mm >= 0, got {kerf!r}")
    return width, height, margin, kerf


def check_mirror(mirror):
    """`mirror` as a bool; ValueError unless it is True or False."""
    if not isinstance(mirror, (bool, np.bool_)):
        raise ValueError(f"mirror must be True or False, got {mirror!r}")
    return bool(mirror)


def layout_cut_sheets(outlines, names, sheet_size=DEFAULT_SHEET, margin=DEFAULT_MARGIN,
                      kerf=DEFAULT_KERF, mirror=False):
    """Nest the panel outlines ((k, 2) arrays, mm) on sheets of `sheet_size` (see the module
    docstring); `mirror`: whether panels may be laid mirrored (uncoated glass only). Returns
    a CutSheetLayout. Panels that fit no sheet are listed in its `oversize`, never an
    error. Raises ValueError for a bad sheet size, margin, kerf or mirror."""
    width, height, margin, kerf = check_sheet_options(sheet_size, margin, kerf)
    mirror = check_mirror(mirror)
    outlines = [np.asarray(o, dtype=np.float64) for o in outlines]
    areas = np.array([polygon_area(o) for o in outlines])
    sheet, angle, shift, mirrored, boxes = nest_panels(
        outlines, areas, (width - 2 * margin, height - 2 * margin), kerf, mirror)
    shift[sheet >= 0] += margin
    x = 0.0  # oversize panels in one row, below the sheets
    for f in np.flatnonzero(sheet < 0):
        shift[f] += (x, 0.0)
        x += boxes[f, 0] + SHEET_SPACING
    laid = [_rotate(mirrored_outline(o) if mirrored[f] else o, angle[f]) + shift[f]
            for f, o in enumerate(outlines)]
    rotation = np.degrees(angle) % 360.0
    labels = label_points(laid)
    heights = np.array([min(MAX_TEXT_HEIGHT, 0.12 * np.ptp(o, axis=0).min()) for o in laid])
    return CutSheetLayout((width, height), margin, kerf, list(names), sheet, laid,
                          rotation, labels, heights, areas, mirror, mirrored)


def nest_panels(outlines, areas, usable, kerf, mirror=False):
    """Where the (k, 2) outlines (mm, areas (n,)) go on sheets whose area inside the margins
    is usable (w, h), a kerf apart, mirrored or not (module docstring): (sheet (n,) int, -1
    for a panel that fits no sheet; angle (n,) rad, shift (n, 2) mm and mirrored (n,) bool:
    corner c of outline f goes to R(angle[f]) S c + shift[f], R counter-clockwise, S =
    diag(-1, 1) where mirrored, in its sheet's usable area (origin at its lower-left corner;
    an oversize panel's box at the origin); boxes (n, 2): each panel's smallest bounding
    rectangle (panel_orientations))."""
    usable = np.asarray(usable, dtype=np.float64)
    turns, boxes, fits = panel_orientations(outlines, usable)
    # each panel's place in its item (a pair, or itself alone): corner c -> R(angle) c + shift
    angle = turns.copy()
    shift = np.array([-_rotate(o, t).min(axis=0) for o, t in zip(outlines, turns)]).reshape(-1, 2)
    placed = np.flatnonzero(fits)
    pairs, pair_turns, pair_shifts, pair_mirrored, pair_boxes = pair_panels(
        [outlines[f] for f in placed], areas[placed], boxes[placed], kerf, usable, mirror)
    pairs = placed[pairs]
    angle[pairs], shift[pairs] = pair_turns, pair_shifts
    mirrored = np.zeros(len(outlines), dtype=bool)
    mirrored[pairs] = pair_mirrored
    alone = np.setdiff1d(placed, pairs.ravel())
    members = [[f] for f in alone] + pairs.tolist()
    item_boxes = np.concatenate([boxes[alone], pair_boxes])
    sheet = np.full(len(outlines), -1, dtype=int)
    if members:
        item_sheet, item_corner, quarter = maxrects_pack(item_boxes + kerf, usable + kerf)
        for m, (s, corner, turned) in enumerate(zip(item_sheet, item_corner, quarter)):
            for f in members[m]:
                sheet[f] = s
                if turned:  # a quarter turn in the item's box: (x, y) -> (h - y, x)
                    angle[f] += np.pi / 2
                    shift[f] = _rotate(shift[f], np.pi / 2) + (item_boxes[m, 1], 0.0)
                shift[f] += corner
    return sheet, angle, shift, mirrored, boxes


def panel_orientations(outlines, usable):
    """(angles (n,) rad, boxes (n, 2): w >= h of each turned outline's bounding box, fits
    (n,) bool) for (k, 2) outlines and the usable sheet area (w, h): per outline the turn of
    its minimal-area bounding rectangle, long side along x, if that fits the usable area in
    one of its two directions; else the smallest fitting box over ANGLE_STEP_DEG steps;
    else (fits False) the minimal-area one. The minimal-area rectangle has a side along an
    edge of the convex hull (Freeman and Shapira 1975); the directions of all corner pairs
    include those edges."""
    n = len(outlines)
    if n == 0:
        return np.zeros(0), np.zeros((0, 2)), np.zeros(0, dtype=bool)
    P = _padded(outlines)  # (n, k, 2), short outlines padded with their last corner
    k = P.shape[1]
    i, j = np.triu_indices(k, 1)
    d = P[:, j] - P[:, i]
    calipers = -np.arctan2(d[..., 1], d[..., 0])  # (n, pairs)
    steps = np.broadcast_to(np.radians(np.arange(0.0, 180.0, ANGLE_STEP_DEG)), (n, 180))
    tolerance = 1e-9 * float(max(usable))
    result = None
    for angles in (calipers, steps):
        c, s = np.cos(angles)[..., None], np.sin(angles)[..., None]
        x = c * P[:, None, :, 0] - s * P[:, None, :, 1]
        y = s * P[:, None, :, 0] + c * P[:, None, :, 1]
        w, h = np.ptp(x, axis=2), np.ptp(y, axis=2)
        angles = np.where(w < h, angles + np.pi / 2, angles)  # long side along x
        w, h = np.maximum(w, h), np.minimum(w, h)
        fits = (w <= max(usable) + tolerance) & (h <= min(usable) + tolerance)
        area = w * h
        rows = np.arange(n)
        if result is None:  # the minimal-area rectangle, or the smallest one that fits
            best = np.where(fits.any(axis=1), np.argmin(np.where(fits, area, np.inf), axis=1),
                            np.argmin(area, axis=1))
            result = [angles[rows, best], np.c_[w[rows, best], h[rows, best]],
                      fits[rows, best]]
        else:  # the outlines no calipers' rectangle of which fits: 1-degree steps
            redo = ~result[2] & fits.any(axis=1)
            best = np.argmin(np.where(fits, area, np.inf), axis=1)
            result[0] = np.where(redo, angles[rows, best], result[0])
            result[1] = np.where(redo[:, None], np.c_[w[rows, best], h[rows, best]], result[1])
            result[2] = result[2] | redo
        if result[2].all():
            break
    return result[0], result[1], result[2]


def maxrects_pack(sizes, bin_size):
    """Pack rectangles (n, 2: w, h) into bins (w, h), MaxRects with best short side fit chosen
    over the PACK_WINDOW largest rectangles left that fit (module docstring). Every rectangle must fit the bin in one of
    its directions. Returns (bin index (n,), lower-left corner (n, 2), turned (n,) bool:
    placed as (h, w))."""
    sizes = np.asarray(sizes, dtype=np.float64)
    n = len(sizes)
    eps = 1e-9 * float(max(bin_size))
    sheet, corner, turned = np.full(n, -1), np.zeros((n, 2)), np.zeros(n, dtype=bool)
    area = sizes[:, 0] * sizes[:, 1]
    left = np.arange(n)
    current = -1
    while left.size:
        current += 1
        left = left[np.argsort(-area[left], kind="stable")]  # larger first
        free = np.array([[0.0, 0.0, bin_size[0], bin_size[1]]])
        while left.size and free.size:
            window = left[:PACK_WINDOW]
            w, h = sizes[window, 0][:, None], sizes[window, 1][:, None]
            fw, fh = free[None, :, 2] + eps, free[None, :, 3] + eps
            short = np.empty((2, len(window), len(free)))
            for k, (a, b) in enumerate(((w, h), (h, w))):
                da, db = fw - a, fh - b
                np.minimum(da, db, out=short[k])
                short[k][(da < 0) | (db < 0)] = np.inf
            short = short.transpose(1, 2, 0)  # (panel, free rectangle, turned)
            flat = int(np.argmin(short))  # first in the order: the larger panel on ties
            if not np.isfinite(short.flat[flat]):
                fits = _fits(sizes[left], free, eps)
                if len(window) == len(left) or not fits.any():
                    break
                left = np.r_[left[fits], left[~fits]]  # those that still fit to the front
                continue
            i, r, k = np.unravel_index(flat, short.shape)
            f = left[i]
            pw, ph = (sizes[f, 1], sizes[f, 0]) if k else (sizes[f, 0], sizes[f, 1])
            sheet[f], corner[f], turned[f] = current, free[r, :2], bool(k)
            left = np.delete(left, i)
            free = _split_free(free, free[r, 0], free[r, 1], pw, ph, eps)
            if left.size and free.size:  # drop free space no panel left can use
                smallest = sizes[left].min()
                free = free[np.minimum(free[:, 2], free[:, 3]) >= smallest - eps]
        if current >= n:
            raise AssertionError("maxrects_pack: a rectangle does not fit the bin")
    return sheet, corner, turned


def _fits(sizes, free, eps):
    """(n,) bool: which rectangles (n, 2) fit some free rectangle (m, 4) in some direction."""
    w, h = sizes[:, :1], sizes[:, 1:]
    fw, fh = free[None, :, 2], free[None, :, 3]
    return (((w <= fw + eps) & (h <= fh + eps)) | ((h <= fw + eps) & (w <= fh + eps))).any(axis=1)


def _split_free(free, x, y, w, h, eps):
    """The maximal free rectangles (m, 4: x, y, w, h) left after placing (x, y, w, h): each
    free rectangle it overlaps gives way to its up to four parts beside the placed one;
    a part inside another free rectangle is dropped (the rectangles kept whole were
    maximal and stay so)."""
    fx, fy, fw, fh = free.T
    hit = (fx < x + w - eps) & (fx + fw > x + eps) & (fy < y + h - eps) & (fy + fh > y + eps)
    keep, cut = free[~hit], free[hit]
    parts = np.repeat(cut[None], 4, axis=0)  # left, right, below, above
    parts[0, :, 2] = x - cut[:, 0]
    parts[1, :, 0] = x + w
    parts[1, :, 2] = cut[:, 0] + cut[:, 2] - (x + w)
    parts[2, :, 3] = y - cut[:, 1]
    parts[3, :, 1] = y + h
    parts[3, :, 3] = cut[:, 1] + cut[:, 3] - (y + h)
    parts = parts.reshape(-1, 4)
    parts = parts[(parts[:, 2] > eps) & (parts[:, 3] > eps)]
    every = np.concatenate([keep, parts])
    a, b = parts[:, None, :], every[None, :, :]
    inside = ((a[..., 0] >= b[..., 0] - eps) & (a[..., 1] >= b[..., 1] - eps) &
              (a[..., 0] + a[..., 2] <= b[..., 0] + b[..., 2] + eps) &
              (a[..., 1] + a[..., 3] <= b[..., 1] + b[..., 3] + eps))
    # a part is not inside itself; of two equal parts the later one goes
    among = inside[:, len(keep):]  # a view: parts inside parts
    among &= ~((among & among.T) & np.tri(len(parts), k=-1, dtype=bool).T)
    np.fill_diagonal(among, False)
    return np.concatenate([keep, parts[~inside.any(axis=1)]])


def _rotate(points, angle):
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def label_points(outlines):
    """(n, 2) a point well inside each outline: of its centroid and a 9 x 9 grid over its
    bounding box, the inside one farthest from its edges. Vectorised over the outlines
    (padded to the largest corner count with their last corner: an edge of length 0)."""
    if not outlines:
        return np.zeros((0, 2))
    P = _padded(outlines)                                   # (n, k, 2)
    lo, hi = P.min(axis=1), P.max(axis=1)
    t = np.linspace(0.1, 0.9, 9)
    u = np.stack(np.meshgrid(t, t, indexing="ij"), axis=-1).reshape(-1, 2)   # (81, 2)
    grid = lo[:, None] + u[None] * (hi - lo)[:, None]
    candidates = np.concatenate([_centroids(P)[:, None], grid], axis=1)     # (n, 82, 2)
    a, b = P, np.roll(P, -1, axis=1)
    e = b - a
    ee = np.einsum("nek,nek->ne", e, e)
    d = candidates[:, :, None] - a[:, None]                                 # (n, 82, k, 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.nan_to_num(np.einsum("npek,nek->npe", d, e) / ee[:, None]), 0, 1)
    clearance = np.linalg.norm(d - s[..., None] * e[:, None], axis=3).min(axis=2)
    py, px = candidates[..., 1:2], candidates[..., 0:1]
    ay, by, ax, bx = a[:, None, :, 1], b[:, None, :, 1], a[:, None, :, 0], b[:, None, :, 0]
    straddles = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (py - ay) * (bx - ax) / (by - ay)
    inside = (np.count_nonzero(straddles & (px < x_cross), axis=2) % 2) == 1
    clearance[~inside] = -1
    return candidates[np.arange(len(P)), np.argmax(clearance, axis=1)]


def _padded(outlines):
    k = max(len(o) for o in outlines)
    return np.array([np.vstack([o, np.repeat(o[-1:], k - len(o), axis=0)]) for o in outlines],
                    dtype=np.float64)


def _centroids(P):
    x, y = P[..., 0], P[..., 1]
    xn, yn = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    cross = x * yn - xn * y
    area = cross.sum(axis=1) / 2
    return np.c_[((x + xn) * cross).sum(axis=1), ((y + yn) * cross).sum(axis=1)] / (6 * area[:, None])


def _sheet_origin(layout, s):
    """Lower-left corner of sheet s in the drawing; s = -1: of the oversize row, below the
    sheets."""
    if s < 0:
        below = _sheet_origin(layout, max(layout.sheet_count - 1, 0))[1] - SHEET_SPACING
        return np.array([0.0, below - _oversize_height(layout)])
    return np.array([0.0, -s * (layout.sheet_size[1] + SHEET_SPACING)])


def _oversize_height(layout):
    return max((np.ptp(o[:, 1]) for o, s in zip(layout.outlines, layout.sheet) if s < 0),
               default=0.0)


def _sheet_title(layout, s):
    return (f"sheet {s + 1} of {layout.sheet_count}: "
            f"{100 * layout.sheet_utilisation[s]:.1f}% glass")


def _oversize_title(layout):
    return (f"OVERSIZE, on no sheet of {layout.sheet_size[0]:.0f} x {layout.sheet_size[1]:.0f}"
            f" mm: {', '.join(layout.oversize)}")


def _sheet_border(layout):
    w, h = layout.sheet_size
    return np.array([(0, 0), (w, 0), (w, h), (0, h)], dtype=np.float64)


def write_cut_sheets_dxf(path, layout):
    """The layout as a DXF R12 drawing (see the module docstring)."""
    out = ["0", "SECTION", "2", "HEADER", "9", "$ACADVER", "1", "AC1009",
           "9", "$INSUNITS", "70", "4"]
    lo = _sheet_origin(layout, -1 if layout.oversize else max(layout.sheet_count - 1, 0))
    hi = np.array(layout.sheet_size)
    out += ["9", "$EXTMIN", "10", _num(lo[0]), "20", _num(lo[1]),
            "9", "$EXTMAX", "10", _num(hi[0]), "20", _num(hi[1]), "0", "ENDSEC"]
    layers = (("SHEETS", 8), ("PANELS", 7), ("LABELS", 5), ("OVERSIZE", 1))
    out += ["0", "SECTION", "2", "TABLES",
            "0", "TABLE", "2", "LTYPE", "70", "1",
            "0", "LTYPE", "2", "CONTINUOUS", "70", "0", "3", "Solid line", "72", "65",
            "73", "0", "40", "0.0", "0", "ENDTAB",
            "0", "TABLE", "2", "LAYER", "70", str(len(layers))]
    for name, color in layers:
        out += ["0", "LAYER", "2", name, "70", "0", "62", str(color), "6", "CONTINUOUS"]
    out += ["0", "ENDTAB", "0", "ENDSEC", "0", "SECTION", "2", "ENTITIES"]
    for s in range(layout.sheet_count):
        origin = _sheet_origin(layout, s)
        out += _dxf_polyline(_sheet_border(layout) + origin, "SHEETS")
        out += _dxf_text(origin + (0, layout.sheet_size[1] + 60), 80, _sheet_title(layout, s),
                         "SHEETS", centred=False)
    if layout.oversize:
        out += _dxf_text(_sheet_origin(layout, -1) + (0, _oversize_height(layout) + 60), 80,
                         _oversize_title(layout), "OVERSIZE", centred=False)
    for f, outline in enumerate(layout.outlines):
        origin = _sheet_origin(layout, layout.sheet[f])
        out += _dxf_polyline(outline + origin, "PANELS" if layout.sheet[f] >= 0 else "OVERSIZE")
        out += _dxf_text(layout.label_points[f] + origin, layout.text_heights[f],
                         layout.label(f), "LABELS" if layout.sheet[f] >= 0 else "OVERSIZE",
                         centred=True)
    out += ["0", "ENDSEC", "0", "EOF"]
    with open(path, "w") as stream:
        stream.write("\n".join(out) + "\n")


def _num(x):
    return f"{x:.6f}"


def _dxf_polyline(points, layer):
    out = ["0", "POLYLINE", "8", layer, "66", "1", "10", "0.0", "20", "0.0", "30", "0.0",
           "70", "1"]
    for x, y in points:
        out += ["0", "VERTEX", "8", layer, "10", _num(x), "20", _num(y), "30", "0.0"]
    return out + ["0", "SEQEND", "8", layer]


def _dxf_text(point, height, text, layer, centred):
    x, y = _num(point[0]), _num(point[1])
    out = ["0", "TEXT", "8", layer, "10", x, "20", y, "30", "0.0", "40", _num(height),
           "1", text]
    if centred:  # horizontally centred (72 = 1), vertically middle (73 = 2) on point 11
        out += ["72", "1", "11", x, "21", y, "31", "0.0", "73", "2"]
    return out


def write_cut_sheets_svg(path, layout):
    """The layout as one SVG drawing in mm, the sheets one under the other, the oversize
    panels (red) below them."""
    w, h = layout.sheet_size
    rows = range(-1 if layout.oversize else 0, layout.sheet_count)
    top_of = {s: -(_sheet_origin(layout, s)[1] + (h if s >= 0 else _oversize_height(layout)))
              for s in rows}  # SVG y of each sheet's top edge
    first = -h - 250.0
    last = max(-_sheet_origin(layout, s)[1] for s in rows) + 50.0
    width = max([w] + [o[:, 0].max() for o, s in zip(layout.outlines, layout.sheet) if s < 0])

    def pts(points, s):
        # SVG's y axis points down: y_svg = -y_drawing.
        origin = _sheet_origin(layout, s)
        return " ".join(f"{x + origin[0]:.6f},{-(y + origin[1]):.6f}" for x, y in points)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}mm" '
             f'height="{last - first:.0f}mm" viewBox="0 {first:.6f} {width:.6f} '
             f'{last - first:.6f}">',
             '<style>.sheet{fill:#f4fbff;stroke:#888;stroke-width:4}'
             '.panel{fill:none;stroke:#000;stroke-width:1.5}'
             '.oversize{fill:#fdd;stroke:#d00;stroke-width:3}'
             'text{font-family:sans-serif;text-anchor:middle;dominant-baseline:central}'
             'text.over{fill:#d00}</style>']
    for s in range(layout.sheet_count):
        parts.append(f'<polygon class="sheet" points="{pts(_sheet_border(layout), s)}"/>')
        parts.append(f'<text x="{w / 2:.1f}" y="{top_of[s] - 100:.1f}" '
                     f'font-size="80">{_sheet_title(layout, s)}</text>')
    if layout.oversize:
        parts.append(f'<text class="over" x="{w / 2:.1f}" y="{top_of[-1] - 100:.1f}" '
                     f'font-size="80">{_oversize_title(layout)}</text>')
    for f, outline in enumerate(layout.outlines):
        s = layout.sheet[f]
        over = ' class="over"' if s < 0 else ""
        x, y = pts(layout.label_points[f:f + 1], s).split(",")
        parts.append(f'<polygon class="{"panel" if s >= 0 else "oversize"}" '
                     f'id="{layout.names[f]}" points="{pts(outline, s)}"/>')
        parts.append(f'<text{over} x="{x}" y="{y}" font-size="{layout.text_heights[f]:.3f}">'
                     f'{layout.label(f)}</text>')
    parts.append("</svg>")
    with open(path, "w") as stream:
        stream.write("\n".join(parts) + "\n")
