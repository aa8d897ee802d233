"""Exceptions raised by SSPQ.

Every failure of the compiled helper reaches Python as one of these, with a message that
says what is wrong and where (face or vertex id), so that a script or FreeCAD's Report view
can show it to a person. The helper translates its C++ exceptions into these classes.
"""


class SSPQError(Exception):
    """Base class of every SSPQ error."""


class InvalidMeshError(SSPQError, ValueError):
    """The mesh given cannot be used: wrong shapes, NaN, bad indices, bad topology."""


class MeshIOError(SSPQError, OSError):
    """A mesh file cannot be read or written."""


class HelperNotBuiltError(SSPQError, ImportError):
    """The compiled helper `sspq_workbench._sspq` is missing or does not load."""


class TriangulationWarning(UserWarning):
    """Polygons of an input mesh were split into triangles."""


class ParameterisationError(SSPQError, ValueError):
    """No integer-grid map or quad mesh can be made: a degenerate field, or a panel size the
    shell cannot hold."""


class Cancelled(SSPQError):
    """A long computation was stopped at the request of the user (see progress.Progress)."""


class FreeCADMissingError(SSPQError, ImportError):
    """FreeCAD's modules (FreeCAD, Part, ...) cannot be imported in this interpreter."""


class ResourceLimitError(SSPQError, MemoryError):
    """The work asked for needs more memory than this process has (or than a documented
    limit allows); the message says what was too large."""
