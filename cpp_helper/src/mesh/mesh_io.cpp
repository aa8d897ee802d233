#include "mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "mesh_error.h"
#include "mesh_io_formats.h"
#include "validate_mesh.h"

namespace sspq {
namespace {

enum class Format { obj, off, ply, stl };

Format format_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "obj") return Format::obj;
  if (ext == "off") return Format::off;
  if (ext == "ply") return Format::ply;
  if (ext == "stl") return Format::stl;
  throw MeshIOError("cannot tell the format of '" + path +
                    "': the extension must be .obj, .ply, .off or .stl");
}

}  // namespace

PolygonMesh read_polygon_mesh(const std::string& path) {
  const Format format = format_of(path);
  if (!std::ifstream(path).good()) throw MeshIOError("cannot open '" + path + "' for reading");
  PolygonMesh mesh = format == Format::obj   ? read_obj(path)
                     : format == Format::off ? read_off(path)
                     : format == Format::ply ? read_ply(path)
                                             : read_stl(path);
  try {
    check_polygon_mesh(mesh);
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError("'" + path + "': " + e.what());
  }
  return mesh;
}

MeshData read_mesh(const std::string& path) {
  const PolygonMesh polygons = read_polygon_mesh(path);
  // Fan triangulation from each polygon's first corner: exact for the convex (planar)
  // panels design tools export.
  MeshData data;
  data.V = polygons.V;
  size_t triangles = 0;
  for (int f = 0; f < polygons.face_count(); ++f) {
    triangles += static_cast<size_t>(polygons.corner_count(f) - 2);
    if (polygons.corner_count(f) > 3) ++data.triangulated_polygons;
  }
  data.F.resize(static_cast<Eigen::Index>(triangles), 3);
  FaceIds polygon_of;  // the messages name the file's faces, not the triangles
  if (data.triangulated_polygons > 0) polygon_of.reserve(triangles);
  Eigen::Index t = 0;
  for (int f = 0; f < polygons.face_count(); ++f) {
    const int* corner = polygons.index.data() + polygons.start[f];
    for (int k = 1; k + 1 < polygons.corner_count(f); ++k) {
      data.F.row(t++) << corner[0], corner[k], corner[k + 1];
      if (data.triangulated_polygons > 0) polygon_of.push_back(f);
    }
  }
  try {
    validate_mesh(data.V, data.F, polygon_of);
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError("'" + path + "': " + e.what());
  }
  return data;
}

void write_polygon_mesh(const std::string& path, const PolygonMesh& mesh) {
  const Format format = format_of(path);
  check_polygon_mesh(mesh);
  if (format == Format::obj) return write_obj(path, mesh);
  if (format == Format::off) return write_off(path, mesh);
  write_with_openmesh(path, mesh);
}

}  // namespace sspq
