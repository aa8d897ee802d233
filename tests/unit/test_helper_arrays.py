"""Every function of the compiled helper that takes or returns arrays, called directly on
small meshes with known answers, under the NumPy of the running interpreter: Debian's
NumPy 1.24 (make test-python) and NumPy 2 in the virtual environment (tools/test_venv.sh).
The helper's array code is pybind11's, which supports NumPy 2 from 2.12 on; before that it
read NumPy 1's structures and crashed the process under NumPy 2. The inputs come in the
dtypes and layouts NumPy 2 hands out (int64 by default, views, read-only, byte-swapped)."""

import sys

import numpy as np
import pytest

from sspq_workbench._native import helper
from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.helper_status import MIN_PYBIND11
from sspq_workbench.fabrication.planarize import PlanarizeWeights

N = 6        # squares along each side of the grids
SIZE = 6.0   # side length: one unit per square


def grid(lift=lambda x, y: 0.0 * x):
    """N x N squares over [0, SIZE]^2 lifted to z = lift(x, y): (V, quads (N^2, 4),
    triangles (2 N^2, 3)), counter-clockwise seen from +z."""
    x, y = np.meshgrid(np.linspace(0, SIZE, N + 1), np.linspace(0, SIZE, N + 1))
    V = np.c_[x.ravel(), y.ravel(), lift(x, y).ravel()]
    corner = (np.arange(N)[None, :] + (N + 1) * np.arange(N)[:, None]).ravel()
    quads = np.c_[corner, corner + 1, corner + N + 2, corner + N + 1]
    triangles = np.r_[quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]
    return V, quads, triangles


def hypar(x, y):
    return (x - SIZE / 2) * (y - SIZE / 2) / SIZE


def sphere_cap(x, y, radius=8.0):
    return np.sqrt(radius**2 - (x - SIZE / 2) ** 2 - (y - SIZE / 2) ** 2)


def csr(quads):
    """Face offsets and corner indices of equal-sized faces, in NumPy's default int."""
    quads = np.asarray(quads)
    return np.arange(0, quads.size + 1, quads.shape[1]), quads.ravel()


def test_loaded_for_this_interpreter():
    info = helper.build_info
    assert info["python"] == "%d.%d" % sys.version_info[:2]
    assert tuple(int(part) for part in info["pybind11"].split(".")) >= MIN_PYBIND11
    assert int(np.__version__.split(".")[0]) >= 1


def test_validate_mesh_counts_the_grid():
    V, _, F = grid()
    info = helper.validate_mesh(V, F)
    across = info["face_across"]
    assert across.shape == F.shape and np.issubdtype(across.dtype, np.integer)
    assert info["boundary_edges"] == 4 * N == np.count_nonzero(across == -1)
    assert info["interior_edges"] == 2 * N * (N - 1) + N * N


@pytest.mark.parametrize("variant", ["int64", "int32", "uint32", "float32 V", "Fortran",
                                     "read-only", "byte-swapped", "views"])
def test_input_dtypes_and_layouts_give_the_same_curvature(variant):
    V, _, F = grid(hypar)
    reference = helper.curvature(V, F, "ring")
    Vi, Fi = V.copy(), F.astype(np.int64)
    if variant == "int32":
        Fi = F.astype(np.int32)
    elif variant == "uint32":
        Fi = F.astype(np.uint32)
    elif variant == "float32 V":
        Vi = V.astype(np.float32)
    elif variant == "Fortran":
        Vi, Fi = np.asfortranarray(V), np.asfortranarray(F)
    elif variant == "read-only":
        Vi.flags.writeable = Fi.flags.writeable = False
    elif variant == "byte-swapped":
        Vi, Fi = V.astype(">f8"), F.astype(">i8")
    elif variant == "views":
        Vi = np.c_[V, np.zeros(len(V))][:, :3]
        Fi = np.c_[F, F][:, :3]
    k1, k2, d1, d2, support = helper.curvature(Vi, Fi, "ring")
    tolerance = 1e-5 if variant == "float32 V" else 1e-12
    np.testing.assert_allclose(k1, reference[0], atol=tolerance)
    np.testing.assert_allclose(k2, reference[1], atol=tolerance)
    assert support.dtype == np.uint8 and support.shape == (len(F),)


def test_bad_arrays_are_refused_not_crashing():
    V, quads, F = grid()
    with pytest.raises(InvalidMeshError, match="face indices must be integers"):
        helper.validate_mesh(V, F.astype(float))
    with pytest.raises(InvalidMeshError, match="out of range"):
        helper.validate_mesh(V, F + 2**40)
    start, index = csr(quads)
    with pytest.raises(InvalidMeshError, match=r"corner 0 of the corner list \(face 0\) is 4294967296"):
        helper.polygon_planes(V, start, index + 2**32)
    with pytest.raises(InvalidMeshError, match="face offsets must be integers"):
        helper.polygon_planes(V, start.astype(float), index)
    with pytest.raises(InvalidMeshError, match="must be a 1-D array"):
        helper.polygon_planes(V, start[:, None], index)


