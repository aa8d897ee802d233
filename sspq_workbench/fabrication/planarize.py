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
best-fit plane, so faces that are flat enough are not pulled flatter, and a face that came
flatter than that within its input deviation + 5% of the tolerance, so that planarisation
does not make a panel less flat than it came (the faces that still end less flat by more
than LESS_FLAT_MARGIN x the tolerance are listed in `less_flat`, with why). Vertices are
held within a distance slack (default half the split distance) of the reference surface,
and boundary vertices that start on the reference's boundary within the slack of their
points on it: inside the slack nothing pulls them, so planar panels may lie off the shell
by up to the slack everywhere instead of far off at a few corners (where the split rule
below would cut them). The moves along the surface are held back (closeness alone would let
the mesh slide and shrink), and the change is smooth along the polylines. Planarity is the
requirement: when progress stalls the planarity weight grows (x4, the boundary weight x2),
so the tolerance is reached at the cost of distance where the input is far from any
planar-quad mesh; the result reports that distance. Where even the largest weight makes no
progress it stops "stalled" (a boundary that forbids planar panels, a grid far from any
conjugate net).

Panels that cannot stay on the shell: where the shell curves too sharply for the panel size,
planar panels end up far from it. When a vertex ends farther than `split_distance` from the
reference (default: the span / 500, the span being the reference's largest bounding-box
extent), or a held boundary vertex that far from the reference's boundary, the panel around
it (of four or more corners) that deviates most from its plane in the input, the one that
pulled it off, is cut into triangles (always planar; panel_splitting); so is every panel
still above the tolerance when the planariser stalls, every panel that its next step would
have folded when it stops before that step (where only triangles would, the panels around
them), and every panel whose outline crosses itself in its plane. Then the mesh is
planarised again from its input positions, up to SPLIT_ROUNDS times (a panel at a time per
far vertex splits about half as many panels as all of its panels at once). split_from says
which input face each output face comes from, split_reasons why it was split. Why panels
were split on coarse shells, and what the slack changed: docs/benchmarks/fabrication.md.

Planarity deviation of a panel: the largest distance of a corner from the panel's
least-squares plane, in the mesh's length unit (mm).
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..mesh.mesh_arrays import as_triangle_mesh
from .panel_splitting import split_into_triangles
from ..mesh.polygon_mesh import PolygonMesh, check_coordinate_range
from ..progress import reporting

DEFAULT_TOLERANCE = 0.5        # mm: float glass panels of a shell of metres
DEFAULT_MAX_ITERATIONS = 1000
# A vertex farther from the shell than span / this (L/500, a usual limit for the deviation of
# a built surface from its design) has its panels split into triangles.
SPAN_PER_SPLIT_DISTANCE = 500.0
# Closeness (and the boundary) pull a vertex only beyond this share of the split distance.
SLACK_PER_SPLIT_DISTANCE = 0.5
# A face within the tolerance before planarisation should not end less flat than it came by
# more than this share of the tolerance (the solver holds such a face to its input deviation +
# 5% of the tolerance; Planarization.less_flat lists the exceptions).
LESS_FLAT_MARGIN = 0.1
FOLD_RINGS = 8                 # rings searched for the panels pushing a folding triangle
# Split and planarise again at most this many times. A folding stop splits one or a few
# panels per round (_unreachable_faces): the cross vault at 1.005 h and 1.01 h needed 5
# folding rounds and then 3 to 5 for its far corners; with 8 rounds corners stayed up to
# 41 mm off the shell (split distance 24 mm). A shell needs as many only where it folds.
SPLIT_ROUNDS = 16


