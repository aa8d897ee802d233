"""Planarisation, panel outlines, report numbers and cut sheets (issue 5), without FreeCAD.

The report is checked against an independent recomputation from the files written (quads.obj
parsed here, planes by SVD, rings from the faces), not against the code that wrote it.
"""

import csv
import json
import math
import os
import re

import numpy as np
import pytest

import sspq_workbench as sspq
from lifted_quad_grids import folded_sliver, grid_triangles, lifted_quad_grid, perturb, quad_grid
from sspq_workbench._native import helper
from sspq_workbench.fabrication.cut_sheets import (MIRRORED_MARK, layout_cut_sheets, write_cut_sheets_dxf,
                                                 write_cut_sheets_svg)
from sspq_workbench.fabrication.panel_pairs import pair_panels
from sspq_workbench.errors import FreeCADMissingError, InvalidMeshError
from sspq_workbench.fabrication.fabrication import fabricate
from sspq_workbench.fabrication.freecad_import import freecad_modules
from sspq_workbench.fabrication.joint_table import joint_table
from sspq_workbench.fabrication.panel_geometry import (is_simple_polygon, panel_cuts,
                                                       panel_names, panel_outlines,
                                                       panel_planes, polygon_area,
                                                       simple_polygons)
from sspq_workbench.fabrication.planarize import PlanarizeWeights, planarize


# --- independent recomputation helpers ---------------------------------------------------

def read_obj(path):
    """(V, faces) of an OBJ file, parsed here (1-based indices, optional /vt/vn)."""
    V, faces = [], []
    with open(path) as stream:
        for line in stream:
            fields = line.split()
            if fields and fields[0] == "v":
                V.append([float(x) for x in fields[1:4]])
            elif fields and fields[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in fields[1:]])
    return np.array(V), faces


def plane_deviation(P):
    """Largest distance of the points P (k, 3) from their least-squares plane (SVD)."""
    C = P - P.mean(axis=0)
    normal = np.linalg.svd(C)[2][-1]
    return np.abs(C @ normal).max(), normal


def gamma_of(V, faces):
    values = []
    for f in faces:
        if len(f) != 4:
            continue
        a, b, c, d = V[f]
        volume = abs(np.dot(b - a, np.cross(c - a, d - a))) / 6
        area = 0.5 * np.linalg.norm(np.cross(c - a, d - b))
        values.append(volume / area ** 1.5)
    return np.mean(values)


def phi_of(V, faces):
    """Eq. 8 over interior valence-4 vertices: the two neighbours that share no face are
    opposite (they continue one parameter line)."""
    neighbours, face_pairs, edge_faces = {}, {}, {}
    for fi, f in enumerate(faces):
        k = len(f)
        for c in range(k):
            v, nxt, prv = f[c], f[(c + 1) % k], f[c - 1]
            neighbours.setdefault(v, set()).update((nxt, prv))
            face_pairs.setdefault(v, set()).add(frozenset((nxt, prv)))
            edge_faces.setdefault(frozenset((v, nxt)), []).append(fi)
    boundary = {v for e, fs in edge_faces.items() if len(fs) == 1 for v in e}
    total, count = 0.0, 0
    for v, ring in neighbours.items():
        if v in boundary or len(ring) != 4:
            continue
        ring = sorted(ring)
        opposite = [(a, b) for i, a in enumerate(ring) for b in ring[i + 1:]
                    if frozenset((a, b)) not in face_pairs[v]]
        assert len(opposite) == 2
        for a, b in opposite:
            u, w = V[a] - V[v], V[b] - V[v]
            angle = np.arctan2(np.linalg.norm(np.cross(u, w)), np.dot(u, w))
            total += abs(np.pi - angle)
        count += 1
    return total / (2 * count)


def dxf_entities(path):
    """POLYLINE vertex lists and TEXT (point, string) of a DXF file, parsed here."""
    with open(path) as stream:
        lines = [line.strip() for line in stream]
    pairs = list(zip(lines[0::2], lines[1::2]))
    polylines, texts, i = [], [], 0
    while i < len(pairs):
        code, value = pairs[i]
        if code == "0" and value == "POLYLINE":
            points, layer = [], None
            i += 1
            while pairs[i] != ("0", "SEQEND"):
                if pairs[i] == ("8", "PANELS") and layer is None:
                    layer = "PANELS"
                if pairs[i] == ("0", "VERTEX"):
                    group = dict(pairs[i + 1:i + 5])
                    points.append((float(group["10"]), float(group["20"])))
                i += 1
            polylines.append((layer, np.array(points)))
        elif code == "0" and value == "TEXT":
            group = {}
            i += 1
            while pairs[i][0] != "0":
                group.setdefault(pairs[i][0], pairs[i][1])
                i += 1
            texts.append(((float(group["10"]), float(group["20"])), group["1"]))
            continue
        i += 1
    return [p for layer, p in polylines if layer == "PANELS"], texts


def inside(point, polygon):
    x, y = point
    a, b = polygon, np.roll(polygon, -1, axis=0)
    straddles = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return np.count_nonzero(straddles & (x < xs)) % 2 == 1


def edge_lengths(P):
    return np.linalg.norm(np.roll(P, -1, axis=0) - P, axis=1)


# --- fixtures ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def dome():
    """A small dome (10 m span) with a lifted 700 mm grid, vertices moved by 1.5 mm noise."""
    V, F = sspq.sample("dome", faces=3000)
    quads = perturb(lifted_quad_grid(V, F, 700.0), 1.5, seed=4)
    return quads, V, F


@pytest.fixture(scope="module")
def dome_result(dome, tmp_path_factory):
    quads, V, F = dome
    out = tmp_path_factory.mktemp("dome_panels")
    result = fabricate(quads, V, F, out_dir=out, tolerance=0.5, thickness=12, gap=0.0,
                       step=False)
    return result, out


# --- planarisation --------------------------------------------------------------------------

def test_perturbed_flat_grid_is_planarised_to_the_tolerance():
    grid = quad_grid(10, 8, 2000, 1600)
    noisy = perturb(grid, 2.0, seed=2)
    V, F = grid_triangles(20, 2000, 1600)
    before = max(plane_deviation(noisy.V[f])[0] for f in noisy.faces())
    assert before > 2.0
    result = planarize(noisy, V, F, tolerance=0.5)
    assert result.reached_tolerance and result.stop_reason == "tolerance"
    after = [plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()]
    assert max(after) <= 0.5
    assert result.max_deviation_mm[0] == pytest.approx(before, rel=1e-12)
    assert result.max_deviation_mm[-1] == pytest.approx(max(after), rel=1e-9)
    np.testing.assert_array_equal(result.mesh.index, noisy.index)


# The planariser's weights before the distance slack: every vertex pulled onto the surface,
# the boundary held exactly.
EXACT_HOLD = dict(weights=PlanarizeWeights(closeness=5.0, boundary=3000.0, position=0.3),
                  distance_slack=0.0, boundary_slack=0.0)


def test_twisted_grid_is_planarised_and_boundary_of_a_covering_mesh_stays():
    # The dome's lifted grid, 500 mm panels: twisted quads (the plan grid is no conjugate net
    # of the dome) and trimmed boundary polygons whose outer corners lie on the boundary.
    # By default the boundary may give way by up to the slack (half the split distance, 10
    # mm), held exactly it stays within a quarter of the tolerance.
    V, F = sspq.sample("dome", faces=3000)
    quads = lifted_quad_grid(V, F, 500.0)
    _, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    for options, boundary_limit in (({}, 20.0), (EXACT_HOLD, 0.25 * 0.5)):
        result = planarize(quads, V, F, tolerance=0.5, **options)
        assert result.reached_tolerance
        assert result.max_deviation_mm[0] > 2.0
        assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
        np.testing.assert_array_equal(result.held_boundary, on_boundary)
        _, to_boundary = helper.reference_distances(result.mesh.V[on_boundary], V, F)
        assert to_boundary.max() < boundary_limit   # 13.1 and 0.04 mm measured


def test_remesh_output_of_the_square_vault_reaches_the_tolerance():
    # 1000 panels on the 10 m vault, slivers collapsed by the remesh stage: the default
    # weights reach 0.5 mm everywhere, the boundary within the split distance (20 mm) of
    # the supports.
    V, F = sspq.sample("square", faces=8000)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1).sum()
    quads = sspq.remesh(V, F, panel_size=float(np.sqrt(area / 1000))).quads
    result = planarize(quads, V, F, tolerance=0.5)
    assert result.stop_reason == "tolerance"
    assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
    distance, to_boundary = helper.reference_distances(result.mesh.V, V, F)
    assert distance.max() < 0.0025 * 10000.0
    assert to_boundary[result.held_boundary].max() < 20.0   # 8.4 mm measured


