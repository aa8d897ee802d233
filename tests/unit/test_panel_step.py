"""The panels' STEP file written from their boundaries (fabrication.panel_step), read as text:
entity counts, the closed orientable shells, names and numbers (OCCT reads it back in
tests/freecad/test_panels.py)."""

import re
from collections import Counter

import numpy as np
import pytest

from lifted_quad_grids import quad_grid, rotational_quads
from sspq_workbench.fabrication.panel_export import ASSEMBLY_NAME, step_product_names
from sspq_workbench.fabrication.panel_geometry import panel_cuts, panel_names, panel_planes
from sspq_workbench.fabrication.panel_step import _reals, _string, panels_step, write_panels_step

_ENTITY = re.compile(r"^#(\d+) = ([A-Z0-9_]+)\((.*)\);$", re.M)


def entities(text):
    """{number: (type, arguments)} of the file's simple entities."""
    return {int(i): (kind, args) for i, kind, args in _ENTITY.findall(text)}


def panels(mesh, thickness=10.0, gap=6.0):
    planes = panel_planes(mesh)
    return planes, panel_cuts(mesh, planes, gap, thickness)


@pytest.mark.parametrize("mesh", [quad_grid(4, 3, 2400, 1800,
                                            z=lambda x, y: 1e-4 * (x - 1200) ** 2),
                                  rotational_quads()])
def test_every_panel_is_a_closed_oriented_shell_of_its_sides(mesh):
    planes, cuts = panels(mesh)
    names = panel_names(mesh.face_count)
    text = panels_step(planes, cuts, names)
    e = entities(text)
    kinds = Counter(kind for kind, _ in e.values())
    m, n = mesh.face_count, sum(len(b) for b in cuts.bottom)
    assert kinds["MANIFOLD_SOLID_BREP"] == kinds["CLOSED_SHELL"] == m
    assert kinds["ADVANCED_FACE"] == kinds["PLANE"] == 2 * m + n
    assert kinds["EDGE_CURVE"] == kinds["LINE"] == 3 * n
    assert kinds["VERTEX_POINT"] == 2 * n
    assert kinds["NEXT_ASSEMBLY_USAGE_OCCURRENCE"] == m
    assert step_product_names_of(text) == [ASSEMBLY_NAME] + names
    # Each edge is used by exactly two faces of one shell, once each way (the face's bound
    # turns the loop's sense round where it is .F.): a closed, consistently oriented shell.
    refs = lambda args: [int(r) for r in re.findall(r"#(\d+)", args)]
    for shell, (kind, args) in e.items():
        if kind != "CLOSED_SHELL":
            continue
        uses = Counter()
        for face in refs(args):
            bound, = refs(e[face][1])[:1]
            loop = refs(e[bound][1])[0]
            flip = e[bound][1].endswith(".F.")
            for oriented in refs(e[loop][1]):
                edge = refs(e[oriented][1])[0]
                uses[edge, e[oriented][1].endswith(".T.") != flip] += 1
        edges = {edge for edge, _ in uses}
        assert all(uses[edge, True] == 1 and uses[edge, False] == 1 for edge in edges)
    # the corners are the cuts' corners, to the last bit
    points = [tuple(map(float, re.findall(r"[-0-9.E+]+", args.split(",", 1)[1])))
              for kind, args in e.values() if kind == "CARTESIAN_POINT"][1:]  # after the origin
    low = planes.origin[0] + cuts.bottom[0][:, :1] * planes.e1[0] + \
        cuts.bottom[0][:, 1:] * planes.e2[0]
    np.testing.assert_array_equal(np.array(points[:len(low)]), low)


def step_product_names_of(text):
    return [m.replace("''", "'") for m in re.findall(r"= PRODUCT\('((?:[^']|'')*)'", text)]


def test_names_and_numbers_are_valid_step_literals(tmp_path):
    assert _string("it's") == "'it''s'"
    assert _string("Glas\u00fc\\") == "'Glas\\X2\\00FC\\X0\\\\\\'"
    assert _reals([1e-07, 2.0, -3.5e20, 0.1]) == ["1.E-07", "2.0", "-3.5E+20", "0.1"]
    mesh = quad_grid(2, 1, 1200, 600)
    planes, cuts = panels(mesh)
    write_panels_step(tmp_path / "two.step", planes, cuts, ["first", "it's"])
    assert step_product_names(tmp_path / "two.step") == [ASSEMBLY_NAME, "first", "it's"]


def test_bad_arguments_are_refused(tmp_path):
    mesh = quad_grid(2, 1, 1200, 600)
    planes, cuts = panels(mesh)
    with pytest.raises(ValueError, match="2 panels but 1 names"):
        write_panels_step(tmp_path / "x.step", planes, cuts, ["first"])
    planes, flat = panels(mesh, thickness=0.0)
    with pytest.raises(ValueError, match="thickness"):
        write_panels_step(tmp_path / "x.step", planes, flat, ["a", "b"])
    assert not (tmp_path / "x.step").exists()
