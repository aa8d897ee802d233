"""Quad extraction from a seamless integer-grid map (algorithm notes Sec. 6): the polygon mesh
whose edges are the integer iso-lines of (s, t) and the surface boundary. The work is done by
the helper (helper.extract_quads, cpp_helper/src/remesh/quad_extraction.h); this module gives it the
boundary corner angle, which boundary_cleanup shares, and returns an ExtractedMesh.

Method (a per-triangle arrangement, stitched along the edges, as Directional's mesher, but
with the snapped floating-point values of integer_grid_map instead of exact rationals):
1. Per mesh edge, once, in the chart of its lower-index face: the points where an integer
   iso-line of s or t crosses it strictly between its ends, merged into one grid point where
   both are integer there. The other face reads them through the edge's transition
   (x_g = R^p x_f + T, T rounded to integers), so both sides name the same nodes.
2. Per triangle, in its chart, every integer iso-line s = k (and t = k) that meets it in a
   segment: its two ends (mesh vertices on the line, or crossing nodes of step 1), the grid
   points strictly inside (nodes of that triangle), chained into graph edges. An iso-line
   along a mesh edge runs through that edge's nodes (both faces give it; edges are merged).
3. The mesh boundary, split at its crossing nodes, joins the graph; all boundary vertices are
   nodes.
4. Faces: at every node the edges are ordered counter-clockwise about the surface normal
   (node positions projected onto the tangent plane); each half-edge's successor is the edge
   just clockwise of its reverse. Faces that run along the boundary backwards are the outside
   and are dropped. Interior nodes with two edges (a line passing through a mesh vertex or
   edge) are dropped from the faces; trimmed boundary faces keep the boundary vertices where
   the boundary turns by more than BOUNDARY_CORNER_DEG (elsewhere the trimmed edge is a
   chord of the boundary).
Every output vertex lies on the input surface: it is a barycentric point of an input triangle
(face, three weights). Faces are oriented like the input (counter-clockwise about its normals).
Units: positions in model units; (s, t) in panels.
"""

from dataclasses import dataclass

import numpy as np

BOUNDARY_CORNER_DEG = 15.0  # boundary vertices turning less than this are dropped from faces


@dataclass(frozen=True)
class ExtractedMesh:
    V: np.ndarray            # (k, 3) vertex positions
    faces: list              # lists of vertex indices, counter-clockwise
    face: np.ndarray         # (k,) input triangle holding each vertex
    barycentric: np.ndarray  # (k, 3) its barycentric coordinates in that triangle
    on_boundary: np.ndarray  # (k,) bool
    dropped_faces: int       # graph faces that could not be kept (fold-overs)


def extract_quads(V, F, across, twin, matching, uv):
    """The polygon mesh of the integer iso-lines (see the module docstring).

    V (n, 3), F (m, 3); across, twin (m, 3) the adjacency (cut_graph); matching (m, 3) the
    combed matching; uv (m, 3, 2) the snapped integer-grid map per corner.
    Returns an ExtractedMesh; raises InvalidMeshError for inconsistent arrays.
    """
    from .._native import helper

    out = helper.extract_quads(V, F, across, twin, matching, uv, BOUNDARY_CORNER_DEG)
    index, start = out["index"], out["start"]
    faces = [index[a:b].tolist() for a, b in zip(start[:-1].tolist(), start[1:].tolist())]
    return ExtractedMesh(V=out["V"], faces=faces, face=out["face"],
                         barycentric=out["barycentric"], on_boundary=out["on_boundary"],
                         dropped_faces=int(out["dropped_faces"]))
