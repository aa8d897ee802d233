// Planarisation and the polygon-mesh measures: vertex rings, best-fit planes, gamma and phi,
// the reference surface, and planarize_quad_mesh on grids with known answers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "mesh_error.h"
#include "planarize_quad_mesh.h"
#include "polygon_planes.h"
#include "polygon_vertex_rings.h"
#include "progress_recorder.h"
#include "quad_mesh_measures.h"
#include "reference_surface.h"
#include "test_meshes.h"

using namespace sspq;

namespace {

// A (nu + 1) x (nv + 1) grid of quads over [0, width] x [0, height] lifted by z(x, y),
// counter-clockwise seen from +z; vertex (i, j) is j * (nu + 1) + i.
PolygonMesh quad_grid(int nu, int nv, double width, double height,
                      const std::function<double(double, double)>& z) {
  PolygonMesh mesh;
  mesh.V.resize((nu + 1) * (nv + 1), 3);
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double x = width * i / nu, y = height * j / nv;
      mesh.V.row(id(i, j)) << x, y, z(x, y);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      mesh.index.insert(mesh.index.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      mesh.start.push_back(static_cast<int>(mesh.index.size()));
    }
  return mesh;
}

// A fine triangulation of the same lifted rectangle: the reference surface.
test::Mesh reference_grid(int n, double width, double height,
                          const std::function<double(double, double)>& z) {
  return test::grid_surface(n, n, [&](double s, double t) {
    return Eigen::Vector3d(width * s, height * t, z(width * s, height * t));
  });
}

double max_boundary_distance(const PolygonMesh& mesh, const Vertices& X,
                             const ReferenceSurface& reference) {
  const VertexRings rings = polygon_vertex_rings(mesh);
  double worst = 0;
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if (rings.on_boundary[v]) {
      const Eigen::Vector3d x = X.row(v).transpose();
      worst = std::max(worst, (reference.closest_boundary_point(x) - x).norm());
    }
  return worst;
}

PolygonMesh with_positions(PolygonMesh mesh, const Vertices& V) {
  mesh.V = V;
  return mesh;
}

template <class Call>
void expect_invalid_mesh(Call&& call, const std::string& fragment) {
  try {
    call();
    FAIL() << "expected InvalidMeshError mentioning '" << fragment << "'";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PolygonVertexRings, GridRingsContinueParameterLines) {
  const PolygonMesh mesh = quad_grid(3, 3, 3, 3, [](double, double) { return 0.0; });
  const VertexRings rings = polygon_vertex_rings(mesh);
  const int v = 1 * 4 + 1;  // interior vertex (1, 1)
  ASSERT_EQ(rings.valence(v), 4);
  EXPECT_FALSE(rings.on_boundary[v]);
  const int* r = &rings.neighbour[rings.start[v]];
  // Opposite entries are the neighbours on one grid line: they differ by 2 in i or in j.
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d a = mesh.V.row(r[k]), b = mesh.V.row(r[k + 2]), p = mesh.V.row(v);
    EXPECT_NEAR((a + b - 2 * p).norm(), 0.0, 1e-15);
  }
  // A boundary vertex (1, 0): three neighbours, the boundary ones first and last.
  const int w = 1;
  ASSERT_EQ(rings.valence(w), 3);
  EXPECT_TRUE(rings.on_boundary[w]);
  const int* s = &rings.neighbour[rings.start[w]];
  EXPECT_EQ(std::min(s[0], s[2]), 0);
  EXPECT_EQ(std::max(s[0], s[2]), 2);
  EXPECT_EQ(s[1], 5);
  // Corner vertex: two neighbours, both on the boundary.
  EXPECT_EQ(rings.valence(0), 2);
  EXPECT_TRUE(rings.on_boundary[0]);
}

TEST(PolygonVertexRings, RejectsBadTopology) {
  PolygonMesh flipped = quad_grid(2, 1, 2, 1, [](double, double) { return 0.0; });
  std::reverse(flipped.index.begin() + 4, flipped.index.end());
  expect_invalid_mesh([&] { polygon_vertex_rings(flipped); }, "same direction");

  // Two quads sharing only vertex 2 (a bow tie).
  PolygonMesh bow_tie;
  bow_tie.V.resize(7, 3);
  bow_tie.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 1, 0, 2, 2, 0, 1, 2, 0;
  bow_tie.index = {0, 1, 2, 3, 2, 4, 5, 6};
  bow_tie.start = {0, 4, 8};
  expect_invalid_mesh([&] { polygon_vertex_rings(bow_tie); }, "non-manifold vertex");

  PolygonMesh unused = quad_grid(1, 1, 1, 1, [](double, double) { return 0.0; });
  unused.V.conservativeResize(5, 3);
  unused.V.row(4) << 5, 5, 5;
  expect_invalid_mesh([&] { polygon_vertex_rings(unused); }, "vertex 4 is used by no face");
}

TEST(PolygonPlanes, TwistedQuadDeviationIsHalfTheDiagonalGap) {
  // Corners alternately e above and below z = 0: the best-fit plane is z = 0 and every
  // corner is e from it; the diagonals are 2 e apart.
  const double e = 0.25;
  PolygonMesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, e, 2, 0, -e, 2, 2, e, 0, 2, -e;
  quad.index = {0, 1, 2, 3};
  quad.start = {0, 4};
  const PolygonPlanes planes = polygon_planes(quad);
  EXPECT_NEAR(planes.deviation(0), e, 1e-14);
  EXPECT_NEAR(planes.normal(0, 2), 1.0, 1e-14);  // counter-clockwise seen from +z
  EXPECT_NEAR((planes.centroid.row(0) - Eigen::RowVector3d(1, 1, 0)).norm(), 0.0, 1e-15);

  // Reversed corners: the normal turns round, the deviation does not change.
  std::reverse(quad.index.begin(), quad.index.end());
  EXPECT_NEAR(polygon_planes(quad).normal(0, 2), -1.0, 1e-14);

  PolygonMesh line;
  line.V.resize(3, 3);
  line.V << 0, 0, 0, 1, 1, 1, 2, 2, 2;
  line.index = {0, 1, 2};
  line.start = {0, 3};
  expect_invalid_mesh([&] { polygon_planes(line); }, "face 0 is degenerate");
}

TEST(PolygonPlanes, CrossingOutlinesAreFound) {
  Vectors3 square(4, 3), bow_tie(4, 3), pentagon(5, 3);
  square << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  bow_tie << 0, 0, 0, 1, 1, 0, 1, 0, 0, 0, 1, 0;
  pentagon << 0, 0, 0, 2, 0, 0, 2, 2, 0, 1, -1, 0.1, 0, 2, 0;  // corner 3 pokes through edge 0
  const Eigen::Vector3d up(0, 0, 1);
  EXPECT_FALSE(polygon_crosses_itself(square, up));
  EXPECT_TRUE(polygon_crosses_itself(bow_tie, up));
  EXPECT_TRUE(polygon_crosses_itself(pentagon, up));
  // Seen from the other side the square is as simple.
  EXPECT_FALSE(polygon_crosses_itself(square, Eigen::Vector3d(0, 0, -1)));
}

TEST(QuadMeshMeasures, GammaAndPhiOfKnownMeshes) {
  // Twisted unit-size quad: V = |det(b - a, c - a, d - a)| / 6 = (2 * 2 * 4 e) / 6,
  // A = |d1 x d2| / 2 = 4 (diagonals of length 2 sqrt 2, nearly orthogonal).
  const double e = 0.01;
  PolygonMesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, e, 2, 0, -e, 2, 2, e, 0, 2, -e;
  quad.index = {0, 1, 2, 3};
  quad.start = {0, 4};
  const Eigen::Vector3d a(0, 0, e), b(2, 0, -e), c(2, 2, e), d(0, 2, -e);
  const double volume = std::abs((b - a).dot((c - a).cross(d - a))) / 6;
  const double area = 0.5 * (c - a).cross(d - b).norm();
  QuadMeshMeasures m = quad_mesh_measures(quad, polygon_vertex_rings(quad));
  EXPECT_EQ(m.quad_count, 1);
  EXPECT_NEAR(m.gamma, volume / std::pow(area, 1.5), 1e-15);
  EXPECT_NEAR(volume, 16 * e / 6, 1e-15);
  EXPECT_TRUE(std::isnan(m.phi));  // no interior vertex

  // A planar grid: gamma = 0, phi = 0. Bending the middle column by angle t makes the lines
  // through the middle vertex turn by t: |pi - alpha| = t for one line, 0 for the other.
  PolygonMesh grid = quad_grid(2, 2, 2, 2, [](double, double) { return 0.0; });
  m = quad_mesh_measures(grid, polygon_vertex_rings(grid));
  EXPECT_EQ(m.regular_vertex_count, 1);
  EXPECT_NEAR(m.gamma, 0.0, 1e-15);
  EXPECT_NEAR(m.phi, 0.0, 1e-15);
  const double t = 0.1;
  grid.V.row(4) << 1 + 0.0, 1 + std::tan(t), 0;  // vertex (1, 1) moved along y
  // Its x-line (3 - 4 - 5) now turns by 2 atan(tan t) = 2t at vertex 4; the y-line stays.
  m = quad_mesh_measures(grid, polygon_vertex_rings(grid));
  EXPECT_NEAR(m.phi, (2 * t) / 2, 1e-12);
}

TEST(ReferenceSurface, ClosestPointsAndBoundary) {
  const test::Mesh plane = reference_grid(4, 2, 2, [](double, double) { return 0.0; });
  const ReferenceSurface surface(plane.V, plane.F);
  ASSERT_TRUE(surface.has_boundary());
  const Eigen::Vector3d above(0.5, 0.7, 3.0);
  EXPECT_NEAR((surface.closest_point(above) - Eigen::Vector3d(0.5, 0.7, 0)).norm(), 0, 1e-14);
  EXPECT_NEAR((surface.closest_boundary_point(above) - Eigen::Vector3d(0, 0.7, 0)).norm(), 0,
              1e-14);
  const test::Mesh sphere = test::icosphere(2, 1.0);
  const ReferenceSurface closed(sphere.V, sphere.F);
  EXPECT_FALSE(closed.has_boundary());
  EXPECT_LT(std::abs(closed.closest_boundary_point(Eigen::Vector3d(0, 0, 2)).norm() - 1), 0.02);

  Vertices bad = plane.V;
  bad(3, 1) = std::nan("");
  expect_invalid_mesh([&] { ReferenceSurface surface(bad, plane.F); }, "NaN");
}

// A hint (a point of the surface) changes where the search starts, not the point found: near
// hints (the answer for a point 0.05 away) and far ones (the answer for the antipode).
TEST(ReferenceSurface, HintedClosestPointIsTheClosestPoint) {
  const test::Mesh sphere = test::icosphere(3, 1.0);
  const ReferenceSurface surface(sphere.V, sphere.F);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d expected = surface.closest_point(p);
    const Eigen::Vector3d near = surface.closest_point(p + Eigen::Vector3d(0.03, -0.04, 0));
    const Eigen::Vector3d far = surface.closest_point(-p);
    EXPECT_NEAR((surface.closest_point(p, near) - expected).norm(), 0, 1e-12);
    EXPECT_NEAR((surface.closest_point(p, far) - expected).norm(), 0, 1e-12);
  }
}

