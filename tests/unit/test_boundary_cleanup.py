"""Removing boundary slivers from an extracted panel mesh (sspq_workbench.remesh.boundary_cleanup)."""

import importlib

import numpy as np
import pytest

from sspq_workbench._native import helper
from sspq_workbench.remesh.boundary_cleanup import (MAX_SPAN_RATIO, MIN_EDGE_RATIO, panel_width,
                                                   remove_boundary_slivers)
from sspq_workbench.mesh.polygon_mesh import PolygonMesh


def clipped_grid(offset, h=1.0, side=10.0):
    """The square [0, side]^2 cut by the grid lines offset + k h in x and y: cells trimmed
    at the square's edges, so a small offset leaves slivers `offset` wide along two sides."""
    inside = offset + h * np.arange(int(np.ceil(side / h)) + 1)
    lines = np.unique(np.r_[0.0, inside[(inside > 0) & (inside < side)], side])
    n = len(lines)
    x, y = np.meshgrid(lines, lines)
    V = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    faces = [[j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i]
             for j in range(n - 1) for i in range(n - 1)]
    return PolygonMesh.from_faces(V, faces), lines


def area(mesh):
    return sum(0.5 * np.linalg.norm(np.cross(mesh.V[f], np.roll(mesh.V[f], -1, axis=0)).sum(axis=0))
               for f in mesh.faces())


def check_valid(mesh):
    """Manifold, consistently oriented, no duplicate vertices, no unused vertex."""
    helper.polygon_vertex_rings(mesh.V, mesh.start, mesh.index)   # raises if non-manifold
    directed = [(a, b) for f in mesh.faces() for a, b in zip(f, f[1:] + f[:1])]
    assert len(set(directed)) == len(directed)                     # orientation consistent
    assert len(np.unique(mesh.V.round(9), axis=0)) == len(mesh.V)
    assert np.array_equal(np.unique(mesh.index), np.arange(len(mesh.V)))


def test_flat_square_with_offset_grid_loses_its_slivers():
    mesh, lines = clipped_grid(offset=0.05)
    assert np.diff(lines).min() == pytest.approx(0.05)      # slivers 0.05 h wide
    face = np.arange(len(mesh.V))
    bary = np.tile([1.0, 0.0, 0.0], (len(mesh.V), 1))
    result = remove_boundary_slivers(mesh, 1.0, face, bary)
    out = result.mesh
    check_valid(out)
    # The 0.05 column and row are collapsed into their neighbours: 10 x 10 quads, the first
    # 1.05 wide, the last 0.95 wide, and the square covered exactly.
    assert out.face_count == 100 and np.all(out.corner_counts() == 4)
    assert result.removed_faces == mesh.face_count - 100 == 21
    assert result.collapsed_vertices == 2 * 12 - 1
    assert result.slivers_left == 0
    assert np.allclose(np.unique(out.V[:, 0]), np.r_[0.0, 1.05 + np.arange(9), 10.0])
    assert area(out) == pytest.approx(100.0, abs=1e-9)
    assert min(panel_width(out.V[f]) for f in out.faces()) >= 0.95 - 1e-12
    # kept vertices keep their positions and their surface points
    assert np.array_equal(out.V, mesh.V[result.kept_vertices])
    assert np.array_equal(result.face, result.kept_vertices)
    assert result.barycentric.shape == (len(out.V), 3)
    for f in out.faces():   # still counter-clockwise about +z
        P = out.V[f]
        assert np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0)[2] > 0


@pytest.mark.parametrize("offset", [0.2, 0.32])
def test_every_boundary_panel_narrower_than_a_third_goes(offset):
    mesh, _ = clipped_grid(offset=offset)
    result = remove_boundary_slivers(mesh, 1.0)
    check_valid(result.mesh)
    widths = [panel_width(result.mesh.V[f]) for f in result.mesh.faces()]
    assert min(widths) >= 1.0 / 3.0
    assert area(result.mesh) == pytest.approx(100.0, abs=1e-9)
    assert result.face is None and result.barycentric is None


def test_wide_boundary_panels_are_left_alone():
    mesh, _ = clipped_grid(offset=0.4)      # trimmed cells 0.4 and 0.6 wide
    result = remove_boundary_slivers(mesh, 1.0)
    assert result.collapsed_vertices == 0 and result.removed_faces == 0
    assert np.array_equal(result.mesh.V, mesh.V) and np.array_equal(result.mesh.index, mesh.index)


