// Tests of free faces and of the stretch to conjugate directions (paper Secs. 3.4, 3.5).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "conjugate_directions.h"
#include "curvature_normal_fit.h"
#include "field_test_meshes.h"
#include "free_faces.h"
#include "principal_cross_field.h"
#include "validate_mesh.h"

using namespace sspq;

namespace {

// |u^T C v| / (|C| |u| |v|) with C = k1 d1 d1^T + k2 d2 d2^T (Frobenius norm).
double conjugacy_error(const PrincipalCurvature& c, const FieldDirections& field, Eigen::Index f) {
  const Eigen::Vector3d d1 = c.d1.row(f), d2 = c.d2.row(f), u = field.u.row(f), v = field.v.row(f);
  const Eigen::Matrix3d C = c.k1(f) * d1 * d1.transpose() + c.k2(f) * d2 * d2.transpose();
  return std::abs(u.dot(C * v)) / (C.norm() * u.norm() * v.norm());
}

}  // namespace

TEST(FreeFaces, AreSynclasticAndNearlyUmbilic) {
  const double eps = std::sqrt(3.0);
  Scalars k1(8), k2(8);
  k1 << 1.0, 1.0, -2.0, -1.0, 0.0, -1.0, 1.0, 1.0;
  k2 << 1.0, 1.7, -1.2, 1.0, 1.0, -1.8, 1.733, 1e9;
  const std::vector<char> expected = {1, 1, 1, 0, 0, 0, 0, 0};
  //                                  umbilic, ratio 1.7, negative pair, saddle, flat in a
  //                                  direction, ratio 1.8, just over sqrt(3), far over
  EXPECT_EQ(free_faces(k1, k2, eps), expected);
  EXPECT_EQ(free_faces(k1, k2, 1.0), std::vector<char>(8, 0));  // eps = 1: nothing is free
}

TEST(ConjugateDirections, StretchedCrossesAreConjugateToRoundOff) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), ratio(1.0, 1.7);
  const int m = 2000;
  PrincipalCurvature c(m);
  Vectors3 c1(m, 3), c2(m, 3);
  std::vector<char> is_free(m);
  for (int f = 0; f < m; ++f) {
    const Eigen::Vector3d n = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Vector3d d1 = n.cross(Eigen::Vector3d(unit(rng), unit(rng), unit(rng))).normalized();
    const double k = std::pow(10.0, 4.0 * unit(rng)) * (f % 2 ? -1.0 : 1.0);  // any scale, sign
    c.k1(f) = k;
    c.k2(f) = k * ratio(rng);
    c.d1.row(f) = d1;
    c.d2.row(f) = n.cross(d1);
    const double t = 3.0 * unit(rng);
    const Eigen::Vector3d cross = std::cos(t) * d1 + std::sin(t) * n.cross(d1);
    c1.row(f) = cross;
    c2.row(f) = n.cross(cross);
    is_free[f] = f % 3 != 0;
  }
  const FieldDirections field = conjugate_directions(c.k1, c.k2, c.d1, c.d2, c1, c2, is_free);
  for (int f = 0; f < m; ++f) {
    const Eigen::Vector3d n = c.d1.row(f).cross(c.d2.row(f));
    EXPECT_NEAR(field.u.row(f).norm(), 1.0, 1e-14);
    EXPECT_NEAR(field.v.row(f).norm(), 1.0, 1e-14);
    EXPECT_NEAR(field.u.row(f).dot(n), 0.0, 1e-14);
    EXPECT_NEAR(field.v.row(f).dot(n), 0.0, 1e-14);
    if (is_free[f]) {
      EXPECT_LT(conjugacy_error(c, field, f), 1e-14) << "face " << f;
      // The stretch keeps the labelling: u stays the vector nearest c1.
      EXPECT_GT(field.u.row(f).dot(c1.row(f)), std::abs(field.v.row(f).dot(c1.row(f))));
    } else {
      EXPECT_EQ(field.u.row(f), c1.row(f));
      EXPECT_EQ(field.v.row(f), c2.row(f));
    }
  }
}

TEST(ConjugateDirections, SphereIsFreeAndConjugateTorusAndCylinderAreFixed) {
  const double pi = std::acos(-1.0);
  struct Case {
    const char* name;
    test::Mesh mesh;
    bool free;
  };
  const std::vector<Case> cases = {
      {"sphere", test::icosphere(4, 3.0), true},
      {"torus", test::torus(120, 40, std::sqrt(10.0), 1.0, 0.2), false},
      {"cylinder", test::cylinder(60, 30, 3.0, pi, 4.0), false},
  };
  for (const Case& k : cases) {
    const EdgeTopology t = validate_mesh(k.mesh.V, k.mesh.F);
    const PrincipalCurvature c = curvature_normal_fit(k.mesh.V, k.mesh.F, t, NormalFitMethod::ring);
    const PrincipalCrossField cross =
        principal_cross_field(k.mesh.V, k.mesh.F, t, c.k1, c.k2, c.d1, {});
    const std::vector<char> is_free = free_faces(c.k1, c.k2, std::sqrt(3.0));
    EXPECT_EQ(std::count(is_free.begin(), is_free.end(), 1), k.free ? k.mesh.F.rows() : 0)
        << k.name;
    const FieldDirections field =
        conjugate_directions(c.k1, c.k2, c.d1, c.d2, cross.c1, cross.c2, is_free);
    if (k.free)
      for (Eigen::Index f = 0; f < k.mesh.F.rows(); ++f)
        ASSERT_LT(conjugacy_error(c, field, f), 1e-12) << k.name << " face " << f;
  }
}
