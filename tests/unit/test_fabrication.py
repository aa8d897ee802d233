"""Planarisation, panel outlines, report numbers and cut sheets (issue 5), without FreeCAD.

The report is checked against an independent recomputation from the files written (quads.obj
parsed here, planes by SVD, rings from the faces), not against the code that wrote it.
"""

import csv
import json
import math
import re

import numpy as np
import pytest

import sspq_workbench as sspq
from lifted_quad_grids import grid_triangles, lifted_quad_grid, perturb, quad_grid
from sspq_workbench._native import helper
from sspq_workbench.fabrication.cut_sheets import layout_cut_sheets, write_cut_sheets_dxf, write_cut_sheets_svg
from sspq_workbench.errors import FreeCADMissingError, InvalidMeshError
from sspq_workbench.fabrication.fabrication import fabricate
from sspq_workbench.fabrication.freecad_import import freecad_modules
from sspq_workbench.fabrication.panel_geometry import panel_names, panel_outlines, panel_planes, polygon_area
from sspq_workbench.fabrication.planarize import planarize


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
    result = fabricate(quads, V, F, out_dir=out, tolerance=0.5, thickness=12, step=False)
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


def test_twisted_grid_is_planarised_and_boundary_of_a_covering_mesh_stays():
    # The dome's lifted grid, 500 mm panels: twisted quads (the plan grid is no conjugate net
    # of the dome) and trimmed boundary polygons whose outer corners lie on the boundary.
    V, F = sspq.sample("dome", faces=3000)
    quads = lifted_quad_grid(V, F, 500.0)
    _, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    result = planarize(quads, V, F, tolerance=0.5)
    assert result.reached_tolerance
    assert result.max_deviation_mm[0] > 2.0
    assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
    np.testing.assert_array_equal(result.held_boundary, on_boundary)
    _, to_boundary = helper.reference_distances(result.mesh.V[on_boundary], V, F)
    assert to_boundary.max() < 0.25 * 0.5


def test_remesh_output_of_the_square_vault_reaches_the_tolerance():
    # 1000 panels on the 10 m vault, slivers collapsed by the remesh stage: the default
    # weights reach 0.5 mm everywhere; with the old ones (planarity 100, boundary 1000) the
    # held boundary stalled 4 corner panels above it.
    V, F = sspq.sample("square", faces=8000)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1).sum()
    quads = sspq.remesh(V, F, panel_size=float(np.sqrt(area / 1000))).quads
    result = planarize(quads, V, F, tolerance=0.5)
    assert result.stop_reason == "tolerance"
    assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
    distance, to_boundary = helper.reference_distances(result.mesh.V, V, F)
    assert distance.max() < 0.0025 * 10000.0
    assert to_boundary[result.held_boundary].max() < 3.0   # 2.1 mm measured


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
    grid, V, F = asymptotic_hypar_grid()
    result = planarize(grid, V, F, tolerance=tolerance, split_distance=math.inf)
    assert result.stop_reason == "tolerance"
    assert len(result.split_faces) == 0
    needed = (160.0 ** 2 / HYPAR_C - 2 * tolerance) * 25
    assert 0.5 * needed < result.max_distance_mm[-1] < 1.5 * needed   # 0.85 to 0.93 measured
    assert np.abs(result.mesh.V[:, :2] - grid.V[:, :2]).max() < 0.25 * needed   # 0.1 to 0.12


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
    # 580 mm panels on the 8000-face L-shape: unsplit, the planariser stalls 1.1 mm from
    # planar with corners 47 mm off the shell; split where it stalls or strays, every panel
    # ends within the tolerance and the span / 500 of the shell.
    V, F = sspq.sample("lshape", faces=8000)
    quads = sspq.remesh(V, F, panel_size=580.0).quads
    unsplit = planarize(quads, V, F, tolerance=0.5, split_distance=math.inf)
    assert unsplit.stop_reason == "stalled" and unsplit.max_deviation_mm[-1] > 0.5
    assert len(unsplit.split_faces) == 0
    result = planarize(quads, V, F, tolerance=0.5)
    assert result.stop_reason == "tolerance"
    assert max(plane_deviation(result.mesh.V[f])[0] for f in result.mesh.faces()) <= 0.5
    distance, _ = helper.reference_distances(result.mesh.V, V, F)
    assert distance.max() <= 10000.0 / 500
    assert 0 < len(result.split_faces) < 0.2 * quads.face_count
    assert all(len(f) == 3 for f in (result.mesh.faces()[g] for g in result.split_faces))


def test_a_quad_is_split_along_the_diagonal_on_the_surface():
    # The reference is the quad folded along its diagonal 0-2: that diagonal lies on it, the
    # other one 50 mm off; likewise for a non-convex hexagon, ear clipping keeps every
    # triangle inside the polygon.
    from sspq_workbench.fabrication.panel_splitting import split_into_triangles
    V = np.array([[0.0, 0, 0], [1000, 0, 100], [1000, 1000, 0], [0, 1000, 100]])
    quad = sspq.PolygonMesh.from_faces(V, [[0, 1, 2, 3]])
    mesh, split_from = split_into_triangles(quad, [0], V, np.array([[0, 1, 2], [0, 2, 3]]))
    assert mesh.faces() == [[0, 1, 2], [0, 2, 3]]
    np.testing.assert_array_equal(split_from, [0, 0])
    mesh, _ = split_into_triangles(quad, [0], V, np.array([[0, 1, 3], [1, 2, 3]]))
    assert sorted(map(sorted, mesh.faces())) == [[0, 1, 3], [1, 2, 3]]
    L = np.array([[0.0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]]) * 1000
    hexagon = sspq.PolygonMesh.from_faces(L, [[0, 1, 2, 3, 4, 5]])
    mesh, split_from = split_into_triangles(hexagon, [0], L, np.array([[0, 1, 2], [0, 2, 5]]))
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


