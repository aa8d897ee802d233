"""Builds the compiled helper for a Python interpreter with pip and puts it beside the package.

    python -m sspq_workbench.helper_build [--no-build-isolation]

runs `python -m pip wheel --no-deps` on the SSPQ checkout that holds this package
(pyproject.toml: scikit-build-core drives CMake; pip brings pybind11 and, where the system
has none, CMake and Ninja from PyPI; the C++ libraries are the system's) and copies
_sspq*.so (.pyd) out of the wheel into the package folder, where FreeCAD (which runs the
workbench from its Mod folder) and scripts that run from the checkout find it. It installs
nothing into the interpreter, so it works for an externally managed Python such as
Debian's (PEP 668) too. The workbench runs it with FreeCAD's own interpreter
(gui.helper_offer); `pip install .` is the way for a virtual environment.

When CMake finds a library missing, `missing_packages` names the system packages to install.
"""

import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
CHECKOUT_DIR = os.path.dirname(PACKAGE_DIR)

# What CMakeLists.txt reports missing ("SSPQ is missing: CGAL Eigen3"): what it is, and the
# Debian and Ubuntu package that provides it (the names known to work; other systems: README).
MISSING = {
    "Python_Development.Module": ("the Python headers", "python3-dev"),
    "pybind11": ("pybind11 >= 2.12", "pybind11 from PyPI (pip fetches it unless "
                                      "--no-build-isolation is given)"),
    "Eigen3": ("Eigen 3", "libeigen3-dev"),
    "OpenMesh": ("OpenMesh", "libopenmesh-dev"),
    "OpenMP_CXX": ("OpenMP", "libgomp1 (GCC) or libomp-dev (Clang)"),
    "CHOLMOD": ("CHOLMOD (SuiteSparse)", "libsuitesparse-dev"),
    "CGAL": ("CGAL", "libcgal-dev"),
}
MISSING_LINE = re.compile(r"SSPQ is missing: (.+)")
NO_COMPILER = re.compile(r"No CMAKE_CXX_COMPILER could be found|CMAKE_CXX_COMPILER not set")
# Ninja's progress: "[12/46] Building CXX object ...".
NINJA_STEP = re.compile(r"^\s*\[(\d+)/(\d+)\]")


class HelperBuildError(RuntimeError):
    """The helper could not be built; the message says why and what to do."""


def interpreter():
    """The executable of the running Python. Inside FreeCAD, sys.executable is FreeCAD
    itself: then the python of the same version beside it or in sys.prefix. Raises
    HelperBuildError when none is found."""
    version = "%d.%d" % sys.version_info[:2]
    if re.match(r"python", os.path.basename(sys.executable), re.IGNORECASE):
        return sys.executable
    names = [f"python{version}", "python3", "python"]
    if sys.platform == "win32":
        names = [name + ".exe" for name in names]
    folders = [os.path.dirname(sys.executable), os.path.join(sys.prefix, "bin"), sys.prefix,
               os.path.join(sys.exec_prefix, "bin")]
    candidates = [os.path.join(folder, name) for folder in folders for name in names]
    candidates.append(shutil.which(f"python{version}"))
    for candidate in candidates:
        if candidate and os.path.isfile(candidate) and _version_of(candidate) == version:
            return candidate
    raise HelperBuildError(
        f"No Python {version} executable was found beside {sys.executable} or in "
        f"{sys.prefix}: build the helper with `python{version} -m sspq_workbench.helper_build`.")


