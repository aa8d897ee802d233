#include "mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "mesh_error.h"
#include "mesh_io_formats.h"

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

MeshData read_mesh(const std::string& path) {
  const Format format = format_of(path);
  if (!std::ifstream(path).good()) throw MeshIOError("cannot open '" + path + "' for reading");
  const PolygonMesh polygons = format == Format::obj   ? read_obj(path)
                               : format == Format::off ? read_off(path)
                                                       : read_with_openmesh(path);
  // Fan triangulation from each polygon's first corner: exact for the convex (planar)
  // panels design tools export.
  MeshData data;
  data.V = polygons.V;
  const size_t face_count = polygons.start.size() - 1;
  size_t triangles = 0;
  for (size_t f = 0; f < face_count; ++f) {
    const int corners = polygons.start[f + 1] - polygons.start[f];
    triangles += static_cast<size_t>(corners - 2);
    if (corners > 3) ++data.triangulated_polygons;
  }
  data.F.resize(static_cast<Eigen::Index>(triangles), 3);
  Eigen::Index t = 0;
  for (size_t f = 0; f < face_count; ++f) {
    const int* corner = polygons.index.data() + polygons.start[f];
    for (int k = 1; k + 1 < polygons.start[f + 1] - polygons.start[f]; ++k)
      data.F.row(t++) << corner[0], corner[k], corner[k + 1];
  }
  return data;
}

void write_mesh(const std::string& path, const Vertices& V, const Faces& F) {
  const Format format = format_of(path);
  if (format == Format::obj) return write_obj(path, V, F);
  if (format == Format::off) return write_off(path, V, F);
  write_with_openmesh(path, V, F);
}

}  // namespace sspq
