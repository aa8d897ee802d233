"""Remeshing into quad panels: cut graph, integer-grid map, quad extraction, measures, CLI."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench._native import helper
from sspq_workbench.remesh.boundary_cleanup import panel_width
from sspq_workbench.remesh.cut_graph import cut_graph, frame_matching
from sspq_workbench.errors import InvalidMeshError, ParameterisationError
from sspq_workbench.remesh.integer_grid_map import DIRECTION_WEIGHT
from sspq_workbench.remesh.remesh import MAX_FOLDED_SHARE, quad_mesh_report, remesh

SHELLS = ("dome", "square", "rect", "lshape", "holes", "anisotropic")


def flat_square(cells=20, side=10.0):
    x, y = np.meshgrid(np.linspace(0, side, cells + 1), np.linspace(0, side, cells + 1))
    V = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    F = []
    for j in range(cells):
        for i in range(cells):
            a = j * (cells + 1) + i
            F += [[a, a + 1, a + cells + 2], [a, a + cells + 2, a + cells + 1]]
    return V, np.array(F, dtype=np.int32)


def constant_directions(F, u):
    u = np.tile(np.asarray(u, dtype=float), (len(F), 1))
    return u, np.cross([0.0, 0.0, 1.0], u)


def panel_size_for(V, F, panels):
    return math.sqrt(sspq.PolygonMesh.from_faces(V, F).areas().sum() / panels)


@pytest.mark.parametrize("h, n", [(1.0, 10), (2.5, 4), (0.5, 20)])
def test_flat_square_with_constant_field_is_the_exact_grid(h, n):
    V, F = flat_square(cells=40)  # fine enough for h = 0.5 not to be remeshed
    result = remesh(V, F, panel_size=h, directions=constant_directions(F, [1.0, 0.0, 0.0]))
    quads = result.quads
    assert quads.face_count == n * n
    assert np.all(quads.corner_counts() == 4)
    assert len(quads.V) == (n + 1) ** 2
    assert np.allclose(quads.V[:, :2] / h, np.round(quads.V[:, :2] / h), atol=1e-9)
    for face in quads.faces():
        P = quads.V[face]
        edges = np.linalg.norm(P - np.roll(P, -1, axis=0), axis=1)
        assert np.allclose(edges, h, atol=1e-9)
        # counter-clockwise about +z, like the input
        assert np.cross(P[1] - P[0], P[2] - P[0])[2] > 0
    assert result.measures["gamma"] == pytest.approx(0.0, abs=1e-12)
    assert result.measures["phi"] == pytest.approx(0.0, abs=1e-9)


def test_flat_square_trims_the_last_column_and_row():
    V, F = flat_square()
    result = remesh(V, F, panel_size=1.3, directions=constant_directions(F, [1.0, 0.0, 0.0]))
    assert result.quads.face_count == 64            # ceil(10 / 1.3) ** 2
    assert result.measures["area_ratio"] == pytest.approx(1.0, abs=1e-12)
    assert result.measures["max_distance"] < 1e-12


def test_cylinder_quads_follow_the_rulings_and_are_planar():
    V, F = sspq.sample("cylinder", faces=8000, pattern="consistent")
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    u = np.tile([0.0, 0.0, 1.0], (len(F), 1))
    result = remesh(V, F, panel_size=0.2, directions=(u, np.cross(n, u)))
    m = result.measures
    assert m["other_faces"] == 0 and m["quads"] > 500
    assert m["gamma"] < 1e-12
    assert m["max_planarity_deviation_ratio"] < 1e-12
    # every quad has two edges along rulings (constant angle about the axis)
    quads = result.quads
    theta = np.arctan2(quads.V[:, 1], quads.V[:, 0])
    for face in quads.faces()[:100]:
        t = theta[face]
        same = np.isclose(np.cos(t - np.roll(t, -1)), 1.0, atol=1e-12)
        assert same.sum() == 2


def test_gamma_interior_leaves_out_the_quads_on_the_boundary():
    # A 3 x 3 grid of unit quads, its vertex (1, 1) raised by t: the four quads around it
    # are twisted alike, only the centre one has no corner on the boundary. Eq. 9 for one
    # of them: V = t / 6, A = |(1, 1, -t) x (-1, 1, 0)| / 2 = sqrt(2 t^2 + 4) / 2.
    t = 0.1
    V = np.array([(x, y, 0.0) for y in range(4) for x in range(4)])
    V[5, 2] = t
    cells = [[4 * y + x, 4 * y + x + 1, 4 * y + x + 5, 4 * y + x + 4]
             for y in range(3) for x in range(3)]
    one = (t / 6) / (math.sqrt(2 * t ** 2 + 4) / 2) ** 1.5
    flat_V, flat_F = V.copy(), np.array([[a, b, c] for a, b, c, d in cells] +
                                        [[a, c, d] for a, b, c, d in cells])
    flat_V[5, 2] = 0.0
    m = quad_mesh_report(sspq.PolygonMesh.from_faces(V, cells), flat_V, flat_F)
    assert m["interior_quads"] == 1 and m["quads"] == 9
    assert m["gamma_interior"] == pytest.approx(one, rel=1e-12)
    assert m["gamma"] == pytest.approx(4 * one / 9, rel=1e-12)


def test_gamma_interior_of_interior_quads_that_share_only_a_vertex():
    """Issue 13: the interior quads of a valid panel mesh need not form a manifold mesh
    (here two of them meet only at the vertex (3, 3), its other two quads touching holes);
    gamma_interior is still their mean, not an error about an internal vertex."""
    n = 6
    index = {(x, y): (n + 1) * y + x for y in range(n + 1) for x in range(n + 1)}
    V = np.array([(x, y, 0.05 * x * y * (x - y)) for y in range(n + 1) for x in range(n + 1)],
                 dtype=float)
    holes = {(1, 4), (4, 1)}
    cells = [[index[x, y], index[x + 1, y], index[x + 1, y + 1], index[x, y + 1]]
             for y in range(n) for x in range(n) if (x, y) not in holes]
    quads = sspq.PolygonMesh.from_faces(V, cells)
    F = np.array([[a, b, c] for a, b, c, d in cells] + [[a, c, d] for a, b, c, d in cells])
    m = quad_mesh_report(quads, V, F)
    _, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    interior = [c for c in cells if not on_boundary[c].any()]
    assert [index[2, 2], index[3, 2], index[3, 3], index[2, 3]] in interior
    assert [index[3, 3], index[4, 3], index[4, 4], index[3, 4]] in interior
    assert [index[2, 3], index[3, 3], index[3, 4], index[2, 4]] not in interior
    each = [helper.quad_mesh_measures(V[c], np.array([0, 4]), np.arange(4))["gamma"]
            for c in interior]
    assert m["interior_quads"] == len(interior)
    assert m["gamma_interior"] == pytest.approx(np.mean(each), rel=1e-12)


def test_frame_matching_agrees_with_the_field():
    V, F = sspq.sample("lshape", faces=4000)
    field = sspq.conjugate_field(V, F)
    across = helper.validate_mesh(V, F)["face_across"]
    assert np.array_equal(frame_matching(V, F, across, field.u), field.matching)


def _manifold_and_trimmed(result, V, F):
    quads = result.quads
    ring_start, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    # A trimmed panel touches the boundary; elsewhere only a triangle left folded by the map
    # makes a panel that is not a quad: at most the two beside the grid edge it spoils (the
    # holes sample at 600 panels: one fold, two pentagons sharing an edge).
    interior_other = sum(len(face) != 4 and not on_boundary[face].any()
                         for face in quads.faces())
    assert interior_other <= 2 * result.measures["flipped_faces"]
    assert len(np.unique(quads.V.round(9), axis=0)) == len(quads.V)  # no duplicate vertices
    # every interior edge is shared by two faces, every boundary edge is on the boundary
    count = {}
    for face in quads.faces():
        for a, b in zip(face, face[1:] + face[:1]):
            count[(min(a, b), max(a, b))] = count.get((min(a, b), max(a, b)), 0) + 1
    assert max(count.values()) <= 2
    for (a, b), c in count.items():
        if c == 1:
            assert on_boundary[a] and on_boundary[b]


@pytest.mark.parametrize("name", SHELLS)
def test_sample_shells(name):
    V, F = sspq.sample(name, faces=8000)
    h = panel_size_for(V, F, 600)
    results = {mode: remesh(V, F, panel_size=h, field=mode) for mode in ("conjugate", "principal")}
    for result in results.values():
        m = result.measures
        _manifold_and_trimmed(result, V, F)
        assert abs(m["area_ratio"] - 1.0) < 0.02
        # Folds left: at most the remesh's share (MAX_FOLDED_SHARE). Which of the shells keep
        # a few is a matter of the mesh's order: over 10 reorderings of the holes shell the
        # code before the canonical copy left 0 to 4 (docs/benchmarks/stability.md); the
        # canonical order leaves 1 with the conjugate field, 0 with the principal one.
        assert m["flipped_faces"] <= MAX_FOLDED_SHARE * m["map_faces"]
        assert m["max_distance"] < 1e-6 * h
        assert 400 < m["quads"] < 800
        assert m["quads"] > 2 * m["other_faces"]
    # Both with the weighted energy (docs/benchmarks/remesh.md): on these shells the
    # conjugate field is within a degree of the principal one, so gamma differs by about 1%.
    assert results["conjugate"].measures["gamma"] < 1.05 * results["principal"].measures["gamma"]


def test_conjugate_beats_the_papers_miq_baseline():
    # The paper's Table 2: MIQ (principal field, plain energy) against its method. Measured on
    # this shell: gamma 377e-5 against 123e-5, ratio 3.05; with the weighting lost both
    # would be plain MIQ and the ratio about 1.
    V, F = sspq.sample("anisotropic", faces=4000)
    h = panel_size_for(V, F, 300)
    miq = remesh(V, F, panel_size=h, field="principal", direction_weight=1).measures
    conjugate = remesh(V, F, panel_size=h).measures
    assert miq["direction_weight"] == 1.0
    assert conjugate["direction_weight"] == DIRECTION_WEIGHT
    assert miq["gamma"] > 2.0 * conjugate["gamma"]


def test_closed_and_several_component_surfaces():
    V, F = sspq.sample("torus", faces=8000)           # genus 1, no boundary
    torus = remesh(V, F, panel_size=0.4)
    assert torus.measures["other_faces"] == 0 and torus.measures["flipped_faces"] == 0
    V1, F1 = flat_square()
    V2 = V1 + [20.0, 0.0, 0.0]
    V, F = np.vstack([V1, V2]), np.vstack([F1, F1 + len(V1)])
    two = remesh(V, F, panel_size=1.0, directions=constant_directions(F, [1.0, 0.0, 0.0]))
    assert two.quads.face_count == 200


def test_several_boundary_loops_cut_to_a_disk():
    V, F = sspq.sample("holes", faces=4000)
    field = sspq.conjugate_field(V, F)
    across = helper.validate_mesh(V, F)["face_across"]
    area = np.ones(len(F))
    cut = cut_graph(V, F, across, field.matching.astype(np.int64), area)
    # combed matching is 0 off the cuts, and the cut mesh is one disk: V - E + F = 1
    interior = across >= 0
    assert np.all(cut.matching[interior & ~cut.cut] == 0)
    k = len(cut.sector_vertex)
    edges = (interior & ~cut.cut).sum() // 2 + (~interior).sum() + cut.cut.sum()
    assert k - edges + len(F) == 1


def test_coarse_input_is_remeshed_and_measured_against_the_original():
    """With surface="facets" (the smooth surface: test_reference_surface.py)."""
    V, F = sspq.sample("dome", faces=300)
    h = panel_size_for(V, F, 400)
    result = remesh(V, F, panel_size=h, surface="facets")
    m = result.measures
    assert m["input_remeshed"] and m["input_remesh_edge"] == pytest.approx(h / 3)
    assert "longer than panel size" in m["input_remesh_reason"]
    assert m["map_faces"] > 10 * len(F)
    # The quad corners lie on the remeshed triangles, chords across the folds of the coarse
    # input (edges of 700 mm, folds up to 8.6 degrees), so against the original they are off
    # by a few mm, against the remeshed surface by nothing. The chords' sag depends on where
    # the remeshing puts its vertices: before the canonical copy that moved with 1-ulp
    # changes of the input (0.007 h to 0.014 h over 24 jittered or shuffled runs, AMD
    # EPYC); now those give the same panels (test_invariance.py), 0.0075 h measured. The
    # folds left are a matter of order too: 0 to 6 over those runs.
    assert 0.002 * h < m["max_distance"] < 0.03 * h
    assert abs(m["area_ratio"] - 1.0) < 0.02
    assert m["flipped_faces"] <= MAX_FOLDED_SHARE * m["map_faces"]


def with_needles(V, F):
    """Each triangle split at a point next to the middle of its first edge (on the triangle):
    a third of the new triangles are needles with angles of about 1 to 4 degrees."""
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    q = np.arange(len(V), len(V) + len(F))
    Q = 0.96 * (V[a] + V[b]) / 2 + 0.04 * V[c]
    F2 = np.concatenate([np.stack([a, b, q], 1), np.stack([b, c, q], 1), np.stack([c, a, q], 1)])
    return np.vstack([V, Q]), F2.astype(np.int32)


def test_badly_shaped_input_is_remeshed_and_panels_as_well_as_from_a_clean_one(monkeypatch):
    V, F = sspq.sample("dome", faces=4000)
    h = panel_size_for(V, F, 400)
    Vn, Fn = with_needles(V, F)
    clean, needles = remesh(V, F, panel_size=h).measures, remesh(Vn, Fn, panel_size=h).measures
    assert not clean["input_remeshed"]
    assert needles["input_remeshed"] and "33.3% of the triangles" in needles["input_remesh_reason"]
    # Measured: gamma 26.8e-5 (clean), 28.6e-5 (needles, remeshed), 97e-5 and 15 folds left
    # (needles used as they are).
    assert needles["gamma"] < 1.3 * clean["gamma"]
    assert needles["flipped_faces"] == 0 and abs(needles["area_ratio"] - 1.0) < 0.02
    assert needles["max_distance"] < 0.005 * h  # chords of the remeshed input: 1.2 mm
    monkeypatch.setattr(sys.modules["sspq_workbench.remesh.remesh"], "input_remeshing",
                        lambda *args: (None, None))
    as_is = remesh(Vn, Fn, panel_size=h).measures
    assert as_is["gamma"] > 2 * needles["gamma"]


def test_deterministic():
    V, F = sspq.sample("lshape", faces=4000)
    a = remesh(V, F, panel_size=500.0)
    b = remesh(V, F, panel_size=500.0)
    assert np.array_equal(a.quads.V, b.quads.V) and np.array_equal(a.quads.index, b.quads.index)


def test_errors():
    V, F = sspq.sample("dome", faces=2000)
    with pytest.raises(ParameterisationError, match="larger than half"):
        remesh(V, F, panel_size=1e6)
    with pytest.raises(ValueError, match="panel_size"):
        remesh(V, F, panel_size=-1.0)
    with pytest.raises(ValueError, match="unknown field"):
        remesh(V, F, panel_size=500.0, field="smooth")
    for weight in (0.5, 0.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="direction_weight"):
            remesh(V, F, panel_size=500.0, direction_weight=weight)
    u = np.tile([1.0, 0.0, 0.0], (len(F), 1))
    with pytest.raises(ParameterisationError, match="degenerate"):
        remesh(V, F, panel_size=500.0, directions=(u, u))
    with pytest.raises(InvalidMeshError):
        remesh(V, np.array([[0, 1, 1]]), panel_size=1.0)


def test_command_line_report(tmp_path):
    V, F = sspq.sample("square", faces=3000)
    mesh = tmp_path / "square.obj"
    sspq.write_mesh(mesh, V, F)
    out, report = tmp_path / "quads.obj", tmp_path / "report.json"
    run = subprocess.run([sys.executable, "-m", "sspq_workbench", "remesh", str(mesh),
                          "--panel-size", "600", "-o", str(out), "--report", str(report)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    data = json.loads(report.read_text())
    for key in ("quads", "other_faces", "gamma", "phi", "max_distance", "mean_distance",
                "singularities", "timings_s"):
        assert key in data
    assert set(data["timings_s"]) >= {"field", "cut_graph", "parameterisation", "extraction"}
    quads = sspq.read_polygon_mesh(out)
    assert quads.face_count == data["quads"] + data["other_faces"]
    bad = subprocess.run([sys.executable, "-m", "sspq_workbench", "remesh", str(mesh),
                          "--panel-size", "1e7", "-o", str(tmp_path / "x.obj")],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "panel size" in bad.stderr
    assert not (tmp_path / "x.obj").exists()


@pytest.mark.parametrize("name", ("square", "holes", "anisotropic"))
def test_boundary_slivers_are_collapsed_and_vertices_stay_on_the_surface(name):
    # 600 panels: 45 to 60 slivers collapsed; the few left (at shell corners and along the
    # holes) are counted, 2% to 6% of the boundary panels.
    V, F = sspq.sample(name, faces=8000)
    h = panel_size_for(V, F, 600)
    result = remesh(V, F, panel_size=h)
    quads, m = result.quads, result.measures
    _, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    widths = np.array([panel_width(quads.V[f]) for f in quads.faces() if on_boundary[f].any()])
    assert m["slivers_removed"] >= 40
    assert np.count_nonzero(widths < h / 3) == m["slivers_left"] <= 0.1 * len(widths)
    # the kept vertices' (face, barycentric) rows still give their positions
    P = np.einsum("ij,ijk->ik", result.barycentric,
                  result.refined_V[result.refined_F[result.face]])
    np.testing.assert_allclose(P, quads.V, rtol=0, atol=1e-9 * h)
    assert abs(m["area_ratio"] - 1.0) < 0.02
