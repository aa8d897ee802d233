"""The parametric remesh object (sspq_workbench.freecad.remesh_object) and the panels made from it
(panel_object.make_panels), in FreeCAD's App (no GUI): recompute of the chain on a
parameter or input change, save/close/reopen, errors and cancellation."""

import numpy as np
import pytest

from sspq_workbench.freecad.document import make_sample_shell
from sspq_workbench.errors import Cancelled, SSPQError
from sspq_workbench.mesh.freecad_mesh import arrays_to_mesh, mesh_to_arrays
from sspq_workbench.freecad.panel_object import input_quads, make_panels, output_quads
from sspq_workbench.progress import CallbackProgress, Progress
from sspq_workbench.remesh.remesh import STAGES, remesh
from sspq_workbench.freecad.remesh_object import (REMESH_TYPE, default_panel_size,
                                          estimated_panel_count, make_remesh, remesh_quads,
                                          shell_area)


@pytest.fixture
def dome(doc):
    shell = make_sample_shell(doc, "dome", faces=2000)
    doc.recompute()
    return shell


def test_remesh_object_holds_the_remesh_of_its_shell(doc, dome):
    progress = Progress()
    obj = make_remesh(doc, dome, panel_size=800.0, progress=progress)
    assert list(dict.fromkeys(s for s, _ in progress.history if s)) == list(STAGES)
    V, F = mesh_to_arrays(dome)
    direct = remesh(V, F, panel_size=800.0)
    quads = remesh_quads(obj)
    np.testing.assert_allclose(quads.V, direct.quads.V, atol=1e-9)
    np.testing.assert_array_equal(quads.start, direct.quads.start)
    np.testing.assert_array_equal(quads.index, direct.quads.index)
    m = direct.measures
    assert (obj.Quads, obj.OtherFaces) == (m["quads"], m["other_faces"])
    assert 120 <= obj.Quads + obj.OtherFaces <= 180   # area / h^2 = 151
    assert obj.Gamma == pytest.approx(m["gamma"]) and 0 < obj.Gamma < 0.01
    assert obj.Phi == pytest.approx(m["phi"])
    assert obj.MaxDistance.Value == pytest.approx(m["max_distance"], abs=1e-9)
    assert obj.GammaInterior == pytest.approx(m["gamma_interior"], rel=1e-12)
    assert len(obj.Shape.Faces) == quads.face_count
    assert obj.Shape.isValid()
    assert obj.Status.startswith(f"dome: {obj.Quads} quads and {obj.OtherFaces} other panels "
                                 "at 800 mm (conjugate field")
    assert "Invalid" not in obj.State and "Touched" not in obj.State


def test_panel_size_and_input_changes_recompute_the_chain(doc, dome):
    obj = make_remesh(doc, dome, panel_size=800.0)
    # No splitting for distance (test_panels checks that): one panel per remesh face, but
    # for a panel or two the planariser may stall on and split (a 9 mm twisted quad here).
    panels = make_panels(doc, obj, thickness=10.0, gap=0.0, tolerance=0.5, split_distance=1e6)
    count = input_quads(panels).face_count
    assert count == obj.Quads + obj.OtherFaces
    assert len(panels.Shape.Solids) == output_quads(panels).face_count <= count + 4
    # Planarised from deviations of about 25 mm to about the tolerance (the planariser
    # can stall a little above it: its Status says so).
    assert panels.Source == obj and panels.Status.startswith("planarisation: ")
    assert max(panels.Deviation) < 0.1 * obj.MaxProjection.Value
    obj.PanelSize = 1200.0
    doc.recompute()
    assert 55 <= obj.Quads + obj.OtherFaces <= 85   # area / h^2 = 67
    assert input_quads(panels).face_count == obj.Quads + obj.OtherFaces < count
    assert len(panels.Shape.Solids) == output_quads(panels).face_count
    np.testing.assert_array_equal(input_quads(panels).start, remesh_quads(obj).start)
    obj.Field = "principal"
    doc.recompute()
    assert "principal field" in obj.Status
    obj.Alignment = 100.0   # a smoother field: the remesh of that field
    doc.recompute()
    V, F = mesh_to_arrays(dome)
    direct = remesh(V, F, panel_size=1200.0, field="principal", alignment=100.0)
    assert "alignment 100," in obj.Status
    np.testing.assert_array_equal(remesh_quads(obj).index, direct.quads.index)
    # The shell changes (stretched 1.5 times in x): both follow once it is touched.
    dome.Mesh = arrays_to_mesh(V * [1.5, 1.0, 1.0], F)
    dome.touch()
    doc.recompute()
    assert remesh_quads(obj).V[:, 0].max() == pytest.approx(1.5 * V[:, 0].max(), rel=0.01)
    assert panels.Shape.BoundBox.XLength == pytest.approx(1.5 * np.ptp(V[:, 0]), rel=0.01)
    assert input_quads(panels).face_count == obj.Quads + obj.OtherFaces
    assert len(panels.Shape.Solids) == output_quads(panels).face_count


