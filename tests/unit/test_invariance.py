"""The panels do not depend on the input's length unit, position, vertex and face order or the
last bits of its coordinates (issues 13 item 4 and 14 item 7): the remesher runs on a
canonical copy of the input (sspq_workbench.mesh.canonical_frame)."""

import importlib
import math

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench.mesh.canonical_frame import SNAP_BITS, canonical_frame
from sspq_workbench.remesh.remesh import remesh
from sspq_workbench.samples.perturb import jittered, reordered


def span(V):
    return float(np.ptp(V, axis=0).max())


def panel_size_for(V, F, panels):
    return math.sqrt(sspq.PolygonMesh.from_faces(V, F).areas().sum() / panels)


def corpus(name):
    shell = sspq.samples.corpus_shell(name)
    return np.asarray(shell.V, dtype=np.float64), np.asarray(shell.F)


def test_the_canonical_copy_is_the_same_for_any_unit_position_and_order():
    V, F = sspq.sample("lshape", faces=2000)
    frame = canonical_frame(V, F)
    rng = np.random.default_rng(7)
    W, G = reordered(V / 1000.0 + [3.0, -40.0, 0.25], F, rng)  # m, moved, reordered
    other = canonical_frame(W, G)
    assert np.array_equal(frame.V, other.V) and np.array_equal(frame.F, other.F)
    assert frame.length(500.0) == other.length(0.5)
    assert np.abs(frame.V).max() <= 0.5
    # Back to the user's frame: each copy vertex is its input vertex, snapped.
    assert np.abs(frame.to_user(frame.V) - V[frame.vertex_order]).max() <= \
        2.0 ** -(SNAP_BITS + 1) * span(V) * (1 + 1e-9)
    # Each copy face is its input face, rotated by face_shift, with the orientation kept.
    rank = np.argsort(frame.vertex_order)
    for f in (0, 17, len(F) - 1):
        g, s = frame.face_order[f], frame.face_shift[f]
        assert rank[F[g, (np.arange(3) + s) % 3]].tolist() == frame.F[f].tolist()
    face, bary = frame.face_rows_to_user(np.array([5, 5]), np.array([[1.0, 0, 0], [0.2, 0.3, 0.5]]))
    point = lambda f, b: b @ V[F[f]]  # noqa: E731
    copy_point = lambda f, b: b @ V[frame.vertex_order[frame.F[f]]]  # noqa: E731
    np.testing.assert_allclose(point(face[1], bary[1]), copy_point(5, np.array([0.2, 0.3, 0.5])))


# (shell, panels): cross_vault gave 334 against 352 quads in m and mm before the canonical copy
# (and 554 against 555 at 500 panels); the dome is a bundled sample in mm.
@pytest.mark.parametrize("name, panels", [("cross_vault", 300), ("quad_grid", 300),
                                          ("dome", 400)])
def test_the_same_panels_in_metres_and_millimetres(name, panels):
    """Same counts and faces, corners equal to 1e-9 of the span (issue 13 item 4). The two
    canonical copies differ only if a coordinate lies within a few ulps of a rounding
    boundary of the 2^-30 grid: a chance of about 1e-7 per coordinate."""
    if name == "dome":
        V_mm, F = sspq.sample("dome", faces=2000)
        V_m = V_mm / 1000.0
    else:
        V_m, F = corpus(name)
        V_mm = V_m * 1000.0
    h_m = panel_size_for(V_m, F, panels)
    a = remesh(V_m, F, panel_size=h_m)
    b = remesh(V_mm, F, panel_size=1000.0 * h_m)
    assert a.quads.face_count == b.quads.face_count and len(a.quads.V) == len(b.quads.V)
    assert a.measures["quads"] == b.measures["quads"]
    assert np.array_equal(a.quads.index, b.quads.index)
    assert np.abs(1000.0 * a.quads.V - b.quads.V).max() < 1e-9 * span(V_mm)
    assert a.measures["max_facet_distance"] * 1000.0 == pytest.approx(
        b.measures["max_facet_distance"], rel=1e-6)
    assert a.measures["gamma"] == pytest.approx(b.measures["gamma"], rel=1e-6)


@pytest.mark.parametrize("name, panels, surface, runs", [("cross_vault", 300, "smooth", 2),
                                                          ("dome", 400, "facets", 1)])
