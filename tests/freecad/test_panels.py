"""Panel solids, the panel document object, the report spreadsheet and the STEP file, in
FreeCAD's App (issue 5)."""

import json

import numpy as np
import pytest

import sspq_workbench as sspq
from lifted_quad_grids import folded_sliver, grid_triangles, lifted_quad_grid, perturb, quad_grid
from sspq_workbench.fabrication.fabrication import fabricate
from sspq_workbench.fabrication.panel_export import ASSEMBLY_NAME, export_step, step_product_names
from sspq_workbench.fabrication.panel_geometry import (panel_cuts, panel_names, panel_outlines,
                                                       panel_planes, polygon_area)
from sspq_workbench.fabrication.panel_solids import panel_solids
from sspq_workbench.fabrication.planarize import planarize
from sspq_workbench.freecad.panel_object import PROXY_TYPE, input_quads, output_quads
from sspq_workbench.freecad.panels import face_colors, make_panels, make_report_spreadsheet
from sspq_workbench.mesh.freecad_mesh import add_mesh_object, mesh_to_arrays
from sspq_workbench.mesh.reference_surface import reference_surface


@pytest.fixture(scope="module")
def dome_case():
    V, F = sspq.sample("dome", faces=3000)
    return perturb(lifted_quad_grid(V, F, 900.0), 1.0, seed=6), V, F


def solid_thickness(solid):
    """Distance between the solid's two largest (parallel) faces."""
    faces = sorted(solid.Faces, key=lambda f: f.Area)[-2:]
    a, b = faces
    n = a.Surface.Axis
    return abs((b.CenterOfMass - a.CenterOfMass).dot(n))


def test_step_has_one_valid_named_solid_per_panel(freecad, dome_case, tmp_path):
    import Part

    quads, V, F = dome_case
    result = fabricate(quads, V, F, out_dir=tmp_path, thickness=12.0, gap=4.0)
    step = tmp_path / "panels.step"
    assert result.files["step"] == str(step)
    names = panel_names(result.mesh.face_count)
    assert step_product_names(step) == [ASSEMBLY_NAME] + names
    shape = Part.read(str(step))
    assert len(shape.Solids) == result.mesh.face_count
    cuts = result.cuts
    for f, (solid, outline) in enumerate(zip(shape.Solids, result.outlines)):
        assert solid.isValid()
        assert len(solid.Faces) == len(outline) + 2
        assert all(face.Surface.TypeId == "Part::GeomPlane" for face in solid.Faces)
        assert solid_thickness(solid) == pytest.approx(12.0, rel=1e-6)
        # a prismatoid: V = h / 6 (A_bottom + 4 A_middle + A_top)
        bottom, top = cuts.bottom[f], cuts.top[f]
        areas = [polygon_area(p) for p in (bottom, (bottom + top) / 2, top)]
        assert solid.Volume == pytest.approx(12.0 / 6 * (areas[0] + 4 * areas[1] + areas[2]),
                                             rel=1e-6)
    summary = json.loads((tmp_path / "report.json").read_text())
    assert "step" in summary["timings_s"]
    # the solids OCCT reads are the panel solids made in memory, corner for corner
    for read, made in zip(shape.Solids, panel_solids(result.planes, cuts)):
        assert [len(f.Edges) for f in read.Faces] == [len(f.Edges) for f in made.Faces]
        np.testing.assert_allclose([v.Point for v in read.Vertexes],
                                   [v.Point for v in made.Vertexes], rtol=0, atol=1e-9)
        assert read.Volume == pytest.approx(made.Volume, rel=1e-12)


