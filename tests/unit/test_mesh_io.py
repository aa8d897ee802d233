"""Mesh files: round trips in every format, triangulation of polygons, clear errors."""

import numpy as np
import pytest

import sspq_workbench as sspq

# An octahedron: closed, outward-oriented, coordinates with many digits (mm).
OCTAHEDRON_V = 1234.567891 * np.array(
    [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
OCTAHEDRON_F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                         [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
# OpenMesh 9, which writes PLY and STL, stores coordinates in single precision.
SINGLE_PRECISION = 6e-8


@pytest.mark.parametrize("extension, tolerance", [("obj", 0.0), ("OBJ", 0.0), ("off", 0.0),
                                                  ("ply", SINGLE_PRECISION),
                                                  ("stl", SINGLE_PRECISION)])
def test_round_trip(tmp_path, extension, tolerance):
    path = tmp_path / f"octahedron.{extension}"
    sspq.write_mesh(path, OCTAHEDRON_V, OCTAHEDRON_F)
    V, F = sspq.read_mesh(path)
    assert V.dtype == np.float64 and F.dtype == np.int32
    assert V.shape == (6, 3) and F.shape == (8, 3)
    # Same triangles in the same orientation (STL may renumber the vertices).
    np.testing.assert_allclose(V[F], OCTAHEDRON_V[OCTAHEDRON_F], rtol=0, atol=1234.57 * tolerance)


def test_sample_shell_stays_an_exact_equilibrium_through_obj(tmp_path):
    net = sspq.samples.shell("dome", faces=2000)
    path = tmp_path / "dome.obj"
    sspq.write_mesh(path, net.V, net.F)
    V, F = sspq.read_mesh(path)
    assert np.array_equal(V, net.V) and np.array_equal(F, net.F)


def test_polygons_are_triangulated_with_a_warning(tmp_path):
    path = tmp_path / "quads.obj"
    path.write_text("v 0 0 0\nv 1000 0 0\nv 1000 1000 0\nv 0 1000 0\nv 2000 0 0\nv 2000 1000 0\n"
                    "f 1 2 3 4\nf 2 5 6 3\n")
    with pytest.warns(sspq.TriangulationWarning, match="2 polygons"):
        V, F = sspq.read_mesh(path)
    assert F.shape == (4, 3)
    # The triangles cover the two unit squares: total area 2e6 mm^2, all facing +z.
    cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert np.all(cross[:, 2] > 0)
    assert 0.5 * cross[:, 2].sum() == pytest.approx(2e6)


STRIP = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 3 1 0\n"


@pytest.mark.parametrize("faces, message", [
    # The second face (file face 1) is a hexagon with three collinear corners: its first
    # fan triangle (1, 2, 3) (triangle 2 of the triangulated mesh) is degenerate.
    ("f 1 2 6 5\nf 2 3 4 8 7 6\n",
     r"face 1 \(its fan triangle of vertices 1, 2, 3\) is degenerate"),
    # Two quads (four triangles) that touch only at vertex 5: the fans are faces 0 and 1.
    ("v 2 2 0\nv 1 2 0\nf 1 2 6 5\nf 6 7 9 10\n", r"non-manifold vertex 5: .* \(faces 0; 1\)"),
    # The third quad is flipped against the second (triangles 4, 5 against 2, 3).
    ("f 1 2 6 5\nf 2 3 7 6\nf 3 7 8 4\n", "inconsistent orientation: faces 1 and 2 "),
])
def test_errors_in_triangulated_polygons_name_the_files_faces(tmp_path, faces, message):
    path = tmp_path / "polygons.obj"
    path.write_text(STRIP + faces)
    with pytest.raises(sspq.InvalidMeshError, match=message):
        sspq.read_mesh(path)


def test_missing_file_and_unknown_format(tmp_path):
    with pytest.raises(sspq.MeshIOError, match="cannot open"):
        sspq.read_mesh(tmp_path / "missing.obj")
    with pytest.raises(sspq.MeshIOError, match="extension must be"):
        sspq.read_mesh(tmp_path / "shell.3dm")
    with pytest.raises(sspq.MeshIOError, match="extension must be"):
        sspq.write_mesh(tmp_path / "shell.3dm", OCTAHEDRON_V, OCTAHEDRON_F)
    with pytest.raises(sspq.MeshIOError, match="cannot write"):
        sspq.write_mesh(tmp_path / "no" / "such" / "folder.obj", OCTAHEDRON_V, OCTAHEDRON_F)


def test_garbage_file_is_an_io_error(tmp_path):
    path = tmp_path / "garbage.ply"
    path.write_bytes(b"\x00\x01 not a ply file")
    with pytest.raises(sspq.MeshIOError):
        sspq.read_mesh(path)


@pytest.mark.parametrize("text, message", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\nf 1 2 3\n", "face 0 uses vertex 1 twice"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nf 1 2 3\nf 3 2 4\nf 2 3 5\n",
     r"non-manifold edge \(1, 2\)"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n", "inconsistent orientation"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", "line 4: face 0 refers to vertex 7"),
])
def test_unusable_faces_are_reported_not_dropped(tmp_path, text, message):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(sspq.InvalidMeshError, match=message):
        sspq.read_mesh(path)


def test_invalid_mesh_is_not_written(tmp_path):
    path = tmp_path / "flipped.obj"
    flipped = np.array([[0, 2, 4], [2, 4, 1]])  # both traverse the edge 2 -> 4
    with pytest.raises(sspq.InvalidMeshError, match="inconsistent orientation"):
        sspq.write_mesh(path, OCTAHEDRON_V, flipped)
    assert not path.exists()


def quads_and_a_pentagon():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [2, 1, 0],
                  [3, 0, 0], [3, 1, 0], [2.5, 2, 0]], dtype=float) * 1000.0 / 3.0
    return sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3], [1, 4, 5, 2], [4, 6, 7, 8, 5]])


