// A polygon mesh as arrays: V (n x 3) and faces in CSR form, the corners of face f being
// index[start[f] .. start[f + 1]), 0-based, counter-clockwise around the face normal.
// Used for mesh files (which may hold polygons) and for the quad meshes of later stages.
#pragma once
#include <vector>

#include "triangle_mesh.h"

namespace sspq {

struct PolygonMesh {
  Vertices V;
  std::vector<int> start{0}, index;

  int face_count() const { return static_cast<int>(start.size()) - 1; }
  int corner_count(int f) const { return start[f + 1] - start[f]; }
};

// The triangles of F as a polygon mesh.
PolygonMesh polygon_mesh_from_triangles(const Vertices& V, const Faces& F);

// Throws InvalidMeshError unless every face has three or more corners, all of them valid
// and distinct vertex indices, and every coordinate is finite.
void check_polygon_mesh(const PolygonMesh& mesh);

}  // namespace sspq
