"""Remeshing a shell into a quad-dominant panel mesh (the PQ mesh before planarisation):
direction field -> cut graph -> seamless integer-grid map -> quad extraction -> measures.

    import sspq_workbench as sspq
    V, F = sspq.sample("dome", faces=20000)
    result = sspq.remesh(V, F, panel_size=200.0)          # mm, like V
    result.quads                 # PolygonMesh: quads and trimmed boundary polygons
    result.measures["gamma"], result.measures["phi"], result.timings["total"]

Stages: refine (the reference surface, and remeshing where needed), field (sspq_workbench.field.conjugate_field, mode "conjugate": the paper's field, or
"principal": the smoothed principal cross), cut_graph, parameterisation (integer_grid_map),
extraction (quad_extraction), measures. Refine: with surface="smooth" (the default) the
reference surface is the interpolating Loop surface through the input's vertices
(sspq_workbench.mesh.reference_surface: for an input whose mean edge is longer than
panel_size / 1.5, a fine triangle mesh on it with edges of panel_size / 4.2 to / 2.1, at
most 200k faces; a finer input is its own reference), so that curvature,
field, map and panel corners come from the smooth shell rather than from the facets of a
coarse thrust network; surface="facets" takes the input's triangles themselves (a faceted
gridshell). A reference mesh that is still coarse (mean edge longer than panel_size / 1.5:
it cannot carry a map with panels of that size; with "facets", or where the face limit stops
the subdivision) or badly shaped (more than 1% of its triangles with an angle below 10
degrees: slivers spoil the curvature and the map) is remeshed by CGAL's isotropic remeshing
(helper.isotropic_remesh: vertices on the reference mesh, boundary kept on its boundary) to edges of panel_size / 3, or for a badly shaped but
fine input to its own resolution (the edge of an equilateral triangle of its mean area, at
least panel_size / 10); the measures say so (input_remeshed, input_remesh_edge,
input_remesh_reason). Creases of the input (sspq_workbench.mesh.crease_edges: a cross vault's
groins) are kept sharp by the reference surface and laid on integer iso-lines of the map;
the field and the map are made on the same fine mesh on the interpolant that rounds them
(reference.rounded_V: its directions are defined across the crease), and the panel corners
placed at the same points of the sharp reference. Parameterisation: integer_grid_map with the direction rows of the MIQ
energy weighted direction_weight (default DIRECTION_WEIGHT) times the spacing rows; when its
remaining folds make the panels non-manifold or cover more than 0.1% of the triangles (coarse
panels, cones about a panel apart, a fast-turning field), again with weight 1 (plain MIQ),
keeping the map with fewer folds; measures["direction_weight"] says which. With
direction_weight=1 the map is made once, with plain MIQ (Bommes et al.'s energy), and
field="principal" with direction_weight=1 is the paper's MIQ baseline (its Table 2);
field="principal" with the default weight is the principal cross with the weighted energy, not
MIQ. Distances are measured against the reference surface and the input's facets, not
the remeshed mesh.
Invariance: every stage from the reference surface to the sliver cleanup runs on the
canonical copy of the input (sspq_workbench.mesh.canonical_frame: normalised by its
bounding box, coordinates and panel size rounded to 2^-30 of its span, vertices and faces
in a canonical order), and the panels are mapped back to the user's frame and unit; so the
same shell in m and in mm, moved, with its vertices and faces in another order or its
coordinates changed by an ulp gives the same panels (docs/benchmarks/stability.md), and
every length threshold of those stages is relative to the span. Measures are taken in the
user's unit, against the user's mesh.
Measures: gamma (paper Eq. 9, over the quads, dimensionless), gamma_interior (the same over
the interior quads, those with no corner on the boundary: the grid's own cells, as in the
paper; a quad with a corner on the boundary is a cell trimmed by it, and along a straight
support, which is an asymptotic line of the shell, such a panel is twisted whatever the
field; NaN without an interior quad), interior_quads, phi (Eq. 8, radians, over interior valence-4 vertices; NaN without one), quads, other_faces, valence histogram, max_distance and
mean_distance of the vertices to the reference surface, max_facet_distance and
mean_facet_distance to the input's facets (model units), per-panel planarity
deviation (largest vertex distance to the best-fit plane, model units) and its ratio to the
panel's longest diagonal (max over panels), area_ratio (panel area / input area),
flipped_faces (triangles with non-positive (s, t) area left after the repair), singularities,
slivers_removed and slivers_left (boundary_cleanup: trimmed panels narrower than h / 3),
boundary_quad_collapses (boundary_cleanup: collapses that made trimmed boundary polygons
quads), boundary_polygons_cut and boundary_polygon_groups_cut (boundary_quadrangulation:
boundary polygons of 6, 8, ... corners, and groups of two odd ones, cut into quads along
diagonals), crossed_panels_fixed and crossed_panels_left (boundary_cleanup: boundary panels that
crossed themselves in their plane, made simple, and those left).
Errors: ParameterisationError for a panel size the shell cannot hold (larger than half its
extent, so small that it would make more than MAX_PANELS panels, or no interior quad comes
out), a degenerate field, a map whose remaining fold-overs make the panel mesh non-manifold
even with plain MIQ, or an invalid triangle mesh made here from a valid input (named without
its faces, which are not the user's); ResourceLimitError when the input would have to be
remeshed to more than MAX_REMESHED_FACES triangles, or its long edges split into more than
MAX_SPLIT_FACES (helper.isotropic_remesh_size); InvalidMeshError for a bad mesh;
ValueError for a bad parameter; Cancelled when the progress asks. Nothing partial is
returned.
"""