# --- panel outlines ------------------------------------------------------------------------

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
        areas.append(abs(area_vector @ normal) * 1e-6)  # gap 0: the projected polygon
        k = len(face)
        pairs = [(i, j) for i in range(k) for j in range(i + 2, k) if (j - i) != k - 1]
        diagonals.append(max(np.linalg.norm(P[i] - P[j]) for i, j in pairs) if pairs
                         else edge_lengths(P).max())
        assert records[f]["id"] == f and records[f]["corners"] == k
    deviations, areas, diagonals = map(np.array, (deviations, areas, diagonals))
    got = {key: np.array([r[key] for r in records]) for key in records[0]}
    np.testing.assert_allclose(got["deviation_after_mm"], deviations, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(got["area_m2"], areas, rtol=1e-9)
    np.testing.assert_allclose(got["longest_diagonal_mm"], diagonals, rtol=1e-12)
    np.testing.assert_allclose(got["deviation_ratio_after"], deviations / diagonals, rtol=1e-6,
                               atol=1e-12)
    assert summary["within_tolerance"] == int(np.count_nonzero(deviations <= 0.5))
    assert summary["max_deviation_mm"] == pytest.approx(deviations.max(), rel=1e-6)
    assert summary["gamma"] == pytest.approx(gamma_of(V, faces), rel=1e-9)
    assert summary["phi"] == pytest.approx(phi_of(V, faces), rel=1e-9)
    assert summary["glass_area_m2"] == pytest.approx(areas.sum(), rel=1e-9)
    assert summary["glass_mass_kg"] == pytest.approx(areas.sum() * 0.012 * 2500, rel=1e-9)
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
    assert html.count("data:image/png;base64,") == 2 and "<script" not in html


def test_distances_in_the_report_match_a_flat_reference(tmp_path):
    # Reference z = 0: a vertex's distance to it is |z|.
    noisy = perturb(quad_grid(8, 6, 1600, 1200), 1.5, seed=9)
    V, F = grid_triangles(16, 1600, 1200)
    result = fabricate(noisy, V, F, out_dir=tmp_path, step=False)
    Q, faces = read_obj(tmp_path / "quads.obj")
    summary = json.loads((tmp_path / "report.json").read_text())
    inner = (Q[:, 0] > 0) & (Q[:, 0] < 1600) & (Q[:, 1] > 0) & (Q[:, 1] < 1200)
    assert summary["max_distance_mm"] >= np.abs(Q[inner, 2]).max() - 1e-9
    per_panel = [np.abs(Q[f, 2]).max() for f in faces]
    got = [r["distance_mm"] for r in summary["panel_records"]]
    np.testing.assert_allclose(got, per_panel, atol=1e-6)
    assert result.summary["mean_distance_mm"] < 1.5


# --- cut sheets ----------------------------------------------------------------------------

def test_cut_sheet_outlines_have_the_panels_edge_lengths(dome_result):
    result, out = dome_result
    V, faces = read_obj(out / "quads.obj")
    expected = {}
    for name, face in zip(result.panels.names, faces):
        P = V[face]
        C = P - P.mean(axis=0)
        normal = np.linalg.svd(C)[2][-1]
        expected[name] = edge_lengths(C - np.outer(C @ normal, normal))  # projected corners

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


def test_cut_sheets_pack_in_rows_without_overlap(tmp_path):
    squares = [np.array([[0, 0], [s, 0], [s, s], [0, s]], float) for s in [1000] * 7 + [2000] * 3]
    names = [f"S{i}" for i in range(len(squares))]
    layout = layout_cut_sheets(squares, names, sheet_size=(4000, 3000), margin=50)
    assert layout.sheet_count >= 2
    for s in range(layout.sheet_count):
        boxes = [(o.min(axis=0), o.max(axis=0)) for o, k in zip(layout.outlines, layout.sheet) if k == s]
        for lo, hi in boxes:
            assert (lo >= 50 - 1e-9).all() and (hi <= np.array([4000, 3000]) - 50 + 1e-9).all()
        for i, (lo, hi) in enumerate(boxes):
            for lo2, hi2 in boxes[i + 1:]:
                assert (hi <= lo2 + 1e-9).any() or (hi2 <= lo + 1e-9).any()
    with pytest.raises(ValueError, match=r"panel big \(5000 x 5000 mm\) does not fit"):
        layout_cut_sheets([squares[0] * 5], ["big"], sheet_size=(4000, 3000))
    write_cut_sheets_dxf(tmp_path / "s.dxf", layout)
    polylines, texts = dxf_entities(tmp_path / "s.dxf")
    assert len(polylines) == 10 and {t for _, t in texts} >= set(names)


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
