#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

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

// OpenMesh 9 reads and writes coordinates in single precision (see mesh_io.h).
TEST(MeshIO, TextFormatsRoundTripInSinglePrecision) {
  const test::Mesh s = test::icosphere(2, 1234.5678);
  for (const std::string ext : {"obj", "ply", "off"}) {
    const fs::path p = temp_path("sphere." + ext);
    write_mesh(p.string(), s.V, s.F);
    const MeshData back = read_mesh(p.string());
    fs::remove(p);
    EXPECT_EQ(back.triangulated_polygons, 0) << ext;
    ASSERT_EQ(back.V.rows(), s.V.rows()) << ext;
    ASSERT_EQ(back.F.rows(), s.F.rows()) << ext;
    EXPECT_LE((back.V - s.V).cwiseAbs().maxCoeff(), 1234.5678 * 6e-8) << ext;
    EXPECT_GT((back.V - s.V).cwiseAbs().maxCoeff(), 0.0) << ext  // if 0, update mesh_io.h
                                                          << ": OpenMesh now keeps doubles";
    EXPECT_TRUE((back.F.array() == s.F.array()).all()) << ext;
  }
}

TEST(MeshIO, StlRoundTripsInSinglePrecision) {
  const test::Mesh s = test::icosphere(1, 1000.0);
  const fs::path p = temp_path("sphere.STL");
  write_mesh(p.string(), s.V, s.F);
  const MeshData back = read_mesh(p.string());
  fs::remove(p);
  ASSERT_EQ(back.V.rows(), s.V.rows());  // equal points merged again
  ASSERT_EQ(back.F.rows(), s.F.rows());
  // Same triangles, in single precision, vertex order that of first appearance.
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_LE((back.V.row(back.F(f, c)) - s.V.row(s.F(f, c))).norm(), 1000.0 * 1e-7);
}

TEST(MeshIO, QuadsAreTriangulatedAndCounted) {
  const fs::path p = temp_path("quads.obj");
  std::ofstream(p) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                      "f 1 2 3 4\nf 2 5 6 3\n";
  const MeshData m = read_mesh(p.string());
  fs::remove(p);
  EXPECT_EQ(m.triangulated_polygons, 2);
  EXPECT_EQ(m.F.rows(), 4);
  EXPECT_EQ(m.V.rows(), 6);
}

TEST(MeshIO, BadFilesRaiseInsteadOfDroppingFaces) {
  EXPECT_THROW(read_mesh("/nonexistent/shell.obj"), MeshIOError);
  EXPECT_THROW(read_mesh(temp_path("shell.xyz").string()), MeshIOError);

  const fs::path bad = temp_path("nonmanifold.obj");
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\n"
                        "f 1 2 3\nf 3 2 4\nf 2 3 5\n";
  EXPECT_THROW(read_mesh(bad.string()), InvalidMeshError);
  fs::remove(bad);

  // OBJ and OFF report a face using a vertex twice differently inside OpenMesh.
  for (const std::string text : {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\nf 1 2 3\n",
                                 "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n3 0 1 2\n"}) {
    const fs::path twice = temp_path(text[0] == 'v' ? "twice.obj" : "twice.off");
    std::ofstream(twice) << text;
    EXPECT_THROW(read_mesh(twice.string()), InvalidMeshError) << twice;
    fs::remove(twice);
  }
}
