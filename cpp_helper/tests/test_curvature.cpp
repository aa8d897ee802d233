#include <gtest/gtest.h>

#include <algorithm>

#include "curvature_normal_fit.h"
#include "curvature_rusinkiewicz.h"
#include "test_meshes.h"
#include "validate_mesh.h"
#include "vertex_faces.h"

using namespace sspq;

namespace {

PrincipalCurvature estimate(const test::Mesh& m, const std::string& method) {
  const EdgeTopology t = validate_mesh(m.V, m.F);
  if (method == "rusinkiewicz") return curvature_rusinkiewicz(m.V, m.F);
  return curvature_normal_fit(m.V, m.F, t,
                              method == "paper" ? NormalFitMethod::paper
                                                : NormalFitMethod::ring);
}

const char* kMethods[] = {"paper", "ring", "rusinkiewicz"};

}  // namespace

TEST(Curvature, SphereWithOutwardNormalsHasPlusOneOverR) {
  const double R = 2.5;
  const test::Mesh s = test::icosphere(4, R);
  for (const char* method : kMethods) {
    const PrincipalCurvature c = estimate(s, method);
    for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
      EXPECT_NEAR(c.k1(f) * R, 1.0, 0.01) << method << " face " << f;
      EXPECT_NEAR(c.k2(f) * R, 1.0, 0.01) << method << " face " << f;
      EXPECT_LE(c.k1(f), c.k2(f));
    }
  }
}

// Faces none of whose vertices lie on the boundary of a grid_surface(nu, nv) mesh.
std::vector<Eigen::Index> faces_off_the_boundary(const Faces& F, int nu, int nv) {
  std::vector<Eigen::Index> inside;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    bool off = true;
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, c) % (nu + 1), j = F(f, c) / (nu + 1);
      off = off && i > 0 && i < nu && j > 0 && j < nv;
    }
    if (off) inside.push_back(f);
  }
  return inside;
}

// Rusinkiewicz's vertex normals are one-sided on the boundary, which halves the estimate
// across it there: compare off the boundary only, for all methods alike.
TEST(Curvature, CylinderHasZeroAlongTheAxisAndOneOverRAround) {
  const double r = 3.0, pi = std::acos(-1.0);
  // Open half cylinder, axis z: counter-clockwise in (s, t) gives outward normals.
  const test::Mesh cyl = test::grid_surface(40, 30, [&](double s, double t) {
    const double a = pi * s;
    return Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 4.0 * t);
  });
  const auto inside = faces_off_the_boundary(cyl.F, 40, 30);
  ASSERT_EQ(inside.size(), 2u * 38 * 28);
  for (const char* method : kMethods) {
    const PrincipalCurvature c = estimate(cyl, method);
    for (const Eigen::Index f : inside) {
      EXPECT_NEAR(c.k1(f), 0.0, 0.02 / r) << method << " face " << f;
      EXPECT_NEAR(c.k2(f), 1.0 / r, 0.02 / r) << method << " face " << f;
      EXPECT_GT(std::abs(c.d1(f, 2)), 0.999) << method << " face " << f;  // the ruling
    }
  }
}

TEST(Curvature, BoundaryFacesFallBackToTheirVertexRing) {
  const test::Mesh saddle = test::grid_surface(10, 10, [](double s, double t) {
    const double x = s - 0.5, y = t - 0.5;
    return Eigen::Vector3d(x, y, x * x - y * y);
  });
  const EdgeTopology topology = validate_mesh(saddle.V, saddle.F);
  const PrincipalCurvature c = estimate(saddle, "paper");
  for (Eigen::Index f = 0; f < saddle.F.rows(); ++f) {
    const bool on_boundary = (topology.face_across.row(f).array() < 0).any();
    EXPECT_EQ(c.support[f], on_boundary ? CurvatureSupport::vertex_ring
                                        : CurvatureSupport::edge_neighbours);
    EXPECT_LT(c.k1(f), 0.0) << "face " << f;  // z = x^2 - y^2, normals up: k1 < 0 < k2
    EXPECT_GT(c.k2(f), 0.0) << "face " << f;
  }
}

TEST(VertexFaces, RingVisitsEveryFaceSharingAVertexOnce) {
  const test::Mesh s = test::icosphere(2, 1.0);
  const VertexFaces around = vertex_faces(s.F, static_cast<int>(s.V.rows()));
  for (int f = 0; f < s.F.rows(); ++f) {
    std::vector<int> visited, expected;
    around.for_each_ring_face(s.F, f, [&](int g) { visited.push_back(g); });
    for (int g = 0; g < s.F.rows(); ++g) {
      bool shares = false;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) shares = shares || s.F(f, a) == s.F(g, b);
      if (g != f && shares) expected.push_back(g);
    }
    std::sort(visited.begin(), visited.end());
    EXPECT_EQ(visited, expected) << "face " << f;
  }
}
