"""Fixtures shared by the test folders: FreeCAD's App modules in this interpreter, and a
fresh document. Tests that need FreeCAD are skipped where it is not installed."""

import sys

import pytest

# Debian's FreeCAD 0.20 keeps its modules here; freecadcmd adds it to the path itself.
FREECAD_LIB = "/usr/lib/freecad-python3/lib"


@pytest.fixture(scope="session")
def freecad():
    """The FreeCAD module (App side only: no GUI in a plain interpreter)."""
    if FREECAD_LIB not in sys.path:
        sys.path.append(FREECAD_LIB)
    return pytest.importorskip("FreeCAD")


@pytest.fixture
def doc(freecad):
    """A new, empty FreeCAD document, closed after the test."""
    document = freecad.newDocument("SSPQTest")
    yield document
    freecad.closeDocument(document.Name)