def test_panel_solids_lie_on_the_panel_planes(freecad, dome_case):
    quads, V, F = dome_case
    planes = panel_planes(quads)
    solids = panel_solids(planes, panel_cuts(quads, planes, gap=0.0, thickness=8.0))
    for f, solid in enumerate(solids):
        bottom = min(solid.Faces, key=lambda face: face.CenterOfMass.dot(
            freecad.Vector(*planes.normal[f])))
        for vertex in bottom.Vertexes:
            p = np.array([vertex.X, vertex.Y, vertex.Z])
            assert abs((p - planes.origin[f]) @ planes.normal[f]) < 1e-9
        # The glass lies on the side the normal points to (the bevels move the centre of
        # mass off mid-thickness by far less than the thickness).
        assert (np.array(solid.CenterOfMass) - planes.origin[f]) @ planes.normal[f] == \
            pytest.approx(4.0, rel=0.05)


@pytest.mark.parametrize("gap", [0.0, 10.0])
def test_neighbouring_panel_solids_never_overlap(freecad, dome_case, gap):
    # OCCT's boolean common of every pair of neighbouring solids has no volume, on the
    # dome's panels (folded 3 to 6 degrees at the joints) with 40 mm glass, on two
    # panels folded 30 degrees and on a sliver cut square beside its neighbour (flush at a
    # gap: its neighbour keeps its half).
    quads, V, F = dome_case
    for mesh in (quads, folded_pair(30.0), folded_sliver(12.0)):
        planes = panel_planes(mesh)
        cuts = panel_cuts(mesh, planes, gap=gap, thickness=40.0)
        solids = panel_solids(planes, cuts)
        pairs = {tuple(sorted((f, g))) for f, g in zip(
            np.repeat(np.arange(mesh.face_count), mesh.corner_counts()), cuts.neighbour)
            if g >= 0}
        assert len(pairs) >= 1
        flush = {int(name[1:]) for name in cuts.flush_panels}
        for f, g in sorted(pairs):
            assert solids[f].common(solids[g]).Volume < 1e-6, (f, g)
            if gap > 0:
                width = gap / 2 if flush & {f, g} else gap
                assert solids[f].distToShape(solids[g])[0] >= width * 0.999


def folded_pair(fold_deg):
    drop = 1000.0 * np.tan(np.radians(fold_deg))
    V = np.array([[0, 0, 0], [1000, 0, 0], [1000, 800, 0], [0, 800, 0],
                  [2000, 0, -drop], [2000, 800, -drop]], float)
    return sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3], [1, 4, 5, 2]])


def test_panel_object_recomputes_and_survives_save(freecad, doc, dome_case, tmp_path):
    quads, V, F = dome_case
    shell = add_mesh_object(doc, V, F, "shell")
    obj = make_panels(doc, quads, source=shell, thickness=10.0, gap=0.0, tolerance=0.5,
                      split_distance=1e6)
    assert obj.TypeId == "Part::FeaturePython"
    assert len(obj.Shape.Solids) == quads.face_count
    assert max(obj.Deviation) <= 0.5
    assert "reached the tolerance" in obj.Status
    assert obj.PanelNames == panel_names(quads.face_count)
    np.testing.assert_array_equal(input_quads(obj).V, quads.V)
    # A limit of 10 mm (half the default span / 500, within which these panels stay)
    # splits the panels whose planar corners would end farther from the shell; raising it
    # again brings the quads back.
    obj.SplitDistance = 10.0
    doc.recompute()
    # The object's reference: the smooth surface of the shell as FreeCAD stores it (float32).
    reference = reference_surface(*mesh_to_arrays(shell), float(np.median(quads.edge_lengths())))
    split = planarize(quads, reference.V, reference.F, tolerance=0.5, split_distance=10.0)
    assert 0 < len(split.split_faces) and "split into triangles" in obj.Status
    assert len(obj.Shape.Solids) == len(obj.PanelNames) == split.mesh.face_count
    assert output_quads(obj).faces() == split.mesh.faces()
    assert input_quads(obj).faces() == quads.faces()
    obj.SplitDistance = 1e6
    doc.recompute()
    assert output_quads(obj).faces() == quads.faces()
    volume = obj.Shape.Volume
    obj.Thickness = 20.0
    doc.recompute()
    # about twice the glass: the bevelled edges (a few degrees on this dome) add 0.14%
    assert obj.Shape.Volume == pytest.approx(2 * volume, rel=1e-2)
    obj.Tolerance = 0.2
    doc.recompute()
    assert max(obj.Deviation) <= 0.2
    planarised = output_quads(obj)
    assert np.abs(planarised.V - quads.V).max() > 0  # it did move the vertices

    assert obj.Proxy.__getstate__() is None and obj.Proxy.dumps() is None  # stateless
    path = tmp_path / "panels.FCStd"
    doc.saveAs(str(path))
    copy = tmp_path / "copy.FCStd"  # the saved file opened as a second document
    copy.write_bytes(path.read_bytes())
    reopened = freecad.openDocument(str(copy))
    try:
        again = reopened.getObject(obj.Name)
        assert again.Proxy.Type == PROXY_TYPE and again.Proxy.__getstate__() is None
        assert len(again.Shape.Solids) == quads.face_count
        again.JointGap = 6.0
        reopened.recompute()
        assert again.Shape.Volume < 20.0 * sum(
            0.5 * abs(np.cross(o, np.roll(o, -1, axis=0)).sum())
            for o in panel_outlines(planarised, panel_planes(planarised), 0.0))
    finally:
        freecad.closeDocument(reopened.Name)


