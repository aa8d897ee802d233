"""Glass panel solids in FreeCAD's Part kernel, from the panels' cuts (panel_geometry.
panel_cuts). Used by fabricate (the STEP file) and by the panel document object
(sspq_workbench.freecad.panels); FreeCAD is imported when a solid is made.

    solids = panel_solids(planes, panel_cuts(mesh, planes, gap, thickness))  # Part.Solid per panel

A panel is the solid between its bottom face, on the panel's best-fit plane, and its top
face, the glass thickness above it along the panel normal, bounded by the cut plane of each
edge (joints cut on the plane that bisects the two panels, half the joint gap to each side,
so neighbours never overlap), and by the clip of each corner that would otherwise reach
into a panel across its node (node cuts, panel_geometry): the glass lies on the side the
normal points to (counter-clockwise corners: for the sample shells, above). Solid f is
panel f (panel_geometry.panel_names); each solid's faces are its bottom, its top and its
sides, k + 2 planar faces for k sides (kept edges and corner clips: PanelCuts.sides).
Lengths in mm.

How: the solids are written as one compound in OCCT's BRep text format (BRepTools'
"CASCADE Topology V1": vertices, edges on lines, wires, faces on planes, a shell and a
solid per panel, every edge shared by its two faces) and read by OCCT in one call. Made
face by face through Part.Face and Part.Shell the same solids took 12 times longer, most
of it in the full validity check Part.Shell runs on every shell
(docs/benchmarks/fabrication.md, "Panel solids"). The faces are simple polygons
(panel_cuts checks), so the solids are valid by construction (tests/freecad/test_panels.py
and bench/step_overlaps.py check them with OCCT).
"""

from dataclasses import dataclass

import numpy as np

from .freecad_import import freecad_modules
from .panel_geometry import plane_axes
from .planarize import check_positive_length

DEFAULT_THICKNESS = 10.0  # mm
# mm: the width of a sealed joint between glass panels. A sealant joint should not be
# narrower than 6 mm (1/4 in): narrower ones are hard to fill and take up almost no movement
# (E. Allen, P. Rand, "Architectural Detailing", Wiley, chapter on sealant joints; ASTM C1193
# is the standard guide to sealant joints). 10 mm adds the glass's cutting (+-1 to 2 mm per
# edge) and setting tolerances to that least width.
DEFAULT_GAP = 10.0
# OCCT's Precision::Confusion, the tolerance OCCT gives new vertices and edges (mm).
TOLERANCE = 1e-7


def check_thickness(thickness):
    """thickness as a float; ValueError unless it is a finite length > 0 (mm)."""
    return check_positive_length(thickness, "the glass thickness")


def panel_solids(planes, cuts):
    """One Part.Solid per panel from PanelPlanes `planes` and their PanelCuts `cuts` (made
    with a thickness > 0, else ValueError): the bottom and top faces and one side face per
    side (kept edge or corner clip), each on its own plane (the panel's, or the side's cut
    plane, normal outwards), bounded by line segments shared between neighbouring faces."""
    check_thickness(cuts.thickness)
    _, Part = freecad_modules("FreeCAD", "Part")
    if not cuts.bottom:
        return []
    compound = Part.Shape()
    compound.importBrepFromString(panels_brep(planes, cuts), False)
    return compound.Solids


@dataclass(frozen=True)
class PanelBoundaries:
    """The panel solids' boundaries as arrays, shared by the BRep text (panels_brep) and the
    STEP file (panel_step). m panels, n corners in all; corner c belongs to panel face[c],
    panel f's corners are first[f]:first[f + 1] and nxt[c] is the next corner of the same
    panel. Points (mm): low (n, 3) the bottom corners, high (n, 3) the top ones. Curves
    (lines), 3n: c low[c] -> low[nxt c], n + c the same on top, 2n + c low[c] -> high[c];
    start, end (3n, 3), length (3n,). Surfaces (planes), 2m + n: f panel f's bottom (normal
    -n, through its first corner), m + f its top, 2m + c the side on edge c (through low[c]),
    outward normals `axis`, in-plane axes x_axis, y_axis (x x y = axis), `origin`."""

    face: np.ndarray
    first: np.ndarray
    nxt: np.ndarray
    low: np.ndarray
    high: np.ndarray
    start: np.ndarray
    end: np.ndarray
    length: np.ndarray
    origin: np.ndarray
    axis: np.ndarray
    x_axis: np.ndarray
    y_axis: np.ndarray


def panel_boundaries(planes, cuts):
    """The PanelBoundaries of the panels of PanelPlanes `planes` and PanelCuts `cuts`."""
    k = np.array([len(b) for b in cuts.bottom])
    face = np.repeat(np.arange(len(k)), k)
    first = np.r_[0, np.cumsum(k)]
    n = int(first[-1])
    nxt = np.arange(n) + 1
    nxt[first[1:] - 1] = first[:-1]
    low = _to_3d(planes, face, np.concatenate(cuts.bottom))
    high = _to_3d(planes, face, np.concatenate(cuts.top)) + cuts.thickness * planes.normal[face]
    start = np.concatenate([low, high, low])
    end = np.concatenate([low[nxt], high[nxt], high])
    length = np.linalg.norm(end - start, axis=1)
    origin = np.concatenate([low[first[:-1]], high[first[:-1]], low])
    axis = np.concatenate([-planes.normal, planes.normal, np.concatenate(cuts.sides)])
    x_axis, y_axis = plane_axes(axis)
    return PanelBoundaries(face, first, nxt, low, high, start, end, length, origin, axis,
                           x_axis, y_axis)


