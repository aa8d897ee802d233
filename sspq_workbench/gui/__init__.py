"""The SSPQ workbench's GUI: commands, task panels, dialogs, view providers and icons. Only
this subpackage imports FreeCADGui and PySide; everything it does to a document goes through
the factories that scripts can call without the GUI (sspq_workbench.freecad.document, field_object,
remesh_object, panel_object, self_support_display).

Importing it registers the view providers of the document objects with
sspq_workbench.freecad.view_providers (the workbench's InitGui.py does at FreeCAD's start),
so that the factories attach them without importing the GUI."""

from sspq_workbench.freecad import view_providers as _view_providers
from sspq_workbench.freecad.field_object import FIELD_FACES_TYPE, FIELD_TYPE
from sspq_workbench.freecad.panel_object import PROXY_TYPE as PANELS_TYPE
from sspq_workbench.freecad.remesh_object import REMESH_TYPE

from . import field_view, stage_views

_view_providers.register(FIELD_TYPE, field_view.ViewProviderField)
_view_providers.register(FIELD_FACES_TYPE, field_view.ViewProviderFieldFaces)
_view_providers.register(REMESH_TYPE, stage_views.ViewProviderRemesh)
_view_providers.register(PANELS_TYPE, stage_views.ViewProviderPanels)