def test_slivers_along_an_arc_leave_two_corners_per_panel_on_it():
    # Rows of quads in an annulus sector, the outer row 0.05 wide along the arc r = 10: the
    # arc vertices are in no straight line, so no panel may end with three corners on it.
    radii = np.array([8.0, 9.0, 9.95, 10.0])
    angles = np.linspace(0.0, 0.6, 7)
    V = np.array([[r * np.cos(a), r * np.sin(a), 0.0] for r in radii for a in angles])
    n = len(angles)
    faces = [[j * n + i, (j + 1) * n + i, (j + 1) * n + i + 1, j * n + i + 1]
             for j in range(len(radii) - 1) for i in range(n - 1)]
    mesh = PolygonMesh.from_faces(V, faces)
    result = remove_boundary_slivers(mesh, 1.0)
    out = result.mesh
    check_valid(out)
    assert result.slivers_left == 0 and result.removed_faces == n - 1
    on_arc = np.isclose(np.linalg.norm(out.V, axis=1), 10.0)
    assert max(int(on_arc[f].sum()) for f in out.faces()) == 2
    # nothing narrower than the input's inner rows (0.8 along the r = 8 arc) is left
    assert min(panel_width(out.V[f]) for f in out.faces()) == pytest.approx(
        min(panel_width(mesh.V[f]) for f in mesh.faces()[:2 * (n - 1)]))
    assert area(out) == pytest.approx(area(mesh), rel=1e-12)


def test_a_vertex_with_two_edges_is_dropped_from_its_panels():
    # Two unit quads whose shared edge has a kinked vertex in its middle: it would force
    # both panels into one plane, so it goes, as in the extraction; the quads stay.
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0],
                  [1, 0.5, 0.1]], dtype=float)
    mesh = PolygonMesh.from_faces(V, [[0, 1, 6, 4, 3], [1, 2, 5, 4, 6]])
    result = remove_boundary_slivers(mesh, 1.0)
    assert result.dissolved_vertices == 1 and result.collapsed_vertices == 0
    assert result.mesh.faces() == [[0, 1, 4, 3], [1, 2, 5, 4]]
    assert np.array_equal(result.kept_vertices, np.arange(6))
    check_valid(result.mesh)


def test_bad_input():
    mesh, _ = clipped_grid(offset=0.05)
    with pytest.raises(ValueError, match="panel_size"):
        remove_boundary_slivers(mesh, 0.0)
    with pytest.raises(ValueError, match="panel_size"):
        remove_boundary_slivers(mesh, float("nan"))
    with pytest.raises(TypeError, match="PolygonMesh"):
        remove_boundary_slivers(mesh.V, 1.0)


def corner_pentagon(scale=1.0):
    """Four panels on the square [0, 2]^2 (h = 1), the corner one a wide pentagon whose
    first edge, along the boundary from the shell corner (0, 0), is 0.01 h long: a grid line
    that meets the boundary next to a corner (the square vault at 20000 faces: 0.3 mm at
    h = 487 mm)."""
    V = scale * np.array([[0, 0, 0], [0.01, 0, 0], [0.7, 0.5, 0], [0.5, 1.2, 0], [0, 1, 0],
                          [2, 0, 0], [2, 0.9, 0], [2, 2, 0], [0, 2, 0]], dtype=float)
    faces = [[0, 1, 2, 3, 4], [1, 5, 6, 2], [2, 6, 7, 3], [4, 3, 7, 8]]
    return PolygonMesh.from_faces(V, faces)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_an_edge_far_shorter_than_the_panel_size_goes_even_on_a_wide_panel(scale):
    mesh = corner_pentagon(scale)
    assert min(panel_width(mesh.V[f]) for f in mesh.faces()) > scale / 3   # no sliver
    result = remove_boundary_slivers(mesh, scale)      # the same relative to h at any unit
    out = result.mesh
    check_valid(out)
    # the vertex 0.01 h from the corner is collapsed into it: the pentagon becomes a quad
    assert result.collapsed_vertices == 1 and result.short_edges_left == 0
    assert np.array_equal(result.kept_vertices, [0, 2, 3, 4, 5, 6, 7, 8])
    assert out.face_count == 4 and sorted(out.corner_counts()) == [4, 4, 4, 4]
    edges = [np.linalg.norm(out.V[f] - out.V[np.roll(f, -1)], axis=1).min()
             for f in out.faces()]
    assert min(edges) > 0.5 * scale
    assert area(out) == pytest.approx(4.0 * scale ** 2, rel=1e-12)
    # a shorter threshold leaves it to the boundary quads' step, which takes it to make the
    # pentagon a quad: the same panels
    late = remove_boundary_slivers(mesh, scale, min_edge_ratio=0.005)
    assert late.collapsed_vertices == late.quad_collapses == 1
    assert late.mesh.faces() == out.faces() and np.array_equal(late.mesh.V, out.V)


