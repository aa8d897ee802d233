#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "mesh_error.h"
#include "mesh_io.h"
#include "test_meshes.h"

using namespace sspq;
namespace fs = std::filesystem;

namespace {

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("sspq_test_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

TEST(MeshIO, ObjAndOffRoundTripExactly) {
  test::Mesh s = test::icosphere(2, 1234.5678);
  s.V(0, 0) = 0.1 + 0.2;  // not a short decimal
  for (const std::string ext : {"obj", "off"}) {
    const fs::path p = temp_path("sphere." + ext);
    write_polygon_mesh(p.string(), polygon_mesh_from_triangles(s.V, s.F));
    const MeshData back = read_mesh(p.string());
    fs::remove(p);
    EXPECT_EQ(back.triangulated_polygons, 0) << ext;
    ASSERT_EQ(back.V.rows(), s.V.rows()) << ext;
    ASSERT_EQ(back.F.rows(), s.F.rows()) << ext;
    EXPECT_TRUE((back.V.array() == s.V.array()).all()) << ext;
    EXPECT_TRUE((back.F.array() == s.F.array()).all()) << ext;
  }
}

// OpenMesh 9 reads and writes PLY coordinates in single precision (see mesh_io.h).
TEST(MeshIO, PlyRoundTripsInSinglePrecision) {
  const test::Mesh s = test::icosphere(2, 1234.5678);
  const fs::path p = temp_path("sphere.ply");
  write_polygon_mesh(p.string(), polygon_mesh_from_triangles(s.V, s.F));
  const MeshData back = read_mesh(p.string());
  fs::remove(p);
  ASSERT_EQ(back.V.rows(), s.V.rows());
  EXPECT_TRUE((back.F.array() == s.F.array()).all());
  EXPECT_LE((back.V - s.V).cwiseAbs().maxCoeff(), 1234.5678 * 6e-8);
}

TEST(MeshIO, StlRoundTripsInSinglePrecision) {
  const test::Mesh s = test::icosphere(1, 1000.0);
  const fs::path p = temp_path("sphere.STL");
  write_polygon_mesh(p.string(), polygon_mesh_from_triangles(s.V, s.F));
  const MeshData back = read_mesh(p.string());
  fs::remove(p);
  ASSERT_EQ(back.V.rows(), s.V.rows());  // equal points merged again
  ASSERT_EQ(back.F.rows(), s.F.rows());
  // Same triangles, in single precision, vertex order that of first appearance.
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_LE((back.V.row(back.F(f, c)) - s.V.row(s.F(f, c))).norm(), 1000.0 * 1e-7);
}

TEST(MeshIO, PolygonsAreFanTriangulatedAndCounted) {
  const fs::path p = temp_path("quads.obj");
  std::ofstream(p) << "# two quads and a pentagon\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                      "v 2 0 0\nv 2 1 0\nv 3 0 0\nv 3 1 0\nv 2.5 2 0\n"
                      "vn 0 0 1\nf 1//1 2//1 3//1 4//1\nf 2/1 5/1 6/1 3/1\nf 5 -3 -2 -1 6\n";
  const MeshData m = read_mesh(p.string());
  fs::remove(p);
  EXPECT_EQ(m.triangulated_polygons, 3);
  ASSERT_EQ(m.F.rows(), 2 + 2 + 3);
  EXPECT_EQ(m.V.rows(), 9);
  Faces expected(7, 3);
  expected << 0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2, 4, 6, 7, 4, 7, 8, 4, 8, 5;
  EXPECT_TRUE((m.F.array() == expected.array()).all()) << m.F;
}

// Writes each (file name, text) and expects read_mesh to throw Error for it.
template <class Error>
void expect_each_file_throws(const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [name, text] : files) {
    const fs::path p = temp_path(name);
    std::ofstream(p) << text;
    EXPECT_THROW(read_mesh(p.string()), Error) << name;
    fs::remove(p);
  }
}

TEST(MeshIO, BadFilesRaiseWithTheLine) {
  EXPECT_THROW(read_mesh("/nonexistent/shell.obj"), MeshIOError);
  EXPECT_THROW(read_mesh(temp_path("shell.xyz").string()), MeshIOError);
  expect_each_file_throws<InvalidMeshError>({
      {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"two_corners.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"},
      {"bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"},
  });
  expect_each_file_throws<MeshIOError>({
      {"short_vertex.obj", "v 0 0\n"},
      {"letters.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"},
      {"truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"},
      {"not_off.off", "PLY\n"},
  });
}

TEST(MeshIO, PlyFacesOpenMeshCannotTakeAreReportedNotDetached) {
  const fs::path p = temp_path("nonmanifold.ply");
  std::ofstream(p) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 3\n"
                      "property list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 2 1 3\n3 1 2 4\n";
  EXPECT_THROW(read_mesh(p.string()), InvalidMeshError);
  fs::remove(p);
}
