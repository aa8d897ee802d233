"""Analytic test surfaces with exact principal curvatures, and their meshes.

Surfaces: Sphere, Cylinder (open, axis z), Saddle (the hyperbolic paraboloid
z = (x^2 - y^2) / (2 a) over a square, open) and Torus (the paper's Fig. 8,
((R + r cos v) cos u, (R + r cos v) sin u, r sin v)). Lengths are in the caller's units,
curvatures in 1 / those units.

Conventions (fixed project-wide):
- Normals: outward for the sphere and torus, away from the axis for the cylinder, up (+z)
  for the saddle; mesh triangles are counter-clockwise seen from that side.
- Curvature sign: the principal curvatures are the eigenvalues of the derivative of the unit
  normal, dN(d) = k d, so diverging normals give k > 0 (a sphere of radius R: +1/R).
  k1 <= k2 (algebraic order); d1, d2 are unit 3D vectors with (d1, d2, N) right-handed.

Every surface has `point(uv)`, `normal(uv)`, `parameters(points)` (parameters of the closest
surface point), `closest_point(points)`, `principal_curvature_at(uv)` and
`principal_curvature(points)` (at the closest surface points, e.g. of face centroids); uv
and points are (n, 2) and (n, 3) arrays. The mesh functions `sphere`, `cylinder`, `saddle`
and `torus` return (V (n, 3) float64, F (m, 3) int32).
"""

import numpy as np

from ._params import check_faces, check_positive
from .plan_domains import PlanDomain, rectangle, triangulate_plan

PATTERNS = ("offset", "consistent", "alternating")
MAX_JITTER = 0.5         # grid jitter, fraction of a cell
MIN_AREA_FRACTION = 0.25  # no jittered grid triangle gets smaller than this part of its cell half
JITTER_SEED = 7
NEWTON_ITERATIONS = 50    # closest points on the saddle; a handful suffice near the surface


def _unit(x):
    """Rows of x scaled to unit length."""
    return x / np.linalg.norm(x, axis=1, keepdims=True)


class AnalyticSurface:
    """Base class: closest points and curvature at points, from the parametrisation."""

    def closest_point(self, points):
        """(n, 3) closest surface points of (n, 3) points."""
        return self.point(self.parameters(points))

    def principal_curvature(self, points):
        """(k1, k2, d1, d2) at the closest surface points of (n, 3) points: k (n,), d (n, 3);
        see the module docstring for the conventions."""
        return self.principal_curvature_at(self.parameters(points))


class Sphere(AnalyticSurface):
    """Sphere of `radius` centred at the origin; uv = (polar angle theta, azimuth phi)."""

    def __init__(self, radius=1.0):
        check_positive(radius=radius)
        self.radius = float(radius)

    def point(self, uv):
        """(n, 3) points at parameters (theta, phi)."""
        return self.radius * self.normal(uv)

    def normal(self, uv):
        """(n, 3) outward unit normals."""
        t, p = uv[:, 0], uv[:, 1]
        return np.column_stack((np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)))

    def parameters(self, points):
        """(n, 2) (theta, phi) of the closest points (central projection)."""
        n = _unit(points)
        theta = np.arccos(np.clip(n[:, 2], -1.0, 1.0))
        return np.column_stack((theta, np.arctan2(n[:, 1], n[:, 0])))

    def principal_curvature_at(self, uv):
        """k1 = k2 = 1 / radius; every direction is principal (umbilic): d1 along the
        parallel (east), d2 = N x d1."""
        n = self.normal(uv)
        p = uv[:, 1]
        d1 = np.column_stack((-np.sin(p), np.cos(p), np.zeros(len(p))))
        k = np.full(len(uv), 1.0 / self.radius)
        return k, k.copy(), d1, np.cross(n, d1)


