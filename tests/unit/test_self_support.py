"""The self-supporting check (issue 6) against exact thrust networks and shells that
cannot stand, in triangle and polygon form, in mm and in m."""

import json
import warnings

import numpy as np
import pytest

from sspq_workbench import samples
from sspq_workbench.cli import main
from sspq_workbench.errors import InvalidMeshError
from sspq_workbench.self_support import MATERIALS, check_self_supporting, vertices_below
from sspq_workbench.self_support.check import GRAVITY, face_differential_stress, unbalanced_forces
from sspq_workbench.self_support.polygon_geometry import (as_polygon_mesh, face_diagonals,
                                                          face_vector_areas, network_members)
from sspq_workbench.self_support.thrust_fit import equilibrium_heights

SHELLS = ["dome", "square", "rect", "lshape", "holes", "anisotropic"]
EXACT = 1e-8      # relative residual of an exact thrust network
FACES = 1500


# ---- an exact network with free boundary edges, built here -------------------------------

def barrel_vault(nx=16, ny=6, span=4000.0, width=2000.0, rise=1000.0, triangles=False):
    """A barrel vault over [0, span] x [0, width] (mm), quads (or quads split along one
    diagonal), in exact equilibrium under self-weight (corner loads: face area / corner
    count) with force only on the edges along x: each row of vertices along x is a discrete
    funicular arch with w_j proportional to its tributary width. Supported at x = 0 and
    x = span only, so the edges along y = 0 and y = width are free boundary edges.
    Returns (V, faces (m, 4) or (2m, 3), arch_end_supports (n,) bool, free_edge_vertices)."""
    X, Y = np.meshgrid(np.linspace(0, span, nx + 1), np.linspace(0, width, ny + 1))
    vid = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    a, b, c, d = vid[:-1, :-1], vid[:-1, 1:], vid[1:, 1:], vid[1:, :-1]
    if triangles:
        faces = np.concatenate([np.column_stack([a.ravel(), b.ravel(), c.ravel()]),
                                np.column_stack([a.ravel(), c.ravel(), d.ravel()])])
    else:
        faces = np.column_stack([a.ravel(), b.ravel(), c.ravel(), d.ravel()])
    V = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    tributary = np.full(ny + 1, 1.0)
    tributary[[0, -1]] = 0.5
    dx = span / nx
    for _ in range(200):
        area = np.linalg.norm(face_vector_areas(V, *as_polygon_mesh(V, faces)[1:]), axis=1)
        loads = np.bincount(faces.ravel(), np.repeat(area / faces.shape[1], faces.shape[1]),
                            minlength=len(V)).reshape(ny + 1, nx + 1)
        # Row j: (t_j / dx) (z[k-1] - 2 z[k] + z[k+1]) = -P[k], z = 0 at both ends.
        second_difference = (np.diag(np.full(nx - 1, -2.0)) + np.diag(np.ones(nx - 2), 1)
                             + np.diag(np.ones(nx - 2), -1))
        z = np.zeros((ny + 1, nx + 1))
        for j in range(ny + 1):
            z[j, 1:-1] = np.linalg.solve(second_difference * tributary[j] / dx, -loads[j, 1:-1])
        z *= rise / z.max()
        change = np.abs(z.ravel() - V[:, 2]).max()
        V[:, 2] = z.ravel()
        if change < 1e-12 * rise:
            break
    arch_ends = (V[:, 0] == 0) | (V[:, 0] == span)
    free_edges = ((V[:, 1] == 0) | (V[:, 1] == width)) & ~arch_ends
    return V, faces, arch_ends, free_edges


# ---- exact thrust networks are self-supporting ---------------------------------------------

@pytest.mark.parametrize("name", SHELLS)
def test_sample_shells_are_exact(name):
    V, F = samples.sample(name, faces=FACES)
    result = check_self_supporting(V, F)
    assert result.converged
    assert result.max_rel_residual < EXACT
    assert result.mean_rel_residual < EXACT
    assert result.sigma_S < 100 * EXACT
    assert result.theta is not None and result.theta < 1000 * EXACT
    assert result.self_supporting
    assert np.all(result.force_density >= 0)
    # The sample's boundary loops are its supports.
    assert np.array_equal(result.supported, samples.shell(name, faces=FACES).supported)


