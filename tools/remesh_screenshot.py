"""Screenshot of a remeshed sample shell (quad panels) in the FreeCAD GUI.

    SSPQ_SAMPLE=dome SSPQ_FACES=20000 SSPQ_PANELS=600 SSPQ_SCREENSHOT=docs/images/remesh_dome.png \\
        tools/run_freecad_gui.sh tools/remesh_screenshot.py

Adds the parametric PQ mesh (sspq_workbench.freecad.remesh_object.make_remesh: a Part shell, one
face per panel, edges drawn) with the panel size that gives about $SSPQ_PANELS panels,
isometric and fitted, and saves the 3D view to $SSPQ_SCREENSHOT
(tools/screenshot_common.py).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common  # noqa: E402


def make_screenshot():
    import FreeCAD

    from sspq_workbench.freecad.document import make_sample_shell
    from sspq_workbench.freecad.remesh_object import default_panel_size, make_remesh, shell_area

    name, faces, path = screenshot_common.sample_settings(20000, "docs/images/remesh_{name}.png")
    panels = int(os.environ.get("SSPQ_PANELS", "600"))
    doc = FreeCAD.newDocument("Remesh")
    shell = make_sample_shell(doc, name, faces=faces)
    doc.recompute()
    obj = make_remesh(doc, shell, panel_size=default_panel_size(shell_area(shell), panels))
    shell.ViewObject.Visibility = False
    screenshot_common.save_isometric_view(path, zoom=0.75)
    return path, f"{name}, {obj.Quads} quads, {obj.OtherFaces} other, gamma {obj.Gamma:.3e}"


screenshot_common.run(make_screenshot)
