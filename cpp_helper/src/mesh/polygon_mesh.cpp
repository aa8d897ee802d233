#include "polygon_mesh.h"

#include <sstream>

#include "mesh_error.h"

namespace sspq {

PolygonMesh polygon_mesh_from_triangles(const Vertices& V, const Faces& F) {
  PolygonMesh mesh;
  mesh.V = V;
  mesh.index.assign(F.data(), F.data() + F.size());
  mesh.start.resize(static_cast<size_t>(F.rows()) + 1);
  for (size_t f = 0; f < mesh.start.size(); ++f) mesh.start[f] = static_cast<int>(3 * f);
  return mesh;
}

void check_polygon_mesh(const PolygonMesh& mesh) {
  const Eigen::Index n = mesh.V.rows();
  if (n == 0) throw InvalidMeshError("the mesh has no vertices");
  if (mesh.face_count() <= 0) throw InvalidMeshError("the mesh has no faces");
  for (Eigen::Index v = 0; v < n; ++v)
    if (!mesh.V.row(v).allFinite()) {
      std::ostringstream s;
      s << "vertex " << v << " has a NaN or infinite coordinate";
      throw InvalidMeshError(s.str());
    }
  if (mesh.start.front() != 0 || mesh.start.back() != static_cast<int>(mesh.index.size()))
    throw InvalidMeshError("the face offsets do not match the corner list");
  for (int f = 0; f < mesh.face_count(); ++f) {
    if (mesh.corner_count(f) < 3) {
      std::ostringstream s;
      s << "face " << f << " has " << mesh.corner_count(f)
        << " corners; a face needs at least three";
      throw InvalidMeshError(s.str());
    }
    for (int k = mesh.start[f]; k < mesh.start[f + 1]; ++k) {
      const int i = mesh.index[k];
      if (i < 0 || i >= n) {
        std::ostringstream s;
        s << "face " << f << " refers to vertex " << i << ", but the mesh has " << n
          << " vertices (valid indices 0.." << n - 1 << ")";
        throw InvalidMeshError(s.str());
      }
      for (int l = mesh.start[f]; l < k; ++l)
        if (mesh.index[l] == i) {
          std::ostringstream s;
          s << "face " << f << " uses vertex " << i << " twice";
          throw InvalidMeshError(s.str());
        }
    }
  }
}

}  // namespace sspq
