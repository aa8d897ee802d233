// Tests of the cross-field stage: transport, indices and Poincare-Hopf, matchings, combing,
// smoothing (sphere, torus, cylinder), the pair moves and the multigrid solver.
#include <gtest/gtest.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "cancel_singularity_pairs.h"
#include "comb_cross_field.h"
#include "cross_field.h"
#include "cross_field_matching.h"
#include "cross_field_singularities.h"
#include "curvature_normal_fit.h"
#include "field_test_meshes.h"
#include "hermitian_multigrid.h"
#include "principal_cross_field.h"
#include "progress_recorder.h"
#include "validate_mesh.h"
#include "vertex_faces.h"

using namespace sspq;

namespace {

// A mesh with everything the field functions need.
struct FieldMesh {
  test::Mesh mesh;
  EdgeTopology topology;
  FaceGeometry geometry;
  FaceTransport transport;
  VertexFaces faces_at;

  explicit FieldMesh(test::Mesh m)
      : mesh(std::move(m)),
        topology(validate_mesh(mesh.V, mesh.F)),
        geometry(face_geometry(mesh.V, mesh.F)),
        transport(face_transport(mesh.V, mesh.F, topology, geometry)),
        faces_at(vertex_faces(mesh.F, static_cast<int>(mesh.V.rows()))) {}

  int euler_characteristic() const {  // of the vertices the faces use
    std::vector<char> used(static_cast<size_t>(mesh.V.rows()), 0);
    for (Eigen::Index k = 0; k < mesh.F.size(); ++k) used[mesh.F.data()[k]] = 1;
    return static_cast<int>(std::count(used.begin(), used.end(), 1)) -
           (topology.boundary_edge_count + topology.interior_edge_count) +
           static_cast<int>(mesh.F.rows());
  }
  CrossFieldSingularities singularities(const Scalars& angle) const {
    return cross_field_singularities(mesh.V, mesh.F, topology, geometry, transport, faces_at,
                                     angle);
  }
  // The cross angle per face of a field given in world coordinates as a direction per point.
  template <class Direction>
  Scalars angles_of(Direction&& direction) const {
    Scalars angle(mesh.F.rows());
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d t = direction(geometry.centroid.row(f).transpose());
      angle(f) = angle_in_face(geometry, f, t);
    }
    return angle;
  }
};

int quarter_turn_sum(const CrossFieldSingularities& s) {
  int sum = 0;
  for (int q : s.quarter_turns) sum += q;
  return sum;
}

Scalars random_angles(Eigen::Index m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Scalars a(m);
  for (Eigen::Index f = 0; f < m; ++f) a(f) = angle(rng);
  return a;
}

test::Mesh square_plate(int n) {
  return test::grid_surface(n, n, [](double s, double t) { return Eigen::Vector3d(s, t, 0.0); });
}

test::Mesh saddle(int n) {
  return test::grid_surface(n, n, [](double s, double t) {
    const double x = s - 0.5, y = t - 0.5;
    return Eigen::Vector3d(x, y, x * x - y * y);
  });
}

// An annulus (a disc with one hole) in the plane: chi = 0.
test::Mesh annulus(int nu, int nv) {
  const double pi = std::acos(-1.0);
  test::Mesh m = test::grid_surface(nu, nv, [&](double s, double t) {
    return Eigen::Vector3d((1.0 + t) * std::cos(2 * pi * s), (1.0 + t) * std::sin(2 * pi * s), 0.0);
  });
  // Weld the seam s = 1 onto s = 0.
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (m.F(f, c) % (nu + 1) == nu) m.F(f, c) -= nu;
  return m;
}

// Angle between two crosses given by unit tangent vectors (radians, in [0, pi/4]).
double cross_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& n) {
  return std::abs(wrap_quarter_turn(std::atan2(n.dot(a.cross(b)), a.dot(b))));
}

}  // namespace

TEST(CrossFieldIndex, PlanarVorticesHaveTheirIndex) {
  const FieldMesh plate(square_plate(20));  // vertex (10, 10) sits at the centre
  const int centre = 10 * 21 + 10;
  for (const int quarters : {1, -1, 2, -2}) {
    const Scalars angle = plate.angles_of([&](const Eigen::Vector3d& p) {
      const double phi = std::atan2(p.y() - 0.5, p.x() - 0.5) * quarters / 4.0;
      return Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
    });
    const CrossFieldSingularities s = plate.singularities(angle);
    int at_centre = 0;
    for (size_t i = 0; i < s.vertex.size(); ++i) {
      if (s.vertex[i] == centre) at_centre = s.quarter_turns[i];
      if (!s.on_boundary[i]) EXPECT_EQ(s.vertex[i], centre) << "quarters " << quarters;
    }
    EXPECT_EQ(at_centre, quarters);
  }
}