def panels_brep(planes, cuts):
    """The panel solids of panel_solids as one compound in OCCT's BRep text format (str)."""
    b = panel_boundaries(planes, cuts)
    m, n, first, nxt = len(cuts.bottom), len(b.low), b.first, b.nxt
    low, high, start, end, length = b.low, b.high, b.start, b.end, b.length
    origin, axis, x_axis, y_axis = b.origin, b.axis, b.x_axis, b.y_axis
    # Shapes, children before parents, numbered from 1 in the order written: vertices
    # (low, high: 2n), edges (one per curve: 3n), wires and then faces (one per surface:
    # 2m + n each), shells (m), solids (m), the compound. BRep refers to the shape
    # numbered p of `count` as count - p + 1.
    count = 7 * n + 6 * m + 1
    corner = np.arange(n)
    vertex_low, vertex_high = count - corner, count - n - corner
    edge = count - 2 * n - np.arange(3 * n)
    wire = count - 5 * n - np.arange(2 * m + n)
    face_ref = count - 6 * n - 2 * m - np.arange(2 * m + n)
    shell = count - 7 * n - 4 * m - np.arange(m)
    solid = shell - m
    e_low, e_high, e_up = edge[:n], edge[n:2 * n], edge[2 * n:]

    def numbers(rows):
        return [" ".join(map(repr, row)) for row in rows.tolist()]

    def children(signed):
        return " ".join(f"{r:+d} 0" for r in signed)

    lines = ["CASCADE Topology V1, (c) Matra-Datavision", "Locations 0", "Curve2ds 0",
             f"Curves {3 * n}"]
    lines += [f"1 {p} {d}" for p, d in zip(numbers(start),
                                           numbers((end - start) / length[:, None]))]
    lines += ["Polygon3D 0", "PolygonOnTriangulations 0", f"Surfaces {2 * m + n}"]
    lines += [f"1 {o} {a} {x} {y}" for o, a, x, y in zip(
        numbers(origin), numbers(axis), numbers(x_axis), numbers(y_axis))]
    lines += ["Triangulations 0", "", f"TShapes {count}"]
    tol = repr(TOLERANCE)
    lines += [f"Ve\n{tol}\n{p}\n0 0\n\n0101101\n*" for p in numbers(np.concatenate([low, high]))]
    a = np.concatenate([vertex_low, vertex_high, vertex_low]).tolist()
    b = np.concatenate([vertex_low[nxt], vertex_high[nxt], vertex_high]).tolist()
    lines += [f"Ed\n {tol} 1 1 0\n1  {i + 1} 0 0 {size!r}\n0\n\n0101000\n+{a[i]} 0 -{b[i]} 0 *"
              for i, size in enumerate(length.tolist())]
    # Bottom wires run like the outline (counter-clockwise about n: reversed in their
    # faces, whose normal is -n), tops the same way, the side on edge c round
    # low[c] -> low[nxt c] -> high[nxt c] -> high[c], counter-clockwise about its outward
    # normal; so every edge runs one way in one face and the other way in the other.
    wires = [children(e_low[s:e]) for s, e in zip(first[:-1], first[1:])]
    wires += [children(e_high[s:e]) for s, e in zip(first[:-1], first[1:])]
    wires += [children(w) for w in zip(e_low, e_up[nxt], -e_high, -e_up)]
    lines += [f"Wi\n\n0101100\n{w} *" for w in wires]
    sign = np.r_[-np.ones(m, int), np.ones(m + n, int)]
    lines += [f"Fa\n0  {tol} {i + 1} 0\n\n0101000\n{w:+d} 0 *"
              for i, w in enumerate((sign * wire).tolist())]
    shells = [[face_ref[f], face_ref[m + f], *face_ref[2 * m + s:2 * m + e]]
              for f, (s, e) in enumerate(zip(first[:-1], first[1:]))]
    lines += [f"Sh\n\n0101100\n{children(faces)} *" for faces in shells]
    lines += [f"So\n\n0100000\n+{r} 0 *" for r in shell.tolist()]
    lines += [f"Co\n\n1100000\n{children(solid)} *", "", "+1 0 ", ""]
    return "\n".join(lines)


def _to_3d(planes, face, points):
    """(n, 3) points of the (n, 2) `points`, point i in the frame of face[i]
    (PanelPlanes.to_3d, the same arithmetic, for many faces at once)."""
    return (planes.origin[face] + points[:, :1] * planes.e1[face] +
            points[:, 1:2] * planes.e2[face])

