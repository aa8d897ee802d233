"""Glass panel solids in FreeCAD's Part kernel: each panel's outline made a planar face and
extruded by the glass thickness. Used by fabricate (the STEP file) and by the panel
document object (sspq_workbench.freecad.panels); FreeCAD is imported when a solid is made.

    solids = panel_solids(planes, outlines, thickness=10.0)   # Part.Solid per panel

A panel is its outline (panel_geometry.panel_outlines: the corners projected onto the
panel's best-fit plane, shrunk by half the joint gap) made a planar face, extruded by the
glass thickness along the panel normal: the fitted plane is the glass's inner face, the
glass lies on the side the normal points to (counter-clockwise corners: for the sample
shells, above). Solid f is panel f (panel_geometry.panel_names); each solid's faces are its
bottom, its top and its sides, k + 2 faces for an outline of k corners. Lengths in mm.
"""

from ..errors import InvalidMeshError
from .freecad_import import freecad_modules
from .panel_geometry import panel_names
from .planarize import check_positive_length

DEFAULT_THICKNESS = 10.0  # mm
DEFAULT_GAP = 0.0         # mm


def check_thickness(thickness):
    """thickness as a float; ValueError unless it is a finite length > 0 (mm)."""
    return check_positive_length(thickness, "the glass thickness")


def panel_solids(planes, outlines, thickness=DEFAULT_THICKNESS):
    """One Part.Solid per panel: the outline (k, 2) in the frame of PanelPlanes `planes`,
    extruded by `thickness` (mm) along the panel normal. The outlines are simple polygons
    (panel_outlines checks), so the prisms are valid by construction and OCCT's full
    isValid check, which would cost more than making them, is not run. Raises ValueError for a bad
    thickness, InvalidMeshError if FreeCAD cannot make a face of a panel."""
    FreeCAD, Part = freecad_modules("FreeCAD", "Part")
    thickness = check_thickness(thickness)
    names = panel_names(len(outlines))
    solids = []
    for f, outline in enumerate(outlines):
        points = [FreeCAD.Vector(*p) for p in planes.to_3d(f, outline).tolist()]
        try:
            face = Part.Face(Part.makePolygon(points + points[:1]))
            solid = face.extrude(FreeCAD.Vector(*(thickness * planes.normal[f]).tolist()))
        except Part.OCCError as exc:
            raise InvalidMeshError(f"panel {names[f]}: FreeCAD cannot make its face ({exc}); "
                                   "is its outline self-intersecting?") from None
        solids.append(solid)
    return solids