@pytest.mark.parametrize("name", ["dome", "anisotropic"])
def test_loads_and_residual_against_the_samples_own_network(name):
    network = samples.shell(name, faces=FACES)
    result = check_self_supporting(network.V, network.F)
    # Loads: a third of each triangle's area (mm^2 -> m^2) x 0.1 m x 2400 kg/m^3 x g; the
    # sample's are the same areas times its areal weight (N/mm^2).
    shell = MATERIALS["shell"]
    ratio = shell.density * shell.thickness_m * GRAVITY * 1e-6 / samples.shells.DEFAULT_AREAL_WEIGHT
    np.testing.assert_allclose(result.loads, ratio * network.loads, rtol=1e-12)
    # The sample's own force densities, scaled to these loads, balance them too.
    w = np.zeros(len(result.edges))
    index = {tuple(e): i for i, e in enumerate(result.edges.tolist())}
    w[[index[tuple(e)] for e in network.edges.tolist()]] = ratio * network.w
    residual = unbalanced_forces(network.V, result.edges, w, result.loads, network.supported)
    assert np.abs(residual).max() < EXACT * result.loads.max()


def test_free_boundary_edges_quads_and_triangles():
    for triangles in (False, True):
        V, faces, arch_ends, free_edges = barrel_vault(triangles=triangles)
        result = check_self_supporting(V, faces, supports=arch_ends)
        assert result.max_rel_residual < EXACT, triangles
        assert not result.supported[free_edges].any()
        assert result.relative_residual[free_edges].max() < EXACT
        # Only the edges along x carry force.
        along_x = V[result.edges[:, 0], 1] == V[result.edges[:, 1], 1]
        assert result.force_density[~along_x].max() < 1e-9 * result.force_density.max()
    # The quad mesh's network lives on its edges: no diagonals unless asked for.
    V, quads, arch_ends, _ = barrel_vault(nx=16, ny=6)
    assert len(check_self_supporting(V, quads, supports=arch_ends).edges) == 16 * 7 + 17 * 6


def test_quad_barrel_stress_is_uniaxial():
    V, quads, arch_ends, _ = barrel_vault()
    result = check_self_supporting(V, quads, supports=arch_ends, material="glass")
    assert result.sigma_D == pytest.approx(100.0, abs=1e-6)


def test_supports_in_the_wrong_place_are_reported():
    # The same barrel held only along its straight edges: its arches have no abutments.
    V, quads, arch_ends, free_edges = barrel_vault()
    long_edges = (V[:, 1] == 0) | (V[:, 1] == V[:, 1].max())
    result = check_self_supporting(V, quads, supports=long_edges)
    assert not result.self_supporting
    assert result.max_rel_residual > 0.5
    assert result.sigma_S > 20


# ---- shells that cannot stand --------------------------------------------------------------

def test_upside_down_dome_is_not_self_supporting():
    V, F = samples.sample("dome", faces=FACES)
    result = check_self_supporting(V * [1, 1, -1], F[:, ::-1])
    assert not result.self_supporting
    # A hanging membrane needs tension: compression can balance almost none of the load.
    assert result.sigma_S > 90
    assert result.mean_rel_residual > 0.9
    assert result.theta is None


def test_saddle_on_two_ends_is_not_self_supporting():
    V, F = samples.sample("saddle", faces=FACES)
    ends = np.abs(V[:, 0]) >= np.abs(V[:, 0]).max() - 1e-12
    result = check_self_supporting(V, F, supports=ends)
    assert not result.self_supporting
    assert result.max_rel_residual > 0.5
    assert result.sigma_S > 50


def test_force_density_bound_is_kept():
    V, F = samples.sample("dome", faces=FACES)
    free = check_self_supporting(V, F)
    bound = 0.5 * free.force_density.max()
    bounded = check_self_supporting(V, F, max_force_density=bound)
    assert bounded.force_density.max() <= bound * (1 + 1e-9)
    assert bounded.max_rel_residual > 0.05 and not bounded.self_supporting


# ---- units -------------------------------------------------------------------------------

