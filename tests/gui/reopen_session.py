"""A FreeCAD GUI session that opens the document saved before the package was split into
stage folders (tests/fixtures/pre_layout_8c5f003.FCStd): its objects get their SSPQ view
providers back from the module paths GuiDocument.xml names, every object recomputes without
error, and a Remesh added from the console gets its view provider. Run by test_reopen_gui.py through tools/run_freecad_gui.sh (not collected
by pytest)."""

import os
import shutil
import sys
import tempfile

import FreeCAD
import FreeCADGui

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_checks import check, report_lines, run_session  # noqa: E402

FIXTURE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "fixtures",
                       "pre_layout_8c5f003.FCStd")
VIEW_PROVIDERS = {"Field": "ViewProviderField", "FieldFaces": "ViewProviderFieldFaces",
                  "Remesh": "ViewProviderRemesh", "Panels": "ViewProviderPanels"}


def session():
    path = os.path.join(tempfile.mkdtemp(), "pre_layout.FCStd")
    shutil.copy(FIXTURE, path)
    doc = FreeCAD.openDocument(path)
    FreeCADGui.updateGui()
    for name, cls in VIEW_PROVIDERS.items():
        proxy = getattr(doc.getObject(name).ViewObject, "Proxy", None)
        check(type(proxy).__name__ == cls and type(proxy).__module__.startswith(
              "sspq_workbench.gui."), f"{name} reopens with its view provider {cls} ({proxy!r})")
    for obj in doc.Objects:
        obj.touch()
    doc.recompute()
    FreeCADGui.updateGui()
    bad = [(o.Name, o.State) for o in doc.Objects if "Invalid" in o.State or "Touched" in o.State]
    check(not bad, f"every object recomputes ({bad})")
    panels = doc.getObject("Panels")
    check(len(panels.ViewObject.DiffuseColor) == sum(len(s.Faces) for s in panels.Shape.Solids),
          "the panels are coloured by deviation again, one colour per face")
    check(not report_lines("Traceback") and not report_lines("<class"),
          f"the Report view shows no error ({report_lines('Error')})")
    # A console factory attaches the view provider that sspq_workbench.gui registered at
    # FreeCAD's start (InitGui.py), without the workbench having been activated.
    from sspq_workbench.freecad.remesh_object import make_remesh

    remesh = make_remesh(doc, doc.getObject("dome"), panel_size=2000.0)
    proxy = getattr(remesh.ViewObject, "Proxy", None)
    check(type(proxy).__name__ == "ViewProviderRemesh",
          f"a new Remesh made from the console gets its view provider ({proxy!r})")
    FreeCAD.closeDocument(doc.Name)


run_session(session)
