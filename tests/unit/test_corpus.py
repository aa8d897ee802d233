"""The corpus of realistic shells (samples.corpus, issue 13): coarse, in metres, exact thrust
networks with the supports, openings and spans they state."""

import json

import numpy as np
import pytest

from mesh_checks import (assert_oriented_manifold, boundary_loops, euler_characteristic,
                         face_normals)
from sspq_workbench import check_self_supporting, samples
from sspq_workbench.cli import main as cli_main
from sspq_workbench.mesh.mesh_io import read_mesh
from sspq_workbench.samples.plan_domains import PolarLoop
from sspq_workbench.samples.thrust_network import force_density_matrix, horizontal_equilibrium

# What each shell states: openings, and which vertices are supported: "all" the whole
# boundary, "outer" the outer loop only (the openings are free), "part" part of the outer
# loop (free edges), "corners" the four plan corners only.
STATED = {
    "cross_vault": (0, "corners"), "canopy": (0, "part"), "perforated": (24, "outer"),
    "lattice_holes": (36, "outer"), "four_lobed": (0, "all"), "long_thin": (0, "all"),
    "quad_grid": (0, "all"), "oculus": (1, "outer"), "tripod": (0, "part"),
    "hangar": (0, "part"),
}
# check_self_supporting's interior-point fit stops at a duality gap relative to the whole
# load (thrust_fit.GAP_TOLERANCE), which leaves about 1e-6 of the small loads of free-edge
# vertices unbalanced; the networks themselves balance to round-off (test below).
CHECK_RESOLUTION_FREE_EDGES = 1e-5
EXACT = 1e-8


@pytest.fixture(scope="module")
def corpus():
    return {}


def shell_of(corpus, name):
    if name not in corpus:
        corpus[name] = samples.corpus_shell(name)
    return corpus[name]


def test_the_corpus_covers_what_issue_13_asks(corpus):
    names = samples.corpus_names()
    assert set(names) == set(STATED) and len(names) >= 10
    assert set(samples.corpus_descriptions()) == set(names)
    spans = [shell_of(corpus, name).span for name in names]
    assert min(spans) == pytest.approx(10.0) and max(spans) == pytest.approx(60.0)
    assert max(STATED[name][0] for name in names) >= 20
    with pytest.raises(ValueError, match="valid names: cross_vault"):
        samples.corpus_shell("dome")


@pytest.mark.parametrize("name", sorted(STATED))
def test_corpus_shell_mesh(corpus, name):
    shell = shell_of(corpus, name)
    openings, _ = STATED[name]
    assert 500 <= len(shell.F) <= 5000
    assert_oriented_manifold(shell.F, closed=False)
    assert np.all(face_normals(shell.V, shell.F)[:, 2] > 0)             # normals up
    assert euler_characteristic(shell.V, shell.F) == 1 - openings      # a disk with holes
    assert shell.openings == openings and len(boundary_loops(shell.F)) == 1 + openings
    extent = np.ptp(shell.V, axis=0)
    assert 10.0 - 1e-9 <= shell.span == extent[:2].max() <= 60.0 + 1e-9   # metres
    area = 0.5 * np.linalg.norm(face_normals(shell.V, shell.F), axis=1).sum()
    assert shell.loads.sum() == pytest.approx(shell.areal_weight * area, rel=1e-12)  # N, m^2


@pytest.mark.parametrize("name", sorted(STATED))
def test_corpus_shell_supports(corpus, name):
    shell = shell_of(corpus, name)
    _, kind = STATED[name]
    loops = boundary_loops(shell.F)
    outer = max(loops, key=lambda loop: np.ptp(shell.V[loop, :2], axis=0).max())
    on_boundary = np.zeros(len(shell.V), dtype=bool)
    on_boundary[np.concatenate(loops)] = True
    in_outer = np.zeros(len(shell.V), dtype=bool)
    in_outer[outer] = True
    supported = shell.supported
    assert np.all(shell.V[supported, 2] == 0.0) and np.all(shell.V[~supported, 2] > 0.0)
    if kind == "all":
        assert np.array_equal(supported, on_boundary)
    elif kind == "outer":
        assert np.array_equal(supported, in_outer)
    elif kind == "part":
        assert supported[outer].mean() > 0.3 and not supported[outer].all()
        assert not (supported & ~in_outer).any()
    else:
        assert supported.sum() == 4
        corners = np.abs(shell.V[supported, :2])
        np.testing.assert_allclose(corners, shell.span / 2, rtol=1e-12)


