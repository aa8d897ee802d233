"""Remeshing a shell into a quad-dominant panel mesh (the PQ mesh before planarisation):
direction field -> cut graph -> seamless integer-grid map -> quad extraction -> measures.

    import sspq_workbench as sspq
    V, F = sspq.sample("dome", faces=20000)
    result = sspq.remesh(V, F, panel_size=200.0)          # mm, like V
    result.quads                 # PolygonMesh: quads and trimmed boundary polygons
    result.measures["gamma"], result.measures["phi"], result.timings["total"]

Stages: refine (1-to-4 splits while the mean edge is longer than panel_size / 1.5: a coarse
input cannot carry a map with panels of that size), field (sspq_workbench.conjugate_field,
mode "conjugate" or "principal" = plain MIQ input), cut_graph, parameterisation
(integer_grid_map), extraction (quad_extraction), measures. Distances are measured against
the original input, not the refined one.
Measures: gamma (paper Eq. 9, over the quads, dimensionless), phi (Eq. 8, radians, over
interior valence-4 vertices), quads, other_faces, valence histogram, max_distance and
mean_distance of the vertices to the input surface (model units), per-panel planarity
deviation (largest vertex distance to the best-fit plane, model units) and its ratio to the
panel's longest diagonal (max over panels), area_ratio (panel area / input area),
flipped_faces (triangles with non-positive (s, t) area left after the repair), singularities.
Errors: ParameterisationError for a panel size the shell cannot hold (larger than half its
extent, or no interior quad comes out), a degenerate field, or a map whose remaining
fold-overs make the panel mesh non-manifold; InvalidMeshError for a bad mesh;
ValueError for a bad parameter. Nothing partial is returned.
"""

import math
import time
from dataclasses import dataclass, field as dataclass_field

import numpy as np

from .conjugate_field import DEFAULT_EPS, MODES, conjugate_field
from .cut_graph import cut_graph, frame_matching
from .errors import InvalidMeshError, ParameterisationError
from .integer_grid_map import integer_grid_map
from .mesh_arrays import as_triangle_mesh
from .polygon_mesh import PolygonMesh
from .quad_extraction import extract_quads

REFINE_EDGE_RATIO = 1.5   # refine until the mean edge is at most panel_size / this
MAX_REFINEMENTS = 4


@dataclass(frozen=True)
class RemeshResult:
    quads: PolygonMesh
    face: np.ndarray          # (k,) input (refined) triangle of each quad-mesh vertex
    barycentric: np.ndarray   # (k, 3) barycentric coordinates there
    measures: dict = dataclass_field(default_factory=dict)
    timings: dict = dataclass_field(default_factory=dict)
    singularity_count: int = 0
    refined_V: np.ndarray = None   # the triangle mesh the map lives on (input if unrefined)
    refined_F: np.ndarray = None


def refine_1_to_4(V, F):
    """Split every triangle into four at its edge midpoints (shared midpoints)."""
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = len(V) + inverse.reshape(3, -1).T  # (m, 3): midpoints of edges 01, 12, 20
    V2 = np.vstack([V, 0.5 * (V[unique[:, 0]] + V[unique[:, 1]])])
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    F2 = np.concatenate([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1),
                         np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)])
    return V2, F2.astype(np.int32)


def _check(panel_size, field, eps):
    if field not in MODES:
        raise ValueError(f"unknown field {field!r}: use one of {', '.join(MODES)}")
    for name, value in (("panel_size", panel_size), ("eps", eps)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name} must be a number, got {value!r}")
        if not math.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    if eps < 1:
        raise ValueError(f"eps must be >= 1, got {eps!r}")


def _polygon_areas(V, start, index):
    area = np.zeros(len(start) - 1)
    for f in range(len(start) - 1):
        P = V[index[start[f]:start[f + 1]]]
        area[f] = 0.5 * np.linalg.norm(np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0))
    return area


def quad_mesh_report(quads, reference_V, reference_F):
    """The measures of a polygon mesh against its reference surface (module docstring)."""
    from ._native import helper

    m = helper.quad_mesh_measures(quads.V, quads.start, quads.index)
    ring_start, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    valence = np.diff(ring_start)
    to_surface, _ = helper.reference_distances(quads.V, reference_V, reference_F)
    _, _, deviation = helper.polygon_planes(quads.V, quads.start, quads.index)
    corners = quads.corner_counts()
    diagonal = np.zeros(quads.face_count)
    for f in range(quads.face_count):
        P = quads.V[quads.index[quads.start[f]:quads.start[f + 1]]]
        diagonal[f] = np.max(np.linalg.norm(P[:, None] - P[None], axis=2))
    ref_area = 0.5 * np.linalg.norm(np.cross(reference_V[reference_F[:, 1]] - reference_V[reference_F[:, 0]],
                                             reference_V[reference_F[:, 2]] - reference_V[reference_F[:, 0]]),
                                    axis=1).sum()
    interior_valence = np.bincount(valence[~on_boundary])
    quad = corners == 4
    return {
        "gamma": float(m["gamma"]), "phi": float(m["phi"]),
        "quads": int(quad.sum()), "other_faces": int((~quad).sum()),
        "corner_histogram": {int(k): int(c) for k, c in enumerate(np.bincount(corners)) if c},
        "interior_valence_histogram": {int(k): int(c) for k, c in enumerate(interior_valence) if c},
        "vertices": int(len(quads.V)),
        "max_distance": float(to_surface.max()), "mean_distance": float(to_surface.mean()),
        "max_planarity_deviation": float(deviation[quad].max()) if quad.any() else 0.0,
        "max_planarity_deviation_ratio": float((deviation[quad] / diagonal[quad]).max())
        if quad.any() else 0.0,
        "area_ratio": float(_polygon_areas(quads.V, quads.start, quads.index).sum() / ref_area),
    }


