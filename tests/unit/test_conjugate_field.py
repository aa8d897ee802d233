"""The conjugate direction field: free and fixed faces, conjugacy, alignment on surfaces
with known principal directions, singularity reduction, Poincare-Hopf, matchings, bad input
and the command line."""

import json

import numpy as np
import pytest

from sspq_workbench.cli import main
from sspq_workbench.field.conjugate_field import MODES, conjugate_field
from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.mesh.mesh_io import write_mesh
from sspq_workbench.samples import analytic_surface, sample

SHELLS = ("dome", "square", "rect", "lshape", "holes", "anisotropic")
FACES = 8000


@pytest.fixture(scope="module")
def meshes():
    return {name: sample(name, faces=FACES) for name in SHELLS + ("sphere", "cylinder", "torus",
                                                                   "saddle")}


def face_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def cross_angle_deg(a, d, n):
    """Angle in degrees, in [0, 45], between the crosses of tangent vectors a and d (d
    projected into the face plane of normal n)."""
    d = d - (d * n).sum(axis=1, keepdims=True) * n
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    angle = np.arctan2((np.cross(d, a) * n).sum(axis=1), (a * d).sum(axis=1))
    return np.degrees(np.abs((angle + np.pi / 4) % (np.pi / 2) - np.pi / 4))


def test_sphere_is_free_everywhere_and_conjugate(meshes):
    V, F = meshes["sphere"]
    field = conjugate_field(V, F)
    assert field.free.all()
    assert field.measures["conjugacy_error_max"] < 1e-12
    # The principal directions of a sphere are noise; the smoothest cross fields have eight
    # singularities of index +1/4.
    assert field.raw_singularity_count > 100
    assert field.singularity_count == 8
    assert np.all(field.singular_indices == 0.25)


def test_sphere_with_exact_curvature_takes_the_smoothest_field(meshes):
    V, F = meshes["sphere"]
    exact = analytic_surface("sphere").principal_curvature(V[F].mean(axis=1))
    field = conjugate_field(V, F, curvature=exact)
    assert field.free.all()
    assert field.singularity_count == 8
    assert field.measures["conjugacy_error_max"] < 1e-12


@pytest.mark.parametrize("name, params", [
    ("cylinder", {}), ("torus", {}), ("torus", {"stretch": 4.0}), ("torus", {"jitter": 0.2}),
    ("saddle", {})])
def test_fixed_surfaces_follow_their_exact_principal_directions(name, params):
    V, F = sample(name, faces=FACES, **params)
    exact = analytic_surface(name).principal_curvature(V[F].mean(axis=1))
    n = face_normals(V, F)
    for curvature in (None, exact):  # estimated (the default) and exact curvature
        field = conjugate_field(V, F, curvature=curvature)
        assert not field.free.any()
        error = cross_angle_deg(field.u, exact[2], n)
        assert error.mean() < 1.0, (name, params)
        assert np.quantile(error, 0.99) < 3.0, (name, params)
        # On fixed faces the field is the smoothed principal cross itself.
        np.testing.assert_array_equal(field.u, field.c1)
        assert field.measures["interior_singularities"] == 0


@pytest.mark.parametrize("name", SHELLS)
def test_shells_poincare_hopf_and_conjugacy(meshes, name):
    V, F = meshes[name]
    field = conjugate_field(V, F)
    m = field.measures
    assert m["index_sum"] == m["euler_characteristic"] == (-1 if name == "holes" else 1)
    assert m["raw_index_sum"] == m["euler_characteristic"]
    assert np.all(np.abs(field.singular_indices * 4 - np.round(field.singular_indices * 4)) == 0)
    if field.free.any():
        assert m["conjugacy_error_max_free"] < 1e-9
    # Unit directions in the face planes.
    n = face_normals(V, F)
    for w in (field.u, field.v):
        np.testing.assert_allclose(np.linalg.norm(w, axis=1), 1.0, atol=1e-12)
        assert np.abs((w * n).sum(axis=1)).max() < 1e-12
    assert m["alignment_error_fixed_mean_deg"] < (5.0 if name == "dome" else 1.5)


@pytest.mark.parametrize("name", SHELLS + ("saddle",))
def test_smoothing_removes_the_noise_singularities_of_the_papers_curvature(name):
    # The paper's estimator (Algorithm 2 as printed) gives the noisy principal fields of its
    # Fig. 4: many singularities, which the smoothing must remove.
    V, F = sample(name, faces=20000)
    field = conjugate_field(V, F, curvature_method="paper")
    assert field.raw_singularity_count >= 60
    assert field.singularity_count * 4 <= field.raw_singularity_count
    assert field.measures["index_sum"] == field.measures["euler_characteristic"]