class Cylinder(AnalyticSurface):
    """Open cylinder of `radius` around the z axis, z in [-length/2, length/2];
    uv = (angle theta, z)."""

    def __init__(self, radius=1.0, length=4.0):
        check_positive(radius=radius, length=length)
        self.radius, self.length = float(radius), float(length)

    def point(self, uv):
        """(n, 3) points at parameters (theta, z)."""
        t = uv[:, 0]
        return np.column_stack((self.radius * np.cos(t), self.radius * np.sin(t), uv[:, 1]))

    def normal(self, uv):
        """(n, 3) unit normals pointing away from the axis."""
        t = uv[:, 0]
        return np.column_stack((np.cos(t), np.sin(t), np.zeros(len(t))))

    def parameters(self, points):
        """(n, 2) (theta, z) of the closest points (z clamped to the cylinder's ends)."""
        h = self.length / 2.0
        theta = np.arctan2(points[:, 1], points[:, 0])
        return np.column_stack((theta, np.clip(points[:, 2], -h, h)))

    def principal_curvature_at(self, uv):
        """k1 = 0 along the axis, d1 = e_z; k2 = 1 / radius around it, d2 = N x e_z."""
        n = self.normal(uv)
        d1 = np.tile([0.0, 0.0, 1.0], (len(uv), 1))
        return np.zeros(len(uv)), np.full(len(uv), 1.0 / self.radius), d1, np.cross(n, d1)


class Saddle(AnalyticSurface):
    """Hyperbolic paraboloid z = (x^2 - y^2) / (2 a) over [-half_width, half_width]^2;
    uv = (x, y). At the origin k1 = -1/a along x and k2 = +1/a along y (upward normals)."""

    def __init__(self, a=1.0, half_width=1.0):
        check_positive(a=a, half_width=half_width)
        self.a, self.half_width = float(a), float(half_width)

    def point(self, uv):
        """(n, 3) points at parameters (x, y)."""
        x, y = uv[:, 0], uv[:, 1]
        return np.column_stack((x, y, (x * x - y * y) / (2.0 * self.a)))

    def normal(self, uv):
        """(n, 3) upward unit normals (-f_x, -f_y, 1) / W."""
        return _unit(np.column_stack((-uv[:, 0] / self.a, uv[:, 1] / self.a, np.ones(len(uv)))))

    def parameters(self, points):
        """(n, 2) (x, y) of the closest points on the unbounded graph: Newton's method on
        |(x, y, f(x, y)) - p|^2 / 2 from (p_x, p_y), to round-off (points near the
        surface converge in a few steps)."""
        a = self.a
        px, py, pz = points.T
        x, y = px.copy(), py.copy()
        for _ in range(NEWTON_ITERATIONS):
            f, fx, fy = (x * x - y * y) / (2.0 * a), x / a, -y / a
            gap = f - pz
            gx, gy = x - px + gap * fx, y - py + gap * fy
            hxx, hyy, hxy = 1.0 + fx * fx + gap / a, 1.0 + fy * fy - gap / a, fx * fy
            det = hxx * hyy - hxy * hxy
            dx, dy = (hyy * gx - hxy * gy) / det, (hxx * gy - hxy * gx) / det
            x, y = x - dx, y - dy
            if max(np.abs(dx).max(), np.abs(dy).max()) <= 1e-15 * (a + self.half_width):
                break
        return np.column_stack((x, y))

    def principal_curvature_at(self, uv):
        """Eigen-decomposition of the shape operator in the orthonormal frame
        (t1 = r_x / |r_x|, t2 = N x t1). The second fundamental form of the graph with
        upward N is II(X, Y) = X_xy^T Hess(f) Y_xy / W, W = sqrt(1 + f_x^2 + f_y^2), and
        dN = -II (dN(d) = k d), with Hess(f) = diag(1, -1) / a. In closed form:
        W^2 = 1 + (x^2 + y^2) / a^2, K = k1 k2 = -1 / (a^2 W^4),
        H = (k1 + k2) / 2 = (x^2 - y^2) / (2 a^3 W^3), k = H -+ sqrt(H^2 - K)."""
        x, y = uv[:, 0], uv[:, 1]
        n = self.normal(uv)
        t1 = _unit(np.column_stack((np.ones(len(x)), np.zeros(len(x)), x / self.a)))
        t2 = np.cross(n, t1)
        w = np.sqrt(1.0 + (x * x + y * y) / self.a ** 2)

        def dn(s, t):  # -II(s, t)
            return -(s[:, 0] * t[:, 0] - s[:, 1] * t[:, 1]) / (self.a * w)

        p, q, s = dn(t1, t1), dn(t1, t2), dn(t2, t2)
        mean, radius = 0.5 * (p + s), np.hypot(0.5 * (p - s), q)
        angle = 0.5 * np.arctan2(2.0 * q, p - s)  # direction of the larger eigenvalue
        d2 = np.cos(angle)[:, None] * t1 + np.sin(angle)[:, None] * t2
        return mean - radius, mean + radius, np.cross(d2, n), d2