def test_the_same_panels_for_reordered_and_jittered_input(name, panels, surface, runs):
    """Issue 14's bound: panel counts within 1% and the largest distance within 10% (before
    the canonical copy: 435 to 556 quads on the cross vault at 500 panels, 3.8 to 6.8 mm on
    the coarse dome, docs/benchmarks/stability.md; now the same panels)."""
    V, F = sspq.sample("dome", faces=300) if name == "dome" else corpus(name)
    h = panel_size_for(V, F, panels)
    base = remesh(V, F, panel_size=h, surface=surface)
    rng = np.random.default_rng(14)
    variants = [reordered(V, F, rng) for _ in range(runs)]
    variants += [(jittered(V, rng), F) for _ in range(runs)]
    for W, G in variants:
        other = remesh(W, G, panel_size=h, surface=surface)
        quads = base.measures["quads"]
        assert abs(other.measures["quads"] - quads) <= 0.01 * quads
        assert other.measures["max_facet_distance"] == pytest.approx(
            base.measures["max_facet_distance"], rel=0.1)


def test_results_refer_to_the_users_vertices_and_faces():
    """Without refinement the map lives on the input itself: the panel corners' (face,
    barycentric) points refer to the user's faces, in the user's order."""
    V, F = sspq.sample("lshape", faces=4000)
    V, F = reordered(V, F, np.random.default_rng(3))
    result = remesh(V, F, panel_size=500.0)
    assert result.measures["reference_levels"] == 0 and not result.measures["input_remeshed"]
    assert result.refined_V is V or np.array_equal(result.refined_V, V)
    assert np.array_equal(result.refined_F, F)
    assert np.array_equal(result.reference.input_F, F)
    P = np.einsum("ij,ijk->ik", result.barycentric, V[F[result.face]])
    assert np.abs(P - result.quads.V).max() < 1e-9 * span(V)


def test_a_detail_below_the_copys_resolution_is_refused_naming_the_users_face():
    V, F = sspq.sample("dome", faces=2000)
    n = len(V)
    # a separate triangle 1e-11 of the span across
    tiny = V[0] + np.array([[0, 0, 0], [1e-7, 0, 0], [0, 1e-7, 0]]) + [0, 0, 50.0]
    V, F = np.vstack([V, tiny]), np.vstack([F, [[n, n + 1, n + 2]]])
    named = rf"finer than 2\^-30 .* face {len(F) - 1} \(vertices {n}, {n + 1}, {n + 2}\)"
    with pytest.raises(sspq.InvalidMeshError, match=named):
        remesh(V, F, panel_size=500.0)


@pytest.mark.parametrize("surface, panel_size", [("facets", 1500.0), ("smooth", 300.0)])
def test_an_error_of_the_map_names_the_input_face_it_lies_on(monkeypatch, surface, panel_size):
    """The map runs on the canonical copy (surface="facets") or on its refined surface: an
    error naming a face of that mesh names the input's face it lies on instead."""
    from sspq_workbench.errors import ParameterisationError
    from sspq_workbench.mesh.reference_surface import parent_faces
    remesh_module = importlib.import_module("sspq_workbench.remesh.remesh")

    V, F = sspq.sample("dome", faces=500)
    V, F = reordered(V, F, np.random.default_rng(5))
    named = {}

    def failing_map(V1, F1, *args, **kwargs):
        f = len(F1) - 1
        levels = round(math.log(len(F1) / len(F), 4))
        copy_face = f if levels == 0 else parent_faces(len(F), levels, len(F1))[f]
        named["face"], named["levels"] = int(canonical_frame(V, F).face_order[copy_face]), levels
        raise ParameterisationError(f"the field is degenerate at face {f}: u and v are parallel")

    monkeypatch.setattr(remesh_module, "integer_grid_map", failing_map)
    with pytest.raises(ParameterisationError) as error:
        remesh(V, F, panel_size=panel_size, surface=surface)
    assert (named["levels"] > 0) == (surface == "smooth")
    suffix = "" if surface == "facets" else " of the input"
    assert str(error.value) == (f"the field is degenerate at face {named['face']}{suffix}: "
                                "u and v are parallel")
