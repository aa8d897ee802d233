"""Glass panel solids in FreeCAD's Part kernel, from the panels' cuts (panel_geometry.
panel_cuts). Used by fabricate (the STEP file) and by the panel document object
(sspq_workbench.freecad.panels); FreeCAD is imported when a solid is made.

    solids = panel_solids(planes, panel_cuts(mesh, planes, gap, thickness))  # Part.Solid per panel

A panel is the solid between its bottom face, on the panel's best-fit plane, and its top
face, the glass thickness above it along the panel normal, bounded by the cut plane of each
edge (joints cut on the plane that bisects the two panels, half the joint gap to each side,
so neighbours never overlap): the glass lies on the side the normal points to
(counter-clockwise corners: for the sample shells, above). Solid f is panel f
(panel_geometry.panel_names); each solid's faces are its bottom, its top and its sides,
k + 2 planar faces for k kept edges. Lengths in mm.
"""

from ..errors import InvalidMeshError
from .freecad_import import freecad_modules
from .panel_geometry import panel_names
from .planarize import check_positive_length

DEFAULT_THICKNESS = 10.0  # mm
# mm: the width of a sealed joint between glass panels. A sealant joint should not be
# narrower than 6 mm (1/4 in): narrower ones are hard to fill and take up almost no movement
# (E. Allen, P. Rand, "Architectural Detailing", Wiley, chapter on sealant joints; ASTM C1193
# is the standard guide to sealant joints). 10 mm adds the glass's cutting (+-1 to 2 mm per
# edge) and setting tolerances to that least width.
DEFAULT_GAP = 10.0


def check_thickness(thickness):
    """thickness as a float; ValueError unless it is a finite length > 0 (mm)."""
    return check_positive_length(thickness, "the glass thickness")


def panel_solids(planes, cuts):
    """One Part.Solid per panel from PanelPlanes `planes` and their PanelCuts `cuts`: the
    bottom and top faces and one side face per kept edge, each on its own plane (the
    panel's, or the edge's cut plane, normal outwards), bounded by line segments shared
    between neighbouring faces. The faces are simple polygons (panel_cuts checks), so the
    solids are valid by construction; OCCT's full isValid check would cost more than the
    rest. Raises InvalidMeshError if FreeCAD cannot make a face of a panel."""
    FreeCAD, Part = freecad_modules("FreeCAD", "Part")
    Vector = FreeCAD.Vector
    names = panel_names(len(cuts.bottom))
    solids = []
    for f, (bottom, top) in enumerate(zip(cuts.bottom, cuts.top)):
        normal = planes.normal[f]
        low = [Vector(*p) for p in planes.to_3d(f, bottom).tolist()]
        high = [Vector(*p) for p in (planes.to_3d(f, top) + cuts.thickness * normal).tolist()]
        k = len(low)
        around_low = [Part.LineSegment(low[i], low[(i + 1) % k]).toShape() for i in range(k)]
        around_high = [Part.LineSegment(high[i], high[(i + 1) % k]).toShape() for i in range(k)]
        up = [Part.LineSegment(low[i], high[i]).toShape() for i in range(k)]
        sides = cuts.cut_normal[cuts.first_corner[f] + cuts.edges[f]]
        try:
            faces = [Part.Face(Part.Plane(low[0], Vector(*(-normal))), Part.Wire(around_low)),
                     Part.Face(Part.Plane(high[0], Vector(*normal)), Part.Wire(around_high))]
            faces += [Part.Face(Part.Plane(low[i], Vector(*sides[i])),
                                Part.Wire([around_low[i], up[(i + 1) % k], around_high[i], up[i]]))
                      for i in range(k)]
            solid = Part.Solid(Part.Shell(faces))
        except Part.OCCError as exc:
            raise InvalidMeshError(f"panel {names[f]}: FreeCAD cannot make its faces ({exc}); "
                                   "is its outline self-intersecting?") from None
        solids.append(solid)
    return solids
