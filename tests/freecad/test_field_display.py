"""The field shown in a FreeCAD document (App only; the colours of the GUI are checked by the
screenshot session tools/field_screenshot.py)."""

import numpy as np
import pytest

from sspq_workbench.field.conjugate_field import conjugate_field
from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.freecad.field_display import FIXED_COLOR, FREE_COLOR, add_field_objects
from sspq_workbench.mesh.freecad_mesh import FACE_COLORS_PROPERTY, mesh_to_arrays
from sspq_workbench.samples import sample


def test_field_objects_show_every_face_and_singularity(doc):
    V, F = sample("square", faces=2000)
    field = conjugate_field(V, F)
    shown = add_field_objects(doc, V, F, field, name="Field")
    doc.recompute()
    assert shown.group.TypeId == "App::DocumentObjectGroup"
    assert {o.Name for o in shown.group.Group} == {
        "FieldU", "FieldV", "FieldFaces", "FieldSingularities"}
    for lines, directions in ((shown.u_lines, field.u), (shown.v_lines, field.v)):
        edges = lines.Shape.Edges
        assert len(edges) == len(F)
        # Each segment runs along its face's direction.
        d = np.array([[*(e.Vertexes[1].Point - e.Vertexes[0].Point)] for e in edges])
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        assert np.abs((d * directions).sum(axis=1)).min() > 0.999
    np.testing.assert_array_equal(mesh_to_arrays(shown.faces)[1], F)
    colors = np.array(getattr(shown.faces, FACE_COLORS_PROPERTY))[:, :3]
    expected = np.where(field.free[:, None], FREE_COLOR, FIXED_COLOR)
    np.testing.assert_allclose(colors, expected, atol=1e-6)
    assert 0 < field.free.sum() < len(F)  # both colours are in use
    spheres = shown.singularities.Shape.Solids
    assert len(spheres) == field.singularity_count
    centres = np.array([[*s.CenterOfMass] for s in spheres])
    np.testing.assert_allclose(centres, V[field.singular_vertices], atol=1e-6 * np.ptp(V))


def test_large_meshes_show_a_sample_of_segments(doc):
    V, F = sample("dome", faces=3000)
    shown = add_field_objects(doc, V, F, conjugate_field(V, F), max_segment_faces=500)
    assert len(shown.u_lines.Shape.Edges) == len(shown.v_lines.Shape.Edges) == 500


def test_a_field_of_another_mesh_is_refused(doc):
    V, F = sample("dome", faces=2000)
    W, G = sample("dome", faces=3000)
    with pytest.raises(InvalidMeshError, match="compute it on this mesh"):
        add_field_objects(doc, W, G, conjugate_field(V, F))
    assert doc.Objects == []
