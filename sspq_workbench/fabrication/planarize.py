"""Planarisation of a PQ mesh near its reference surface (issue 5), done by the helper.

    from sspq_workbench.fabrication.planarize import planarize
    result = planarize(quads, V_ref, F_ref, tolerance=0.5)   # quads: a PolygonMesh, in mm
    result.mesh                  # the planarised PolygonMesh (moved vertices; the same faces
                                 # unless some had to be split, see result.split_from)
    result.stop_reason           # "tolerance", "stalled", "folding" or "iteration limit"
    result.max_deviation_mm      # per iteration, [0] the input

The solver (cpp_helper/src/fabrication/planarize_quad_mesh.h) is a local-global projection in the style
of Shape-Up/ShapeOp with Anderson acceleration. Every face (quads and trimmed polygons of
any corner count) is projected onto "flat enough": its corners within tolerance / 2 of its
best-fit plane, so faces that are flat enough are not pulled flatter; vertices are kept
near their closest points on the reference surface, boundary vertices that start on the
reference's boundary at their points on it, all vertices near their input positions
(closeness alone would let the mesh slide along the surface), and the change smooth along
the polylines. Planarity is the requirement: when progress stalls the planarity weight grows
(x4, the boundary weight x2), so the tolerance is reached at the cost of distance where the
input is far from any planar-quad mesh; the result reports that distance. Where even the
largest weight makes no progress it stops "stalled" (a boundary that forbids planar panels,
a grid far from any conjugate net).

Panels that cannot stay on the shell: where the shell curves too sharply for the panel size,
planar panels end up far from it. When a vertex ends farther than `split_distance` from the
reference (default: the span / 500, the span being the reference's largest bounding-box
extent), the panel around it (of four or more corners) that deviates most from its plane in
the input, the one that pulled it off, is cut into triangles (always planar;
panel_splitting); so is every panel still above the tolerance when the planariser stalls or
stops before a fold. Then the mesh is planarised again from its input positions, up to
SPLIT_ROUNDS times (a panel at a time per far vertex splits about half as many panels as all
of its panels at once: 13 against 20 on the L-shape vault's 1949, 6 against 15 of 59 on a
coarse dome). split_from says which input face each output face comes from.

Planarity deviation of a panel: the largest distance of a corner from the panel's
least-squares plane, in the mesh's length unit (mm).
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..mesh.mesh_arrays import as_triangle_mesh
from .panel_splitting import split_into_triangles
from ..mesh.polygon_mesh import PolygonMesh
from ..progress import reporting

DEFAULT_TOLERANCE = 0.5        # mm: float glass panels of a shell of metres
DEFAULT_MAX_ITERATIONS = 1000
# A vertex farther from the shell than span / this (L/500, a usual limit for the deviation of
# a built surface from its design) has its panels split into triangles.
SPAN_PER_SPLIT_DISTANCE = 500.0
SPLIT_ROUNDS = 8               # split and planarise again at most this many times


@dataclass(frozen=True)
class PlanarizeWeights:
    """Weights of the solver's energy terms (dimensionless: every term is a squared length).

    planarity: start value of the planarity weight (x4 whenever progress stalls, up to 1e4
        times this). 200 x closeness: the first steps already aim at the planar solution;
        starting weak and growing takes more iterations and moves the mesh farther.
    closeness: pull of each vertex to its closest point on the reference surface. At 1
        (planarity / 1000) the remesh stage's anisotropic vault, 2016 panels, ended 20.6 mm
        (0.21% of the span) from the shell, at 5 15.8 mm; at 30 the L-shape stalled.
    boundary: pull of the boundary vertices that start on the reference's boundary back to
        their (fixed) boundary points; start value, x2 whenever planarity grows, so that
        planarity wins a conflict in the end while the boundary still beats closeness.
        3 x planarity: at 10 x (planarity 100, boundary 1000) the boundary held 1 to 6
        corner panels of the remesh stage's vaults 0.55 to 0.87 mm off planar ("stalled");
        at 1 x the lifted dome grid's boundary drifted 0.43 mm at a 0.5 mm tolerance, at
        3 x 0.04 mm.
    position: pull to the input position, 6% of closeness: enough that the mesh does not
        slide (or shrink) along the surface to flatten its panels (the asymptotic grid of
        the hyperbolic-paraboloid test moves 0.1 x its needed normal offset in plan).
    fairness: second differences of the change along the polylines.
    history: Anderson acceleration depth (0: plain local-global).
    How they were chosen: docs/benchmarks/fabrication.md.
    """

    planarity: float = 1000.0
    closeness: float = 5.0
    boundary: float = 3000.0
    position: float = 0.3
    fairness: float = 0.01
    history: int = 5


# stop_reason -> how the reports say it
STOP_REASONS = {"tolerance": "reached the tolerance",
                "stalled": "stalled (no progress at the largest planarity weight)",
                "folding": "stopped before a step that would fold a panel",
                "iteration limit": "stopped at the iteration limit"}


class Planarization(NamedTuple):
    """What planarize returns. stop_reason: one of STOP_REASONS ("stalled": no progress at the
    largest planarity weight, the input is too far from a planar-quad mesh to reach the
    tolerance while keeping its boundary; "folding": the next step would have turned a panel
    over or made it cross itself, and the result is the last iterate without). Per-iteration arrays have one entry per iteration plus one,
    [0] being the input: max_deviation_mm (largest panel deviation), mean_distance_mm and
    max_distance_mm (vertex distance to the reference surface), planarity_weight.
    held_boundary: the boundary vertices that started on the reference's boundary (closer
    than a quarter of their shortest edge) and were kept near it. split_distance_mm: the
    distance beyond which panels were split; split_from: per face of mesh, the input face it
    comes from (the identity unless panels were split). The per-iteration arrays are those
    of the last planarisation."""

    mesh: PolygonMesh
    stop_reason: str
    tolerance_mm: float
    max_deviation_mm: np.ndarray
    mean_distance_mm: np.ndarray
    max_distance_mm: np.ndarray
    planarity_weight: np.ndarray
    held_boundary: np.ndarray  # (n,) bool: vertices kept on the reference's boundary
    split_distance_mm: float
    split_from: np.ndarray     # (faces of mesh,) int

    @property
    def split_faces(self):
        """The input faces that were cut into triangles (sorted)."""
        moved = self.split_from != np.arange(len(self.split_from))
        return np.unique(self.split_from[moved])

    @property
    def iterations(self):
        return len(self.max_deviation_mm) - 1

    @property
    def reached_tolerance(self):
        return self.stop_reason == "tolerance"

    def report_line(self):
        split = self.split_faces
        split_text = (f"; {len(split)} panels split into triangles (no planar panel there "
                      f"within the tolerance and {self.split_distance_mm:.3g} mm of the surface)"
                      if len(split) else "")
        return (f"planarisation: {self.iterations} iterations, {STOP_REASONS[self.stop_reason]}; "
                f"largest deviation {self.max_deviation_mm[0]:.3g} -> "
                f"{self.max_deviation_mm[-1]:.3g} mm (tolerance {self.tolerance_mm:g} mm), "
                f"distance to the surface mean {self.mean_distance_mm[-1]:.3g}, "
                f"max {self.max_distance_mm[-1]:.3g} mm{split_text}")


def planarize(mesh, reference_V, reference_F, tolerance=DEFAULT_TOLERANCE,
              max_iterations=DEFAULT_MAX_ITERATIONS, weights=PlanarizeWeights(),
              split_distance=None, progress=None):
    """Planarise the PolygonMesh `mesh` near the triangle surface (reference_V, reference_F),
    all in the same length unit (mm), until every panel deviates at most `tolerance` from
    its best-fit plane or max_iterations iterations have run; panels with a corner ending
    farther than split_distance from the surface, or that stay above the tolerance where the
    planariser stalls, are split into triangles (module docstring; None: span /
    SPAN_PER_SPLIT_DISTANCE; math.inf: no panel is ever split). Returns a Planarization.
    progress: an optional sspq_workbench.progress.Progress, told per iteration the share done
    (the largest deviation's way down to the tolerance, on a log scale) as the fraction of
    its current stage.
    Raises InvalidMeshError for an unusable mesh or reference (empty, NaN, bad indices,
    non-manifold, degenerate faces), ValueError for a bad tolerance, iteration count or
    weight, Cancelled when progress was cancelled (or what its reporter raised)."""
    if not isinstance(mesh, PolygonMesh):
        raise TypeError(f"mesh must be a PolygonMesh, got {type(mesh).__name__}")
    reference_V, reference_F = as_triangle_mesh(reference_V, reference_F)
    tolerance = check_positive_length(tolerance, "tolerance")
    if not isinstance(max_iterations, (int, np.integer)) or max_iterations < 0:
        raise ValueError(f"max_iterations must be an integer >= 0, got {max_iterations!r}")
    if split_distance is None:
        split_distance = float(np.ptp(reference_V, axis=0).max()) / SPAN_PER_SPLIT_DISTANCE
    elif split_distance != np.inf:
        split_distance = check_positive_length(split_distance, "split_distance")
    from .._native import helper
    split_from = np.arange(mesh.face_count)
    with reporting(progress) as report:
        for split_round in range(SPLIT_ROUNDS + 1):
            out = helper.planarize_polygon_mesh(
                mesh.V, mesh.start, mesh.index, reference_V, reference_F, tolerance,
                int(max_iterations), weights.planarity, weights.closeness, weights.boundary,
                weights.fairness, weights.position, weights.history, progress=report)
            unreachable = (np.zeros(mesh.face_count, dtype=bool)
                           if out["stop_reason"] not in ("stalled", "folding") else
                           helper.polygon_planes(out["V"], mesh.start, mesh.index)[2] > tolerance)
            if split_distance == np.inf or split_round == SPLIT_ROUNDS or (
                    out["max_distance"][-1] <= split_distance and not unreachable.any()):
                break
            distance, _ = helper.reference_distances(out["V"], reference_V, reference_F)
            to_split = np.union1d(_faces_to_split(mesh, distance > split_distance),
                                  np.flatnonzero(unreachable))
            if len(to_split) == 0:
                break
            mesh, origin = split_into_triangles(mesh, to_split, reference_V, reference_F)
            split_from = split_from[origin]
    return Planarization(PolygonMesh(out["V"], mesh.start, mesh.index),
                         out["stop_reason"], tolerance, out["max_deviation"],
                         out["mean_distance"], out["max_distance"], out["planarity_weight"],
                         out["held_boundary"], float(split_distance), split_from)


def _faces_to_split(mesh, far):
    """Per vertex with far[v], the face around it of four or more corners that deviates most
    from its plane in `mesh` (the one that pulled it off: e.g. a boundary panel with three
    corners on a plane boundary curve lies in that plane)."""
    from .._native import helper
    _, _, deviation = helper.polygon_planes(mesh.V, mesh.start, mesh.index)
    counts = mesh.corner_counts()
    face_of_corner = np.repeat(np.arange(mesh.face_count), counts)
    corners = np.flatnonzero(far[mesh.index] & (counts[face_of_corner] > 3))
    worst = {}
    for c in corners:
        v, f = mesh.index[c], face_of_corner[c]
        if v not in worst or deviation[f] > deviation[worst[v]]:
            worst[v] = f
    return np.unique(list(worst.values())).astype(int)


def check_positive_length(value, name):
    """value as a float, or ValueError unless it is a finite number > 0."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a length in mm > 0, got {value!r}") from None
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a length in mm > 0, got {value!r}")
    return value