@pytest.mark.parametrize("name, supports", [("saddle", "boundary"), ("dome", "boundary")])
def test_results_do_not_depend_on_the_length_unit(name, supports):
    V, F = samples.sample(name, faces=FACES)
    in_mm = check_self_supporting(V, F, supports=supports, length_unit="mm")
    in_m = check_self_supporting(V / 1000.0, F, supports=supports, length_unit="m")
    np.testing.assert_allclose(in_m.loads, in_mm.loads, rtol=1e-12)
    np.testing.assert_allclose(in_m.thickness, in_mm.thickness / 1000.0)
    if in_mm.max_rel_residual < EXACT:
        assert in_m.max_rel_residual < EXACT
    else:
        for measure in ("max_rel_residual", "mean_rel_residual", "sigma_S"):
            assert getattr(in_m, measure) == pytest.approx(getattr(in_mm, measure), rel=1e-6)
        # sigma_D and theta depend on which of the optimal force densities the solver
        # returns (they are not unique here); rounding, which differs between the units,
        # moves that choice a little.
        for measure in ("sigma_D", "theta"):
            assert getattr(in_m, measure) == pytest.approx(getattr(in_mm, measure), rel=1e-3)
        # The fit stops within GAP_RELATIVE = 1e-6 of the least objective.
        np.testing.assert_allclose(in_m.relative_residual, in_mm.relative_residual, atol=1e-6)


def test_force_densities_convert_between_units():
    # The quad barrel's force densities are unique (see test_free_boundary...): N/m = 1000 N/mm.
    V, quads, arch_ends, _ = barrel_vault()
    in_mm = check_self_supporting(V, quads, supports=arch_ends)
    in_m = check_self_supporting(V / 1000.0, quads, supports=arch_ends, length_unit="m")
    np.testing.assert_allclose(in_m.force_density, 1000.0 * in_mm.force_density, rtol=1e-8,
                               atol=1e-10 * in_m.force_density.max())
    np.testing.assert_allclose(in_m.edge_force, in_mm.edge_force, rtol=1e-8,
                               atol=1e-10 * in_m.edge_force.max())


def test_glass_panels_weigh_a_tenth_of_the_shell():
    V, F = samples.sample("square", faces=FACES)
    shell = check_self_supporting(V, F)
    glass = check_self_supporting(V, F, material="glass")
    np.testing.assert_allclose(glass.loads, shell.loads * (2500 * 0.01) / (2400 * 0.1), rtol=1e-12)
    assert glass.thickness == 10.0 and glass.density == 2500.0
    given = check_self_supporting(V, F, thickness=20.0, density=1000.0)
    np.testing.assert_allclose(given.loads, shell.loads * (1000 * 20.0) / (2400 * 100.0), rtol=1e-12)


# ---- the measures --------------------------------------------------------------------------

def test_face_differential_stress_known_values():
    # A unit square: equal force densities on all sides give isotropic stress (0); force
    # on the two sides along x only is uniaxial (1). An equilateral triangle with equal w: 0.
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, -np.sqrt(0.75), 0.0]])
    faces = [[0, 1, 2, 3], [1, 0, 4]]
    V, corners, starts = as_polygon_mesh(V, faces)
    edges, member_face, member_edge, _ = network_members(corners, starts)
    areas = face_vector_areas(V, corners, starts)

    def stress(w):
        return face_differential_stress(V, edges, member_face, member_edge, w, areas)

    along_x = (V[edges[:, 0], 1] == V[edges[:, 1], 1]) & (edges != [0, 1]).any(axis=1)
    # The shared edge (0, 1) counts half for each face; give it twice the force density.
    equal = np.where((edges == [0, 1]).all(axis=1), 2.0, 1.0)
    np.testing.assert_allclose(stress(equal), [0.0, 0.0], atol=1e-12)
    uniaxial = np.where(along_x | (edges == [0, 1]).all(axis=1), 1.0, 0.0)
    assert stress(uniaxial)[0] == pytest.approx(1.0)
    assert np.isnan(stress(np.zeros(len(edges)))).all()

    # With the square's diagonals as bars: the two diagonals alone, equally loaded, are
    # isotropic too ((1, 1) (1, 1)^T + (1, -1) (1, -1)^T = 2 I); one of them alone is uniaxial.
    edges, member_face, member_edge, is_diagonal = network_members(corners, starts,
                                                                   panel_diagonals=True)
    assert edges[is_diagonal].tolist() == [[0, 2], [1, 3]]
    both_diagonals = is_diagonal.astype(float)
    np.testing.assert_allclose(stress(both_diagonals)[0], 0.0, atol=1e-12)
    assert stress(np.where((edges == [0, 2]).all(axis=1), 1.0, 0.0))[0] == pytest.approx(1.0)


