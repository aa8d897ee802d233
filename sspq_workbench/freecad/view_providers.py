"""The one point where SSPQ's document objects get their view providers.

The objects live here in freecad/, their view providers in sspq_workbench.gui, which
imports this package; so that nothing here imports the GUI, the GUI registers its view
provider classes by proxy type (sspq_workbench.gui does when it is first imported: the
workbench's InitGui at FreeCAD's start, or FreeCAD restoring a saved view provider), and the
make_* factories call attach. Headless documents, and GUI sessions that never imported
sspq_workbench.gui, keep FreeCAD's default view providers.
"""

_VIEW_PROVIDERS = {}   # proxy type (e.g. "SSPQ::Remesh") -> view provider class


def register(proxy_type, view_provider_class):
    """Make attach give objects of `proxy_type` a `view_provider_class(obj.ViewObject)`."""
    _VIEW_PROVIDERS[proxy_type] = view_provider_class


def attach(obj, proxy_type):
    """Give the document object `obj` the view provider registered for `proxy_type`, when
    FreeCAD's GUI is up and one is registered."""
    import FreeCAD

    view_provider_class = _VIEW_PROVIDERS.get(proxy_type)
    if FreeCAD.GuiUp and view_provider_class is not None and obj.ViewObject is not None:
        view_provider_class(obj.ViewObject)
