#include <gtest/gtest.h>

#include <cmath>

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

TEST(ValidateMesh, RejectsNonManifoldVerticesNamingTheirFans) {
  // Two triangles touching only at vertex 0 (open fans).
  Vertices V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  Faces bowtie(2, 3);
  bowtie << 0, 1, 2, 0, 3, 4;
  expect_invalid(V, bowtie,
                 "non-manifold vertex 0: its faces form 2 fans that meet only at this vertex "
                 "(faces 0; 1)");

  // Two closed tetrahedra sharing vertex 0 (closed fans: no boundary edge gives it away).
  Vertices W(7, 3);
  W << 0, 0, 0, 1, 0, 1, 0, 1, 1, 1, 1, 1, -1, 0, -1, 0, -1, -1, -1, -1, -1;
  Faces cones(8, 3);
  cones << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2,  // tetrahedron 0, 1, 2, 3
      0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;       // tetrahedron 0, 4, 5, 6
  expect_invalid(W, cones, "non-manifold vertex 0: its faces form 2 fans");
  expect_invalid(W, cones, "(faces 0, 1, 2; 4, 5, 6)");
  // Either tetrahedron alone is a closed manifold.
  const EdgeTopology one = validate_mesh(W, cones.topRows(4));
  EXPECT_EQ(one.boundary_edge_count, 0);
  EXPECT_EQ(one.interior_edge_count, 6);

  // A disc whose fans at the centre are joined: manifold, however many faces meet there.
  const double pi = std::acos(-1.0);
  Vertices hexagon(7, 3);
  hexagon.row(0) << 0, 0, 0;
  Faces disc(6, 3);
  for (int k = 0; k < 6; ++k) {
    hexagon.row(k + 1) << std::cos(k * pi / 3), std::sin(k * pi / 3), 0;
    disc.row(k) << 0, k + 1, (k + 1) % 6 + 1;
  }
  EXPECT_EQ(validate_mesh(hexagon, disc).interior_edge_count, 6);
  // Without one face the centre is still one (open) fan; without two opposite ones, two.
  Faces open(5, 3), split(4, 3);
  open << disc.topRows(5);
  split << disc.row(0), disc.row(1), disc.row(3), disc.row(4);
  EXPECT_EQ(validate_mesh(hexagon, open).boundary_edge_count, 7);
  expect_invalid(hexagon, split, "non-manifold vertex 0: its faces form 2 fans that meet only "
                                 "at this vertex (faces 0, 1; 2, 3)");
}