def test_equilibrium_heights_balance_the_fitted_network():
    V, F = samples.sample("saddle", faces=FACES)
    result = check_self_supporting(V, F)
    assert result.theta > 0 and not result.self_supporting
    moved = V.copy()
    moved[:, 2] += result.height_correction
    vertical = unbalanced_forces(moved, result.edges, result.force_density, result.loads,
                                 result.supported)[:, 2]
    assert np.abs(vertical).max() < 1e-9 * result.loads.max()
    # theta = mean |n_z dz| over free vertices / bounding-box diagonal, per mille; |n_z| <= 1.
    free = ~result.supported
    diagonal = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    assert result.theta <= 1000 * np.abs(result.height_correction[free]).mean() / diagonal
    assert result.theta >= 0.5 * 1000 * np.abs(result.height_correction[free]).mean() / diagonal


def test_exact_network_heights_are_its_heights():
    network = samples.shell("holes", faces=FACES)
    heights = equilibrium_heights(network.V, network.edges, network.w, network.loads,
                                  network.supported)
    np.testing.assert_allclose(heights, network.V[:, 2], atol=1e-9 * network.V[:, 2].max())


def test_supports_below_a_height():
    V, F = samples.sample("dome", faces=FACES)
    low = vertices_below(V, 0.1 * V[:, 2].max())
    result = check_self_supporting(V, F, supports=low)
    assert np.array_equal(result.supported, low) and low.sum() > result.supported.size * 0.05
    indices = check_self_supporting(V, F, supports=np.flatnonzero(low))
    np.testing.assert_allclose(indices.relative_residual, result.relative_residual, atol=1e-12)


# ---- results, files and the command line ---------------------------------------------------

def test_summary_is_json_serialisable():
    V, F = samples.sample("dome", faces=FACES)
    summary = json.loads(json.dumps(check_self_supporting(V * [1, 1, -1], F).to_dict()))
    for key in ("max_rel_residual", "mean_rel_residual", "sigma_S", "sigma_D", "theta",
                "self_supporting", "tolerance", "units"):
        assert key in summary
    assert summary["theta"] is None and summary["self_supporting"] is False
    assert summary["vertices"] == len(V) and summary["faces"] == len(F)


def test_command_line_check_writes_json(tmp_path):
    V, quads, arch_ends, _ = barrel_vault()
    mesh = tmp_path / "barrel.obj"
    mesh.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V.tolist())
                    + "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in quads))
    supports = tmp_path / "supports.txt"
    supports.write_text(" ".join(str(i) for i in np.flatnonzero(arch_ends)))
    out = tmp_path / "check.json"
    assert main(["check", str(mesh), "--supports-file", str(supports), "--material", "glass",
                 "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["self_supporting"] is True and summary["max_rel_residual"] < EXACT
    assert summary["faces"] == len(quads) and summary["material"] == "glass"
    # With the default (boundary) supports the free edges are held too: still standing.
    assert main(["check", str(mesh), "--json", str(out)]) == 0
    assert json.loads(out.read_text())["supported_vertices"] > arch_ends.sum()
    assert main(["check", str(mesh), "--tolerance", "-1"]) == 2
    assert main(["check", str(tmp_path / "missing.obj")]) == 2


# ---- bad input -----------------------------------------------------------------------------

# A square pyramid without its base: 4 triangles, boundary = the 4 base corners.
PYRAMID_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0.5]], dtype=float)
PYRAMID_F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
OCTAHEDRON_V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
OCTAHEDRON_F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                         [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])

