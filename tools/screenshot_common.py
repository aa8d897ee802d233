"""What the screenshot scripts of tools/ share (they run inside FreeCAD's GUI through
tools/run_freecad_gui.sh; this module is imported by them, not run): the sample they show,
read from the environment, the isometric fitted 3D view saved as a PNG, and the end of the
script ("SSPQ-SCREENSHOT ok: PATH (...)" and exit status 0, or a traceback and 1; os._exit,
since closing the main window under Xvfb can hang).

    SSPQ_SAMPLE      the sample shell (default dome)
    SSPQ_FACES       its approximate face count (each script has its default)
    SSPQ_SCREENSHOT  the PNG to write (each script has its default under docs/images/)
"""

import os
import traceback

IMAGE_SIZE = (1600, 1000)
MIN_IMAGE_BYTES = 10_000   # a blank view compresses to less


def sample_settings(default_faces, default_path):
    """(sample name, faces, absolute PNG path) from the environment; `default_path` may
    hold {name}."""
    name = os.environ.get("SSPQ_SAMPLE", "dome")
    faces = int(os.environ.get("SSPQ_FACES", str(default_faces)))
    path = os.path.abspath(os.environ.get("SSPQ_SCREENSHOT", default_path.format(name=name)))
    return name, faces, path


def save_isometric_view(path, zoom):
    """Save the active 3D view, isometric, fitted, then zoomed in by `zoom` (< 1: closer;
    the camera is orthographic), on white."""
    import FreeCADGui

    view = FreeCADGui.ActiveDocument.ActiveView
    view.setAnimationEnabled(False)
    view.viewIsometric()
    FreeCADGui.updateGui()
    view.fitAll()
    camera = view.getCameraNode()
    camera.height.setValue(zoom * camera.height.getValue())
    FreeCADGui.updateGui()
    view.saveImage(path, *IMAGE_SIZE, "White")


def run(make_screenshot):
    """Call make_screenshot() -> (path, description) and end the process."""
    status = 1
    try:
        path, description = make_screenshot()
        print(f"SSPQ-SCREENSHOT ok: {path} ({description})")
        status = 0 if os.path.getsize(path) > MIN_IMAGE_BYTES else 1
    except Exception:
        traceback.print_exc()
    os._exit(status)
