"""Locations of the workbench's icons, in its resources folder (sspq_workbench.resource_dir)."""

import os

from sspq_workbench.resource_dir import RESOURCE_DIR

ICON_DIR = os.path.join(RESOURCE_DIR, "icons")


def icon_path(name):
    """Absolute path of the icon file `name` (e.g. "SSPQ_Curvature.svg")."""
    return os.path.join(ICON_DIR, name)