@pytest.mark.parametrize("method", ["paper", "ring", "rusinkiewicz"])
def test_curvature_of_a_sphere(method):
    import sspq_workbench as sspq
    V, F = sspq.sample("sphere", faces=2000)   # unit radius, normals outward
    k1, k2, d1, d2, support = helper.curvature(V, F.astype(np.int64), method)
    assert k1.shape == k2.shape == (len(F),) and d1.shape == d2.shape == (len(F), 3)
    assert np.median(k1) == pytest.approx(1.0, abs=0.05)
    assert np.median(k2) == pytest.approx(1.0, abs=0.05)
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-9)


def test_cross_field_and_conjugate_directions_on_a_dome():
    import sspq_workbench as sspq
    V, F = sspq.sample("dome", faces=1500)
    F = F.astype(np.int64)
    k1, k2, d1, d2, _ = helper.curvature(V, F, "ring")
    calls = []
    field = helper.cross_field(V, F, k1, k2, d1, 1000.0, np.sqrt(3.0), 0.02,
                               progress=lambda fraction: calls.append(fraction) or True)
    c1, c2 = field["c1"], field["c2"]
    assert c1.shape == c2.shape == (len(F), 3) and field["matching"].shape == (len(F), 3)
    np.testing.assert_allclose(np.einsum("ij,ij->i", c1, c2), 0.0, atol=1e-9)
    indices = np.r_[field["smoothed"]["quarter_turns"]] / 4.0
    assert indices.sum() == pytest.approx(field["euler_characteristic"]) == 1
    assert calls and calls[-1] == 1.0
    u, v, free = helper.conjugate_directions(k1, k2, d1, d2, c1, c2, np.sqrt(3.0), False)
    np.testing.assert_array_equal(u, c1)
    np.testing.assert_array_equal(v, c2)
    assert free.dtype == np.bool_ and 0 < free.sum() < len(F)


def twins(across):
    """For each face edge, its index in the face across (-1 on the boundary)."""
    twin = np.full_like(across, -1)
    for f, k in zip(*np.nonzero(across >= 0)):
        twin[f, k] = int(np.flatnonzero(across[across[f, k]] == f)[0])
    return twin


def test_extract_quads_of_the_identity_map():
    V, _, F = grid()
    across = helper.validate_mesh(V, F)["face_across"]
    uv = V[F][:, :, :2].copy()                 # (s, t) = (x, y): one panel per square
    out = helper.extract_quads(V, F, across, twins(across), np.zeros_like(F), uv, 15.0)
    counts = np.diff(out["start"])
    assert np.all(counts == 4) and len(counts) == N * N
    assert out["V"].shape == ((N + 1) ** 2, 3) and out["dropped_faces"] == 0
    np.testing.assert_allclose(out["V"], np.round(out["V"]), atol=1e-9)
    assert out["on_boundary"].dtype == np.bool_ and out["on_boundary"].sum() == 4 * N
    assert out["barycentric"].shape == (len(out["V"]), 3)
    np.testing.assert_allclose(out["barycentric"].sum(axis=1), 1.0, atol=1e-12)


def test_planarize_a_grid_on_a_sphere():
    V, quads, F = grid(sphere_cap)
    start, index = csr(quads)
    _, _, before = helper.polygon_planes(V, start, index)
    assert before.max() > 1e-3      # the grid's squares are not planar on the sphere
    w = PlanarizeWeights()
    out = helper.planarize_polygon_mesh(V, start, index, helper.ReferenceTree(V, F), 1e-4, 200,
                                        w.planarity, w.closeness, w.boundary, w.fairness,
                                        w.position, w.history)
    assert out["V"].shape == V.shape and out["held_boundary"].dtype == np.bool_
    _, normal, after = helper.polygon_planes(out["V"], start, index)
    assert out["stop_reason"] == "tolerance" and after.max() <= 1e-4
    assert out["max_deviation"][0] == pytest.approx(before.max())
    assert out["max_distance"][-1] < 0.1   # 0.040 measured: it stays on the shell
    np.testing.assert_allclose(np.linalg.norm(normal, axis=1), 1.0, atol=1e-12)


