#!/usr/bin/env bash
# Creates bench/.venv, the virtual environment used ONLY by the benchmarks' peer scripts
# (bench/peers/*.py), with libigl from PyPI. The project itself never imports from it: its
# Python is Debian's /usr/bin/python3 (numpy 1.24), which refuses pip installs (PEP 668).
#
# Idempotent: a no-op (one quick import check) when the venv exists with the pinned versions.
#   bash bench/setup_venv.sh            # create or repair
#   bash bench/setup_venv.sh --force    # delete and recreate
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"

# Pinned: the versions the numbers in docs/benchmarks/curvature.md were measured with.
# (scipy is a dependency of libigl's wheel.)
pins=(libigl==2.6.3 numpy==2.4.6 scipy==1.17.1)

if [ "${1:-}" = "--force" ]; then
  rm -rf "$venv"
fi

check() {
  "$venv/bin/python" - "${pins[@]}" <<'EOF' 2>/dev/null
import sys
from importlib.metadata import version
for pin in sys.argv[1:]:
    name, want = pin.split("==")
    if version(name) != want:
        sys.exit(1)
import igl  # noqa: F401  (the wheel's binary loads)
EOF
}

if [ -x "$venv/bin/python" ] && check; then
  echo "setup_venv: $venv is up to date (${pins[*]})"
  exit 0
fi

if [ ! -x "$venv/bin/python" ]; then
  rm -rf "$venv"
  # Debian's python3 if its venv module works (package python3-venv), else the first python3
  # on PATH (e.g. a pyenv one). The venv only has to run the peer scripts.
  if /usr/bin/python3 -m venv "$venv" >/dev/null 2>&1 && [ -x "$venv/bin/pip" ]; then
    echo "setup_venv: created $venv with /usr/bin/python3"
  else
    rm -rf "$venv"
    py="$(command -v python3 || true)"
    if [ -z "$py" ] || [ "$py" = /usr/bin/python3 ]; then
      echo "setup_venv: /usr/bin/python3 -m venv failed and no other python3 is on PATH;" \
           "install python3-venv (apt-get install python3-venv)" >&2
      exit 1
    fi
    "$py" -m venv "$venv"
    echo "setup_venv: created $venv with $py"
  fi
fi

"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${pins[@]}"
if ! check; then
  echo "setup_venv: installed, but the pinned versions do not import; try --force" >&2
  exit 1
fi
echo "setup_venv: $venv ready (${pins[*]})"
