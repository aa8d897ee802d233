"""Loads the compiled helper, `_sspq`, with an actionable message when it is missing."""

from .errors import HelperNotBuiltError

try:
    from . import _sspq as helper  # noqa: F401  (re-exported)
except ImportError as exc:  # pragma: no cover - exercised only on a broken install
    raise HelperNotBuiltError(
        "The compiled helper sspq_workbench._sspq is not built or does not load "
        f"({exc}). Build it with `make build` in the SSPQ checkout; it must be built "
        "against /usr/bin/python3, the interpreter FreeCAD uses."
    ) from exc
