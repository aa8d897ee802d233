#!/usr/bin/env bash
# Installs the Debian 12 packages SSPQ needs (run as root). Quick and silent when all are
# present already, so `make` can call it on every run.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  ccache                                   # the second interpreter's build reuses the first's
  python3-dev python3-pip                  # the helper's build for /usr/bin/python3 (pybind11 from PyPI)
  freecad                                  # FreeCAD 0.20.2 and its Python (/usr/bin/python3)
  libeigen3-dev                            # dense and sparse linear algebra in the helper
  libopenmesh-dev                          # mesh file I/O (OBJ, PLY, OFF, STL)
  libcgal-dev                              # AABB trees, remeshing (later stages)
  libsuitesparse-dev                       # CHOLMOD sparse Cholesky (later stages)
  libopenblas0-serial                      # BLAS for CHOLMOD's supernodes: about 2x the reference BLAS
  libgtest-dev                             # C++ unit tests (make test only)
  python3-numpy python3-scipy python3-matplotlib python3-pytest python3-venv
  xvfb xauth                               # FreeCAD GUI tests without a display
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "install_deps: missing Debian packages; run as root or install them: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi
