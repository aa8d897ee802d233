"""A corpus of realistic shells: coarse exact thrust networks in metres (issue 13).

Unlike the six sample shells (fine, in mm, supported on every boundary loop), these are
what users bring: 500 to 5000 triangles, in metres, spans of 10 to 60 m, supported on part
of the boundary or at four points, with free edges, an oculus, many openings, a four-lobed
and a long thin plan, and a quad form diagram exported as triangles. Each is an exact
thrust network under its self-weight (1 kN/m^2 by default): sum_j w_ij (v_j - v_i) = -P_i e_z
at every unsupported vertex, to round-off.

    from sspq_workbench import samples
    samples.corpus_names()                     # ['cross_vault', 'canopy', ...]
    shell = samples.corpus_shell("cross_vault")
    shell.V, shell.F, shell.supported          # metres; supported: (n,) bool
    sspq.check_self_supporting(shell.V, shell.F, supports=shell.supported, length_unit="m")

How they are built (samples.thrust_network): a plan mesh with force densities w >= 0 that
have linear precision at interior vertices (the cotangent weights of a Delaunay plan, or a
regular quad grid's constant densities), plus force densities on the free boundary edges
that make them arches in plan (an edge of span L with plan sag s L under the membrane's unit
stress carries T = L / (8 s); the ring of an opening of radius r carries T = r, so it
hardly moves); horizontal_equilibrium moves the unsupported vertices until they balance,
thrust_network finds the heights. Supported vertices stay at z = 0.
"""

from dataclasses import dataclass

import numpy as np

from .plan_domains import Circle, PlanDomain, PolarLoop, Polygon, plan_spacing, rectangle, \
    triangulate_plan
from .thrust_network import (ThrustNetwork, cotangent_weights, horizontal_equilibrium,
                             thrust_network)

AREAL_WEIGHT = 1000.0   # N/m^2 = 1 kN/m^2, a glazed gridshell's dead load


@dataclass(frozen=True)
class CorpusShell(ThrustNetwork):
    """One shell of the corpus: a ThrustNetwork in metres (V m, w N/m, loads N; w is zero on
    the diagonals of a triangulated quad form diagram; supported: the vertices held at
    z = 0) and what it states: name, description, supports (in words), span (m, the larger
    plan extent), openings (holes: boundary loops less one), areal_weight (N/m^2)."""
    name: str
    description: str
    supports: str
    span: float
    openings: int
    areal_weight: float

    @property
    def boundary_loops(self):
        """Number of boundary loops: the outer one and one per opening."""
        return 1 + self.openings


def _free_edge_densities(XY, edges, w, on_boundary_edge, supported, arch_force):
    """w plus arch_force(midpoint) / length on every boundary edge with an unsupported
    end: the free edges become arches (or rings) in plan."""
    w = w.copy()
    free_edge = on_boundary_edge & ~(supported[edges[:, 0]] & supported[edges[:, 1]])
    a, b = XY[edges[free_edge, 0]], XY[edges[free_edge, 1]]
    w[free_edge] += arch_force(0.5 * (a + b)) / np.linalg.norm(b - a, axis=1)
    return w


def _boundary_edges(edges, F):
    """(k,) bool: the edges that only one triangle of F has."""
    sides = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    key = sides[:, 0].astype(np.int64) * (F.max() + 1) + sides[:, 1]
    counts = dict(zip(*np.unique(key, return_counts=True)))
    edge_key = edges[:, 0].astype(np.int64) * (F.max() + 1) + edges[:, 1]
    return np.array([counts[k] == 1 for k in edge_key])


