"""The parametric Field object (sspq_workbench.freecad.field_object) and the Progress protocol, in
FreeCAD's App (no GUI): recompute on a parameter or input change, save/close/reopen, errors
and cancellation."""

import numpy as np
import pytest

from sspq_workbench.field.conjugate_field import conjugate_field
from sspq_workbench.freecad.document import make_sample_shell
from sspq_workbench.errors import Cancelled, SSPQError
from sspq_workbench.freecad.field_display import FIXED_COLOR, FREE_COLOR
from sspq_workbench.freecad.field_object import (FIELD_STAGES, compute_field, faces_of, make_field,
                                         update_field)
from sspq_workbench.mesh.freecad_mesh import FACE_COLORS_PROPERTY
from sspq_workbench.progress import CallbackProgress, Progress


def test_progress_reports_stages_and_cancels():
    seen = []
    progress = CallbackProgress(lambda stage, fraction: seen.append((stage, round(fraction, 3))))
    with progress.run(["a", "b"]):
        progress.stage("a")
        progress.update(0.5)
        progress.stage("b")
    assert seen == [("a", 0.0), ("a", 0.25), ("b", 0.5), ("b", 1.0)]
    progress = Progress()
    progress.start(["a"])
    progress.cancel()
    with pytest.raises(Cancelled, match="cancelled by the user"):
        progress.stage("a")
    assert issubclass(Cancelled, SSPQError)


def test_reporter_is_throttled_and_says_when_to_stop():
    progress = Progress()
    progress.start(["solve"])
    progress.stage("solve")
    report = progress.reporter(min_interval=3600.0)
    assert report(0.1) and report(0.2)
    assert [f for _, f in progress.history] == [0.0, 0.1]   # the second call was throttled
    progress.cancel()
    assert report(0.3) is False


def test_compute_field_matches_conjugate_field():
    from sspq_workbench.samples import sample

    V, F = sample("square", faces=1500)
    progress = Progress()
    with progress.run(FIELD_STAGES):
        staged = compute_field(V, F, progress=progress)
    assert [s for s, _ in progress.history][:2] == ["curvature", "field"]
    direct = conjugate_field(V, F)
    np.testing.assert_array_equal(staged.free, direct.free)
    assert np.abs(np.einsum("ij,ij->i", staged.u, direct.u)).min() > 0.999
    np.testing.assert_array_equal(staged.singular_vertices, direct.singular_vertices)


def test_cancel_between_stages_leaves_the_document_as_it_was(doc):
    shell = make_sample_shell(doc, "dome", faces=1500)
    doc.recompute()
    before = [o.Name for o in doc.Objects]
    progress = CallbackProgress(should_cancel=lambda: progress.current == "curvature")
    with pytest.raises(Cancelled, match="during curvature"):
        make_field(doc, shell, progress=progress)
    assert [o.Name for o in doc.Objects] == before


def _field_state(field):
    return (len(field.Shape.Edges), len(field.Shape.Solids), list(field.FreeFaces),
            list(field.SingularIndices), field.Mode, field.Eps)


def test_field_object_recomputes_and_survives_reopening(tmp_path, freecad):
    doc = freecad.newDocument("SSPQFieldReopen")   # closed and reopened here
    shell = make_sample_shell(doc, "square", faces=2000)
    doc.recompute()
    field = make_field(doc, shell, eps=1.5)
    faces = faces_of(field)
    assert len(faces) == 1
    m = shell.Mesh.CountFacets
    assert field.SegmentCount == m and len(field.Shape.Edges) >= 2 * m
    assert len(field.Shape.Solids) == field.SingularityCount > 0
    assert 0 < sum(field.FreeFaces) < m
    free = np.array(field.FreeFaces, bool)
    colors = np.array(getattr(faces[0], FACE_COLORS_PROPERTY))[:, :3]
    np.testing.assert_allclose(colors, np.where(free[:, None], FREE_COLOR, FIXED_COLOR),
                               atol=1e-6)
    assert "faces" in field.Summary and "free" in field.Summary

    # A parameter changes: the field and its faces recompute.
    field.Eps = 1.0   # every face fixed
    doc.recompute()
    assert sum(field.FreeFaces) == 0
    assert np.allclose(np.array(getattr(faces[0], FACE_COLORS_PROPERTY))[:, :3], FIXED_COLOR,
                       atol=1e-6)
    field.Eps = 1.5
    field.Mode = "principal"
    doc.recompute()
    assert field.Mode == "principal"

    # The input changes: the field follows it.
    from sspq_workbench.mesh.freecad_mesh import arrays_to_mesh
    from sspq_workbench.samples import sample
    V, F = sample("square", faces=1200)
    shell.Mesh = arrays_to_mesh(V, F)
    shell.touch()   # setting a Mesh::Feature's Mesh does not mark it changed (0.20.2)
    doc.recompute()
    assert field.SegmentCount == len(F) and len(field.FreeFaces) == len(F)
    assert faces[0].Mesh.CountFacets == len(F)

    # Save, close, reopen, recompute: the same object and results.
    before = _field_state(field)
    path = str(tmp_path / "field.FCStd")
    doc.saveAs(path)
    freecad.closeDocument(doc.Name)
    reopened = freecad.openDocument(path)
    try:
        again = reopened.getObject("Field")
        assert again.Proxy.Type == "SSPQ::Field"
        assert again.Source.Name == "square"
        assert _field_state(again) == before
        again.touch()
        reopened.recompute()
        assert _field_state(again) == before
        assert faces_of(again)[0].Mesh.CountFacets == len(F)
        again.Eps = 1.0
        reopened.recompute()
        assert sum(again.FreeFaces) == 0
    finally:
        freecad.closeDocument(reopened.Name)


def test_errors_are_one_line_and_keep_the_object(doc, capfd):
    shell = make_sample_shell(doc, "dome", faces=1000)
    doc.recompute()
    field = make_field(doc, shell)
    field.Eps = 0.5   # below 1: refused
    doc.recompute()
    assert field.Summary.startswith("error: eps must be")
    assert len(field.Shape.Edges) > 0    # the previous shape is kept
    with pytest.raises(ValueError):
        update_field(field)
    with pytest.raises(ValueError, match="unknown field mode"):
        make_field(doc, shell, mode="diagonal")
    with pytest.raises(SSPQError, match="needs a mesh object"):
        make_field(doc, field)