def test_the_square_vault_at_20000_faces_keeps_no_sub_millimetre_boundary_edge():
    # The corpus benchmark's one failing run (square@20000, default panels): a panel with a
    # 0.3 mm boundary edge at the shell corner, which fabrication could not cut.
    import sspq_workbench as sspq
    from sspq_workbench.convert import default_panel_size
    V, F = sspq.sample("square", faces=20000)
    h = default_panel_size(V, F)
    quads = sspq.remesh(V, F, panel_size=h).quads
    _, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    shortest = min(np.linalg.norm(quads.V[a] - quads.V[b])
                   for f in quads.faces() for a, b in zip(f, f[1:] + f[:1])
                   if on_boundary[a] or on_boundary[b])
    assert shortest >= MIN_EDGE_RATIO * h


def test_a_cleanup_that_would_leave_a_non_manifold_mesh_returns_the_panels_as_they_came(
        monkeypatch):
    """The output is checked before it is returned: with the last step made to break the
    mesh (a face copied onto its neighbour's corners: an edge in three faces), the cleanup
    warns and hands back the input panels, with their slivers counted."""
    cleanup = importlib.import_module("sspq_workbench.remesh.boundary_cleanup")

    def breaking(work):
        live = [f for f, loop in enumerate(work.faces) if loop is not None]
        work.faces[live[1]] = list(work.faces[live[0]])
        return 0

    monkeypatch.setattr(cleanup._Mesh, "dissolve_two_edge_vertices", breaking)
    mesh, _ = clipped_grid(offset=0.05)
    face = np.arange(len(mesh.V))
    with pytest.warns(UserWarning, match="would have made the panel mesh non-manifold"):
        result = remove_boundary_slivers(mesh, 1.0, face, np.tile([1.0, 0, 0], (len(mesh.V), 1)))
    assert result.mesh is mesh
    assert (result.collapsed_vertices, result.dissolved_vertices, result.removed_faces) == (0, 0, 0)
    assert np.array_equal(result.kept_vertices, np.arange(len(mesh.V)))
    assert np.array_equal(result.face, face)
    assert result.slivers_left == 2 * 11 - 1   # the 0.05 row and column, corner once
    check_valid(result.mesh)


# Trimmed boundary polygons made quads (the last step of the cleanup). The strips below lie
# between the boundary y = 0 and the boundary y = 2 (h = 1): a row of grid nodes at y = 1,
# the polygons trimmed by y = 0 below it.

def strip_with_sawtooth(scale=1.0):
    """A triangle (boundary edge 0.55 h, not a sliver: 0.38 h high) between two pentagons,
    its apex a = (2, 0.38) 0.45 h from its boundary corner c1 and 0.48 h from c2: the
    grid node a is 0.38 h from the boundary, where the grid runs oblique to it."""
    V = scale * np.array([
        [0, 0, 0], [1.75, 0, 0], [2.3, 0, 0], [4, 0, 0],            # 0 b0, 1 c1, 2 c2, 3 b4
        [0, 1, 0], [1, 1, 0], [2, 0.38, 0], [3, 1, 0], [4, 1, 0],   # 4 m0, 5 m1, 6 a, 7 m3, 8 m4
        [0, 2, 0], [1, 2, 0], [2, 2, 0], [3, 2, 0], [4, 2, 0]],     # 9..13 t0..t4
        dtype=float)
    faces = [[0, 1, 6, 5, 4], [1, 2, 6], [2, 3, 8, 7, 6],            # P1, T, P2
             [4, 5, 10, 9], [5, 6, 11, 10], [6, 7, 12, 11], [7, 8, 13, 12]]
    return PolygonMesh.from_faces(V, faces)


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_a_triangle_between_two_pentagons_is_snapped_away_into_two_quads(scale):
    mesh = strip_with_sawtooth(scale)
    assert min(panel_width(mesh.V[f]) for f in mesh.faces()) > scale / 3   # no sliver
    result = remove_boundary_slivers(mesh, scale, np.arange(len(mesh.V)),
                                     np.tile([1.0, 0, 0], (len(mesh.V), 1)))
    out = result.mesh
    check_valid(out)
    # a goes onto c1, its nearer boundary corner: the triangle disappears, P1 loses a, P2
    # keeps c2 alone, which is dissolved (a straight boundary); the panels above a take c1
    assert (result.collapsed_vertices, result.quad_collapses, result.dissolved_vertices,
            result.removed_faces) == (1, 1, 1, 1)
    assert np.array_equal(result.kept_vertices, [0, 1, 3, 4, 5, 7, 8, 9, 10, 11, 12, 13])
    assert np.array_equal(result.face, result.kept_vertices)
    old = result.kept_vertices.tolist()
    assert [[old[x] for x in f] for f in out.faces()] == [
        [0, 1, 5, 4], [3, 8, 7, 1], [4, 5, 10, 9], [5, 1, 11, 10], [1, 7, 12, 11],
        [7, 8, 13, 12]]
    assert area(out) == pytest.approx(8.0 * scale ** 2, rel=1e-12)


