"""The reproducers of issue 14, each a test: hostile files and arguments that crashed,
hung, raised a traceback or answered wrongly, and now give a clean error (or the right
answer). The whole corpus is tests/fuzz (make fuzz); test_fuzz_subset.py runs its fast part."""

import json
import math
import struct

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench import cli
from sspq_workbench.json_output import dumps_json, json_safe, write_json

PLY_HEADER = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n")
PLY = PLY_HEADER + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
STL = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
       "endloop\nendfacet\nendsolid t\n")


def written(tmp_path, name, content):
    path = tmp_path / name
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    return path


def small_dome():
    return sspq.sample("dome", faces=300)


# --- readers that refuse ---

@pytest.mark.parametrize("count", [str(2 ** 64 // 3 + 1), "2000000000", str(2 ** 63 - 1)])
def test_off_vertex_counts_the_file_cannot_hold_are_refused(tmp_path, count):
    # 2^64 / 3 overflowed 3 * nv and corrupted the heap; 2e9 ended in std::bad_alloc.
    path = written(tmp_path, "counts.off", f"OFF\n{count} 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with pytest.raises(sspq.MeshIOError, match=f"line 2: the header says {count} vertices"):
        sspq.read_mesh(path)


@pytest.mark.parametrize("count, message", [("4000000000", "more than the"),
                                            ("-3", "is negative")])
def test_ply_vertex_counts_the_file_cannot_hold_are_refused(tmp_path, count, message):
    path = written(tmp_path, "counts.ply", PLY.replace("vertex 3", f"vertex {count}"))
    with pytest.raises(sspq.MeshIOError, match=message):
        sspq.read_mesh(path)


@pytest.mark.parametrize("text", [PLY_HEADER + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", PLY[:16]])
def test_ply_without_end_header_is_an_error_not_a_hang(tmp_path, text):
    with pytest.raises(sspq.MeshIOError, match="no 'end_header' line"):
        sspq.read_mesh(written(tmp_path, "no_end.ply", text))


@pytest.mark.parametrize("line, message", [
    ("vertex nan 0 0", r"line 4: x 'nan' is not a finite number"),
    ("vertex a b c", r"line 4: x 'a' is not a number")])
def test_stl_nan_and_letters_are_errors_naming_the_line(tmp_path, line, message):
    path = written(tmp_path, "bad.stl", STL.replace("vertex 0 0 0", line))
    with pytest.raises(sspq.MeshIOError, match=message):
        sspq.read_mesh(path)


def test_truncated_ply_and_stl_are_errors_not_meshes_with_faces_missing(tmp_path):
    V, F = small_dome()
    for name in ("shell.ply", "shell.stl"):
        whole = tmp_path / name
        sspq.write_mesh(whole, V, F)
        data = whole.read_bytes()
        cut = written(tmp_path, "cut_" + name, data[:-len(data) // 5])
        with pytest.raises(sspq.MeshIOError, match="truncated"):
            sspq.read_mesh(cut)


def test_binary_ply_reads_in_double_precision(tmp_path):
    V = np.array([[0.1 + 0.2, 0, 0], [1, 0, 0], [0, 1, 1e-17]])
    header = PLY_HEADER.replace("ascii", "binary_big_endian").replace("float", "double")
    data = header.encode() + b"end_header\n" + struct.pack(">9d", *V.ravel()) + \
        struct.pack(">B3i", 3, 0, 1, 2)
    back, faces = sspq.read_mesh(written(tmp_path, "be.ply", data))
    assert np.array_equal(back, V) and faces.tolist() == [[0, 1, 2]]


@pytest.mark.parametrize("extension", ["off", "obj", "ply", "stl"])
def test_random_bytes_give_an_error_with_a_message(tmp_path, extension):
    rng = np.random.default_rng(14)
    for size in (0, 16, 84, 2000):
        path = written(tmp_path, "random." + extension, rng.bytes(size))
        with pytest.raises((sspq.MeshIOError, sspq.InvalidMeshError)) as error:
            sspq.read_mesh(path)
        assert str(error.value).startswith(f"'{path}'") or f"'{path}'" in str(error.value)


# --- indices and arguments ---

def test_face_index_2_to_the_32_is_an_error_naming_the_face_not_vertex_0():
    V, F = small_dome()
    F = F.astype(np.int64)
    F[7, 1] = 2 ** 32
    with pytest.raises(sspq.InvalidMeshError, match="face 7 refers to vertex 4294967296"):
        sspq.check_self_supporting(V, F)
    with pytest.raises(sspq.InvalidMeshError, match="face 7 refers to vertex 4294967296"):
        sspq.PolygonMesh.from_faces(V, [list(f) for f in F])
    from sspq_workbench._native import helper
    mesh = sspq.PolygonMesh.from_faces(*small_dome())
    with pytest.raises(sspq.InvalidMeshError, match=r"\(face 7\) is 4294967296"):
        helper.polygon_planes(mesh.V, mesh.start, np.where(np.arange(len(mesh.index)) == 22,
                                                           np.int64(2 ** 32),
                                                           mesh.index.astype(np.int64)))


def test_empty_supports_and_huge_supports_file_indices_are_clean_errors(tmp_path, capsys):
    V, F = small_dome()
    with pytest.raises(sspq.InvalidMeshError, match="no vertex is supported"):
        sspq.check_self_supporting(V, F, supports=[])
    mesh = tmp_path / "dome.obj"
    sspq.write_mesh(mesh, V, F)
    supports = written(tmp_path, "supports.txt", f"0 1 {10 ** 30}\n")
    assert cli.main(["check", str(mesh), "--supports-file", str(supports)]) == 2
    assert f"supported vertex {10 ** 30} does not exist" in capsys.readouterr().err


@pytest.mark.parametrize("density", [math.nan, 0.0, -2400.0, math.inf])
def test_density_nan_or_zero_is_refused(density):
    with pytest.raises(ValueError, match="density must be a positive number"):
        sspq.check_self_supporting(*small_dome(), density=density)


def test_bad_progress_and_weights_are_type_errors():
    V, F = small_dome()
    with pytest.raises(TypeError, match="progress must be None or a sspq_workbench.progress"):
        sspq.conjugate_field(V, F, progress=lambda fraction: True)
    with pytest.raises(TypeError, match="progress must be None"):
        sspq.remesh(V, F, panel_size=1000.0, progress="yes")
    quads = sspq.PolygonMesh.from_faces(V, F)
    with pytest.raises(TypeError, match="weights must be a PlanarizeWeights, got NoneType"):
        sspq.planarize(quads, V, F, weights=None)


@pytest.mark.parametrize("source", [42, object(), np.zeros((3, 3))])
def test_convert_of_something_that_is_not_a_mesh_is_a_type_error(tmp_path, source):
    with pytest.raises(TypeError, match="source must be a mesh file path, a \\(V, F\\) pair"):
        sspq.convert(source, tmp_path)


def test_convert_summary_with_undefined_measures_prints_without_a_type_error(
        monkeypatch, tmp_path, capsys):
    """`convert --split-distance 1e-9` splits every panel: no quads, so gamma and phi are
    null in report.json; printing the summary raised a TypeError after every file was
    written."""
    import sys
    convert_module = sys.modules["sspq_workbench.convert"]

    summary = {"panels": 10, "panel_size_mm": 2000.0, "within_tolerance": 10,
               "tolerance_mm": 1e-300, "max_deviation_mm": 0.0, "gamma": None, "phi": None,
               "max_distance_mm": None, "max_facet_distance_mm": None, "surface": "smooth",
               "quads": 0, "glass_area_m2": 1.0, "glass_mass_kg": 25.0,
               "cut_sheets": {"sheets": 1, "sheet_size_mm": [6000.0, 3210.0],
                              "utilisation": 0.5, "oversize_panels": [], "margin_mm": 20.0},
               "split_panels": list(range(10)), "split_distance_mm": 1e-9,
               "split_reasons": dict.fromkeys(range(10), "distance"), "less_flat_panels": {},
               "self_support": {key: {"self_supporting": False, "max_rel_residual": None}
                                for key in ("input", "panels", "panels_as_plates")},
               "timings_s": dict.fromkeys(("read", "remesh", "fabricate", "self_support"), 0.1)}

    class Result:
        files = {"json": str(tmp_path / "report.json")}

    Result.summary = summary
    monkeypatch.setattr(convert_module, "convert", lambda *args, **kwargs: Result)
    assert cli.main(["convert", "-o", str(tmp_path), "--split-distance", "1e-9"]) == 0
    out = capsys.readouterr().out
    assert "gamma n/a, phi n/a" in out and "10 panels split into triangles" in out
    assert "(10 distance; report.json, split_reasons)" in out


# --- scale: relative units or clear errors ---

def test_curvature_is_finite_and_scales_from_1e_minus_84_to_1e100():
    V, F = small_dome()
    reference = sspq.curvature(V, F, method="rusinkiewicz")
    for scale in (1e-84, 1e100):
        for method in ("rusinkiewicz", "paper"):
            k1, k2, _d1, _d2 = sspq.curvature(V * scale, F, method=method)
            assert np.all(np.isfinite(k1)) and np.all(np.isfinite(k2))
        k1, k2, _d1, _d2 = sspq.curvature(V * scale, F, method="rusinkiewicz")
        np.testing.assert_allclose(k2 * scale, reference.k2, rtol=1e-9,
                                   atol=1e-12 * np.abs(reference.k2).max())


def test_a_tiny_or_huge_healthy_dome_is_not_called_degenerate():
    from sspq_workbench._native import helper
    V, F = small_dome()
    for scale in (1e-84, 1e-150, 1e150):
        assert helper.validate_mesh(V * scale, F)["boundary_edges"] > 0


@pytest.mark.parametrize("scale, message", [(1e156, r"the shell is 1(\.\d+)?e\+160 mm across"),
                                            (1e-84, r"the shell is 1(\.\d+)?e-80 mm across")])
def test_convert_of_a_shell_out_of_any_real_size_names_the_size(tmp_path, scale, message):
    V, F = small_dome()
    with pytest.raises(ValueError, match=message):
        sspq.convert((V * scale, F), tmp_path)


# --- strict JSON ---

def refuse(constant):
    raise AssertionError(f"JSON constant {constant}")


def test_json_output_has_null_with_a_reason_for_nan_and_infinity(tmp_path):
    value = {"gamma": math.nan, "limit": np.float64(np.inf), "ok": np.float32(1.5),
             "per_panel": np.array([1.0, np.nan, -np.inf]), "nested": [{"phi": -math.inf}],
             "count": np.int64(3), "flag": np.bool_(True)}
    text = dumps_json(value)
    data = json.loads(text, parse_constant=refuse)
    assert data["gamma"] is None and data["gamma_null_reason"].startswith("NaN")
    assert data["limit"] is None and data["limit_null_reason"] == "+infinite"
    assert data["ok"] == 1.5 and data["count"] == 3 and data["flag"] is True
    assert data["per_panel"] == [1.0, None, None]
    assert data["per_panel_null_reason"].startswith("2 entries")
    assert data["nested"] == [{"phi": None, "phi_null_reason": "-infinite"}]
    write_json(tmp_path / "x.json", value)
    assert json.loads((tmp_path / "x.json").read_text(), parse_constant=refuse) == data
    assert json_safe(1.0) == 1.0


def test_check_json_from_the_command_line_is_strict(tmp_path):
    V, F = small_dome()
    mesh, out = tmp_path / "dome.obj", tmp_path / "check.json"
    sspq.write_mesh(mesh, V, F)
    assert cli.main(["check", str(mesh), "--json", str(out)]) == 0
    json.loads(out.read_text(), parse_constant=refuse)


# --- bounded work ---

def test_a_panel_count_beyond_the_limit_is_refused_before_any_work():
    """Coordinates of 1e300 made remesh run for hours (its area overflows: inf panels); now
    they are refused for the overflow itself, and a panel size far too small for the shell
    by the panel estimate."""
    V, F = small_dome()
    with pytest.raises(sspq.InvalidMeshError, match="has a coordinate beyond 1e\\+150"):
        sspq.remesh(V * 1e296, F, panel_size=2000.0)
    with pytest.raises(sspq.ParameterisationError, match="more than the limit of 1000000"):
        sspq.remesh(V, F, panel_size=1.0)


def test_faces_missing_is_an_invalid_mesh_error_not_a_missing_freecad_module():
    V, _F = small_dome()
    with pytest.raises(sspq.InvalidMeshError,
                       match="expected a Mesh.Mesh or a Mesh::Feature object, got ndarray"):
        sspq.conjugate_field(V)


def test_self_support_summary_of_a_network_that_cannot_carry_is_strict_json():
    result = sspq.check_self_supporting(*small_dome(), max_force_density=1e-300)
    summary = json.loads(json.dumps(result.to_dict()), parse_constant=refuse)
    assert summary["theta"] is None or math.isfinite(summary["theta"])


def test_holes_sample_at_1667_mm_panels_is_remeshed_not_called_non_manifold():
    """"vertex 6 joins several separate fans": the interior quads measured alone (gamma
    over the interior) can meet at a vertex only; that subset is not the user's mesh."""
    V, F = sspq.sample("holes", faces=1000)
    result = sspq.remesh(V, F, panel_size=1667.0)
    assert result.measures["interior_quads"] > 0
    assert math.isfinite(result.measures["gamma_interior"])
