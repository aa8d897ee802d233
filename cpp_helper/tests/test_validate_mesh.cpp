#include <gtest/gtest.h>

#include "mesh_error.h"
#include "test_meshes.h"
#include "validate_mesh.h"

using namespace sspq;

namespace {

// Two triangles sharing the edge (1, 2), consistently oriented.
test::Mesh two_triangles() {
  test::Mesh m{Vertices(4, 3), Faces(2, 3)};
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  m.F << 0, 1, 2, 2, 1, 3;
  return m;
}

void expect_invalid(const Vertices& V, const Faces& F, const std::string& fragment) {
  try {
    validate_mesh(V, F);
    FAIL() << "expected InvalidMeshError mentioning '" << fragment << "'";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ValidateMesh, ClosedSphereHasNoBoundaryAndFullAdjacency) {
  const test::Mesh s = test::icosphere(2, 1.0);
  const EdgeTopology t = validate_mesh(s.V, s.F);
  EXPECT_EQ(t.boundary_edge_count, 0);
  EXPECT_EQ(t.interior_edge_count, 3 * s.F.rows() / 2);
  EXPECT_EQ((t.face_across.array() < 0).count(), 0);
  // Adjacency is symmetric.
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int g = t.face_across(f, c);
      EXPECT_TRUE((t.face_across.row(g).array() == f).any());
    }
}

TEST(ValidateMesh, OpenPairHasFourBoundaryEdges) {
  const test::Mesh m = two_triangles();
  const EdgeTopology t = validate_mesh(m.V, m.F);
  EXPECT_EQ(t.boundary_edge_count, 4);
  EXPECT_EQ(t.interior_edge_count, 1);
  EXPECT_EQ(t.face_across(0, 1), 1);  // edge (1, 2) of face 0
  EXPECT_EQ(t.face_across(1, 0), 0);  // edge (2, 1) of face 1
}

TEST(ValidateMesh, RejectsEveryBadInputWithItsLocation) {
  test::Mesh m = two_triangles();
  expect_invalid(Vertices(0, 3), Faces(0, 3), "no vertices");
  expect_invalid(m.V, Faces(0, 3), "no faces");

  Vertices nan = m.V;
  nan(3, 1) = std::nan("");
  expect_invalid(nan, m.F, "vertex 3 has a NaN");

  Faces out = m.F;
  out(1, 2) = 7;
  expect_invalid(m.V, out, "face 1 refers to vertex 7");

  Faces twice = m.F;
  twice(1, 2) = 2;
  expect_invalid(m.V, twice, "face 1 uses a vertex twice");

  Vertices flat = m.V;
  flat.row(3) << 2, -1, 0;  // collinear with vertices 1 and 2
  expect_invalid(flat, m.F, "face 1 (vertices 2, 1, 3) is degenerate");

  Faces flipped = m.F;
  flipped.row(1) << 1, 2, 3;
  expect_invalid(m.V, flipped, "inconsistent orientation: faces 0 and 1");

  Faces duplicate(2, 3);
  duplicate << 0, 1, 2, 0, 2, 1;
  expect_invalid(m.V, duplicate, "faces 0 and 1 are duplicates");

  Vertices fan(5, 3);
  fan << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1;
  Faces three(3, 3);
  three << 0, 1, 2, 2, 1, 3, 1, 2, 4;
  expect_invalid(fan, three, "non-manifold edge (1, 2): shared by 3 faces");
}
