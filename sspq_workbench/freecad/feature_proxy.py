"""What SSPQ's parametric FreeCAD objects (field_object, remesh_object) share: adding their
properties, and a recompute that turns failures into one line in the Report view.

A RecomputedFeature subclass sets `status_property` (the one-line outcome it shows) and
`kept` (what stays when a recompute fails), and implements `update(obj, progress)`.
Recomputes started by FreeCAD get their Progress from the class attribute
`progress_factory` (None: no progress; the GUI sets one that drives FreeCAD's progress bar).
Nothing here imports FreeCAD at module level.
"""

from ..errors import Cancelled, SSPQError
from .proxy_state import StatelessProxy

# Property flags (App::PropertyType) of results: ReadOnly 1, Output 8 (setting it does not
# touch the object, so storing a result in execute does not ask for another recompute).
RESULT = 1 | 8


def add_property(obj, kind, name, group, doc, flags=0, value=None, default=None):
    """Add the property `name` unless obj has it; a new one gets `value` (for an
    enumeration: the list of choices) and then `default`."""
    if name in obj.PropertiesList:
        return
    obj.addProperty(kind, name, group, doc, flags)
    if value is not None:
        setattr(obj, name, value)
    if default is not None:
        setattr(obj, name, default)


class RecomputedFeature(StatelessProxy):
    """Proxy base of a Part::FeaturePython whose recompute is `update` (see the module
    docstring)."""

    status_property = "Status"
    kept = "the previous result"
    progress_factory = None

    def __init__(self, obj):
        obj.Proxy = self
        self.add_properties(obj)

    @staticmethod
    def add_properties(obj):
        raise NotImplementedError

    def update(self, obj, progress):
        raise NotImplementedError

    def execute(self, obj):
        """FreeCAD's recompute: errors and cancellation become one line in the Report view
        (an exception here would print a traceback) and keep the previous result."""
        import FreeCAD

        factory = type(self).progress_factory
        try:
            self.update(obj, factory() if factory is not None else None)
        except Cancelled as exc:
            FreeCAD.Console.PrintWarning(f"{obj.Label}: {exc}; {self.kept} is kept\n")
        except (SSPQError, ValueError) as exc:
            status = f"error: {' '.join(str(exc).split())}"
            setattr(obj, self.status_property, status)
            FreeCAD.Console.PrintError(f"{obj.Label}: {status}\n")

    def onDocumentRestored(self, obj):
        self.add_properties(obj)  # documents of an older SSPQ get the newer properties
