"""Screenshot of the glass panels of a sample shell coloured by planarity deviation, with
their colour scale, in the FreeCAD GUI.

    SSPQ_SAMPLE=dome SSPQ_FACES=4000 SSPQ_PANELS=300 \\
        SSPQ_SCREENSHOT=docs/images/panels_planarity.png \\
        tools/run_freecad_gui.sh tools/panels_screenshot.py

Makes the PQ mesh (remesh_object.make_remesh, the panel size that gives about $SSPQ_PANELS
panels) and its glass panels (panel_object.make_panels, 10 mm, tolerance 0.5 mm), which
colour themselves by deviation as in the workbench: green (flat) through yellow to red (the
tolerance), magenta above it, with the colour scale their view provider draws
(gui.stage_views.deviation_legend). Saves the isometric 3D view
(tools/screenshot_common.py).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common  # noqa: E402

TOLERANCE = 0.5  # mm


def make_screenshot():
    import FreeCAD

    from sspq_workbench.freecad.document import make_sample_shell
    from sspq_workbench.freecad.panel_object import make_panels
    from sspq_workbench.freecad.remesh_object import default_panel_size, make_remesh, shell_area

    name, faces, path = screenshot_common.sample_settings(4000,
                                                          "docs/images/panels_planarity.png")
    count = int(os.environ.get("SSPQ_PANELS", "300"))
    doc = FreeCAD.newDocument("Panels")
    shell = make_sample_shell(doc, name, faces=faces)
    doc.recompute()
    quads = make_remesh(doc, shell, panel_size=default_panel_size(shell_area(shell), count))
    panels = make_panels(doc, quads, thickness=10.0, tolerance=TOLERANCE)
    for obj in (shell, quads):
        obj.ViewObject.Visibility = False
    panels.ViewObject.LineColor = (0.15, 0.15, 0.15)
    screenshot_common.save_isometric_view(path, zoom=0.8)
    deviation = list(panels.Deviation)
    within = sum(d <= TOLERANCE for d in deviation)
    return path, (f"{name}, {len(deviation)} panels at {quads.PanelSize.Value:g} mm, {within} "
                  f"within {TOLERANCE:g} mm, largest deviation {max(deviation):.3g} mm")


screenshot_common.run(make_screenshot)
