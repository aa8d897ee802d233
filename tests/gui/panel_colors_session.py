"""A FreeCAD GUI session that checks the panel object's colours by deviation; run by
test_panel_colors_gui.py through tools/run_freecad_gui.sh (not collected by pytest).
Prints "SSPQ-CHECK ok|FAILED: ..." lines and "SSPQ-RESULT: N failed", then os._exit."""

import os
import sys

import FreeCAD
import FreeCADGui

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_checks import check, run_session  # noqa: E402


def close(a, b):
    return all(abs(x - y) < 1e-3 for x, y in zip(a[:3], b[:3]))


def session():
    import numpy as np

    import sspq_workbench  # noqa: F401  (the Mod folder is on sys.path)
    from sspq_workbench.mesh.freecad_mesh import add_mesh_object
    from sspq_workbench.freecad.panels import face_colors, make_panels
    from sspq_workbench.mesh.polygon_mesh import PolygonMesh

    # A twisted 4 x 3 grid over a hyperbolic paraboloid, and the surface as the source.
    n = 4
    x, y = np.meshgrid(np.linspace(0, 800, n + 1), np.linspace(0, 600, 4))
    z = (x - 400) * (y - 300) / 20000.0
    V = np.c_[x.ravel(), y.ravel(), z.ravel()]
    quads = [[j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i]
             for j in range(3) for i in range(n)]
    mesh = PolygonMesh.from_faces(V, quads)
    F = np.array([t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])
    doc = FreeCAD.newDocument("PanelColors")
    shell = add_mesh_object(doc, V, F, "shell")
    obj = make_panels(doc, mesh, source=shell, tolerance=1.0)
    FreeCADGui.updateGui()
    for label, tolerance in (("first recompute", 1.0), ("after a Tolerance change", 0.05)):
        if tolerance != 1.0:
            obj.Tolerance = tolerance
            doc.recompute()
            FreeCADGui.updateGui()
        colors = obj.ViewObject.DiffuseColor
        expected = face_colors(np.array(obj.Deviation), obj.Tolerance.Value,
                               np.diff(obj.PanelStart) + 2)
        check(len(colors) == len(obj.Shape.Faces), f"{label}: one colour per face "
              f"({len(colors)} for {len(obj.Shape.Faces)})")
        check(all(close(c, e) for c, e in zip(colors, expected)),
              f"{label}: the colours are those of the deviations")
        if tolerance == 1.0:  # planarised to 0.05 mm, every panel ends just below it
            check(len({tuple(round(v, 3) for v in c[:3]) for c in colors}) > 1,
                  f"{label}: the panels are not all one colour")


run_session(session)
