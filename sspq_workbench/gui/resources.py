"""Locations of the workbench's icons, which live in the checkout's resources/ folder."""

import os

import sspq_workbench

ICON_DIR = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(sspq_workbench.__file__))),
    "resources", "icons")


def icon_path(name):
    """Absolute path of the icon file `name` (e.g. "SSPQ_Curvature.svg")."""
    return os.path.join(ICON_DIR, name)
