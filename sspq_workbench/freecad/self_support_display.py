"""The self-supporting check in a FreeCAD document: the surface coloured by relative
residual, and the loaded edges grouped by force density, coloured and drawn thicker the
more they carry.

No GUI module is imported: the objects and their stored face colours are made in FreeCAD's
App; the line colours and widths are set only when FreeCAD.GuiUp (headless documents have
no view objects). FreeCAD is imported inside the functions, so that importing this module
works in a Python without FreeCAD.

    import FreeCAD
    from sspq_workbench.freecad import self_support_display as display
    doc = FreeCAD.newDocument()
    result, shown = display.check_mesh_object(doc.getObject("dome"))
"""

from typing import NamedTuple

import numpy as np

from ..mesh.freecad_mesh import add_mesh_object, mesh_to_arrays, set_face_colors
from ..self_support import check_self_supporting
from ..self_support.polygon_geometry import as_polygon_mesh

RESIDUAL_COLORMAP = "RdYlGn_r"   # green: balanced; yellow: at the tolerance; red: twice it
FORCE_COLORMAP = "plasma"
FORCE_BINS = 5                   # edge objects, from the least to the most loaded
LINE_WIDTHS = (1.0, 2.0, 3.0, 4.5, 6.0)   # pixels, one per bin


class SelfSupportDisplay(NamedTuple):
    """What show_self_support added: the group, the coloured mesh, the edge objects (one
    per non-empty force bin, least loaded first) and the force-density bin limits
    (FORCE_BINS + 1 values, N per length unit)."""
    group: object
    mesh: object
    edge_objects: list
    force_bin_limits: np.ndarray


def residual_face_colors(V, faces, result):
    """(m, 3) RGB in [0, 1]: per face the largest relative residual of its corners, mapped
    by RESIDUAL_COLORMAP from 0 to twice result.tolerance (the tolerance is the middle)."""
    import matplotlib

    _, corners, starts = as_polygon_mesh(V, faces)
    face_residual = np.maximum.reduceat(result.relative_residual[corners], starts[:-1])
    t = np.clip(face_residual / (2.0 * result.tolerance), 0.0, 1.0)
    return matplotlib.colormaps[RESIDUAL_COLORMAP](t)[:, :3]


def force_bins(force_density):
    """Bin limits (FORCE_BINS + 1,) equally spaced from 0 to the largest force density, and
    the bin (0 .. FORCE_BINS - 1) of each edge, -1 for unloaded edges (w = 0)."""
    limits = np.linspace(0.0, max(float(force_density.max()), np.finfo(float).tiny), FORCE_BINS + 1)
    which = np.clip(np.searchsorted(limits, force_density, side="left") - 1, 0, FORCE_BINS - 1)
    return limits, np.where(force_density > 0, which, -1)


def show_self_support(doc, V, faces, result, label="Self-support check"):
    """Add the check `result` of the mesh (V, faces) to the FreeCAD document `doc`: a group
    `label` with the mesh (polygons split into fans of triangles) coloured per face by
    residual_face_colors, and one Part object per force bin holding its loaded edges as
    lines (colour from FORCE_COLORMAP and width from LINE_WIDTHS when the GUI is up).
    Returns a SelfSupportDisplay. The caller opens and commits the undo transaction."""
    import FreeCAD
    import matplotlib
    import Part

    V, corners, starts = as_polygon_mesh(V, faces)
    group = doc.addObject("App::DocumentObjectGroup", "SelfSupport")
    group.Label = label
    triangles, face_of_triangle = _fan_triangles(corners, starts)
    mesh = add_mesh_object(doc, V, triangles, name="SelfSupportResidual",
                           label=f"{label}: relative residual (tolerance {result.tolerance:g})")
    set_face_colors(mesh, residual_face_colors(V, faces, result)[face_of_triangle])
    group.addObject(mesh)

    limits, which = force_bins(result.force_density)
    edge_objects = []
    for k in range(FORCE_BINS):
        in_bin = result.edges[which == k]
        if len(in_bin) == 0:
            continue
        lines = [Part.LineSegment(FreeCAD.Vector(*V[i]), FreeCAD.Vector(*V[j])).toShape()
                 for i, j in in_bin.tolist()]
        obj = doc.addObject("Part::Feature", "SelfSupportForces")
        obj.Shape = Part.makeCompound(lines)
        obj.Label = (f"{label}: w {limits[k]:.4g} to {limits[k + 1]:.4g} N/{result.length_unit} "
                     f"({len(in_bin)} edges)")
        if FreeCAD.GuiUp:
            obj.ViewObject.LineColor = tuple(matplotlib.colormaps[FORCE_COLORMAP](
                (k + 0.5) / FORCE_BINS)[:3])
            obj.ViewObject.LineWidth = LINE_WIDTHS[k]
        group.addObject(obj)
        edge_objects.append(obj)
    doc.recompute()
    return SelfSupportDisplay(group, mesh, edge_objects, limits)


def check_mesh_object(obj, **options):
    """Run check_self_supporting (keyword `options` as there) on the triangles of the
    Mesh::Feature `obj` (FreeCAD lengths: mm) and show the result in its document.
    Returns (SelfSupportResult, SelfSupportDisplay)."""
    V, F = mesh_to_arrays(obj)
    result = check_self_supporting(V, F, **options)
    return result, show_self_support(obj.Document, V, F, result,
                                     label=f"{obj.Label}: self-support check")


def _fan_triangles(corners, starts):
    """Triangles (t, 3) int64 fanning each face from its first corner, and the face of each
    triangle (t,)."""
    sizes = np.diff(starts)
    face = np.repeat(np.arange(len(sizes)), sizes - 2)
    k = np.arange(len(face)) - np.repeat(np.cumsum(sizes - 2) - (sizes - 2), sizes - 2)
    first = starts[face]
    return np.column_stack((corners[first], corners[first + k + 1], corners[first + k + 2])), face
