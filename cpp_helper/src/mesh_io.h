// mesh_io: reading and writing triangle meshes in OBJ, PLY, OFF and STL (through OpenMesh).
//
// read_mesh: the format is taken from the file extension (case-insensitive). Polygons with
//   more than three corners are triangulated (OpenMesh's fan triangulation, fine for the
//   convex panels design tools export); `triangulated_polygons` counts them so that the
//   caller can warn. Vertex order is the file's (STL has no shared vertices: OpenMesh merges
//   equal points). Throws MeshIOError for a missing or unreadable file or an unknown
//   extension, and InvalidMeshError for faces OpenMesh cannot take as they are (a face using
//   a vertex twice, an index out of range, a non-manifold or inconsistently oriented face),
//   rather than silently dropping or detaching them as OpenMesh would.
// write_mesh: OBJ, OFF and PLY as text, STL as binary. Throws MeshIOError on failure.
// Precision: OpenMesh 9 passes coordinates through single precision both when reading and
// when writing, whatever the mesh's point type: a round trip keeps about 7 significant
// digits (0.6 micrometres on a 10 m shell in mm). Every later stage computes in double.
#pragma once
#include <string>

#include "triangle_mesh.h"

namespace sspq {

struct MeshData {
  Vertices V;
  Faces F;
  int triangulated_polygons = 0;
};

MeshData read_mesh(const std::string& path);
void write_mesh(const std::string& path, const Vertices& V, const Faces& F);

}  // namespace sspq
