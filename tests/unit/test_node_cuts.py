"""Node cuts: corners of panels that meet only at a node are clipped where the node's
torsion makes them overlap (panel_geometry.panel_cuts, node_cuts). Numpy and scipy only;
OCCT's booleans on the same meshes are in tests/freecad/test_node_cut_solids.py."""

import numpy as np
import pytest
from scipy.optimize import linprog

from lifted_quad_grids import dart_node, rotational_quads, triangle_fan, twisted_node
from sspq_workbench.cli import _warn_special_cuts
from sspq_workbench.fabrication import panel_geometry
from sspq_workbench.fabrication.joint_table import corner_clip_summary, joint_table
from sspq_workbench.fabrication.node_cuts import node_pairs
from sspq_workbench.fabrication.panel_geometry import panel_cuts, panel_names, panel_planes

THICKNESS = 10.0


def panel_polytope(planes, cuts, f):
    """(A, b): panel f's solid as {x: A x <= b}, from its faces (convex panels only)."""
    n, o = planes.normal[f], planes.origin[f]
    corners = planes.to_3d(f, cuts.bottom[f])
    sides = cuts.sides[f]
    A = np.r_[[-n, n], sides]
    b = np.r_[-n @ o, n @ o + cuts.thickness, np.einsum("ij,ij->i", sides, corners)]
    return A, b


def inner_radius(planes, cuts, f, g):
    """The radius of the largest ball inside both panels' solids (<= 0: no overlap), by
    scipy's HiGHS, independently of node_cuts' vertex enumeration."""
    A, b = (np.r_[x, y] for x, y in zip(panel_polytope(planes, cuts, f),
                                        panel_polytope(planes, cuts, g)))
    res = linprog(np.r_[0, 0, 0, -1.0], A_ub=np.c_[A, np.linalg.norm(A, axis=1)], b_ub=b,
                  bounds=[(None, None)] * 3 + [(None, 1e3)], method="highs")
    assert res.status == 0
    return res.x[3]


def across_node(mesh):
    """The pairs of faces that share only a vertex."""
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    cuts = panel_cuts(mesh, panel_planes(mesh))
    inner = cuts.neighbour >= 0
    pairs, shares_edge = node_pairs(mesh.index, face, np.c_[face[inner], cuts.neighbour[inner]])
    return sorted({tuple(sorted(p)) for p in face[pairs[~shares_edge]].tolist()})


def test_node_pairs_are_the_faces_across_a_node():
    assert across_node(twisted_node()) == [(0, 2), (1, 3)]
    assert len(across_node(triangle_fan(7))) == 7 * 4 // 2        # each misses 4 of 6 others
    assert across_node(rotational_quads(rings=3, sectors=5)) == \
        sorted({tuple(sorted((f, g))) for r in range(2) for f in range(5 * r, 5 * r + 5)
                for g in range(5 * (1 - r), 5 * (1 - r) + 5) if (f - g) % 5 in (1, 4)})


@pytest.mark.parametrize("make", [twisted_node, triangle_fan])
def test_a_node_with_torsion_has_the_overlapping_corners_clipped(make):
    mesh = make()
    planes = panel_planes(mesh)
    pairs = across_node(mesh)
    plain = panel_cuts(mesh, planes, gap=0.0, thickness=THICKNESS, node_cuts=False)
    radius = [inner_radius(planes, plain, f, g) for f, g in pairs]
    assert max(radius) > 1e-3                     # the solids overlap without node cuts
    cuts = panel_cuts(mesh, planes, gap=0.0, thickness=THICKNESS)
    clipped = np.isfinite(cuts.clip_depth)
    # only corners at the node, each panel gaining one side there
    assert clipped.any() and (mesh.index[clipped] == 0).all()
    assert cuts.unclipped_corners == []
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    for f in range(mesh.face_count):
        assert len(cuts.sides[f]) == len(cuts.edges[f]) + np.count_nonzero(clipped[face == f])
    # with the clips no two panels across the node overlap: those that did are apart by
    # the clip margin (a thousandth of the thickness), the others still touch at most
    for (f, g), before in zip(pairs, radius):
        assert inner_radius(planes, cuts, f, g) < (-2e-4 * THICKNESS if before > 1e-6 else 1e-9)
    # a clip is shallow beside the panels: well under a tenth of the shortest edge
    assert 0.0 < cuts.clip_depth[clipped].max() < 0.1 * cuts.length.min()
    # the glass the clips take: the outlines lose a little area, never gain any
    lost = [panel_geometry.polygon_area(p) - panel_geometry.polygon_area(c)
            for p, c in zip(plain.blank, cuts.blank)]
    assert min(lost) >= 0 and 0 < sum(lost) < 1e-3 * sum(map(panel_geometry.polygon_area,
                                                             plain.blank))
    # at the default gap the panels are apart already: nothing is clipped
    assert not np.isfinite(panel_cuts(mesh, planes, 10.0, THICKNESS).clip_depth).any()


