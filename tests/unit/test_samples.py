"""Sample shells and analytic surfaces against known answers (pure numpy; no helper)."""

from pathlib import Path

import numpy as np
import pytest

from mesh_checks import (assert_oriented_manifold, boundary_loop_count, euler_characteristic,
                         face_normals, undirected_edge_counts)
from sspq_workbench import samples
from sspq_workbench.samples import analytic, shells

SHELLS = ["dome", "square", "rect", "lshape", "holes", "anisotropic"]
ANALYTIC = ["sphere", "cylinder", "saddle", "torus"]
ROOT = Path(__file__).resolve().parents[2]


# ---- independent mesh measures -------------------------------------------------------

def signed_volume(V, F):
    """Enclosed volume, positive for outward-oriented closed meshes."""
    return np.einsum("ij,ij->", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])) / 6.0


def equilibrium_residual(net):
    """P_i e_z + sum_j w_ij (v_j - v_i) at every free vertex, (k, 3)."""
    f = net.w[:, None] * (net.V[net.edges[:, 1]] - net.V[net.edges[:, 0]])
    R = np.zeros_like(net.V)
    np.add.at(R, net.edges[:, 0], f)
    np.add.at(R, net.edges[:, 1], -f)
    R[:, 2] += net.loads
    return R[~net.supported]


# ---- shells --------------------------------------------------------------------------

@pytest.fixture(scope="module", ids=lambda p: f"{p[0]}-{p[1]}",
                params=[(name, faces) for name in SHELLS for faces in (200, 3000, 20000)])
def network(request):
    name, faces = request.param
    return name, faces, samples.shell(name, faces=faces)


def test_shell_is_exact_thrust_network(network):
    _, _, net = network
    R = equilibrium_residual(net)
    P = net.loads[~net.supported]
    assert np.all(P > 0)
    assert np.abs(R[:, :2]).max() < 1e-8 * P.min()         # horizontal balance
    assert np.abs(R[:, 2]).max() < 1e-8 * P.min()          # vertical balance
    assert np.abs(R).max() < 1e-10 * net.loads.max()
    assert net.w.min() >= 0.0                              # compression only, all edges


def test_shell_loads_are_self_weight(network):
    _, _, net = network
    area = 0.5 * np.linalg.norm(face_normals(net.V, net.F), axis=1)
    weight = shells.DEFAULT_AREAL_WEIGHT
    expected = np.bincount(net.F.ravel(), np.repeat(area / 3.0, 3), len(net.V)) * weight
    np.testing.assert_allclose(net.loads, expected, rtol=1e-12)
    np.testing.assert_allclose(net.loads.sum(), area.sum() * weight, rtol=1e-12)


def test_shell_edges_supports_and_heights(network):
    _, _, net = network
    edges, counts = undirected_edge_counts(net.F)
    np.testing.assert_array_equal(net.edges, edges)
    boundary = np.zeros(len(net.V), dtype=bool)
    boundary[edges[counts == 1].ravel()] = True
    np.testing.assert_array_equal(net.supported, boundary)
    assert np.all(net.V[net.supported, 2] == 0.0)
    assert np.all(net.V[~net.supported, 2] > 0.0)
    assert net.V[:, 2].max() == pytest.approx(shells.DEFAULT_RISE, rel=1e-12)
    assert net.V.dtype == np.float64 and net.F.dtype == np.int32 and net.edges.dtype == np.int32


def test_shell_face_count(network):
    _, faces, net = network
    assert abs(len(net.F) - faces) <= 0.15 * faces


def test_shell_topology_and_orientation(network):
    name, _, net = network
    assert_oriented_manifold(net.F, closed=False)
    loops = 3 if name == "holes" else 1
    assert boundary_loop_count(net.F) == loops
    assert euler_characteristic(net.V, net.F) == 2 - loops          # a disk with openings
    assert np.all(face_normals(net.V, net.F)[:, 2] > 0)              # normals up


PLAN_AREA = {"dome": np.pi * 5000.0 ** 2, "square": 1e8, "rect": 2e8, "lshape": 0.75e8,
             "holes": 1e8 - 2 * np.pi * 1250.0 ** 2, "anisotropic": 1e8}


