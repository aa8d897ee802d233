"""The panel object's colours by deviation in the real FreeCAD GUI under Xvfb
(panel_colors_session.py holds the checks made inside FreeCAD)."""

from test_workbench_gui import HERE, assert_session_passed, needs_freecad_gui, run_gui_session


@needs_freecad_gui
def test_panels_are_coloured_by_deviation(tmp_path):
    assert_session_passed(*run_gui_session(HERE / "panel_colors_session.py", tmp_path / "home",
                                           {}))