class Torus(AnalyticSurface):
    """Torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), R > r, around the z axis;
    uv = (u, v). Defaults R = sqrt(10), r = 1 (paper Sec. 4.1)."""

    def __init__(self, R=np.sqrt(10.0), r=1.0):
        check_positive(R=R, r=r)
        if not R > r:
            raise ValueError(f"the torus needs R > r, got R={R!r}, r={r!r}")
        self.R, self.r = float(R), float(r)

    def point(self, uv):
        """(n, 3) points at parameters (u, v)."""
        u, v = uv[:, 0], uv[:, 1]
        rho = self.R + self.r * np.cos(v)
        return np.column_stack((rho * np.cos(u), rho * np.sin(u), self.r * np.sin(v)))

    def normal(self, uv):
        """(n, 3) outward unit normals (cos v cos u, cos v sin u, sin v)."""
        u, v = uv[:, 0], uv[:, 1]
        return np.column_stack((np.cos(v) * np.cos(u), np.cos(v) * np.sin(u), np.sin(v)))

    def parameters(self, points):
        """(n, 2) (u, v) of the closest points (exact: through the core circle)."""
        rho = np.hypot(points[:, 0], points[:, 1])
        return np.column_stack((np.arctan2(points[:, 1], points[:, 0]),
                                np.arctan2(points[:, 2], rho - self.R)))

    def principal_curvature_at(self, uv):
        """k1 = cos v / (R + r cos v), d1 = (-sin u, cos u, 0); k2 = 1 / r,
        d2 = (-sin v cos u, -sin v sin u, cos v) = N x d1."""
        u, v = uv[:, 0], uv[:, 1]
        d1 = np.column_stack((-np.sin(u), np.cos(u), np.zeros(len(u))))
        d2 = np.column_stack((-np.sin(v) * np.cos(u), -np.sin(v) * np.sin(u), np.cos(v)))
        return np.cos(v) / (self.R + self.r * np.cos(v)), np.full(len(u), 1.0 / self.r), d1, d2


def triangle_anisotropy(V, F):
    """Anisotropy tau = P H / (2 sqrt(3) A) per face (paper Sec. 4.1): P half-perimeter,
    H longest edge, A area; (m,) float64, 1 for an equilateral triangle, larger otherwise."""
    P = V[F]
    lengths = np.linalg.norm(P[:, [1, 2, 0]] - P, axis=2)
    area = 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1)
    return 0.5 * lengths.sum(axis=1) * lengths.max(axis=1) / (2.0 * np.sqrt(3.0) * area)