def test_shell_plan_covers_domain_once(network):
    """Positive plan areas summing to the domain's area: the plan triangles tile it once
    (circles are inscribed polygons, hence the looser tolerance)."""
    name, faces, net = network
    e1 = net.V[net.F[:, 1], :2] - net.V[net.F[:, 0], :2]
    e2 = net.V[net.F[:, 2], :2] - net.V[net.F[:, 0], :2]
    plan = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert plan.min() > 0
    rtol = 1e-12 if name in ("square", "rect", "lshape", "anisotropic") else 0.02
    assert plan.sum() == pytest.approx(PLAN_AREA[name], rel=rtol)


def test_shell_triangles_well_shaped(network):
    """Delaunay on a jittered lattice with a boundary margin: no slivers anywhere (in the
    plan, for the anisotropic shell in the coordinates where it is Delaunay)."""
    name, _, net = network
    XY = net.V[:, :2] / ([1.0, np.sqrt(3.0)] if name == "anisotropic" else 1.0)
    P = XY[net.F]
    angles = []
    for k in range(3):
        a, b = P[:, (k + 1) % 3] - P[:, k], P[:, (k + 2) % 3] - P[:, k]
        cos = np.sum(a * b, axis=1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        angles.append(np.degrees(np.arccos(cos)))
    assert np.min(angles) > 15.0


def test_anisotropic_force_densities_are_fem_stiffness():
    """w_ij = -K_ij, K the P1 stiffness of -div(sigma grad z), sigma = diag(B, A) =
    cof(Hess phi), computed here from the plan gradients, up to the rise scale."""
    ratio = 3.0
    net = shells.anisotropic(faces=2000, stress_ratio=ratio)
    sigma = np.diag([1.0, ratio])
    XY = net.V[:, :2]
    P = XY[net.F]
    area = 0.5 * ((P[:, 1, 0] - P[:, 0, 0]) * (P[:, 2, 1] - P[:, 0, 1])
                  - (P[:, 1, 1] - P[:, 0, 1]) * (P[:, 2, 0] - P[:, 0, 0]))
    # gradient of the hat function of corner k: perpendicular of the opposite edge / 2A
    grads = []
    for k in range(3):
        e = P[:, (k + 2) % 3] - P[:, (k + 1) % 3]
        grads.append(np.column_stack((-e[:, 1], e[:, 0])) / (2.0 * area[:, None]))
    pairs, minus_K = [], []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        pairs.append(np.sort(net.F[:, [a, b]], axis=1))
        minus_K.append(-area * np.einsum("ij,jk,ik->i", grads[a], sigma, grads[b]))
    edges, index = np.unique(np.concatenate(pairs), axis=0, return_inverse=True)
    np.testing.assert_array_equal(edges, net.edges)
    expected = np.bincount(index.ravel(), np.concatenate(minus_K))
    scale = net.w.max() / expected.max()
    np.testing.assert_allclose(net.w, scale * expected, rtol=1e-9, atol=1e-12 * net.w.max())


def test_anisotropic_is_barrel_like():
    """B z_xx + A z_yy = -p with A = 3 B: the load goes to arches along y and the ridge
    runs along x, so 3.5 m from the centre the shell is higher on the x axis than on the
    y axis."""
    net = shells.anisotropic(faces=20000)
    x, y, z = net.V.T
    on_x = np.abs(y) < 200.0
    on_y = np.abs(x) < 200.0
    at_x = z[on_x & (np.abs(np.abs(x) - 3500.0) < 200.0)].mean()
    at_y = z[on_y & (np.abs(np.abs(y) - 3500.0) < 200.0)].mean()
    assert at_x > at_y + 0.1 * shells.DEFAULT_RISE


@pytest.mark.parametrize("rise", [500.0, 3000.0, 20000.0])
def test_rise_and_scale_parameters(rise):
    net = shells.dome(faces=2000, diameter=20000.0, rise=rise, areal_weight=2e-3)
    assert net.V[:, 2].max() == pytest.approx(rise, rel=1e-12)
    assert np.abs(net.V[:, :2]).max() == pytest.approx(10000.0, rel=1e-12)
    R = equilibrium_residual(net)
    assert np.abs(R).max() < 1e-10 * net.loads.max()
    assert net.w.min() >= 0.0


def test_shells_are_deterministic():
    a, b = samples.sample("holes", faces=3000), samples.sample("holes", faces=3000)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


# ---- analytic surfaces -----------------------------------------------------------------

@pytest.mark.parametrize("name", ANALYTIC)
@pytest.mark.parametrize("faces", [200, 1000, 14600, 100000])
def test_analytic_face_count(name, faces):
    V, F = samples.sample(name, faces=faces)
    assert abs(len(F) - faces) <= 0.15 * faces
    assert V.dtype == np.float64 and F.dtype == np.int32
    assert len(np.unique(F)) == len(V)


@pytest.mark.parametrize("kwargs", [
    dict(), dict(stretch=4.0), dict(stretch=0.25), dict(jitter=0.3),
    dict(pattern="consistent"), dict(pattern="alternating", jitter=0.45)])
@pytest.mark.parametrize("faces", [1000, 100000])
def test_torus_variants_face_count_and_orientation(kwargs, faces):
    V, F = analytic.torus(faces, **kwargs)
    assert abs(len(F) - faces) <= 0.15 * faces
    assert_oriented_manifold(F, closed=True)
    assert euler_characteristic(V, F) == 0
    surface = analytic.Torus()
    outward = surface.normal(surface.parameters(V[F].mean(axis=1)))
    assert np.all(np.sum(face_normals(V, F) * outward, axis=1) > 0)  # no flipped triangle


def test_sphere_closed_outward_volume():
    V, F = analytic.sphere(5000, radius=2.0)
    assert_oriented_manifold(F, closed=True)
    assert euler_characteristic(V, F) == 2
    np.testing.assert_allclose(np.linalg.norm(V, axis=1), 2.0, rtol=1e-14)
    volume = signed_volume(V, F)
    assert 0 < volume < 4.0 / 3.0 * np.pi * 8.0                    # inscribed polyhedron
    assert volume == pytest.approx(4.0 / 3.0 * np.pi * 8.0, rel=0.01)


def test_torus_closed_outward_volume():
    V, F = analytic.torus(14600)
    R, r = np.sqrt(10.0), 1.0
    assert (len(F), len(V)) == (14592, 7296)                   # 152 x 48 cells (notes Sec. 1)
    assert_oriented_manifold(F, closed=True)
    volume = signed_volume(V, F)
    assert volume > 0
    assert volume == pytest.approx(2.0 * np.pi ** 2 * R * r ** 2, rel=0.01)


@pytest.mark.parametrize("pattern", analytic.PATTERNS)
@pytest.mark.parametrize("jitter", [0.0, 0.4])
def test_cylinder_open_normals_away_from_axis(pattern, jitter):
    V, F = analytic.cylinder(5000, radius=1.5, length=6.0, pattern=pattern, jitter=jitter)
    assert abs(len(F) - 5000) <= 0.15 * 5000
    assert_oriented_manifold(F, closed=False)
    assert euler_characteristic(V, F) == 0 and boundary_loop_count(F) == 2
    c = V[F].mean(axis=1)
    assert np.all(np.sum(face_normals(V, F)[:, :2] * c[:, :2], axis=1) > 0)
    np.testing.assert_allclose(np.hypot(V[:, 0], V[:, 1]), 1.5, rtol=1e-14)
    assert V[:, 2].min() == -3.0 and V[:, 2].max() == 3.0


def test_saddle_graph_normals_up():
    V, F = analytic.saddle(5000, a=2.0, half_width=1.5)
    assert_oriented_manifold(F, closed=False)
    assert euler_characteristic(V, F) == 1 and boundary_loop_count(F) == 1
    assert np.all(face_normals(V, F)[:, 2] > 0)
    np.testing.assert_allclose(V[:, 2], (V[:, 0] ** 2 - V[:, 1] ** 2) / 4.0, atol=1e-15)
    assert np.abs(V[:, :2]).max() == 1.5


def test_triangle_anisotropy_known_triangles():
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0], [0, 1, 0], [4, 0, 0], [2, 1, 0]],
                 dtype=float)
    F = np.array([[0, 1, 2], [0, 1, 3], [0, 4, 5]])
    tau = analytic.triangle_anisotropy(V, F)
    right = (1 + 1 + np.sqrt(2)) / 2 * np.sqrt(2) / (2 * np.sqrt(3) * 0.5)
    flat = (4 + 2 * np.sqrt(5)) / 2 * 4 / (2 * np.sqrt(3) * 2)
    np.testing.assert_allclose(tau, [1.0, right, flat], rtol=1e-14)


