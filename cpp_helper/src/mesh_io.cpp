#include "mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <mutex>
#include <sstream>

#include "mesh_error.h"

namespace sspq {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string extension_of(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void require_known_extension(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
    throw MeshIOError("cannot tell the format of '" + path +
                      "': the extension must be .obj, .ply, .off or .stl");
}

// OpenMesh reports dropped faces only on its global error stream: capture it while reading.
// The stream is global, hence the lock.
std::mutex openmesh_stream_lock;

class CapturedOpenMeshErrors {
 public:
  CapturedOpenMeshErrors() : lock_(openmesh_stream_lock) {
    ::omerr().disconnect(std::cerr);
    ::omerr().connect(text_);
  }
  ~CapturedOpenMeshErrors() {
    ::omerr().flush();
    ::omerr().disconnect(text_);
    ::omerr().connect(std::cerr);
  }
  std::string text() {
    ::omerr().flush();
    return text_.str();
  }

 private:
  std::lock_guard<std::mutex> lock_;
  std::ostringstream text_;
};

// OpenMesh's OBJ reader skips faces it cannot take without a message: count them ourselves.
size_t obj_face_lines(const std::string& path) {
  std::ifstream in(path);
  size_t count = 0;
  std::string line;
  while (std::getline(in, line)) {
    const auto start = line.find_first_not_of(" \t");
    if (start != std::string::npos && line.compare(start, 2, "f ") == 0) ++count;
  }
  return count;
}

}  // namespace

MeshData read_mesh(const std::string& path) {
  require_known_extension(path);
  if (!std::ifstream(path).good()) throw MeshIOError("cannot open '" + path + "' for reading");

  PolyMesh mesh;
  mesh.request_face_status();
  std::string errors;
  bool ok;
  {
    CapturedOpenMeshErrors capture;
    OpenMesh::IO::Options options;
    ok = OpenMesh::IO::read_mesh(mesh, path, options);
    errors = capture.text();
  }
  if (!ok) throw MeshIOError("cannot read '" + path + "': not a valid mesh file" +
                             (errors.empty() ? std::string() : " (" + errors + ")"));
  const std::string openmesh_says = errors.empty() ? "" : " (OpenMesh: " + errors + ")";
  for (const auto fh : mesh.faces())
    if (mesh.status(fh).fixed_nonmanifold()) {
      std::ostringstream s;
      s << "'" << path << "': face " << fh.idx()
        << " makes a non-manifold edge or vertex, or is oriented against its neighbours"
        << openmesh_says;
      throw InvalidMeshError(s.str());
    }
  if (!errors.empty())
    throw InvalidMeshError("'" + path + "' has faces that cannot be used" + openmesh_says);

  if (extension_of(path) == "obj") {
    const size_t in_file = obj_face_lines(path);
    if (in_file != mesh.n_faces()) {
      std::ostringstream s;
      s << "'" << path << "' has " << in_file << " faces, but only " << mesh.n_faces()
        << " can be used: some use a vertex twice or have fewer than three corners";
      throw InvalidMeshError(s.str());
    }
  }

  MeshData data;
  for (const auto fh : mesh.faces())
    if (mesh.valence(fh) > 3) ++data.triangulated_polygons;
  if (data.triangulated_polygons > 0) mesh.triangulate();

  data.V.resize(static_cast<Eigen::Index>(mesh.n_vertices()), 3);
  for (const auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    data.V.row(vh.idx()) << p[0], p[1], p[2];
  }
  data.F.resize(static_cast<Eigen::Index>(mesh.n_faces()), 3);
  for (const auto fh : mesh.faces()) {
    int c = 0;
    for (const auto vh : mesh.fv_range(fh)) data.F(fh.idx(), c++) = vh.idx();
  }
  return data;
}

void write_mesh(const std::string& path, const Vertices& V, const Faces& F) {
  require_known_extension(path);
  PolyMesh mesh;
  std::vector<PolyMesh::VertexHandle> handles;
  handles.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    handles.push_back(mesh.add_vertex(PolyMesh::Point(V(v, 0), V(v, 1), V(v, 2))));
  std::string errors;
  bool ok;
  {
    CapturedOpenMeshErrors capture;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const auto fh = mesh.add_face(handles[F(f, 0)], handles[F(f, 1)], handles[F(f, 2)]);
      if (!fh.is_valid()) {
        std::ostringstream s;
        s << "face " << f << " cannot be added (non-manifold or misoriented)";
        throw InvalidMeshError(s.str());
      }
    }
    OpenMesh::IO::Options options;
    if (extension_of(path) == "stl") options += OpenMesh::IO::Options::Binary;
    ok = OpenMesh::IO::write_mesh(mesh, path, options, 17);
    errors = capture.text();
  }
  if (!ok) throw MeshIOError("cannot write '" + path + "'" +
                             (errors.empty() ? std::string() : ": " + errors));
}

}  // namespace sspq
