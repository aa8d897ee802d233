// PLY and STL through OpenMesh.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <mutex>
#include <sstream>

#include "mesh_error.h"
#include "mesh_io_formats.h"

namespace sspq {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OpenMeshPolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh reports dropped faces only on its global error stream: capture it while it
// works, and silence its log stream ("[STLWriter] : write binary file"), which would reach
// FreeCAD's console. The streams are global, hence the lock.
std::mutex openmesh_stream_lock;

class CapturedOpenMeshErrors {
 public:
  CapturedOpenMeshErrors() : lock_(openmesh_stream_lock) {
    ::omerr().disconnect(std::cerr);
    ::omerr().connect(text_);
    ::omlog().disable();
  }
  ~CapturedOpenMeshErrors() {
    ::omlog().enable();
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

bool is_stl(const std::string& path) {
  const std::string tail = path.size() >= 4 ? path.substr(path.size() - 4) : path;
  return tail == ".stl" || tail == ".STL" || tail == ".Stl";
}

}  // namespace

PolygonMesh read_with_openmesh(const std::string& path) {
  OpenMeshPolyMesh mesh;
  mesh.request_face_status();
  std::string errors;
  bool ok;
  {
    CapturedOpenMeshErrors capture;
    OpenMesh::IO::Options options;
    ok = OpenMesh::IO::read_mesh(mesh, path, options);
    errors = capture.text();
  }
  const std::string openmesh_says = errors.empty() ? "" : " (OpenMesh: " + errors + ")";
  if (!ok) throw MeshIOError("cannot read '" + path + "': not a valid mesh file" + openmesh_says);
  // OpenMesh detaches a face that would make an edge non-manifold (duplicating its
  // vertices) instead of failing: report it rather than return a changed mesh.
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

  PolygonMesh out;
  out.V.resize(static_cast<Eigen::Index>(mesh.n_vertices()), 3);
  for (const auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    out.V.row(vh.idx()) << p[0], p[1], p[2];
  }
  for (const auto fh : mesh.faces()) {
    for (const auto vh : mesh.fv_range(fh)) out.index.push_back(vh.idx());
    out.start.push_back(static_cast<int>(out.index.size()));
  }
  return out;
}

void write_with_openmesh(const std::string& path, const PolygonMesh& polygons) {
  const bool stl = is_stl(path);
  OpenMeshPolyMesh mesh;
  std::vector<OpenMeshPolyMesh::VertexHandle> handles;
  handles.reserve(static_cast<size_t>(polygons.V.rows()));
  for (Eigen::Index v = 0; v < polygons.V.rows(); ++v)
    handles.push_back(mesh.add_vertex(
        OpenMeshPolyMesh::Point(polygons.V(v, 0), polygons.V(v, 1), polygons.V(v, 2))));
  std::string errors;
  bool ok;
  {
    CapturedOpenMeshErrors capture;
    std::vector<OpenMeshPolyMesh::VertexHandle> corners;
    for (int f = 0; f < polygons.face_count(); ++f) {
      if (stl && polygons.corner_count(f) != 3)
        throw MeshIOError("cannot write '" + path + "': STL holds triangles only, and face " +
                          std::to_string(f) + " has " + std::to_string(polygons.corner_count(f)) +
                          " corners (write OBJ, OFF or PLY)");
      corners.clear();
      for (int k = polygons.start[f]; k < polygons.start[f + 1]; ++k)
        corners.push_back(handles[polygons.index[k]]);
      if (!mesh.add_face(corners).is_valid()) {
        std::ostringstream s;
        s << "face " << f << " cannot be added (non-manifold vertex or edge)";
        throw InvalidMeshError(s.str());
      }
    }
    OpenMesh::IO::Options options;
    if (stl) options += OpenMesh::IO::Options::Binary;
    ok = OpenMesh::IO::write_mesh(mesh, path, options, 17);  // all digits OpenMesh keeps
    errors = capture.text();
  }
  if (!ok) throw MeshIOError("cannot write '" + path + "'" +
                             (errors.empty() ? std::string() : ": " + errors));
}

}  // namespace sspq