import math
import re
import time
from dataclasses import dataclass, field as dataclass_field

import numpy as np

from .boundary_cleanup import remove_boundary_slivers
from ..field.conjugate_field import DEFAULT_ALIGNMENT, DEFAULT_EPS, MODES, conjugate_field
from .cut_graph import cut_graph, frame_matching
from ..errors import InvalidMeshError, ParameterisationError, ResourceLimitError
from .integer_grid_map import DIRECTION_WEIGHT, integer_grid_map
from ..mesh.canonical_frame import canonical_frame
from ..mesh.mesh_arrays import as_triangle_mesh
from ..mesh.polygon_mesh import PolygonMesh
from ..progress import as_progress, reporting
from .quad_extraction import extract_quads
from ..mesh.reference_surface import (COARSE_EDGE_RATIO, EDGE_RATIO as REMESH_EDGE_RATIO,
                                     ReferenceSurface, parent_faces, reference_surface)

STAGES = ("refine", "field", "cut_graph", "parameterisation", "extraction", "measures")
SLIVER_ANGLE_DEG = 10.0     # a triangle with a smaller angle is a sliver
MAX_SLIVER_SHARE = 0.01     # an input with more slivers than this share is badly shaped
MAX_REMESH_EDGE_RATIO = 10.0  # remeshed to their own resolution, but not below panel_size / this
MAX_FOLDED_SHARE = 1e-3     # more triangles left folded than this share: try plain MIQ
# CGAL's isotropic remeshing of the input: a fixed number of iterations (progress and a
# chance to cancel after each), and at most MAX_REMESHED_FACES faces, estimated before it
# starts and checked after each iteration (a larger remesh would take many minutes and
# gigabytes: CGAL's Surface_mesh and the map after it), and at most MAX_SPLIT_FACES after
# the first split of the input's long edges (needles; a healthy mesh makes fewer there than
# at the end): CGAL spends about 100 times longer per face on needles, e.g. a 10,000-triangle
# fan, 1.2 million faces after the split, took 40 to 110 s of CPU, the test dome with one
# vertex 1e6 up, 1.6 million, over 200 s (AMD EPYC, loaded). Beyond either: ResourceLimitError.
REMESH_ITERATIONS = 5
MAX_REMESHED_FACES = 2_000_000
MAX_SPLIT_FACES = 500_000
# The most panels a remesh makes: about area / panel_size^2 is estimated before any work,
# so that a panel size far too small for the shell (or coordinates of 1e300, whose area
# overflows) is refused at once instead of running for hours. A glazed shell has hundreds
# to tens of thousands of panels.
MAX_PANELS = 1_000_000