def test_at_a_reflex_corner_the_other_panels_are_clipped(monkeypatch):
    # The dart's corner at the node is reflex: a clip there would cut into the dart, so the
    # triangles' corners are clipped where they overlap it (OCCT's common without clips:
    # 0.95 mm^3 with P2, across the node, and 27 mm^3 with P3 beside it, for near a reflex
    # corner a joint plane parts the panels along the edge only; P1 none).
    mesh = dart_node()
    planes = panel_planes(mesh)
    cuts = panel_cuts(mesh, planes, gap=0.0, thickness=THICKNESS)
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    clipped = np.isfinite(cuts.clip_depth)
    assert sorted(face[clipped].tolist()) == [2, 3] and (mesh.index[clipped] == 0).all()
    assert cuts.unclipped_corners == []      # OCCT: tests/freecad/test_node_cut_solids.py
    # with the triangles' clips refused too, the dart's corner is listed with theirs
    monkeypatch.setattr(panel_geometry, "MAX_CLIP_FRACTION", 1e-4)
    listed = panel_cuts(mesh, planes, gap=0.0, thickness=THICKNESS).unclipped_corners
    assert listed == [f"P{f} at node 0" for f in (0, 2, 3)]


def test_a_torsion_free_node_is_not_clipped():
    # a conical mesh: all the joints' cut planes at a node contain the node axis, so the
    # panels round it touch along that line only
    mesh = rotational_quads()
    planes = panel_planes(mesh)
    cuts = panel_cuts(mesh, planes, gap=0.0, thickness=40.0)
    assert not np.isfinite(cuts.clip_depth).any() and cuts.unclipped_corners == []
    f, g = across_node(mesh)[0]
    assert inner_radius(planes, cuts, f, g) == pytest.approx(0.0, abs=1e-6)


def test_clip_depth_scales_with_the_unit():
    mm = panel_cuts(twisted_node(), panel_planes(twisted_node()), 0.0, THICKNESS)
    metres = twisted_node(1e-3)
    m = panel_cuts(metres, panel_planes(metres), 0.0, THICKNESS * 1e-3)
    np.testing.assert_array_equal(np.isfinite(m.clip_depth), np.isfinite(mm.clip_depth))
    np.testing.assert_allclose(m.clip_depth * 1e3, mm.clip_depth, rtol=1e-6)


def test_a_clip_too_deep_is_listed_not_made(monkeypatch, capsys):
    mesh = triangle_fan()
    planes = panel_planes(mesh)
    clipped = np.isfinite(panel_cuts(mesh, planes, 0.0, THICKNESS).clip_depth)
    monkeypatch.setattr(panel_geometry, "MAX_CLIP_FRACTION", 1e-4)   # 0.05 mm on 500 mm
    cuts = panel_cuts(mesh, planes, 0.0, THICKNESS)
    assert not np.isfinite(cuts.clip_depth).any()
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    names = panel_names(mesh.face_count)
    assert cuts.unclipped_corners == [f"{names[f]} at node 0" for f in face[clipped]]
    assert all(len(s) == len(e) for s, e in zip(cuts.sides, cuts.edges))
    _warn_special_cuts({"unclipped_corners": cuts.unclipped_corners})
    assert capsys.readouterr().out.startswith(
        f"warning: {clipped.sum()} panel corners overlap a panel across their node and "
        "neither is clipped (a clip deep enough would take more than 0.01% of an edge, or the "
        "corner is reflex): P0 at node 0")


def test_clips_are_reported_per_panel_and_per_node(capsys):
    mesh = triangle_fan()
    planes = panel_planes(mesh)
    cuts = panel_cuts(mesh, planes, 0.0, THICKNESS)
    clipped = np.isfinite(cuts.clip_depth)
    _, nodes = joint_table(mesh, cuts, planes, 0.0)
    centre = np.flatnonzero(nodes.ids == 0)[0]
    assert nodes.clipped_corners[centre] == clipped.sum()
    assert nodes.largest_clip_mm[centre] == cuts.clip_depth[clipped].max()
    assert nodes.clipped_corners.sum() == clipped.sum()
    face = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
    summary = corner_clip_summary(cuts, panel_names(mesh.face_count), mesh)
    assert summary == {f"P{f}": {"corners": 1, "largest_mm": float(cuts.clip_depth[c])}
                       for c, f in zip(np.flatnonzero(clipped), face[clipped])}
    _warn_special_cuts({"corner_clips": summary})
    assert capsys.readouterr().out == (
        f"node cuts: {clipped.sum()} corners of {clipped.sum()} panels clipped so that panels "
        f"across a node do not overlap, the deepest {cuts.clip_depth[clipped].max():.3g} mm "
        "(report.json, corner_clips)\n")
