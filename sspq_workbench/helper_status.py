"""Whether the compiled helper, `_sspq`, fits the running interpreter, without raising.

A helper cannot be used when it is missing, does not load, was built for another Python, or
was built by a pybind11 older than 2.12, whose array code reads NumPy 1's structures and
crashes the process under NumPy 2. `_native` raises HelperNotBuiltError with the sentence
`problem()` returns; the workbench asks `problem()` when it is activated (gui.helper_offer).
"""

import glob
import importlib
import os
import re
import sys

# The first pybind11 whose array code supports NumPy 2 (pyproject.toml requires it).
MIN_PYBIND11 = (2, 12)

HOW_TO_BUILD = ("Build it with the SSPQ workbench in FreeCAD (it offers to when activated), "
                "with `python -m sspq_workbench.helper_build` run by the Python that uses "
                "SSPQ, or with `make build` in a Debian checkout.")


def python_version():
    return f"{sys.version_info.major}.{sys.version_info.minor}"


def numpy_version():
    import numpy
    return numpy.__version__


def mismatch(build_info, python, numpy):
    """Why a helper with `build_info` (its dict, None for a helper built before SSPQ 0.1's
    build_info) cannot be used by Python `python` with NumPy `numpy` (version strings), or
    None when it can."""
    if build_info is None:
        return ("The compiled helper of SSPQ was built by an older version of SSPQ, which "
                "did not record the Python and pybind11 it was built for.")
    if build_info["python"] != python:
        return (f"The compiled helper of SSPQ was built for Python {build_info['python']}, "
                f"but this is Python {python}.")
    pybind11 = tuple(int(part) for part in build_info["pybind11"].split("."))
    if pybind11 < MIN_PYBIND11 and int(numpy.split(".")[0]) >= 2:
        return (f"The compiled helper of SSPQ was built with pybind11 {build_info['pybind11']} "
                f"for NumPy 1, but NumPy {numpy} is loaded.")
    return None


def built_pythons(package_dir=os.path.dirname(os.path.abspath(__file__))):
    """The Python versions ("3.11", ...) that helpers in `package_dir` were built for, read
    from their file names (_sspq.cpython-311-x86_64-linux-gnu.so, _sspq.cp312-win_amd64.pyd)."""
    found = set()
    for path in glob.glob(os.path.join(package_dir, "_sspq.*")):
        tag = re.search(r"\.(?:cpython-|cp)3(\d+)\S*\.(?:so|pyd)$", os.path.basename(path))
        if tag:
            found.add(f"3.{tag.group(1)}")
    return sorted(found, key=lambda version: int(version.split(".")[1]))


def load():
    """(the module, None) or (None, the reason it cannot be used)."""
    try:
        _sspq = importlib.import_module(f"{__package__}._sspq")
    except ModuleNotFoundError as exc:
        if exc.name != f"{__package__}._sspq":
            return None, f"The compiled helper of SSPQ does not load ({exc})."
        others = [version for version in built_pythons() if version != python_version()]
        if others:
            return None, (f"The compiled helper of SSPQ is built for Python "
                          f"{' and '.join(others)}, but not for this Python {python_version()}.")
        return None, f"The compiled helper of SSPQ is not built (Python {python_version()})."
    except ImportError as exc:
        return None, f"The compiled helper of SSPQ does not load ({exc})."
    reason = mismatch(getattr(_sspq, "build_info", None), python_version(), numpy_version())
    return (None, reason) if reason else (_sspq, None)


def problem():
    """None when the helper can be used, else one sentence saying why not."""
    return load()[1]

