"""A document saved before the package was split into stage folders (commit 8c5f003, see
tests/fixtures/README.md) opens, and every object recomputes without error: the module
paths its proxies name stay importable (sspq_workbench._moved_modules)."""

import importlib.util
import pathlib
import re
import shutil
import zipfile


FIXTURE = pathlib.Path(__file__).resolve().parents[1] / "fixtures" / "pre_layout_8c5f003.FCStd"
SSPQ_TYPES = {"Field": "SSPQ::Field", "FieldFaces": "SSPQ::FieldFaces",
              "Remesh": "SSPQ::Remesh", "Panels": "SSPQ::PanelSet"}


def proxy_modules(member):
    """(module, class) of every Python proxy that the document's `member` XML names."""
    with zipfile.ZipFile(FIXTURE) as archive:
        xml = archive.read(member).decode()
    return set(re.findall(r'<Python [^>]*module="([^"]+)" class="([^"]+)"', xml))


def test_the_fixture_names_the_old_module_paths():
    assert {m for m, _ in proxy_modules("Document.xml")} == {
        "sspq_workbench.field_object", "sspq_workbench.remesh_object",
        "sspq_workbench.panel_object"}
    assert {m for m, _ in proxy_modules("GuiDocument.xml")} == {
        "sspq_workbench.gui.field_view", "sspq_workbench.gui.stage_views"}


def test_every_proxy_class_it_names_is_importable(freecad):
    for module, cls in proxy_modules("Document.xml"):
        assert hasattr(importlib.import_module(module), cls), (module, cls)
    # The view providers need FreeCADGui (tests/gui/reopen_session.py loads them); here:
    # their modules still exist at the saved paths.
    for module, _ in proxy_modules("GuiDocument.xml"):
        assert importlib.util.find_spec(module) is not None, module


def test_the_saved_document_recomputes_every_object(freecad, tmp_path):
    path = tmp_path / FIXTURE.name
    shutil.copy(FIXTURE, path)
    doc = freecad.openDocument(str(path))
    try:
        objects = {o.Name: o for o in doc.Objects}
        assert set(objects) == {"dome", *SSPQ_TYPES}
        for name, proxy_type in SSPQ_TYPES.items():
            assert objects[name].Proxy.Type == proxy_type
        for obj in doc.Objects:
            obj.touch()
        doc.recompute()
        for obj in doc.Objects:
            assert "Invalid" not in obj.State and "Touched" not in obj.State, (obj.Name, obj.State)
        for name in ("Remesh", "Panels"):
            assert not objects[name].Status.startswith("error"), objects[name].Status
        assert objects["Field"].SegmentCount > 0
        remesh, panels = objects["Remesh"], objects["Panels"]
        assert remesh.Quads > 0 and remesh.Shape.isValid()
        assert len(panels.Shape.Solids) == len(panels.PanelNames) >= remesh.Quads + remesh.OtherFaces
        assert max(panels.Deviation) <= panels.Tolerance.Value
    finally:
        freecad.closeDocument(doc.Name)