@pytest.mark.parametrize("extension, tolerance", [("obj", 0.0), ("off", 0.0),
                                                  ("ply", SINGLE_PRECISION)])
def test_polygon_mesh_round_trip(tmp_path, extension, tolerance):
    mesh = quads_and_a_pentagon()
    path = tmp_path / f"panels.{extension}"
    sspq.write_polygon_mesh(path, mesh)
    back = sspq.read_polygon_mesh(path)
    assert back.faces() == [[0, 1, 2, 3], [1, 4, 5, 2], [4, 6, 7, 8, 5]]
    np.testing.assert_allclose(back.V, mesh.V, rtol=0, atol=1000.0 * tolerance)
    assert back.corner_counts().tolist() == [4, 4, 5]


def test_polygons_cannot_go_to_stl(tmp_path):
    with pytest.raises(sspq.MeshIOError, match="STL holds triangles only, and face 0 has 4"):
        sspq.write_polygon_mesh(tmp_path / "panels.stl", quads_and_a_pentagon())


@pytest.mark.parametrize("faces, message", [
    ([[0, 1]], "face 0 has 2 corners"),
    ([[0, 1, 2, 3], [1, 4, 9]], "face 1 refers to vertex 9"),
])
def test_bad_polygon_meshes_are_rejected(faces, message):
    with pytest.raises(sspq.InvalidMeshError, match=message):
        sspq.PolygonMesh.from_faces(quads_and_a_pentagon().V, faces)


@pytest.mark.parametrize("faces, message", [
    ([[0, 1, 2, 1]], "face 0 uses vertex 1 twice"),
    ([[0, 1, 2], [3, 4]], "face 1 has 2 corners"),
    ([[0, 1, 9]], "face 0 refers to vertex 9"),
])
def test_python_and_helper_reject_the_same_bad_polygons(tmp_path, faces, message):
    from sspq_workbench._native import helper

    V = quads_and_a_pentagon().V
    with pytest.raises(sspq.InvalidMeshError, match=message):
        sspq.PolygonMesh.from_faces(V, faces)
    start = np.concatenate([[0], np.cumsum([len(f) for f in faces])])
    index = np.concatenate([np.asarray(f) for f in faces])
    with pytest.raises(sspq.InvalidMeshError, match=message):
        helper.write_polygon_mesh(str(tmp_path / "bad.obj"), V, start, index)
    assert not (tmp_path / "bad.obj").exists()


def test_polygon_mesh_from_an_array_and_bad_vertices():
    V = quads_and_a_pentagon().V
    mesh = sspq.PolygonMesh.from_faces(V, np.array([[0, 1, 2, 3], [1, 4, 5, 2]]))
    assert mesh.faces() == [[0, 1, 2, 3], [1, 4, 5, 2]]
    with pytest.raises(sspq.InvalidMeshError, match="vertex 2 has a NaN"):
        sspq.PolygonMesh.from_faces(np.where(np.arange(9)[:, None] == 2, np.nan, V), [[0, 1, 2]])
    with pytest.raises(sspq.InvalidMeshError, match="must be integers"):
        sspq.PolygonMesh.from_faces(V, np.array([[0, 1, 2.5]]))
    with pytest.raises(sspq.InvalidMeshError, match="no faces"):
        sspq.PolygonMesh.from_faces(V, [])