HYPAR_C = 2000.0 ** 2 / 600.0  # z = (x - 1000) (y - 1000) / c over a 2 m square, mm


def asymptotic_hypar_grid():
    """(grid, V, F): a 10 x 10 grid of 160 mm quads along the asymptotic lines of the
    hyperbolic paraboloid HYPAR_C, and the paraboloid as 80 x 80 squares in triangles."""
    hypar = lambda x, y: (x - 1000) * (y - 1000) / HYPAR_C  # noqa: E731
    grid = quad_grid(10, 10, 1600, 1600, lambda x, y: hypar(x + 200, y + 200))
    grid = sspq.PolygonMesh(grid.V + [200.0, 200.0, 0.0], grid.start, grid.index)
    V, F = grid_triangles(80, 2000, 2000, hypar)
    return grid, V, F


@pytest.mark.parametrize("tolerance", [0.5, 0.2])
def test_asymptotic_grid_leaves_the_surface_rather_than_shrinking(tolerance):
    # z = (x - 1000) (y - 1000) / c: a 10 x 10 grid of 160 mm quads along the asymptotic
    # lines, twist tau = h^2 / c each. Planar within t needs the vertices to move along the
    # normal by (tau - 2 t) (i - 5) (j - 5), 25 (tau - 2 t) at the corners; shrinking the
    # grid in plan would flatten it too, at the cost of the panel layout.
    # With a distance slack of 1 m nothing holds the grid to the surface but its tangential
    # position.
    grid, V, F = asymptotic_hypar_grid()
    result = planarize(grid, V, F, tolerance=tolerance, split_distance=math.inf,
                       distance_slack=1000.0)
    assert result.stop_reason == "tolerance"
    assert len(result.split_faces) == 0
    needed = (160.0 ** 2 / HYPAR_C - 2 * tolerance) * 25
    assert 0.5 * needed < result.max_distance_mm[-1] < 1.5 * needed   # 1.03 to 1.07 measured
    assert np.abs(result.mesh.V[:, :2] - grid.V[:, :2]).max() < 0.25 * needed   # 0.09 to 0.1


def test_panels_that_cannot_stay_on_the_surface_are_split_into_triangles():
    # The asymptotic grid above (the worst case: no planar quad fits it), whose planar panels
    # would end up to 150 mm off the 2 m hypar: with the default limit (span / 500 = 4 mm)
    # the panels with corners beyond it are cut into triangles, the rest planarised again.
    grid, V, F = asymptotic_hypar_grid()
    result = planarize(grid, V, F, tolerance=0.5)
    assert result.split_distance_mm == pytest.approx(4.0)
    assert result.stop_reason == "tolerance"
    assert result.max_distance_mm[-1] <= 4.0
    split = result.split_faces
    # The needed move grows like (i - 5) (j - 5): only the four quads at the saddle point, whose
    # corners need at most tau - 2 t = 2.8 mm, stay quads.
    np.testing.assert_array_equal(np.setdiff1d(np.arange(100), split), [44, 45, 54, 55])
    faces = result.mesh.faces()
    assert len(faces) == 100 + len(split)           # a quad becomes two triangles
    assert all(len(faces[f]) == 3 for f in split)   # the first keeps the panel's index
    for f in split:
        pieces = np.flatnonzero(result.split_from == f)
        assert len(pieces) == 2 and pieces[0] == f and pieces[1] >= 100
        assert set(faces[pieces[0]] + faces[pieces[1]]) == set(grid.faces()[f])
    # Unsplit quads keep their index and corners; the areas add up to the grid's.
    kept = np.setdiff1d(np.arange(100), split)
    np.testing.assert_array_equal(result.split_from[kept], kept)
    assert [faces[f] for f in kept] == [grid.faces()[f] for f in kept]
    assert result.mesh.areas().sum() == pytest.approx(
        sspq.PolygonMesh(result.mesh.V, grid.start, grid.index).areas().sum(), rel=1e-3)


def test_panels_that_stall_above_the_tolerance_are_split_into_triangles():
    # 600 mm panels on the 8000-face L-shape, its boundary held exactly: unsplit, the
    # planariser stalls 0.78 mm from planar; split where it stalls or strays, every panel ends
    # within the tolerance and the span / 500 of the shell (58 of 339 panels split).
    V, F = sspq.sample("lshape", faces=8000)
    quads = sspq.remesh(V, F, panel_size=600.0).quads
    unsplit = planarize(quads, V, F, tolerance=0.5, split_distance=math.inf, **EXACT_HOLD)
    assert unsplit.stop_reason == "stalled" and unsplit.max_deviation_mm[-1] > 0.5
    assert len(unsplit.split_faces) == 0
    result = planarize(quads, V, F, tolerance=0.5, **EXACT_HOLD)
    assert result.stop_reason == "tolerance"
    assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
    distance, _ = helper.reference_distances(result.mesh.V, V, F)
    assert distance.max() <= 10000.0 / 500
    assert 0 < len(result.split_faces) < 0.2 * quads.face_count
    assert all(len(f) == 3 for f in (result.mesh.faces()[g] for g in result.split_faces))
    assert set(result.split_reasons) == set(result.split_faces.tolist())
    assert set(result.split_reasons.values()) == {"stalled", "distance"}


def test_with_the_distance_slack_few_panels_are_split():
    # 580 mm panels on the L-shape with the default weights: the boundary may give way and
    # the panels lie off the shell by up to half the split distance everywhere rather than far
    # off at a few corners. Unsplit they reach the tolerance 24 mm (more than the span / 500)
    # off the shell; 2 panels split (against 33 held exactly) bring every corner within it.
    V, F = sspq.sample("lshape", faces=8000)
    quads = sspq.remesh(V, F, panel_size=580.0).quads
    unsplit = planarize(quads, V, F, tolerance=0.5, split_distance=math.inf)
    assert unsplit.stop_reason == "tolerance" and len(unsplit.split_faces) == 0
    assert unsplit.max_distance_mm[-1] > 10000.0 / 500
    result = planarize(quads, V, F, tolerance=0.5)
    assert result.stop_reason == "tolerance"
    distance, to_boundary = helper.reference_distances(result.mesh.V, V, F)
    assert distance.max() <= 10000.0 / 500
    assert to_boundary[result.held_boundary].max() <= 10000.0 / 500
    assert 0 < len(result.split_faces) <= 0.05 * quads.face_count
    assert set(result.split_reasons.values()) == {"distance"}


@pytest.mark.parametrize("shell", ["bundled dome", "canopy"])
def test_a_panel_within_the_tolerance_ends_at_most_a_tenth_of_it_less_flat(shell):
    # Issue 15: at convert's default panel size on the bundled dome (500 panels) and on the
    # corpus canopy (558), a panel that came within the tolerance ends at most 10% of it less
    # flat than it came, or is listed with why. Before each face was held to its input
    # deviation, 85 of the dome's 501 panels and 55 of the canopy's 593 ended up to 0.40 mm
    # less flat; now 4 and 8 are listed.
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.fabrication.fabrication import _reference
    from sspq_workbench.mesh.mesh_io import read_mesh
    from sspq_workbench.samples import bundled_sample_path, corpus_shell
    if shell == "bundled dome":
        V, F = read_mesh(str(bundled_sample_path("dome")))
    else:
        V, F = corpus_shell(shell).V * 1000.0, corpus_shell(shell).F
    remeshed = sspq.remesh(V, F, panel_size=default_panel_size(V, F))
    reference = _reference(remeshed.reference, V, F, remeshed.quads)
    result = planarize(remeshed.quads, reference.V, reference.F, tolerance=0.5)
    mesh = result.mesh
    before = helper.polygon_planes(remeshed.quads.V, mesh.start, mesh.index)[2]
    after = helper.polygon_planes(mesh.V, mesh.start, mesh.index)[2]
    came_flat = before <= 0.5
    worse = np.flatnonzero(came_flat & (after > before + 0.05))
    assert sorted(result.less_flat) == worse.tolist()
    assert len(worse) <= 0.03 * mesh.face_count
    assert set(result.less_flat.values()) <= {"boundary", "closeness"}
    assert after.max() <= 0.5