// A cylinder of radius 3 m about the y axis over x in [0, 3000], y in [0, 2000]: its grid
// (generators along y) has planar quads with every vertex on the surface.
double cylinder(double x, double) {
  const double radius = 3000;
  return std::sqrt(radius * radius - (x - 1500) * (x - 1500));
}

TEST(ReferenceSurface, DistancesToTheSurfaceAndItsBoundary) {
  const test::Mesh plane = reference_grid(4, 2, 2, [](double, double) { return 0.0; });
  const ReferenceSurface surface(plane.V, plane.F);
  EXPECT_EQ(surface.triangle_count(), plane.F.rows());
  Vertices P(3, 3);
  P << 0.5, 0.7, 3.0,   // above the plane: 3 from it, its boundary point (0, 0.7, 0)
      1.0, 1.0, 0.0,    // in it: 0 from it, 1 from the boundary
      3.0, 1.0, 0.0;    // beside it: 1 from both
  const Scalars to_surface = distances_to_surface(surface, P);
  const Scalars to_boundary = distances_to_boundary(surface, P);
  EXPECT_NEAR(to_surface(0), 3.0, 1e-12);
  EXPECT_NEAR(to_boundary(0), std::sqrt(0.25 + 9.0), 1e-12);
  EXPECT_NEAR(to_surface(1), 0.0, 1e-12);
  EXPECT_NEAR(to_boundary(1), 1.0, 1e-12);
  EXPECT_NEAR(to_surface(2), 1.0, 1e-12);
  EXPECT_NEAR(to_boundary(2), 1.0, 1e-12);
  const test::Mesh sphere = test::icosphere(2, 1.0);
  const ReferenceSurface closed(sphere.V, sphere.F);
  EXPECT_NEAR(distances_to_boundary(closed, P)(0), distances_to_surface(closed, P)(0), 1e-15);
}

