"""Node cuts seen by OCCT: panels that meet only at a node of torsion overlap without them
(boolean common, BRepAlgoAPI_Common) and never with them, at gap 0 and the default gap;
every clipped solid is valid (issue 15; tests/unit/test_node_cuts.py for the geometry)."""

import pytest

from lifted_quad_grids import dart_node, triangle_fan, twisted_node
from sspq_workbench.fabrication.panel_geometry import panel_cuts, panel_planes
from sspq_workbench.fabrication.panel_solids import DEFAULT_GAP, panel_solids
from step_checks import common_volumes, neighbour_pairs


@pytest.mark.parametrize("make", [twisted_node, triangle_fan, dart_node])
def test_clipped_corners_part_the_panels_across_a_node(freecad, make):
    # (at the dart's reflex corner its neighbours by an edge overlap it too: the joint
    # plane parts them along the edge only; their own corners are clipped instead)
    mesh = make()
    planes = panel_planes(mesh)
    edge_pairs, vertex_pairs = neighbour_pairs(mesh.faces())
    plain = panel_solids(planes, panel_cuts(mesh, planes, 0.0, 10.0, node_cuts=False))
    overlaps, largest = common_volumes(plain, vertex_pairs)
    assert overlaps and largest > 1e-5
    for gap in (0.0, DEFAULT_GAP):
        cuts = panel_cuts(mesh, planes, gap, 10.0)
        solids = panel_solids(planes, cuts)
        for f, solid in enumerate(solids):
            assert solid.isValid() and len(solid.Faces) == len(cuts.sides[f]) + 2, (gap, f)
        assert cuts.unclipped_corners == [], gap
        assert common_volumes(solids, vertex_pairs)[0] == [], gap
        assert common_volumes(solids, edge_pairs)[0] == [], gap
