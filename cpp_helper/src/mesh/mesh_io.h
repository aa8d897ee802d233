// mesh_io: reading and writing triangle meshes in OBJ, OFF, PLY and STL.
//
// read_mesh: the format is taken from the file extension (case-insensitive). Polygons with
//   more than three corners are fan-triangulated from their first corner (exact for the
//   convex panels design tools export); `triangulated_polygons` counts them so that the
//   caller can warn. Vertex order is the file's (STL has no shared vertices: equal points
//   are merged). Throws MeshIOError for a missing, unreadable or malformed file or an
//   unknown extension, and InvalidMeshError for faces that cannot be used (fewer than three
//   corners, an index out of range, and in PLY/STL a face OpenMesh cannot take: a vertex
//   used twice, a non-manifold or inconsistently oriented face), never dropping them.
// read_polygon_mesh: the same, without the triangulation (faces as written in the file).
// write_polygon_mesh: OBJ, OFF and PLY as text, STL as binary (triangles only). Checks the
//   mesh with check_polygon_mesh first; throws MeshIOError on failure. Triangle meshes are
//   written through polygon_mesh_from_triangles.
// Precision: OBJ and OFF are read and written by the project in double precision (the
//   shortest decimal that reads back exactly); PLY and STL go through OpenMesh 9, which
//   passes coordinates through single precision (about 7 significant digits).
#pragma once
#include <string>

#include "polygon_mesh.h"

namespace sspq {

struct MeshData {
  Vertices V;
  Faces F;
  int triangulated_polygons = 0;
};

MeshData read_mesh(const std::string& path);
PolygonMesh read_polygon_mesh(const std::string& path);
void write_polygon_mesh(const std::string& path, const PolygonMesh& mesh);

}  // namespace sspq
