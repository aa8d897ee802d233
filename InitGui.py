# SSPQ: FreeCAD runs this file at start-up when the GUI is up, to register the workbench.
# FreeCAD exec's it without __file__ and with separate globals and locals, so names imported
# at the top of this file are not visible inside the class: the methods import their own.


class SSPQWorkbench(Workbench):  # noqa: F821  (Workbench is provided by FreeCAD)
    """Self-supporting shells to planar-quad glass panels."""

    MenuText = "SSPQ"
    ToolTip = "Turn self-supporting shells (triangle meshes) into planar-quad glass panels"

    def __init__(self):
        import importlib.util
        import os

        # find_spec locates the package without importing it, so that the workbench is
        # listed (and reports the problem when activated) even if the import would fail.
        package_dir = os.path.dirname(importlib.util.find_spec("sspq_workbench").origin)
        self.Icon = os.path.join(os.path.dirname(package_dir), "resources", "icons",
                                 "SSPQWorkbench.svg")

    def Initialize(self):
        import FreeCADGui

        from sspq_workbench.freecad import preferences
        from sspq_workbench.gui import commands, task_panels

        self.appendToolbar("SSPQ", commands.TOOLBAR)
        self.appendMenu("SSPQ", commands.MENU)
        FreeCADGui.addPreferencePage(task_panels.ui_path(preferences.PAGE_UI), "SSPQ")

    def Activated(self):
        # Without a usable compiled helper: say why and offer to build it (once a session).
        from sspq_workbench.gui import helper_offer

        helper_offer.offer_once()

    def GetClassName(self):
        return "Gui::PythonWorkbench"


FreeCADGui.addWorkbench(SSPQWorkbench())  # noqa: F821  (FreeCADGui is provided by FreeCAD)

# Importing sspq_workbench.gui registers the view providers of SSPQ's document objects
# (sspq_workbench.freecad.view_providers); at start, so that objects made from the Python
# console before the workbench is first activated get them too.
try:
    import sspq_workbench.gui  # noqa: F401
except Exception as exc:  # the workbench still lists and reports the problem when activated
    FreeCAD.Console.PrintError(f"SSPQ: the workbench's GUI did not load: {exc}\n")  # noqa: F821