TEST(CrossFieldIndex, AlignedFieldOnASquareHasAQuarterAtEachCorner) {
  const FieldMesh plate(square_plate(12));
  for (const double turn : {0.0, 0.35, -0.6}) {  // radians; all within 45 degrees of aligned
    const Scalars angle = plate.angles_of(
        [&](const Eigen::Vector3d&) { return Eigen::Vector3d(std::cos(turn), std::sin(turn), 0); });
    const CrossFieldSingularities s = plate.singularities(angle);
    const std::vector<int> corners = {0, 12, 13 * 12, 13 * 13 - 1};
    ASSERT_EQ(s.vertex.size(), 4u) << "turn " << turn;
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_NE(std::find(corners.begin(), corners.end(), s.vertex[i]), corners.end());
      EXPECT_EQ(s.quarter_turns[i], 1);
      EXPECT_TRUE(s.on_boundary[i]);
    }
  }
}

TEST(CrossFieldIndex, PoincareHopfHoldsForAnyField) {
  std::vector<std::pair<const char*, test::Mesh>> meshes = {
      {"sphere", test::icosphere(3, 2.0)},
      {"torus", test::torus(40, 16, std::sqrt(10.0), 1.0, 0.2)},
      {"cylinder", test::cylinder(30, 10, 1.5, 3.0, 2.0)},
      {"saddle", saddle(16)},
      {"annulus", annulus(40, 6)},
  };
  for (auto& [name, mesh] : meshes) {
    const FieldMesh m(mesh);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const CrossFieldSingularities s = m.singularities(random_angles(mesh.F.rows(), seed));
      EXPECT_GT(s.vertex.size(), 10u) << name;  // a random field is full of singularities
      EXPECT_EQ(quarter_turn_sum(s), 4 * m.euler_characteristic()) << name << " seed " << seed;
    }
  }
}