@pytest.mark.parametrize("kwargs, low, high", [
    (dict(), 1.05, 1.15),                          # regular, notes: tau ~ 1.1
    (dict(stretch=4.0), 2.3, 2.7),                 # stretched 4:1, notes: tau ~ 2.5
    (dict(jitter=0.3), 1.3, 1.4),                  # jittered, notes: tau ~ 1.35
    (dict(pattern="consistent"), 1.4, 1.45),       # right triangles: 1.39 on a flat square grid
])
def test_torus_anisotropy(kwargs, low, high):
    V, F = analytic.torus(14600, **kwargs)
    assert low < analytic.triangle_anisotropy(V, F).mean() < high


# ---- exact curvature -------------------------------------------------------------------

# surface, and the ranges of its parameters (u, v) to test in
SURFACES = {
    "sphere": (analytic.Sphere(2.0), (0.3, 2.8), (-3.0, 3.0)),
    "cylinder": (analytic.Cylinder(1.5, 6.0), (-3.0, 3.0), (-2.5, 2.5)),
    "saddle": (analytic.Saddle(0.7, 1.0), (-1.0, 1.0), (-1.0, 1.0)),
    "torus": (analytic.Torus(), (-3.0, 3.0), (-3.1, 3.1)),
}


def parameter_points(name, n):
    """The surface `name` and n parameter points spread over its ranges (v shuffled)."""
    surface, u_range, v_range = SURFACES[name]
    v = np.random.default_rng(3).permutation(np.linspace(*v_range, n))
    return surface, np.column_stack((np.linspace(*u_range, n), v))


