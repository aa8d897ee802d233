"""The checks of the compiled helper (helper_status) and the pieces of its pip build
(helper_build) that need no compiler: what a mismatched helper is told, which helpers a
package folder holds, the packages named for CMake's missing libraries, the progress read
from Ninja's lines, and the helper copied out of a wheel. The build itself runs in
tests/gui/no_helper_session.py (a real pip and CMake run that cannot find CGAL) and in
tools/test_venv.sh (pip install . for a second interpreter)."""

import os
import sys
import zipfile

import pytest

from sspq_workbench import helper_build, helper_status

THIS_PYTHON = "%d.%d" % sys.version_info[:2]


def test_a_fitting_helper_is_accepted():
    assert helper_status.mismatch({"python": THIS_PYTHON, "pybind11": "3.1"}, THIS_PYTHON,
                                  "2.1.0") is None
    assert helper_status.mismatch({"python": "3.11", "pybind11": "2.10"}, "3.11",
                                  "1.24.2") is None
    assert helper_status.problem() is None     # the suite runs with a built helper


def test_a_helper_for_numpy_1_is_refused_under_numpy_2():
    reason = helper_status.mismatch({"python": "3.11", "pybind11": "2.10"}, "3.11", "2.0.2")
    assert reason == ("The compiled helper of SSPQ was built with pybind11 2.10 for NumPy 1, "
                      "but NumPy 2.0.2 is loaded.")


def test_a_helper_for_another_python_or_without_build_info_is_refused():
    assert "built for Python 3.11, but this is Python 3.13" in helper_status.mismatch(
        {"python": "3.11", "pybind11": "3.1"}, "3.13", "2.1.0")
    assert "older version of SSPQ" in helper_status.mismatch(None, "3.11", "1.24.2")


def test_built_pythons_reads_the_file_names(tmp_path):
    for name in ("_sspq.cpython-311-x86_64-linux-gnu.so", "_sspq.cp313-win_amd64.pyd",
                 "_sspq.cpython-310-darwin.so", "other.cpython-312-x86_64-linux-gnu.so",
                 "_sspq.cpython-314-x86_64-linux-gnu.so.partial"):
        (tmp_path / name).write_bytes(b"")
    assert helper_status.built_pythons(str(tmp_path)) == ["3.10", "3.11", "3.13"]


CMAKE_FAILURE = """\
-- Found Python: /usr/bin/python3 (found version "3.11.2") found components: Interpreter
-- Could NOT find OpenMP_CXX (missing: OpenMP_CXX_FLAGS OpenMP_CXX_LIB_NAMES)
CMake Error at CMakeLists.txt:85 (message):
  SSPQ is missing: OpenMP_CXX CHOLMOD CGAL


-- Configuring incomplete, errors occurred!
"""


def test_missing_libraries_are_named_with_their_packages():
    message = helper_build.missing_packages(CMAKE_FAILURE)
    assert message == ("The helper cannot be built because OpenMP, CHOLMOD (SuiteSparse), "
                       "CGAL are missing: install libgomp1 (GCC) or libomp-dev (Clang), "
                       "libsuitesparse-dev, libcgal-dev (Debian and Ubuntu package names) "
                       "and build again.")
    assert helper_build.failure_message(1, CMAKE_FAILURE) == message
    assert "a C++ compiler is missing: install g++" in helper_build.missing_packages(
        "CMake Error: No CMAKE_CXX_COMPILER could be found.")
    assert helper_build.missing_packages("-- Build files have been written") is None


def test_other_failures_end_in_one_line():
    assert "could not fetch the build tools" in helper_build.failure_message(
        1, "ERROR: Could not find a version that satisfies the requirement pybind11>=2.12")
    assert helper_build.failure_message(2, "a\n  last words \n\n") == (
        "The helper build failed (exit status 2); its last line: last words")


def test_progress_follows_ninja():
    assert helper_build.progress_of("[12/48] Building CXX object x.o") == 0.25
    assert helper_build.progress_of("  [48/48] Linking CXX shared module _sspq.so") == 1.0
    assert helper_build.progress_of("-- Configuring done") is None


def test_the_helper_is_copied_out_of_the_wheel(tmp_path):
    wheels, package = tmp_path / "wheels", tmp_path / "package"
    wheels.mkdir()
    package.mkdir()
    name = "_sspq.cpython-313-x86_64-linux-gnu.so"
    (package / name).write_bytes(b"old")
    with zipfile.ZipFile(wheels / "sspq_workbench-0.1.0-cp313-cp313-linux_x86_64.whl",
                         "w") as wheel:
        wheel.writestr(f"sspq_workbench/{name}", b"new helper")
        wheel.writestr("sspq_workbench/__init__.py", "")
        wheel.writestr("sspq_workbench/resources/samples/dome.obj", "v 0 0 0\n")
    path = helper_build.install_from_wheel(str(wheels), str(package))
    assert path == str(package / name) and (package / name).read_bytes() == b"new helper"
    assert sorted(os.listdir(package)) == [name] and os.access(path, os.X_OK)
    (wheels / "second.whl").write_bytes(b"")
    with pytest.raises(helper_build.HelperBuildError, match="2 wheels"):
        helper_build.install_from_wheel(str(wheels), str(package))


def test_the_build_runs_pip_wheel_for_the_running_python():
    assert helper_build.interpreter() == sys.executable
    command = helper_build.build_command(sys.executable, "/tmp/wheels", isolation=False)
    assert command[:4] == [sys.executable, "-m", "pip", "wheel"]
    assert "--no-build-isolation" in command and "--no-deps" in command
    assert command[-1] == helper_build.CHECKOUT_DIR