def test_panel_object_without_source_keeps_the_quads(freecad, doc):
    quads = perturb(quad_grid(4, 3, 800, 600), 0.1, seed=1)
    obj = make_panels(doc, quads, thickness=6.0)
    assert "no Source" in obj.Status
    np.testing.assert_array_equal(output_quads(obj).V, quads.V)
    assert len(obj.Shape.Solids) == 12


def test_bad_parameters_of_the_panel_object(freecad, doc):
    quads = quad_grid(2, 2, 400, 400)
    with pytest.raises(ValueError, match="thickness must be a length in mm > 0"):
        make_panels(doc, quads, thickness=0.0)
    from sspq_workbench.errors import InvalidMeshError
    with pytest.raises(InvalidMeshError, match="joint gap of 300 mm is too large"):
        make_panels(doc, quads, gap=300.0)


def test_a_bad_value_typed_in_keeps_the_panels_and_says_why_in_one_line(freecad, doc):
    obj = make_panels(doc, quad_grid(2, 2, 400, 400))
    volume = obj.Shape.Volume
    obj.JointGap = 300.0   # as if typed into the property editor
    doc.recompute()        # no exception: FreeCAD would print a traceback
    assert obj.Status.startswith("error: ") and "joint gap of 300 mm is too large" in obj.Status
    assert "\n" not in obj.Status and "Invalid" not in obj.State
    assert obj.Shape.Volume == pytest.approx(volume)


def test_face_colors_match_the_compound(freecad, doc):
    quads = quad_grid(3, 2, 600, 400)
    obj = make_panels(doc, quads)
    colors = face_colors(np.array([0.0, 0.1, 0.2, 0.3, 0.6, 0.45]), 0.5,
                         [len(solid.Faces) for solid in obj.Shape.Solids])
    assert len(colors) == len(obj.Shape.Faces)
    assert colors[4 * 6] == (1.0, 0.0, 1.0)  # panel 4 is above the tolerance: magenta