def _version_of(python):
    try:
        answer = subprocess.run([python, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                                capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return answer.stdout.strip()


def build_command(python, wheel_dir, isolation=True):
    """The pip command that builds the wheel of the checkout into wheel_dir; verbose, so that
    CMake's and Ninja's lines come through as they are printed."""
    command = [python, "-m", "pip", "wheel", "--no-deps", "--disable-pip-version-check",
               "--verbose", "--wheel-dir", wheel_dir, CHECKOUT_DIR]
    if not isolation:
        command.insert(4, "--no-build-isolation")
    return command


def check_checkout():
    """Raises HelperBuildError unless the package sits in a checkout that pip can build."""
    if not os.path.isfile(os.path.join(CHECKOUT_DIR, "pyproject.toml")):
        raise HelperBuildError(
            f"{PACKAGE_DIR} is not in an SSPQ checkout (no pyproject.toml beside it): "
            "reinstall SSPQ with `pip install` from its source, which builds the helper.")


def progress_of(line):
    """The build's fraction done (0..1) that a line of output shows, or None."""
    match = NINJA_STEP.match(line)
    if match and int(match.group(2)) > 0:
        return int(match.group(1)) / int(match.group(2))
    return None


def missing_packages(output):
    """What the build output shows missing and the system packages to install, as one
    sentence, or None."""
    lines = [MISSING_LINE.search(line) for line in output.splitlines()]
    names = list(dict.fromkeys(name for match in lines if match for name in match.group(1).split()))
    missing = [MISSING.get(name, (name, name)) for name in names]
    if NO_COMPILER.search(output):
        missing.insert(0, ("a C++ compiler", "g++"))
    if "No module named pip" in output:
        missing.insert(0, ("pip", "python3-pip"))
    if not missing:
        return None
    return (f"The helper cannot be built because {', '.join(what for what, _ in missing)} "
            f"{'is' if len(missing) == 1 else 'are'} missing: install "
            f"{', '.join(package for _, package in missing)} (Debian and Ubuntu package "
            "names) and build again.")


def failure_message(code, output):
    """One message for a build that exited with `code`."""
    missing = missing_packages(output)
    if missing:
        return missing
    if re.search(r"Could not find a version that satisfies|Failed to establish a new "
                 r"connection|Network is unreachable", output):
        return ("pip could not fetch the build tools (scikit-build-core, pybind11) from "
                "PyPI: connect to the internet, or install them and build with "
                "--no-build-isolation.")
    tail = [line for line in output.splitlines() if line.strip()][-1:] or ["no output"]
    return f"The helper build failed (exit status {code}); its last line: {tail[0].strip()}"


def install_from_wheel(wheel_dir, package_dir=PACKAGE_DIR):
    """Copies the helper out of the one wheel in wheel_dir into package_dir; returns its
    path. The file is written beside and renamed over the old one, so that a process that
    has the old one loaded keeps a consistent file."""
    wheels = glob.glob(os.path.join(wheel_dir, "*.whl"))
    if len(wheels) != 1:
        raise HelperBuildError(f"the build left {len(wheels)} wheels in {wheel_dir}")
    with zipfile.ZipFile(wheels[0]) as wheel:
        members = [name for name in wheel.namelist()
                   if re.fullmatch(r"sspq_workbench/_sspq\.[^/]+\.(so|pyd)", name)]
        if len(members) != 1:
            raise HelperBuildError(f"the wheel {wheels[0]} holds {len(members)} helpers")
        target = os.path.join(package_dir, os.path.basename(members[0]))
        partial = target + ".partial"
        with wheel.open(members[0]) as source, open(partial, "wb") as out:
            shutil.copyfileobj(source, out)
    os.chmod(partial, 0o755)
    os.replace(partial, target)
    return target


def build(python=None, isolation=True, on_line=print):
    """Builds the helper for `python` (default: the running interpreter) and puts it into
    the package folder; each line of the build's output goes to on_line(line). Returns the
    helper's path; raises HelperBuildError with the reason and what to do."""
    check_checkout()
    python = python or interpreter()
    with tempfile.TemporaryDirectory(prefix="sspq-helper-") as wheel_dir:
        process = subprocess.Popen(build_command(python, wheel_dir, isolation),
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                   text=True, errors="replace", cwd=CHECKOUT_DIR)
        output = []
        for line in process.stdout:
            output.append(line)
            on_line(line.rstrip("\n"))
        code = process.wait()
        if code != 0:
            raise HelperBuildError(failure_message(code, "".join(output)))
        return install_from_wheel(wheel_dir)


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m sspq_workbench.helper_build",
        description="Build SSPQ's compiled helper for this Python with pip and put it into "
                    f"{PACKAGE_DIR}.")
    parser.add_argument("--no-build-isolation", action="store_true",
                        help="use the scikit-build-core and pybind11 installed in this Python "
                             "instead of fetching them from PyPI")
    args = parser.parse_args(argv)
    try:
        path = build(sys.executable, isolation=not args.no_build_isolation)
    except HelperBuildError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"built {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