BAD_INPUT = {
    "2-D vertices": (dict(V=PYRAMID_V[:, :2]), InvalidMeshError, r"shape \(n, 3\)"),
    "NaN": (dict(V=np.where(np.arange(15).reshape(5, 3) == 7, np.nan, PYRAMID_V)), InvalidMeshError,
            "vertex 2 has a NaN"),
    "two corners": (dict(faces=[[0, 1, 4], [1, 2]]), InvalidMeshError, "face 1 has 2 corners"),
    "index too large": (dict(faces=[[0, 1, 4], [1, 2, 9]]), InvalidMeshError,
                        "face 1 refers to vertex 9"),
    "fractional index": (dict(faces=np.array([[0, 1, 4.5]])), InvalidMeshError, "must be integers"),
    "vertex twice": (dict(faces=[[0, 1, 4], [1, 2, 2, 4]]), InvalidMeshError,
                     "face 1 uses vertex 2 twice"),
    "unused vertex": (dict(faces=PYRAMID_F[:2]), InvalidMeshError, "vertex 3 is used by no face"),
    "zero area": (dict(V=np.vstack([PYRAMID_V, [[2, 0, 0]]]),
                       faces=np.vstack([PYRAMID_F, [[0, 1, 5]]])), InvalidMeshError,
                  "face 4 has zero area"),
    "closed mesh": (dict(V=OCTAHEDRON_V, faces=OCTAHEDRON_F), InvalidMeshError, "no boundary"),
    "no supports": (dict(supports=np.array([], dtype=int)), InvalidMeshError, "no vertex is supported"),
    "all supported": (dict(supports=np.ones(5, dtype=bool)), InvalidMeshError, "every vertex"),
    "support out of range": (dict(supports=[0, 7]), InvalidMeshError, "support vertex 7"),
    "short mask": (dict(supports=np.ones(3, dtype=bool)), InvalidMeshError, "one entry per vertex"),
    "unknown supports": (dict(supports="corners"), ValueError, "supports must be"),
    "thickness": (dict(thickness=-1.0), ValueError, "thickness must be a positive number"),
    "density": (dict(density=0), ValueError, "density must be a positive number"),
    "unit": (dict(length_unit="cm"), ValueError, "length_unit must be one of mm, m"),
    "material": (dict(material="steel"), ValueError, "material must be one of"),
    "tolerance": (dict(tolerance=float("nan")), ValueError, "tolerance must be"),
    "bound": (dict(max_force_density=-3.0), ValueError, "max_force_density must be"),
}


@pytest.mark.parametrize("case", BAD_INPUT)
def test_bad_input_is_reported(case):
    changes, error, message = BAD_INPUT[case]
    arguments = dict(V=PYRAMID_V, faces=PYRAMID_F)
    arguments.update(changes)
    with pytest.raises(error, match=message):
        check_self_supporting(arguments.pop("V"), arguments.pop("faces"), **arguments)


def test_pyramid_is_checked():
    # The smallest case: one free apex held by four struts whose direction has a vertical
    # share of 1/sqrt(3); compression carries it exactly, with strut forces N_i adding up
    # to P sqrt(3) (how they share it is not determined: the four struts have one state of
    # self-stress).
    result = check_self_supporting(PYRAMID_V, PYRAMID_F)
    assert result.max_rel_residual < EXACT and result.supported.sum() == 4
    struts = result.edges[:, 1] == 4
    assert result.edge_force[struts].sum() == pytest.approx(result.loads[4] * np.sqrt(3), rel=1e-9)
    assert np.all(result.edge_force[struts] > 0)
    assert np.all(result.force_density[~struts] == 0)   # base edges: support to support


# ---- panels as plates: the diagonals ----------------------------------------------------

def four_quads_on_a_low_crown(corner_height):
    """A 2 x 2 grid of 1000 mm quads, the centre vertex 4 free at z = 0, the 8 boundary
    vertices supported: the edge midpoints at z = 0 and the corners at `corner_height`.
    The joints from the centre are all horizontal, so they cannot hold it up; with corners
    below it, its diagonals can, in compression."""
    x, y = np.meshgrid([-1000.0, 0.0, 1000.0], [-1000.0, 0.0, 1000.0])
    corner = (x != 0) & (y != 0)
    V = np.column_stack([x.ravel(), y.ravel(), np.where(corner, corner_height, 0.0).ravel()])
    quads = [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]]
    return V, quads