def _network(XY, F, edges, w, supported, rise, arch_force=None):
    """The ThrustNetwork over the plan (XY, F) with force densities w, free boundary edges
    turned into arches by arch_force (see _free_edge_densities) and the plan brought into
    horizontal equilibrium; RuntimeError if that folds a triangle (a construction error)."""
    if arch_force is not None:
        w = _free_edge_densities(XY, edges, w, _boundary_edges(edges, F), supported,
                                 arch_force)
    if not supported.all():
        XY = horizontal_equilibrium(XY, edges, w, supported)
    a, b, c = XY[F[:, 0]], XY[F[:, 1]], XY[F[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    if area.min() <= 0:
        raise RuntimeError(f"the plan in equilibrium folds {int((area <= 0).sum())} triangles")
    return thrust_network(XY, F, edges, w, supported, rise, AREAL_WEIGHT)


def _delaunay_shell(domain, faces, rise, supported_of, arch_force=None):
    """ThrustNetwork over a Delaunay plan of `domain` with cotangent force densities;
    supported_of(points (b, 2), loop (b,) int: 0 outer, k the k-th opening) -> (b,) bool
    says which boundary samples are supported."""
    XY, F, n_boundary = triangulate_plan(domain, faces)
    h = plan_spacing(domain, faces)
    sizes = [len(loop.sample(h)) for loop in (domain.outer, *domain.openings)]
    loop = np.repeat(np.arange(len(sizes)), sizes)
    supported = np.zeros(len(XY), dtype=bool)
    supported[:n_boundary] = supported_of(XY[:n_boundary], loop)
    edges, w = cotangent_weights(XY, F)
    return _network(XY, F, edges, np.maximum(w, 0.0), supported, rise, arch_force)


def _grid(nx, ny, x0, y0, x1, y1):
    """Vertices (ny + 1) * (nx + 1) of a regular grid over [x0, x1] x [y0, y1] (row-major,
    x fastest) and the corner indices (a, b, c, d) of each cell, counter-clockwise."""
    X, Y = np.meshgrid(np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1))
    XY = np.column_stack((X.ravel(), Y.ravel()))
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    a = (j * (nx + 1) + i).ravel()
    return XY, (a, a + 1, a + nx + 2, a + nx + 1), i.ravel(), j.ravel()


def _grid_edges(nx, ny, qx, qy):
    """The grid's edges along x (force density qx) and along y (qy): (edges, w)."""
    idx = np.arange((ny + 1) * (nx + 1)).reshape(ny + 1, nx + 1)
    along_x = np.column_stack((idx[:, :-1].ravel(), idx[:, 1:].ravel()))
    along_y = np.column_stack((idx[:-1, :].ravel(), idx[1:, :].ravel()))
    return (np.concatenate((along_x, along_y)),
            np.concatenate((np.full(len(along_x), qx), np.full(len(along_y), qy))))


def _split_quads(cells, diagonal_ac):
    """Triangles of quads (a, b, c, d) split along a-c where diagonal_ac, else along b-d;
    and the diagonals (k, 2), i < j."""
    a, b, c, d = cells
    F = np.where(diagonal_ac[:, None, None],
                 np.stack((np.column_stack((a, b, c)), np.column_stack((a, c, d))), axis=1),
                 np.stack((np.column_stack((a, b, d)), np.column_stack((b, c, d))), axis=1))
    diagonals = np.where(diagonal_ac[:, None], np.column_stack((a, c)), np.column_stack((b, d)))
    return F.reshape(-1, 3).astype(np.int32), np.sort(diagonals, axis=1)


def _finish(name, supports, network, openings):
    """The CorpusShell of the network built by BUILDERS[name], described by its docstring."""
    description = " ".join(BUILDERS[name].__doc__.split())
    return CorpusShell(**vars(network), name=name, description=description, supports=supports,
                       span=float(np.ptp(network.V[:, :2], axis=0).max()), openings=openings,
                       areal_weight=AREAL_WEIGHT)


def _all(points, loop):
    return np.ones(len(points), dtype=bool)


def cross_vault():
    """Cross vault on a 12 m square, rise 4 m, supported at its four corners only: a 24
    x 24 quad form diagram split along the two groins (the plan's diagonals, ribs of 16x
    the grid's force density), the four sides free edge arches (plan sag 8% of the
    side)."""
    n, side = 24, 12.0
    XY, cells, i, j = _grid(n, n, -side / 2, -side / 2, side / 2, side / 2)
    F, diagonals = _split_quads(cells, (i < n // 2) == (j < n // 2))
    edges, w = _grid_edges(n, n, 1.0, 1.0)
    on_diagonal = np.isclose(np.abs(XY[:, 0]), np.abs(XY[:, 1]))
    on_groin = on_diagonal[diagonals].all(axis=1)
    edges = np.concatenate((edges, diagonals))
    w = np.concatenate((w, np.where(on_groin, 16.0, 0.0)))
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    corners = np.isclose(np.abs(XY), side / 2).all(axis=1)
    network = _network(XY, F, edges[order].astype(np.int32), w[order], corners, 4.0,
                       arch_force=lambda p: np.full(len(p), side / (8 * 0.08)))
    return _finish("cross_vault", "the four corners only (four vertices)", network, 0)


def canopy():
    """Canopy on a 24 m x 16 m rectangle, rise 5 m, supported on three sides; the long
    side y = 8 m is a free edge arch (plan sag 6%)."""
    plan = PlanDomain(rectangle(-12.0, -8.0, 12.0, 8.0))
    def supported_of(p, loop):
        return (p[:, 1] < 8.0 - 1e-9) | (np.abs(p[:, 0]) > 12.0 - 1e-9)
    network = _delaunay_shell(plan, 1900, 5.0, supported_of,
                              arch_force=lambda p: np.full(len(p), 24.0 / (8 * 0.06)))
    return _finish("canopy", "three sides; the long side y = +8 m is free", network, 0)


def _opening_rings(openings):
    """arch_force for circular openings: each ring carries T = r, the membrane's unit
    stress times the radius, at the nearest opening."""
    centres = np.array([o.center for o in openings])
    radii = np.array([o.radius for o in openings])

    def force(p):
        return radii[np.argmin(np.linalg.norm(p[:, None] - centres[None], axis=2), axis=1)]
    return force


def _vault_with_openings(name, half_side, centres, radius, faces, rise):
    """Vault on the square [-half_side, half_side]^2 with free round openings of `radius` at
    `centres`, supported on the outer boundary."""
    openings = tuple(Circle(c, radius) for c in centres)
    plan = PlanDomain(rectangle(-half_side, -half_side, half_side, half_side), openings)
    network = _delaunay_shell(plan, faces, rise, lambda p, loop: loop == 0,
                              arch_force=_opening_rings(openings))
    return _finish(name, "the outer boundary; the openings are free (compression rings)",
                   network, len(openings))


def perforated():
    """Vault on a 36 m square, rise 7 m, with 24 free round openings (radius 1.3 m, a 5 x 5
    grid at 6 m pitch without the centre), supported on the outer boundary."""
    centres = [(6.0 * a, 6.0 * b) for b in range(-2, 3) for a in range(-2, 3) if (a, b) != (0, 0)]
    return _vault_with_openings("perforated", 18.0, centres, 1.3, 4300, 7.0)


def lattice_holes():
    """Vault on a 20 m square, rise 4 m, with 36 free round openings (radius 1 m at 2.9 m
    pitch: webs of about two triangles between them), supported on the outer boundary."""
    centres = [(2.9 * (a - 2.5), 2.9 * (b - 2.5)) for b in range(6) for a in range(6)]
    return _vault_with_openings("lattice_holes", 10.0, centres, 1.0, 3000, 4.0)


def four_lobed():
    """Vault on a four-lobed plan r(t) = 8.5 m (1 + 0.35 cos 4t) (23 m across the lobes,
    deep waists), rise 5 m, supported all round."""
    plan = PlanDomain(PolarLoop((0.0, 0.0), lambda t: 8.5 * (1.0 + 0.35 * np.cos(4.0 * t))))
    network = _delaunay_shell(plan, 2300, 5.0, _all)
    return _finish("four_lobed", "all round", network, 0)


def long_thin():
    """Vault on a long thin plan, the superellipse |x / 25|^4 + |y / 5|^4 = 1 (50 m x 10 m,
    5:1, rounded corners), rise 3 m, supported all round."""
    def radius(t):
        return (np.abs(np.cos(t) / 25.0) ** 4 + np.abs(np.sin(t) / 5.0) ** 4) ** -0.25
    network = _delaunay_shell(PlanDomain(PolarLoop((0.0, 0.0), radius)), 2000, 3.0, _all)
    return _finish("long_thin", "all round", network, 0)


def quad_grid():
    """Vault from a quad form diagram as form finders export it: a 40 x 28 grid over a 20 m x
    14 m rectangle, force densities 1 along x and 2.5 along y, every quad split by the same
    diagonal (which carries no force); rise 4 m, supported all round."""
    nx, ny = 40, 28
    XY, cells, _, _ = _grid(nx, ny, -10.0, -7.0, 10.0, 7.0)
    F, diagonals = _split_quads(cells, np.ones(len(cells[0]), dtype=bool))
    edges, w = _grid_edges(nx, ny, 1.0, 2.5)
    edges = np.concatenate((edges, diagonals))
    w = np.concatenate((w, np.zeros(len(diagonals))))
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    boundary = np.isclose(np.abs(XY[:, 0]), 10.0) | np.isclose(np.abs(XY[:, 1]), 7.0)
    network = _network(XY, F, edges[order].astype(np.int32), w[order], boundary, 4.0)
    return _finish("quad_grid", "all round", network, 0)


def oculus():
    """Dome on a 40 m circle, rise 10 m, with an 8 m oculus, a free compression ring;
    supported on the outer circle."""
    openings = (Circle((0.0, 0.0), 4.0),)
    plan = PlanDomain(Circle((0.0, 0.0), 20.0), openings)
    network = _delaunay_shell(plan, 3000, 10.0, lambda p, loop: loop == 0,
                              arch_force=_opening_rings(openings))
    return _finish("oculus", "the outer circle; the oculus is free (compression ring)",
                   network, 1)


def tripod():
    """Small shell on a regular hexagon of 10 m across the corners, rise 2.5 m, supported on three
    alternate sides; the other three are free edge arches (plan sag 10%)."""
    t = np.pi / 3.0 * np.arange(6)
    plan = PlanDomain(Polygon(5.0 * np.column_stack((np.cos(t), np.sin(t)))))

    def supported_of(p, loop):
        angle = np.mod(np.arctan2(p[:, 1], p[:, 0]), 2.0 * np.pi)
        side = np.floor(angle / (np.pi / 3.0) + 1e-9).astype(int) % 6
        corner = np.isclose(np.hypot(p[:, 0], p[:, 1]), 5.0)
        return (side % 2 == 0) | corner
    network = _delaunay_shell(plan, 700, 2.5, supported_of,
                              arch_force=lambda p: np.full(len(p), 5.0 / (8 * 0.10)))
    return _finish("tripod", "three alternate sides; the other three are free", network, 0)


def hangar():
    """Long-span vault on a 60 m x 30 m rectangle, rise 10 m, supported on the two long sides; both
    30 m ends are free edge arches (plan sag 5%)."""
    plan = PlanDomain(rectangle(-30.0, -15.0, 30.0, 15.0))
    network = _delaunay_shell(plan, 4300, 10.0,
                              lambda p, loop: np.abs(p[:, 1]) > 15.0 - 1e-9,
                              arch_force=lambda p: np.full(len(p), 30.0 / (8 * 0.05)))
    return _finish("hangar", "the two long sides; both ends are free", network, 0)


BUILDERS = {
    "cross_vault": cross_vault, "canopy": canopy, "perforated": perforated,
    "lattice_holes": lattice_holes, "four_lobed": four_lobed, "long_thin": long_thin,
    "quad_grid": quad_grid, "oculus": oculus, "tripod": tripod, "hangar": hangar,
}