def finite_difference_shape_operator(surface, uv, h=1e-4):
    """3 x 3 derivative of the unit normal dN (per point) and the unit normal, from central
    differences of surface.point only, the normal taken as r_u x r_v (the parametrisation's
    orientation, which the mesh follows)."""
    def normal(q):
        ru = (surface.point(q + [h, 0]) - surface.point(q - [h, 0])) / (2 * h)
        rv = (surface.point(q + [0, h]) - surface.point(q - [0, h])) / (2 * h)
        n = np.cross(ru, rv)
        return n / np.linalg.norm(n, axis=1, keepdims=True), ru, rv
    n, ru, rv = normal(uv)
    nu = (normal(uv + [h, 0])[0] - normal(uv - [h, 0])[0]) / (2 * h)
    nv = (normal(uv + [0, h])[0] - normal(uv - [0, h])[0]) / (2 * h)
    Jr = np.stack((ru, rv), axis=2)                       # (n, 3, 2)
    Jn = np.stack((nu, nv), axis=2)
    return Jn @ np.linalg.pinv(Jr), n


@pytest.mark.parametrize("name", list(SURFACES))
def test_exact_curvature_matches_finite_differences(name):
    surface, uv = parameter_points(name, 25)
    k1, k2, d1, d2 = surface.principal_curvature_at(uv)
    dN, n = finite_difference_shape_operator(surface, uv)
    normal = surface.normal(uv)
    np.testing.assert_allclose(normal, n, atol=1e-8)                   # same orientation
    scale = np.abs(k2).max()
    for k, d in ((k1, d1), (k2, d2)):
        np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, rtol=1e-12)
        np.testing.assert_allclose(np.sum(d * normal, axis=1), 0.0, atol=1e-12)
        dN_d = np.einsum("nij,nj->ni", dN, d)
        np.testing.assert_allclose(dN_d, k[:, None] * d, atol=1e-5 * scale)
    assert np.all(k1 <= k2)
    np.testing.assert_allclose(np.cross(d1, d2), normal, atol=1e-12)  # (d1, d2, N) right-handed


