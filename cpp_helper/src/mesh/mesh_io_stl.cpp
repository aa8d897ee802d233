// STL (ASCII and binary) by the project, in double precision (ASCII keeps every digit; binary
// stores single precision). Equal points are merged into one vertex, numbered in order of
// first appearance. A binary file's triangle count must match its size exactly; an ASCII file
// must end with `endsolid`, so that a truncated file is an error, not a mesh with faces missing.
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <vector>

#include "mesh_error.h"
#include "mesh_io_fields.h"
#include "mesh_io_formats.h"

namespace sspq {
namespace {

// Triangles as corner points, merged into a polygon mesh.
class PointMerger {
 public:
  int add(const std::array<double, 3>& p) {
    const auto [at, added] = index_.emplace(p, static_cast<int>(points_.size()));
    if (added) points_.push_back(p);
    return at->second;
  }
  Vertices vertices() const {
    Vertices V(static_cast<Eigen::Index>(points_.size()), 3);
    for (size_t v = 0; v < points_.size(); ++v)
      V.row(static_cast<Eigen::Index>(v)) << points_[v][0], points_[v][1], points_[v][2];
    return V;
  }

 private:
  std::map<std::array<double, 3>, int> index_;  // -0.0 and 0.0 are one point
  std::vector<std::array<double, 3>> points_;
};

constexpr std::size_t kBinaryHeader = 84, kBinaryTriangle = 50;

bool looks_binary(const std::string& bytes) {
  if (bytes.size() < kBinaryHeader) return false;
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + 80, 4);
  return bytes.size() == kBinaryHeader + kBinaryTriangle * static_cast<std::uint64_t>(count);
}

bool starts_with_solid(const std::string& bytes) {
  std::size_t first = bytes.find_first_not_of(" \t\r\n");
  return first != std::string::npos && bytes.compare(first, 5, "solid") == 0;
}

PolygonMesh read_binary_stl(const std::string& path, const std::string& bytes) {
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + 80, 4);
  if (count > static_cast<std::uint32_t>(std::numeric_limits<int>::max() / 3))
    throw MeshIOError("'" + path + "': more triangles than the helper can index");
  PointMerger points;
  PolygonMesh mesh;
  mesh.index.reserve(3 * static_cast<size_t>(count));
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + kBinaryHeader + kBinaryTriangle * t + 12;  // after the normal
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      std::memcpy(xyz, record + 12 * c, 12);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        throw MeshIOError("'" + path + "': triangle " + std::to_string(t) +
                          " has a NaN or infinite coordinate");
      mesh.index.push_back(points.add({xyz[0], xyz[1], xyz[2]}));
    }
    mesh.start.push_back(static_cast<int>(mesh.index.size()));
  }
  mesh.V = points.vertices();
  return mesh;
}

PolygonMesh read_ascii_stl(const std::string& path, const std::string& bytes) {
  TextFields text(path, bytes);
  PointMerger points;
  PolygonMesh mesh;
  std::string_view keyword;
  text.next_line(false);
  text.next_field(keyword);  // "solid", checked by the caller
  int corners = -1;          // in the current facet; -1 outside one
  long facet_line = 0;
  while (text.next_line(false)) {
    text.next_field(keyword);
    if (keyword == "facet") {
      if (corners >= 0) throw MeshIOError(text.where() + "'facet' inside a facet");
      corners = 0;
      facet_line = text.line();
    } else if (keyword == "vertex") {
      if (corners < 0) throw MeshIOError(text.where() + "'vertex' outside a facet");
      if (++corners > 3) throw MeshIOError(text.where() + "a facet with more than three vertices");
      std::array<double, 3> p;
      for (int c = 0; c < 3; ++c) p[c] = text.coordinate(c == 0 ? "x" : c == 1 ? "y" : "z");
      mesh.index.push_back(points.add(p));
    } else if (keyword == "endfacet") {
      if (corners != 3)
        throw MeshIOError(text.where() + "the facet that begins on line " +
                          std::to_string(facet_line) + " has " + std::to_string(corners) +
                          " vertices, not three");
      mesh.start.push_back(static_cast<int>(mesh.index.size()));
      corners = -1;
    } else if (keyword == "endsolid") {
      if (corners >= 0) throw MeshIOError(text.where() + "'endsolid' inside a facet");
      mesh.V = points.vertices();
      return mesh;
    } else if (keyword != "outer" && keyword != "endloop") {
      throw MeshIOError(text.where() + "unexpected '" + printable(keyword) +
                        "' in an ASCII STL file");
    }
  }
  throw MeshIOError("'" + path + "' ends without 'endsolid' (truncated?)" +
                    (corners >= 0 ? " inside the facet that begins on line " +
                                        std::to_string(facet_line)
                                  : std::string()));
}

}  // namespace

PolygonMesh read_stl(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  // Binary files may begin with "solid" too: the size decides first.
  if (looks_binary(bytes)) return read_binary_stl(path, bytes);
  if (starts_with_solid(bytes)) return read_ascii_stl(path, bytes);
  if (bytes.size() < kBinaryHeader)
    throw MeshIOError("cannot read '" + path + "': not an STL file (" +
                      std::to_string(bytes.size()) + " bytes, no 'solid' line)");
  std::uint32_t count;
  std::memcpy(&count, bytes.data() + 80, 4);
  throw MeshIOError("cannot read '" + path + "': a binary STL of " + std::to_string(count) +
                    " triangles has " +
                    std::to_string(kBinaryHeader + kBinaryTriangle * std::uint64_t{count}) +
                    " bytes, this file " + std::to_string(bytes.size()) +
                    " (truncated or not an STL file)");
}

}  // namespace sspq
