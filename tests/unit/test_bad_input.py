"""Every bad mesh raises InvalidMeshError naming what is wrong and where, both through the
Python checks and directly in the helper (which must never crash the interpreter)."""

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench._native import helper

# Two triangles sharing the edge (1, 2), consistently oriented, normals +z.
V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
F = np.array([[0, 1, 2], [2, 1, 3]])


def with_vertex(i, value):
    W = V.copy()
    W[i] = value
    return W


BAD_MESHES = {
    "vertices 2-D with 2 columns": (V[:, :2], F, r"vertices must have shape \(n, 3\), got \(4, 2\)"),
    "faces of quads": (V, np.array([[0, 1, 3, 2]]), r"faces must have shape \(m, 3\)"),
    "faces 1-D": (V, np.array([0, 1, 2]), r"faces must have shape \(m, 3\)"),
    "no vertices": (np.zeros((0, 3)), F, "no vertices"),
    "no faces": (V, np.zeros((0, 3), dtype=int), "no faces"),
    "NaN": (with_vertex(3, [1, np.nan, 0]), F, "vertex 3 has a NaN"),
    "infinity": (with_vertex(2, [0, np.inf, 0]), F, "vertex 2 has a NaN or infinite"),
    "index too large": (V, np.array([[0, 1, 2], [2, 1, 9]]), "face 1 refers to vertex 9"),
    "negative index": (V, np.array([[0, 1, -1], [2, 1, 3]]), "face 0 refers to vertex -1"),
    "fractional index": (V, np.array([[0, 1, 2.5], [2, 1, 3]]), "face indices must be integers"),
    "vertex used twice": (V, np.array([[0, 1, 2], [2, 1, 1]]), "face 1 uses a vertex twice"),
    "collinear face": (with_vertex(3, [2, -1, 0]), F, r"face 1 \(vertices 2, 1, 3\) is degenerate"),
    "coincident corners": (with_vertex(3, [1, 0, 0]), F, "face 1 .* is degenerate"),
    "duplicate face": (V, np.array([[0, 1, 2], [0, 2, 1]]), "faces 0 and 1 are duplicates"),
    "flipped face": (V, np.array([[0, 1, 2], [1, 2, 3]]), "inconsistent orientation: faces 0 and 1"),
    "non-manifold edge": (np.vstack([V, [[0, 0, 1]]]), np.array([[0, 1, 2], [2, 1, 3], [1, 2, 4]]),
                          r"non-manifold edge \(1, 2\): shared by 3 faces"),
    "bowtie vertex": (np.vstack([V, [[-1, 0, 0], [0, -1, 0]]]), np.array([[0, 1, 2], [0, 4, 5]]),
                      r"non-manifold vertex 0: its faces form 2 fans that meet only at this "
                      r"vertex \(faces 0; 1\)"),
}


@pytest.mark.parametrize("name", BAD_MESHES)
def test_python_api_rejects_bad_mesh(name):
    bad_V, bad_F, message = BAD_MESHES[name]
    with pytest.raises(sspq.InvalidMeshError, match=message):
        sspq.curvature(bad_V, bad_F)


@pytest.mark.parametrize("name", BAD_MESHES)
def test_helper_rejects_bad_mesh_without_python_checks(name):
    bad_V, bad_F, message = BAD_MESHES[name]
    if name == "fractional index":
        message = "face indices must be integers, got dtype float64"
    with pytest.raises(sspq.InvalidMeshError, match=message):
        helper.curvature(np.asarray(bad_V), np.asarray(bad_F), "paper")


def test_invalid_mesh_error_is_a_value_error():
    with pytest.raises(ValueError):
        sspq.curvature(V, np.array([[0, 1, 2], [2, 1, 9]]))


def test_unknown_method_is_a_value_error():
    with pytest.raises(ValueError, match="unknown curvature method 'best'"):
        sspq.curvature(V, F, method="best")
    with pytest.raises(ValueError, match="unknown curvature method 'best'"):
        helper.curvature(V, F, "best")