def test_exact_curvature_known_values():
    uv = np.array([[0.3, 1.0], [1.2, -2.0]])
    k1, k2, _, _ = analytic.Sphere(2.0).principal_curvature_at(uv)
    np.testing.assert_allclose([k1, k2], 0.5)
    k1, k2, d1, d2 = analytic.Cylinder(1.5).principal_curvature_at(uv)
    np.testing.assert_allclose(k1, 0.0)
    np.testing.assert_allclose(k2, 1 / 1.5)
    np.testing.assert_allclose(d1, [[0, 0, 1]] * 2)
    k1, k2, d1, d2 = analytic.Saddle(a=0.5).principal_curvature_at(np.zeros((1, 2)))
    assert (k1[0], k2[0]) == pytest.approx((-2.0, 2.0))
    np.testing.assert_allclose(np.abs(d1), [[1, 0, 0]], atol=1e-15)
    # saddle anywhere: Gaussian K = -1 / (a^2 W^4), mean H = (x^2 - y^2) / (2 a^3 W^3)
    a, x, y = 0.7, np.linspace(-1, 1, 9), np.linspace(1, -0.5, 9)
    k1, k2, _, _ = analytic.Saddle(a=a).principal_curvature_at(np.column_stack((x, y)))
    W = np.sqrt(1 + (x * x + y * y) / a ** 2)
    np.testing.assert_allclose(k1 * k2, -1 / (a ** 2 * W ** 4), rtol=1e-12)
    np.testing.assert_allclose((k1 + k2) / 2, (x * x - y * y) / (2 * a ** 3 * W ** 3), atol=1e-12)
    # torus outer equator, inner equator, top: k1 = cos v / (R + r cos v), k2 = 1 / r
    R = np.sqrt(10.0)
    uv = np.array([[0.0, 0.0], [0.0, np.pi], [0.0, np.pi / 2]])
    k1, k2, d1, d2 = analytic.Torus().principal_curvature_at(uv)
    np.testing.assert_allclose(k1, [1 / (R + 1), -1 / (R - 1), 0.0], atol=1e-15)
    np.testing.assert_allclose(k2, 1.0)
    np.testing.assert_allclose(d1, [[0, 1, 0]] * 3, atol=1e-15)
    np.testing.assert_allclose(d2, [[0, 0, 1], [0, 0, -1], [-1, 0, 0]], atol=1e-15)


@pytest.mark.parametrize("name", list(SURFACES))
def test_closest_point_recovers_offset_points(name):
    """Points moved off the surface along the normal project back to where they came from
    (offsets well below every radius of curvature); curvature there is the same."""
    surface, uv = parameter_points(name, 40)
    p = surface.point(uv)
    offset = 0.05 * np.sin(np.arange(len(uv)))[:, None] * surface.normal(uv)
    np.testing.assert_allclose(surface.closest_point(p + offset), p, atol=1e-12)
    exact, projected = surface.principal_curvature_at(uv), surface.principal_curvature(p + offset)
    for a, b in zip(exact, projected):
        np.testing.assert_allclose(np.abs(b), np.abs(a), atol=1e-10)   # d up to sign


def test_closest_point_of_mesh_centroids():
    """The curvature tests' use: centroids of a torus mesh are close to the surface and
    project onto it."""
    V, F = analytic.torus(14600, stretch=4.0)
    surface = analytic.Torus()
    c = V[F].mean(axis=1)
    q = surface.closest_point(c)
    gap = np.linalg.norm(c - q, axis=1)
    assert gap.max() < 0.01
    distance_to_core = np.hypot(np.hypot(q[:, 0], q[:, 1]) - np.sqrt(10.0), q[:, 2])
    np.testing.assert_allclose(distance_to_core, 1.0, rtol=1e-13)