// A surface's trees keep no state between uses: planarisations in turn with one surface
// (two tolerances, then the first again) end where each ends with a surface of its own.
TEST(ReferenceSurface, OneSurfaceServesManyPlanarisations) {
  PolygonMesh mesh = quad_grid(15, 10, 3000, 2000, cylinder);
  const VertexRings rings = polygon_vertex_rings(mesh);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> noise(-2.0, 2.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (!rings.on_boundary[v]) mesh.V(v, 2) += noise(random);
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface shared(surface.V, surface.F);
  for (const double tolerance : {0.5, 0.1, 0.5}) {
    PlanarizeParameters parameters;
    parameters.tolerance = tolerance;
    const ReferenceSurface own(surface.V, surface.F);
    const PlanarizeResult with_shared = planarize_quad_mesh(mesh, shared, parameters);
    const PlanarizeResult with_own = planarize_quad_mesh(mesh, own, parameters);
    ASSERT_EQ(with_shared.history.size(), with_own.history.size()) << tolerance;
    EXPECT_LT((with_shared.V - with_own.V).cwiseAbs().maxCoeff(), 1e-9) << tolerance;
    EXPECT_EQ(with_shared.stop, PlanarizeStop::tolerance) << tolerance;
    const Scalars distance = distances_to_surface(shared, with_shared.V);
    EXPECT_NEAR(distance.maxCoeff(), with_shared.history.back().max_distance, 1e-9) << tolerance;
  }
}

TEST(PlanarizeQuadMesh, PerturbedPlanarGridReachesTolerance) {
  const auto flat = [](double, double) { return 0.0; };
  PolygonMesh mesh = quad_grid(12, 10, 1200, 1000, flat);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-3.0, 3.0);  // mm, panels of 100 mm
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) mesh.V(v, 2) = noise(random);
  const double before = polygon_planes(mesh).deviation.maxCoeff();
  ASSERT_GT(before, 1.5);
  const test::Mesh plane = reference_grid(12, 1200, 1000, flat);
  const ReferenceSurface reference(plane.V, plane.F);
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, PlanarizeParameters{});
  EXPECT_EQ(result.stop, PlanarizeStop::tolerance);
  const double after = polygon_planes(with_positions(mesh, result.V)).deviation.maxCoeff();
  EXPECT_LE(after, 0.5);
  EXPECT_NEAR(after, result.history.back().max_deviation, 1e-9);
  EXPECT_EQ(result.history.front().max_deviation, before);
  // The noise is taken out, not added to: every vertex ends nearer the plane than it started.
  EXPECT_LT(result.V.col(2).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_LT(result.history.back().mean_distance, 0.5 * result.history.front().mean_distance);
  // Nothing slides in the plane.
  EXPECT_LT((result.V.leftCols(2) - mesh.V.leftCols(2)).cwiseAbs().maxCoeff(), 0.5);
}

