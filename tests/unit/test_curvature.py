"""Curvature against analytic surfaces with known principal curvatures and directions."""

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench.samples import analytic_surface, sample

METHODS = sspq.CURVATURE_METHODS
# The paper's method as printed is biased wherever the surface is not umbilic (its
# circumcenters are not where the face normals are exact): it is held to looser bounds,
# measured in docs/benchmarks/curvature.md.
ACCURATE_METHODS = ("ring", "rusinkiewicz")


def centroids(V, F):
    return V[F].mean(axis=1)


def direction_error_deg(d_est, d_exact, V, F):
    """Angle between estimated and exact directions modulo pi, after projecting the exact
    one into the face plane."""
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    d = d_exact - (d_exact * n).sum(axis=1, keepdims=True) * n
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    cos = np.abs((d * d_est).sum(axis=1))
    return np.degrees(np.arccos(np.clip(cos, 0.0, 1.0)))


def interior_faces(V, F, rings=2):
    """Faces `rings` or more vertex rings away from the mesh boundary: the estimators' stencils
    reach two rings, so closer to an open boundary they are one-sided."""
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    near = np.zeros(len(V), bool)
    near[unique[count == 1].ravel()] = True
    for _ in range(rings - 1):
        near[F[near[F].any(axis=1)].ravel()] = True
    return ~near[F].any(axis=1)


@pytest.mark.parametrize("method", METHODS)
def test_sphere_is_one_over_r_within_one_percent(method):
    R = 1500.0
    V, F = sample("sphere", faces=80000, radius=R)
    k1, k2, d1, d2 = sspq.curvature(V, F, method=method)
    assert len(F) > 60000
    np.testing.assert_allclose(k1 * R, 1.0, atol=0.01)
    np.testing.assert_allclose(k2 * R, 1.0, atol=0.01)
    assert np.all(k1 <= k2)


@pytest.mark.parametrize("method", METHODS)
def test_directions_are_orthonormal_tangent_and_right_handed(method):
    V, F = sample("torus", faces=4000)
    k1, k2, d1, d2 = sspq.curvature(V, F, method=method)
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(d2, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose((d1 * d2).sum(axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose((d1 * n).sum(axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(d1, d2), n, atol=1e-12)


def test_tensor_has_the_principal_pairs_and_no_normal_part():
    V, F = sample("saddle", faces=2000)
    c = sspq.curvature(V, F)
    C = c.tensor()
    np.testing.assert_allclose(np.einsum("mij,mj->mi", C, c.d1), c.k1[:, None] * c.d1, atol=1e-12)
    np.testing.assert_allclose(np.einsum("mij,mj->mi", C, c.d2), c.k2[:, None] * c.d2, atol=1e-12)
    n = np.cross(c.d1, c.d2)
    np.testing.assert_allclose(np.einsum("mij,mj->mi", C, n), 0.0, atol=1e-12)


@pytest.mark.parametrize("method, tolerance", [("ring", 0.01), ("rusinkiewicz", 0.01),
                                               ("paper", 0.1)])
def test_cylinder_is_zero_along_the_rulings_and_one_over_r_around(method, tolerance):
    r = 2.0
    V, F = sample("cylinder", faces=12000, radius=r, length=8.0)
    k1, k2, d1, d2 = sspq.curvature(V, F, method=method)
    inside = interior_faces(V, F)
    assert inside.mean() > 0.85
    np.testing.assert_allclose(k1[inside], 0.0, atol=tolerance / r)
    np.testing.assert_allclose(k2[inside], 1.0 / r, atol=tolerance / r)
    assert np.all(np.abs(d1[inside, 2]) > np.cos(np.radians(1.0)))  # the rulings are along z


@pytest.mark.parametrize("method, tolerance", [("ring", 0.005), ("rusinkiewicz", 0.03)])
def test_saddle_values(method, tolerance):
    V, F = sample("saddle", faces=20000)
    k1, k2, d1, d2 = sspq.curvature(V, F, method=method)
    e1, e2, _, _ = analytic_surface("saddle").principal_curvature(centroids(V, F))
    inside = interior_faces(V, F)
    scale = np.abs(e1).max()
    assert np.abs(k1 - e1)[inside].mean() < tolerance * scale
    assert np.abs(k2 - e2)[inside].mean() < tolerance * scale


@pytest.mark.parametrize("method", ACCURATE_METHODS)
def test_saddle_has_opposite_signs_on_every_face_boundary_included(method):
    V, F = sample("saddle", faces=5000)
    k1, k2, _, _ = sspq.curvature(V, F, method=method)
    assert np.all(k1 < 0) and np.all(k2 > 0)


@pytest.mark.parametrize("method", METHODS)
def test_orientation_flips_the_sign_and_scaling_divides(method):
    V, F = sample("torus", faces=3000)
    base = sspq.curvature(V, F, method=method)
    flipped = sspq.curvature(V, F[:, ::-1], method=method)
    np.testing.assert_allclose(flipped.k1, -base.k2, atol=1e-10)
    np.testing.assert_allclose(flipped.k2, -base.k1, atol=1e-10)
    scaled = sspq.curvature(1000.0 * V, F, method=method)  # m -> mm
    np.testing.assert_allclose(scaled.k1 * 1000.0, base.k1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(scaled.k2 * 1000.0, base.k2, rtol=1e-9, atol=1e-12)


def torus_curvature_errors(method, face_counts=(1000, 4000, 16000, 64000)):
    """Mean |k - exact| of k1 and k2 per resolution, relative to the largest curvature 1/r."""
    torus = analytic_surface("torus")
    errors = []
    for faces in face_counts:
        V, F = sample("torus", faces=faces)
        k1, k2, _, _ = sspq.curvature(V, F, method=method)
        e1, e2, _, _ = torus.principal_curvature(centroids(V, F))
        errors.append([np.abs(k1 - e1).mean(), np.abs(k2 - e2).mean()])
    return np.array(errors) * torus.r


@pytest.mark.parametrize("method", ACCURATE_METHODS)
def test_torus_curvature_errors_decrease_with_resolution(method):
    errors = torus_curvature_errors(method)
    assert np.all(np.diff(errors, axis=0) < 0), errors
    assert errors[-1].max() < 0.005


def test_paper_method_converges_in_k1_but_keeps_a_k2_bias_on_the_torus():
    # Characterises the method as printed: across the tube the circumcenters are not where
    # the face normals are exact, and k2 = 1/r stays about 10% off at every resolution.
    errors = torus_curvature_errors("paper")
    assert np.all(np.diff(errors[:, 0]) < 0), errors
    assert np.all((errors[:, 1] > 0.05) & (errors[:, 1] < 0.15)), errors


def test_ring_directions_converge_on_a_jittered_torus():
    # On the regular grid the directions are exact by symmetry; jitter breaks it. Neither
    # the paper's method nor Rusinkiewicz's converges there (docs/benchmarks/curvature.md).
    torus = analytic_surface("torus")
    angles = []
    for faces in (1000, 4000, 16000, 64000):
        V, F = sample("torus", faces=faces, jitter=0.2)
        _, _, _, d2 = sspq.curvature(V, F, method="ring")
        _, _, _, exact_d2 = torus.principal_curvature(centroids(V, F))
        angles.append(direction_error_deg(d2, exact_d2, V, F).mean())
    assert np.all(np.diff(angles) < 0), angles
    assert angles[-1] < 0.5