def _grid(nu, nv, closed_v, pattern, jitter, seed):
    """Triangulated (u, v) grid, periodic in u (nu cells) and, if closed_v, in v (nv cells).

    Returns (uv (k, 2) float64 in cell units, F (m, 3) int32 counter-clockwise in (u, v)),
    2 nu nv triangles. pattern: 'offset' (every other row shifted by half a cell, isosceles
    triangles), 'consistent' (every cell split along the same diagonal) or 'alternating'
    (diagonals in a checkerboard). Vertices move by up to `jitter` cells in u and v,
    uniformly (seeded), boundary rows of an open v only along u; the displacement of the
    corners of any triangle squeezed below MIN_AREA_FRACTION of its area is halved until
    none is, so no triangle flips.
    """
    rows = nv if closed_v else nv + 1
    J, I = np.meshgrid(np.arange(rows), np.arange(nu), indexing="ij")
    shift_u = 0.5 * (J % 2) if pattern == "offset" else 0.0
    uv = np.column_stack(((I + shift_u).ravel(), J.ravel())).astype(np.float64)

    J, I = np.meshgrid(np.arange(nv), np.arange(nu), indexing="ij")
    I, J = I.ravel(), J.ravel()
    a, b = J * nu + I, J * nu + (I + 1) % nu
    c, d = ((J + 1) % rows) * nu + I, ((J + 1) % rows) * nu + (I + 1) % nu
    if pattern == "offset":
        main_diagonal = J % 2 == 1       # shifted row below: split a-d, else b-c
    elif pattern == "consistent":
        main_diagonal = np.ones(len(I), dtype=bool)
    else:
        main_diagonal = (I + J) % 2 == 0
    split = main_diagonal[:, None]
    first = np.where(split, np.column_stack((a, d, c)), np.column_stack((a, b, c)))
    second = np.where(split, np.column_stack((a, b, d)), np.column_stack((b, d, c)))
    F = np.concatenate((first, second)).astype(np.int32)

    if jitter:
        shift = np.random.default_rng(seed).uniform(-jitter, jitter, uv.shape)
        if not closed_v:
            shift[(uv[:, 1] == 0) | (uv[:, 1] == nv), 1] = 0.0
        periodic = [0, 1] if closed_v else [0]
        period = np.array([nu, nv])[periodic]
        while True:
            p = uv + shift
            e1, e2 = p[F[:, 1]] - p[F[:, 0]], p[F[:, 2]] - p[F[:, 0]]
            for e in (e1, e2):  # differences across the periodic seams
                e[:, periodic] -= period * np.round(e[:, periodic] / period)
            squeezed = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) < MIN_AREA_FRACTION * 0.5
            if not squeezed.any():
                break
            shift[np.unique(F[squeezed])] *= 0.5
        uv += shift
    return uv, F


def _check_grid(faces, pattern, jitter):
    """Raise ValueError for a bad face count, pattern or jitter."""
    check_faces(faces)
    if pattern not in PATTERNS:
        raise ValueError(f"pattern must be one of {', '.join(PATTERNS)}, got {pattern!r}")
    if not (isinstance(jitter, (int, float)) and 0.0 <= jitter < MAX_JITTER):
        raise ValueError(f"jitter must be a number in [0, {MAX_JITTER}), got {jitter!r}")


def _even(x):
    """x rounded to the nearest even integer, at least 2."""
    return max(2, 2 * int(round(x / 2.0)))