@dataclass(frozen=True)
class PlanarizeWeights:
    """Weights of the solver's energy terms (dimensionless: every term is a squared length).

    planarity: start value of the planarity weight (x4 whenever progress stalls, up to 1e4
        times this). Strong from the start: the first steps already aim at the planar
        solution; starting weak and growing takes more iterations and moves the mesh farther.
    closeness: pull of each vertex that is farther than the distance slack (planarize's
        distance_slack, default half the split distance) from the reference surface back to
        that distance; within it a vertex is free. As strong as planarity: a planar panel
        mesh may then lie up to the slack off the shell everywhere, instead of far off at a
        few vertices where the split rule would cut panels. On six coarse shells at
        convert's default panel size, main's weights (closeness 5, no slack) split 26 to
        426 of 558 to 600 panels; with the slack and closeness 50, 200 and 1000, fewer at
        each step (docs/benchmarks/fabrication.md, "Why panels are split").
    boundary: pull of the boundary vertices that start on the reference's boundary back to
        within the boundary slack of their (fixed) boundary points; start value, x2 whenever
        planarity grows. 100, with the slack: held exactly (slack 0, 3000) the boundary
        forces panels with two or three corners on a curved support off planar, and 1.5 to
        15 times as many panels were split; boundary 1000 with the slack split up to 8 times
        as many as 100 (cross vault 164 against 20).
    position: pull back along the surface towards the input position (the move off the
        surface is closeness's): 30. With closeness strong the mesh would otherwise slide
        and shrink along the surface to flatten its panels: at 0.3 a cross vault vertex
        moved 630 mm; at 300 the cross vault split 172 panels against 117.
    fairness: second differences of the change along the polylines.
    history: Anderson acceleration depth (0: plain local-global).
    How they were chosen: docs/benchmarks/fabrication.md.
    """

    planarity: float = 1000.0
    closeness: float = 1000.0
    boundary: float = 100.0
    position: float = 30.0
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
    comes from (the identity unless panels were split); split_reasons: per split input face
    why: "distance" (a corner of it ended farther than split_distance from the reference, or
    from the reference's boundary), "stalled" (above the tolerance where the planariser
    stalled, or that its next step would have folded: "folding") or "crossing" (its
    outline crossed itself in its plane). less_flat: the
    faces of mesh that came within the tolerance and end less flat than they came by more
    than LESS_FLAT_MARGIN x the tolerance, with why: "boundary" (a corner of it is held on
    the reference's boundary) or "closeness" (held near the surface). The per-iteration
    arrays are those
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
    split_reasons: dict        # input face -> "distance", "stalled", "folding", "crossing"
    less_flat: dict            # face of mesh -> "boundary" or "closeness"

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
        less_flat_text = (f"; {len(self.less_flat)} panels less flat than they came by more "
                          f"than {LESS_FLAT_MARGIN:g} x the tolerance (held by the boundary or "
                          "near the surface)" if self.less_flat else "")
        return (f"planarisation: {self.iterations} iterations, {STOP_REASONS[self.stop_reason]}; "
                f"largest deviation {self.max_deviation_mm[0]:.3g} -> "
                f"{self.max_deviation_mm[-1]:.3g} mm (tolerance {self.tolerance_mm:g} mm), "
                f"distance to the surface mean {self.mean_distance_mm[-1]:.3g}, "
                f"max {self.max_distance_mm[-1]:.3g} mm{split_text}{less_flat_text}")


def planarize(mesh, reference_V, reference_F, tolerance=DEFAULT_TOLERANCE,
              max_iterations=DEFAULT_MAX_ITERATIONS, weights=PlanarizeWeights(),
              split_distance=None, distance_slack=None, boundary_slack=None, progress=None,
              reference_tree=None):
    """Planarise the PolygonMesh `mesh` near the triangle surface (reference_V, reference_F),
    all in the same length unit (mm), until every panel deviates at most `tolerance` from
    its best-fit plane or max_iterations iterations have run; panels with a corner ending
    farther than split_distance from the surface, or that stay above the tolerance where the
    planariser stalls, are split into triangles (module docstring; None: span /
    SPAN_PER_SPLIT_DISTANCE; math.inf: no panel is ever split). distance_slack: how far a
    vertex may lie off the surface before closeness pulls it back (None:
    SLACK_PER_SPLIT_DISTANCE x the split distance, or x the default one when it is
    math.inf); boundary_slack: the same for a held boundary vertex and its point on the
    reference's boundary (None: distance_slack; 0 with PlanarizeWeights(boundary=3000) holds
    the boundary exactly). Returns a Planarization.
    progress: an optional sspq_workbench.progress.Progress, told per iteration the share done
    (the largest deviation's way down to the tolerance, on a log scale) as the fraction of
    its current stage.
    reference_tree: the helper's ReferenceTree of (reference_V, reference_F) when the caller
    has one for other queries too (fabricate); None: one is built here, once for every
    planarisation and distance of the split rounds.
    Raises InvalidMeshError for an unusable mesh or reference (empty, NaN, bad indices,
    non-manifold, degenerate faces), ValueError for a bad tolerance, iteration count,
    slack or weight or a reference_tree of another surface, TypeError for weights that are
    not a PlanarizeWeights or a progress that is not a Progress, Cancelled when progress was cancelled (or what its reporter raised)."""
    if not isinstance(mesh, PolygonMesh):
        raise TypeError(f"mesh must be a PolygonMesh, got {type(mesh).__name__}")
    if not isinstance(weights, PlanarizeWeights):
        raise TypeError(f"weights must be a PlanarizeWeights, got {type(weights).__name__}")
    reference_V, reference_F = as_triangle_mesh(reference_V, reference_F)
    check_coordinate_range(reference_V)
    tolerance = check_positive_length(tolerance, "tolerance")
    if not isinstance(max_iterations, (int, np.integer)) or max_iterations < 0:
        raise ValueError(f"max_iterations must be an integer >= 0, got {max_iterations!r}")
    if split_distance is None:
        split_distance = float(np.ptp(reference_V, axis=0).max()) / SPAN_PER_SPLIT_DISTANCE
    elif split_distance != np.inf:
        split_distance = check_positive_length(split_distance, "split_distance")
    if distance_slack is None:   # never-split keeps the default distance's slack
        distance_slack = SLACK_PER_SPLIT_DISTANCE * (
            split_distance if split_distance != np.inf else
            float(np.ptp(reference_V, axis=0).max()) / SPAN_PER_SPLIT_DISTANCE)
    distance_slack = check_length(distance_slack, "distance_slack")
    boundary_slack = check_length(distance_slack if boundary_slack is None else boundary_slack,
                                  "boundary_slack")
    from .._native import helper
    if reference_tree is None:
        reference_tree = helper.ReferenceTree(reference_V, reference_F)
    elif not isinstance(reference_tree, helper.ReferenceTree):
        raise TypeError("reference_tree must be the helper's ReferenceTree of the reference "
                        f"(or None), got {type(reference_tree).__name__}")
    elif reference_tree.triangle_count != len(reference_F):
        raise ValueError("reference_tree was not made from this reference (its triangle count "
                         f"is {reference_tree.triangle_count}, not {len(reference_F)})")
    split_from = np.arange(mesh.face_count)
    split_reasons = {}
    with reporting(progress) as report:
        for split_round in range(SPLIT_ROUNDS + 1):
            out = helper.planarize_polygon_mesh(
                mesh.V, mesh.start, mesh.index, reference_tree, tolerance,
                int(max_iterations), weights.planarity, weights.closeness, weights.boundary,
                weights.fairness, weights.position, weights.history, float(distance_slack),
                float(boundary_slack), progress=report)
            unreachable = _unreachable_faces(mesh, out, tolerance)
            if split_distance == np.inf or split_round == SPLIT_ROUNDS:
                break
            distance, to_boundary = reference_tree.distances(out["V"])
            far = (distance > split_distance) | (out["held_boundary"] &
                                                 (to_boundary > split_distance))
            crossing = _crossing_faces(PolygonMesh(out["V"], mesh.start, mesh.index))
            if not far.any() and not unreachable.any() and len(crossing) == 0:
                break
            far = _faces_to_split(mesh, far)
            to_split = np.union1d(np.union1d(far, np.flatnonzero(unreachable)), crossing)
            if len(to_split) == 0:
                break
            for f in np.flatnonzero(unreachable):
                split_reasons[int(split_from[f])] = out["stop_reason"]
            for f in crossing:
                split_reasons[int(split_from[f])] = "crossing"
            for f in far:
                split_reasons[int(split_from[f])] = "distance"
            mesh, origin = split_into_triangles(mesh, to_split, reference_tree)
            split_from = split_from[origin]
    after = PolygonMesh(out["V"], mesh.start, mesh.index)
    return Planarization(after,
                         out["stop_reason"], tolerance, out["max_deviation"],
                         out["mean_distance"], out["max_distance"], out["planarity_weight"],
                         out["held_boundary"], float(split_distance), split_from,
                         split_reasons, _less_flat(mesh, after, out["held_boundary"], tolerance))


def _unreachable_faces(mesh, out, tolerance):
    """(faces,) bool: the panels to split after the planariser's run `out` on `mesh`: where
    it stalled, every panel above the tolerance; where it stopped before a step that would
    fold panels, those of them with four or more corners, or where only triangles would
    fold, the nearest panels of four or more corners around them (rings of faces sharing a
    corner, at most FOLD_RINGS); every panel above the tolerance when there is none of
    those; else none. The folding stop comes early, before most panels are flat: splitting
    every panel above the tolerance there split hundreds at once (the cross vault at 1.005 h:
    433 of 552 quads; docs/benchmarks/corpus.md, "Where the split panels are")."""
    from .._native import helper
    unreachable = np.zeros(mesh.face_count, dtype=bool)
    if out["stop_reason"] == "folding":
        polygon = mesh.corner_counts() > 3
        unreachable[np.asarray(out["folding_faces"], dtype=np.int64)] = True
        face_of_corner = np.repeat(np.arange(mesh.face_count), mesh.corner_counts())
        for _ in range(FOLD_RINGS):   # only triangles fold: the panels around them push them
            if (unreachable & polygon).any():
                break
            pushed = np.zeros(len(mesh.V), dtype=bool)
            pushed[mesh.index[unreachable[face_of_corner]]] = True
            unreachable[face_of_corner[pushed[mesh.index]]] = True
        unreachable &= polygon
    if out["stop_reason"] == "stalled" or (out["stop_reason"] == "folding" and
                                           not unreachable.any()):
        unreachable = helper.polygon_planes(out["V"], mesh.start, mesh.index)[2] > tolerance
    return unreachable


def _crossing_faces(mesh):
    """The faces of four or more corners whose outline, laid into their best-fit plane,
    crosses itself (no glass panel has such an outline)."""
    from .._native import helper
    from .panel_geometry import plane_axes, simple_polygons
    centroid, normal, _ = helper.polygon_planes(mesh.V, mesh.start, mesh.index)
    faces = np.flatnonzero(mesh.corner_counts() > 3)
    e1, e2 = plane_axes(normal[faces])
    outlines = []
    for f, u, w, o in zip(faces, e1, e2, centroid[faces]):
        P = mesh.V[mesh.index[mesh.start[f]:mesh.start[f + 1]]] - o
        outlines.append(np.stack([P @ u, P @ w], axis=1))
    return faces[~simple_polygons(outlines)].astype(int)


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


def _less_flat(before, after, held, tolerance):
    """{face: reason} of the faces within `tolerance` in `before` that deviate from their
    plane in `after` by more than their deviation before + LESS_FLAT_MARGIN x tolerance;
    reason "boundary" where a corner is in `held`, else "closeness"."""
    from .._native import helper
    deviation_before = helper.polygon_planes(before.V, before.start, before.index)[2]
    deviation_after = helper.polygon_planes(after.V, after.start, after.index)[2]
    worse = np.flatnonzero((deviation_before <= tolerance) & (
        deviation_after > deviation_before + LESS_FLAT_MARGIN * tolerance))
    held_corner = np.logical_or.reduceat(held[before.index], before.start[:-1])
    return {int(f): "boundary" if held_corner[f] else "closeness" for f in worse}


def check_length(value, name, zero_allowed=True):
    """value as a float, or ValueError unless it is a finite number >= 0 (> 0 unless
    zero_allowed)."""
    bound = ">= 0" if zero_allowed else "> 0"
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a length in mm {bound}, got {value!r}") from None
    if not np.isfinite(value) or value < 0 or (value == 0 and not zero_allowed):
        raise ValueError(f"{name} must be a length in mm {bound}, got {value!r}")
    return value


def check_positive_length(value, name):
    """value as a float, or ValueError unless it is a finite number > 0."""
    return check_length(value, name, zero_allowed=False)
