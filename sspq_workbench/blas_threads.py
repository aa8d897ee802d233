"""Whether the BLAS loaded in this process may be called from two threads at once.

`convert` checks the input shell on a worker thread while the calling thread remeshes and
fabricates (convert.py); both call BLAS: CHOLMOD's supernodal factorisations, NumPy's
matrix products. OpenBLAS built single-threaded without USE_LOCKING claims its work buffers
without a lock, so two threads calling it at once can share a buffer and get wrong
products, silently. Debian's libopenblas0-serial 0.3.21 (the project's BLAS,
tools/install_deps.sh) is such a build: two threads each calling dgemm on their own 24 x 24
matrices 2,000,000 times got about 1.2% wrong products, none with its pthreads build, none
with the reference BLAS (docs/benchmarks/convert.md, "Fourth round"). OpenBLAS's threaded
builds lock (USE_THREAD implies USE_LOCKING); the reference BLAS keeps no shared state; BLIS
and MKL are documented as thread-safe.

The loaded libraries are read from /proc/self/maps (Linux); elsewhere the BLAS is not known
and counts as unsafe. Every loaded copy counts: NumPy and SciPy from PyPI bring their own
threaded OpenBLAS, while the helper's CHOLMOD uses the system's libblas.so.3. Nothing here
imports FreeCAD.
"""

import ctypes
import os

# OpenBLAS's build query (0: single-threaded, 1: pthreads, 2: OpenMP) under the names its
# builds export: plain, 64-bit integer (Debian's libopenblas64), the NumPy and SciPy
# wheels' own (scipy-openblas64 and scipy-openblas32).
_PARALLEL_QUERIES = ("openblas_get_parallel", "openblas_get_parallel64_",
                     "scipy_openblas_get_parallel64_", "scipy_openblas_get_parallel")


def loaded_libraries():
    """Paths of the shared libraries mapped into this process, or None where the system
    does not say (no /proc/self/maps)."""
    try:
        with open("/proc/self/maps") as maps:
            lines = maps.read().splitlines()
    except OSError:
        return None
    paths = set()
    for line in lines:
        fields = line.split(maxsplit=5)
        if len(fields) == 6 and fields[5].startswith("/") and ".so" in fields[5]:
            paths.add(fields[5])
    return sorted(paths)


def _openblas_build(path):
    """openblas_get_parallel() of the OpenBLAS at `path` (already loaded), or None if it
    does not answer."""
    try:
        library = ctypes.CDLL(path)
    except OSError:
        return None
    for name in _PARALLEL_QUERIES:
        query = getattr(library, name, None)
        if query is not None:
            query.restype = ctypes.c_int
            query.argtypes = []
            return int(query())
    return None


def blas_thread_safety():
    """(safe, reason): whether two threads may call the loaded BLAS at once, and why (a
    sentence naming the library)."""
    libraries = loaded_libraries()
    if libraries is None:
        return False, "the loaded BLAS cannot be identified on this system"
    for path in libraries:
        if "openblas" not in os.path.basename(path).lower():
            continue
        build = _openblas_build(path)
        if build is None:
            return False, f"the OpenBLAS {path} does not say how it was built"
        if build == 0:
            return False, (f"the BLAS {path} is a single-threaded OpenBLAS build, which "
                           "does not lock its work buffers (Debian's libopenblas0-serial)")
    return True, "the loaded BLAS may be called from several threads"
