"""The glass panel document object: a Part::FeaturePython whose Shape is the compound of the
panel solids (panels.build_panel_shape) of a PQ mesh, rebuilt on every recompute.

Properties (lengths in mm):
  Source     link to the shell (a Mesh::Feature) the panels are for. When set, recompute
             planarises the input quads against its mesh to Tolerance; when empty, the
             panels are made from the input quads as they are.
  Thickness  glass thickness (default 10 mm); JointGap  gap between neighbouring panels
             (default 0; each panel shrinks by half of it along its edges);
  Tolerance  largest allowed corner distance from a panel's plane (default 0.5 mm).
  InputVertices, FaceStart, FaceCorners  the input PQ mesh (PolygonMesh in CSR form).
  Outputs: Vertices (the planarised vertices), Deviation (mm per panel, after
  planarisation, before the corners are projected onto the planes), PanelNames, Status.

The proxy keeps nothing but its type: everything is in the properties, so the document
saves and reopens on FreeCAD 0.20 (__getstate__/__setstate__) and 0.21+ (dumps/loads).
"""

import numpy as np

from .polygon_mesh import PolygonMesh

PROXY_TYPE = "SSPQ::PanelSet"
PROXY_VERSION = 1
_OUTPUT = 8  # App::PropertyType flag: changing it does not touch the recompute


class PanelSet:
    """Proxy of the panel object (see the module docstring)."""

    def __init__(self, obj):
        obj.Proxy = self
        self.add_properties(obj)

    @staticmethod
    def add_properties(obj):
        have = set(obj.PropertiesList)
        specs = [
            ("App::PropertyLink", "Source", "Panels",
             "The shell (Mesh::Feature) the panels are for: its mesh is the reference surface "
             "of the planarisation", 0),
            ("App::PropertyLength", "Thickness", "Panels", "Glass thickness", 0),
            ("App::PropertyLength", "JointGap", "Panels",
             "Gap between neighbouring panels; each panel shrinks by half of it along its "
             "edges, in its plane", 0),
            ("App::PropertyLength", "Tolerance", "Panels",
             "Largest allowed distance of a panel corner from the panel's best-fit plane", 0),
            ("App::PropertyVectorList", "InputVertices", "Quads", "Vertices of the input PQ mesh", 0),
            ("App::PropertyIntegerList", "FaceStart", "Quads",
             "Offset of each face's first corner in FaceCorners (faces + 1 entries)", 0),
            ("App::PropertyIntegerList", "FaceCorners", "Quads",
             "Vertex index of every face corner, face after face", 0),
            ("App::PropertyVectorList", "Vertices", "Result", "Planarised vertices", _OUTPUT),
            ("App::PropertyFloatList", "Deviation", "Result",
             "Per panel: largest corner distance from its best-fit plane (mm)", _OUTPUT),
            ("App::PropertyStringList", "PanelNames", "Result", "Per panel: its name", _OUTPUT),
            ("App::PropertyString", "Status", "Result", "What the last recompute did", _OUTPUT),
        ]
        for kind, name, group, doc, flags in specs:
            if name not in have:
                obj.addProperty(kind, name, group, doc, flags)

    def execute(self, obj):
        try:
            self._rebuild(obj)
        except Exception as exc:
            # FreeCAD marks the object invalid and prints the trace; Status says why in a line.
            obj.Status = f"error: {exc}"
            raise

    def _rebuild(self, obj):
        from .freecad_mesh import mesh_to_arrays
        from .panel_geometry import panel_names
        from .panels import build_panel_shape, color_panels_by_deviation
        from .planarize import planarize
        import FreeCAD

        quads = input_quads(obj)
        tolerance = obj.Tolerance.Value
        if obj.Source is not None:
            reference_V, reference_F = mesh_to_arrays(obj.Source)
            planarization = planarize(quads, reference_V, reference_F, tolerance)
            mesh, status = planarization.mesh, planarization.report_line()
        else:
            mesh, status = quads, "no Source shell: panels made from the input quads as they are"
        obj.Status = status
        shape, planes = build_panel_shape(mesh, obj.Thickness.Value, obj.JointGap.Value)
        obj.Shape = shape
        obj.Vertices = [FreeCAD.Vector(*p) for p in mesh.V.tolist()]
        obj.Deviation = planes.deviation.tolist()
        obj.PanelNames = panel_names(mesh.face_count)
        color_panels_by_deviation(obj)

    def onDocumentRestored(self, obj):
        self.add_properties(obj)

    # Saving: 0.20 on Python 3.11 calls __getstate__/__setstate__, 0.21+ dumps/loads.
    def __getstate__(self):
        return {"type": PROXY_TYPE, "version": PROXY_VERSION}

    def __setstate__(self, state):
        return None

    def dumps(self):
        return self.__getstate__()

    def loads(self, state):
        return self.__setstate__(state)


def set_quads(obj, quads):
    """Store the PolygonMesh `quads` (mm) as the object's input PQ mesh."""
    import FreeCAD

    obj.InputVertices = [FreeCAD.Vector(*p) for p in quads.V.tolist()]
    obj.FaceStart = quads.start.tolist()
    obj.FaceCorners = quads.index.tolist()


def input_quads(obj):
    """The object's input PQ mesh as a PolygonMesh."""
    V = np.array([(p.x, p.y, p.z) for p in obj.InputVertices], dtype=np.float64).reshape(-1, 3)
    return PolygonMesh(V, obj.FaceStart, obj.FaceCorners)


def output_quads(obj):
    """The object's planarised PQ mesh as a PolygonMesh."""
    V = np.array([(p.x, p.y, p.z) for p in obj.Vertices], dtype=np.float64).reshape(-1, 3)
    return PolygonMesh(V, obj.FaceStart, obj.FaceCorners)