def test_a_quad_is_split_along_the_diagonal_on_the_surface():
    # The reference is the quad folded along its diagonal 0-2: that diagonal lies on it, the
    # other one 50 mm off; likewise for a non-convex hexagon, ear clipping keeps every
    # triangle inside the polygon.
    from sspq_workbench.fabrication.panel_splitting import split_into_triangles
    V = np.array([[0.0, 0, 0], [1000, 0, 100], [1000, 1000, 0], [0, 1000, 100]])
    quad = sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3]])
    folded = helper.ReferenceTree(V, np.array([[0, 1, 2], [0, 2, 3]]))
    mesh, split_from = split_into_triangles(quad, [0], folded)
    assert mesh.faces() == [[0, 1, 2], [0, 2, 3]]
    np.testing.assert_array_equal(split_from, [0, 0])
    mesh, _ = split_into_triangles(quad, [0], helper.ReferenceTree(V, np.array([[0, 1, 3],
                                                                                 [1, 2, 3]])))
    assert sorted(map(sorted, mesh.faces())) == [[0, 1, 3], [1, 2, 3]]
    L = np.array([[0.0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]]) * 1000
    hexagon = sspq.PolygonMesh.from_faces(L, [[0, 1, 2, 3, 4, 5]])
    mesh, split_from = split_into_triangles(hexagon, [0], helper.ReferenceTree(
        L, np.array([[0, 1, 2], [0, 2, 5]])))
    assert len(mesh.faces()) == 4 and list(split_from) == [0, 0, 0, 0]
    assert mesh.areas().sum() == pytest.approx(3e6)       # the L's area: no triangle outside
    assert np.all(mesh.vector_areas()[:, 2] > 0)         # all oriented like the polygon


def test_planar_mesh_is_left_unchanged():
    radius = 3000.0
    cylinder = lambda x, y: np.sqrt(radius ** 2 - (x - 1500) ** 2)  # noqa: E731
    grid = quad_grid(12, 6, 3000, 1500, cylinder)
    V, F = grid_triangles(48, 3000, 1500, cylinder)
    result = planarize(grid, V, F, tolerance=1e-6)
    assert result.iterations == 0 and result.reached_tolerance
    np.testing.assert_array_equal(result.mesh.V, grid.V)


def test_iteration_limit_is_reported():
    grid = perturb(quad_grid(6, 6, 1200, 1200), 3.0, seed=5)
    V, F = grid_triangles(12, 1200, 1200)
    result = planarize(grid, V, F, tolerance=1e-9, max_iterations=4)
    assert not result.reached_tolerance and result.stop_reason == "iteration limit"
    assert result.iterations == 4 and len(result.mean_distance_mm) == 5


@pytest.mark.parametrize("slack", ["distance_slack", "boundary_slack"])
@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf, "far"])
def test_a_bad_slack_is_a_clear_error(slack, value):
    grid = quad_grid(2, 2, 400, 400)
    V, F = grid_triangles(4, 400, 400)
    with pytest.raises(ValueError, match=f"{slack} must be a length in mm >= 0"):
        planarize(grid, V, F, **{slack: value})


def test_a_given_reference_tree_gives_the_same_planarisation():
    grid = perturb(quad_grid(6, 6, 1200, 1200), 3.0, seed=5)
    V, F = grid_triangles(12, 1200, 1200)
    own = planarize(grid, V, F, tolerance=0.5)
    given = planarize(grid, V, F, tolerance=0.5, reference_tree=helper.ReferenceTree(V, F))
    assert given.iterations == own.iterations
    np.testing.assert_allclose(given.mesh.V, own.mesh.V, rtol=0, atol=1e-9)
    coarse = helper.ReferenceTree(*grid_triangles(6, 1200, 1200))
    with pytest.raises(ValueError, match=f"triangle count is {coarse.triangle_count}, not {len(F)}"):
        planarize(grid, V, F, reference_tree=coarse)
    with pytest.raises(TypeError, match="reference_tree must be the helper's ReferenceTree"):
        planarize(grid, V, F, reference_tree=(V, F))


# --- panel outlines ------------------------------------------------------------------------

def test_simple_polygons_are_told_apart_together_and_one_by_one():
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    outlines = [square, square[[0, 1, 3, 2]],                  # a bow tie crosses itself
                square[::-1],                                  # clockwise
                np.array([[0.0, 0], [2, 0], [2, 1], [1, 0.2], [0, 1]]),   # non-convex
                np.array([[0.0, 0], [2, 0], [2, 2], [1, -1], [0, 2]]),    # edges 1-2, 3-4 cross
                square[:3], square[[0, 2, 1]],                 # a triangle, turned over
                np.array([[0.0, 0], [1, 0], [1, 1], [1, 1], [0, 1]])]     # repeated corner
    expected = [True, False, False, True, False, True, False, False]
    assert simple_polygons(outlines).tolist() == expected
    assert [is_simple_polygon(o) for o in outlines] == expected
    assert simple_polygons([]).shape == (0,)



def test_a_sliver_narrower_than_the_gap_is_cut_flush_and_listed():
    """A 2 mm sliver beside two 800 mm panels takes no 10 mm joint: it is cut without the gap
    on its side (its neighbour keeps its 5 mm), and is listed, instead of stopping the job."""
    V = np.array([[0, 0, 0], [800, 0, 0], [800, 500, 0], [0, 500, 0], [1600, 0, 0],
                  [1600, 500, 0], [800, -2, 0.0]])
    mesh = sspq.PolygonMesh(V, [0, 4, 8, 11], [0, 1, 2, 3, 1, 4, 5, 2, 0, 6, 1])
    cuts = panel_cuts(mesh, panel_planes(mesh), gap=10.0)
    assert cuts.flush_panels == ["P2"]
    assert polygon_area(cuts.blank[0]) == pytest.approx(790 * 490, rel=1e-9)  # 5 mm each side
    assert polygon_area(cuts.blank[2]) == pytest.approx(800 * 2 / 2, rel=1e-9)


@pytest.mark.parametrize("gap", [0.0, 10.0])
def test_a_sliver_too_narrow_for_its_bevels_is_cut_square(gap):
    """Cut on the bisector of a 12 degree fold, 10 mm glass leans 1.05 mm over a 0.3 mm
    sliver: it has no top face. It is cut square instead, its neighbour taking the whole
    fold, on the same plane (so the two still never overlap)."""
    mesh = folded_sliver()
    cuts = panel_cuts(mesh, panel_planes(mesh), gap=gap, thickness=10.0)
    assert cuts.square_panels == ["P1"]
    assert cuts.flush_panels == (["P1"] if gap else [])
    shared = mesh.start[1] + 2                   # the sliver's corner on edge 2 -> 1
    big = cuts.twin[shared]
    assert big == 1
    assert cuts.bevel_deg[mesh.start[1]:mesh.start[2]] == pytest.approx([0, 0, 0], abs=1e-6)
    assert cuts.bevel_deg[big] == pytest.approx(12.0, abs=1e-6)
    np.testing.assert_allclose(cuts.cut_normal[big], -cuts.cut_normal[shared], atol=1e-15)
    np.testing.assert_allclose(cuts.bottom[1], cuts.top[1], atol=1e-6)   # square edges
    # the big panel keeps its half gap (normal to the cut plane, 12 degrees off its own
    # normal) on that edge at the bottom face, 10 tan 12 degrees less on top (its bevel)
    right = [cuts.bottom[0][:, 0].max(), cuts.top[0][:, 0].max()]
    inset = gap / 2 / np.cos(np.radians(12)) + panel_planes(mesh).origin[0, 0]
    assert right == pytest.approx([800 - inset, 800 - inset - 10 * np.tan(np.radians(12))],
                                  abs=1e-6)


def test_joint_gap_shrinks_a_rectangle_by_the_gap():
    mesh = sspq.PolygonMesh(np.array([[0, 0, 0], [800, 0, 0], [800, 500, 0], [0, 500, 0.0]]),
                            [0, 4], [0, 1, 2, 3])
    planes = panel_planes(mesh)
    outline = panel_outlines(mesh, planes, gap=10.0)[0]
    assert polygon_area(outline) == pytest.approx(790 * 490, rel=1e-12)
    np.testing.assert_allclose(sorted(edge_lengths(outline)), [490, 490, 790, 790], rtol=1e-12)
    with pytest.raises(ValueError, match=r"joint gap of 600 mm is too large for panel P0"):
        panel_outlines(mesh, planes, gap=600.0)
    with pytest.raises(ValueError, match="joint gap must be a length in mm >= 0"):
        panel_outlines(mesh, planes, gap=-1.0)


