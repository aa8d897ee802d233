#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <tuple>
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

TEST(MeshIO, NonManifoldFacesInAFileAreRejectedNotDetached) {
  const fs::path p = temp_path("nonmanifold.ply");
  std::ofstream(p) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 3\n"
                      "property list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 2 1 3\n3 1 2 4\n";
  EXPECT_THROW(read_mesh(p.string()), InvalidMeshError);
  fs::remove(p);
}

namespace {

// Writes `bytes` to a temporary file `name`, reads it with read_mesh and returns the
// MeshIOError's message ("" if it did not throw one).
std::string read_error(const std::string& name, const std::string& bytes) {
  const fs::path p = temp_path(name);
  std::ofstream(p, std::ios::binary) << bytes;
  std::string message;
  try {
    read_mesh(p.string());
  } catch (const MeshIOError& e) {
    message = e.what();
    if (message.empty()) message = "(empty message)";
  } catch (const InvalidMeshError& e) {
    message = std::string("InvalidMeshError: ") + e.what();
  }
  fs::remove(p);
  return message;
}

template <class T>
void put(std::string& out, T value, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  out.append(raw, sizeof(T));
}

// A binary PLY of the triangles of s, coordinates as doubles.
std::string binary_ply(const test::Mesh& s, bool big_endian) {
  std::string out = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(s.V.rows()) +
                    "\nproperty double x\nproperty double y\nproperty double z\n"
                    "property uchar red\nelement face " + std::to_string(s.F.rows()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) {
    for (int c = 0; c < 3; ++c) put<double>(out, s.V(v, c), big_endian);
    put<unsigned char>(out, 200, big_endian);
  }
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    put<unsigned char>(out, 3, big_endian);
    for (int c = 0; c < 3; ++c) put<int>(out, s.F(f, c), big_endian);
  }
  return out;
}

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
const std::string kPly = kPlyHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
const std::string kStl =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
    "endloop\nendfacet\nendsolid t\n";

}  // namespace

TEST(MeshIO, BinaryPlyOfBothEndiansReadsInDoublePrecision) {
  test::Mesh s = test::icosphere(1, 1234.5678);
  s.V(0, 0) = 0.1 + 0.2;
  for (const bool big : {false, true}) {
    const fs::path p = temp_path(big ? "be.ply" : "le.ply");
    std::ofstream(p, std::ios::binary) << binary_ply(s, big);
    const MeshData back = read_mesh(p.string());
    fs::remove(p);
    ASSERT_EQ(back.V.rows(), s.V.rows());
    EXPECT_TRUE((back.V.array() == s.V.array()).all()) << big;
    EXPECT_TRUE((back.F.array() == s.F.array()).all()) << big;
  }
}

TEST(MeshIO, AsciiStlKeepsEveryDigitAndMergesEqualPoints) {
  const fs::path p = temp_path("digits.stl");
  std::ofstream(p) << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0.1 0 0\n"
                      "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\n"
                      "outer loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
                      "endfacet\nendsolid t\n";
  const MeshData m = read_mesh(p.string());
  fs::remove(p);
  ASSERT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.V(0, 0), 0.1);
  EXPECT_EQ(m.F(1, 0), 1);
  EXPECT_EQ(m.F(1, 2), 2);
}

// Counts no file of that size can hold are refused before anything is allocated: the OFF
// count near 2^64 / 3 overflowed 3 * nv and corrupted the heap; 2e9 and 4e9 threw bad_alloc.
TEST(MeshIO, HeaderCountsAreCheckedAgainstTheFileSize) {
  const std::string rest = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  for (const std::string count : {"6148914691236517206", "2000000000", "4294967296",
                                  "9223372036854775807"}) {
    EXPECT_NE(read_error("counts.off", "OFF\n" + count + " 1 0\n" + rest).find("more than the rest of the file"),
              std::string::npos) << count;
    std::string ply = kPly;
    ply.replace(ply.find("vertex 3"), 8, "vertex " + count);
    EXPECT_NE(read_error("counts.ply", ply).find("bytes after the header can hold"),
              std::string::npos) << count;
  }
  EXPECT_NE(read_error("negative.off", "OFF\n-3 1 0\n" + rest).find(">= 0"), std::string::npos);
  std::string ply = kPly;
  ply.replace(ply.find("vertex 3"), 8, "vertex -3");
  EXPECT_NE(read_error("negative.ply", ply).find("negative"), std::string::npos);
  EXPECT_NE(read_error("huge.off", "OFF\n18446744073709551616 1 0\n" + rest).find("out of range"),
            std::string::npos);
  std::string stl(84, ' ');
  const std::uint32_t count = 1000;
  std::memcpy(&stl[80], &count, 4);
  EXPECT_NE(read_error("count.stl", stl).find("binary STL of 1000 triangles"), std::string::npos);
  EXPECT_NE(read_error("corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n")
                .find("fewer indices"),
            std::string::npos);
}

