"""Plan domains of the sample shells and their boundary-conforming Delaunay triangulation.

A plan domain is a region of the xy-plane bounded by one outer loop and any number of
openings; every loop is a polygon (given by its corners), a circle or a star-shaped smooth
curve (PolarLoop). `triangulate_plan`
samples the loops at the target edge length h, fills the inside with a jittered hexagonal
lattice and triangulates all points with scipy's (unconstrained) Delaunay. Lattice points
closer than `GABRIEL_MARGIN * h_b` to a boundary sample are dropped, h_b the longest
boundary segment: a point inside the diametral disk of a segment [a, b] is within
|ab| / sqrt(2) of a or b, so no lattice point lies in any such disk, every boundary segment
is a Gabriel edge and therefore an edge of the Delaunay triangulation. Triangles outside a
concave domain (or inside an opening) then lie wholly outside and are recognised by their
centroid. The margin also keeps the triangles along the boundary well shaped: their apex is
at least 0.75 h_b from the boundary.

Lengths are in the caller's units (millimetres for the shells).
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay, cKDTree

GABRIEL_MARGIN = 0.75   # > 1/sqrt(2): see the module docstring
LATTICE_JITTER = 0.15   # lattice displacement, fraction of h: breaks the lattice's symmetry
SEED = 20240607         # fixed, so that every sample is reproducible bit for bit
DENSE_SAMPLES = 20000   # steps of a PolarLoop's parameter for its arc length and area


@dataclass(frozen=True)
class Polygon:
    """A boundary loop given by its corners, (k, 2) array, in loop order."""
    corners: np.ndarray

    def sample(self, spacing):
        """Points along the loop, corners included, segments at most about `spacing`
        long; (k, 2) float64 in the corners' order."""
        c = np.asarray(self.corners, dtype=np.float64)
        nxt = np.roll(c, -1, axis=0)
        counts = np.maximum(1, np.round(np.linalg.norm(nxt - c, axis=1) / spacing)).astype(int)
        parts = [a + np.outer(np.arange(n) / n, b - a) for a, b, n in zip(c, nxt, counts)]
        return np.concatenate(parts)

    def contains(self, points):
        """Boolean (n,): is each (n, 2) point strictly inside (crossing-number test)."""
        x, y = points[:, 0, None], points[:, 1, None]
        a = np.asarray(self.corners, dtype=np.float64)
        b = np.roll(a, -1, axis=0)
        straddles = (a[:, 1] > y) != (b[:, 1] > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
        return (np.count_nonzero(straddles & (x < x_cross), axis=1) % 2) == 1

    def area(self):
        """Enclosed area (absolute value of the shoelace formula)."""
        x, y = np.asarray(self.corners, dtype=np.float64).T
        return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


@dataclass(frozen=True)
class Circle:
    """A circular boundary loop: centre (2,) and radius."""
    center: tuple
    radius: float

    def sample(self, spacing):
        """Equally spaced points on the circle, counter-clockwise, arcs about `spacing`
        long (at least 12 points); (k, 2) float64."""
        n = max(12, int(round(2.0 * np.pi * self.radius / spacing)))
        t = 2.0 * np.pi * np.arange(n) / n
        return np.asarray(self.center) + self.radius * np.column_stack((np.cos(t), np.sin(t)))

    def contains(self, points):
        """Boolean (n,): is each (n, 2) point strictly inside the circle."""
        return np.sum((points - np.asarray(self.center)) ** 2, axis=1) < self.radius ** 2

    def area(self):
        """Enclosed area."""
        return np.pi * self.radius ** 2


@dataclass(frozen=True)
class PolarLoop:
    """A smooth star-shaped loop around `center`: the points center + r(t) (cos t, sin t),
    t in [0, 2 pi), for a positive 2 pi-periodic `radius` function r (vectorised)."""
    center: tuple
    radius: object

    def _dense(self, n=DENSE_SAMPLES):
        """(n, 2) points at equal steps of t, and the angles."""
        t = 2.0 * np.pi * np.arange(n) / n
        return np.asarray(self.center) + self.radius(t)[:, None] * np.column_stack(
            (np.cos(t), np.sin(t))), t

    def sample(self, spacing):
        """Points along the loop at equal arc length, about `spacing` apart (at least 12),
        counter-clockwise; (k, 2) float64."""
        dense, t = self._dense()
        arc = np.concatenate(([0.0], np.cumsum(np.linalg.norm(
            np.roll(dense, -1, axis=0) - dense, axis=1))))
        n = max(12, int(round(arc[-1] / spacing)))
        angles = np.interp(np.arange(n) * arc[-1] / n, arc, np.append(t, 2.0 * np.pi))
        return np.asarray(self.center) + self.radius(angles)[:, None] * np.column_stack(
            (np.cos(angles), np.sin(angles)))

    def contains(self, points):
        """Boolean (n,): is each (n, 2) point strictly inside the loop."""
        d = points - np.asarray(self.center)
        return np.hypot(d[:, 0], d[:, 1]) < self.radius(np.arctan2(d[:, 1], d[:, 0]))

    def area(self):
        """Enclosed area, (1/2) integral of r^2 dt (midpoint rule on DENSE_SAMPLES steps)."""
        t = 2.0 * np.pi * (np.arange(DENSE_SAMPLES) + 0.5) / DENSE_SAMPLES
        return float(np.pi * np.mean(self.radius(t) ** 2))


@dataclass(frozen=True)
class PlanDomain:
    """A plan region: `outer` loop minus the `openings` (loops inside it, disjoint)."""
    outer: object
    openings: tuple = ()

    def contains(self, points):
        """Boolean (n,): is each (n, 2) point inside the outer loop and no opening."""
        inside = self.outer.contains(points)
        for opening in self.openings:
            inside &= ~opening.contains(points)
        return inside

    def area(self):
        """Area of the region (outer area minus openings)."""
        return self.outer.area() - sum(o.area() for o in self.openings)


def rectangle(x0, y0, x1, y1):
    """The axis-aligned rectangle [x0, x1] x [y0, y1] as a Polygon."""
    return Polygon(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64))