def test_joint_gap_drops_an_edge_it_turns_round():
    # A 400 x 300 rectangle with its top right corner cut by a 2.8 mm chamfer: moved 5 mm in,
    # the chamfer turns round and the outline is the 390 x 290 rectangle.
    V = np.array([[0, 0, 0], [400, 0, 0], [400, 298, 0], [398, 300, 0], [0, 300, 0.0]])
    mesh = sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3, 4]])
    outline = panel_outlines(mesh, panel_planes(mesh), gap=10.0)[0]
    assert len(outline) == 4
    assert polygon_area(outline) == pytest.approx(390 * 290, rel=1e-12)


def test_a_panel_that_crosses_itself_is_named():
    # Corners taken in the order 0, 2, 1, 3: the outline is a bow tie.
    V = np.array([[0, 0, 0], [400, 0, 0], [400, 300, 0], [0, 250, 0]], dtype=float)
    mesh = sspq.PolygonMesh.from_faces(V, [[0, 2, 1, 3]])
    with pytest.raises(InvalidMeshError, match=r"1 panels cross themselves .*\(P0\)"):
        panel_outlines(mesh, panel_planes(mesh))


def test_panel_names_are_padded_face_indices():
    assert panel_names(3) == ["P0", "P1", "P2"]
    assert panel_names(1200)[[0, 17, 1199][1]] == "P0017"


# --- the report ----------------------------------------------------------------------------