def test_report_spreadsheet_holds_the_table(freecad, doc):
    noisy = perturb(quad_grid(4, 4, 800, 800), 1.0, seed=8)
    V, F = grid_triangles(8, 800, 800)
    result = fabricate(noisy, V, F)
    sheet = make_report_spreadsheet(doc, result.panels, result.summary)
    assert sheet.get("A1") == "id" and sheet.get("B1") == "name"
    for f in (0, 7, 15):
        row = f + 2
        assert sheet.get(f"B{row}") == result.panels.names[f]
        assert float(sheet.get(f"G{row}")) == pytest.approx(result.panels.deviation_after_mm[f],
                                                            rel=1e-8)
    values = {sheet.get(f"M{r}"): sheet.get(f"N{r}") for r in range(1, 40)
              if sheet.getContents(f"M{r}")}
    assert float(values["within_tolerance"]) == result.summary["within_tolerance"]
    assert float(values["glass_mass_kg"]) == pytest.approx(result.summary["glass_mass_kg"])


def test_export_step_names_every_solid(freecad, tmp_path):
    import Part

    boxes = [Part.makeBox(100, 50, 10, freecad.Vector(200 * i, 0, 0)) for i in range(3)]
    export_step(tmp_path / "boxes.step", boxes, ["first", "second", "it's"])
    assert step_product_names(tmp_path / "boxes.step") == [ASSEMBLY_NAME, "first", "second", "it's"]
    assert freecad.listDocuments() == {} or ASSEMBLY_NAME not in freecad.listDocuments()


def test_panel_object_sheet_options_reach_the_cut_sheets(freecad, doc, tmp_path):
    from sspq_workbench.freecad.panel_object import export_panels

    quads = quad_grid(4, 3, 2400, 1800)  # twelve 600 mm panels
    obj = make_panels(doc, quads, thickness=8.0, boundary_cut="vertical",
                      sheet_size=(1500, 1300), sheet_margin=25, kerf=5)
    assert (obj.SheetWidth.Value, obj.SheetHeight.Value, obj.SheetMargin.Value,
            obj.Kerf.Value, obj.BoundaryCut) == (1500, 1300, 25, 5, "vertical")
    paths = export_panels(obj, str(tmp_path))
    text = open(paths["cutsheets.dxf"]).read()
    # 590 mm blanks (10 mm gap): 2 x 2 on a 1450 x 1250 mm usable sheet, 3 sheets
    assert "sheet 3 of 3: " in text and "sheet 4 of" not in text
    with pytest.raises(ValueError, match="kerf must be a length in mm >= 0"):
        make_panels(doc, quads, kerf=-1)


def test_preferences_give_the_task_panel_defaults(freecad):
    from sspq_workbench.freecad import preferences

    group = freecad.ParamGet(preferences.PREFERENCES_PATH)
    saved = {name: group.GetFloat(name, -1.0) for name, _ in preferences.LENGTHS.values()}
    saved_cut = group.GetInt(preferences.BOUNDARY_CUT, -1)
    saved_mirror = group.GetBool(preferences.MIRROR, False)
    try:
        for name, _ in preferences.LENGTHS.values():
            group.RemFloat(name)
        group.RemInt(preferences.BOUNDARY_CUT)
        group.RemBool(preferences.MIRROR)
        assert preferences.panel_defaults() == {
            "gap": 10.0, "boundary_cut": "normal", "sheet_width": 6000.0,
            "sheet_height": 3210.0, "sheet_margin": 20.0, "kerf": 10.0, "mirror": False}
        group.SetFloat("SheetWidth", 4500.0)
        group.SetFloat("JointGap", 12.0)
        group.SetInt(preferences.BOUNDARY_CUT, 1)
        group.SetBool(preferences.MIRROR, True)
        values = preferences.panel_defaults()
        assert (values["sheet_width"], values["gap"], values["boundary_cut"],
                values["mirror"]) == (4500.0, 12.0, "vertical", True)
    finally:  # the user's preferences as they were
        group.SetBool(preferences.MIRROR, saved_mirror)
        for name, value in saved.items():
            if value == -1.0:
                group.RemFloat(name)
            else:
                group.SetFloat(name, value)
        if saved_cut == -1:
            group.RemInt(preferences.BOUNDARY_CUT)
        else:
            group.SetInt(preferences.BOUNDARY_CUT, saved_cut)
