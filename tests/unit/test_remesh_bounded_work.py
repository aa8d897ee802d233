"""Bounded work in the remesh (issue 14, item 4): CGAL's isotropic remeshing of the input is
sized before it starts and refused beyond its limit, runs a fixed number of iterations, and
reports progress (and can be cancelled) after each. The issue's reproducers (an 800-face dome
with one vertex moved by 1e6, the dome scaled by (1e6, 1, 1), a 40 x 40 sliver grid, a
10,000-triangle fan, the dome at 100 mm panels) each finish, refuse or stop when cancelled
within seconds."""

import sys

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench._native import helper
from sspq_workbench.convert import default_panel_size
from sspq_workbench.errors import Cancelled, ParameterisationError, ResourceLimitError
from sspq_workbench.progress import CallbackProgress
from sspq_workbench.remesh.remesh import MAX_SPLIT_FACES, remesh


def dome():
    return sspq.sample("dome", faces=800)    # 760 triangles, 10 m across


def dome_with_a_spike():
    V, F = dome()
    V = V.copy()
    V[np.argmin(np.linalg.norm(V[:, :2], axis=1)), 2] += 1e6   # the crown 1 km up
    return V, F


def sliver_grid(n=40, length=10000.0, width=100.0):
    """n x n cells of length / n by width / n (100:1), each cut into two triangles."""
    x, y = np.meshgrid(np.linspace(0, length, n + 1), np.linspace(0, width, n + 1))
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    F = np.concatenate([np.column_stack([a, a + 1, a + n + 2]),
                        np.column_stack([a, a + n + 2, a + n + 1])])
    return V, F


def fan(k=10000, radius=5000.0, rise=1000.0):
    """k triangles around one apex: a cone of valence k."""
    t = 2 * np.pi * np.arange(k) / k
    V = np.vstack([[0.0, 0.0, rise], np.column_stack([radius * np.cos(t), radius * np.sin(t),
                                                      np.zeros(k)])])
    i = np.arange(k)
    return V, np.column_stack([np.zeros(k, dtype=np.int64), 1 + i, 1 + (i + 1) % k])


def cancel_on_the_remeshes_first_report():
    """A Progress that cancels at the first report from inside the isotropic remesh (the
    second one of the refine stage: the first is the stage's start); the shows counted."""
    shown = []

    def report(stage, fraction):
        shown.append(stage)
        return shown.count("refine") < 2

    return CallbackProgress(report), shown


def test_the_size_is_estimated_before_the_remesh():
    V, F = dome()
    size = helper.isotropic_remesh_size(V, F, 120.0)
    _, F1, _ = helper.isotropic_remesh(V, F, 120.0)
    # 760 triangles of about 500 mm to 120 mm edges: 15,600 expected, 15,900 made (measured).
    assert 0.85 * len(F1) < size["faces"] < 1.15 * len(F1)
    assert size["peak_faces"] < size["faces"]   # no needles: the first split is the smaller
    with pytest.raises(ValueError, match="target edge length"):
        helper.isotropic_remesh_size(V, F, 0.0)


def test_progress_after_each_iteration_and_a_cancel_between_two():
    V, F = dome()
    shares = []
    helper.isotropic_remesh(V, F, 400.0, iterations=5, progress=lambda s: shares.append(s),
                            progress_interval=0.0)
    # the call's start, after the boundary split, after each iteration, the end
    np.testing.assert_allclose(shares, [0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1])
    shares.clear()
    with pytest.raises(Cancelled):
        helper.isotropic_remesh(V, F, 400.0, iterations=5, progress_interval=0.0,
                                progress=lambda s: shares.append(s) or s < 0.4)
    np.testing.assert_allclose(shares, [0, 0, 0.2, 0.4])


def test_the_stretched_dome_is_refused_before_the_remesh():
    # Scaled by (1e6, 1, 1): at the default panel size its triangles are needles 2e7 mm long
    # and 60 mm wide; CGAL would split their long edges into about 6e7 triangles before
    # collapsing them (the issue: over 5 minutes and 11 GB). The estimate refuses it.
    V, F = dome()
    V = V * [1e6, 1.0, 1.0]
    h = default_panel_size(V, F)
    with pytest.raises(ResourceLimitError, match="would first split the input's long edges "
                       r"into about 6.[34]\d*e[+]07 faces") as error:
        remesh(V, F, panel_size=h)
    assert f"{MAX_SPLIT_FACES}" in str(error.value) and "panel size" in str(error.value)
    # at a panel size that would make 2e7 panels it is refused even earlier
    with pytest.raises(ParameterisationError, match="panels"):
        remesh(V, F, panel_size=2000.0)


def test_a_panel_size_that_would_need_millions_of_triangles_is_refused_at_once():
    V, F = sspq.sample("dome", faces=300)  # coarse: it would be remeshed to panel_size / 3
    with pytest.raises(ResourceLimitError, match="too small for this input"):
        remesh(V, F, panel_size=10.0)  # 10 m dome, 10 mm panels: ~20 million triangles