def test_planes_measures_and_rings_of_a_flat_grid():
    V, quads, _ = grid()
    start, index = csr(quads.astype(np.int32))
    centroid, normal, deviation = helper.polygon_planes(V, start, index)
    np.testing.assert_allclose(centroid[0], [0.5, 0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(np.abs(normal[:, 2]), 1.0, atol=1e-12)
    np.testing.assert_allclose(deviation, 0.0, atol=1e-12)
    measures = helper.quad_mesh_measures(V, start, index)
    assert measures["quad_count"] == N * N and measures["regular_vertex_count"] == (N - 1) ** 2
    assert measures["gamma"] == pytest.approx(0.0, abs=1e-12)
    assert measures["phi"] == pytest.approx(0.0, abs=1e-12)
    ring_start, neighbour, on_boundary = helper.polygon_vertex_rings(V, start, index)
    valence = np.diff(ring_start)
    assert np.all(valence[~on_boundary] == 4) and on_boundary.sum() == 4 * N
    assert len(neighbour) == ring_start[-1] == 2 * (2 * N * (N + 1))


def test_reference_distances_to_a_plane():
    V, _, F = grid()
    points = np.array([[3.0, 3.0, 0.25], [1.0, 2.0, -2.0]])
    tree = helper.ReferenceTree(V, F)
    assert tree.triangle_count == len(F) and tree.has_boundary
    # One tree serves any number of queries; reference_distances builds one per call.
    for to_surface, to_boundary in (helper.reference_distances(points, V, F),
                                    tree.distances(points), tree.distances(points)):
        np.testing.assert_allclose(to_surface, [0.25, 2.0], atol=1e-12)
        np.testing.assert_allclose(to_boundary, [np.hypot(3.0, 0.25), np.hypot(1.0, 2.0)],
                                   atol=1e-12)
    with pytest.raises(InvalidMeshError, match="point 1"):
        tree.distances(np.array([[0.0, 0, 0], [np.nan, 0, 0]]))
    with pytest.raises(InvalidMeshError):
        helper.ReferenceTree(V, F + len(V))
    # Coordinates whose squared distances overflow are refused, like the Python side's
    # MAX_COORDINATE (1e150), naming the vertex or point.
    with pytest.raises(InvalidMeshError, match="point 0 has a coordinate beyond 1e150"):
        tree.distances(np.array([[1e200, 0.0, 0.0]]))
    huge = V.copy()
    huge[2] = 1e300
    with pytest.raises(InvalidMeshError, match="vertex 2 has a coordinate beyond 1e150"):
        helper.ReferenceTree(huge, F)


def test_isotropic_remesh_keeps_the_plane_and_the_boundary():
    V, _, F = grid()
    V2, F2, origin = helper.isotropic_remesh(V, F, 0.5)
    assert len(F2) > 4 * len(F) and origin.shape == (len(F2),)
    assert origin.min() >= 0 and origin.max() < len(F)
    np.testing.assert_allclose(V2[:, 2], 0.0, atol=1e-12)
    assert V2[:, :2].min() == pytest.approx(0.0) and V2[:, :2].max() == pytest.approx(SIZE)


def test_mesh_files_round_trip(tmp_path):
    V, quads, F = grid(hypar)
    path = str(tmp_path / "grid.obj")
    helper.write_mesh(path, V, F)
    V2, F2, triangulated = helper.read_mesh(path)
    np.testing.assert_allclose(V2, V, atol=1e-6)     # OpenMesh: single precision
    np.testing.assert_array_equal(F2, F)
    assert triangulated == 0
    start, index = csr(quads)
    helper.write_polygon_mesh(path, V, start, index)
    V3, start3, index3 = helper.read_polygon_mesh(path)
    np.testing.assert_array_equal(start3, start)
    np.testing.assert_array_equal(index3, index)
    np.testing.assert_allclose(V3, V, atol=1e-6)


@pytest.mark.parametrize("index_dtype", [np.int32, np.int64])
def test_sparse_cholesky_factor_refactor_solve(index_dtype):
    from scipy import sparse
    n = 50
    A = sparse.diags([-np.ones(n - 1), 2.5 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1],
                     format="csc")
    indptr, indices = A.indptr.astype(index_dtype), A.indices.astype(index_dtype)
    factor = helper.SparseCholesky(n, indptr, indices, A.data)
    assert factor.size == n
    b = np.linspace(-1.0, 1.0, n)
    x = factor.solve(b)
    assert x.shape == (n,)
    np.testing.assert_allclose(A @ x, b, atol=1e-12)
    B = np.c_[b, b[::-1]]
    X = factor.solve(B)
    assert X.shape == (n, 2)
    np.testing.assert_allclose(A @ X, B, atol=1e-12)
    factor.refactor(n, indptr, indices, 2.0 * A.data)
    np.testing.assert_allclose(factor.solve(b), x / 2.0, atol=1e-12)
    with pytest.raises(ValueError, match="out of range"):
        helper.SparseCholesky(n, indptr.astype(np.int64) + 2**33, indices, A.data)