def test_panel_diagonals_hold_what_the_joints_cannot():
    V, quads = four_quads_on_a_low_crown(-500.0)
    joints = check_self_supporting(V, quads)
    plates = check_self_supporting(V, quads, panel_diagonals=True)
    # Each quad's vector area: half the cross product of its diagonals (1000, 1000, -500)
    # and (-1000, 1000, 0), |.| = 0.5e6 sqrt(4.5) mm^2; the centre carries a quarter of
    # each of the four, so one quad's weight.
    weight = 0.5 * np.sqrt(4.5) * 0.100 * 2400.0 * GRAVITY
    assert joints.loads[4] == pytest.approx(weight, rel=1e-12)
    # Horizontal bars leave the whole load unbalanced, whatever their force.
    assert joints.max_rel_residual == pytest.approx(1.0, abs=1e-9) and not joints.self_supporting
    assert len(joints.edges) == 12 and not joints.is_diagonal.any()
    # With the plates' diagonals: exact, the four struts to the corners (vertical share
    # 500 mm per unit force density) carry the load.
    assert plates.max_rel_residual < EXACT and plates.self_supporting
    assert len(plates.edges) == 12 + 8 and plates.is_diagonal.sum() == 8
    struts = plates.is_diagonal & (plates.edges == 4).any(axis=1)
    assert struts.sum() == 4
    assert 500.0 * plates.force_density[struts].sum() == pytest.approx(weight, rel=1e-9)
    assert plates.to_dict()["diagonal_edges"] == 8 and plates.to_dict()["panel_diagonals"]
    assert plates.report_line().startswith("self-supporting as plates")
    assert joints.report_line().startswith("NOT self-supporting (max relative residual 1 ")


def test_panel_diagonals_do_not_pull():
    # Corners above the centre: a hanging crown. The diagonals would have to pull, so the
    # plate reading fails exactly as the joint reading does.
    V, quads = four_quads_on_a_low_crown(+500.0)
    for panel_diagonals in (False, True):
        result = check_self_supporting(V, quads, panel_diagonals=panel_diagonals)
        assert result.max_rel_residual == pytest.approx(1.0, abs=1e-9), panel_diagonals


