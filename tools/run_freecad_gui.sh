#!/usr/bin/env bash
# Runs a Python script in the real FreeCAD GUI under Xvfb, with this checkout installed as a
# user Mod (a symlink, the usual developer install) in a fresh HOME, so that no earlier
# configuration or other add-on takes part. The script should end with os._exit(code).
#
#   tools/run_freecad_gui.sh SCRIPT.py
#   SSPQ_GUI_HOME=DIR   the HOME to use (default: a temporary directory, removed afterwards)
#
# Used by tests/gui; by hand, e.g. for the documentation's screenshots:
#   SSPQ_SCREENSHOT=docs/images/workbench.png tools/run_freecad_gui.sh tests/gui/workbench_session.py
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 SCRIPT.py" >&2; exit 2; }
repo=$(cd "$(dirname "$0")/.." && pwd)
script=$(realpath "$1")

if [ -n "${SSPQ_GUI_HOME:-}" ]; then
  export HOME=$SSPQ_GUI_HOME
else
  export HOME=$(mktemp -d)
  trap 'rm -rf "$HOME"' EXIT   # rm does not follow the Mod symlink into the checkout
fi
# FreeCAD follows the XDG variables when they are set: keep them inside the fresh HOME too.
export XDG_CONFIG_HOME=$HOME/.config XDG_DATA_HOME=$HOME/.local/share XDG_CACHE_HOME=$HOME/.cache
# Qt WebEngine (the start page) refuses to run as root without this.
export QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox

# The user Mod folder depends on the FreeCAD version: ask FreeCAD, before the GUI starts
# and loads the workbenches.
user_dir=$(freecadcmd -c "import FreeCAD; print('SSPQ_USER_DIR=' + FreeCAD.getUserAppDataDir())" \
           | sed -n 's/^SSPQ_USER_DIR=//p')
[ -n "$user_dir" ] || { echo "$0: freecadcmd did not print its user data folder" >&2; exit 1; }
mod_dir="${user_dir%/}/Mod"
mkdir -p "$mod_dir"
ln -sfn "$repo" "$mod_dir/SSPQ"

xvfb-run -a -s "-screen 0 1280x800x24" freecad "$script"
