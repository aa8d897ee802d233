"""Screenshot of the conjugate direction field on a sample shell, in the FreeCAD GUI.

    SSPQ_SAMPLE=dome SSPQ_FACES=2000 SSPQ_SCREENSHOT=docs/images/field_dome.png \\
        tools/run_freecad_gui.sh tools/field_screenshot.py

Shows the shell's free (green) and fixed (brown) faces, the field as short segments (u
orange, v blue) and the singularities (+1/4 red, -1/4 blue), isometric and fitted, and saves
the 3D view to $SSPQ_SCREENSHOT. Prints "SSPQ-SCREENSHOT ok: PATH" and exits with 0 on
success, 1 otherwise (os._exit: closing the main window under Xvfb can hang).
"""

import os
import traceback

import FreeCAD
import FreeCADGui

status = 1
try:
    import sspq_workbench as sspq
    from sspq_workbench.conjugate_field import conjugate_field
    from sspq_workbench.field_display import add_field_objects

    name = os.environ.get("SSPQ_SAMPLE", "dome")
    faces = int(os.environ.get("SSPQ_FACES", "2000"))
    path = os.path.abspath(os.environ.get("SSPQ_SCREENSHOT", f"docs/images/field_{name}.png"))
    doc = FreeCAD.newDocument("Field")
    V, F = sspq.sample(name, faces=faces)
    field = conjugate_field(V, F)
    shown = add_field_objects(doc, V, F, field, name="Field")
    doc.recompute()
    shown.faces.ViewObject.Lighting = "Two side"
    view = FreeCADGui.ActiveDocument.ActiveView
    view.setAnimationEnabled(False)
    view.viewIsometric()
    FreeCADGui.updateGui()
    view.fitAll()
    camera = view.getCameraNode()  # orthographic: zoom in on the fitted shell
    camera.height.setValue(0.72 * camera.height.getValue())
    FreeCADGui.updateGui()
    view.saveImage(path, 1600, 1000, "White")
    m = field.measures
    print(f"SSPQ-SCREENSHOT ok: {path} ({name}, {m['faces']} faces, {m['free_faces']} free, "
          f"singularities {m['raw_singularities']} raw -> {m['singularities']})")
    status = 0 if os.path.getsize(path) > 10000 else 1
except Exception:
    traceback.print_exc()
os._exit(status)