def test_flat_plate_carries_nothing_and_says_so_cleanly():
    # A flat 3 m x 3 m plate of 6 x 6 quads on its boundary: no bar has a vertical share,
    # so the best network is w = 0 and every free vertex keeps all its load (residual 1).
    # This used to divide 0 by 0 in the interior-point tolerances (a RuntimeWarning).
    x, y = np.meshgrid(np.linspace(0.0, 3000.0, 7), np.linspace(0.0, 3000.0, 7))
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    quads = [[7 * j + i, 7 * j + i + 1, 7 * (j + 1) + i + 1, 7 * (j + 1) + i]
             for j in range(6) for i in range(6)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = check_self_supporting(V, quads, panel_diagonals=True)
    assert result.max_rel_residual == 1.0 and result.mean_rel_residual == 1.0
    assert np.all(result.force_density == 0) and result.theta is None
    assert result.supported.sum() == 24 and result.converged


def test_triangles_have_no_diagonals():
    V, F = samples.sample("dome", faces=FACES)
    plain = check_self_supporting(V, F)
    with_option = check_self_supporting(V, F, panel_diagonals=True)
    assert np.array_equal(plain.edges, with_option.edges) and not with_option.is_diagonal.any()
    assert with_option.max_rel_residual < EXACT


def test_face_diagonals_of_polygons():
    # A pentagon has 5 chords, a hexagon 9 (3 long, 6 short), a triangle none.
    faces = [[0, 1, 2, 3, 4], [10, 11, 12, 13, 14, 15], [20, 21, 22]]
    corners = np.concatenate(faces)
    starts = np.cumsum([0] + [len(f) for f in faces])
    pairs, face = face_diagonals(corners, starts)
    assert sorted(map(tuple, pairs[face == 0].tolist())) == [(0, 2), (0, 3), (1, 3), (1, 4), (2, 4)]
    hexagon = sorted(map(tuple, pairs[face == 1].tolist()))
    assert len(hexagon) == 9 and {(10, 13), (11, 14), (12, 15)} <= set(hexagon)
    assert not (face == 2).any()


# ---- FreeCAD -------------------------------------------------------------------------------

def test_show_in_freecad_document(doc):
    from sspq_workbench.mesh.freecad_mesh import FACE_COLORS_PROPERTY
    from sspq_workbench.freecad.self_support_display import FORCE_BINS, show_self_support

    V, quads, arch_ends, _ = barrel_vault()
    result = check_self_supporting(V, quads, supports=arch_ends)
    shown = show_self_support(doc, V, quads, result, label="barrel")
    assert shown.group.Label == "barrel" and len(shown.group.Group) == 1 + len(shown.edge_objects)
    colors = np.array(getattr(shown.mesh, FACE_COLORS_PROPERTY))[:, :3]   # RGBA stored
    assert colors.shape == (2 * len(quads), 3)             # each quad as two triangles
    # Balanced everywhere: every face at the green end of the map.
    assert np.all(colors[:, 1] > colors[:, 0])
    loaded = int((result.force_density > 0).sum())
    assert sum(len(o.Shape.Edges) for o in shown.edge_objects) == loaded
    assert 1 <= len(shown.edge_objects) <= FORCE_BINS and len(shown.force_bin_limits) == FORCE_BINS + 1


def test_show_plate_reading_draws_the_diagonals(doc):
    from sspq_workbench.freecad.self_support_display import show_self_support

    V, quads = four_quads_on_a_low_crown(-500.0)
    result = check_self_supporting(V, quads, panel_diagonals=True)
    shown = show_self_support(doc, V, quads, result, label="crown")
    drawn = {tuple(sorted((round(e.Vertexes[0].Point.z), round(e.Vertexes[1].Point.z))))
             for o in shown.edge_objects for e in o.Shape.Edges}
    # The four struts from the centre (z = 0) down to the corners (z = -500) are drawn.
    assert (-500, 0) in drawn
    assert sum(len(o.Shape.Edges) for o in shown.edge_objects) == int((result.force_density > 0).sum())


def test_a_fan_of_ten_thousand_bars_at_one_vertex_is_refused_before_the_factorisation():
    """Every spoke of the fan meets at the apex, the one free vertex: a dense 10,000-bar
    block of the normal matrix, at least 10^12 / 6 operations to factor (it took 366 s and
    3.7 GB before it was refused)."""
    from sspq_workbench._native import helper
    from sspq_workbench.errors import ResourceLimitError

    n = 10000
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    V = np.vstack([[0.0, 0.0, 1000.0], np.c_[1e4 * np.cos(t), 1e4 * np.sin(t), np.zeros(n)]])
    F = np.c_[np.zeros(n, dtype=int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n]
    with pytest.raises(ResourceLimitError, match="10000 bars meet at one vertex"):
        check_self_supporting(V, F)
    # a fan of 100 is well within the limits and stands on its rim
    assert 100 ** 3 / 6 < helper.MAX_FACTOR_FLOPS
    m = 100
    t = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    V = np.vstack([[0.0, 0.0, 1000.0], np.c_[1e4 * np.cos(t), 1e4 * np.sin(t), np.zeros(m)]])
    F = np.c_[np.zeros(m, dtype=int), 1 + np.arange(m), 1 + (np.arange(m) + 1) % m]
    assert check_self_supporting(V, F).self_supporting


def test_the_helpers_cholesky_refuses_a_factor_beyond_its_limits_before_factoring():
    """A sparse matrix (10 random entries per column of 20,000) whose factor is nearly
    dense: CHOLMOD predicts about 1e8 entries and 8e11 operations; refused by the symbolic
    analysis alone. The same pattern on a path (tridiagonal) factors."""
    import scipy.sparse as sp
    from sspq_workbench._native import helper
    from sspq_workbench.errors import ResourceLimitError

    n = 20000
    rng = np.random.default_rng(7)
    R = sp.random(n, n, density=10 / n, random_state=rng, format="csc")
    A = (R + R.T + sp.identity(n) * 100.0).tocsc()
    with pytest.raises(ResourceLimitError, match="would have .* entries and take"):
        helper.SparseCholesky(n, A.indptr, A.indices, A.data)
    T = sp.diags([-np.ones(n - 1), 4 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1], format="csc")
    factor = helper.SparseCholesky(n, T.indptr, T.indices, T.data)
    assert factor.factor_entries < 3 * n and factor.factor_flops < 100 * n
    np.testing.assert_allclose(T @ factor.solve(np.ones(n)), np.ones(n), atol=1e-12)
