"""Conversion between (V, F) arrays and FreeCAD meshes, in FreeCAD's App (no GUI)."""

import numpy as np
import pytest

from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.mesh.freecad_mesh import (FACE_COLORS_PROPERTY, add_mesh_object,
                                         arrays_to_mesh, mesh_to_arrays, set_face_colors)

# A 4 x 3 grid of vertices split into 12 triangles, with coordinates that are float32
# numbers (FreeCAD stores points in single precision, so only those round-trip exactly).
_u, _v = np.meshgrid(np.arange(4) * 0.75, np.arange(3) * 1.25, indexing="ij")
GRID_V = np.column_stack([_u.ravel(), _v.ravel(), (0.5 * _u * _v).ravel() - 3.0])
_i = np.arange(12).reshape(4, 3)
_a, _b, _c, _d = _i[:-1, :-1].ravel(), _i[1:, :-1].ravel(), _i[1:, 1:].ravel(), _i[:-1, 1:].ravel()
GRID_F = np.concatenate([np.column_stack([_a, _b, _d]), np.column_stack([_b, _c, _d])])


def test_round_trip_is_exact(freecad):
    V, F = mesh_to_arrays(arrays_to_mesh(GRID_V, GRID_F))
    assert V.dtype == np.float64 and F.dtype == np.int32
    np.testing.assert_array_equal(V, GRID_V)
    np.testing.assert_array_equal(F, GRID_F)


def test_round_trip_rounds_to_single_precision(freecad):
    rng = np.random.default_rng(7)
    V = rng.uniform(-5000.0, 5000.0, size=GRID_V.shape)
    W, _ = mesh_to_arrays(arrays_to_mesh(V, GRID_F))
    np.testing.assert_array_equal(W, V.astype(np.float32).astype(np.float64))


def test_mesh_keeps_every_face_in_order(freecad):
    # Three faces on the edge (0, 1), a duplicate face and an unused vertex: FreeCAD's
    # Mesh.Mesh((points, facets)) would drop all the non-manifold faces.
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [1, 1, 0], [9, 9, 9]],
                 dtype=float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 5, 2], [1, 5, 2]])
    mesh = arrays_to_mesh(V, F)
    assert (mesh.CountPoints, mesh.CountFacets) == (7, 5)
    W, G = mesh_to_arrays(mesh)
    np.testing.assert_array_equal(W, V)
    np.testing.assert_array_equal(G, F)


def test_add_mesh_object(doc):
    obj = add_mesh_object(doc, GRID_V, GRID_F, "Shell", label="My shell")
    doc.recompute()
    assert obj.TypeId == "Mesh::Feature"
    assert obj in doc.Objects
    assert (obj.Name, obj.Label) == ("Shell", "My shell")
    assert obj.Mesh.CountFacets == len(GRID_F)
    V, F = mesh_to_arrays(obj)
    np.testing.assert_array_equal(V, GRID_V)
    np.testing.assert_array_equal(F, GRID_F)
    second = add_mesh_object(doc, GRID_V, GRID_F, "Shell")
    assert second.Name != "Shell" and second.Label == second.Name


def test_mesh_to_arrays_applies_the_placement(doc, freecad):
    obj = add_mesh_object(doc, GRID_V, GRID_F, "Moved")
    obj.Placement.Base = freecad.Vector(100.0, 0.0, 0.0)
    doc.recompute()
    V, _ = mesh_to_arrays(obj)
    np.testing.assert_array_equal(V, GRID_V + [100.0, 0.0, 0.0])


def test_mesh_feature_python_is_a_mesh(doc):
    obj = doc.addObject("Mesh::FeaturePython", "Scripted")
    obj.Mesh = arrays_to_mesh(GRID_V, GRID_F)
    np.testing.assert_array_equal(mesh_to_arrays(obj)[1], GRID_F)


def test_not_a_mesh_names_the_type_given(doc):
    box = doc.addObject("Part::Box", "Box")
    with pytest.raises(InvalidMeshError, match=r"Mesh::Feature object, got Part::Box 'Box'"):
        mesh_to_arrays(box)
    with pytest.raises(InvalidMeshError, match="got str"):
        mesh_to_arrays("dome.obj")
    with pytest.raises(InvalidMeshError, match="got ndarray"):
        mesh_to_arrays(GRID_V)


def test_empty_mesh_is_invalid(freecad):
    import Mesh

    with pytest.raises(InvalidMeshError, match="no vertices"):
        mesh_to_arrays(Mesh.Mesh())


def test_invalid_arrays_never_reach_freecad(freecad):
    with pytest.raises(InvalidMeshError, match="face 0 refers to vertex 12"):
        arrays_to_mesh(GRID_V, [[0, 1, 12]])
    with pytest.raises(InvalidMeshError, match="NaN"):
        arrays_to_mesh(np.where(GRID_V == 0.0, np.nan, GRID_V), GRID_F)
    with pytest.raises(InvalidMeshError, match=r"shape \(m, 3\)"):
        arrays_to_mesh(GRID_V, [[0, 1, 2, 3]])


def test_set_face_colors_stores_one_colour_per_face(doc):
    obj = add_mesh_object(doc, GRID_V, GRID_F, "Coloured")
    doc.recompute()
    rgb = np.linspace(0.0, 1.0, 3 * len(GRID_F)).reshape(-1, 3)
    set_face_colors(obj, rgb)
    stored = np.array(getattr(obj, FACE_COLORS_PROPERTY))
    assert stored.shape == (len(GRID_F), 4)  # FreeCAD adds a transparency channel
    np.testing.assert_allclose(stored[:, :3], rgb, atol=1e-6)
    # The colours are an output: setting them must not ask for a recompute, which would
    # redraw the mesh in its plain colour.
    assert "Touched" not in obj.State
    set_face_colors(obj, rgb[::-1])  # a second call reuses the property
    np.testing.assert_allclose(np.array(getattr(obj, FACE_COLORS_PROPERTY))[:, :3], rgb[::-1],
                               atol=1e-6)


def test_set_face_colors_checks_the_count(doc):
    obj = add_mesh_object(doc, GRID_V, GRID_F, "Coloured")
    with pytest.raises(InvalidMeshError, match=r"expected 12 colours .* got shape \(11, 3\)"):
        set_face_colors(obj, np.zeros((11, 3)))
    with pytest.raises(InvalidMeshError, match="Mesh::Feature document object"):
        set_face_colors(obj.Mesh, np.zeros((12, 3)))
