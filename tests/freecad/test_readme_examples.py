"""The README's console and command-line examples run as written."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def code_blocks(language):
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def test_console_example(freecad, tmp_path, monkeypatch):
    (example,) = code_blocks("python")
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(example, "README.md", "exec"), namespace)
    assert (tmp_path / "dome.obj").is_file()
    assert len(namespace["k1"]) == len(namespace["shell"].Mesh.Topology[1])
    quads, panels = namespace["quads"], namespace["panels"]
    assert quads.PanelSize.Value == 1200 and len(panels.Shape.Solids) == len(panels.PanelNames)
    # area / h^2 remesh faces, give or take the trimmed ones along the boundary; planar
    # 1.2 m panels cannot follow this vault (up to 270 mm off it), so some of them are split
    # into triangles (two per quad, more for a trimmed polygon).
    expected = namespace["shell"].Mesh.Area / 1200 ** 2
    faces = quads.Quads + quads.OtherFaces
    assert 0.8 * expected < faces < 1.3 * expected
    assert faces < len(panels.PanelNames) < 3 * faces
    assert "split into triangles" in panels.Status
    for folder, name in (("readme_report", "report.json"), ("readme_export", "panels.step")):
        assert (tmp_path / "out" / folder / name).stat().st_size > 0
    freecad.closeDocument(namespace["doc"].Name)


def test_command_line_examples(tmp_path):
    commands = [line for block in code_blocks("sh") for line in block.splitlines()
                if line.startswith("/usr/bin/python3 -m sspq_workbench")]
    assert len(commands) >= 4
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for command in commands:
        result = subprocess.run([sys.executable] + command.split()[1:], cwd=tmp_path,
                                env=env, capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, f"{command}\n{result.stderr}"
        assert "Traceback" not in result.stderr
    assert (tmp_path / "dome_curvature.npz").is_file()
    for run in ("dome", "demo"):
        report = json.loads((tmp_path / "out" / run / "report.json").read_text())
        assert report["panels"] > 0 and report["self_support"]["input"]["self_supporting"]
        # The dome's panels stand as rigid plates (diagonals as bars), exactly up to the
        # solver's tolerance; on their joints alone they do not (docs/self_support.md).
        assert report["self_support"]["panels_as_plates"]["max_rel_residual"] < 1e-6
        assert not report["self_support"]["panels"]["self_supporting"]
    assert (tmp_path / "dome_panels" / "cutsheets.svg").is_file()


def test_command_line_error_is_one_line(tmp_path):
    result = subprocess.run([sys.executable, "-m", "sspq_workbench", "curvature",
                             "missing.obj", "-o", "k.npz"], cwd=tmp_path,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == ["error: cannot open 'missing.obj' for reading"]
