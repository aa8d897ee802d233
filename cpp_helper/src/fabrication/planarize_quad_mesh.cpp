#include "planarize_quad_mesh.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mesh_error.h"
#include "parallel_exceptions.h"
#include "polygon_planes.h"
#include "polygon_vertex_rings.h"
#include "polyline_fairness.h"

namespace sspq {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// Continuation: w_p grows by this factor, up to max_weight_growth times its start, when the
// largest deviation has fallen by less than stall_ratio over stall_window iterations.
constexpr double weight_growth = 4.0;
// The boundary weight grows at half that rate: planarity (the fabrication requirement) wins a
// conflict with the boundary in the end.
constexpr double boundary_growth = 2.0;
constexpr double max_weight_growth = 1e4;
constexpr int stall_window = 10;
constexpr double stall_ratio = 0.9;
// At the largest weight it stops ("stalled") once the largest deviation has fallen by less
// than 1% in 30 iterations.
constexpr int final_window = 30;
constexpr double final_ratio = 0.99;
// Once every face is within the tolerance, the faces that came within it and are now above
// their limit (face_limits) get this many more iterations to come back; the weights stay.
constexpr int settle_iterations = 30;
// A step that would fold a face is halved up to this many times before the iteration stops.
constexpr int max_step_halvings = 6;
// Below this many faces or vertices a loop of one iteration takes about a millisecond, and on
// a busy machine waiting for a second thread costs more than it saves.
constexpr int parallel_size = 20000;

void check_parameters(const PlanarizeParameters& p) {
  auto require = [](bool ok, const std::string& what, double value) {
    if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(value));
  };
  auto positive = [](double w) { return std::isfinite(w) && w > 0; };
  require(positive(p.tolerance), "tolerance must be a length > 0", p.tolerance);
  require(p.max_iterations >= 0, "max_iterations must be >= 0", p.max_iterations);
  require(positive(p.planarity_weight), "planarity_weight must be > 0", p.planarity_weight);
  require(positive(p.closeness_weight), "closeness_weight must be > 0", p.closeness_weight);
  require(positive(p.boundary_weight), "boundary_weight must be > 0", p.boundary_weight);
  require(std::isfinite(p.fairness_weight) && p.fairness_weight >= 0,
          "fairness_weight must be >= 0", p.fairness_weight);
  require(std::isfinite(p.position_weight) && p.position_weight >= 0,
          "position_weight must be >= 0", p.position_weight);
  require(p.history >= 0, "history must be >= 0", p.history);
  require(std::isfinite(p.distance_slack) && p.distance_slack >= 0,
          "distance_slack must be a length >= 0", p.distance_slack);
  require(std::isfinite(p.boundary_slack) && p.boundary_slack >= 0,
          "boundary_slack must be a length >= 0", p.boundary_slack);
}

// The boundary vertices that lie on the reference's boundary: closer to it than a quarter of
// their shortest edge.
std::vector<char> boundary_on_reference(const PolygonMesh& mesh, const VertexRings& rings,
                                        const ReferenceSurface& reference) {
  std::vector<char> held(mesh.V.rows(), 0);
  if (!reference.has_boundary()) return held;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (!rings.on_boundary[v]) continue;
    const Eigen::Vector3d x = mesh.V.row(v).transpose();
    double shortest = std::numeric_limits<double>::infinity();
    for (int k = rings.start[v]; k < rings.start[v + 1]; ++k)
      shortest = std::min(shortest, (mesh.V.row(rings.neighbour[k]).transpose() - x).norm());
    held[v] = (reference.closest_boundary_point(x) - x).norm() < 0.25 * shortest;
  }
  return held;
}

// sum_f S_f^T C_f S_f: (i, j) gains [i == j] - 1/k for the corners i, j of a face of k corners.
Sparse planarity_matrix(const PolygonMesh& mesh) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int k = mesh.corner_count(f);
    for (int a = mesh.start[f]; a < mesh.start[f + 1]; ++a)
      for (int b = mesh.start[f]; b < mesh.start[f + 1]; ++b)
        entries.emplace_back(mesh.index[a], mesh.index[b], (a == b ? 1.0 : 0.0) - 1.0 / k);
  }
  const Eigen::Index n = mesh.V.rows();
  Sparse A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