TEST(PlanarizeQuadMesh, BoundaryStaysOnTheReferenceBoundary) {
  // The cylinder grid with its interior vertices moved 2 mm off the surface at random: a
  // planar mesh with this boundary exists (the input itself), so the boundary can stay.
  PolygonMesh mesh = quad_grid(15, 10, 3000, 2000, cylinder);
  const VertexRings rings = polygon_vertex_rings(mesh);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> noise(-2.0, 2.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (!rings.on_boundary[v]) mesh.V(v, 2) += noise(random);
  ASSERT_GT(polygon_planes(mesh).deviation.maxCoeff(), 1.0);
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface reference(surface.V, surface.F);
  for (const double tolerance : {0.5, 0.1}) {
    PlanarizeParameters parameters;
    parameters.tolerance = tolerance;
    const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
    ASSERT_EQ(result.stop, PlanarizeStop::tolerance) << tolerance;
    EXPECT_LE(polygon_planes(with_positions(mesh, result.V)).deviation.maxCoeff(), tolerance);
    // With the default boundary weight (3 x planarity): 0.0208 mm at tolerance 0.1.
    EXPECT_LT(max_boundary_distance(mesh, result.V, reference), 0.25 * tolerance) << tolerance;
    EXPECT_LT(result.history.back().max_distance, 2.0) << tolerance;
  }
}

TEST(PlanarizeQuadMesh, TwistedGridOnAHyperbolicParaboloid) {
  // z = (x - 1000) (y - 1000) / c: a 10 x 10 grid of 160 mm quads along the asymptotic
  // lines over the middle of a 2 m x 2 m reference (so its boundary is free). Each quad has
  // the twist tau = h^2 / c = 3.84 mm (deviation tau / 4). Planar within the tolerance t
  // needs a twist of at most about 2 t, so the vertices must move along the normal by a field
  // delta whose mixed second differences are tau - 2 t: delta = (tau - 2 t) (i - 5) (j - 5)
  // plus any f(i) + g(j), and the smallest is (tau - 2 t) * 25 mm at the grid's corners.
  const double c = 2000.0 * 2000.0 / 600.0;
  const auto hypar = [c](double x, double y) { return (x - 1000) * (y - 1000) / c; };
  PolygonMesh mesh = quad_grid(10, 10, 1600, 1600, [&](double x, double y) {
    return hypar(x + 200, y + 200);
  });
  mesh.V.leftCols(2).array() += 200;
  const double tau = 160.0 * 160.0 / c;
  EXPECT_NEAR(polygon_planes(mesh).deviation.maxCoeff(), tau / 4, 1e-3);
  const test::Mesh surface = reference_grid(80, 2000, 2000, hypar);
  const ReferenceSurface reference(surface.V, surface.F);
  for (const double tolerance : {0.5, 0.2}) {
    PlanarizeParameters parameters;
    parameters.tolerance = tolerance;
    const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
    ASSERT_EQ(result.stop, PlanarizeStop::tolerance) << tolerance;
    EXPECT_LE(polygon_planes(with_positions(mesh, result.V)).deviation.maxCoeff(), tolerance);
    const double needed = (tau - 2 * tolerance) * 25;
    EXPECT_GT(result.history.back().max_distance, 0.5 * needed) << tolerance;
    EXPECT_LT(result.history.back().max_distance, 1.5 * needed) << tolerance;
    // It moves off the surface, not along it: shrinking the grid in plan would also flatten
    // its quads (the twist goes with the area), at the cost of the panel layout.
    EXPECT_LT((result.V.leftCols(2) - mesh.V.leftCols(2)).cwiseAbs().maxCoeff(), 0.25 * needed);
  }
}

TEST(PlanarizeQuadMesh, PlanarMeshIsLeftUnchanged) {
  const PolygonMesh mesh = quad_grid(15, 8, 3000, 2000, cylinder);
  ASSERT_LT(polygon_planes(mesh).deviation.maxCoeff(), 1e-9);
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface reference(surface.V, surface.F);
  PlanarizeParameters parameters;
  parameters.tolerance = 1e-6;
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
  EXPECT_EQ(result.stop, PlanarizeStop::tolerance);
  EXPECT_EQ(result.history.size(), 1u);
  EXPECT_EQ((result.V - mesh.V).cwiseAbs().maxCoeff(), 0.0);
}

TEST(PlanarizeQuadMesh, FlatEnoughFacesAreNotPulledFlatter) {
  // One vertex of the cylinder grid lifted by 4 mm: its four quads deviate by about 1 mm.
  // The planariser stops as soon as they are within the tolerance, and the vertices far from
  // the bump hardly move (0.02 mm beyond 1000 mm, 0.09 mm at 800 mm).
  PolygonMesh mesh = quad_grid(15, 10, 3000, 2000, cylinder);
  const int bump = 5 * 16 + 7;
  mesh.V(bump, 2) += 4.0;
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface reference(surface.V, surface.F);
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, PlanarizeParameters{});
  ASSERT_EQ(result.stop, PlanarizeStop::tolerance);
  const PolygonPlanes after = polygon_planes(with_positions(mesh, result.V));
  EXPECT_LE(after.deviation.maxCoeff(), 0.5);
  EXPECT_GT(after.deviation.maxCoeff(), 0.1);  // not flatter than asked
  const Eigen::VectorXd moved = (result.V - mesh.V).rowwise().norm();
  for (int v = 0; v < mesh.V.rows(); ++v)
    if ((mesh.V.row(v) - mesh.V.row(bump)).norm() > 1000) EXPECT_LT(moved(v), 0.05) << v;
  // The other faces were planar (1e-9): they end at most 10% of the tolerance from flat
  // (each is held to its input deviation + 5% of the tolerance; 0.034 mm measured).
  const PolygonPlanes before = polygon_planes(mesh);
  int flat_faces = 0;
  for (int f = 0; f < mesh.face_count(); ++f)
    if (before.deviation(f) < 1e-6) {
      ++flat_faces;
      EXPECT_LE(after.deviation(f), 0.05) << f;
    }
  EXPECT_EQ(flat_faces, mesh.face_count() - 4);
}

