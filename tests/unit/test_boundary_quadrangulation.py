"""Cutting trimmed boundary polygons into quads along diagonals
(sspq_workbench.remesh.boundary_quadrangulation)."""

import math

import numpy as np
import pytest

from sspq_workbench._native import helper
from sspq_workbench.mesh.polygon_mesh import PolygonMesh
from sspq_workbench.remesh.boundary_quadrangulation import (
    BOUNDARY_CORNER_DEG, MIN_WIDTH_RATIO, quadrangulate_boundary_polygons)


def grid_with_opening(radius=0.5, sides=12, n=3, lift=0.0):
    """The unit grid on [-n, n]^2 with a regular `sides`-gon opening of the given radius
    about the node (0, 0), turned so that no vertex of it lies on a grid line: the four
    cells at the node are trimmed to polygons of three cell corners, the two points where
    the opening's edges cross the grid lines and the opening's vertices in between (sides / 4:
    octagons for 12 sides). lift: z = lift (x^2 - y^2), a saddle."""
    index, V = {}, []

    def vertex(p):
        key = tuple(np.round(p, 12))
        if key not in index:
            index[key] = len(V)
            V.append([p[0], p[1], lift * (p[0] ** 2 - p[1] ** 2)])
        return index[key]

    step = 2 * math.pi / sides
    angles = step / 2 + step * np.arange(sides)
    crossing = radius * math.cos(step / 2)          # where an opening edge crosses an axis
    faces = []
    for i in range(-n, n):
        for j in range(-n, n):
            cell = [np.array(p, dtype=float) for p in ((i, j), (i + 1, j), (i + 1, j + 1),
                                                       (i, j + 1))]
            at = [k for k, p in enumerate(cell) if not p.any()]
            if not at:
                faces.append([vertex(p) for p in cell])
                continue
            k = at[0]     # the cell's corner at the opening's centre, replaced by the notch
            towards_out, towards_in = cell[(k + 1) % 4], cell[k - 1]
            a_out = math.atan2(towards_out[1], towards_out[0])
            arc = sorted(((a - a_out) % (2 * math.pi) for a in angles
                          if (a - a_out) % (2 * math.pi) < math.pi / 2), reverse=True)
            notch = [crossing * towards_in] + \
                [radius * np.array([math.cos(a_out + a), math.sin(a_out + a)]) for a in arc] + \
                [crossing * towards_out]
            faces.append([vertex(p) for p in notch + cell[k + 1:] + cell[:k]])
    return PolygonMesh.from_faces(np.array(V, dtype=float), faces)


def notched_strip():
    """Two unit cells side by side whose common bottom corner is cut away by a V-notch of
    the boundary: two pentagons sharing the edge from the notch's tip (1, 0.4) to (1, 1)."""
    V = np.array([[0, 0, 0], [0.6, 0, 0], [1, 0.4, 0], [1.4, 0, 0], [2, 0, 0], [2, 1, 0],
                  [1, 1, 0], [0, 1, 0]], dtype=float)
    return PolygonMesh.from_faces(V, [[0, 1, 2, 6, 7], [2, 3, 4, 5, 6]])


def area(mesh):
    return sum(np.linalg.norm(0.5 * np.cross(mesh.V[f], np.roll(mesh.V[f], -1, axis=0))
                              .sum(axis=0)) for f in mesh.faces())


def directed_boundary(mesh):
    directed = {(a, b) for f in mesh.faces() for a, b in zip(f, f[1:] + f[:1])}
    return {(a, b) for a, b in directed if (b, a) not in directed}


def corner_turns_deg(P):
    e_in, e_out = P - np.roll(P, 1, axis=0), np.roll(P, -1, axis=0) - P
    cross = np.cross(e_in, e_out)[:, 2]
    return np.degrees(np.arctan2(cross, np.einsum("ij,ij->i", e_in, e_out)))


def check_cut(before, after, h):
    helper.polygon_vertex_rings(after.V, after.start, after.index)   # raises if non-manifold
    assert np.array_equal(after.V, before.V)                        # no vertex added or moved
    assert directed_boundary(after) == directed_boundary(before)    # outline kept
    assert area(after) == pytest.approx(area(before), rel=1e-12)    # covered as before
    for f in after.faces():
        if len(f) == 4:
            P = after.V[f]
            assert np.abs(corner_turns_deg(P)).min() >= BOUNDARY_CORNER_DEG - 1e-9
            from sspq_workbench.remesh.boundary_cleanup import panel_width
            assert panel_width(P) >= MIN_WIDTH_RATIO * h - 1e-12


