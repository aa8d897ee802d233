// Internal to mesh_io: polygon meshes as read from or written to one file format.
#pragma once
#include <string>

#include "polygon_mesh.h"

namespace sspq {

// OBJ and OFF as text in double precision (written with the shortest decimal that reads
// back to the same double). OBJ: `v x y z` and `f a b c ...` with 1-based or negative
// indices, `a/t/n` corners allowed; other records (vt, vn, g, o, usemtl, l, ...) are skipped.
// OFF: the counts line, vertices, then `k i1 ... ik` per face (trailing colours ignored).
// Throws MeshIOError (cannot open, malformed, a NaN, counts the file cannot hold) or
// InvalidMeshError (bad index), with the line number.
PolygonMesh read_obj(const std::string& path);
PolygonMesh read_off(const std::string& path);
void write_obj(const std::string& path, const PolygonMesh& mesh);
void write_off(const std::string& path, const PolygonMesh& mesh);

// PLY (ASCII, binary little or big endian) and STL (ASCII or binary) read by the project in
// double precision; every header count is checked against the file's size first, and a
// truncated file, a NaN or a token that is not a number throws MeshIOError naming the line
// (text) or the element (binary). STL points that are equal are merged into one vertex.
PolygonMesh read_ply(const std::string& path);
PolygonMesh read_stl(const std::string& path);

// PLY (text) and STL (binary) written through OpenMesh, which passes coordinates through
// single precision (STL stores single precision anyway). STL holds triangles only: writing a
// polygon to it throws MeshIOError.
void write_with_openmesh(const std::string& path, const PolygonMesh& mesh);

}  // namespace sspq