// These made OpenMesh's reader spin forever at 100% CPU.
TEST(MeshIO, PlyWithoutEndHeaderOrTruncatedTo16BytesIsAnError) {
  EXPECT_NE(read_error("no_end.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
                .find("no 'end_header'"),
            std::string::npos);
  EXPECT_NE(read_error("sixteen.ply", kPly.substr(0, 16)).find("no 'end_header'"),
            std::string::npos);
  EXPECT_NE(read_error("no_props.ply", "ply\nformat ascii 1.0\nelement junk 99999999999\n" +
                                           kPly.substr(kPly.find("element vertex")))
                .find("has no properties"),
            std::string::npos);
}

TEST(MeshIO, NanAndNonNumericTokensAreErrorsNamingTheLine) {
  const std::string stl_head = kStl.substr(0, kStl.find("vertex 1"));
  const std::string stl_tail = kStl.substr(kStl.find("vertex 0 1"));
  std::string ply = kPly;
  ply.replace(ply.find("\n1 0 0"), 6, "\nNaN 0 0");
  const std::vector<std::tuple<std::string, std::string, std::string>> files = {
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: the vertex's x 'nan'"},
      {"letters.obj", "v 0 0 0\nv a b c\nv 0 1 0\nf 1 2 3\n", "line 2: the vertex's x 'a' is not a number"},
      {"huge.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "line 2: the vertex's x '1e999'"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n", "line 4: the vertex's x 'inf'"},
      {"nan.stl", stl_head + "vertex nan 0 0\n" + stl_tail, "line 5: x 'nan' is not a finite number"},
      {"letters.stl", stl_head + "vertex a b c\n" + stl_tail, "line 5: x 'a' is not a number"},
      {"nan.ply", ply, "line 11: coordinate 'NaN'"},
  };
  for (const auto& [name, text, expected] : files) {
    const std::string message = read_error(name, text);
    EXPECT_NE(message.find(expected), std::string::npos) << name << ": " << message;
  }
}

TEST(MeshIO, TruncatedFilesAreErrorsNotMeshesWithFacesMissing) {
  const test::Mesh s = test::icosphere(1, 1000.0);
  const std::string le = binary_ply(s, false);
  EXPECT_NE(read_error("cut.ply", le.substr(0, le.size() - 7)).find("truncated"),
            std::string::npos);
  EXPECT_NE(read_error("cut_vertex.ply", le.substr(0, le.find("end_header") + 30))
                .find("bytes after the header can hold"),
            std::string::npos);
  EXPECT_NE(read_error("cut_ascii.ply", kPly.substr(0, kPly.size() - 4)).find("face 0 has a list"),
            std::string::npos);
  EXPECT_NE(read_error("cut.stl", kStl.substr(0, kStl.find("endsolid"))).find("without 'endsolid'"),
            std::string::npos);
  const fs::path p = temp_path("whole.stl");
  write_polygon_mesh(p.string(), polygon_mesh_from_triangles(s.V, s.F));
  std::ifstream in(p, std::ios::binary);
  const std::string binary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(p);
  EXPECT_NE(read_error("cut_binary.stl", binary.substr(0, binary.size() - 50)).find("truncated"),
            std::string::npos);
}

TEST(MeshIO, RandomBytesGiveAnErrorWithAMessage) {
  std::mt19937 random(14);
  for (const std::string ext : {"off", "obj", "ply", "stl"})
    for (const size_t size : {size_t{0}, size_t{3}, size_t{16}, size_t{84}, size_t{5000}}) {
      std::string bytes(size, '\0');
      for (char& c : bytes) c = static_cast<char>(random() & 0xff);
      const std::string message = read_error("random." + ext, bytes);
      EXPECT_GT(message.size(), 20u) << ext << " " << size << ": '" << message << "'";
    }
}
