"""Fixtures shared by the test folders: FreeCAD's App modules in this interpreter, and a
fresh document. Tests that need FreeCAD are skipped where it is not installed."""

import sys

import pytest

from sspq_workbench.fabrication.freecad_import import FREECAD_LIB, can_load_freecad_lib


@pytest.fixture(scope="session")
def freecad():
    """The FreeCAD module (App side only: no GUI in a plain interpreter). Debian's FreeCAD
    is there only for Debian's Python (freecad_import.can_load_freecad_lib)."""
    if can_load_freecad_lib() and FREECAD_LIB not in sys.path:
        sys.path.append(FREECAD_LIB)
    return pytest.importorskip("FreeCAD")


@pytest.fixture
def doc(freecad):
    """A new, empty FreeCAD document, closed after the test."""
    document = freecad.newDocument("SSPQTest")
    yield document
    freecad.closeDocument(document.Name)
