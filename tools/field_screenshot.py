"""Screenshot of the conjugate direction field on a sample shell, in the FreeCAD GUI.

    SSPQ_SAMPLE=dome SSPQ_FACES=2000 SSPQ_SCREENSHOT=docs/images/field_dome.png \\
        tools/run_freecad_gui.sh tools/field_screenshot.py

Shows the shell's free (green) and fixed (brown) faces, the field as short segments (u
orange, v blue) and the singularities (+1/4 red, -1/4 blue), isometric and fitted, and saves
the 3D view to $SSPQ_SCREENSHOT (tools/screenshot_common.py).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common  # noqa: E402


def make_screenshot():
    import FreeCAD

    import sspq_workbench as sspq
    from sspq_workbench.field.conjugate_field import conjugate_field
    from sspq_workbench.freecad.field_display import add_field_objects

    name, faces, path = screenshot_common.sample_settings(2000, "docs/images/field_{name}.png")
    doc = FreeCAD.newDocument("Field")
    V, F = sspq.sample(name, faces=faces)
    field = conjugate_field(V, F)
    shown = add_field_objects(doc, V, F, field, name="Field")
    doc.recompute()
    shown.faces.ViewObject.Lighting = "Two side"
    screenshot_common.save_isometric_view(path, zoom=0.72)
    m = field.measures
    return path, (f"{name}, {m['faces']} faces, {m['free_faces']} free, singularities "
                  f"{m['raw_singularities']} raw -> {m['singularities']}")


screenshot_common.run(make_screenshot)
