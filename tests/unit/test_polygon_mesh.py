"""PolygonMesh geometry: vector areas, areas and longest diagonals against exact values."""

import math

import numpy as np
import pytest

from sspq_workbench.mesh.polygon_mesh import PolygonMesh


def mixed_mesh():
    """A unit square, a right triangle (legs 3, 4), a regular hexagon of side 2 and an
    L-shaped hexagon, side by side in the plane z = 0, counter-clockwise."""
    hexagon = [(10 + 2 * math.cos(a), 2 * math.sin(a), 0.0)
               for a in np.arange(6) * math.pi / 3]
    ell = [(20, 0, 0), (22, 0, 0), (22, 1, 0), (21, 1, 0), (21, 3, 0), (20, 3, 0)]
    V = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                  (3, 0, 0), (6, 0, 0), (3, 4, 0)] + hexagon + ell, dtype=float)
    return PolygonMesh.from_faces(V, [[0, 1, 2, 3], [4, 5, 6], list(range(7, 13)),
                                      list(range(13, 19))])


def test_areas_are_exact():
    mesh = mixed_mesh()
    assert mesh.areas() == pytest.approx([1.0, 6.0, 6 * math.sqrt(3.0), 4.0], abs=1e-12)
    assert np.allclose(mesh.vector_areas()[:, :2], 0.0, atol=1e-12)
    assert np.all(mesh.vector_areas()[:, 2] > 0)  # counter-clockwise about +z


def test_vector_area_of_a_skew_quad_is_half_the_cross_of_its_diagonals():
    V = np.array([(0, 0, 0), (2, 0, 0.3), (2, 1, -0.2), (0, 1, 0.5)], dtype=float)
    mesh = PolygonMesh.from_faces(V, [[0, 1, 2, 3]])
    expected = 0.5 * np.cross(V[2] - V[0], V[3] - V[1])
    assert np.allclose(mesh.vector_areas()[0], expected, atol=1e-12)


def test_longest_diagonals_skip_neighbouring_corners():
    mesh = mixed_mesh()
    # square: sqrt 2; triangle: its longest edge 5; hexagon: twice the side; L: corner
    # (22, 0) to (20, 3)
    assert mesh.longest_diagonals() == pytest.approx(
        [math.sqrt(2.0), 5.0, 4.0, math.sqrt(13.0)], abs=1e-12)
    # a flat trapezoid whose long side (10) is longer than both diagonals
    V = np.array([(0, 0, 0), (10, 0, 0), (5.1, 1, 0), (4.9, 1, 0)], dtype=float)
    trapezoid = PolygonMesh.from_faces(V, [[0, 1, 2, 3]])
    assert trapezoid.longest_diagonals() == pytest.approx([math.hypot(5.1, 1.0)], abs=1e-12)


def test_subset_keeps_the_faces_and_only_their_vertices():
    mesh = mixed_mesh()
    part = mesh.subset(np.array([False, True, False, True]))
    assert part.faces() == [[0, 1, 2], [3, 4, 5, 6, 7, 8]]
    np.testing.assert_array_equal(part.V, mesh.V[[4, 5, 6] + list(range(13, 19))])
    assert part.areas() == pytest.approx([6.0, 4.0], abs=1e-12)
