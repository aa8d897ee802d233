"""SSPQ's preferences (Edit > Preferences > SSPQ): the defaults that the Build panels task
panel starts from. The page (resources/ui/preferences_sspq.ui) stores them in FreeCAD's
parameters under PREFERENCES_PATH; the command line and the Python functions keep their
own documented defaults and do not read them.

    panel_defaults()   # {"gap": 10.0, "boundary_cut": "normal", "sheet_width": 6000.0, ...}
"""

from ..fabrication.cut_sheets import DEFAULT_KERF, DEFAULT_MARGIN, DEFAULT_SHEET
from ..fabrication.panel_geometry import BOUNDARY_CUTS, DEFAULT_BOUNDARY_CUT
from ..fabrication.panel_solids import DEFAULT_GAP

PREFERENCES_PATH = "User parameter:BaseApp/Preferences/Mod/SSPQ"
PAGE_UI = "preferences_sspq.ui"
# task panel parameter -> (parameter name in PREFERENCES_PATH, built-in default), in mm
LENGTHS = {"gap": ("JointGap", DEFAULT_GAP),
           "sheet_width": ("SheetWidth", DEFAULT_SHEET[0]),
           "sheet_height": ("SheetHeight", DEFAULT_SHEET[1]),
           "sheet_margin": ("SheetMargin", DEFAULT_MARGIN),
           "kerf": ("Kerf", DEFAULT_KERF)}
BOUNDARY_CUT = "BoundaryCut"  # the index of the choice in BOUNDARY_CUTS
MIRROR = "MirrorPanels"       # whether panels may be laid mirrored (default no)


def panel_defaults():
    """The preferred joint gap, boundary cut, stock sheet and mirroring, as the task
    panel's parameters; the built-in defaults where none is set."""
    import FreeCAD

    group = FreeCAD.ParamGet(PREFERENCES_PATH)
    values = {key: group.GetFloat(name, default) for key, (name, default) in LENGTHS.items()}
    index = group.GetInt(BOUNDARY_CUT, BOUNDARY_CUTS.index(DEFAULT_BOUNDARY_CUT))
    values["boundary_cut"] = BOUNDARY_CUTS[index] if 0 <= index < len(BOUNDARY_CUTS) \
        else DEFAULT_BOUNDARY_CUT
    values["mirror"] = bool(group.GetBool(MIRROR, False))
    return values
