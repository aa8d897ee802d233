"""Creases (groins): found on exact two-plane and two-cylinder meshes, kept sharp by the
reference surface, and laid on integer iso-lines of the map (sspq_workbench.mesh.crease_edges,
reference_surface, integer_grid_map's creases; docs/benchmarks/corpus.md, "The cross
vault's split panels")."""

import math

import numpy as np
import pytest

import sspq_workbench as sspq
from sspq_workbench import samples
from sspq_workbench._native import helper
from sspq_workbench.mesh.crease_edges import crease_edges, dihedral_angles
from sspq_workbench.mesh.reference_surface import interpolating_loop, reference_surface
from sspq_workbench.remesh.cut_graph import cut_graph
from sspq_workbench.remesh.integer_grid_map import integer_grid_map
from sspq_workbench.mesh.polygon_mesh import PolygonMesh


def grid(xs, ys, diagonal_up):
    """A grid over xs x ys split into triangles along each cell's diagonal from its lower
    left corner where diagonal_up(i, j), else along the other one."""
    X, Y = np.meshgrid(xs, ys)
    V = np.column_stack((X.ravel(), Y.ravel(), np.zeros(X.size)))
    nx = len(xs)
    F = []
    for j in range(len(ys) - 1):
        for i in range(nx - 1):
            a, b, c, d = j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i
            F += [(a, b, c), (a, c, d)] if diagonal_up(i, j) else [(a, b, d), (b, c, d)]
    return V, np.array(F, dtype=np.int64)


def edge_set(E):
    return {tuple(sorted(map(int, e))) for e in E}


def test_a_roof_of_two_planes_has_exactly_its_ridge_as_crease():
    # Two planes at slope 30 degrees each way meet along x = 0: a dihedral angle of 60.
    V, F = grid(np.linspace(-1, 1, 13), np.linspace(0, 1.5, 10), lambda i, j: (i + j) % 2 == 0)
    V[:, 2] = -np.abs(V[:, 0]) * math.tan(math.radians(30))
    ridge = np.flatnonzero(np.isclose(V[:, 0], 0))
    expected = {tuple(sorted((int(a), int(b)))) for a, b in zip(ridge[:-1], ridge[1:])}
    found = crease_edges(V, F)
    assert edge_set(found) == expected
    edges, angle = dihedral_angles(V, F)
    on_ridge = np.array([tuple(e) in expected for e in edges.tolist()])
    assert np.allclose(angle[on_ridge], 60.0) and np.allclose(angle[~on_ridge], 0.0, atol=1e-5)
    # the same roof at a tenth of the angle (6 degrees) is no crease
    V[:, 2] *= 0.1
    assert len(crease_edges(V, F)) == 0


