"""Screenshot of a remeshed sample shell (quad panels) in the FreeCAD GUI.

    SSPQ_SAMPLE=dome SSPQ_FACES=20000 SSPQ_PANELS=600 SSPQ_SCREENSHOT=docs/images/remesh_dome.png \\
        tools/run_freecad_gui.sh tools/remesh_screenshot.py

Adds the panel mesh with sspq_workbench.remesh_document.add_pq_mesh (a Part shell, one face
per panel, edges drawn), isometric and fitted, and saves the 3D view to $SSPQ_SCREENSHOT.
Prints "SSPQ-SCREENSHOT ok: PATH" and exits with 0 on success, 1 otherwise.
"""

import math
import os
import traceback

import FreeCAD
import FreeCADGui

status = 1
try:
    import numpy as np

    import sspq_workbench as sspq
    from sspq_workbench.remesh import remesh
    from sspq_workbench.remesh_document import add_pq_mesh

    name = os.environ.get("SSPQ_SAMPLE", "dome")
    faces = int(os.environ.get("SSPQ_FACES", "20000"))
    panels = int(os.environ.get("SSPQ_PANELS", "600"))
    path = os.path.abspath(os.environ.get("SSPQ_SCREENSHOT", f"docs/images/remesh_{name}.png"))
    doc = FreeCAD.newDocument("Remesh")
    V, F = sspq.sample(name, faces=faces)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1).sum()
    result = remesh(V, F, panel_size=math.sqrt(area / panels))
    obj = add_pq_mesh(doc, result.quads, "PQMesh")
    doc.recompute()
    obj.ViewObject.ShapeColor = (0.55, 0.75, 0.9)
    obj.ViewObject.LineColor = (0.1, 0.1, 0.1)
    obj.ViewObject.LineWidth = 2.0
    view = FreeCADGui.ActiveDocument.ActiveView
    view.setAnimationEnabled(False)
    view.viewIsometric()
    FreeCADGui.updateGui()
    view.fitAll()
    camera = view.getCameraNode()
    camera.height.setValue(0.75 * camera.height.getValue())
    FreeCADGui.updateGui()
    view.saveImage(path, 1600, 1000, "White")
    m = result.measures
    print(f"SSPQ-SCREENSHOT ok: {path} ({name}, {m['quads']} quads, {m['other_faces']} other, "
          f"gamma {m['gamma']:.3e})")
    status = 0 if os.path.getsize(path) > 10000 else 1
except Exception:
    traceback.print_exc()
os._exit(status)