def test_the_dome_with_a_spike_is_remeshed_within_the_limits_and_can_be_cancelled():
    # Remeshed as a coarse input (mean edge 1359 mm against 1793 mm panels): 18,700 faces
    # expected, 276,000 after the first split, within both limits; but CGAL takes about
    # 1 ms per face on its needles (15 s of CPU, AMD EPYC), so the remesh must be cancellable.
    V, F = dome_with_a_spike()
    progress, shown = cancel_on_the_remeshes_first_report()
    with pytest.raises(Cancelled, match="during refine"):
        remesh(V, F, panel_size=default_panel_size(V, F), progress=progress)
    assert shown.count("refine") == 2 and "field" not in shown


def test_the_fan_is_refused_before_the_remesh():
    # 10,000 triangles around one vertex, refined twice by Loop: its 40,000 spokes would be
    # split into 1.9 million faces first (the issue: a hang; 40 to 110 s of CPU in CGAL here).
    V, F = fan()
    with pytest.raises(ResourceLimitError,
                       match=r"long edges into about 1.[89]\d*e[+]06 faces"):
        remesh(V, F, panel_size=default_panel_size(V, F))


def test_the_sliver_grid_is_remeshed():
    V, F = sliver_grid()
    result = remesh(V, F, panel_size=2000.0)
    m = result.measures
    assert m["input_remeshed"] and "of the triangles have an angle below" in \
        m["input_remesh_reason"]
    # a 10 m x 0.1 m strip at 2 m panels: one row of five panels, trimmed to the strip
    assert 4 <= m["quads"] + m["other_faces"] <= 12
    assert abs(m["area_ratio"] - 1.0) < 0.02


def test_the_dome_at_100_mm_panels_can_be_cancelled():
    # About 8600 panels on the 10 m dome: a legitimate job (82 s and 1.1 GB in the issue,
    # over 120 s on a loaded machine here), not refused; it reports progress and stops when
    # asked.
    V, F = dome()
    shown = []
    progress = CallbackProgress(lambda stage, fraction: shown.append(stage) or
                                stage != "field")
    with pytest.raises(Cancelled, match="during field"):
        remesh(V, F, panel_size=100.0, progress=progress)
    assert shown[0] == "refine" and shown[-1] == "field" and 0 < progress.fraction < 0.5


def flat_grid(n):
    """An n x n grid of 10 mm x 10 mm cells as 2 n^2 triangles (built in milliseconds)."""
    x, y = np.meshgrid(np.arange(n + 1) * 10.0, np.arange(n + 1) * 10.0)
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    return V, np.concatenate([np.column_stack([a, a + 1, a + n + 2]),
                              np.column_stack([a, a + n + 2, a + n + 1])])


def test_convert_refuses_a_shell_finer_than_its_limit_before_the_remesh(tmp_path, monkeypatch):
    # The 1e6-face dome would run for over 20 minutes and 4 GB; a cheap stand-in
    # with more triangles than the limit is refused in the read stage, and nothing written.
    convert_module = sys.modules["sspq_workbench.convert"]
    n = int(np.ceil(np.sqrt(convert_module.MAX_INPUT_FACES / 2))) + 1
    V, F = flat_grid(n)
    assert len(F) > convert_module.MAX_INPUT_FACES
    class Remeshed(Exception):
        pass

    def remesh_stand_in(*args, **kwargs):
        raise Remeshed

    monkeypatch.setattr(convert_module, "remesh", remesh_stand_in)
    stages = []
    progress = CallbackProgress(lambda stage, fraction: stages.append(stage))
    out = tmp_path / "out"
    with pytest.raises(ResourceLimitError, match=r"more than convert's limit of 300,000") as e:
        sspq.convert((V, F), out, panel_size=500.0, step=False, progress=progress)
    assert f"{len(F):,} triangles" in str(e.value) and "166.7 mm" in str(e.value)
    assert "remesh" not in stages and not out.exists()
    # one triangle fewer than the limit goes on to the remesh (in order: beside it, the
    # check of 300,000 triangles would run on and convert wait for it)
    with pytest.raises(Remeshed):
        sspq.convert((V, F[:convert_module.MAX_INPUT_FACES]), out, panel_size=500.0,
                     step=False, overlap=False)


def test_an_invalid_mesh_made_by_the_remesh_names_no_face_of_its_own(monkeypatch):
    # The user's ids only: a bad triangle of the remeshed input is not one of the user's.
    remeshed = helper.isotropic_remesh

    def remesh_with_a_bad_triangle(*args, **kwargs):
        V1, F1, origin = remeshed(*args, **kwargs)
        F1 = F1.copy()
        F1[7, 2] = F1[7, 1]
        return V1, F1, origin

    monkeypatch.setattr(helper, "isotropic_remesh", remesh_with_a_bad_triangle)
    V, F = sliver_grid()
    with pytest.raises(ParameterisationError, match="the input remeshed to edges of 200 has "
                       "a degenerate or non-manifold triangle") as error:
        remesh(V, F, panel_size=2000.0)
    assert "face 7" not in str(error.value) and "vertex" not in str(error.value)