def test_report_matches_a_recomputation_from_quads_obj(dome_result):
    result, out = dome_result
    V, faces = read_obj(out / "quads.obj")
    np.testing.assert_allclose(V, result.mesh.V, rtol=0, atol=1e-9)
    summary = json.loads((out / "report.json").read_text())
    records = summary["panel_records"]
    assert summary["panels"] == len(faces) == len(records)

    deviations, areas, diagonals = [], [], []
    for f, face in enumerate(faces):
        P = V[face]
        deviation, normal = plane_deviation(P)
        deviations.append(deviation)
        area_vector = 0.5 * np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0)
        areas.append(abs(area_vector @ normal) * 1e-6)  # gap 0: about the projected polygon
        k = len(face)
        pairs = [(i, j) for i in range(k) for j in range(i + 2, k) if (j - i) != k - 1]
        diagonals.append(max(np.linalg.norm(P[i] - P[j]) for i, j in pairs) if pairs
                         else edge_lengths(P).max())
        assert records[f]["id"] == f and records[f]["corners"] == k
    deviations, areas, diagonals = map(np.array, (deviations, areas, diagonals))
    got = {key: np.array([r[key] for r in records]) for key in records[0]}
    np.testing.assert_allclose(got["deviation_after_mm"], deviations, rtol=1e-6, atol=1e-9)
    # At gap 0 the joints are cut on planes through the mesh edges, which lie within the
    # deviation (< 0.5 mm) of the panel planes, and the outline is the larger of the glass's
    # two faces: along a ridge the top one, thickness x tan(bevel) wider per edge.
    perimeters = np.array([edge_lengths(V[face]).sum() for face in faces]) * 1e-3
    overhang = 12.0 * np.tan(np.radians(summary["joints"]["bevel_deg"][1]))
    assert (np.abs(got["area_m2"] - areas) <= perimeters * (0.5 + overhang) * 1e-3).all()
    np.testing.assert_allclose(got["longest_diagonal_mm"], diagonals, rtol=1e-12)
    np.testing.assert_allclose(got["deviation_ratio_after"], deviations / diagonals, rtol=1e-6,
                               atol=1e-12)
    assert summary["within_tolerance"] == int(np.count_nonzero(deviations <= 0.5))
    assert summary["max_deviation_mm"] == pytest.approx(deviations.max(), rel=1e-6)
    assert summary["gamma"] == pytest.approx(gamma_of(V, faces), rel=1e-9)
    assert summary["phi"] == pytest.approx(phi_of(V, faces), rel=1e-9)
    assert summary["glass_area_m2"] == pytest.approx(got["area_m2"].sum(), rel=1e-9)
    assert summary["glass_mass_kg"] == pytest.approx(got["area_m2"].sum() * 0.012 * 2500,
                                                     rel=1e-9)
    assert sum(summary["histogram"]["counts"]) == len(faces)
    # The input was noisy (deviation 1.5 mm noise): planarisation did something.
    assert summary["max_deviation_before_mm"] > 1.0 > 0.5 >= summary["max_deviation_mm"]
    for key in ("panels", "within_tolerance", "max_deviation_mm", "tolerance_mm", "gamma", "phi",
                "max_distance_mm", "glass_area_m2", "glass_mass_kg", "timings_s"):
        assert key in summary

    with open(out / "report.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == len(faces)
    np.testing.assert_allclose([float(r["deviation_after_mm"]) for r in rows], deviations,
                               rtol=1e-6, atol=1e-9)
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 3 and "<script" not in html  # + bevels


def test_distances_in_the_report_match_a_flat_reference(tmp_path):
    # Reference z = 0, 200 mm wider than the grid on every side: a vertex's distance to it is
    # |z|.
    noisy = perturb(quad_grid(8, 6, 1600, 1200), 1.5, seed=9)
    noisy = sspq.PolygonMesh(noisy.V + [200.0, 200.0, 0.0], noisy.start, noisy.index)
    V, F = grid_triangles(20, 2000, 1600)
    result = fabricate(noisy, V, F, out_dir=tmp_path, step=False)
    Q, faces = read_obj(tmp_path / "quads.obj")
    summary = json.loads((tmp_path / "report.json").read_text())
    inner = (Q[:, 0] > 0) & (Q[:, 0] < 2000) & (Q[:, 1] > 0) & (Q[:, 1] < 1600)
    assert inner.all()
    assert summary["max_distance_mm"] >= np.abs(Q[inner, 2]).max() - 1e-9
    per_panel = [np.abs(Q[f, 2]).max() for f in faces]
    got = [r["distance_mm"] for r in summary["panel_records"]]
    np.testing.assert_allclose(got, per_panel, atol=1e-6)
    assert result.summary["mean_distance_mm"] < 1.5


# --- cut sheets ----------------------------------------------------------------------------

def test_cut_sheet_outlines_have_the_panels_edge_lengths(dome_result):
    # Nesting only turns and moves an outline: its edge lengths are those of the panel.
    result, out = dome_result
    expected = {name: edge_lengths(o) for name, o in zip(result.panels.names, result.outlines)}

    polylines, texts = dxf_entities(out / "cutsheets.dxf")
    panel_texts = [(p, t) for p, t in texts if t in expected]
    assert len(polylines) == len(expected) == len(panel_texts)
    for point, name in panel_texts:
        owners = [p for p in polylines if inside(point, p)]
        assert len(owners) == 1, name
        np.testing.assert_allclose(edge_lengths(owners[0]), expected[name], rtol=1e-6)

    svg = (out / "cutsheets.svg").read_text()
    found = re.findall(r'<polygon class="panel" id="(\w+)" points="([^"]+)"', svg)
    assert len(found) == len(expected)
    for name, points in found:
        P = np.array([[float(x) for x in p.split(",")] for p in points.split()])
        np.testing.assert_allclose(edge_lengths(P), expected[name], rtol=1e-6)


def assert_nested(layout, outlines):
    """Every panel is placed once, as its outline turned and moved (same edge lengths and
    area; mirrored only where the layout says so and mirroring was allowed), inside the
    sheet's margins, and any two outlines on a sheet are at least a kerf apart (as polygons:
    no edges crossing, neither inside the other)."""
    width, height = layout.sheet_size
    lo_ok, hi_ok = layout.margin - 1e-6, np.array([width, height]) - layout.margin + 1e-6
    assert len(layout.outlines) == len(outlines) == len(layout.sheet)
    for f, placed in enumerate(layout.outlines):
        np.testing.assert_allclose(edge_lengths(placed), edge_lengths(outlines[f]), rtol=1e-9)
        sign = -1.0 if layout.mirrored[f] else 1.0
        assert polygon_area(placed) == pytest.approx(sign * polygon_area(outlines[f]), rel=1e-9)
        assert layout.mirror or not layout.mirrored[f]
        if layout.sheet[f] >= 0:
            assert (placed.min(axis=0) >= lo_ok).all() and (placed.max(axis=0) <= hi_ok).all()
    for s in range(layout.sheet_count):
        on = [o for o, k in zip(layout.outlines, layout.sheet) if k == s]
        for i, P in enumerate(on):
            for Q in on[i + 1:]:
                apart = (P.max(axis=0) + layout.kerf < Q.min(axis=0)) | \
                        (Q.max(axis=0) + layout.kerf < P.min(axis=0))
                if not apart.any():
                    assert polygon_gap(P, Q) >= layout.kerf - 1e-6


def polygon_gap(P, Q):
    """Distance between two closed polygons (k, 2) that neither cross nor contain one
    another; 0 if they do."""
    def side(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - \
               (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])

    p0, p1 = P[:, None], np.roll(P, -1, axis=0)[:, None]
    q0, q1 = Q[None], np.roll(Q, -1, axis=0)[None]
    # edges that cross properly; where they only touch, a corner is on the other's edge
    crossing = (side(p0, p1, q0) * side(p0, p1, q1) < 0) & (side(q0, q1, p0) * side(q0, q1, p1) < 0)
    if crossing.any() or inside(P[0], Q) or inside(Q[0], P):
        return 0.0

    def point_to_edges(points, A):
        a, b = A[None], np.roll(A, -1, axis=0)[None]
        e, d = b - a, points[:, None] - a
        t = np.clip((d * e).sum(axis=2) / (e * e).sum(axis=2), 0, 1)
        return np.linalg.norm(d - t[..., None] * e, axis=2).min()

    return min(point_to_edges(P, Q), point_to_edges(Q, P))


def rectangle(w, h, turn_deg=0.0):
    c, s = np.cos(np.radians(turn_deg)), np.sin(np.radians(turn_deg))
    return np.array([[0, 0], [w, 0], [w, h], [0, h]], float) @ np.array([[c, s], [-s, c]])


def test_nesting_packs_squares_without_overlap(tmp_path):
    squares = [rectangle(s, s) for s in [1000] * 7 + [2000] * 3]
    names = [f"S{i}" for i in range(len(squares))]
    layout = layout_cut_sheets(squares, names, sheet_size=(4100, 3100), margin=50, kerf=0)
    assert_nested(layout, squares)
    # 3 x 4 + 7 x 1 = 19 m^2 on 4 x 3 m usable: two sheets (2 large and 4 small on one)
    assert layout.sheet_count == 2 and not layout.oversize
    assert layout.utilisation == pytest.approx(19e6 / (2 * 4100 * 3100))
    # with a 20 mm kerf two large squares no longer fit side by side: one a sheet, and
    # two small ones beside it (4 sheets: the fewest)
    layout = layout_cut_sheets(squares, names, sheet_size=(4100, 3100), margin=50, kerf=20)
    assert_nested(layout, squares)
    assert layout.sheet_count == 4
    write_cut_sheets_dxf(tmp_path / "s.dxf", layout)
    polylines, texts = dxf_entities(tmp_path / "s.dxf")
    assert len(polylines) == 10 and {t for _, t in texts} >= set(names)
    assert any(t.startswith("sheet 1 of 4: ") and t.endswith("% glass") for _, t in texts)


def test_the_dome_panels_are_nested_a_kerf_apart(dome_result):
    result, _ = dome_result
    assert_nested(result.layout, result.outlines)
    assert sorted(result.layout.names) == sorted(result.panels.names)


def right_triangle(a, b, turn_deg=0.0, at=(0.0, 0.0)):
    c, s = np.cos(np.radians(turn_deg)), np.sin(np.radians(turn_deg))
    return np.array([[0, 0], [a, 0], [0, b]], float) @ np.array([[c, s], [-s, c]]) + at


@pytest.mark.parametrize("count", [30, 25])
def test_right_triangles_are_nested_in_pairs(count):
    # Two 1000 x 600 mm right triangles, one turned half a turn against the other along
    # their hypotenuses a kerf k apart, fill a box of (1000 + k 600 / d) x (600 + k 1000 / d),
    # d the hypotenuse. The sheet holds 3 x 2 of those boxes (a kerf apart, 5 mm to spare):
    # ceil(count / 2 / 6) sheets; alone, the triangles' own boxes, 6 to a sheet, need
    # ceil(count / 6). Given in random turns and places.
    kerf, margin, d = 10.0, 20.0, math.hypot(1000, 600)
    box = np.array([1000 + kerf * 600 / d, 600 + kerf * 1000 / d])
    sheet = (3 * (box[0] + kerf) - kerf + 2 * margin + 5, 2 * (box[1] + kerf) - kerf + 2 * margin + 5)
    rng = np.random.default_rng(3)
    panels = [right_triangle(1000, 600, rng.uniform(0, 360), rng.uniform(-5e3, 5e3, 2))
              for _ in range(count)]
    layout = layout_cut_sheets(panels, [f"T{i}" for i in range(count)], sheet, margin, kerf)
    assert_nested(layout, panels)
    assert layout.sheet_count == math.ceil(math.ceil(count / 2) / 6) == 3
    assert layout.utilisation == pytest.approx(count * 3e5 / (3 * sheet[0] * sheet[1]))


def test_two_right_trapezoids_share_one_rectangle():
    # (0, 0), (1000, 0), (600, 500), (0, 500) and itself turned half a turn: 1600 x 500 mm
    # without a kerf, their two boxes 2 x 1000 x 500.
    trapezoid = np.array([[0, 0], [1000, 0], [600, 500], [0, 500]], float)
    outlines = [trapezoid, trapezoid + 300.0]
    areas = np.array([polygon_area(o) for o in outlines])
    pairs, turns, shifts, mirrored, boxes = pair_panels(
        outlines, areas, np.array([[1000.0, 500.0]] * 2), 0.0, np.array([5960.0, 3170.0]))
    assert not mirrored.any()
    assert pairs.tolist() in ([[0, 1]], [[1, 0]])
    np.testing.assert_allclose(boxes, [[1600, 500]], atol=1e-9)
    placed = [outlines[f] @ np.array([[np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]]) + s
              for f, t, s in zip(pairs[0], turns[0], shifts[0])]
    both = np.vstack(placed)
    np.testing.assert_allclose([both.min(axis=0), both.max(axis=0)], [[0, 0], [1600, 500]],
                               atol=1e-9)
    assert polygon_gap(*placed) == pytest.approx(0.0, abs=1e-9)
    assert abs(np.degrees(turns[0, 1] - turns[0, 0]) % 360 - 180) < 1e-9


def test_a_trapezoid_pairs_with_its_mirror_image_only_when_mirroring_is_allowed(tmp_path):
    # The right trapezoid (0, 0), (1000, 0), (600, 500), (0, 500) and its mirror image: with
    # mirroring, the image mirrored back is the same trapezoid, and the two share a
    # 1600 x 500 mm rectangle (no kerf); without, no turn of the image lays its slanted edge
    # along the other's, and the only pairs left waste more than the two 1000 x 500 boxes.
    trapezoid = np.array([[0, 0], [1000, 0], [600, 500], [0, 500]], float)
    image = trapezoid[::-1] * (-1.0, 1.0) + (2000.0, 700.0)  # counter-clockwise again
    outlines = [trapezoid, image]
    areas = np.array([polygon_area(o) for o in outlines])
    boxes = np.array([[1000.0, 500.0]] * 2)
    usable = np.array([5960.0, 3170.0])
    pairs, _, _, mirrored, pair_boxes = pair_panels(outlines, areas, boxes, 0.0, usable)
    assert len(pairs) == 0 and not mirrored.any()
    pairs, turns, shifts, mirrored, pair_boxes = pair_panels(outlines, areas, boxes, 0.0, usable,
                                                             mirror=True)
    assert len(pairs) == 1
    np.testing.assert_allclose(pair_boxes, [[1600, 500]], atol=1e-9)
    assert mirrored.tolist() == [[False, True]]
    # the layout: laid mirrored, listed, and marked on the cut sheet
    sheet = (1710.0, 610.0)  # the pair's rectangle, 10 mm to spare, 50 mm margins
    plain = layout_cut_sheets(outlines, ["A", "B"], sheet, margin=50, kerf=0)
    assert plain.sheet_count == 2 and plain.summary()["mirrored_panels"] == []
    layout = layout_cut_sheets(outlines, ["A", "B"], sheet, margin=50, kerf=0, mirror=True)
    assert_nested(layout, outlines)
    assert layout.sheet_count == 1 and layout.summary()["mirror"] is True
    assert layout.summary()["mirrored_panels"] == [["A", "B"][pairs[0, 1]]]
    write_cut_sheets_dxf(tmp_path / "m.dxf", layout)
    _, texts = dxf_entities(tmp_path / "m.dxf")
    labels = {t for _, t in texts}
    assert {["A", "B"][pairs[0, 0]], ["A", "B"][pairs[0, 1]] + MIRRORED_MARK} <= labels


def test_outlines_without_area_are_not_paired():
    # a straight line and a corner repeated: nothing to pair, all still laid out
    outlines = [np.array([[0, 0], [100, 0], [200, 0]], float), right_triangle(300, 200),
                np.array([[0, 0], [300, 0], [300, 0], [0, 200]], float), right_triangle(300, 200)]
    areas = np.array([polygon_area(o) for o in outlines])
    boxes = np.array([[200.0, 0.0], [300.0, 200.0], [300.0, 200.0], [300.0, 200.0]])
    pairs, _, _, _, _ = pair_panels(outlines, areas, boxes, 10.0, np.array([5960.0, 3170.0]))
    assert 0 not in pairs and len(pairs) == 1
    layout = layout_cut_sheets(outlines, ["L", "T1", "T2", "T3"])
    assert layout.sheet.tolist() == [0, 0, 0, 0]


def test_rectangles_are_not_paired():
    outlines = [rectangle(800, 600, 10.0 * k) for k in range(6)]
    areas = np.array([polygon_area(o) for o in outlines])
    pairs, _, _, _, _ = pair_panels(outlines, areas, np.array([[800.0, 600.0]] * 6), 10.0,
                                    np.array([5960.0, 3170.0]), mirror=True)
    assert pairs.shape == (0, 2)


def test_a_panel_that_fits_only_rotated_is_placed():
    # 3000 x 5000 mm, given upright and turned 30 degrees in its frame: only lying down
    # (5000 along the sheet's 6000) does it fit 6000 x 3210 with 20 mm margins.
    for turn in (0.0, 30.0):
        panel = rectangle(3000, 5000, turn)
        layout = layout_cut_sheets([panel], ["P0"])
        assert layout.sheet.tolist() == [0] and not layout.oversize
        np.testing.assert_allclose(np.ptp(layout.outlines[0], axis=0), [5000, 3000], atol=1e-6)
        assert_nested(layout, [panel])


def test_panels_turn_to_their_smallest_box():
    # Squares of 1500 mm turned 45 degrees: 2121 mm boxes as given, 1500 mm turned back; a
    # 6000 x 3210 sheet holds 2 x 3 of the 1500 mm boxes with 20 mm margins and 10 mm kerf.
    panels = [rectangle(1500, 1500, 45.0) for _ in range(6)]
    layout = layout_cut_sheets(panels, [f"P{i}" for i in range(6)])
    assert layout.sheet_count == 1
    for placed in layout.outlines:
        np.testing.assert_allclose(np.ptp(placed, axis=0), [1500, 1500], atol=1e-6)
    assert_nested(layout, panels)


def test_an_oversize_panel_is_listed_and_the_rest_nested(tmp_path):
    # 7000 x 500 mm fits no 6000 x 3210 sheet however turned (the usable area is 5960 x
    # 3170 mm; its box is wider or taller at every angle); 3100 x 5900 fits lying down.
    panels = [rectangle(800, 600)] * 4 + [rectangle(7000, 500), rectangle(3100, 5900)]
    names = [f"P{i}" for i in range(len(panels))]
    layout = layout_cut_sheets(panels, names)
    assert layout.oversize == ["P4"]
    assert layout.sheet[4] == -1 and (layout.sheet[[0, 1, 2, 3, 5]] >= 0).all()
    assert_nested(layout, panels)
    write_cut_sheets_dxf(tmp_path / "s.dxf", layout)
    text = (tmp_path / "s.dxf").read_text()
    assert "OVERSIZE, on no sheet of 6000 x 3210 mm: P4" in text
    polylines, texts = dxf_entities(tmp_path / "s.dxf")
    assert len(polylines) == 5  # P4 is drawn on layer OVERSIZE, not PANELS
    write_cut_sheets_svg(tmp_path / "s.svg", layout)
    assert re.search(r'<polygon class="oversize" id="P4"', (tmp_path / "s.svg").read_text())


@pytest.mark.parametrize("options, message", [
    ({"sheet_size": (0, 3000)}, "sheet size must be two lengths > 0"),
    ({"sheet_size": (4000,)}, "sheet size must be two lengths > 0"),
    ({"margin": 1605}, "margin must be >= 0 mm and leave room"),
    ({"kerf": -1}, "kerf must be a length in mm >= 0"),
    ({"mirror": "yes"}, "mirror must be True or False"),
    ({"mirror": 1}, "mirror must be True or False"),
    ({"mirror": None}, "mirror must be True or False"),
])
def test_bad_sheet_options_raise_clear_errors(options, message):
    with pytest.raises(ValueError, match=message):
        layout_cut_sheets([rectangle(100, 100)], ["P0"], **options)


# --- joints, edges and nodes --------------------------------------------------------------

def folded_pair(fold_deg, width=1000.0):
    """Two 1000 x width mm panels sharing the edge x = 1000, the second sloping down by
    fold_deg: their dihedral angle, below, is 180 - fold_deg."""
    drop = 1000.0 * np.tan(np.radians(fold_deg))
    V = np.array([[0, 0, 0], [1000, 0, 0], [1000, width, 0], [0, width, 0],
                  [2000, 0, -drop], [2000, width, -drop]], float)
    return sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3], [1, 4, 5, 2]])


