"""View providers of the Field objects (sspq_workbench.freecad.field_object) and the redraw of
stored colours after a document is opened (also for the remesh and panel objects of
gui.stage_views, when a script made them without the GUI).

ViewProviderField colours the Field's shape from its stored outputs: u segments orange, v
segments blue (LineColorArray, one colour per edge), singularity spheres by index
(DiffuseColor, one colour per sphere face), as field_display.add_field_objects does; it
claims the FieldFaces object as its child and opens the field task panel on double-click.
ViewProviderFieldFaces redraws its object's FaceColors whenever the mesh or colours change.

The mesh view provider draws a FaceColors list only when Coloring changes, and FreeCAD
0.20 does not redraw it after opening a document. `install_restore_observer()` (called on
import, i.e. when the workbench is first activated or a document with a Field is opened)
registers a document observer that, once an opened document has loaded, toggles Coloring
on every mesh object that stores FaceColors: SSPQ's field faces, curvature and
self-support colourings alike.
"""

import FreeCAD
import FreeCADGui

from sspq_workbench.freecad.field_display import OTHER_INDEX_COLOR, INDEX_COLORS, U_COLOR, V_COLOR
from sspq_workbench.freecad.field_object import FIELD_FACES_TYPE, FIELD_TYPE, faces_of
from sspq_workbench.mesh.freecad_mesh import FACE_COLORS_PROPERTY
from sspq_workbench.gui.stage_views import EditedInTaskPanel, StatelessViewProvider

MARKER_EDGE_COLOR = (0.2, 0.2, 0.2)
LINE_WIDTH = 2.5


def apply_field_colors(vobj):
    """Colour the segments and markers of the Field shown by `vobj` from its outputs."""
    obj = vobj.Object
    shape = obj.Shape
    if shape.isNull():
        return
    n = int(obj.SegmentCount)
    edge_count = len(shape.Edges)
    if 2 * n > edge_count:
        return  # the outputs do not describe this shape (e.g. during a restore)
    colors = [U_COLOR] * n + [V_COLOR] * n + [MARKER_EDGE_COLOR] * (edge_count - 2 * n)
    vobj.LineWidth = LINE_WIDTH
    vobj.LineColorArray = colors
    faces = shape.Faces
    indices = list(obj.SingularIndices)
    if faces and len(indices) == len(faces):
        vobj.DiffuseColor = [INDEX_COLORS.get(float(i), OTHER_INDEX_COLOR) for i in indices]


def redraw_face_colors(vobj):
    """Have the mesh view `vobj` draw its object's FaceColors (Coloring toggled)."""
    obj = vobj.Object
    if len(getattr(obj, FACE_COLORS_PROPERTY, []) or []) == 0:
        return
    vobj.Coloring = False
    vobj.Coloring = True


class ViewProviderField(EditedInTaskPanel):
    """The Field's segments and singularities, coloured; FieldFaces as child."""

    icon = "SSPQ_Field.svg"

    def attach(self, vobj):
        super().attach(vobj)
        apply_field_colors(vobj)

    def updateData(self, obj, prop):
        if prop in ("Shape", "SegmentCount", "SingularIndices"):
            apply_field_colors(obj.ViewObject)

    def claimChildren(self):
        vobj = getattr(self, "ViewObject", None)
        return faces_of(vobj.Object) if vobj is not None else []


class ViewProviderFieldFaces(StatelessViewProvider):
    """The free/fixed faces: FaceColors redrawn whenever they or the mesh change."""

    icon = "SSPQ_Field.svg"

    def attach(self, vobj):
        super().attach(vobj)
        redraw_face_colors(vobj)

    def updateData(self, obj, prop):
        if prop in ("Mesh", FACE_COLORS_PROPERTY):
            redraw_face_colors(obj.ViewObject)


class _RestoreObserver:
    """When a document is opened, redraw the stored face colours of its meshes and the
    colours of its Field objects once it has loaded. FreeCAD 0.20 has no "restore finished"
    signal for Python observers: the document is created before its content is read, so the
    redraw is queued on the event loop and waits while the document is still restoring."""

    def slotCreatedDocument(self, doc):
        _redraw_later(doc.Name)


RETRY_MS = 20          # while the document is still restoring
MAX_ATTEMPTS = 1500    # 30 s of loading


def _redraw_later(name, attempt=0):
    from PySide import QtCore

    def run():
        doc = FreeCAD.listDocuments().get(name)
        if doc is None:
            return
        if getattr(doc, "Restoring", False) and attempt < MAX_ATTEMPTS:
            _redraw_later(name, attempt + 1)
            return
        redraw_document(name)

    QtCore.QTimer.singleShot(0 if attempt == 0 else RETRY_MS, run)


def redraw_document(name):
    """Redraw the SSPQ colours of every object of the document `name`; objects that a
    script made without the GUI get their view providers (and the panels their colours by
    deviation) now."""
    from sspq_workbench.freecad.field_object import is_field
    from sspq_workbench.gui import stage_views
    from sspq_workbench.freecad.panel_object import PROXY_TYPE as PANELS_TYPE
    from sspq_workbench.freecad.panels import color_panels_by_deviation
    from sspq_workbench.freecad.remesh_object import REMESH_TYPE

    view_providers = {FIELD_TYPE: ViewProviderField, FIELD_FACES_TYPE: ViewProviderFieldFaces,
                      REMESH_TYPE: stage_views.ViewProviderRemesh,
                      PANELS_TYPE: stage_views.ViewProviderPanels}
    doc = FreeCAD.listDocuments().get(name)
    if doc is None or FreeCADGui.getDocument(name) is None:
        return
    for obj in doc.Objects:
        vobj = getattr(obj, "ViewObject", None)
        if vobj is None:
            continue
        proxy_type = getattr(getattr(obj, "Proxy", None), "Type", None)
        if (proxy_type in view_providers
                and not isinstance(getattr(vobj, "Proxy", None), StatelessViewProvider)):
            view_providers[proxy_type](vobj)
            vobj.Proxy.attach(vobj)
            if proxy_type == PANELS_TYPE:
                color_panels_by_deviation(obj)
        if obj.isDerivedFrom("Mesh::Feature"):
            redraw_face_colors(vobj)
        elif is_field(obj):
            apply_field_colors(vobj)


_observer = None


def install_restore_observer():
    """Register the observer (once). Documents already open, e.g. the one whose Field made
    FreeCAD import this module while it was being opened, are redrawn as well."""
    global _observer
    if _observer is None:
        _observer = _RestoreObserver()
        FreeCAD.addDocumentObserver(_observer)
        for name in FreeCAD.listDocuments():
            _redraw_later(name)


install_restore_observer()