@dataclass(frozen=True)
class RemeshResult:
    quads: PolygonMesh
    face: np.ndarray          # (k,) input (refined) triangle of each quad-mesh vertex
    barycentric: np.ndarray   # (k, 3) barycentric coordinates there
    measures: dict = dataclass_field(default_factory=dict)
    timings: dict = dataclass_field(default_factory=dict)
    singularity_count: int = 0
    refined_V: np.ndarray = None   # the triangle mesh the map lives on (the reference
                                   # mesh unless it was remeshed)
    refined_F: np.ndarray = None
    reference: ReferenceSurface = None  # the reference surface (its fine mesh and the input)


def smallest_angles(V, F):
    """(m,) smallest interior angle of each triangle, in degrees."""
    smallest = np.full(len(F), 180.0)
    for k in range(3):
        a, b = V[F[:, (k + 1) % 3]] - V[F[:, k]], V[F[:, (k + 2) % 3]] - V[F[:, k]]
        cos = np.einsum("ij,ij->i", a, b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
        smallest = np.minimum(smallest, np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return smallest


def input_remeshing(V, F, panel_size, unit=1.0):
    """The target edge length for remeshing the input (see the module docstring), and why;
    (None, None) when the input can be used as it is. unit: the user's length of one unit
    of V (for the reason's figures)."""
    edge = float(np.linalg.norm(V[F] - V[F[:, [1, 2, 0]]], axis=2).mean())
    slivers = float(np.mean(smallest_angles(V, F) < SLIVER_ANGLE_DEG))
    if edge > panel_size / COARSE_EDGE_RATIO:
        return panel_size / REMESH_EDGE_RATIO, (
            f"mean edge {edge * unit:.4g} longer than panel size / {COARSE_EDGE_RATIO:g}")
    if slivers > MAX_SLIVER_SHARE:
        # Keep the input's resolution: the edge of an equilateral triangle of its mean area.
        area = PolygonMesh.from_faces(V, F).areas().mean()
        equilateral = math.sqrt(4.0 * area / math.sqrt(3.0))
        target = min(max(equilateral, panel_size / MAX_REMESH_EDGE_RATIO),
                     panel_size / REMESH_EDGE_RATIO)
        return target, (f"{100 * slivers:.1f}% of the triangles have an angle below "
                        f"{SLIVER_ANGLE_DEG:g} degrees")
    return None, None


def _made_mesh_topology(V, F, what):
    """The face_across of a triangle mesh made here (not the user's): if it is not valid, a
    ParameterisationError that names none of its faces or vertices, which are not the
    user's."""
    from .._native import helper

    try:
        return helper.validate_mesh(V, F)["face_across"]
    except InvalidMeshError:
        raise ParameterisationError(
            f"{what} has a degenerate or non-manifold triangle although the input is valid; "
            "try another panel size, or surface='facets'") from None


def _directions_on(V, F, u, v):
    """u, v (per face) projected into the planes of the faces (V, F) and normalised."""
    n = PolygonMesh.from_faces(V, F).vector_areas()
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    out = []
    for d in (u, v):
        d = d - np.einsum("ij,ij->i", d, n)[:, None] * n
        out.append(d / np.linalg.norm(d, axis=1, keepdims=True))
    return out


def _reference_to_user(reference, frame, V, F):
    """The ReferenceSurface made on the canonical copy `frame` of the input (V, F), in the
    user's frame and unit, on the input's own vertices and faces."""
    if reference.levels:
        fine_V, fine_F = frame.to_user(reference.V), reference.F
        rounded_V = frame.to_user(reference.rounded_V)
    else:
        fine_V, fine_F, rounded_V = V, F, V
    order = frame.vertex_order
    creases = np.sort(order[reference.creases], axis=1)
    creases = creases[np.lexsort((creases[:, 1], creases[:, 0]))]
    return ReferenceSurface(fine_V, fine_F, V, F, reference.levels,
                            np.sort(order[reference.corners]), reference.surface, creases,
                            reference.fine_creases if reference.levels else creases,
                            rounded_V)


def _user_ids(message, frame, origin=None):
    """A message about the canonical copy `frame`, naming the input's faces and vertices
    instead of the copy's. With origin (per face of a map mesh made from the copy, the copy's
    face it lies on), the message is about the map mesh: a face becomes the input face it
    lies on, and a vertex, which is not one of the input's, is not numbered."""
    def face(m):
        f = int(m[1]) if origin is None else int(origin[int(m[1])])
        return f"face {frame.face_order[f]}" + ("" if origin is None else " of the input")

    def vertices(m):
        if origin is not None:
            return "a vertex of the refined surface"
        return re.sub(r"\d+", lambda n: str(frame.vertex_order[int(n[0])]), m[0])

    message = re.sub(r"\bface (\d+)", face, message)
    return re.sub(r"\bvert(?:ex|ices) [\d, ]*\d", vertices, message)


def _naming_user_faces(frame, origin, stage):
    """stage() (a stage run on the map mesh), its InvalidMeshError or ParameterisationError
    naming the input's faces (_user_ids)."""
    try:
        return stage()
    except (InvalidMeshError, ParameterisationError) as exc:
        raise type(exc)(_user_ids(str(exc), frame, origin)) from None


def _extract(V, F, across, cut, grid, panel_size):
    """The panel mesh of the integer-grid map `grid` and the extraction result; raises
    ParameterisationError when no panel comes out or the map's folds make it non-manifold."""
    from .._native import helper

    extracted = extract_quads(V, F, across, cut.twin, cut.matching, grid.uv)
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
    return quads, extracted


def _check(panel_size, field, eps, direction_weight):
    if field not in MODES:
        raise ValueError(f"unknown field {field!r}: use one of {', '.join(MODES)}")
    for name, value in (("panel_size", panel_size), ("eps", eps),
                        ("direction_weight", direction_weight)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name} must be a number, got {value!r}")
        if not math.isfinite(value) or value <= 0:
            raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    if eps < 1:
        raise ValueError(f"eps must be >= 1, got {eps!r}")
    if direction_weight < 1:
        raise ValueError(
            f"direction_weight must be >= 1 (1 = plain MIQ), got {direction_weight!r}")


def quad_mesh_report(quads, reference_V, reference_F, input_V=None, input_F=None):
    """The measures of a polygon mesh against its reference surface (module docstring) and,
    given, against the input's facets (input_V, input_F; default: the reference)."""
    from .._native import helper

    m = helper.quad_mesh_measures(quads.V, quads.start, quads.index)
    ring_start, _, on_boundary = helper.polygon_vertex_rings(quads.V, quads.start, quads.index)
    valence = np.diff(ring_start)
    to_surface, _ = helper.reference_distances(quads.V, reference_V, reference_F)
    to_facets = to_surface if input_V is None else helper.reference_distances(
        quads.V, input_V, input_F)[0]
    _, _, deviation = helper.polygon_planes(quads.V, quads.start, quads.index)
    corners = quads.corner_counts()
    diagonal = quads.longest_diagonals()
    ref_area = PolygonMesh.from_faces(reference_V, reference_F).areas().sum()
    interior_valence = np.bincount(valence[~on_boundary])
    quad = corners == 4
    touches_boundary = np.logical_or.reduceat(on_boundary[quads.index], quads.start[:-1])
    interior = quad & ~touches_boundary
    gamma_interior = math.nan
    if interior.any():
        # Each interior quad with corners of its own: the quads alone need not form a
        # manifold mesh (two may share only a vertex), and Eq. 9 is a mean over quads.
        corners_of = quads.index[np.repeat(interior, corners)]
        cells = PolygonMesh(quads.V[corners_of], 4 * np.arange(interior.sum() + 1),
                            np.arange(len(corners_of)))
        gamma_interior = helper.quad_mesh_measures(cells.V, cells.start, cells.index)["gamma"]
    return {
        "gamma": float(m["gamma"]), "gamma_interior": float(gamma_interior),
        "interior_quads": int(interior.sum()), "phi": float(m["phi"]),
        "quads": int(quad.sum()), "other_faces": int((~quad).sum()),
        "corner_histogram": {int(k): int(c) for k, c in enumerate(np.bincount(corners)) if c},
        "interior_valence_histogram": {int(k): int(c) for k, c in enumerate(interior_valence) if c},
        "vertices": int(len(quads.V)),
        "max_distance": float(to_surface.max()), "mean_distance": float(to_surface.mean()),
        "max_facet_distance": float(to_facets.max()),
        "mean_facet_distance": float(to_facets.mean()),
        "max_planarity_deviation": float(deviation[quad].max()) if quad.any() else 0.0,
        "max_planarity_deviation_ratio": float((deviation[quad] / diagonal[quad]).max())
        if quad.any() else 0.0,
        "area_ratio": float(quads.areas().sum() / ref_area),
    }


def remesh(V, F=None, panel_size=None, field="conjugate", eps=DEFAULT_EPS,
           alignment=DEFAULT_ALIGNMENT, direction_weight=DIRECTION_WEIGHT, directions=None,
           surface="smooth", progress=None):
    """Quad-dominant panel mesh of a triangle mesh (see the module docstring).

    V, F: vertex positions (n, 3) and triangles (m, 3); or, with F omitted, a FreeCAD mesh.
    panel_size: target panel edge length h (model units).
    field: "conjugate" (the paper's field) or "principal" (the smoothed principal cross).
    eps: free-face threshold of the conjugate field (>= 1).
    alignment: the field's pull towards the principal directions against its smoothness
    (conjugate_field's `alignment`, >= 0; lower is smoother).
    direction_weight: weight of the direction rows of the MIQ energy against the spacing
    rows (>= 1); 1 is plain MIQ (Bommes et al.'s energy, made once, no fallback), and
    field="principal" with direction_weight=1 is the paper's MIQ baseline. A larger weight
    falls back to 1 when its map folds too much (module docstring).
    directions: optional (u, v), two (m, 3) arrays of directions per input face in the face
    planes (e.g. an exact field), used instead of computing the field (on a remeshed input
    each new face takes those of the input face nearest it); their matchings are found by
    transport (cut_graph.frame_matching).
    surface: the reference surface, "smooth" (the interpolating Loop surface through the
    input's vertices) or "facets" (the input's triangles); module docstring.
    progress: a progress.Progress (stages STAGES); cancelling raises Cancelled.
    Returns a RemeshResult.
    """
    if F is None:
        from ..mesh.freecad_mesh import mesh_to_arrays
        V, F = mesh_to_arrays(V)
    _check(panel_size, field, eps, direction_weight)
    progress = as_progress(progress)
    with progress.run(STAGES):
        progress.stage("refine")
        V0, F0 = as_triangle_mesh(V, F)
        from .._native import helper

        timings = {}
        t0 = time.perf_counter()
        across = helper.validate_mesh(V0, F0)["face_across"]
        extent = float(np.max(V0.max(axis=0) - V0.min(axis=0)))
        if panel_size > 0.5 * extent:
            raise ParameterisationError(
                f"panel size {panel_size:g} is larger than half the shell's extent "
                f"({extent:g}): no panel mesh can be made")
        area = float(PolygonMesh.from_faces(V0, F0).areas().sum())
        panels = area / float(panel_size) / float(panel_size)  # no underflow to 0 at 1e-300
        if not panels <= MAX_PANELS:
            raise ParameterisationError(
                f"panel size {panel_size:g} would make about {panels:.3g} panels on this shell "
                f"(area / panel size^2), more than the limit of {MAX_PANELS}: choose a larger "
                "panel size (or check the mesh's length unit)")
        # The stages below run on the canonical copy (unit-free, snapped, canonically
        # ordered): their result is the same in any unit, position and order of the input.
        frame = canonical_frame(V0, F0)
        h = frame.length(panel_size)
        try:
            across = helper.validate_mesh(frame.V, frame.F)["face_across"]
        except InvalidMeshError as exc:
            raise InvalidMeshError(
                "the mesh has details finer than 2^-30 of its extent, which the remesher's "
                f"rounded copy of it loses: {_user_ids(str(exc), frame)}") from None
        reference = reference_surface(frame.V, frame.F, h, surface)
        V1, F1 = reference.rounded_V, reference.F
        # origin: per face of the map mesh, the input face it lies on
        origin = parent_faces(len(F0), reference.levels, len(F1)) if reference.levels else None
        if reference.levels:
            across = _made_mesh_topology(V1, F1, "the smooth reference surface")
        target_edge, reason = input_remeshing(V1, F1, h, frame.scale)
        if target_edge is not None:
            try:  # the mesh is valid: what can fail is the face limit (or a cancel)
                with reporting(progress) as report:
                    V1, F1, remeshed_origin = helper.isotropic_remesh(
                        reference.V, reference.F, target_edge, iterations=REMESH_ITERATIONS,
                        max_faces=MAX_REMESHED_FACES, max_peak_faces=MAX_SPLIT_FACES,
                        progress=report)
                origin = remeshed_origin if origin is None else origin[remeshed_origin]
            except ResourceLimitError as exc:
                raise ResourceLimitError(
                    f"panel size {panel_size:g} is too small for this input ({reason}): "
                    f"{exc}; choose a larger panel size or give a finer mesh") from None
            across = _made_mesh_topology(
                V1, F1, f"the input remeshed to edges of {target_edge * frame.scale:g}")
        # The input's creases lie on integer iso-lines of the map where the map mesh is the
        # reference's (a remeshed map mesh has no edges along them).
        map_creases = reference.fine_creases if target_edge is None else None
        timings["refine"] = time.perf_counter() - t0

        progress.stage("field")
        t = time.perf_counter()
        if directions is None:
            fld = _naming_user_faces(frame, origin, lambda: conjugate_field(
                V1, F1, eps=eps, mode=field, alignment=alignment, progress=progress))
            u, v, matching = fld.u, fld.v, fld.matching.astype(np.int64)
            singularities = fld.singularity_count
        else:
            u, v = (np.asarray(d, dtype=np.float64) for d in directions)
            if u.shape != F0.shape or v.shape != F0.shape or not (
                    np.isfinite(u).all() and np.isfinite(v).all()):
                raise ValueError(f"directions must be two finite arrays of shape {F0.shape}")
            u, v = u[frame.face_order], v[frame.face_order]
            if origin is not None:
                u, v = _directions_on(V1, F1, u[origin], v[origin])
            matching = frame_matching(V1, F1, across, u)
        timings["field"] = time.perf_counter() - t

        progress.stage("cut_graph")
        t = time.perf_counter()
        cut = cut_graph(V1, F1, across, matching, PolygonMesh.from_faces(V1, F1).areas())
        if directions is not None:
            singularities = int(cut.singular.sum())
        timings["cut_graph"] = time.perf_counter() - t

        # A strong direction weight can leave folds that plain MIQ does not (coarse panels,
        # cones about a panel apart, a fast-turning field): when they make the panels
        # non-manifold, or cover more than MAX_FOLDED_SHARE of the triangles, the map is made
        # again with weight 1 and the one with fewer folds kept.
        weights = (1.0,) if direction_weight == 1 else (float(direction_weight), 1.0)
        best = None
        timings["parameterisation"] = timings["extraction"] = 0.0  # over all attempts
        for weight in weights:
            progress.stage("parameterisation")
            t = time.perf_counter()
            grid = _naming_user_faces(frame, origin, lambda: integer_grid_map(
                V1, F1, u, v, cut, h, acceptable_flips=int(MAX_FOLDED_SHARE * len(F1)),
                direction_weight=weight, creases=map_creases, progress=progress))
            timings["parameterisation"] += time.perf_counter() - t
            progress.stage("extraction")
            t = time.perf_counter()
            try:
                attempt = (int(grid.flipped.sum()), weight, grid,
                           *_extract(V1, F1, across, cut, grid, panel_size))
            except ParameterisationError:
                if weight == weights[-1] and best is None:
                    raise
                continue
            finally:
                timings["extraction"] += time.perf_counter() - t
            if best is None or attempt[0] < best[0]:
                best = attempt
            if best[0] <= MAX_FOLDED_SHARE * len(F1):
                break
        _, weight, grid, quads, extracted = best
        t = time.perf_counter()
        cleanup = remove_boundary_slivers(quads, h, extracted.face, extracted.barycentric)
        quads, face, barycentric = cleanup.mesh, cleanup.face, cleanup.barycentric
        # Back to the user's frame and unit, order and faces. Where the map mesh is the
        # input itself, the corners are placed on the user's own triangles (the copy's are
        # rounded to 2^-30 of the span).
        if origin is None and target_edge is None:
            V1, F1 = V0, F0
            face, barycentric = frame.face_rows_to_user(face, barycentric)
            corners = np.einsum("ij,ijk->ik", barycentric, V0[F0[face]])
        elif map_creases is not None and len(map_creases) and reference.levels:
            # The map was made on the surface with the creases rounded: the corners go to
            # the same place on the reference, which keeps them sharp.
            corners = frame.to_user(np.einsum("ij,ijk->ik", barycentric,
                                              reference.V[F1[face]]))
            V1 = frame.to_user(V1)
        else:
            V1, corners = frame.to_user(V1), frame.to_user(quads.V)
        quads = PolygonMesh(corners, quads.start, quads.index)
        reference = _reference_to_user(reference, frame, V0, F0)
        timings["extraction"] += time.perf_counter() - t

        progress.stage("measures")
        t = time.perf_counter()
        measures = quad_mesh_report(quads, reference.V, reference.F, V0, F0)
        measures.update({
            "surface": surface, "reference_levels": reference.levels,
            "reference_faces": int(len(reference.F)),
            "panel_size": float(panel_size), "field": field, "eps": float(eps),
            "alignment": float(alignment), "direction_weight": weight,
            "input_faces": int(len(F0)), "map_faces": int(len(F1)),
            "input_remeshed": target_edge is not None,
            "input_remesh_edge": float(target_edge or 0.0) * frame.scale,
            "input_remesh_reason": reason or "",
            "singularities": singularities,
            "interior_singularities": int(cut.singular.sum()),
            "cut_edges": cut.cut_edge_count, "integer_variables": grid.integer_variables,
            "flipped_faces_initial": grid.flipped_initial,
            "flipped_faces": int(grid.flipped.sum()),
            "dropped_faces": extracted.dropped_faces,
            "slivers_removed": cleanup.removed_faces, "slivers_left": cleanup.slivers_left,
            "boundary_quad_collapses": cleanup.quad_collapses,
            "boundary_polygons_cut": cleanup.polygons_cut,
            "boundary_polygon_groups_cut": cleanup.groups_cut,
            "crossed_panels_fixed": cleanup.crossed_fixed,
            "crossed_panels_left": cleanup.crossed_left,
        })
        timings["measures"] = time.perf_counter() - t
        timings["total"] = time.perf_counter() - t0
    return RemeshResult(quads=quads, face=face, barycentric=barycentric,
                        measures=measures, timings=timings,
                        singularity_count=singularities,
                        refined_V=V1, refined_F=F1, reference=reference)