def sphere(faces=5000, radius=1.0):
    """Geodesic sphere: each face of an icosahedron split into n^2 triangles,
    n = round(sqrt(faces / 20)), projected onto the sphere of `radius` at the origin;
    20 n^2 faces, outward. Returns (V, F)."""
    check_faces(faces)
    surface = Sphere(radius)
    n = max(1, int(round(np.sqrt(faces / 20.0))))
    t = (1.0 + np.sqrt(5.0)) / 2.0
    X = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]])
    T = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                  [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                  [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                  [8, 6, 7], [9, 8, 1]])
    # Barycentric grid (i toward the 2nd corner, j toward the 3rd) on every face.
    i, j = (k.ravel() for k in np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij"))
    keep = i + j <= n
    i, j = i[keep], j[keep]
    index = -np.ones((n + 2, n + 2), dtype=np.int64)
    index[i, j] = np.arange(len(i))
    up, down = i + j <= n - 1, i + j <= n - 2
    local = np.concatenate((
        np.column_stack((index[i[up], j[up]], index[i[up] + 1, j[up]], index[i[up], j[up] + 1])),
        np.column_stack((index[i[down] + 1, j[down]], index[i[down] + 1, j[down] + 1],
                         index[i[down], j[down] + 1]))))
    A, B, C = (X[T[:, k]][:, None, :] for k in range(3))
    # Points shared by two faces get one or two non-zero terms, summed commutatively:
    # bit-identical on both faces, so np.unique merges them exactly.
    P = ((n - i - j)[None, :, None] * A + i[None, :, None] * B + j[None, :, None] * C) / n
    V, inverse = np.unique(P.reshape(-1, 3), axis=0, return_inverse=True)
    per_face = local[None, :, :] + len(i) * np.arange(len(T))[:, None, None]
    F = inverse.ravel()[per_face.reshape(-1, 3)]
    return surface.radius * _unit(V), F.astype(np.int32)


def cylinder(faces=5000, radius=1.0, length=4.0, pattern="offset", jitter=0.0):
    """Open cylinder (Cylinder(radius, length)) as a (theta, z) grid of nearly square cells,
    2 n_theta n_z faces; `pattern` and `jitter` as for the torus. Returns (V, F)."""
    _check_grid(faces, pattern, jitter)
    surface = Cylinder(radius, length)
    nz = max(1, int(round(np.sqrt(faces * length / (4.0 * np.pi * radius)))))
    ntheta = int(round(faces / (2.0 * nz)))
    if pattern == "alternating":
        ntheta = _even(ntheta)
    uv, F = _grid(ntheta, nz, False, pattern, jitter, JITTER_SEED)
    uv = uv * [2.0 * np.pi / ntheta, length / nz] - [0.0, length / 2.0]
    return surface.point(uv), F


def saddle(faces=5000, a=1.0, half_width=1.0):
    """Saddle (Saddle(a, half_width)) over a Delaunay triangulation of its square plan
    (the shells' plan mesher: jittered hexagonal lattice, well shaped), lifted to
    z = (x^2 - y^2) / (2 a). Returns (V, F), normals up."""
    check_faces(faces)
    surface = Saddle(a, half_width)
    h = surface.half_width
    XY, F, _ = triangulate_plan(PlanDomain(rectangle(-h, -h, h, h)), faces)
    return surface.point(XY), F


def torus(faces=5000, R=np.sqrt(10.0), r=1.0, stretch=1.0, jitter=0.0, pattern="offset"):
    """Torus (Torus(R, r)) as a (u, v) grid of nu x nv cells, 2 nu nv faces, outward.

    stretch: cell length along u (at distance R from the axis, 2 pi R / nu) over the cell
    length along v (2 pi r / nv); 1 gives square cells, 4 cells four times longer along
    the d1 (u) direction, 1/4 four times longer along v. pattern: 'offset' (rows shifted by
    half a cell; with stretch 1, mean tau ~ 1.1), 'consistent' or 'alternating' diagonals
    (right triangles; mean tau ~ 1.4 with stretch 1); jitter: random displacement of the
    vertices, up to this fraction of a cell in u and v (seeded, below MAX_JITTER; 0.3
    with 'offset' gives mean tau ~ 1.35).
    nv is even (the periodic offset and alternating patterns need it), nu too for
    'alternating'. Returns (V, F).
    """
    _check_grid(faces, pattern, jitter)
    check_positive(stretch=stretch)
    surface = Torus(R, r)
    nv = _even(np.sqrt(faces * surface.r * stretch / (2.0 * surface.R)))
    nu = max(3, int(round(faces / (2.0 * nv))))
    if pattern == "alternating":
        nu = _even(nu)
    uv, F = _grid(nu, nv, True, pattern, jitter, JITTER_SEED)
    return surface.point(uv * [2.0 * np.pi / nu, 2.0 * np.pi / nv]), F