def remesh(V, F=None, panel_size=None, field="conjugate", eps=DEFAULT_EPS, directions=None):
    """Quad-dominant panel mesh of a triangle mesh (see the module docstring).

    V, F: vertex positions (n, 3) and triangles (m, 3); or, with F omitted, a FreeCAD mesh.
    panel_size: target panel edge length h (model units).
    field: "conjugate" (the paper's field) or "principal" (plain MIQ).
    eps: free-face threshold of the conjugate field (>= 1).
    directions: optional (u, v), two (m, 3) arrays of directions per input face in the face
    planes (e.g. an exact field), used instead of computing the field; their matchings are
    found by transport (cut_graph.frame_matching).
    Returns a RemeshResult.
    """
    if F is None:
        from .freecad_mesh import mesh_to_arrays
        V, F = mesh_to_arrays(V)
    _check(panel_size, field, eps)
    V0, F0 = as_triangle_mesh(V, F)
    from ._native import helper

    timings = {}
    t0 = time.perf_counter()
    across = helper.validate_mesh(V0, F0)["face_across"]
    extent = float(np.max(V0.max(axis=0) - V0.min(axis=0)))
    if panel_size > 0.5 * extent:
        raise ParameterisationError(
            f"panel size {panel_size:g} is larger than half the shell's extent "
            f"({extent:g}): no panel mesh can be made")
    V1, F1 = V0, F0
    refinements = 0
    while refinements < MAX_REFINEMENTS:
        edge = np.linalg.norm(V1[F1] - V1[F1[:, [1, 2, 0]]], axis=2).mean()
        if edge <= panel_size / REFINE_EDGE_RATIO:
            break
        V1, F1 = refine_1_to_4(V1, F1)
        refinements += 1
    if refinements:
        across = helper.validate_mesh(V1, F1)["face_across"]
    timings["refine"] = time.perf_counter() - t0

    t = time.perf_counter()
    if directions is None:
        fld = conjugate_field(V1, F1, eps=eps, mode=field)
        u, v, matching = fld.u, fld.v, fld.matching.astype(np.int64)
        singularities = fld.singularity_count
    else:
        u, v = (np.asarray(d, dtype=np.float64) for d in directions)
        if u.shape != F0.shape or v.shape != F0.shape or not (np.isfinite(u).all()
                                                              and np.isfinite(v).all()):
            raise ValueError(f"directions must be two finite arrays of shape {F0.shape}")
        u, v = np.tile(u, (4 ** refinements, 1)), np.tile(v, (4 ** refinements, 1))
        matching = frame_matching(V1, F1, across, u)
    timings["field"] = time.perf_counter() - t

    t = time.perf_counter()
    area = 0.5 * np.linalg.norm(np.cross(V1[F1[:, 1]] - V1[F1[:, 0]], V1[F1[:, 2]] - V1[F1[:, 0]]),
                                axis=1)
    cut = cut_graph(V1, F1, across, matching, area)
    if directions is not None:
        singularities = int(cut.singular.sum())
    timings["cut_graph"] = time.perf_counter() - t

    t = time.perf_counter()
    grid = integer_grid_map(V1, F1, u, v, cut, float(panel_size))
    timings["parameterisation"] = time.perf_counter() - t

    t = time.perf_counter()
    extracted = extract_quads(V1, F1, across, cut.twin, cut.matching, grid.uv)
    if not extracted.faces:
        raise ParameterisationError("no panel came out of the parameterisation (panel size "
                                    f"{panel_size:g} too large for this shell?)")
    quads = PolygonMesh.from_faces(extracted.V, extracted.faces)
    if not np.any(quads.corner_counts() == 4):
        raise ParameterisationError(f"no quad panel fits at panel size {panel_size:g}")
    try:
        helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    except InvalidMeshError as exc:
        raise ParameterisationError(
            f"the integer-grid map folds over ({int(grid.flipped.sum())} flipped triangles "
            f"remain after the repair), so the panels do not form a manifold mesh ({exc}); "
            "try another panel size") from None
    timings["extraction"] = time.perf_counter() - t

    t = time.perf_counter()
    measures = quad_mesh_report(quads, V0, F0)
    measures.update({
        "panel_size": float(panel_size), "field": field, "eps": float(eps),
        "input_faces": int(len(F0)), "refinements": refinements, "map_faces": int(len(F1)),
        "singularities": singularities,
        "interior_singularities": int(cut.singular.sum()),
        "cut_edges": cut.cut_edge_count, "integer_variables": grid.integer_variables,
        "flipped_faces_initial": grid.flipped_initial, "flipped_faces": int(grid.flipped.sum()),
        "dropped_faces": extracted.dropped_faces,
    })
    timings["measures"] = time.perf_counter() - t
    timings["total"] = time.perf_counter() - t0
    return RemeshResult(quads=quads, face=extracted.face, barycentric=extracted.barycentric,
                        measures=measures, timings=timings,
                        singularity_count=singularities,
                        refined_V=V1, refined_F=F1)