def test_smoothing_reduces_singularities_with_the_default_curvature(meshes):
    # Where the default estimator's principal field is noisy (near umbilics) the count drops
    # by more than 4; elsewhere its few singularities are real and must not multiply.
    for name, factor in (("dome", 8), ("square", 2), ("sphere", 50)):
        field = conjugate_field(*meshes[name])
        raw = field.measures["raw_interior_singularities"]
        assert field.measures["interior_singularities"] * factor <= raw, name
    for name in ("rect", "lshape", "holes", "anisotropic"):
        field = conjugate_field(*meshes[name])
        assert field.measures["interior_singularities"] <= \
            field.measures["raw_interior_singularities"] + 2, name
        assert field.singularity_count <= field.raw_singularity_count + 2, name


def test_pair_moves_cancel_singularities(meshes):
    V, F = meshes["lshape"]
    with_moves = conjugate_field(V, F, curvature_method="paper")
    without = conjugate_field(V, F, curvature_method="paper", cancel_distance=0.0)
    m = with_moves.measures
    assert without.measures["cancelled_pairs"] == 0
    assert m["cancelled_pairs"] >= 1
    assert m["singularities"] <= m["solved_singularities"] - 2 * m["cancelled_pairs"] + 2
    assert with_moves.singularity_count < without.singularity_count


def test_principal_mode_keeps_the_orthogonal_cross(meshes):
    V, F = meshes["dome"]
    assert MODES == ("conjugate", "principal")
    principal = conjugate_field(V, F, mode="principal")
    conjugate = conjugate_field(V, F)
    np.testing.assert_array_equal(principal.u, principal.c1)
    np.testing.assert_array_equal(principal.v, principal.c2)
    assert np.abs((principal.u * principal.v).sum(axis=1)).max() < 1e-12
    # The free faces are the same; the conjugate mode turns u, v there (not orthogonal).
    np.testing.assert_array_equal(principal.free, conjugate.free)
    skew = np.abs((conjugate.u * conjugate.v).sum(axis=1))[conjugate.free]
    assert skew.max() > 0.01
    # Its conjugacy error on the free faces is that of an unstretched cross.
    assert principal.measures["conjugacy_error_max_free"] > 1e-3


def test_eps_selects_the_free_faces(meshes):
    V, F = meshes["square"]
    shares = [conjugate_field(V, F, eps=eps).measures["free_share"] for eps in (1.0, 1.3, 3**0.5, 3.0)]
    assert shares[0] == 0.0
    assert shares == sorted(shares) and shares[-1] > shares[1]
    k1, k2, _, _ = conjugate_field(V, F).curvature
    ratio = np.maximum(abs(k1), abs(k2)) / np.minimum(abs(k1), abs(k2))
    expected = (k1 * k2 > 0) & (ratio < 3**0.5)
    np.testing.assert_array_equal(conjugate_field(V, F).free, expected)


def test_matchings_map_the_frames_across_edges(meshes):
    V, F = meshes["dome"]
    field = conjugate_field(V, F)
    from sspq_workbench._native import helper

    across = helper.validate_mesh(V, F)["face_across"]
    n = face_normals(V, F)
    f, i = np.nonzero(across >= 0)
    g = across[f, i]
    p = field.matching[f, i]
    assert p.min() >= 0 and p.max() <= 3
    # Opposite across an edge.
    j = np.argmax(across[g] == f[:, None], axis=1)
    np.testing.assert_array_equal((p + field.matching[g, j]) % 4, 0)
    # Carry a vector of f into g's plane (rotation about the shared edge) and find which of
    # g's (x, y, -x, -y) it lands nearest: that is the matching.
    e = V[F[f, (i + 1) % 3]] - V[F[f, i]]
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    def nearest_of_frame(w, x, y):
        carried = ((w * e).sum(axis=1)[:, None] * e
                   + (w * np.cross(n[f], e)).sum(axis=1)[:, None] * np.cross(n[g], e))
        frame = np.stack([x[g], y[g], -x[g], -y[g]], axis=1)
        return np.argmax(np.einsum("ij,ikj->ik", carried, frame), axis=1), carried

    # g's vector u_g is u_f carried over and turned by p quarter turns, so u_f lands on the
    # frame vector number -p (mod 4). For the orthogonal cross that holds exactly.
    expected = (4 - p) % 4
    nearest, carried = nearest_of_frame(field.c1[f], field.c1, field.c2)
    np.testing.assert_array_equal(nearest, expected)
    # The stretch turns u, v by at most 7.8 degrees from c1, c2 (eps = sqrt(3)), so (u, v)
    # have the same matching wherever the cross turns by less than 45 - 2 * 7.8 degrees.
    turn = cross_angle_deg(carried, field.c1[g], n[g])
    nearest_uv, _ = nearest_of_frame(field.u[f], field.u, field.v)
    calm = turn < 29.0
    assert calm.mean() > 0.98
    np.testing.assert_array_equal(nearest_uv[calm], expected[calm])
    # Most edges are combed (matching 0); the rest lie on seams from the singularities.
    assert (p == 0).mean() > 0.95


