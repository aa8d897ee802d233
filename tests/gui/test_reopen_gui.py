"""A document saved before the package layout change reopens in the real FreeCAD GUI under
Xvfb with its view providers (reopen_session.py holds the checks made inside FreeCAD)."""

from test_workbench_gui import HERE, assert_session_passed, needs_freecad_gui, run_gui_session


@needs_freecad_gui
def test_reopen_session(tmp_path):
    assert_session_passed(*run_gui_session(HERE / "reopen_session.py", tmp_path / "home", {}))
