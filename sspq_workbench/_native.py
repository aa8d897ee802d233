"""Loads the compiled helper, `_sspq`: `from ._native import helper` gives the module, or
raises HelperNotBuiltError saying in one sentence what is wrong (helper_status) and how to
build it."""

from .errors import HelperNotBuiltError
from .helper_status import HOW_TO_BUILD, load

helper, _problem = load()
if helper is None:
    raise HelperNotBuiltError(f"{_problem} {HOW_TO_BUILD}")