// Per face, how far its corners may end from its plane: tolerance / 2, and for a face flatter
// than that in the input its input deviation plus keep_margin x tolerance, so that a face
// that came within the tolerance is not pushed less flat by its neighbours.
constexpr double keep_margin = 0.05;
Eigen::VectorXd face_slabs(const Scalars& input_deviation, double tolerance) {
  return (input_deviation.array() + keep_margin * tolerance).min(0.5 * tolerance);
}

// Per face, the deviation at which it is done: the tolerance, or for a face within the
// tolerance in the input its input deviation + 2 keep_margin x tolerance where that is less.
Eigen::VectorXd face_limits(const Scalars& input_deviation, double tolerance) {
  Eigen::VectorXd limit(input_deviation.size());
  for (Eigen::Index f = 0; f < limit.size(); ++f)
    limit(f) = input_deviation(f) > tolerance
                   ? tolerance
                   : std::min(tolerance, input_deviation(f) + 2 * keep_margin * tolerance);
  return limit;
}

// Everything the local step finds at X.
struct LocalStep {
  Eigen::MatrixXd planarity_rhs;  // sum_f S_f^T T_f (n x 3)
  Vertices anchor;                // s_v or b_v
  Vertices position_target;       // t_v: x_in + n_v n_v^T (x_v - x_in)
  Scalars distance;               // to the reference surface
  Vertices on_surface;            // the reference's closest point (the next step's hint)
  double max_deviation = 0;       // largest corner distance from a best-fit plane
  double worst_ratio = 0;         // largest deviation / limit over the faces
  double planarity_energy = 0;    // sum_f |C_f X_f - T_f|^2
  double anchor_energy = 0;       // sum_v w_v |x_v - anchor_v|^2
  double position_energy = 0;     // w_x sum_v |x_v - t_v|^2
  int folded_faces = 0;           // input faces now turned over or crossing themselves
  std::vector<char> folded;       // per face: one of those
};

struct Problem {
  const PolygonMesh& mesh;
  const ReferenceSurface& reference;
  const std::vector<char>& held;
  Vertices boundary_point;        // held vertices: the input's closest boundary point
  Vectors3 input_normal;          // per face: its best-fit normal in the input
  Vectors3 vertex_normal;         // per vertex: the mean of its faces' input normals
  std::vector<char> input_simple; // per face: its input outline does not cross itself
  Eigen::VectorXd anchor_weight;  // w_b (grown) on held vertices, w_c elsewhere
  double position_weight;         // w_x
  Sparse fairness;                // w_f D^T D
  Eigen::MatrixXd fixed_rhs;      // w_f D^T D X_in
  Eigen::VectorXd slab;           // per face: how far a corner may be from its plane
  Eigen::VectorXd limit;          // per face: the deviation at which it is done
  double slack;                   // how far a free vertex may be from the surface
  double boundary_slack;          // how far a held vertex may be from its boundary point
};

// The point nearest x within `radius` of `centre`.
Eigen::Vector3d within(const Eigen::Vector3d& x, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d offset = x - centre;
  const double length = offset.norm();
  return length <= radius ? x : Eigen::Vector3d(centre + (radius / length) * offset);
}

