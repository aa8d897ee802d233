"""Saving FreeCAD proxies (document objects' and view providers') without state.

FreeCAD 0.20 on Python 3.11 saves a proxy through __getstate__/__setstate__, 0.21 and later
through dumps/loads. SSPQ's proxies keep everything in the objects' properties, so both
pairs save nothing: a reopened document rebuilds the proxy from its class alone.
"""


class StatelessProxy:
    """Mixin: a proxy that saves no state, on every FreeCAD version."""

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None