@pytest.mark.parametrize("name", sorted(STATED))
def test_corpus_shell_is_an_exact_thrust_network(corpus, name):
    shell = shell_of(corpus, name)
    assert shell.w.min() >= 0.0
    # Its own force densities balance every unsupported vertex to round-off.
    residual = -(force_density_matrix(shell.edges, shell.w, len(shell.V)) @ shell.V)
    residual[:, 2] += shell.loads
    assert np.abs(residual[~shell.supported]).max() < 1e-9 * shell.loads.min()
    # And the project's check finds it self-supporting with those supports, in metres.
    result = check_self_supporting(shell.V, shell.F, supports=shell.supported, length_unit="m")
    free_edges = STATED[name][1] in ("part", "outer")
    assert result.max_rel_residual < (CHECK_RESOLUTION_FREE_EDGES if free_edges else EXACT)


@pytest.mark.xfail(strict=True, reason="check_self_supporting's fit stops at about 1e-6 on "
                                       "free edges (thrust_fit.GAP_TOLERANCE)")
def test_the_check_resolves_a_free_edge_to_1e_8(corpus):
    shell = shell_of(corpus, "tripod")
    result = check_self_supporting(shell.V, shell.F, supports=shell.supported, length_unit="m")
    assert result.max_rel_residual < EXACT


def test_a_corpus_shell_through_the_cli_in_metres(corpus, tmp_path, capsys):
    """As a user would: `sample` writes the mesh in metres and its supports beside it,
    `check --length-unit m --supports-file` finds it self-supporting."""
    shell = shell_of(corpus, "tripod")
    mesh, report = tmp_path / "tripod.obj", tmp_path / "r.json"
    assert cli_main(["sample", "tripod", "-o", str(mesh)]) == 0
    supports = tmp_path / "tripod.supports.txt"
    assert "in metres" in capsys.readouterr().out
    V, F = read_mesh(str(mesh))
    np.testing.assert_allclose(V, shell.V, rtol=0, atol=1e-12 * shell.span)
    np.testing.assert_array_equal(F, shell.F)
    assert cli_main(["check", str(mesh), "--length-unit", "m", "--supports-file", str(supports),
                     "--json", str(report)]) == 0
    result = json.loads(report.read_text())
    assert result["self_supporting"] and result["max_rel_residual"] < CHECK_RESOLUTION_FREE_EDGES
    assert result["supported_vertices"] == shell.supported.sum()
    assert cli_main(["sample", "tripod", "--faces", "900", "-o", str(mesh)]) == 2


def test_corpus_is_reproducible():
    first, second = samples.corpus_shell("tripod"), samples.corpus_shell("tripod")
    assert np.array_equal(first.V, second.V) and np.array_equal(first.F, second.F)


def test_horizontal_equilibrium_puts_a_free_vertex_at_the_weighted_mean():
    XY = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 2.0], [0.3, 0.7]])
    edges = np.array([[0, 3], [1, 3], [2, 3]])
    w = np.array([1.0, 2.0, 1.0])
    moved = horizontal_equilibrium(XY, edges, w, np.array([True, True, True, False]))
    np.testing.assert_allclose(moved[3], (w[:, None] * XY[:3]).sum(axis=0) / w.sum(),
                               rtol=1e-14)
    np.testing.assert_array_equal(moved[:3], XY[:3])


def test_polar_loop_of_a_circle():
    loop = PolarLoop((1.0, -2.0), lambda t: np.full(np.shape(t), 3.0))
    assert loop.area() == pytest.approx(9.0 * np.pi, rel=1e-12)
    points = loop.sample(0.5)
    np.testing.assert_allclose(np.hypot(points[:, 0] - 1.0, points[:, 1] + 2.0), 3.0)
    assert len(points) == round(6.0 * np.pi / 0.5)
    assert loop.contains(np.array([[1.0, -2.0], [3.9, -2.0], [4.1, -2.0]])).tolist() == \
        [True, True, False]


def test_the_perforated_shell_at_about_300_panels_converts(corpus, tmp_path):
    """At 2.1 m panels three trimmed cells around the 24 openings cross themselves in their
    planes (a corner of an opening lies up to 36 mm beyond a panel's straight edge); before
    boundary_cleanup made them simple, splitting one inverted a triangle and the cut sheets
    stopped on "a joint gap of 0 mm is too large"."""
    from sspq_workbench import convert, write_mesh
    from sspq_workbench.convert import default_panel_size

    shell = shell_of(corpus, "perforated")
    write_mesh(str(tmp_path / "perforated.obj"), shell.V, shell.F)
    V_mm = shell.V * 1000.0
    result = convert(str(tmp_path / "perforated.obj"), tmp_path / "out", units="m", step=False,
                     panel_size=default_panel_size(V_mm, shell.F, 300))
    measures = result.remeshed.measures
    assert measures["crossed_panels_fixed"] >= 1 and measures["crossed_panels_left"] == 0
    assert result.summary["within_tolerance"] == result.summary["panels"]