void local_step(const Problem& problem, const Vertices& X, Vectors3& corner_target,
                LocalStep& out) {
  const PolygonMesh& mesh = problem.mesh;
  const int m = mesh.face_count(), n = static_cast<int>(X.rows());
  double max_deviation = 0, worst_ratio = 0, planarity_energy = 0;
  int folded_faces = 0;
  out.folded.assign(m, 0);
  ParallelExceptions errors;
#pragma omp parallel for schedule(static) if (m > parallel_size) \
    reduction(max : max_deviation, worst_ratio) reduction(+ : planarity_energy, folded_faces)
  for (int f = 0; f < m; ++f)
    errors.run([&] {
      const int k = mesh.corner_count(f), first = mesh.start[f];
      Vectors3 P(k, 3);
      for (int c = 0; c < k; ++c) P.row(c) = X.row(mesh.index[first + c]);
      P.rowwise() -= P.colwise().mean();
      Eigen::Vector3d area = Eigen::Vector3d::Zero();
      for (int c = 0; c < k; ++c) area += P.row(c).transpose().cross(P.row((c + 1) % k).transpose());
      const Eigen::Vector3d normal = best_fit_normal(P, area);
      const Eigen::VectorXd height = P * normal;
      const double deviation = height.cwiseAbs().maxCoeff();
      max_deviation = std::max(max_deviation, deviation);
      worst_ratio = std::max(worst_ratio, deviation / problem.limit(f));
      if (problem.input_simple[f] && (normal.dot(problem.input_normal.row(f)) <= 0 ||
                                      polygon_crosses_itself(P, normal))) {
        ++folded_faces;
        out.folded[f] = 1;
      }
      Eigen::VectorXd excess(k);
      for (int c = 0; c < k; ++c)
        excess(c) = height(c) - std::clamp(height(c), -problem.slab(f), problem.slab(f));
      excess.array() -= excess.mean();  // the targets stay centred
      planarity_energy += excess.squaredNorm();
      corner_target.middleRows(first, k) = P - excess * normal.transpose();
    });
  errors.rethrow();
  out.max_deviation = max_deviation;
  out.worst_ratio = worst_ratio;
  out.planarity_energy = planarity_energy;
  out.folded_faces = folded_faces;
  out.planarity_rhs.setZero(n, 3);
  for (int f = 0; f < m; ++f)
    for (int a = mesh.start[f]; a < mesh.start[f + 1]; ++a)
      out.planarity_rhs.row(mesh.index[a]) += corner_target.row(a);

  out.anchor.resize(n, 3);
  out.position_target.resize(n, 3);
  out.distance.resize(n);
  // The closest points of an earlier step at nearby positions (this buffer's last use)
  // start the searches; the points found are the same.
  const bool hinted = out.on_surface.rows() == n;
  if (!hinted) out.on_surface.resize(n, 3);
  double anchor_energy = 0, position_energy = 0;
#pragma omp parallel for schedule(static) if (n > parallel_size) \
    reduction(+ : anchor_energy, position_energy)
  for (int v = 0; v < n; ++v)
    errors.run([&] {
      const Eigen::Vector3d x = X.row(v).transpose();
      const Eigen::Vector3d x_in = problem.mesh.V.row(v).transpose();
      const Eigen::Vector3d normal = problem.vertex_normal.row(v).transpose();
      const Eigen::Vector3d target = x_in + normal.dot(x - x_in) * normal;
      out.position_target.row(v) = target.transpose();
      position_energy += problem.position_weight * (x - target).squaredNorm();
      const Eigen::Vector3d on_surface =
          hinted ? problem.reference.closest_point(x, out.on_surface.row(v).transpose())
                 : problem.reference.closest_point(x);
      out.on_surface.row(v) = on_surface.transpose();
      const Eigen::Vector3d anchor =
          problem.held[v] ? within(x, problem.boundary_point.row(v).transpose(),
                                   problem.boundary_slack)
                          : within(x, on_surface, problem.slack);
      out.distance(v) = (on_surface - x).norm();
      out.anchor.row(v) = anchor.transpose();
      anchor_energy += problem.anchor_weight(v) * (anchor - x).squaredNorm();
    });
  errors.rethrow();
  out.anchor_energy = anchor_energy;
  out.position_energy = position_energy;
}

// The energy at X whose local step is `local`, for planarity weight w_p.
double energy(const Problem& problem, const Vertices& X, const LocalStep& local, double w_p) {
  const Eigen::MatrixXd change = X - problem.mesh.V;
  const double fairness = (change.transpose() * (problem.fairness * change)).trace();
  return w_p * local.planarity_energy + local.anchor_energy + fairness + local.position_energy;
}

}  // namespace

