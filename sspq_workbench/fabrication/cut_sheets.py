"""Cut sheets of the glass panels: each panel laid flat in its plane's frame (its outline as
from panel_geometry.panel_outlines), packed in rows on glass sheets, and written as DXF and
SVG. Numpy only; no FreeCAD.

    layout = layout_cut_sheets(outlines, names)        # rows on 6000 x 3210 mm sheets
    write_cut_sheets_dxf("cutsheets.dxf", layout)
    write_cut_sheets_svg("cutsheets.svg", layout)

Packing: panels in id order, left to right in rows, a new row above when the next panel does
not fit the width, a new sheet when the row does not fit the height; `margin` between
panels and from the sheet's edges. A panel keeps the orientation of its frame (its first
edge along x): the outline is the true shape, only translated, so the edge lengths are those
of the panel.

DXF: R12 (AC1009) ASCII, millimetres: every outline a closed POLYLINE on layer PANELS, its
name a centred TEXT inside it on layer LABELS, each sheet's border a closed POLYLINE and its
title a TEXT on layer SHEETS; sheet s (0-based) has its lower-left corner at
(0, -s * (sheet height + SHEET_SPACING)). FreeCAD's importDXF can write DXF headless, but it
goes through Draft objects in a document; R12 written here needs nothing and every CAD and
cutting program reads it. SVG: the same drawing, sheets one under the other, lengths in mm.
"""

from dataclasses import dataclass

import numpy as np

from .panel_geometry import polygon_area

DEFAULT_SHEET = (6000.0, 3210.0)  # mm: a "jumbo" float-glass sheet
DEFAULT_MARGIN = 20.0             # mm: between panels and from the sheet's edge
SHEET_SPACING = 500.0             # mm: between sheets in the DXF and SVG drawings
MAX_TEXT_HEIGHT = 50.0            # mm


@dataclass(frozen=True)
class CutSheetLayout:
    """Where every panel goes. Per panel: its sheet index, its outline (k, 2) in that
    sheet's coordinates (mm, origin at the sheet's lower-left corner), the point inside it
    where its name is written and the text height (mm)."""

    sheet_size: tuple
    names: list
    sheet: np.ndarray
    outlines: list
    label_points: np.ndarray
    text_heights: np.ndarray

    @property
    def sheet_count(self):
        return int(self.sheet.max()) + 1 if len(self.sheet) else 0


def layout_cut_sheets(outlines, names, sheet_size=DEFAULT_SHEET, margin=DEFAULT_MARGIN):
    """Pack the panel outlines ((k, 2) arrays, mm) on sheets; returns a CutSheetLayout.
    Raises ValueError for a bad sheet size or margin, or a panel that does not fit on a
    sheet (the message names it and its size)."""
    width, height = (float(x) for x in sheet_size)
    margin = float(margin)
    if not (np.isfinite(width) and np.isfinite(height) and width > 0 and height > 0):
        raise ValueError(f"the sheet size must be two lengths > 0 in mm, got {sheet_size!r}")
    if not np.isfinite(margin) or margin < 0 or 2 * margin >= min(width, height):
        raise ValueError(f"the margin must be >= 0 mm and leave room on the sheet, got {margin!r}")
    sheet, placed = [], []
    current, x, y, row_height = 0, margin, margin, 0.0
    for outline, name in zip(outlines, names):
        lo = outline.min(axis=0)
        w, h = outline.max(axis=0) - lo
        if w > width - 2 * margin or h > height - 2 * margin:
            raise ValueError(f"panel {name} ({w:.0f} x {h:.0f} mm) does not fit on a sheet of "
                             f"{width:.0f} x {height:.0f} mm with {margin:g} mm margins")
        if x + w > width - margin:      # next row
            x, y, row_height = margin, y + row_height + margin, 0.0
        if y + h > height - margin:     # next sheet
            current, x, y, row_height = current + 1, margin, margin, 0.0
        placed.append(outline - lo + (x, y))
        sheet.append(current)
        x += w + margin
        row_height = max(row_height, h)
    labels = np.array([_label_point(o) for o in placed]).reshape(-1, 2)
    heights = np.array([min(MAX_TEXT_HEIGHT, 0.12 * np.ptp(o, axis=0).min()) for o in placed])
    return CutSheetLayout((width, height), list(names), np.array(sheet, dtype=int), placed,
                          labels, heights)