TEST(PlanarizeQuadMesh, ClosenessPullsOnlyBeyondTheDistanceSlack) {
  // A planar grid 6 mm above a flat reference that reaches 200 mm beyond it on every side (so
  // no vertex is held on the boundary), one vertex lifted 4 mm more so that there is work to
  // do. Closeness as strong as planarity: with a slack of 5 mm the vertices far from the bump
  // come down to 5 mm from the reference, no nearer; with a slack of 7 mm they stay at 6 mm.
  const auto lifted = [](double, double) { return 6.0; };
  PolygonMesh mesh = quad_grid(12, 12, 1200, 1200, lifted);
  mesh.V.leftCols(2).array() += 200;
  const int bump = 6 * 13 + 6;
  mesh.V(bump, 2) += 4.0;
  const test::Mesh plane = reference_grid(16, 1600, 1600, [](double, double) { return 0.0; });
  const ReferenceSurface reference(plane.V, plane.F);
  for (const double slack : {5.0, 7.0}) {
    PlanarizeParameters parameters;
    parameters.closeness_weight = parameters.planarity_weight;
    parameters.distance_slack = slack;
    const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
    ASSERT_EQ(result.stop, PlanarizeStop::tolerance) << slack;
    EXPECT_EQ(std::count(result.held.begin(), result.held.end(), 1), 0);
    EXPECT_LE(polygon_planes(with_positions(mesh, result.V)).deviation.maxCoeff(), 0.5);
    for (int v = 0; v < mesh.V.rows(); ++v)
      if ((mesh.V.row(v) - mesh.V.row(bump)).norm() > 500)
        EXPECT_NEAR(result.V(v, 2), std::min(slack, 6.0), 0.05) << slack << " " << v;
  }
}