# ---- registry and errors ---------------------------------------------------------------

def test_registry_names_and_descriptions():
    assert samples.sample_names() == SHELLS + ANALYTIC
    descriptions = samples.sample_descriptions()
    assert list(descriptions) == SHELLS + ANALYTIC
    assert all(isinstance(d, str) and "\n" not in d and d for d in descriptions.values())


@pytest.mark.parametrize("name", SHELLS + ANALYTIC)
def test_registry_samples(name):
    V, F = samples.sample(name, faces=1000)
    assert V.shape[1] == 3 and F.shape[1] == 3 and F.max() < len(V)
    assert np.isfinite(V).all()


def test_analytic_surface_registry():
    torus = samples.analytic_surface("torus", R=3.0, r=0.5)
    assert (torus.R, torus.r) == (3.0, 0.5)
    with pytest.raises(ValueError, match="sphere, cylinder, saddle, torus"):
        samples.analytic_surface("dome")
    with pytest.raises(ValueError, match="valid parameters: R, r"):
        samples.analytic_surface("torus", stretch=4)


@pytest.mark.parametrize("call, message", [
    (lambda: samples.sample("cube"), "valid names: dome, square, rect, lshape, holes, anisotropic, "
                                     "sphere, cylinder, saddle, torus"),
    (lambda: samples.shell("torus"), "valid names: dome, square"),
    (lambda: samples.sample("dome", faces=50), "faces must be an integer from 200"),
    (lambda: samples.sample("torus", faces=1000.5), "faces must be an integer"),
    (lambda: samples.sample("dome", faces=True), "faces must be an integer"),
    (lambda: samples.sample("square", rise=-1.0), "rise must be a positive number"),
    (lambda: samples.sample("rect", rise=12000.0), "rise must be at most the plan's short span"),
    (lambda: samples.sample("rect", faces=200, width=100.0, rise=50.0), "the plan is too narrow"),
    (lambda: samples.sample("square", side=float("nan")), "side must be a positive number"),
    (lambda: samples.sample("holes", opening_diameter=4000.0), "opening_diameter must be at most"),
    (lambda: samples.sample("dome", radius=3.0), "valid parameters: faces, diameter, rise"),
    (lambda: samples.sample("torus", pattern="random"), "pattern must be one of offset"),
    (lambda: samples.sample("torus", jitter=0.5), r"jitter must be a number in \[0, 0.5\)"),
    (lambda: samples.sample("torus", R=1.0, r=2.0), "R > r"),
    (lambda: samples.sample("anisotropic", stress_ratio=0.0), "stress_ratio must be a positive"),
    (lambda: samples.bundled_sample_path("torus"), "bundled: anisotropic, dome, holes, lshape"),
])
def test_bad_input_raises_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# ---- bundled files ---------------------------------------------------------------------

def read_obj(path):
    """Plain OBJ reader (v and f lines), exact decimals."""
    V, F = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("v "):
            V.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            F.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    return np.array(V), np.array(F)


@pytest.mark.parametrize("name", ["dome", "square", "lshape", "holes", "anisotropic"])
def test_bundled_files_match_generator(name):
    """resources/samples/NAME.obj is what tools/make_bundled_samples.py writes now: the
    exact thrust network at 2000 faces (same vertices to round-off, same triangles)."""
    path = Path(samples.bundled_sample_path(name))
    # The checkout's file, or where pip installed the package, a copy of it.
    assert path.read_bytes() == (ROOT / "resources" / "samples" / f"{name}.obj").read_bytes()
    assert path.stat().st_size < 300_000
    V, F = read_obj(path)
    net = samples.shell(name, faces=2000)
    np.testing.assert_allclose(V, net.V, rtol=0, atol=1e-9)

    def canonical(T):  # each triangle rotated to start at its smallest index, rows sorted
        start = np.argmin(T, axis=1)[:, None]
        rotated = np.take_along_axis(T, (start + np.arange(3)) % 3, axis=1)
        return rotated[np.lexsort(rotated.T[::-1])]
    np.testing.assert_array_equal(canonical(F), canonical(net.F))