def _label_point(outline):
    """A point well inside the outline: of the centroid and a 9 x 9 grid over the bounding
    box, the inside one farthest from the edges."""
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    t = np.linspace(0.1, 0.9, 9)
    grid = np.array([(lo[0] + a * (hi[0] - lo[0]), lo[1] + b * (hi[1] - lo[1]))
                     for a in t for b in t])
    candidates = np.vstack([_centroid(outline), grid])
    a, b = outline, np.roll(outline, -1, axis=0)
    e = b - a
    s = np.clip(np.einsum("pek,ek->pe", candidates[:, None] - a[None], e) /
                np.einsum("ek,ek->e", e, e), 0, 1)
    clearance = np.linalg.norm(candidates[:, None] - (a[None] + s[..., None] * e[None]),
                               axis=2).min(axis=1)
    clearance[~_inside(candidates, outline)] = -1
    return candidates[np.argmax(clearance)]


def _centroid(outline):
    x, y = outline[:, 0], outline[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = polygon_area(outline)
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * area)


def _inside(points, outline):
    """(p,) bool: crossing-number test of each point against the closed outline."""
    a, b = outline, np.roll(outline, -1, axis=0)
    px, py = points[:, None, 0], points[:, None, 1]
    straddles = (a[:, 1] > py) != (b[:, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.count_nonzero(straddles & (px < x_cross), axis=1) % 2) == 1


def _sheet_origin(layout, s):
    return np.array([0.0, -s * (layout.sheet_size[1] + SHEET_SPACING)])


def _sheet_border(layout):
    w, h = layout.sheet_size
    return np.array([(0, 0), (w, 0), (w, h), (0, h)], dtype=np.float64)


def write_cut_sheets_dxf(path, layout):
    """The layout as a DXF R12 drawing (see the module docstring)."""
    out = ["0", "SECTION", "2", "HEADER", "9", "$ACADVER", "1", "AC1009",
           "9", "$INSUNITS", "70", "4"]
    lo = _sheet_origin(layout, max(layout.sheet_count - 1, 0))
    hi = np.array(layout.sheet_size)
    out += ["9", "$EXTMIN", "10", _num(lo[0]), "20", _num(lo[1]),
            "9", "$EXTMAX", "10", _num(hi[0]), "20", _num(hi[1]), "0", "ENDSEC"]
    layers = (("SHEETS", 8), ("PANELS", 7), ("LABELS", 1))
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
        out += _dxf_text(origin + (0, layout.sheet_size[1] + 60), 80,
                         f"sheet {s + 1} of {layout.sheet_count}", "SHEETS", centred=False)
    for f, outline in enumerate(layout.outlines):
        origin = _sheet_origin(layout, layout.sheet[f])
        out += _dxf_polyline(outline + origin, "PANELS")
        out += _dxf_text(layout.label_points[f] + origin, layout.text_heights[f],
                         layout.names[f], "LABELS", centred=True)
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
    """The layout as one SVG drawing in mm, the sheets one under the other."""
    w, h = layout.sheet_size
    total = layout.sheet_count * (h + SHEET_SPACING)

    def pts(points, s):
        # SVG's y axis points down: sheet s occupies [s (h + spacing), ... + h].
        top = s * (h + SHEET_SPACING) + h
        return " ".join(f"{x:.6f},{top - y:.6f}" for x, y in points)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}mm" height="{total:.0f}mm" '
             f'viewBox="0 0 {w:.6f} {total:.6f}">',
             '<style>.sheet{fill:#f4fbff;stroke:#888;stroke-width:4}'
             '.panel{fill:none;stroke:#000;stroke-width:1.5}'
             'text{font-family:sans-serif;text-anchor:middle;dominant-baseline:central}</style>']
    for s in range(layout.sheet_count):
        parts.append(f'<polygon class="sheet" points="{pts(_sheet_border(layout), s)}"/>')
        parts.append(f'<text x="{w / 2:.1f}" y="{s * (h + SHEET_SPACING) + h + 120:.1f}" '
                     f'font-size="80">sheet {s + 1} of {layout.sheet_count}</text>')
    for f, outline in enumerate(layout.outlines):
        s = layout.sheet[f]
        x, y = pts(layout.label_points[f:f + 1], s).split(",")
        parts.append(f'<polygon class="panel" id="{layout.names[f]}" points="{pts(outline, s)}"/>')
        parts.append(f'<text x="{x}" y="{y}" font-size="{layout.text_heights[f]:.3f}">'
                     f'{layout.names[f]}</text>')
    parts.append("</svg>")
    with open(path, "w") as stream:
        stream.write("\n".join(parts) + "\n")
