// planarize_quad_mesh: moves the vertices of a polygon mesh (quads and trimmed boundary
// polygons) until every face is planar within a tolerance, staying close to a reference
// triangle surface, with the boundary on the reference's boundary and the mesh fair.
//
// Local-global projection (Shape-Up / ShapeOp, Bouaziz et al. 2012) with Anderson
// acceleration (Peng et al. 2018). Unknowns X (n x 3); energy, every term a squared length
// (so the weights are dimensionless):
//   w_p sum_f |C_f X_f - T_f|^2        planarity: C_f centres the corners of face f; T_f are
//                                        the centred corners moved along the face's best-fit
//                                        normal until each is within slab_f of the plane (the
//                                        projection onto "flat enough": a face already that
//                                        flat is not pulled flatter, so the mesh moves only
//                                        where it must). slab_f = tolerance / 2, or its input
//                                        deviation + 5% of the tolerance where that is less:
//                                        a face that came flat is held about as flat against
//                                        the pull of its neighbours;
//   w_c sum_(free v) |x_v - s_v|^2      closeness: s_v the point within distance_slack of
//                                        the reference's closest point nearest x_v (so a
//                                        vertex that near the surface is free: planar panels
//                                        may take an offset of up to the slack everywhere
//                                        rather than a large one at a few vertices);
//   w_b sum_(held v) |x_v - b_v|^2      boundary: b_v the point within boundary_slack of p_v
//                                        nearest x_v, p_v the (fixed) point of the reference's
//                                        boundary polyline closest to the input x_v. Held are the
//                                        boundary vertices that start on it (closer than a
//                                        quarter of their shortest edge; where the mesh covers
//                                        only part of the reference its boundary is free).
//                                        Sliding along the boundary gains little and collapses
//                                        short trimmed edges and plan corners;
//   w_x sum_v |P_v (x_v - x_in_v)|^2   position: P_v = I - n_v n_v^T, n_v the mean of the
//                                        input normals of v's faces: the move along the
//                                        surface. Closeness alone lets the mesh slide along
//                                        the surface, and shrinking a grid flattens its panels
//                                        (the twist of a quad goes with its area); the move
//                                        off it is closeness's (local step: the target
//                                        x_in + n n^T (x - x_in) at the current X);
//   w_f |D (X - X_in)|^2                fairness of the change: D the second differences
//                                        along the polylines (polyline_fairness). Penalising
//                                        D X itself would pull a curved shell inwards by about
//                                        kappa h^2 per vertex (8 mm on the sample domes with
//                                        200 mm panels), far more than the tolerance; this
//                                        keeps the input's fairness and leaves a planar input
//                                        where it is.
// Local step: T_f and s_v at the current X. Global step: the normal equations, one matrix
// for x, y and z, factored by CHOLMOD (pattern analysed once, refactored only when a weight
// grows). Anderson acceleration combines the last `history` steps into the one whose fixed-
// point residual is smallest, and falls back to the plain step whenever that would raise the
// energy.
// Weights: the defaults here hold every vertex to its anchor exactly (no distance slack);
// sspq_workbench.planarize passes a slack of half its split distance and the weights that go
// with it (PlanarizeWeights says how they were chosen: with the slack, closeness as strong as
// planarity and a weaker boundary). Planarity starts 200 times stronger than closeness here,
// so that the first steps already aim at the constrained solution (starting weak and growing
// slowly takes many more iterations and moves the mesh farther). Planarity is the fabrication requirement:
// when the largest deviation has fallen by less than 10% in 10 iterations, w_p is multiplied
// by 4 and w_b by 2 (up to w_p = 1e4 times its start). At that largest weight the iteration
// stops as "stalled" once the deviation falls by less than 1% in 30 iterations: the input is
// too far from any planar-quad mesh with this boundary. Such inputs exist: a grid that is not
// a conjugate net cannot be planar with its vertices on the surface; the planar panels along
// a straight boundary line all contain that line and share edges, so they are one plane (a
// flat band along each straight edge of a vault); a panel with three corners on a planar
// boundary curve lies in that curve's plane. The reported distances say what planarity cost.
// Where an input is far from planar, narrow faces can fold (a collapsed face is planar):
// a step that would turn a face over or make it cross itself is halved (up to 6 times), and
// if it still would, the iteration stops there ("folding", with the faces it would fold);
// no face that was a simple polygon comes out turned over or crossing itself.
// Stops when every face deviates at most `tolerance` from its best-fit plane (deviation as in
// polygon_planes) and every face that came within the tolerance at most its input deviation +
// 10% of the tolerance (planarisation does not make a panel less flat than it came), or 30
// iterations after every face was first within the tolerance (what holds the rest is
// closeness or the boundary; sspq_workbench.planarize reports those faces); when stalled or
// folding; or after max_iterations global steps.
//
// Progress, per iteration: the share of the largest deviation's way down to the tolerance (on
// a log scale), or of max_iterations when that is more.
// Input:  mesh (checked: check_polygon_mesh, polygon_vertex_rings, polygon_planes), the
//         reference surface, parameters (tolerance in the mesh's length unit), progress.
// Output: the moved vertices; per iteration k (k = 0: the input) the largest face deviation,
//         the mean and largest vertex distance to the reference surface (mesh units) and w_p;
//         why it stopped; which vertices were held on the boundary.
// Throws InvalidMeshError for a bad mesh, std::invalid_argument for bad parameters,
// Cancelled when progress asks to stop.
#pragma once
#include <vector>

#include "polygon_mesh.h"
#include "progress_callback.h"
#include "reference_surface.h"

namespace sspq {

struct PlanarizeParameters {
  double tolerance = 0.5;           // mesh units, > 0
  int max_iterations = 1000;        // >= 0
  double planarity_weight = 1000.0;  // w_p at the start, > 0
  double closeness_weight = 5.0;     // w_c, > 0
  double boundary_weight = 3000.0;   // w_b at the start, > 0
  double fairness_weight = 0.01;     // w_f, >= 0
  double position_weight = 0.3;      // w_x, >= 0
  int history = 5;                  // Anderson acceleration depth; 0: plain local-global
  double distance_slack = 0.0;      // mesh units, >= 0: closeness pulls only beyond
  double boundary_slack = 0.0;      // mesh units, >= 0: the boundary pulls only beyond
};

struct PlanarizeIteration {
  double max_deviation, mean_distance, max_distance, planarity_weight;
};

// Why the iteration stopped: every face within the tolerance; no progress at the largest
// planarity weight; the next step would have folded a face (turned it over or made it cross
// itself: the result is the last iterate without); max_iterations reached.
enum class PlanarizeStop { tolerance, stalled, folding, iteration_limit };

struct PlanarizeResult {
  Vertices V;
  std::vector<PlanarizeIteration> history;  // history.size() - 1 iterations were made
  PlanarizeStop stop = PlanarizeStop::iteration_limit;
  std::vector<char> held;                   // per vertex: kept on the reference's boundary
  std::vector<int> folding_faces;           // stop "folding": the faces the step would fold
};

PlanarizeResult planarize_quad_mesh(const PolygonMesh& mesh, const ReferenceSurface& reference,
                                    const PlanarizeParameters& parameters,
                                    const Progress& progress = {});

}  // namespace sspq