def strip_with_triangle(lift=0.0):
    """A triangle b1 b2 a (1 x 1) between two quads: no corner of it near another, so it can
    only be merged into a neighbour. `lift`: b1 raised off the plane by that much."""
    V = np.array([
        [0, 0, 0], [1, 0, lift], [2, 0, 0], [3, 0, 0],     # 0 b0, 1 b1, 2 b2, 3 b3
        [0, 1, 0], [1.5, 1, 0], [3, 1, 0],                 # 4 m0, 5 a, 6 m3
        [0, 2, 0], [1.5, 2, 0], [3, 2, 0]], dtype=float)   # 7 t0, 8 ta, 9 t3
    faces = [[0, 1, 5, 4], [1, 2, 5], [2, 3, 6, 5], [4, 5, 8, 7], [5, 6, 9, 8]]
    return PolygonMesh.from_faces(V, faces)


def test_a_triangle_between_two_quads_is_merged_into_one_unless_too_wide():
    mesh = strip_with_triangle()
    result = remove_boundary_slivers(mesh, 1.0)
    out = result.mesh
    check_valid(out)
    # one end of its boundary edge goes: the neighbour on that side takes the other, stays a
    # quad (2.24 h corner to corner), and the triangle is gone
    assert result.quad_collapses == result.collapsed_vertices == 1
    assert result.removed_faces == 1 and np.all(out.corner_counts() == 4)
    assert set(range(10)) - set(result.kept_vertices.tolist()) in ({1}, {2})
    assert area(out) == pytest.approx(6.0, rel=1e-12)
    # no panel may come out wider than max_span_ratio x h: the triangle stays
    kept = remove_boundary_slivers(mesh, 1.0, max_span_ratio=2.0)
    assert kept.collapsed_vertices == 0 and kept.mesh.faces() == mesh.faces()


def test_a_merge_that_would_twist_a_flat_panel_is_refused():
    # b1 is 0.05 h off the plane: merging the triangle into the flat right quad would give it
    # b1 (twisted by 0.56% of its size, above QUAD_TWIST_RATIO); the left quad, twisted by b1
    # already, takes b2 instead and comes out flat
    mesh = strip_with_triangle(lift=0.05)
    result = remove_boundary_slivers(mesh, 1.0)
    check_valid(result.mesh)
    assert result.quad_collapses == 1
    assert 1 not in result.kept_vertices and 2 in result.kept_vertices
    left = result.mesh.faces()[0]
    assert np.ptp(result.mesh.V[left][:, 2]) == 0.0


def clipped_lattice(angle_deg, offset, side=10.0):
    """The square [0, side]^2 (h = 1) cut by a unit grid turned by angle_deg about the point
    (offset, offset): the boundary rows are cells trimmed obliquely, triangles where the
    boundary cuts a cell's corner off and pentagons where it cuts one corner away."""
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    e1, e2 = np.array([c, s]), np.array([-s, c])
    index, V, faces = {}, [], []
    n = int(2 * side) + 3
    for i in range(-n, n):
        for j in range(-n, n):
            o = offset + i * e1 + j * e2
            cell = [o, o + e1, o + e1 + e2, o + e2]
            for axis, bound, sign in ((0, 0.0, 1), (0, side, -1), (1, 0.0, 1), (1, side, -1)):
                clipped = []     # Sutherland-Hodgman against one side of the square
                for p, q in zip(cell, cell[1:] + cell[:1]):
                    dp, dq = sign * (p[axis] - bound), sign * (q[axis] - bound)
                    if dp >= 0:
                        clipped.append(p)
                    if (dp >= 0) != (dq >= 0):
                        clipped.append(p + dp / (dp - dq) * (q - p))
                cell = clipped
            loop = []
            for p in cell:
                key = tuple(np.round(p, 9))
                index.setdefault(key, len(V))
                if index[key] == len(V):
                    V.append([p[0], p[1], 0.0])
                if index[key] not in loop:
                    loop.append(index[key])
            if len(loop) >= 3:
                faces.append(loop)
    return PolygonMesh.from_faces(np.array(V), faces)


