"""The panel object's colours by deviation in the real FreeCAD GUI under Xvfb
(panel_colors_session.py holds the checks made inside FreeCAD)."""

import shutil

import pytest

from test_workbench_gui import HERE, run_gui_session


@pytest.mark.skipif(not (shutil.which("freecad") and shutil.which("freecadcmd")
                         and shutil.which("xvfb-run")),
                    reason="needs FreeCAD's GUI (freecad, freecadcmd) and xvfb-run")
def test_panels_are_coloured_by_deviation(tmp_path):
    code, output = run_gui_session(HERE / "panel_colors_session.py", tmp_path / "home", {})
    assert "SSPQ-RESULT: 0 failed" in output, output
    assert code == 0, output
    assert "SSPQ-CHECK FAILED" not in output, output
