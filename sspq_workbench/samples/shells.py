"""Self-supporting sample shells: exact thrust networks over plan triangulations.

Every shell is a ThrustNetwork (see thrust_network.py) in millimetres: plan centred at the
origin, supported at z = 0 along every boundary loop (the openings' too), highest vertex at
`rise`, triangles counter-clockwise seen from above (normals up), loads in newtons for the
areal weight in N/mm^2 (default 1 kN/m^2, a glazed gridshell's dead load). All shells but
the anisotropic one use the cotangent force densities of a Delaunay plan (isotropic
stress); `faces` is the approximate triangle count (within about 15%).
"""

import numpy as np

from ._params import check_faces, check_positive
from .plan_domains import Circle, PlanDomain, Polygon, rectangle, triangulate_plan
from .thrust_network import cotangent_weights, thrust_network

DEFAULT_RISE = 2500.0          # mm: a quarter of the 10 m span of every default shell
DEFAULT_AREAL_WEIGHT = 1e-3    # N/mm^2 = 1 kN/m^2


def _check(faces, rise, areal_weight, **lengths):
    """Raise ValueError for a bad face count, or a length, rise or weight that is not a
    positive number."""
    check_faces(faces)
    check_positive(**lengths, rise=rise, areal_weight=areal_weight)


def _shell(domain, faces, rise, areal_weight, stretch=(1.0, 1.0)):
    """ThrustNetwork whose force densities are the cotangent weights of a Delaunay
    triangulation of `domain`, the plan being that triangulation scaled by `stretch` along
    x and y (1, 1: constant isotropic stress); supported on every boundary loop.
    ValueError if the rise exceeds the plan's short span (the self-weight iteration is
    tested up to there) or if the plan is too narrow to have an interior vertex."""
    Y, F, n_boundary = triangulate_plan(domain, faces)
    span = np.ptp(Y * stretch, axis=0).min()
    if rise > span:
        raise ValueError(f"rise must be at most the plan's short span, {span:g} mm, got {rise!r}")
    if n_boundary == len(Y):
        raise ValueError(f"the plan is too narrow for {faces} faces: no vertex inside; "
                         "ask for more faces or a wider plan")
    edges, w = cotangent_weights(Y, F)
    supported = np.arange(len(Y)) < n_boundary
    return thrust_network(Y * stretch, F, edges, w, supported, rise, areal_weight)


def dome(faces=5000, diameter=10000.0, rise=DEFAULT_RISE, areal_weight=DEFAULT_AREAL_WEIGHT):
    """Dome on a circular plan of `diameter` mm, supported all round. Returns a ThrustNetwork."""
    _check(faces, rise, areal_weight, diameter=diameter)
    plan = PlanDomain(Circle((0.0, 0.0), diameter / 2.0))
    return _shell(plan, faces, rise, areal_weight)


def square(faces=5000, side=10000.0, rise=DEFAULT_RISE, areal_weight=DEFAULT_AREAL_WEIGHT):
    """Vault on a square plan `side` x `side` mm, supported on all four sides. Returns a
    ThrustNetwork."""
    _check(faces, rise, areal_weight, side=side)
    s = side / 2.0
    return _shell(PlanDomain(rectangle(-s, -s, s, s)), faces, rise, areal_weight)


def rect(faces=5000, length=20000.0, width=10000.0, rise=DEFAULT_RISE,
         areal_weight=DEFAULT_AREAL_WEIGHT):
    """Vault on a rectangular plan `length` (x) by `width` (y) mm, 2:1 by default,
    supported on all four sides. Returns a ThrustNetwork."""
    _check(faces, rise, areal_weight, length=length, width=width)
    a, b = length / 2.0, width / 2.0
    return _shell(PlanDomain(rectangle(-a, -b, a, b)), faces, rise, areal_weight)


def lshape(faces=5000, side=10000.0, rise=DEFAULT_RISE, areal_weight=DEFAULT_AREAL_WEIGHT):
    """Vault on an L-shaped plan: the square `side` x `side` mm without its quadrant
    x > 0, y > 0 (a re-entrant corner at the origin), supported all round. Returns a
    ThrustNetwork."""
    _check(faces, rise, areal_weight, side=side)
    s = side / 2.0
    corners = np.array([[-s, -s], [s, -s], [s, 0.0], [0.0, 0.0], [0.0, s], [-s, s]])
    return _shell(PlanDomain(Polygon(corners)), faces, rise, areal_weight)


def holes(faces=5000, side=10000.0, opening_diameter=2500.0, rise=DEFAULT_RISE,
          areal_weight=DEFAULT_AREAL_WEIGHT):
    """Vault on a square plan `side` x `side` mm with two circular openings of
    `opening_diameter` mm centred at (-0.22, -0.15) and (0.22, 0.15) times `side`; supported
    on the outer boundary and on both openings (three boundary loops). Returns a
    ThrustNetwork."""
    _check(faces, rise, areal_weight, side=side, opening_diameter=opening_diameter)
    if opening_diameter > 0.3 * side:
        raise ValueError(f"opening_diameter must be at most 0.3 * side = {0.3 * side}, "
                         f"got {opening_diameter!r}")
    s, r = side / 2.0, opening_diameter / 2.0
    openings = (Circle((-0.22 * side, -0.15 * side), r), Circle((0.22 * side, 0.15 * side), r))
    plan = PlanDomain(rectangle(-s, -s, s, s), openings)
    return _shell(plan, faces, rise, areal_weight)


def anisotropic(faces=5000, side=10000.0, stress_ratio=3.0, rise=DEFAULT_RISE,
                areal_weight=DEFAULT_AREAL_WEIGHT):
    """Vault on a square plan `side` x `side` mm under the anisotropic constant stress of
    the Airy potential phi = (A x^2 + B y^2) / 2, A / B = `stress_ratio` (B = 1).

    The stress tensor is the cofactor of Hess(phi), sigma = diag(B, A); the force densities
    are the off-diagonal P1 stiffness entries of -div(sigma grad z). In y = sigma^(-1/2) x
    they are sqrt(A B) times the cotangent weights (a constant factor, absorbed by the
    scaling to the rise), >= 0 on a Delaunay triangulation in y: so the plan is
    triangulated (well shaped) in y and mapped back, which stretches the triangles by
    sqrt(A / B) along the plan's y axis. With A > B the load goes mainly to arches along y
    (B z_xx + A z_yy = -p): a barrel-like vault spanning in y, its ridge along x.
    Returns a ThrustNetwork."""
    _check(faces, rise, areal_weight, side=side, stress_ratio=stress_ratio)
    A, B = float(stress_ratio), 1.0
    stretch = np.sqrt(np.array([B, A]))
    s = side / 2.0
    plan = PlanDomain(rectangle(*(-s / stretch), *(s / stretch)))  # in y = sigma^(-1/2) x
    return _shell(plan, faces, rise, areal_weight, stretch)
