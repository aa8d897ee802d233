"""View providers of the remesh and panel objects (sspq_workbench.freecad.remesh_object,
panel_object), and the base classes that the Field's view providers (gui.field_view) share:
an icon, no saved state, and a double-click that opens the stage's task panel on the object
to edit its parameters.

The remesh object is drawn as a light-blue shell with dark panel edges. The panels colour
themselves by planarity deviation when they recompute (panels.color_panels_by_deviation);
FreeCAD saves those colours with the document. While panels are visible, their view
provider draws the colour scale in the lower left corner of the 3D view (deviation_legend:
0 to the tolerance, then above it); FreeCAD 0.20 has no colour legend for Part objects.
"""

from sspq_workbench.gui.resources import icon_path
from sspq_workbench.freecad.proxy_state import StatelessProxy

REMESH_COLOR = (0.55, 0.75, 0.9)
EDGE_COLOR = (0.1, 0.1, 0.1)
EDGE_WIDTH = 2.0


class StatelessViewProvider(StatelessProxy):
    """A view provider that saves nothing, with the icon file `icon`."""

    icon = None

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        # Kept for claimChildren and setEdit, which FreeCAD calls without the view object;
        # never saved (StatelessProxy).
        self.ViewObject = vobj

    def getIcon(self):
        return icon_path(self.icon)


class EditedInTaskPanel(StatelessViewProvider):
    """Double-click opens the object's task panel (task_panels.edit_stage)."""

    def updateData(self, obj, prop):
        pass

    def onChanged(self, vobj, prop):
        pass

    def doubleClicked(self, vobj):
        from sspq_workbench.gui import task_panels

        return task_panels.edit_stage(vobj.Object)

    def setEdit(self, vobj, mode=0):
        return False  # editing goes through doubleClicked's task panel

    def unsetEdit(self, vobj, mode=0):
        return False


class ViewProviderRemesh(EditedInTaskPanel):
    icon = "SSPQ_Remesh.svg"

    def __init__(self, vobj):
        super().__init__(vobj)
        vobj.ShapeColor = REMESH_COLOR
        vobj.LineColor = EDGE_COLOR
        vobj.LineWidth = EDGE_WIDTH


class ViewProviderPanels(EditedInTaskPanel):
    """The glass panels, coloured by deviation (by the object), with the colour scale."""

    icon = "SSPQ_Panels.svg"

    def attach(self, vobj):
        super().attach(vobj)
        self.legend = None   # the Coin node of the colour scale while it is drawn

    def updateData(self, obj, prop):
        if prop in ("Shape", "Tolerance"):
            self.redraw_legend(obj.ViewObject)

    def onChanged(self, vobj, prop):
        if prop == "Visibility":
            self.redraw_legend(vobj)

    def redraw_legend(self, vobj):
        """Draw the colour scale of the panels' tolerance while they are visible (a child of
        the view's root node is drawn whatever the object's Visibility)."""
        legend = getattr(self, "legend", None)
        if legend is not None:
            vobj.RootNode.removeChild(legend)
            self.legend = None
        obj = vobj.Object
        if vobj.Visibility and not obj.Shape.isNull() and obj.Tolerance.Value > 0:
            self.legend = deviation_legend(obj.Tolerance.Value, obj.Shape.BoundBox.Center)
            vobj.RootNode.addChild(self.legend)


LEGEND_STEPS = 10
# In the legend's camera the view spans -1..1 both ways, whatever the window's shape.
LEGEND_LEFT, LEGEND_BOTTOM, LEGEND_WIDTH, LEGEND_STEP = -0.97, -0.9, 0.04, 0.07
LEGEND_ABOVE_GAP = 0.6   # steps between the scale and the band above the tolerance
LEGEND_FONT_SIZE = 12
LEGEND_TEXT_COLOR = (0.0, 0.0, 0.0)


def legend_labels(tolerance):
    """(height in the legend's frame, text) of the legend's labels."""
    top = LEGEND_BOTTOM + LEGEND_STEPS * LEGEND_STEP
    return [(LEGEND_BOTTOM, "0 mm (flat)"),
            (LEGEND_BOTTOM + LEGEND_STEPS * LEGEND_STEP / 2, f"{tolerance / 2:g} mm"),
            (top - 0.3 * LEGEND_STEP, f"{tolerance:g} mm (tolerance)"),
            (top + (LEGEND_ABOVE_GAP + 0.5) * LEGEND_STEP, f"above {tolerance:g} mm")]


def deviation_legend(tolerance, anchor):
    """A Coin subgraph that draws the deviation colour scale (panel_report's colours,
    LEGEND_STEPS bands from 0 to `tolerance` mm, then the colour above it) with its labels
    over the scene, in the lower left corner of the view. It has its own camera; it is
    moved to `anchor` (a point of the panels, e.g. their centre) so that its bounding box,
    which FreeCAD's fit-all includes, lies inside theirs. Not pickable."""
    import numpy as np
    from pivy import coin

    from sspq_workbench.fabrication.panel_report import ABOVE_TOLERANCE_COLOR, deviation_colors

    root = coin.SoAnnotation()   # drawn after the scene, on top of it
    root.setName("SSPQ_deviation_legend")
    style = coin.SoPickStyle()
    style.style = coin.SoPickStyle.UNPICKABLE
    to_anchor = coin.SoTranslation()
    to_anchor.translation = (anchor.x, anchor.y, anchor.z)
    camera = coin.SoOrthographicCamera()
    camera.viewportMapping = coin.SoCamera.LEAVE_ALONE
    camera.position = (0.0, 0.0, 5.0)
    camera.height = 2.0
    camera.nearDistance = 1.0
    camera.farDistance = 10.0
    flat = coin.SoLightModel()
    flat.model = coin.SoLightModel.BASE_COLOR
    for node in (style, to_anchor, camera, flat):
        root.addChild(node)

    bands = LEGEND_STEPS + 1   # the last one, set apart, is "above the tolerance"
    colors = deviation_colors((np.arange(LEGEND_STEPS) + 0.5) / LEGEND_STEPS * tolerance,
                              tolerance).tolist() + [list(ABOVE_TOLERANCE_COLOR)]
    right = LEGEND_LEFT + LEGEND_WIDTH
    corners = []
    for band in range(bands):
        bottom = LEGEND_BOTTOM + (band + (LEGEND_ABOVE_GAP if band == bands - 1 else 0.0)) \
            * LEGEND_STEP
        top = bottom + LEGEND_STEP
        corners += [(LEGEND_LEFT, bottom, 0.0), (right, bottom, 0.0), (right, top, 0.0),
                    (LEGEND_LEFT, top, 0.0)]
    points = coin.SoCoordinate3()
    points.point.setValues(0, len(corners), corners)
    material = coin.SoMaterial()
    material.diffuseColor.setValues(0, bands, colors)
    binding = coin.SoMaterialBinding()
    binding.value = coin.SoMaterialBinding.PER_FACE
    faces = coin.SoFaceSet()
    faces.numVertices.setValues(0, bands, [4] * bands)
    for node in (points, material, binding, faces):
        root.addChild(node)

    font = coin.SoFont()
    font.size = LEGEND_FONT_SIZE
    text_color = coin.SoBaseColor()
    text_color.rgb = LEGEND_TEXT_COLOR
    root.addChild(font)
    root.addChild(text_color)
    for height, label in legend_labels(tolerance):
        place = coin.SoSeparator()
        at = coin.SoTranslation()
        at.translation = (right + 0.01, height - 0.01, 0.0)
        text = coin.SoText2()
        text.string = label
        place.addChild(at)
        place.addChild(text)
        root.addChild(place)
    return root