@pytest.mark.parametrize("angle", [3.0, 10.0, 20.0])
def test_an_oblique_grid_on_a_square_plan_ends_in_quads_only(angle):
    mesh = clipped_lattice(angle, offset=0.1)
    corners = mesh.corner_counts()
    assert np.count_nonzero(corners == 3) >= 2 and np.count_nonzero(corners == 5) >= 2
    result = remove_boundary_slivers(mesh, 1.0)
    out = result.mesh
    check_valid(out)
    assert np.all(out.corner_counts() == 4)
    assert result.quad_collapses > 0 and result.slivers_left == 0
    assert area(out) == pytest.approx(100.0, rel=1e-12)          # the square, covered
    assert np.array_equal(out.V, mesh.V[result.kept_vertices])   # vertices only removed
    assert max(np.linalg.norm(out.V[f][:, None] - out.V[f][None], axis=2).max()
               for f in out.faces()) <= MAX_SPAN_RATIO
    # the cells the boundary does not reach are the grid's own, untouched
    inner = [f for f in mesh.faces() if np.all((mesh.V[f][:, :2] > 1.5) & (mesh.V[f][:, :2] < 8.5))]
    old = result.kept_vertices
    assert {tuple(f) for f in inner} <= {tuple(old[f]) for f in out.faces()}


def test_a_grid_at_45_degrees_to_the_boundary_keeps_its_half_cells():
    # Where the grid runs diagonally to a straight boundary the trimmed cells are half
    # cells (triangles 1.41 h along the boundary) side by side with whole cells touching it
    # at a corner: merging one into a neighbour makes the next half cell a triangle 2.83 h
    # along the boundary (more than MAX_SPAN_RATIO), so they stay, and no collapse is made.
    mesh = clipped_lattice(45.0, offset=0.1)
    result = remove_boundary_slivers(mesh, 1.0)
    check_valid(result.mesh)
    assert result.quad_collapses == 0
    assert np.count_nonzero(result.mesh.corner_counts() == 3) > 0
    assert remove_boundary_slivers(mesh, 1.0, max_span_ratio=3.0).quad_collapses > 0


def crossed_boundary_panel(h=10.0):
    """A boundary panel A whose boundary dips 0.3 below the line of its interior edge
    (0, 0)-(10, 0): the straight edge cuts off the boundary vertex (5, -0.3), so A crosses
    itself in its plane; B below it shares that edge. Lengths x h / 10."""
    s = h / 10.0
    V = s * np.array([[0, 0, 0], [10, 0, 0], [10, 4, 0], [7, 1.2, 0], [5, -0.3, 0], [3, 1.2, 0],
                      [0, 4, 0], [0, -10, 0], [10, -10, 0]], float)
    return PolygonMesh.from_faces(V, [[0, 1, 2, 3, 4, 5, 6], [0, 7, 8, 1]])


@pytest.mark.parametrize("h", [10.0, 10000.0])
def test_a_boundary_panel_that_crosses_itself_loses_the_vertex_beyond_its_edge(h):
    from sspq_workbench.fabrication.panel_geometry import is_simple_polygon

    mesh = crossed_boundary_panel(h)
    assert not is_simple_polygon(mesh.V[mesh.faces()[0], :2])
    cleaned = remove_boundary_slivers(mesh, h)
    check_valid(cleaned.mesh)
    assert (cleaned.crossed_fixed, cleaned.crossed_left) == (1, 0)
    assert all(is_simple_polygon(cleaned.mesh.V[f, :2]) for f in cleaned.mesh.faces())
    kept = {tuple(p) for p in cleaned.mesh.V.round(9)}
    assert tuple((h / 10.0) * np.array([5, -0.3, 0.0]).round(9)) not in kept
    # vertices are only removed: every kept one is an input vertex
    assert kept <= {tuple(p) for p in mesh.V.round(9)}
    assert cleaned.mesh.face_count == 2


def test_a_simple_panel_is_not_counted_as_crossed():
    mesh, _ = clipped_grid(0.5)
    cleaned = remove_boundary_slivers(mesh, 1.0)
    assert (cleaned.crossed_fixed, cleaned.crossed_left) == (0, 0)