TEST(CrossFieldIndex, MatchingsAreOppositeAcrossAnEdge) {
  const FieldMesh m(test::icosphere(2, 1.0));
  const Faces matching = cross_field_matching(m.topology, m.transport,
                                              random_angles(m.mesh.F.rows(), 5));
  for (Eigen::Index f = 0; f < m.mesh.F.rows(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int g = m.topology.face_across(f, i);
      int j = 0;
      while (m.topology.face_across(g, j) != f) ++j;
      ASSERT_GE(matching(f, i), 0);
      EXPECT_EQ((matching(f, i) + matching(g, j)) % 4, 0);
    }
}

TEST(CrossFieldComb, KeepsTheCrossesAndLeavesNoJumpsOnADiscWithoutInteriorSingularities) {
  const FieldMesh m(saddle(16));
  // A smooth field with no interior singularity, labelled at random.
  Scalars angle = m.angles_of([](const Eigen::Vector3d& p) {
    const double t = 0.8 * p.x() + 0.3 * p.y();
    return Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
  });
  std::mt19937 rng(3);
  for (Eigen::Index f = 0; f < angle.size(); ++f) angle(f) += kQuarterTurn * (rng() % 4);
  const Scalars reference = Scalars::Zero(angle.size());
  const Scalars combed = comb_cross_field(m.topology, m.transport, angle, reference);
  for (Eigen::Index f = 0; f < angle.size(); ++f)
    EXPECT_NEAR(wrap_quarter_turn(combed(f) - angle(f)), 0.0, 1e-12);
  EXPECT_LE(std::abs(combed(0)), kQuarterTurn / 2 + 1e-12);  // the seed follows its reference
  EXPECT_EQ((cross_field_matching(m.topology, m.transport, combed).array() > 0).count(), 0);
  // A random labelling has jumps everywhere.
  EXPECT_GT((cross_field_matching(m.topology, m.transport, angle).array() > 0).count(), 100);
}

TEST(CrossFieldSmooth, SphereEndsWithEightQuarterSingularities) {
  const FieldMesh m(test::icosphere(4, 2.0));
  const PrincipalCurvature c =
      curvature_normal_fit(m.mesh.V, m.mesh.F, m.topology, NormalFitMethod::ring);
  const PrincipalCrossField field =
      principal_cross_field(m.mesh.V, m.mesh.F, m.topology, c.k1, c.k2, c.d1, {});
  EXPECT_GT(field.raw.vertex.size(), 100u);  // the principal directions of a sphere are noise
  EXPECT_EQ(field.smoothed.vertex.size(), 8u);
  for (int q : field.smoothed.quarter_turns) EXPECT_EQ(q, 1);
  EXPECT_EQ(quarter_turn_sum(field.raw), 8);
  EXPECT_LT(field.smoothed_energy, 0.05 * field.raw_energy);
}

TEST(CrossFieldSmooth, ExactlyUmbilicSphereTakesTheSmoothestField) {
  // k1 = k2 everywhere: no alignment at all, so the field is the smoothest one.
  const FieldMesh m(test::icosphere(3, 1.0));
  const Eigen::Index n = m.mesh.F.rows();
  const PrincipalCrossField field = principal_cross_field(
      m.mesh.V, m.mesh.F, m.topology, Scalars::Ones(n), Scalars::Ones(n), m.geometry.e1, {});
  EXPECT_EQ(field.smoothed.vertex.size(), 8u);
  EXPECT_EQ(quarter_turn_sum(field.smoothed), 8);
}

TEST(CrossFieldSmooth, TorusAndCylinderFollowTheirPrincipalDirections) {
  const double R = std::sqrt(10.0), r = 1.0, pi = std::acos(-1.0);
  const test::Mesh torus = test::torus(120, 40, R, r, 0.2);  // jittered
  const test::Mesh cylinder = test::cylinder(60, 30, 3.0, pi, 4.0);
  for (const test::Mesh* mesh : {&torus, &cylinder}) {
    const FieldMesh m(*mesh);
    const PrincipalCurvature c =
        curvature_normal_fit(m.mesh.V, m.mesh.F, m.topology, NormalFitMethod::ring);
    const PrincipalCrossField field =
        principal_cross_field(m.mesh.V, m.mesh.F, m.topology, c.k1, c.k2, c.d1, {});
    // Exact directions: the torus's parallels, the cylinder's rulings (z).
    const PrincipalCurvature exact = test::torus_curvature(m.mesh, R, r);
    double sum = 0.0, worst = 0.0;
    for (Eigen::Index f = 0; f < m.mesh.F.rows(); ++f) {
      const Eigen::Vector3d n = m.geometry.normal.row(f);
      const Eigen::Vector3d d =
          mesh == &torus ? Eigen::Vector3d(exact.d1.row(f)) : Eigen::Vector3d::UnitZ();
      const double e = cross_angle(field.c1.row(f), d, n) * 180.0 / pi;
      sum += e;
      worst = std::max(worst, e);
    }
    const double mean = sum / static_cast<double>(m.mesh.F.rows());
    EXPECT_LT(mean, 1.0) << (mesh == &torus ? "torus" : "cylinder");
    EXPECT_LT(worst, 5.0) << (mesh == &torus ? "torus" : "cylinder");
    EXPECT_EQ(field.smoothed.vertex.size(), mesh == &torus ? 0u : 4u);  // cylinder: corners
  }
}

TEST(CrossFieldCancel, AnOppositePairCloseTogetherIsCancelled) {
  const FieldMesh m(square_plate(40));
  // A constant field with a +1/4, -1/4 vortex pair 0.1 apart.
  const Eigen::Vector2d plus(0.4655, 0.5109), minus(0.5655, 0.5109);  // inside faces
  const Scalars angle = m.angles_of([&](const Eigen::Vector3d& p) {
    const double phi = (std::atan2(p.y() - plus.y(), p.x() - plus.x()) -
                        std::atan2(p.y() - minus.y(), p.x() - minus.x())) / 4.0;
    return Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  });
  const CrossFieldSingularities before = m.singularities(angle);
  int interior_before = 0;
  for (char b : before.on_boundary) interior_before += !b;
  ASSERT_EQ(interior_before, 2);
  const CancelledField kept = cancel_singularity_pairs(
      m.mesh.V, m.mesh.F, m.topology, m.geometry, m.transport, m.faces_at, angle, before, 0.05);
  EXPECT_EQ(kept.cancelled_pairs, 0);  // farther apart than 0.05
  EXPECT_EQ(kept.singularities.vertex, before.vertex);
  const CancelledField cancelled = cancel_singularity_pairs(
      m.mesh.V, m.mesh.F, m.topology, m.geometry, m.transport, m.faces_at, angle, before, 0.2);
  EXPECT_EQ(cancelled.cancelled_pairs, 1);
  const CrossFieldSingularities after = m.singularities(cancelled.angle);
  EXPECT_EQ(after.vertex, cancelled.singularities.vertex);
  for (char b : after.on_boundary) EXPECT_TRUE(b);
  EXPECT_EQ(quarter_turn_sum(after), 4);
}

TEST(HermitianMultigrid, SolvesAConnectionLaplacianLikeCholesky) {
  const FieldMesh m(test::torus(80, 30, std::sqrt(10.0), 1.0, 0.2));
  const Eigen::Index n = m.mesh.F.rows();
  std::vector<Eigen::Triplet<std::complex<double>>> entries;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(n, 1e-3);
  for (Eigen::Index e = 0; e < m.transport.weight.size(); ++e) {
    const int a = m.transport.faces(e, 0), b = m.transport.faces(e, 1);
    const double w = m.transport.weight(e);
    const std::complex<double> r = std::polar(1.0, 4.0 * m.transport.rotation(e));
    diagonal(a) += w;
    diagonal(b) += w;
    entries.emplace_back(b, a, -w * r);
    entries.emplace_back(a, b, -w * std::conj(r));
  }
  for (Eigen::Index f = 0; f < n; ++f) entries.emplace_back(f, f, diagonal(f));
  ComplexSparse A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  const Eigen::VectorXcd b = Eigen::VectorXcd::Random(n);

  HermitianMultigrid solver;
  solver.compute(A, {}, 500);
  EXPECT_GT(solver.level_count(), 2);
  Eigen::VectorXcd x;
  solver.solve(b, x, 1e-10, 500);
  EXPECT_LT((b - A * x).norm(), 1e-9 * b.norm());

  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<std::complex<double>>, Eigen::Lower> llt;
  llt.compute(Eigen::SparseMatrix<std::complex<double>>(A));
  const Eigen::VectorXcd exact = llt.solve(b);
  EXPECT_LT((x - exact).norm(), 1e-7 * exact.norm());
}

TEST(HermitianMultigrid, ReportsEveryLevelAndIteration) {
  const FieldMesh m(test::torus(80, 30, std::sqrt(10.0), 1.0, 0.2));
  const Eigen::Index n = m.mesh.F.rows();
  std::vector<Eigen::Triplet<std::complex<double>>> entries;
  for (Eigen::Index e = 0; e < m.transport.weight.size(); ++e) {
    const int a = m.transport.faces(e, 0), b = m.transport.faces(e, 1);
    const double w = m.transport.weight(e);
    entries.emplace_back(a, a, w);
    entries.emplace_back(b, b, w);
    entries.emplace_back(b, a, -w * std::polar(1.0, 4.0 * m.transport.rotation(e)));
    entries.emplace_back(a, b, -w * std::polar(1.0, -4.0 * m.transport.rotation(e)));
  }
  for (Eigen::Index f = 0; f < n; ++f) entries.emplace_back(f, f, 1e-3);
  ComplexSparse A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  test::ProgressRecorder recorder;
  const Progress progress = recorder.progress();
  std::vector<double>& shares = recorder.shares;
  HermitianMultigrid solver;
  solver.compute(A, progress.part(0.0, 0.5), 500);
  EXPECT_EQ(static_cast<int>(shares.size()), solver.level_count() - 1);  // one per coarsening
  shares.clear();
  Eigen::VectorXcd x;
  const int iterations = solver.solve(Eigen::VectorXcd::Ones(n), x, 1e-8, 500,
                                      progress.part(0.5, 1.0));
  ASSERT_GT(iterations, 3);
  EXPECT_EQ(static_cast<int>(shares.size()), iterations);
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_GE(shares.front(), 0.5);
  EXPECT_LT(shares.back(), 1.0);
  // Before the last iteration the residual had come most of its (log) way down.
  EXPECT_GT(shares.back(), 0.5 + 0.5 * 0.7);
}

TEST(PrincipalCrossField, ReportsProgressAndStopsWhenAsked) {
  const FieldMesh m(test::torus(120, 40, std::sqrt(10.0), 1.0, 0.2));
  const PrincipalCurvature c =
      curvature_normal_fit(m.mesh.V, m.mesh.F, m.topology, NormalFitMethod::ring);
  const PrincipalCrossField plain =
      principal_cross_field(m.mesh.V, m.mesh.F, m.topology, c.k1, c.k2, c.d1, {});
  test::ProgressRecorder recorder;
  const Progress progress = recorder.progress();
  std::vector<double>& shares = recorder.shares;
  const PrincipalCrossField reported =
      principal_cross_field(m.mesh.V, m.mesh.F, m.topology, c.k1, c.k2, c.d1, {}, progress);
  // Stage ends and the solver's levels and iterations: more than ten reports, in order.
  EXPECT_GT(shares.size(), 10u);
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_EQ(shares.front(), 0.0);
  EXPECT_GT(shares.back(), 0.9);
  EXPECT_LE(shares.back(), 1.0);
  EXPECT_EQ(reported.angle, plain.angle);  // reporting changes nothing

  for (const size_t stop : {size_t{1}, shares.size() / 2, shares.size()}) {
    shares.clear();
    recorder.stop_at = stop;
    EXPECT_THROW(
        principal_cross_field(m.mesh.V, m.mesh.F, m.topology, c.k1, c.k2, c.d1, {}, progress),
        Cancelled);
    EXPECT_EQ(shares.size(), stop);  // not called again once it said stop
  }
}
