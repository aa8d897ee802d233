"""The smooth reference surface (interpolating Loop subdivision) against known answers:
interpolation of the input vertices, curvature of coarse analytic surfaces, sharp corners,
invariance under scaling and rigid motions, the level rule, and its use in remesh/fabricate."""

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench.curvature.curvature import curvature
from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.mesh.reference_surface import (MAX_FACES, boundary_corners, interpolating_loop,
                                              parent_faces, reference_surface,
                                              subdivision_levels)
from sspq_workbench.samples import analytic_surface


def span(V):
    return float(np.ptp(V, axis=0).max())


@pytest.mark.parametrize("name", ["sphere", "lshape", "holes", "saddle"])
def test_the_surface_passes_through_the_input_vertices(name):
    V, F = sspq.sample(name, faces=500)
    W, G = interpolating_loop(V, F, 2)
    assert len(G) == 16 * len(F)
    # the limit positions are computed, not copied: 1e-16 measured
    assert np.abs(W[:len(V)] - V).max() < 1e-9 * span(V)


def test_the_surface_is_smooth_where_the_facets_fold():
    """The surface leaves the facets between the vertices (a coarse sphere's flat triangles
    lie inside it): the fine vertices are on the sphere to well under the facets' sag."""
    V, F = sspq.sample("sphere", faces=500)
    W, _ = interpolating_loop(V, F, 3)
    sag = 1.0 - np.linalg.norm(V[F].mean(axis=1), axis=1).min()      # 1.4e-2 at 500 faces
    assert np.abs(np.linalg.norm(W, axis=1) - 1.0).max() < 0.05 * sag  # 4.5e-4 measured


def _curvature_errors(name, faces=500, levels=3, interior=lambda c: np.ones(len(c), bool)):
    """(mean curvature averaged over the kept faces / exact - 1, per-face |dk1| and |dk2|
    relative to the larger exact |k|) on the Loop surface of the coarse sample `name`."""
    V, F = sspq.sample(name, faces=faces)
    W, G = interpolating_loop(V, F, levels)
    k1, k2, _, _ = curvature(W, G)
    centroid = W[G].mean(axis=1)
    e1, e2, _, _ = analytic_surface(name).principal_curvature(centroid)
    keep = interior(centroid)
    scale = np.maximum(np.abs(e1), np.abs(e2))[keep]
    mean_h = np.mean((k1 + k2)[keep]) / np.mean((e1 + e2)[keep]) - 1.0
    return mean_h, np.abs(k1 - e1)[keep] / scale, np.abs(k2 - e2)[keep] / scale


def test_sphere_curvature_from_500_faces():
    mean_h, d1, d2 = _curvature_errors("sphere")
    # Measured: mean H +0.07%; per face mean 3.4%, max 13% (next to the 12 valence-5
    # vertices, where Loop's curvature is known to be off).
    assert abs(mean_h) < 0.02
    assert np.mean(d1) < 0.06 and np.mean(d2) < 0.06
    assert d1.max() < 0.25 and d2.max() < 0.25


def test_cylinder_curvature_from_500_faces():
    """Away from the open ends (faces more than a radius from them)."""
    mean_h, d1, d2 = _curvature_errors("cylinder", interior=lambda c: np.abs(c[:, 2]) < 1.0)
    # Measured: mean H -0.4%; the curvature across the axis 0.1% per face (max 0.3%), the
    # zero curvature along it 4.7% of 1 / R on average (max 13%), the interpolation's ripple.
    assert abs(mean_h) < 0.02
    assert np.mean(d2) < 0.02 and d2.max() < 0.02
    assert np.mean(d1) < 0.08 and d1.max() < 0.25


def test_torus_curvature_where_the_facets_are_far_off():
    """On the coarse torus the facets' own curvature is 12% off in the mean; the smooth
    surface's 0.3%."""
    mean_h, _, d2 = _curvature_errors("torus")
    assert abs(mean_h) < 0.02
    assert np.mean(d2) < 0.04  # 2.0% measured (facets: 8.2%)
    V, F = sspq.sample("torus", faces=500)
    k1, k2, _, _ = curvature(V, F)
    e1, e2, _, _ = analytic_surface("torus").principal_curvature(V[F].mean(axis=1))
    assert abs(np.mean(k1 + k2) / np.mean(e1 + e2) - 1.0) > 5 * abs(mean_h)


def test_invariant_under_scaling_and_rigid_motions():
    V, F = sspq.sample("lshape", faces=600)
    W, _ = interpolating_loop(V, F, 2)
    c, s = np.cos(0.7), np.sin(0.7)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ np.array(
        [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    shift = np.array([3.0e6, -1.0e6, 2.5e5])
    W2, _ = interpolating_loop(1000.0 * V @ R.T + shift, F, 2)
    np.testing.assert_allclose((W2 - shift) @ R / 1000.0, W, rtol=0, atol=1e-9 * span(V))


def test_boundary_corners_stay_sharp():
    V, F = sspq.sample("lshape", faces=600)
    corners = boundary_corners(V, F)
    # the L-shape's six plan corners, nothing else
    assert len(corners) == 6
    W, G = interpolating_loop(V, F, 3)
    # the fine boundary still turns by about 90 degrees at each corner
    from sspq_workbench.mesh.reference_surface import _boundary_edges
    edges = _boundary_edges(G)
    incoming = dict(zip(edges[:, 1], edges[:, 0]))
    outgoing = dict(zip(edges[:, 0], edges[:, 1]))
    for v in corners:
        a, b = W[v] - W[incoming[v]], W[outgoing[v]] - W[v]
        turn = np.degrees(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)))
        assert 60.0 < turn < 120.0


