"""The pipeline commands (PQ remesh, Build panels, Planarity report, Export) in the real
FreeCAD GUI under Xvfb (pipeline_session.py holds the checks made inside FreeCAD)."""

from test_workbench_gui import HERE, assert_session_passed, needs_freecad_gui, run_gui_session


@needs_freecad_gui
def test_pipeline_session(tmp_path):
    assert_session_passed(*run_gui_session(HERE / "pipeline_session.py", tmp_path / "home", {}))
