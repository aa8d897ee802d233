"""Imports FreeCAD's App modules on demand, in FreeCAD or in a plain /usr/bin/python3.

FreeCAD's console and freecadcmd have its modules on sys.path already; a plain Python does
not, so `freecad_modules` adds Debian's FreeCAD library folder first. Functions that need
solids or STEP call it; importing sspq_workbench never needs FreeCAD.
"""

import importlib
import os
import sys

from ..errors import FreeCADMissingError

# Debian's FreeCAD 0.20 keeps its Python modules here (tests/conftest.py uses the same).
# They are built for the distribution's own Python (in /usr): another interpreter, a
# pyenv or conda Python or a virtual environment of one, must not load them (loading a
# second libpython aborts the process).
FREECAD_LIB = "/usr/lib/freecad-python3/lib"


def can_load_freecad_lib():
    """Whether this interpreter is the one FREECAD_LIB was built for."""
    return os.path.realpath(sys.base_prefix) == "/usr"


def freecad_modules(*names):
    """The modules `names` (default: FreeCAD and Part), imported; a tuple. Raises
    FreeCADMissingError, saying what to install, when they cannot be imported."""
    names = names or ("FreeCAD", "Part")
    try:
        import FreeCAD  # noqa: F401
    except ImportError:
        if can_load_freecad_lib() and FREECAD_LIB not in sys.path:
            sys.path.append(FREECAD_LIB)
    try:
        return tuple(importlib.import_module(name) for name in names)
    except ImportError as exc:
        raise FreeCADMissingError(
            f"FreeCAD is needed for panel solids and STEP files, but {exc.name or 'it'} cannot "
            f"be imported ({exc}). Install FreeCAD (Debian: apt-get install freecad) and run "
            "SSPQ with /usr/bin/python3 or inside FreeCAD, or leave the STEP file out "
            "(step=False; --no-step on the command line).") from exc
