// Internal to mesh_io: polygon meshes as read from or written to one file format.
#pragma once
#include <string>

#include "polygon_mesh.h"

namespace sspq {

// OBJ and OFF as text in double precision (written with the shortest decimal that reads
// back to the same double). OBJ: `v x y z` and `f a b c ...` with 1-based or negative
// indices, `a/t/n` corners allowed; other records (vt, vn, g, o, usemtl, l, ...) are skipped.
// OFF: the counts line, vertices, then `k i1 ... ik` per face (trailing colours ignored).
// Throws MeshIOError (cannot open, malformed) or InvalidMeshError (bad index), with the
// line number.
PolygonMesh read_obj(const std::string& path);
PolygonMesh read_off(const std::string& path);
void write_obj(const std::string& path, const PolygonMesh& mesh);
void write_off(const std::string& path, const PolygonMesh& mesh);

// PLY (text or binary) and STL through OpenMesh, which passes coordinates through single
// precision (STL stores single precision anyway). STL holds triangles only: writing a
// polygon to it throws MeshIOError.
PolygonMesh read_with_openmesh(const std::string& path);
void write_with_openmesh(const std::string& path, const PolygonMesh& mesh);

}  // namespace sspq