@pytest.mark.parametrize("fold", [0.0, 20.0, 45.0])
def test_bevels_of_two_panels_at_a_known_dihedral_angle(fold):
    mesh = folded_pair(fold)
    planes = panel_planes(mesh)
    cuts = panel_cuts(mesh, planes, gap=10.0, thickness=12.0)
    joints, nodes = joint_table(mesh, cuts, planes, 10.0)
    inner = np.flatnonzero(joints.panel_b >= 0)
    assert len(inner) == 1 and len(joints.panel_a) == 7
    e = inner[0]
    assert joints.dihedral_deg[e] == pytest.approx(180.0 - fold, abs=1e-9)
    assert joints.bevel_a_deg[e] == pytest.approx(fold / 2, abs=1e-9)
    assert joints.bevel_b_deg[e] == pytest.approx(fold / 2, abs=1e-9)
    assert joints.length_mm[e] == pytest.approx(1000.0)
    boundary = np.flatnonzero(joints.panel_b < 0)
    np.testing.assert_allclose(joints.bevel_a_deg[boundary], 0.0, atol=1e-9)  # square edges
    # On the bisecting cut both panels end gap / 2 from it: measured along the panels, their
    # bottom edges at the joint are gap / 2 / cos(fold / 2) from the fold line.
    half = np.radians(fold / 2)
    bottom = planes.to_3d(0, cuts.bottom[0])
    assert bottom[:, 0].max() == pytest.approx(1000 - 5.0 / np.cos(half), abs=1e-9)
    # The node axis of the two fold nodes is the mean normal: it lies in the cut plane.
    at_fold = np.isin(nodes.ids, [1, 2])
    np.testing.assert_array_equal(nodes.panels[at_fold], [2, 2])
    np.testing.assert_allclose(nodes.torsion_deg, 0.0, atol=1e-9)
    records = joints.records()
    assert records[e]["panel_b"] == "P1" and records[boundary[0]]["dihedral_deg"] is None


def test_neighbouring_panels_stay_apart_on_the_bisecting_plane():
    # Every point of panel 0's top and bottom faces lies on its side of the cut plane, at
    # least gap / 2 from it, and panel 1's on the other side: the solids cannot overlap.
    mesh = folded_pair(30.0)
    planes = panel_planes(mesh)
    for gap in (0.0, 10.0):
        cuts = panel_cuts(mesh, planes, gap=gap, thickness=20.0)
        c = np.flatnonzero(cuts.neighbour == 1)[0]
        m, p = cuts.cut_normal[c], cuts.cut_point[c]
        for f, sign in ((0, 1.0), (1, -1.0)):
            points = np.r_[planes.to_3d(f, cuts.bottom[f]),
                           planes.to_3d(f, cuts.top[f]) + 20.0 * planes.normal[f]]
            assert (sign * (points - p) @ m <= -gap / 2 + 1e-9).all()