def test_remesh_and_panels_survive_save_and_reopen(freecad, doc, dome, tmp_path):
    obj = make_remesh(doc, dome, panel_size=1000.0, field="principal", eps=1.5,
                      alignment=2000.0)
    panels = make_panels(doc, obj, thickness=12.0, gap=4.0, tolerance=0.4, split_distance=1e6)
    state = (list(obj.FaceStart), list(obj.FaceCorners), obj.Status,
             len(panels.Shape.Solids))
    assert obj.Proxy.__getstate__() is None and obj.Proxy.dumps() is None
    path = tmp_path / "remesh.FCStd"
    doc.saveAs(str(path))
    copy = tmp_path / "copy.FCStd"   # opened as a second document
    copy.write_bytes(path.read_bytes())
    reopened = freecad.openDocument(str(copy))
    try:
        again = reopened.getObject(obj.Name)
        panels_again = reopened.getObject(panels.Name)
        assert again.Proxy.Type == REMESH_TYPE
        assert (again.PanelSize.Value, again.Field, again.Eps, again.Alignment) == \
            (1000.0, "principal", 1.5, 2000.0)
        assert (list(again.FaceStart), list(again.FaceCorners), again.Status,
                len(panels_again.Shape.Solids)) == state
        # Floats are saved to about 15 digits.
        assert again.Gamma == pytest.approx(obj.Gamma, rel=1e-12)
        np.testing.assert_allclose(panels_again.Deviation, panels.Deviation, rtol=1e-12)
        assert panels_again.Source == again and again.Source.Name == dome.Name
        assert (panels_again.Thickness.Value, panels_again.JointGap.Value,
                panels_again.Tolerance.Value) == (12.0, 4.0, 0.4)
        again.PanelSize = 800.0
        reopened.recompute()
        assert len(panels_again.Shape.Solids) == again.Quads + again.OtherFaces > state[3]
    finally:
        freecad.closeDocument(reopened.Name)


def test_default_panel_size_gives_about_200_panels(doc, dome):
    area = shell_area(dome)
    h = default_panel_size(area)
    assert h % 10 == 0 and estimated_panel_count(area, h) == pytest.approx(200, rel=0.05)
    obj = make_remesh(doc, dome)
    assert obj.PanelSize.Value == h
    assert 170 <= obj.Quads + obj.OtherFaces <= 230


def test_errors_leave_the_document_as_it_was(freecad, doc, dome):
    names = sorted(o.Name for o in doc.Objects)
    with pytest.raises(ValueError, match="unknown field 'diagonal'"):
        make_remesh(doc, dome, field="diagonal")
    with pytest.raises(ValueError, match="panel size must be a length in mm > 0"):
        make_remesh(doc, dome, panel_size=-5.0)
    with pytest.raises(SSPQError, match="larger than half the shell's extent"):
        make_remesh(doc, dome, panel_size=8000.0)
    stages = []
    progress = CallbackProgress(lambda stage, fraction: stages.append(stage),
                                should_cancel=lambda: "extraction" in stages)
    with pytest.raises(Cancelled, match="cancelled by the user during extraction"):
        make_remesh(doc, dome, panel_size=800.0, progress=progress)
    with pytest.raises(SSPQError, match="the panels need a remesh object"):
        make_panels(doc, dome)
    obj = make_remesh(doc, dome, panel_size=800.0)
    names.append(obj.Name)
    with pytest.raises(ValueError, match="thickness must be a length in mm > 0"):
        make_panels(doc, obj, thickness=0.0)
    assert sorted(o.Name for o in doc.Objects) == sorted(names)
    # A bad value set on the object: one line in Status, the previous panel mesh is kept.
    quads = remesh_quads(obj)
    obj.PanelSize = 8000.0
    doc.recompute()
    assert obj.Status.startswith("error: panel size 8000 is larger than half")
    np.testing.assert_array_equal(remesh_quads(obj).index, quads.index)


def test_report_and_export_of_the_panels(freecad, doc, dome, tmp_path):
    import csv
    import json

    import Part

    from sspq_workbench.fabrication.panel_export import ASSEMBLY_NAME, step_product_names
    from sspq_workbench.freecad.panel_object import export_panels, write_planarity_report

    panels = make_panels(doc, make_remesh(doc, dome, panel_size=1000.0), gap=4.0)
    count = len(panels.Shape.Solids)
    result, paths, (sheet, joint_sheet) = write_planarity_report(doc, panels,
                                                                 str(tmp_path / "report"))
    # The report planarises the same quads against the same shell: the object's panels.
    np.testing.assert_allclose(result.panels.deviation_after_mm, panels.Deviation, atol=1e-9)
    summary = json.loads((tmp_path / "report" / "report.json").read_text())
    assert summary["panels"] == count and summary["gap_mm"] == 4.0
    with open(tmp_path / "report" / "report.csv") as stream:
        assert [r["name"] for r in csv.DictReader(stream)] == list(panels.PanelNames)
    assert "<h1>Glass panels: planarity report</h1>" in open(paths["report.html"]).read()
    assert sheet.TypeId == "Spreadsheet::Sheet" and sheet.get("B2") == panels.PanelNames[0]
    with open(tmp_path / "report" / "joints.csv") as stream:
        joints = list(csv.DictReader(stream))
    assert len(joints) == len(result.joints.records()) > count
    assert joint_sheet.get("A1") == "id" and joint_sheet.get("B2") == joints[0]["panel_a"]
    assert float(joint_sheet.get("F2")) == pytest.approx(float(joints[0]["length_mm"]))

    paths = export_panels(panels, str(tmp_path / "export"))
    assert step_product_names(paths["panels.step"]) == [ASSEMBLY_NAME] + list(panels.PanelNames)
    solids = Part.read(paths["panels.step"]).Solids
    assert len(solids) == count
    assert sum(s.Volume for s in solids) == pytest.approx(panels.Shape.Volume, rel=1e-6)
    dxf = open(paths["cutsheets.dxf"]).read()
    assert all(name in dxf for name in panels.PanelNames)
    assert open(paths["cutsheets.svg"]).read().lstrip().startswith("<")