def _jittered_hex_lattice(lo, hi, h, rng):
    """Points of a triangular lattice of spacing h covering the box [lo, hi], each moved by
    up to LATTICE_JITTER * h in x and y; (k, 2) float64."""
    row = np.sqrt(3.0) / 2.0 * h
    js = np.arange(int(np.floor((hi[1] - lo[1]) / row)) + 2)
    is_ = np.arange(int(np.floor((hi[0] - lo[0]) / h)) + 2)
    J, I = np.meshgrid(js, is_, indexing="ij")
    pts = np.column_stack((lo[0] + (I + 0.5 * (J % 2)).ravel() * h, lo[1] + J.ravel() * row))
    return pts + rng.uniform(-LATTICE_JITTER, LATTICE_JITTER, pts.shape) * h


def plan_spacing(domain, faces):
    """The edge length h of triangulate_plan: equilateral triangles of side h tile the
    domain's area with `faces` triangles."""
    return np.sqrt(4.0 * domain.area() / (np.sqrt(3.0) * faces))


def triangulate_plan(domain, faces, seed=SEED):
    """Boundary-conforming Delaunay triangulation of a PlanDomain with about `faces`
    triangles.

    Returns (XY, F, n_boundary): XY (n, 2) float64 plan positions, of which the first
    n_boundary are the boundary samples (outer loop, then each opening, each loop as its
    sample(plan_spacing(domain, faces))); F (m, 3) int32,
    counter-clockwise in the plan. All boundary segments are mesh edges (see the module
    docstring) and every point is used.
    """
    h = plan_spacing(domain, faces)
    loops = [domain.outer.sample(h)] + [o.sample(h) for o in domain.openings]
    boundary = np.concatenate(loops)
    longest_segment = max(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1).max() for p in loops)

    lattice = _jittered_hex_lattice(boundary.min(axis=0), boundary.max(axis=0), h,
                                    np.random.default_rng(seed))
    lattice = lattice[domain.contains(lattice)]
    distance, _ = cKDTree(boundary).query(lattice)
    lattice = lattice[distance > GABRIEL_MARGIN * longest_segment]

    XY = np.concatenate((boundary, lattice))
    F = Delaunay(XY).simplices  # counter-clockwise in 2-D (scipy documents it)
    F = F[domain.contains(XY[F].mean(axis=1))]
    return XY, F.astype(np.int32), len(boundary)