TEST(PlanarizeQuadMesh, TrimmedBoundaryPolygonsArePlanarised) {
  // On the cylinder grid: a hexagon merged from two quads between the same two generators,
  // one of its corners lifted 2 mm, and a pentagon with an extra corner on the straight outer
  // edge x = 3000, lifted 3 mm off the surface there.
  const int nu = 6, nv = 4, r = nu + 1;
  const PolygonMesh grid = quad_grid(nu, nv, 3000, 2000, cylinder);
  PolygonMesh mesh;
  mesh.V = grid.V;
  mesh.V.conservativeResize(grid.V.rows() + 1, 3);
  const int extra = static_cast<int>(grid.V.rows());
  mesh.V.row(extra) << 3000, 750, cylinder(3000, 750) + 3.0;
  auto id = [&](int i, int j) { return j * r + i; };
  mesh.V(id(2, 2), 2) += 2.0;
  std::vector<std::vector<int>> faces;
  int hexagon = -1, pentagon = -1;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      if (j == 2 && i == 2) continue;  // merged into the hexagon
      if (j == 1 && i == 2) {
        hexagon = static_cast<int>(faces.size());
        faces.push_back({id(2, 1), id(3, 1), id(3, 2), id(3, 3), id(2, 3), id(2, 2)});
      } else if (j == 1 && i == nu - 1) {
        pentagon = static_cast<int>(faces.size());
        faces.push_back({id(i, j), id(i + 1, j), extra, id(i + 1, j + 1), id(i, j + 1)});
      } else {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  for (const auto& face : faces) {
    mesh.index.insert(mesh.index.end(), face.begin(), face.end());
    mesh.start.push_back(static_cast<int>(mesh.index.size()));
  }
  const PolygonPlanes before = polygon_planes(mesh);
  ASSERT_GT(before.deviation(hexagon), 0.5);
  ASSERT_GT(before.deviation(pentagon), 0.5);
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface reference(surface.V, surface.F);
  PlanarizeParameters parameters;
  parameters.tolerance = 0.05;
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
  ASSERT_EQ(result.stop, PlanarizeStop::tolerance);
  EXPECT_LE(polygon_planes(with_positions(mesh, result.V)).deviation.maxCoeff(), 0.05);
  // The extra corner started 3 mm off the boundary line: it is back on it.
  const Eigen::Vector3d x = result.V.row(extra).transpose();
  EXPECT_LT((reference.closest_boundary_point(x) - x).norm(), 0.05);
  EXPECT_LT(max_boundary_distance(mesh, result.V, reference), 0.05);
}

TEST(PlanarizeQuadMesh, IterationLimitIsReported) {
  PolygonMesh mesh = quad_grid(15, 10, 3000, 2000, cylinder);
  mesh.V(5 * 16 + 7, 2) += 4.0;
  const test::Mesh surface = reference_grid(60, 3000, 2000, cylinder);
  const ReferenceSurface reference(surface.V, surface.F);
  PlanarizeParameters parameters;
  parameters.tolerance = 1e-9;
  parameters.max_iterations = 30;
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters);
  EXPECT_EQ(result.stop, PlanarizeStop::iteration_limit);
  EXPECT_EQ(result.history.size(), 31u);
  EXPECT_GT(result.history.back().max_deviation, 1e-9);
  EXPECT_LT(result.history.back().max_deviation, 0.5 * result.history.front().max_deviation);
}

