"""The workbench in the real FreeCAD GUI under Xvfb, installed as a user Mod (a symlink to
this checkout) in a fresh HOME: listed, activated, and its commands run end to end
(workbench_session.py holds the checks made inside FreeCAD)."""

import os
import pathlib
import shutil
import signal
import subprocess

import pytest

HERE = pathlib.Path(__file__).resolve().parent
RUNNER = HERE.parents[1] / "tools" / "run_freecad_gui.sh"
SESSION_TIMEOUT_S = 120


def run_gui_session(script, home, env_extra, timeout=SESSION_TIMEOUT_S):
    """Run `script` in FreeCAD's GUI; returns (exit code, stdout and stderr together).
    The session runs in its own process group, so that a hung FreeCAD and its Xvfb are
    both ended at the timeout."""
    env = dict(os.environ, SSPQ_GUI_HOME=str(home), **env_extra)
    process = subprocess.Popen(["bash", str(RUNNER), str(script)], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               start_new_session=True)
    try:
        output, _ = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        pytest.fail(f"the FreeCAD session did not end within {timeout} s:\n{output}")
    return process.returncode, output


needs_freecad_gui = pytest.mark.skipif(
    not (shutil.which("freecad") and shutil.which("freecadcmd") and shutil.which("xvfb-run")),
    reason="needs FreeCAD's GUI (freecad, freecadcmd) and xvfb-run")


def assert_session_passed(code, output):
    """Every check of the session passed, and FreeCAD printed no trace-back."""
    assert "SSPQ-RESULT: 0 failed" in output, output
    assert code == 0, output
    assert "Traceback" not in output, output
    # How FreeCAD reports an exception in an InitGui.py: no traceback, this line.
    assert "During initialization the error" not in output, output
    assert "SSPQ-CHECK FAILED" not in output, output


@needs_freecad_gui
def test_workbench_session(tmp_path):
    screenshot = tmp_path / "workbench.png"
    code, output = run_gui_session(HERE / "workbench_session.py", tmp_path / "home",
                                   {"SSPQ_SCREENSHOT": str(screenshot)})
    assert_session_passed(code, output)
    assert screenshot.stat().st_size > 10_000


@needs_freecad_gui
def test_workbench_without_helper(tmp_path):
    # The session runs pip and CMake (a configure that fails): up to a few minutes.
    code, output = run_gui_session(HERE / "no_helper_session.py", tmp_path / "home", {},
                                   timeout=420)
    assert_session_passed(code, output)