def two_cylinder_vault(n=24):
    """A groin vault of two semicircular barrels of radius 1 over [-0.95, 0.95]^2,
    z = min(sqrt(1 - x^2), sqrt(1 - y^2)), the cells split along the plan's diagonals so that
    the groins (|x| = |y|) are mesh edges; and the exact dihedral angle across the groin at
    plan distance r from the crown, arccos(1 - r^2 / 2) (the barrels' normals (x, 0, z) and
    (0, y, z) at x = y = r / sqrt 2)."""
    xs = np.linspace(-0.95, 0.95, n + 1)
    V, F = grid(xs, xs, lambda i, j: (i < n // 2) == (j < n // 2))
    V[:, 2] = np.minimum(np.sqrt(1 - V[:, 0] ** 2), np.sqrt(1 - V[:, 1] ** 2))
    return V, F


def test_the_groins_of_a_two_cylinder_vault_are_found_where_they_are_sharp():
    V, F = two_cylinder_vault()
    found = crease_edges(V, F)
    on_groin = np.isclose(np.abs(V[:, 0]), np.abs(V[:, 1]))
    assert on_groin[found].all()             # nothing off the groins
    edges, angle = dihedral_angles(V, F)
    groin = on_groin[edges].all(axis=1)
    r = np.linalg.norm(V[edges[groin]].mean(axis=1)[:, :2], axis=1)
    exact = np.degrees(np.arccos(1 - r ** 2 / 2))
    # the mesh's dihedral angle across the groin is the exact one to 2 degrees (measured 0.5)
    assert np.abs(angle[groin] - exact).max() < 2.0
    kept = edge_set(found)
    groin_edges = edges[groin]
    found_here = np.array([tuple(e) in kept for e in groin_edges.tolist()])
    # found wherever the groin is sharper than 27 degrees, not where it is flatter than 23
    # (the weak threshold is 25: the crease is followed from the corners to there)
    assert found_here[exact > 27].all() and not found_here[exact < 23].any()
    assert found_here.sum() >= 0.5 * len(groin_edges)


def test_the_reference_surface_keeps_a_crease_sharp_and_interpolates():
    V, F = two_cylinder_vault(12)
    creases = crease_edges(V, F)
    W, G = interpolating_loop(V, F, 3, creases=creases)
    R, _ = interpolating_loop(V, F, 3)
    assert np.abs(W[:len(V)] - V).max() < 1e-9 and np.abs(R[:len(V)] - V).max() < 1e-9
    # fine vertices on the groin between the input's: on the kept crease, the fine mesh
    # stays on the groin's plan diagonal (the two B-spline sides meet there); the rounded
    # surface is a smooth valley (groins are valleys seen from above) between barrels
    ref = reference_surface(V, F, panel_size=0.1)
    assert ref.levels >= 1 and len(ref.fine_creases) == 2 ** ref.levels * len(creases)
    ends = np.unique(ref.fine_creases)
    assert np.abs(np.abs(ref.V[ends, 0]) - np.abs(ref.V[ends, 1])).max() < 1e-9
    edges, angle = dihedral_angles(ref.V, ref.F)
    fine = edge_set(ref.fine_creases)
    on = np.array([tuple(e) in fine for e in edges.tolist()])
    _, rounded_angle = dihedral_angles(ref.rounded_V, ref.F)
    # sharp: the crease's dihedral angle is kept in the fine mesh (measured: 28 to 79
    # degrees along it, median 51); rounded: spread over several fine edges (median 12)
    assert np.median(angle[on]) > 2 * np.median(rounded_angle[on])
    assert np.median(angle[on]) > 25.0


def test_the_map_lays_a_crease_on_an_integer_iso_line():
    # A flat 3 x 2 rectangle, field along x and y, panels of 0.5: s = x / 0.5 + c. A line of
    # edges at x = 1.37 (s 2.74 + c) marked as a crease must land on an integer value of s.
    xs = np.unique(np.concatenate([np.linspace(0, 3, 13), [1.37]]))
    V, F = grid(xs, np.linspace(0, 2, 9), lambda i, j: (i + j) % 2 == 0)
    across = helper.validate_mesh(V, F)["face_across"]
    u = np.tile([1.0, 0.0, 0.0], (len(F), 1))
    v = np.tile([0.0, 1.0, 0.0], (len(F), 1))
    matching = np.where(across >= 0, 0, -1).astype(np.int64)
    cut = cut_graph(V, F, across, matching, PolygonMesh.from_faces(V, F).areas())
    line = np.flatnonzero(np.isclose(V[:, 0], 1.37))
    order = line[np.argsort(V[line, 1])]
    creases = np.column_stack((order[:-1], order[1:]))

    def s_on_line(grid_map):
        values = [grid_map.uv[f, c, 0] for f in range(len(F)) for c in range(3)
                  if np.isclose(V[F[f, c], 0], 1.37)]
        return np.array(values)

    free = s_on_line(integer_grid_map(V, F, u, v, cut, 0.5))
    along = s_on_line(integer_grid_map(V, F, u, v, cut, 0.5, creases=creases))
    distance = lambda s: np.abs(s - np.round(s))
    assert distance(free).min() > 0.1                     # without: s = 2.74 + an integer
    assert distance(along).max() < 1e-3 and np.ptp(along) < 1e-3


def test_the_cross_vault_keeps_more_quads_with_its_groins_on_grid_lines():
    shell = samples.corpus_shell("cross_vault")
    V = shell.V * 1000.0
    h = math.sqrt(PolygonMesh.from_faces(V, shell.F).areas().sum() / 500)
    result = sspq.remesh(V, shell.F, panel_size=h)
    assert len(result.reference.creases) == 36
    # remeshed panel corners on the groins (|x| = |y| in plan, to 1 mm) inside the 4.4 m
    # of them found as creases (4 arms of about 8 grid nodes each, and the crown):
    # measured 41, all within 0.1 mm (without the crease rows: 3)
    Q = result.quads.V
    on = (np.abs(np.abs(Q[:, 0]) - np.abs(Q[:, 1])) < 1.0) & (np.hypot(Q[:, 0], Q[:, 1]) < 6000)
    assert on.sum() >= 30


def test_the_cross_vault_converts_with_more_quads(tmp_path):
    from sspq_workbench import convert, write_mesh

    shell = samples.corpus_shell("cross_vault")
    write_mesh(str(tmp_path / "cross_vault.obj"), shell.V, shell.F)
    result = convert(str(tmp_path / "cross_vault.obj"), tmp_path / "out", units="m",
                     step=False)
    s = result.summary
    quads = int(np.sum(result.fabricated.mesh.corner_counts() == 4))
    # Measured at convert's default panel size (566 mm): 686 panels, 478 quads (70%), 82
    # split; 62% (117 split) with the groins rounded and not followed by the map.
    assert quads / s["panels"] > 0.66
    assert s["within_tolerance"] == s["panels"]
    assert s["max_distance_mm"] <= 1000.0 * shell.span / 500
