"""The document factories that the commands and console scripts share, in FreeCAD's App."""

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench.freecad import document
from sspq_workbench.errors import InvalidMeshError, MeshIOError
from sspq_workbench.mesh.freecad_mesh import FACE_COLORS_PROPERTY, add_mesh_object, mesh_to_arrays


def test_make_sample_shell_adds_the_sample(doc):
    obj = document.make_sample_shell(doc, "dome", faces=4000)
    V, F = sspq.sample("dome", faces=4000)
    assert obj.TypeId == "Mesh::Feature" and obj.Label == "dome"
    W, G = mesh_to_arrays(obj)
    np.testing.assert_array_equal(G, F)
    np.testing.assert_allclose(W, V, rtol=1e-7)  # single precision in FreeCAD
    assert 3000 < len(F) < 5000


def test_make_imported_mesh_is_named_after_the_file(doc, tmp_path):
    V, F = sspq.sample("saddle", faces=500)
    path = tmp_path / "saddle shell.off"
    sspq.write_mesh(path, V, F)
    obj = document.make_imported_mesh(doc, path)
    assert obj.Label == "saddle shell"
    np.testing.assert_array_equal(mesh_to_arrays(obj)[1], F)


def test_make_imported_mesh_reports_a_missing_file(doc, tmp_path):
    with pytest.raises(MeshIOError, match="missing.obj"):
        document.make_imported_mesh(doc, tmp_path / "missing.obj")
    assert doc.Objects == []


@pytest.mark.parametrize("quantity", sorted(document.CURVATURE_QUANTITIES))
def test_color_by_curvature(doc, quantity):
    obj = document.make_sample_shell(doc, "dome", faces=2000)
    summary = document.color_by_curvature(obj, quantity, method="ring")
    faces = obj.Mesh.CountFacets
    assert summary.faces == faces and summary.label == "dome"
    assert len(getattr(obj, FACE_COLORS_PROPERTY)) == faces
    k1, k2, _, _ = sspq.curvature(*mesh_to_arrays(obj), method="ring")
    np.testing.assert_array_equal(summary.k1, k1)
    np.testing.assert_array_equal(summary.k2, k2)
    line = summary.report_line()
    assert "\n" not in line
    assert line.startswith(f"dome: {faces} faces; min/median/max k1 ")
    assert f"{np.median(k1):.3g}" in line and f"{k2.max():.3g}" in line and "1/mm" in line


def test_color_by_curvature_rejects_a_part(doc):
    box = doc.addObject("Part::Box", "Box")
    with pytest.raises(InvalidMeshError, match="Part::Box"):
        document.color_by_curvature(box)


def test_mean_curvature_colours_are_symmetric_about_zero():
    k = np.linspace(-2.0, 1.0, 101)
    rgb, (low, high) = document.curvature_face_colors(k, k, "mean")
    assert rgb.shape == (101, 3) and np.all((0 <= rgb) & (rgb <= 1))
    assert low == -high and high == pytest.approx(np.quantile(np.abs(k), 0.98))
    zero = document.curvature_face_colors([0.0, -high, high], [0.0, -high, high], "mean")[0]
    # coolwarm: near-white in the middle, blue below, red above
    assert np.ptp(zero[0]) < 0.2 and zero[1, 2] > zero[1, 0] and zero[2, 0] > zero[2, 2]


def test_anisotropy_colours_start_at_zero():
    k1 = np.zeros(50)
    k2 = np.linspace(0.0, 1.0, 50)
    rgb, (low, high) = document.curvature_face_colors(k1, k2, "anisotropy")
    assert low == 0.0 and high == pytest.approx(np.quantile(k2, 0.98))
    assert not np.allclose(rgb[0], rgb[-1])


def test_constant_curvature_gets_the_middle_colour():
    rgb, scale = document.curvature_face_colors(np.ones(5), np.ones(5), "anisotropy")
    assert scale == (0.0, 0.0)
    np.testing.assert_array_equal(rgb, np.repeat(rgb[:1], 5, axis=0))


def test_unknown_quantity():
    with pytest.raises(ValueError, match="unknown curvature quantity 'gauss'"):
        document.curvature_face_colors([0.0], [0.0], "gauss")


def test_add_mesh_object_then_color(doc):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.5]], dtype=float)
    F = np.array([[0, 1, 2], [2, 1, 3]])
    obj = add_mesh_object(doc, V, F, "Pair")
    summary = document.color_by_curvature(obj, "mean", method="ring")
    assert summary.faces == 2 and len(getattr(obj, FACE_COLORS_PROPERTY)) == 2