def test_vertical_boundary_cut():
    mesh = folded_pair(30.0)
    planes = panel_planes(mesh)
    cuts = panel_cuts(mesh, planes, thickness=10.0, boundary_cut="vertical")
    boundary = cuts.twin < 0
    np.testing.assert_allclose(cuts.cut_normal[boundary][:, 2], 0.0, atol=1e-12)
    # on the sloping panel a plumb cut is tilted by the slope against its normal
    sloped = boundary & (np.repeat([0, 1], 4) == 1)
    assert np.any(np.isclose(cuts.bevel_deg[sloped], 30.0))
    with pytest.raises(ValueError, match="boundary_cut must be one of normal, vertical"):
        panel_cuts(mesh, planes, boundary_cut="sideways")
    # a wall panel: the plumb plane through its top and bottom edges is the panel's own plane,
    # so every edge is cut square to it
    wall = sspq.PolygonMesh.from_faces(
        np.array([[0, 0, 0], [1000, 0, 0], [1000, 0, 800], [0, 0, 800]], float), [[0, 1, 2, 3]])
    cuts = panel_cuts(wall, panel_planes(wall), gap=10.0, thickness=10.0, boundary_cut="vertical")
    np.testing.assert_allclose(cuts.bevel_deg, 0.0, atol=1e-9)
    assert polygon_area(cuts.blank[0]) == pytest.approx(990 * 790)


def test_joint_and_node_files(dome_result):
    result, out = dome_result
    rows = list(csv.DictReader(open(out / "joints.csv")))
    summary = json.loads((out / "report.json").read_text())
    assert len(rows) == len(summary["joint_records"]) == summary["joints"]["joints"] + \
        summary["joints"]["boundary_edges"]
    V, faces = read_obj(out / "quads.obj")
    edges = {frozenset((f[c], f[(c + 1) % len(f)])) for f in faces for c in range(len(f))}
    assert len(rows) == len(edges)
    for row in rows:
        a, b = int(row["vertex_a"]), int(row["vertex_b"])
        assert float(row["length_mm"]) == pytest.approx(np.linalg.norm(V[a] - V[b]), rel=1e-6)
        if row["panel_b"]:
            # bisecting cut: equal bevels, half the fold
            fold = 180.0 - float(row["dihedral_deg"])
            assert float(row["bevel_a_deg"]) == pytest.approx(abs(fold) / 2, abs=0.05)
            assert float(row["bevel_b_deg"]) == pytest.approx(abs(fold) / 2, abs=0.05)
    nodes = list(csv.DictReader(open(out / "nodes.csv")))
    assert len(nodes) == len({v for f in faces for v in f})
    assert "bevel histogram" in (out / "report.html").read_text()


# --- atomic output, options on the command line ---------------------------------------------

