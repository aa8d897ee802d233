// extract_quads: the polygon mesh whose edges are the integer iso-lines of a seamless
// integer-grid map (s, t) and the surface boundary (algorithm notes Sec. 6).
//
// A per-triangle arrangement stitched along the edges, as Directional's mesher, but with the
// snapped floating-point values of sspq_workbench.integer_grid_map instead of exact rationals:
// 1. Per mesh edge, once, in the chart of its lower-index face: the points where an integer
//    iso-line of s or t crosses it strictly between its ends, merged into one grid point
//    where the other coordinate is within kGridTolerance of an integer. The other face reads
//    them through the edge's transition (x_g = R^p x_f + T, T rounded to integers), so both
//    sides name the same nodes.
// 2. Per triangle, in its chart, every integer iso-line s = k (and t = k) that meets it in a
//    segment: its two ends (mesh vertices on the line, or crossing nodes of step 1), the grid
//    points strictly inside (nodes of that triangle), chained into graph edges. An iso-line
//    along a mesh edge runs through that edge's nodes (both faces give it; edges are merged).
// 3. The mesh boundary, split at its crossing nodes, joins the graph; all boundary vertices
//    are nodes.
// 4. Faces: at every node the edges are ordered counter-clockwise about the surface normal
//    (vertex: sum of the adjacent faces' cross products; edge node: sum of its faces' unit
//    normals), node positions projected onto the tangent plane; each half-edge's successor is
//    the edge just clockwise of its reverse. Faces that run along the boundary backwards are
//    the outside and are dropped. Interior nodes with two edges (a line passing through a
//    mesh vertex or edge) are dropped from the faces; trimmed boundary faces keep the
//    boundary nodes where the boundary turns by more than boundary_corner_deg (elsewhere the
//    trimmed edge is a chord of the boundary). A face left with fewer than three corners, or
//    with a corner twice (a fold-over of the map), is dropped and counted.
// Deterministic: nodes are numbered in the order the steps above create them (crossings by
// face and edge, then per triangle, then along the boundary), output vertices keep that order
// and faces come in the order they are walked from the lowest node.
//
// Input:  V (n x 3, model units), F (m x 3), counter-clockwise;
//         across (m x 3): the face across edge i (from F(f, i) to F(f, (i + 1) % 3)), -1 on
//         the boundary (edge_topology); twin (m x 3): that edge's index in the face across;
//         matching (m x 3): per interior edge p in 0..3, the transition from the chart of f
//         to that of the face across being x -> R^p x + T, R the quarter turn
//         (s, t) -> (t, -s) (boundary entries are not read);
//         uv (m x 6): per face (s, t) of corners 0, 1, 2 in panels (the map's chart of that
//         face), |s|, |t| <= kMaxParameter;
//         boundary_corner_deg: in [0, 180].
// Output: the polygon mesh (positions in model units, faces counter-clockwise about the
//         input's normals); per vertex the input triangle holding it and its barycentric
//         coordinates there (every vertex lies on the input surface), and whether it is on
//         the boundary; the number of graph faces that were dropped (fold-overs).
// Throws InvalidMeshError for inputs of inconsistent sizes, indices out of range, a face
// using a vertex twice, an adjacency whose two sides disagree, a matching outside 0..3,
// non-finite or too large coordinates or parameters, and a map so fine for its triangles
// that the graph would have more than kMaxNodes nodes (or the line-crossing tests would take
// more than a second or so); std::invalid_argument for a bad boundary_corner_deg.
#pragma once
#include <vector>

#include "polygon_mesh.h"
#include "triangle_mesh.h"

namespace sspq {

// Per face the map's (s, t) at its three corners: s0, t0, s1, t1, s2, t2.
using CornerParameters = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

// A crossing whose other coordinate is this close to an integer is a grid point. The map's
// values near integers are snapped to them exactly (integer_grid_map.SNAP, 1e-6), so this only
// has to absorb the round-off of interpolating along an edge.
constexpr double kGridTolerance = 1e-7;
// Larger parameters (panels) are refused: no panel mesh has that many panels across, and
// iso-line numbers must stay exact integers.
constexpr double kMaxParameter = 1e9;
// Most nodes (iso-line crossings, grid points, boundary vertices) of the graph: a 2M-triangle
// map with panels three edges long has about a million; ten times that means panels far
// smaller than the triangles (or a map that is not seamless) and would take gigabytes.
constexpr int kMaxNodes = 10'000'000;

struct ExtractedQuads {
  PolygonMesh mesh;
  Eigen::VectorXi face;     // per vertex: the input triangle holding it
  Vectors3 barycentric;     // per vertex: its barycentric coordinates in that triangle
  std::vector<char> on_boundary;
  int dropped_faces = 0;
};

ExtractedQuads extract_quads(const Vertices& V, const Faces& F, const Faces& across,
                             const Faces& twin, const Faces& matching,
                             const CornerParameters& uv, double boundary_corner_deg);

}  // namespace sspq