def test_random_garbage_never_crashes_the_helper():
    rng = np.random.default_rng(7)
    for _ in range(300):
        n = int(rng.integers(1, 12))
        bad_V = rng.normal(size=(n, 3))
        bad_F = rng.integers(-2, n + 2, size=(int(rng.integers(1, 12)), 3))
        try:
            helper.curvature(bad_V, bad_F, "paper")
        except sspq.InvalidMeshError as exc:
            assert str(exc)


def test_pinched_closed_surfaces_are_a_non_manifold_vertex():
    """Two octahedra sharing one vertex: every edge has two faces and every fan is closed, so
    only the vertex check sees it."""
    octahedron_V = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0],
                             [0, 0, -1]], dtype=float)
    octahedron_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1],
                             [5, 2, 1], [5, 3, 2], [5, 4, 3], [5, 1, 4]])
    helper.validate_mesh(octahedron_V, octahedron_F)
    # A copy 2 below: its top is the first one's bottom (vertex 5), the rest are 6 to 10.
    pinched_V = np.vstack([octahedron_V, octahedron_V[1:] - [0, 0, 2]])
    pinched_F = np.vstack([octahedron_F, octahedron_F + 5])
    with pytest.raises(sspq.InvalidMeshError,
                       match=r"non-manifold vertex 5: its faces form 2 fans .*"
                             r"\(faces 4, 5, 6, 7; 8, 9, 10, 11\)"):
        sspq.curvature(pinched_V, pinched_F)


def test_every_sample_shell_and_bundled_mesh_passes_the_checks():
    import glob
    import os

    from sspq_workbench.samples import BUNDLED_DIR

    for name in sspq.sample_names():
        helper.validate_mesh(*sspq.sample(name))
    paths = glob.glob(os.path.join(BUNDLED_DIR, "*.obj"))
    assert len(paths) >= 5
    for path in paths:
        helper.validate_mesh(*sspq.read_mesh(path))


def extraction_arrays():
    """The two triangles above with the map 2.5 (x, y): panels of 0.4, the last row and
    column trimmed to 0.2; the arrays helper.extract_quads takes."""
    across = np.array([[-1, 1, -1], [0, -1, -1]])
    twin = np.array([[-1, 0, -1], [1, -1, -1]])
    matching = np.array([[-1, 0, -1], [0, -1, -1]])
    return [V, F, across, twin, matching, 2.5 * V[F][:, :, :2]]


def replaced(arrays, k, value):
    out = list(arrays)
    out[k] = value
    return out


def test_extract_quads_rejects_bad_arrays():
    good = extraction_arrays()
    assert len(helper.extract_quads(*good, 15.0)["start"]) == 10   # 3 x 3 panels
    uv_nan = good[5].copy()
    uv_nan[0, 1, 0] = np.nan
    twin_wrong = good[3].copy()
    twin_wrong[0, 1] = 2
    matching_wrong = good[4].copy()
    matching_wrong[0, 1] = 5
    bad = {
        r"uv must have shape \(2, 3, 2\)": replaced(good, 5, good[5][:, :, 0]),
        r"across must have shape \(2, 3\)": replaced(good, 2, good[2][:1]),
        "twin must be integers": replaced(good, 3, good[3].astype(float)),
        "uv of face 0 corner 1 is nan": replaced(good, 5, uv_nan),
        "the adjacency is inconsistent": replaced(good, 3, twin_wrong),
        r"matching\(0, 1\) = 5": replaced(good, 4, matching_wrong),
    }
    for message, arrays in bad.items():
        with pytest.raises(sspq.InvalidMeshError, match=message):
            helper.extract_quads(*arrays, 15.0)
    with pytest.raises(ValueError, match="boundary_corner_deg"):
        helper.extract_quads(*good, 200.0)


def test_random_garbage_never_crashes_quad_extraction():
    rng = np.random.default_rng(11)
    good = extraction_arrays()
    for _ in range(300):
        arrays = list(good)
        k = int(rng.integers(2, 6))
        arrays[k] = (rng.normal(scale=4.0, size=good[k].shape) if k == 5 else
                     rng.integers(-2, 5, size=good[k].shape))
        try:
            helper.extract_quads(*arrays, 15.0)
        except sspq.InvalidMeshError as exc:
            assert str(exc)