PlanarizeResult planarize_quad_mesh(const PolygonMesh& mesh, const ReferenceSurface& reference,
                                    const PlanarizeParameters& parameters,
                                    const Progress& progress) {
  check_parameters(parameters);
  check_polygon_mesh(mesh);
  const VertexRings rings = polygon_vertex_rings(mesh);
  const PolygonPlanes input_planes = polygon_planes(mesh);  // also rejects degenerate faces
  const int n = static_cast<int>(mesh.V.rows());
  const std::vector<char> held = boundary_on_reference(mesh, rings, reference);

  Problem problem{mesh,       reference, held, Vertices::Zero(n, 3), input_planes.normal, {},
                  std::vector<char>(mesh.face_count()), Eigen::VectorXd(n),
                  parameters.position_weight, {}, {},
                  face_slabs(input_planes.deviation, parameters.tolerance),
                  face_limits(input_planes.deviation, parameters.tolerance),
                  parameters.distance_slack, parameters.boundary_slack};
  for (int f = 0; f < mesh.face_count(); ++f) {
    Vectors3 P(mesh.corner_count(f), 3);
    for (int c = 0; c < P.rows(); ++c) P.row(c) = mesh.V.row(mesh.index[mesh.start[f] + c]);
    P.rowwise() -= P.colwise().mean();
    problem.input_simple[f] = !polygon_crosses_itself(P, input_planes.normal.row(f).transpose());
  }
  for (int v = 0; v < n; ++v)
    if (held[v])
      problem.boundary_point.row(v) =
          reference.closest_boundary_point(mesh.V.row(v).transpose()).transpose();
  for (int v = 0; v < n; ++v)
    problem.anchor_weight(v) = held[v] ? parameters.boundary_weight : parameters.closeness_weight;
  const Sparse D = polyline_fairness(rings);
  problem.fairness = parameters.fairness_weight * Sparse(D.transpose() * D);
  problem.fixed_rhs = problem.fairness * mesh.V;
  problem.vertex_normal.setZero(n, 3);
  for (int f = 0; f < mesh.face_count(); ++f)
    for (int a = mesh.start[f]; a < mesh.start[f + 1]; ++a)
      problem.vertex_normal.row(mesh.index[a]) += input_planes.normal.row(f);
  problem.vertex_normal.rowwise().normalize();
  const Sparse planarity = planarity_matrix(mesh);

  double w_p = parameters.planarity_weight;
  Eigen::CholmodDecomposition<Sparse, Eigen::Lower> solver;
  solver.cholmod().print = 0;  // failures are reported by exception, not on stderr
  bool analysed = false;       // the pattern does not change with the weights
  auto factorise = [&] {
    Sparse M = w_p * planarity + problem.fairness;
    M.diagonal() += problem.anchor_weight;
    M.diagonal().array() += problem.position_weight;
    if (!analysed) solver.analyzePattern(M);
    analysed = true;
    solver.factorize(M);
    if (solver.info() != Eigen::Success)
      throw InvalidMeshError("planarisation: the sparse Cholesky factorisation failed");
  };
  factorise();
  auto global_step = [&](const LocalStep& local) -> Vertices {
    const Eigen::MatrixXd rhs = w_p * local.planarity_rhs +
                                problem.anchor_weight.asDiagonal() * local.anchor +
                                problem.position_weight * local.position_target +
                                problem.fixed_rhs;
    return solver.solve(rhs);
  };

  // Anderson acceleration on the flattened positions: columns of the last differences of
  // G(X) and of the residual G(X) - X.
  const Eigen::Index size = 3 * static_cast<Eigen::Index>(n);
  const int depth = parameters.history;
  Eigen::MatrixXd dG(size, depth), dF(size, depth);
  int columns = 0, next_column = 0;
  Eigen::VectorXd G_previous, F_previous;
  auto flat = [size](const Vertices& X) { return Eigen::Map<const Eigen::VectorXd>(X.data(), size); };

  PlanarizeResult result;
  result.held = held;
  result.V = mesh.V;
  Vertices& X = result.V;
  Vectors3 corner_target(mesh.index.size(), 3);
  LocalStep local, trial;
  local_step(problem, X, corner_target, local);
  double E = energy(problem, X, local, w_p);
  int last_growth = 0;
  int reached = -1;  // the first iteration with every face within the tolerance
  for (int k = 0;; ++k) {
    result.history.push_back(
        {local.max_deviation, local.distance.mean(), local.distance.maxCoeff(), w_p});
    const bool within_tolerance = local.max_deviation <= parameters.tolerance;
    if (within_tolerance && reached < 0) reached = k;
    if (within_tolerance && (local.worst_ratio <= 1.0 || k - reached >= settle_iterations)) {
      result.stop = PlanarizeStop::tolerance;
      break;
    }
    if (k == parameters.max_iterations) {
      result.stop = PlanarizeStop::iteration_limit;
      break;
    }
    progress.report(std::max(
        std::log(local.max_deviation / result.history[0].max_deviation) /
            std::log(parameters.tolerance / result.history[0].max_deviation),
        static_cast<double>(k) / parameters.max_iterations));
    auto stalled_over = [&](int window, double ratio) {
      return !within_tolerance && k - last_growth >= window &&
             local.max_deviation > ratio * result.history[k - window].max_deviation;
    };
    const bool at_cap = w_p * weight_growth > max_weight_growth * parameters.planarity_weight;
    if (at_cap && stalled_over(final_window, final_ratio)) {
      result.stop = PlanarizeStop::stalled;
      break;
    }
    if (!at_cap && stalled_over(stall_window, stall_ratio)) {
      w_p *= weight_growth;
      for (int v = 0; v < n; ++v)
        if (held[v]) problem.anchor_weight(v) *= boundary_growth;
      factorise();
      E = energy(problem, X, local, w_p);
      columns = next_column = 0;  // the fixed-point map has changed
      G_previous.resize(0);
      last_growth = k;
    }

    const Vertices G = global_step(local);
    const Eigen::VectorXd g = flat(G), residual = g - flat(X);
    if (depth > 0 && G_previous.size() == size) {
      dG.col(next_column) = g - G_previous;
      dF.col(next_column) = residual - F_previous;
      next_column = (next_column + 1) % depth;
      columns = std::min(columns + 1, depth);
    }
    G_previous = g;
    F_previous = residual;
    if (columns > 0) {
      const Eigen::VectorXd theta =
          dF.leftCols(columns).colPivHouseholderQr().solve(residual);
      const Eigen::VectorXd accelerated = g - dG.leftCols(columns) * theta;
      const Vertices candidate = Eigen::Map<const Vertices>(accelerated.data(), n, 3);
      local_step(problem, candidate, corner_target, trial);
      const double E_candidate = energy(problem, candidate, trial, w_p);
      if (E_candidate < E && trial.folded_faces == 0) {
        X = candidate;
        std::swap(local, trial);
        E = E_candidate;
        continue;
      }
    }
    // The plain step, shortened while it would fold a face (a collapsed face is planar).
    Vertices step = G - X;
    local_step(problem, G, corner_target, trial);
    for (int halving = 0; trial.folded_faces > 0 && halving < max_step_halvings; ++halving) {
      step *= 0.5;
      local_step(problem, X + step, corner_target, trial);
    }
    if (trial.folded_faces > 0) {  // X is the last iterate with every face intact
      result.stop = PlanarizeStop::folding;
      for (int f = 0; f < mesh.face_count(); ++f)
        if (trial.folded[f]) result.folding_faces.push_back(f);
      break;
    }
    if (step.cwiseAbs().maxCoeff() < (G - X).cwiseAbs().maxCoeff()) {
      columns = next_column = 0;  // a shortened step is no fixed-point step
      G_previous.resize(0);
    }
    X += step;
    std::swap(local, trial);
    E = energy(problem, X, local, w_p);
  }
  return result;
}

}  // namespace sspq
