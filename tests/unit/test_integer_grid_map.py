"""The integer-grid map's energy: direction rows weighted apart from the spacing rows, and
the relaxed map scaled to the panel size (integer_grid_map module docstring); its dense part
sized before it is formed, and its flip repair well conditioned (issue 14, item 4)."""

import math
import sys
import warnings

import numpy as np
import pytest
import scipy.linalg

import sspq_workbench as sspq
from sspq_workbench.errors import ResourceLimitError
from sspq_workbench.remesh.integer_grid_map import DIRECTION_WEIGHT, schur_size
from sspq_workbench.mesh.polygon_mesh import PolygonMesh

igm = sys.modules["sspq_workbench.remesh.integer_grid_map"]


def shell_area(V, F):
    return PolygonMesh.from_faces(V, F).areas().sum()


@pytest.fixture(scope="module")
def dome():
    V, F = sspq.sample("dome", faces=8000)
    return V, F, math.sqrt(shell_area(V, F) / 600)


def remesh_with_weight(V, F, h, weight):
    result = sspq.remesh(V, F, panel_size=h, direction_weight=weight)
    assert result.measures["direction_weight"] == weight  # no fallback to plain MIQ
    return result


def test_direction_weight_makes_the_panels_flatter_than_plain_miq(dome):
    V, F, h = dome
    plain = remesh_with_weight(V, F, h, 1.0).measures
    weighted = remesh_with_weight(V, F, h, DIRECTION_WEIGHT).measures
    # Measured: gamma 68e-5 (plain) against 17.6e-5 (weighted) on this dome.
    assert weighted["gamma"] < 0.5 * plain["gamma"]
    assert weighted["flipped_faces"] == 0


@pytest.mark.parametrize("weight", [1.0, DIRECTION_WEIGHT])
def test_panel_count_follows_the_panel_size(dome, weight):
    V, F, h = dome
    m = remesh_with_weight(V, F, h, weight).measures
    # area / h^2 = 600 panels. Measured 588 (plain) and 564 (weighted); without the scaling
    # of the relaxed map the spacing drifted: 20% too few panels on the 20k-face dome.
    assert 540 < m["quads"] + m["other_faces"] < 630


def test_the_map_reports_every_solve_and_can_be_cancelled_between_them():
    from sspq_workbench.errors import Cancelled
    from sspq_workbench.progress import CallbackProgress

    V, F = sspq.sample("lshape", faces=8000)
    h = math.sqrt(shell_area(V, F) / 600)
    seen = []
    progress = CallbackProgress(report=lambda stage, fraction: seen.append((stage, fraction)))
    result = sspq.remesh(V, F, panel_size=h, progress=progress)
    solves = [f for stage, f in seen if stage == "parameterisation"]
    # the stage's start, then one report per solve: the first and each repair round
    assert len(solves) >= 2 + (result.measures["flipped_faces_initial"] > 0)
    assert solves == sorted(solves)

    calls = []

    def cancel_at_first_solve(stage, fraction):
        calls.append(stage)
        return not (stage == "parameterisation" and calls.count(stage) == 2)

    with pytest.raises(Cancelled, match="during parameterisation"):
        sspq.remesh(V, F, panel_size=h, progress=CallbackProgress(report=cancel_at_first_solve))


def coarse_holes():
    """The holes sample at 1000 faces and 1667 mm panels (72 panels, 35 of them quads): 26
    integer variables, and folds that the repair stiffens for all its rounds."""
    V, F = sspq.sample("holes", faces=1000)
    return V, F, 1667.0


def test_the_dense_schur_complement_is_sized_before_it_is_formed(monkeypatch):
    V, F, h = coarse_holes()
    sizes, formed = [], []
    check, rounding = igm._check_schur_size, igm._greedy_rounding
    monkeypatch.setattr(igm, "_check_schur_size", lambda n, e: sizes.append((n, e)) or check(n, e))
    monkeypatch.setattr(igm, "_greedy_rounding", lambda S, r: formed.append(S.nbytes) or
                        rounding(S, r))
    result = sspq.remesh(V, F, panel_size=h)
    n, entries = sizes[0]
    assert n == result.measures["integer_variables"] == 26
    size, flops = schur_size(n, entries)
    # the estimate is the matrix greedy rounding gets: 26 x 26 doubles
    assert set(formed) == {size} == {8 * 26 * 26}
    # measured: 11,829 factor entries, so 26^2 27^2 / 12 + 4 * 26 * 11,829 = 1.27e6
    assert 1e5 < flops < 1e7 < igm.MAX_SCHUR_FLOPS
    monkeypatch.setattr(igm, "_greedy_rounding", rounding)

    def never(*args, **kwargs):
        raise AssertionError("the Schur complement was formed and solved")

    monkeypatch.setattr(scipy.linalg, "solve", never)
    for limit, value in (("MAX_SCHUR_FLOPS", flops / 2), ("MAX_SCHUR_BYTES", size - 1)):
        with monkeypatch.context() as limited:
            limited.setattr(igm, limit, value)
            with pytest.raises(ResourceLimitError, match="26 integer variables") as error:
                sspq.remesh(V, F, panel_size=h)
        assert "give a smoother mesh" in str(error.value)
        assert f"{size / 1e9:.3g} GB and up to {flops:.3g} operations" in str(error.value)


def test_the_flip_repair_keeps_the_integer_system_well_conditioned(monkeypatch):
    # The repair multiplied the weight of the faces that fold again by 10 in each of its 20
    # rounds: at 1e15 and more the Schur complement was numerically singular (rcond 7e-17,
    # computed eigenvalues down to -6e4 where it is positive definite; scipy warned) and the
    # later rounds were noise (up to 354 folded triangles where the first round had 42).
    V, F, h = coarse_holes()
    conditions = []
    rounding = igm._greedy_rounding

    def measured(S, r):
        eigenvalues = np.linalg.eigvalsh(S)
        conditions.append(eigenvalues[-1] / eigenvalues[0])
        return rounding(S, r)

    monkeypatch.setattr(igm, "_greedy_rounding", measured)
    with warnings.catch_warnings():
        warnings.simplefilter("error", scipy.linalg.LinAlgWarning)
        result = sspq.remesh(V, F, panel_size=h)
    assert len(conditions) > 10      # measured 42: every round of both energies ran
    # the largest weight is MAX_STIFFENING = 1e6: measured condition 9.5e7 at most
    assert 0 < min(conditions) and max(conditions) < 1e9
    m = result.measures
    assert m["quads"] > 0 and m["flipped_faces"] < m["flipped_faces_initial"]