@pytest.mark.parametrize("scale", [1.0, 1000.0])
def test_a_grid_trimmed_by_a_round_opening_ends_in_quads(scale):
    mesh = grid_with_opening()
    mesh = PolygonMesh(mesh.V * scale, mesh.start, mesh.index)
    counts = mesh.corner_counts()
    assert np.count_nonzero(counts == 8) == 4 and np.count_nonzero(counts == 4) == 32
    out, alone, pairs = quadrangulate_boundary_polygons(mesh, scale)
    assert (alone, pairs) == (4, 0)
    # each octagon is three quads: 32 + 4 x 3 panels, all quads
    assert out.face_count == 44 and np.all(out.corner_counts() == 4)
    check_cut(mesh, out, scale)


def test_two_pentagons_across_an_edge_become_three_quads():
    mesh = notched_strip()
    out, alone, pairs = quadrangulate_boundary_polygons(mesh, 1.0)
    assert (alone, pairs) == (0, 1)
    assert out.face_count == 3 and np.all(out.corner_counts() == 4)
    check_cut(mesh, out, 1.0)


def test_two_pentagons_on_either_side_of_a_quad_become_four_quads():
    # A row of three unit cells whose two outer bottom corners are cut off by the boundary:
    # pentagon, quad, pentagon; no two odd panels share an edge, so the three are one
    # decagon, four quads, with a diagonal at each of the quad's straight corners.
    V = np.array([[0, 0.3, 0], [0.3, 0, 0], [1, 0, 0], [2, 0, 0], [2.7, 0, 0], [3, 0.3, 0],
                  [3, 1, 0], [2, 1, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    mesh = PolygonMesh.from_faces(V, [[0, 1, 2, 8, 9], [2, 3, 7, 8], [3, 4, 5, 6, 7]])
    out, alone, groups = quadrangulate_boundary_polygons(mesh, 1.0)
    assert (alone, groups) == (0, 1)
    assert out.face_count == 4 and np.all(out.corner_counts() == 4)
    check_cut(mesh, out, 1.0)


def test_no_cut_leaves_a_quad_narrower_than_a_third_of_the_panel_size():
    # The notch's two pentagons at h = 4: every cut into quads leaves one narrower than h / 3
    mesh = notched_strip()
    out, alone, pairs = quadrangulate_boundary_polygons(mesh, 4.0)
    assert (alone, pairs) == (0, 0) and out is mesh


@pytest.mark.parametrize("fold_deg, made", [(0.0, 1), (0.05, 1), (10.0, 0)])
def test_two_flat_pentagons_folded_along_their_edge_are_not_cut_into_twisted_quads(fold_deg,
                                                                                  made):
    # Each pentagon is flat whatever the fold; a quad across the fold is twisted by about
    # fold x its width, so beyond QUAD_TWIST_RATIO of its size the pair is left.
    mesh = notched_strip()
    V = mesh.V.copy()
    right = V[:, 0] > 1.0
    V[right, 2] = (V[right, 0] - 1.0) * math.tan(math.radians(fold_deg))
    folded = PolygonMesh(V, mesh.start, mesh.index)
    out, alone, pairs = quadrangulate_boundary_polygons(folded, 1.0)
    assert (alone, pairs) == (0, made)
    assert out.face_count == (3 if made else 2)


def test_a_mesh_without_boundary_polygons_is_returned_as_it_is():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    mesh = PolygonMesh.from_faces(V, [[0, 1, 2, 3]])
    assert quadrangulate_boundary_polygons(mesh, 1.0) == (mesh, 0, 0)


def test_the_lattice_of_36_openings_keeps_most_of_its_panels_quads(tmp_path):
    """lattice_holes (corpus, 36 openings) at convert's default panel size: 46.8% of the
    final panels were quads before the trimmed polygons around its openings were cut into
    quads; 66.8% to 67.0% after (70.5% and 74.6% at 0.95 and 1.05 x that size; perforated
    67.0% to 75.6%). Every panel within the tolerance."""
    from sspq_workbench import convert, samples, write_mesh

    shell = samples.corpus_shell("lattice_holes")
    write_mesh(str(tmp_path / "lattice.obj"), shell.V, shell.F)
    result = convert(str(tmp_path / "lattice.obj"), tmp_path / "out", units="m", step=False)
    mesh = result.fabricated.mesh
    assert np.mean(mesh.corner_counts() == 4) >= 0.60
    assert result.remeshed.measures["boundary_polygons_cut"] + \
        result.remeshed.measures["boundary_polygon_groups_cut"] >= 20
    assert result.summary["within_tolerance"] == result.summary["panels"]