def test_result_depends_neither_on_scale_nor_on_face_order(meshes):
    V, F = meshes["holes"]
    field = conjugate_field(V, F)
    scaled = conjugate_field(V * 1e-3, F)
    assert cross_angle_deg(scaled.u, field.u, face_normals(V, F)).max() < 1e-3
    assert scaled.singularity_count == field.singularity_count
    rng = np.random.default_rng(4)
    order = rng.permutation(len(F))
    shuffled = conjugate_field(V, F[order])
    assert cross_angle_deg(shuffled.u, field.u[order], face_normals(V, F[order])).mean() < 0.25
    assert shuffled.measures["interior_singularities"] == field.measures["interior_singularities"]


@pytest.mark.parametrize("kwargs, message", [
    ({"eps": 0.5}, "eps must be a finite number >= 1"),
    ({"eps": float("nan")}, "eps must be a finite number"),
    ({"eps": "1.7"}, "eps must be a number"),
    ({"mode": "stretch"}, "unknown field mode 'stretch'"),
    ({"alignment": -1.0}, "alignment must be a finite number >= 0"),
    ({"cancel_distance": float("inf")}, "cancel_distance must be a finite number"),
    ({"curvature_method": "magic"}, "unknown curvature method"),
])
def test_bad_parameters_raise_value_error(meshes, kwargs, message):
    V, F = meshes["dome"]
    with pytest.raises(ValueError, match=message):
        conjugate_field(V, F, **kwargs)


def test_bad_meshes_and_curvature_raise_invalid_mesh_error(meshes):
    V, F = meshes["dome"]
    with pytest.raises(InvalidMeshError, match="shape"):
        conjugate_field(V[:, :2], F)
    with pytest.raises(InvalidMeshError, match="non-manifold"):
        bad = np.vstack([F, [[F[0, 0], F[0, 1], len(V)]], [[F[0, 0], F[0, 1], len(V) + 1]]])
        conjugate_field(np.vstack([V, V[:2] + 1.0]), bad)
    k1, k2, d1, d2 = conjugate_field(V, F).curvature
    with pytest.raises(InvalidMeshError, match="one per face"):
        conjugate_field(V, F, curvature=(k1[:-1], k2, d1, d2))
    with pytest.raises(InvalidMeshError, match="normal"):
        conjugate_field(V, F, curvature=(k1, k2, face_normals(V, F), d2))
    nan = k1.copy()
    nan[7] = np.nan
    with pytest.raises(InvalidMeshError, match="k1 of face 7"):
        conjugate_field(V, F, curvature=(nan, k2, d1, d2))


def test_freecad_mesh_is_accepted(meshes, freecad):
    from sspq_workbench.mesh.freecad_mesh import arrays_to_mesh

    V, F = meshes["dome"]
    mesh = arrays_to_mesh(V, F)
    field = conjugate_field(mesh)
    assert field.u.shape == (len(F), 3)
    assert field.measures["index_sum"] == 1


def test_command_line_writes_the_field_and_prints_measures(meshes, tmp_path, capsys):
    V, F = meshes["square"]
    path = tmp_path / "square.obj"
    write_mesh(str(path), V, F)
    out = tmp_path / "field.npz"
    assert main(["field", str(path), "-o", str(out), "--eps", "1.5"]) == 0
    printed = capsys.readouterr().out
    for text in ("free", "singularities: raw", "conjugacy error", "time: curvature",
                 "smoothing", "conjugate"):
        assert text in printed
    saved = np.load(out)
    assert saved["u"].shape == saved["v"].shape == (len(F), 3)
    assert saved["matching"].shape == (len(F), 3)
    assert float(saved["eps"]) == 1.5
    measures = json.loads(str(saved["measures"]))
    assert measures["index_sum"] == measures["euler_characteristic"] == 1
    assert set(json.loads(str(saved["timings"]))) >= {"curvature", "smoothing", "conjugate"}
    assert main(["field", str(path), "-o", str(out), "--eps", "0.2"]) == 2
    assert "eps must be" in capsys.readouterr().err
