"""The main job on the bundled dome without the STEP file, as a Python without FreeCAD (a
virtual environment with NumPy 2, tools/test_venv.sh) runs it: every other file is written
and every panel is within the tolerance."""

import json

from sspq_workbench.cli import main


def test_convert_of_the_bundled_dome_without_step(tmp_path, capsys):
    assert main(["convert", "-o", str(tmp_path), "--panel-size", "1500", "--no-step"]) == 0
    assert "panels of about 1500 mm" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "cutsheets.dxf", "cutsheets.svg", "joints.csv", "nodes.csv", "quads.obj", "report.csv",
        "report.html", "report.json"]
    summary = json.loads((tmp_path / "report.json").read_text())
    # 61 measured: about 44 (area / 1500^2) and the trimmed panels along the boundary
    assert 30 <= summary["panels"] <= 120 and summary["within_tolerance"] == summary["panels"]