def test_output_is_all_or_nothing(tmp_path, monkeypatch):
    import importlib

    fabrication = importlib.import_module("sspq_workbench.fabrication.fabrication")
    quads, V, F = small_case()
    target = tmp_path / "out"

    def fail(*args, **kwargs):
        raise OSError("disk full (test)")

    monkeypatch.setattr(fabrication, "write_report_html", fail)  # the last file written
    with pytest.raises(OSError, match="disk full"):
        fabricate(quads, V, F, out_dir=target, step=False)
    assert not target.exists() and list(tmp_path.iterdir()) == []
    target.mkdir()
    (target / "report.json").write_text("old")
    (target / "notes.txt").write_text("mine")
    with pytest.raises(OSError, match="disk full"):
        fabricate(quads, V, F, out_dir=target, step=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    assert sorted(p.name for p in target.iterdir()) == ["notes.txt", "report.json"]
    assert (target / "report.json").read_text() == "old"
    monkeypatch.undo()
    result = fabricate(quads, V, F, out_dir=target, step=False)
    assert (target / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in target.iterdir()) == sorted(
        ["notes.txt"] + [os.path.basename(p) for p in result.files.values()])
    assert all(os.path.dirname(p) == str(target) for p in result.files.values())


def test_convert_writes_nothing_when_its_last_step_fails(tmp_path, monkeypatch):
    import importlib

    from sspq_workbench.samples import bundled_sample_path

    # the module: sspq_workbench.convert is the function of that name
    convert_module = importlib.import_module("sspq_workbench.convert")
    def fail(*args, **kwargs):
        raise OSError("disk full (test)")

    # convert's last file: report.json again, with the remesh and the self-support checks
    monkeypatch.setattr(convert_module, "write_report_json", fail)
    with pytest.raises(OSError, match="disk full"):
        sspq.convert(bundled_sample_path("dome"), tmp_path / "out", panel_size=1500.0,
                     step=False)
    assert list(tmp_path.iterdir()) == []


def test_sheet_options_on_the_command_line_reach_the_cut_sheets(tmp_path, capsys):
    from sspq_workbench.cli import EXIT_OVERSIZE, main
    from sspq_workbench.mesh.polygon_mesh import write_polygon_mesh

    quads, V, F = small_case()  # nine 200 mm panels
    write_polygon_mesh(str(tmp_path / "q.obj"), quads)
    sspq.write_mesh(str(tmp_path / "ref.obj"), V, F)
    args = ["panels", str(tmp_path / "q.obj"), "--reference", str(tmp_path / "ref.obj"),
            "--no-step", "--sheet", "700", "450", "--sheet-margin", "15", "--kerf", "5"]
    assert main(args + ["-o", str(tmp_path / "a")]) == 0
    frames = [p for p in dxf_polylines(tmp_path / "a" / "cutsheets.dxf", "SHEETS")]
    assert frames and all(np.allclose(np.ptp(p, axis=0), [700, 450]) for p in frames)
    report = json.loads((tmp_path / "a" / "report.json").read_text())
    assert report["cut_sheets"]["sheet_size_mm"] == [700, 450]
    assert (report["cut_sheets"]["margin_mm"], report["cut_sheets"]["kerf_mm"]) == (15, 5)
    assert report["cut_sheets"]["oversize_panels"] == []
    assert report["cut_sheets"]["mirror"] is False
    assert main(args + ["--mirror", "-o", str(tmp_path / "m")]) == 0
    assert json.loads((tmp_path / "m" / "report.json").read_text())["cut_sheets"]["mirror"] is True
    # on 150 mm sheets every panel is oversize: listed, a warning, 0 or EXIT_OVERSIZE
    small = ["--sheet", "150", "150", "--sheet-margin", "10"]
    args = args[:5] + ["--no-step"]
    capsys.readouterr()
    assert main(args + small + ["-o", str(tmp_path / "b")]) == 0
    assert "warning: 9 panels fit no sheet of 150 x 150 mm" in capsys.readouterr().out
    assert main(args + small + ["--strict", "-o", str(tmp_path / "c")]) == EXIT_OVERSIZE
    report = json.loads((tmp_path / "c" / "report.json").read_text())
    assert len(report["cut_sheets"]["oversize_panels"]) == 9
    assert "OVERSIZE" in (tmp_path / "c" / "cutsheets.dxf").read_text()


def test_the_command_line_warns_of_panels_cut_square_or_flush(tmp_path, capsys):
    from sspq_workbench.cli import main
    from sspq_workbench.mesh.polygon_mesh import write_polygon_mesh

    mesh = folded_sliver()
    write_polygon_mesh(str(tmp_path / "q.obj"), mesh)
    sspq.write_mesh(str(tmp_path / "ref.obj"), mesh.V, np.array([[0, 1, 2], [0, 2, 3], [1, 4, 2]]))
    capsys.readouterr()
    assert main(["panels", str(tmp_path / "q.obj"), "--reference", str(tmp_path / "ref.obj"),
                 "--no-step", "-o", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "warning: 1 panels are too narrow for their bevels and are cut square" in out
    assert "warning: 1 panels are narrower than the joint gap" in out
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["square_panels"] == report["flush_panels"] == ["P1"]


def dxf_polylines(path, layer):
    """Vertex lists of the DXF's POLYLINEs on `layer`."""
    lines = [line.strip() for line in open(path)]
    pairs = list(zip(lines[0::2], lines[1::2]))
    out, i = [], 0
    while i < len(pairs):
        if pairs[i] == ("0", "POLYLINE") and pairs[i + 1] == ("8", layer):
            points = []
            while pairs[i] != ("0", "SEQEND"):
                if pairs[i] == ("0", "VERTEX"):
                    group = dict(pairs[i + 1:i + 5])
                    points.append((float(group["10"]), float(group["20"])))
                i += 1
            out.append(np.array(points))
        i += 1
    return out


# --- bad inputs ----------------------------------------------------------------------------

def small_case():
    return quad_grid(3, 3, 600, 600), *grid_triangles(6, 600, 600)


@pytest.mark.parametrize("change, error, message", [
    (lambda q, V, F: (sspq.PolygonMesh(np.zeros((0, 3)), [0], []), V, F), InvalidMeshError,
     "no vertices"),
    (lambda q, V, F: (q, np.zeros((0, 3)), F[:0]), InvalidMeshError, "no vertices"),
    (lambda q, V, F: (sspq.PolygonMesh(np.where(np.arange(len(q.V))[:, None] == 5, np.nan, q.V),
                                       q.start, q.index), V, F), InvalidMeshError, "vertex 5 has a NaN"),
    (lambda q, V, F: (q, np.where(np.arange(len(V))[:, None] == 2, np.inf, V), F),
     InvalidMeshError, "vertex 2 has a NaN or infinite"),
    (lambda q, V, F: (sspq.PolygonMesh(q.V + [0, 0, 500], q.start, q.index), V, F),
     InvalidMeshError, "not on the reference surface"),
    (lambda q, V, F: (sspq.PolygonMesh(q.V, q.start, np.r_[q.index[:4][::-1], q.index[4:]]), V, F),
     InvalidMeshError, "same direction"),
])
def test_bad_meshes_raise_clear_errors(change, error, message):
    with pytest.raises(error, match=message):
        fabricate(*change(*small_case()))


@pytest.mark.parametrize("options, message", [
    ({"thickness": 0}, "thickness must be a length in mm > 0"),
    ({"thickness": -5}, "thickness must be a length in mm > 0"),
    ({"thickness": float("nan")}, "thickness must be a length in mm > 0"),
    ({"gap": -1}, "joint gap must be a length in mm >= 0"),
    ({"gap": 250}, "joint gap of 250 mm is too large for panel P0"),
    ({"tolerance": 0}, "tolerance must be a length in mm > 0"),
    ({"split_distance": 0}, "split_distance must be a length in mm > 0"),
    ({"split_distance": -20}, "split_distance must be a length in mm > 0"),
    ({"split_distance": float("nan")}, "split_distance must be a length in mm > 0"),
    ({"units": "inch"}, "units must be one of mm, m"),
])
def test_bad_parameters_raise_clear_errors(options, message):
    quads, V, F = small_case()
    with pytest.raises(ValueError, match=message):
        fabricate(quads, V, F, **options)


def test_units_in_metres_give_the_same_panels_in_mm():
    quads, V, F = small_case()
    noisy = perturb(quads, 1.0, seed=3)
    in_mm = fabricate(noisy, V, F)
    in_m = fabricate(sspq.PolygonMesh(noisy.V / 1000, noisy.start, noisy.index), V / 1000, F,
                     units="m")
    np.testing.assert_allclose(in_m.mesh.V, in_mm.mesh.V, rtol=0, atol=1e-6)
    assert in_m.summary["glass_area_m2"] == pytest.approx(in_mm.summary["glass_area_m2"])


def test_missing_freecad_module_is_a_clear_error():
    with pytest.raises(FreeCADMissingError, match="FreeCAD is needed"):
        freecad_modules("NoSuchFreeCADModule")


@pytest.mark.parametrize("density", [np.nan, np.inf, -np.inf, 0.0, -2500.0, "glass", True])
def test_a_density_that_is_not_a_positive_number_is_refused(density):
    """The glass mass is area x thickness x density: NaN or infinity would reach report.json."""
    quads, V, F = small_case()
    with pytest.raises(ValueError, match="density must be a positive number"):
        fabricate(quads, V, F, density=density, step=False)


def test_a_reference_beyond_the_coordinate_range_is_an_invalid_mesh_not_an_overflow():
    quads, V, F = small_case()
    with pytest.raises(InvalidMeshError, match="has a coordinate beyond"):
        fabricate(quads, V * 1e300 / np.abs(V).max(), F, step=False)


def _grid_with_split_quad():
    """A 4 x 4 grid of 100 mm quads (faces 0..15, face 5 at row 1, column 1) with quad 5 cut
    into two triangles (5 and 16): its corners are vertices 6, 7, 12, 11."""
    from sspq_workbench.fabrication.panel_splitting import split_into_triangles
    grid = quad_grid(4, 4, 400.0, 400.0)
    V, F = grid_triangles(4, 400.0, 400.0)
    mesh, _ = split_into_triangles(grid, [5], helper.ReferenceTree(V, F))
    return mesh


def _run(mesh, stop, folding=(), deviation=None):
    """A planariser's result dict as planarize reads it: the corners moved so that face f
    deviates deviation[f] mm (lifted corner 0) when given."""
    V = mesh.V.copy()
    if deviation is not None:
        for f in np.flatnonzero(deviation):
            V[mesh.index[mesh.start[f]], 2] += 2 * deviation[f]
    return {"V": V, "stop_reason": stop, "folding_faces": np.asarray(folding, dtype=np.int64)}


def test_a_folding_stop_splits_the_panel_that_would_fold_not_every_unfinished_one():
    from sspq_workbench.fabrication.planarize import _unreachable_faces
    mesh = _grid_with_split_quad()
    assert mesh.face_count == 17 and mesh.corner_counts()[5] == 3
    rough = np.zeros(mesh.face_count)
    rough[[0, 10, 15]] = 5.0                      # lifted corners: far above 0.5 mm
    above = _unreachable_faces(mesh, _run(mesh, "stalled", deviation=rough), 0.5)
    # Stalled: every panel above the tolerance (a lifted corner tilts its neighbours too).
    assert above[[0, 10, 15]].all() and above.sum() >= 3
    # Folding at quad 10: that panel alone, not the others above the tolerance.
    folding = _unreachable_faces(mesh, _run(mesh, "folding", [10], rough), 0.5)
    np.testing.assert_array_equal(np.flatnonzero(folding), [10])
    # Folding at triangle 5 (half of the split panel, corners 6, 7, 11): the quads sharing
    # a corner with it.
    assert sorted(mesh.faces()[5]) == [6, 7, 11]
    folding = _unreachable_faces(mesh, _run(mesh, "folding", [5], rough), 0.5)
    np.testing.assert_array_equal(np.flatnonzero(folding), [0, 1, 2, 4, 6, 8, 9])
    # Reached the tolerance: nothing.
    assert not _unreachable_faces(mesh, _run(mesh, "tolerance", deviation=rough), 0.5).any()


def test_a_folding_triangle_far_from_any_panel_splits_what_is_above_the_tolerance():
    # A strip of 20 quads, the first 18 split into triangles: triangle 0 would fold, and no
    # panel of four corners lies within FOLD_RINGS rings of it, so the panels above the
    # tolerance are split (quad 19, one corner lifted), not the nearest quad (18).
    from sspq_workbench.fabrication.panel_splitting import split_into_triangles
    from sspq_workbench.fabrication.planarize import FOLD_RINGS, _unreachable_faces
    strip = quad_grid(20, 1, 2000.0, 100.0)
    V, F = grid_triangles(20, 2000.0, 100.0)
    mesh, _ = split_into_triangles(strip, list(range(18)), helper.ReferenceTree(V, F))
    assert FOLD_RINGS < 17 and list(mesh.corner_counts()[18:20]) == [4, 4]
    out = {"V": mesh.V + np.where(np.arange(len(mesh.V)) == 20, 10.0, 0.0)[:, None] * [0, 0, 1],
           "stop_reason": "folding", "folding_faces": np.array([0])}
    np.testing.assert_array_equal(np.flatnonzero(_unreachable_faces(mesh, out, 0.5)), [19])


def test_perforated_shell_keeps_its_quads_where_the_planariser_stops_before_a_fold():
    # The corpus' perforated shell at 1.01 times convert's default panel size: the planariser
    # stops before a fold in two of its rounds. Splitting every panel above the tolerance there
    # left 34% quads (165 split); splitting the panels that would fold leaves 50% (62 split;
    # 50 to 52% over 0.98 to 1.02 times the size), every panel within the tolerance and
    # every corner within the split distance (docs/benchmarks/corpus.md, "Where the split
    # panels are").
    from sspq_workbench.convert import default_panel_size
    from sspq_workbench.remesh.remesh import remesh
    from sspq_workbench.samples import corpus_shell
    shell = corpus_shell("perforated")
    V, F = shell.V * 1000.0, shell.F
    remeshed = remesh(V, F, panel_size=1.01 * default_panel_size(V, F))
    reference = remeshed.reference
    result = planarize(remeshed.quads, reference.V, reference.F, tolerance=0.5)
    mesh = result.mesh
    assert np.mean(mesh.corner_counts() == 4) > 0.45
    assert helper.polygon_planes(mesh.V, mesh.start, mesh.index)[2].max() <= 0.5
    distance, _ = helper.ReferenceTree(reference.V, reference.F).distances(mesh.V)
    assert distance.max() <= result.split_distance_mm