TEST(PlanarizeQuadMesh, RejectsBadParametersAndMeshes) {
  const auto flat = [](double, double) { return 0.0; };
  const PolygonMesh mesh = quad_grid(2, 2, 2, 2, flat);
  const test::Mesh plane = reference_grid(2, 2, 2, flat);
  const ReferenceSurface reference(plane.V, plane.F);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    PlanarizeParameters parameters;
    parameters.tolerance = bad;
    EXPECT_THROW(planarize_quad_mesh(mesh, reference, parameters), std::invalid_argument);
    parameters = PlanarizeParameters{};
    parameters.closeness_weight = bad;
    EXPECT_THROW(planarize_quad_mesh(mesh, reference, parameters), std::invalid_argument);
    parameters = PlanarizeParameters{};
    parameters.distance_slack = bad == 0.0 ? -1.0 : bad;
    EXPECT_THROW(planarize_quad_mesh(mesh, reference, parameters), std::invalid_argument);
  }
  PlanarizeParameters parameters;
  parameters.fairness_weight = -1;
  EXPECT_THROW(planarize_quad_mesh(mesh, reference, parameters), std::invalid_argument);
  PolygonMesh nan = mesh;
  nan.V(4, 0) = std::nan("");
  expect_invalid_mesh([&] { planarize_quad_mesh(nan, reference, PlanarizeParameters{}); }, "NaN");
  PolygonMesh empty;
  expect_invalid_mesh([&] { planarize_quad_mesh(empty, reference, PlanarizeParameters{}); },
                      "no vertices");
}

TEST(PlanarizeQuadMesh, ReportsEveryIterationAndStopsWhenAsked) {
  const double c = 2000.0 * 2000.0 / 600.0;
  const auto hypar = [c](double x, double y) { return (x - 1000) * (y - 1000) / c; };
  PolygonMesh mesh = quad_grid(10, 10, 1600, 1600, [&](double x, double y) {
    return hypar(x + 200, y + 200);
  });
  mesh.V.leftCols(2).array() += 200;  // the middle of the reference, as in TwistedGrid...
  const test::Mesh surface = reference_grid(80, 2000, 2000, hypar);
  const ReferenceSurface reference(surface.V, surface.F);
  PlanarizeParameters parameters;
  parameters.tolerance = 0.2;
  test::ProgressRecorder recorder;
  const Progress progress = recorder.progress();
  std::vector<double>& shares = recorder.shares;
  const PlanarizeResult result = planarize_quad_mesh(mesh, reference, parameters, progress);
  ASSERT_EQ(result.stop, PlanarizeStop::tolerance);
  EXPECT_EQ(shares.size(), result.history.size() - 1);  // one per iteration
  ASSERT_GT(shares.size(), 5u);
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_EQ(shares.front(), 0.0);
  EXPECT_GT(shares.back(), 0.5);  // the deviation's way down, on a log scale
  EXPECT_LT(shares.back(), 1.0);
  EXPECT_EQ(planarize_quad_mesh(mesh, reference, parameters).V, result.V);

  shares.clear();
  recorder.stop_at = 3;
  EXPECT_THROW(planarize_quad_mesh(mesh, reference, parameters, progress), Cancelled);
  EXPECT_EQ(shares.size(), 3u);
}
