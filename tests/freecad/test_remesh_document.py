"""The remeshed panel mesh in a FreeCAD document (sspq_workbench.freecad.remesh_document)."""

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench._native import helper
from sspq_workbench.remesh.remesh import remesh
from sspq_workbench.freecad.remesh_document import add_pq_mesh


def test_add_pq_mesh_makes_one_planar_face_per_panel(doc):
    V, F = sspq.sample("lshape", faces=3000)
    quads = remesh(V, F, panel_size=800.0).quads
    obj = add_pq_mesh(doc, quads, "PQMesh")
    doc.recompute()
    assert obj.TypeId == "Part::Feature" and obj.Name == "PQMesh"
    assert len(obj.Shape.Faces) == quads.face_count == obj.Panels
    assert obj.Shape.isValid()
    # the unplanarised panels were projected onto their best-fit planes, and that is reported
    _, _, deviation = helper.polygon_planes(quads.V, quads.start, quads.index)
    assert obj.MaxProjection == pytest.approx(deviation.max()) and obj.MaxProjection > 0
    area = sum(face.Area for face in obj.Shape.Faces)
    ref = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                               axis=1).sum()
    assert abs(area / ref - 1) < 0.02
