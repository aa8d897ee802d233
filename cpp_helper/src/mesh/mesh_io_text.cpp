// OBJ and OFF in double precision: OpenMesh 9 reads and writes both through single
// precision, which moves a 10 m shell's vertices by up to 0.5 micrometres and breaks the
// exact equilibrium of the sample shells.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "mesh_error.h"
#include "mesh_io_formats.h"

namespace sspq {
namespace {

std::string at_line(const std::string& path, long line) {
  return "'" + path + "' line " + std::to_string(line) + ": ";
}

std::ifstream open_for_reading(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MeshIOError("cannot open '" + path + "' for reading");
  return in;
}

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
  std::ifstream in = open_for_reading(path);
  std::vector<double> xyz;
  std::vector<long> pending;  // face corners as written, resolved once all vertices are known
  std::vector<long> pending_line;
  PolygonMesh mesh;
  std::string text, record;
  long line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream fields(text);
    if (!(fields >> record) || record[0] == '#') continue;
    if (record == "v") {
      double p[3];
      if (!(fields >> p[0] >> p[1] >> p[2]))
        throw MeshIOError(at_line(path, line) + "a vertex needs three coordinates");
      xyz.insert(xyz.end(), p, p + 3);
    } else if (record == "f") {
      std::string corner;
      int corners = 0;
      while (fields >> corner) {
        long index = 0;
        const auto [end, error] = std::from_chars(corner.data(), corner.data() + corner.size(), index);
        if (error != std::errc() || (end != corner.data() + corner.size() && *end != '/'))
          throw MeshIOError(at_line(path, line) + "cannot read the face corner '" + corner + "'");
        // OBJ indices are 1-based; negative ones count back from the last vertex so far.
        if (index < 0) index += static_cast<long>(xyz.size() / 3) + 1;
        pending.push_back(index - 1);
        ++corners;
      }
      if (corners < 3)
        throw InvalidMeshError(at_line(path, line) + "a face needs at least three corners");
      pending_line.push_back(line);
      mesh.start.push_back(static_cast<int>(pending.size()));
    }
  }
  if (in.bad()) throw MeshIOError("cannot read '" + path + "': read error");
  mesh.V = to_vertices(xyz);
  const long n = static_cast<long>(mesh.V.rows());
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
  std::ifstream in = open_for_reading(path);
  long line = 0;
  std::string text;
  // The next line that is not empty or a comment.
  auto next_line = [&](const char* what) {
    while (std::getline(in, text)) {
      ++line;
      const auto start = text.find_first_not_of(" \t\r");
      if (start != std::string::npos && text[start] != '#') return std::istringstream(text);
    }
    throw MeshIOError("'" + path + "' ends before " + what);
  };
  std::istringstream header = next_line("its header");
  std::string magic;
  header >> magic;
  if (magic != "OFF")
    throw MeshIOError("cannot read '" + path + "': not an OFF file (first word '" + magic + "')");
  long nv = -1, nf = -1;
  if (!(header >> nv >> nf)) {  // the counts are usually on a line of their own
    std::istringstream counts = next_line("its counts");
    counts >> nv >> nf;
  }
  if (nv < 0 || nf < 0)
    throw MeshIOError(at_line(path, line) + "expected the vertex and face counts");

  PolygonMesh mesh;
  std::vector<double> xyz(static_cast<size_t>(3 * nv));
  for (long v = 0; v < nv; ++v) {
    std::istringstream fields = next_line("all its vertices");
    if (!(fields >> xyz[3 * v] >> xyz[3 * v + 1] >> xyz[3 * v + 2]))
      throw MeshIOError(at_line(path, line) + "a vertex needs three coordinates");
  }
  mesh.V = to_vertices(xyz);
  for (long f = 0; f < nf; ++f) {
    std::istringstream fields = next_line("all its faces");
    long corners = 0;
    if (!(fields >> corners) || corners < 3)
      throw InvalidMeshError(at_line(path, line) + "a face needs at least three corners");
    for (long k = 0; k < corners; ++k) {
      long index = -1;
      if (!(fields >> index))
        throw MeshIOError(at_line(path, line) + "the face has fewer indices than it says");
      if (index < 0 || index >= nv)
        throw InvalidMeshError(at_line(path, line) + "face " + std::to_string(f) +
                               " refers to vertex " + std::to_string(index) + ", but the file has " +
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
