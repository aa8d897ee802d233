#!/usr/bin/env bash
# The unit suite under the second supported interpreter: a Python 3.13 (else 3.12) virtual
# environment with NumPy >= 2 from PyPI, and SSPQ installed into it by pip (`pip install .`,
# which builds the helper for that interpreter). Run by `make test`; when no such Python is
# found (pyenv's, or python3.13/python3.12 on PATH; SSPQ_VENV_PYTHON chooses one), it says so
# and exits 0.
#
# Idempotent: the environment is made once (again when the requirements below change) in
# build/venv-pyX.Y; SSPQ is reinstalled only when a file of the package, the helper's
# sources or pyproject.toml changed, and then the helper's build folder
# (build/skbuild-<wheel tag>) and ccache (which `make build` fills) compile only what changed.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
REQUIREMENTS=("numpy>=2" scipy matplotlib pytest "scikit-build-core>=0.10" "pybind11>=2.12")

find_python() {
  if [ -n "${SSPQ_VENV_PYTHON:-}" ]; then echo "$SSPQ_VENV_PYTHON"; return; fi
  local version candidate
  for version in 3.13 3.12; do
    for candidate in $(ls -d "$HOME"/.pyenv/versions/"$version".*/bin/python3 2>/dev/null | sort -V -r) \
                     $(command -v "python$version" || true); do
      [ -x "$candidate" ] && { echo "$candidate"; return; }
    done
  done
}

python=$(find_python)
if [ -z "$python" ]; then
  echo "test_venv: SKIPPED: no Python 3.13 or 3.12 found (pyenv or PATH; or set SSPQ_VENV_PYTHON)," \
       "so the NumPy 2 suite did not run"
  exit 0
fi
version=$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
venv=build/venv-py$version

wanted="$version ${REQUIREMENTS[*]}"
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/requirements" 2>/dev/null)" != "$wanted" ]; then
  echo "test_venv: making $venv from $python"
  rm -rf "$venv"
  "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${REQUIREMENTS[@]}"
  echo "$wanted" > "$venv/requirements"
fi

# What the installed copy was built from: the package, the helper and the build's settings.
sources=$( (git ls-files -z --cached --others --exclude-standard -- sspq_workbench cpp_helper \
              resources pyproject.toml 2>/dev/null || true) | xargs -0 -r sha1sum | sha1sum)
if [ "$(cat "$venv/installed" 2>/dev/null)" != "$sources" ]; then
  echo "test_venv: pip install . into $venv (the helper for Python $version)"
  # The helper's library compiles with the same command lines as in `make build` (absolute
  # source paths, object paths relative to each build folder, CMake's default compiler c++
  # rather than the g++ that scikit-build-core takes from the interpreter's sysconfig), so
  # ccache hands those objects on.
  launcher=()
  if command -v ccache > /dev/null; then
    launcher=(-C cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CXX=${CXX:-c++}
  fi
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-build-isolation \
      --no-deps --force-reinstall "${launcher[@]}" . > "$venv/install.log" 2>&1 \
      || { cat "$venv/install.log"; exit 1; }
  echo "$sources" > "$venv/installed"
fi

# From tests/, so that the installed package is imported, not the checkout's.
cd tests
"../$venv/bin/python" - <<'EOF'
import numpy
from sspq_workbench._native import helper
print(f"test_venv: Python {helper.build_info['python']}, NumPy {numpy.__version__}, helper "
      f"built with pybind11 {helper.build_info['pybind11']}: {helper.__file__}")
EOF
exec "../$venv/bin/python" -m pytest -q -p no:cacheprovider unit
