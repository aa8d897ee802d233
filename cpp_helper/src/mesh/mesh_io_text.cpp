// OBJ and OFF in double precision: OpenMesh 9 reads and writes both through single
// precision, which moves a 10 m shell's vertices by up to 0.5 micrometres and breaks the
// exact equilibrium of the sample shells.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>

#include "mesh_error.h"
#include "mesh_io_fields.h"
#include "mesh_io_formats.h"

namespace sspq {
namespace {

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw MeshIOError("cannot write '" + path + "': cannot open it for writing");
  return out;
}

void finish_writing(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw MeshIOError("cannot write '" + path + "': write failed (disk full?)");
}

// The shortest decimal that reads back to exactly x.
void put_number(std::ostream& out, double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  out.write(buffer, end - buffer);
}

void put_point(std::ostream& out, const Vertices& V, Eigen::Index v) {
  for (int c = 0; c < 3; ++c) {
    out << ' ';
    put_number(out, V(v, c));
  }
}

// The corners of face f, each plus `base` (OBJ counts from 1, OFF from 0).
void put_corners(std::ostream& out, const PolygonMesh& mesh, int f, int base) {
  for (int k = mesh.start[f]; k < mesh.start[f + 1]; ++k) out << ' ' << mesh.index[k] + base;
  out << '\n';
}

Vertices to_vertices(const std::vector<double>& xyz) {
  return Eigen::Map<const Vertices>(xyz.data(), static_cast<Eigen::Index>(xyz.size() / 3), 3);
}

}  // namespace

PolygonMesh read_obj(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  TextFields text(path, bytes);
  std::vector<double> xyz;
  std::vector<long long> pending;  // face corners as written, resolved once all vertices are known
  std::vector<long> pending_line;
  PolygonMesh mesh;
  std::string_view record, corner;
  while (text.next_line(true)) {
    text.next_field(record);
    if (record == "v") {
      for (const char* what : {"the vertex's x", "the vertex's y", "the vertex's z"})
        xyz.push_back(text.coordinate(what));
    } else if (record == "f") {
      int corners = 0;
      while (text.next_field(corner)) {
        // `a`, `a/t`, `a//n` or `a/t/n`: the vertex index is the part before the first '/'.
        long long index = text.to_integer(corner.substr(0, corner.find('/')), "the face corner");
        // OBJ indices are 1-based; negative ones count back from the last vertex so far.
        if (index < 0) index += static_cast<long long>(xyz.size() / 3) + 1;
        pending.push_back(index - 1);
        ++corners;
      }
      if (corners < 3) throw InvalidMeshError(text.where() + "a face needs at least three corners");
      pending_line.push_back(text.line());
      mesh.start.push_back(static_cast<int>(pending.size()));
    }
  }
  mesh.V = to_vertices(xyz);
  const long long n = static_cast<long long>(mesh.V.rows());
  mesh.index.reserve(pending.size());
  for (size_t f = 0; f + 1 < mesh.start.size(); ++f)
    for (int k = mesh.start[f]; k < mesh.start[f + 1]; ++k) {
      if (pending[k] < 0 || pending[k] >= n)
        throw InvalidMeshError(at_line(path, pending_line[f]) + "face " + std::to_string(f) +
                               " refers to vertex " + std::to_string(pending[k] + 1) +
                               ", but the file has " + std::to_string(n) + " vertices");
      mesh.index.push_back(static_cast<int>(pending[k]));
    }
  return mesh;
}

PolygonMesh read_off(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  TextFields text(path, bytes);
  auto next_line = [&](const char* what) {
    if (!text.next_line(true)) throw MeshIOError("'" + path + "' ends before " + what);
  };
  next_line("its header");
  std::string_view magic, field;
  text.next_field(magic);
  if (magic != "OFF")
    throw MeshIOError("cannot read '" + path + "': not an OFF file (it begins with '" +
                      printable(magic) + "', not 'OFF')");
  if (!text.next_field(field)) {  // the counts are usually on a line of their own
    next_line("its counts");
    text.next_field(field);
  }
  const long long nv = text.to_integer(field, "the vertex count");
  const long long nf = text.integer("the face count");
  if (nv < 0 || nf < 0) throw MeshIOError(text.where() + "the vertex and face counts must be >= 0");
  // Every vertex line holds at least "0 0 0\n" and every face line "3 0 1 2\n": counts the
  // file cannot hold are refused before anything is allocated.
  const std::uint64_t left = text.bytes_left() + 1;
  if (!fits_in(static_cast<std::uint64_t>(nv), 6, left) ||
      !fits_in(static_cast<std::uint64_t>(nf), 8, left) ||
      6 * static_cast<std::uint64_t>(nv) + 8 * static_cast<std::uint64_t>(nf) > left)
    throw MeshIOError(text.where() + "the header says " + std::to_string(nv) + " vertices and " +
                      std::to_string(nf) + " faces, more than the rest of the file (" +
                      std::to_string(left - 1) + " bytes) can hold");
  if (nv > std::numeric_limits<int>::max() || nf > std::numeric_limits<int>::max())
    throw MeshIOError(text.where() + "more vertices or faces than the helper can index (2^31 - 1)");

  PolygonMesh mesh;
  std::vector<double> xyz;
  xyz.reserve(static_cast<size_t>(3 * nv));
  for (long long v = 0; v < nv; ++v) {
    next_line("all its vertices");
    for (const char* what : {"the vertex's x", "the vertex's y", "the vertex's z"})
      xyz.push_back(text.coordinate(what));
  }
  mesh.V = to_vertices(xyz);
  for (long long f = 0; f < nf; ++f) {
    next_line("all its faces");
    const long long corners = text.integer("the face's corner count");
    if (corners < 3) throw InvalidMeshError(text.where() + "a face needs at least three corners");
    if (static_cast<std::uint64_t>(corners) > text.bytes_left())
      throw MeshIOError(text.where() + "the face has fewer indices than it says");
    for (long long k = 0; k < corners; ++k) {
      if (!text.next_field(field))
        throw MeshIOError(text.where() + "the face has fewer indices than it says");
      const long long index = text.to_integer(field, "the face corner");
      if (index < 0 || index >= nv)
        throw InvalidMeshError(text.where() + "face " + std::to_string(f) + " refers to vertex " +
                               std::to_string(index) + ", but the file has " +
                               std::to_string(nv) + " vertices");
      mesh.index.push_back(static_cast<int>(index));
    }
    mesh.start.push_back(static_cast<int>(mesh.index.size()));
  }
  return mesh;
}

void write_obj(const std::string& path, const PolygonMesh& mesh) {
  std::ofstream out = open_for_writing(path);
  out << "# SSPQ: " << mesh.V.rows() << " vertices, " << mesh.face_count() << " faces\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    out << 'v';
    put_point(out, mesh.V, v);
    out << '\n';
  }
  for (int f = 0; f < mesh.face_count(); ++f) {
    out << 'f';
    put_corners(out, mesh, f, 1);
  }
  finish_writing(out, path);
}

void write_off(const std::string& path, const PolygonMesh& mesh) {
  std::ofstream out = open_for_writing(path);
  out << "OFF\n" << mesh.V.rows() << ' ' << mesh.face_count() << " 0\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    put_point(out, mesh.V, v);
    out << '\n';
  }
  for (int f = 0; f < mesh.face_count(); ++f) {
    out << mesh.corner_count(f);
    put_corners(out, mesh, f, 0);
  }
  finish_writing(out, path);
}

}  // namespace sspq