def test_a_smooth_boundary_is_the_spline_through_the_boundary_vertices():
    """The dome's circular boundary (no corners): the fine boundary vertices are on the
    circle through the input's boundary vertices, to well under the chords' sag."""
    V, F = sspq.sample("dome", faces=600)
    assert len(boundary_corners(V, F)) == 0
    W, G = interpolating_loop(V, F, 3)
    from sspq_workbench.mesh.reference_surface import _boundary_edges
    rim = np.unique(_boundary_edges(G))
    radius = np.linalg.norm(V[np.unique(_boundary_edges(F))][:, :2], axis=1).mean()
    chord_sag = radius * (1 - np.cos(np.pi / len(np.unique(_boundary_edges(F)))))
    assert np.abs(np.linalg.norm(W[rim, :2], axis=1) - radius).max() < 0.1 * chord_sag
    assert np.abs(W[rim, 2] - V[np.unique(_boundary_edges(F)), 2].mean()).max() < 1e-9 * span(V)


def test_levels_follow_the_panel_size_within_the_face_limit():
    V, F = sspq.sample("dome", faces=600)
    edge = np.linalg.norm(V[F] - V[F[:, [1, 2, 0]]], axis=2).mean()
    assert subdivision_levels(V, F, 1.5 * edge) == 0        # not coarse: its own reference
    assert subdivision_levels(V, F, 1.4 * edge) == 1        # edge / 2 = h / 2.8
    assert subdivision_levels(V, F, 0.7 * edge) == 2        # edge / 4 = h / 2.9
    assert subdivision_levels(V, F, 0.4 * edge) == 3        # edge / 8 = h / 3.2
    assert len(F) * 4 ** subdivision_levels(V, F, 1e-3 * edge) <= MAX_FACES
    fine = reference_surface(V, F, 1.5 * edge)
    assert fine.levels == 0 and fine.V is not None and np.array_equal(fine.F, F)
    ref = reference_surface(V, F, 0.4 * edge)
    assert ref.levels == 3 and len(ref.F) == 64 * len(F)
    assert np.array_equal(parent_faces(len(F), 3, len(ref.F))[:len(F)], np.arange(len(F)))
    facets = reference_surface(V, F, 0.4 * edge, surface="facets")
    assert facets.levels == 0 and np.array_equal(facets.V, V)


def test_children_lie_in_their_parent_face():
    """parent_faces: each fine face's centroid is closest to its parent input face (the
    surface stays within a facet's sag of the facets)."""
    from sspq_workbench._native import helper
    V, F = sspq.sample("square", faces=400)
    W, G = interpolating_loop(V, F, 2)
    parent = parent_faces(len(F), 2, len(G))
    centroid = W[G].mean(axis=1)
    mine = np.linalg.norm(centroid - V[F[parent]].mean(axis=1), axis=1)
    others = np.linalg.norm(centroid[:, None, :] - V[F].mean(axis=1)[None, :, :], axis=2).min(1)
    assert np.all(mine <= others + 0.6 * np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).max())
    assert helper.validate_mesh(W, G)["face_across"].shape == G.shape


def test_bad_options_and_meshes_are_refused():
    V, F = sspq.sample("dome", faces=600)
    with pytest.raises(ValueError, match="surface must be one of smooth, facets"):
        reference_surface(V, F, 100.0, surface="nurbs")
    with pytest.raises(InvalidMeshError):
        reference_surface(V, np.vstack([F, [[0, 0, 1]]]), 100.0)


def test_remesh_of_a_coarse_shell_lies_on_the_smooth_surface():
    V, F = sspq.sample("dome", faces=300)
    h = float(np.sqrt(sspq.PolygonMesh.from_faces(V, F).areas().sum() / 400))
    smooth = sspq.remesh(V, F, panel_size=h)
    m = smooth.measures
    assert m["surface"] == "smooth" and not m["input_remeshed"]
    assert m["reference_levels"] == subdivision_levels(V, F, h) >= 2
    assert m["max_distance"] < 1e-9 * h            # on the reference mesh
    # off the facets by up to their sag: 32 mm measured (facets up to 1.8 m long on a shell
    # of radius ~6 m: sag up to 70 mm)
    assert 0.01 * h < m["max_facet_distance"] < 0.2 * h
    facets = sspq.remesh(V, F, panel_size=h, surface="facets").measures
    assert facets["surface"] == "facets" and facets["input_remeshed"]
    assert facets["max_distance"] == facets["max_facet_distance"]


def test_fabricate_refuses_a_reference_of_another_shell():
    V, F = sspq.sample("dome", faces=300)
    h = float(np.sqrt(sspq.PolygonMesh.from_faces(V, F).areas().sum() / 100))
    result = sspq.remesh(V, F, panel_size=h)
    other_V, other_F = sspq.sample("dome", faces=600)
    with pytest.raises(ValueError, match="not made from this shell"):
        sspq.fabricate(result.quads, other_V, other_F, surface=result.reference)
    done = sspq.fabricate(result.quads, V, F, surface=result.reference, max_iterations=50)
    assert done.summary["surface"] == "smooth"
    assert done.summary["reference_levels"] == result.reference.levels >= 1
    assert done.summary["max_facet_distance_mm"] > 0.0
