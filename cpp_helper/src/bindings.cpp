// Python bindings of the helper (module sspq_workbench._sspq).
//
// Arrays in, arrays out: V as an (n, 3) float array, F as an (m, 3) integer array. Every
// argument is checked here before any stage runs, and every C++ exception becomes an
// exception of sspq_workbench.errors, so no input can take the Python process down.
// Long computations release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "curvature_normal_fit.h"
#include "conjugate_directions.h"
#include "curvature_rusinkiewicz.h"
#include "free_faces.h"
#include "mesh_error.h"
#include "mesh_io.h"
#include "principal_cross_field.h"
#include "validate_mesh.h"

namespace py = pybind11;
using namespace sspq;

namespace {

std::string shape_of(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

Vertices vertices_from(const py::array& array) {
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw InvalidMeshError("vertices must have shape (n, 3), got " + shape_of(array));
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InvalidMeshError("vertices must be numbers, got dtype " +
                           std::string(py::str(array.dtype())));
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>(array);
  return Eigen::Map<const Vertices>(values.data(), values.shape(0), 3);
}

Faces faces_from(const py::array& array) {
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw InvalidMeshError("faces must have shape (m, 3) (triangles), got " + shape_of(array));
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InvalidMeshError("face indices must be integers, got dtype " +
                           std::string(py::str(array.dtype())));
  const auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>(array);
  Faces F(wide.shape(0), 3);
  const long long* p = wide.data();
  for (Eigen::Index k = 0; k < F.size(); ++k) {
    if (p[k] < 0 || p[k] > std::numeric_limits<int>::max()) {
      std::ostringstream s;
      s << "face " << k / 3 << " refers to vertex " << p[k] << ", which is out of range";
      throw InvalidMeshError(s.str());
    }
    F.data()[k] = static_cast<int>(p[k]);
  }
  return F;
}

py::tuple curvature(const py::array& V_in, const py::array& F_in, const std::string& method) {
  if (method != "paper" && method != "ring" && method != "rusinkiewicz")
    throw std::invalid_argument("unknown curvature method '" + method +
                                "': use 'paper', 'ring' or 'rusinkiewicz'");
  const Vertices V = vertices_from(V_in);
  const Faces F = faces_from(F_in);
  auto compute = [&] {
    py::gil_scoped_release release;
    const EdgeTopology topology = validate_mesh(V, F);
    if (method == "rusinkiewicz") return curvature_rusinkiewicz(V, F);
    return curvature_normal_fit(V, F, topology,
                                method == "paper" ? NormalFitMethod::paper
                                                  : NormalFitMethod::ring);
  };
  const PrincipalCurvature c = compute();
  py::array_t<std::uint8_t> support(static_cast<py::ssize_t>(c.support.size()));
  std::copy(c.support.begin(), c.support.end(),
            reinterpret_cast<CurvatureSupport*>(support.mutable_data()));
  return py::make_tuple(c.k1, c.k2, c.d1, c.d2, support);
}

py::dict validate(const py::array& V_in, const py::array& F_in) {
  const Vertices V = vertices_from(V_in);
  const Faces F = faces_from(F_in);
  EdgeTopology topology;
  {
    py::gil_scoped_release release;
    topology = validate_mesh(V, F);
  }
  py::dict info;
  info["face_across"] = topology.face_across;
  info["boundary_edges"] = topology.boundary_edge_count;
  info["interior_edges"] = topology.interior_edge_count;
  return info;
}

py::tuple read_mesh_file(const std::string& path) {
  MeshData data;
  {
    py::gil_scoped_release release;
    data = read_mesh(path);
  }
  return py::make_tuple(data.V, data.F, data.triangulated_polygons);
}

py::tuple read_polygon_mesh_file(const std::string& path) {
  PolygonMesh mesh;
  {
    py::gil_scoped_release release;
    mesh = read_polygon_mesh(path);
  }
  const auto as_array = [](const std::vector<int>& v) {
    return py::array_t<int>(static_cast<py::ssize_t>(v.size()), v.data());
  };
  return py::make_tuple(mesh.V, as_array(mesh.start), as_array(mesh.index));
}

void write_mesh_file(const std::string& path, const py::array& V_in, const py::array& F_in) {
  const Vertices V = vertices_from(V_in);
  const Faces F = faces_from(F_in);
  py::gil_scoped_release release;
  validate_mesh(V, F);
  write_polygon_mesh(path, polygon_mesh_from_triangles(V, F));
}

void write_polygon_mesh_file(const std::string& path, const py::array& V_in,
                             const py::array_t<int, py::array::c_style | py::array::forcecast>& start,
                             const py::array_t<int, py::array::c_style | py::array::forcecast>& index) {
  if (start.ndim() != 1 || index.ndim() != 1 || start.shape(0) < 1)
    throw InvalidMeshError("a polygon mesh needs 1-D face offsets and corner indices");
  PolygonMesh mesh;
  mesh.V = vertices_from(V_in);
  mesh.start.assign(start.data(), start.data() + start.shape(0));
  mesh.index.assign(index.data(), index.data() + index.shape(0));
  py::gil_scoped_release release;
  write_polygon_mesh(path, mesh);
}


// --- Conjugate direction field (issue 3) ---

// A per-face array of `columns` numbers (1: shape (m,), 3: shape (m, 3)), finite.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> per_face(
    const py::array& array, Eigen::Index m, int columns, const char* name) {
  const bool shape_ok = columns == 1 ? array.ndim() == 1 && array.shape(0) == m
                                     : array.ndim() == 2 && array.shape(0) == m &&
                                           array.shape(1) == columns;
  if (!shape_ok) {
    std::ostringstream s;
    s << name << " must have shape (" << m << (columns == 1 ? ",)" : ", 3)")
      << " (one per face), got " << shape_of(array);
    throw InvalidMeshError(s.str());
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InvalidMeshError(std::string(name) + " must be numbers, got dtype " +
                           std::string(py::str(array.dtype())));
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>(array);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), m, columns);
  for (Eigen::Index f = 0; f < m; ++f)
    if (!out.row(f).allFinite()) {
      std::ostringstream s;
      s << name << " of face " << f << " is NaN or infinite";
      throw InvalidMeshError(s.str());
    }
  return out;
}

void check_free_threshold(double eps) {
  if (!std::isfinite(eps) || eps < 1.0)
    throw std::invalid_argument("eps must be a finite number >= 1 (a ratio of curvatures), got " +
                                std::to_string(eps));
}

py::dict singularities_dict(const CrossFieldSingularities& s) {
  py::dict d;
  d["vertices"] = py::array_t<int>(static_cast<py::ssize_t>(s.vertex.size()), s.vertex.data());
  d["quarter_turns"] =
      py::array_t<int>(static_cast<py::ssize_t>(s.quarter_turns.size()), s.quarter_turns.data());
  py::array_t<bool> boundary(static_cast<py::ssize_t>(s.on_boundary.size()));
  std::copy(s.on_boundary.begin(), s.on_boundary.end(), boundary.mutable_data());
  d["on_boundary"] = boundary;
  return d;
}

py::dict cross_field(const py::array& V_in, const py::array& F_in, const py::array& k1_in,
                     const py::array& k2_in, const py::array& d1_in, double alignment,
                     double eps, double cancel_distance) {
  if (!std::isfinite(alignment) || alignment < 0.0)
    throw std::invalid_argument("alignment must be a finite number >= 0, got " +
                                std::to_string(alignment));
  if (!std::isfinite(cancel_distance) || cancel_distance < 0.0)
    throw std::invalid_argument("cancel_distance must be a finite number >= 0, got " +
                                std::to_string(cancel_distance));
  check_free_threshold(eps);
  const Vertices V = vertices_from(V_in);
  const Faces F = faces_from(F_in);
  const Scalars k1 = per_face(k1_in, F.rows(), 1, "k1");
  const Scalars k2 = per_face(k2_in, F.rows(), 1, "k2");
  const Vectors3 d1 = per_face(d1_in, F.rows(), 3, "d1");
  PrincipalCrossField field;
  int euler_characteristic = 0;
  {
    py::gil_scoped_release release;
    const EdgeTopology topology = validate_mesh(V, F);
    field = principal_cross_field(V, F, topology, k1, k2, d1,
                                  CrossFieldParameters{alignment, eps, cancel_distance});
    std::vector<char> used(static_cast<size_t>(V.rows()), 0);
    for (Eigen::Index k = 0; k < F.size(); ++k) used[F.data()[k]] = 1;
    euler_characteristic = static_cast<int>(std::count(used.begin(), used.end(), 1)) -
                           topology.boundary_edge_count - topology.interior_edge_count +
                           static_cast<int>(F.rows());
  }
  py::dict d;
  d["c1"] = field.c1;
  d["c2"] = field.c2;
  d["alignment_weight"] = field.alignment_weight;
  d["matching"] = field.matching;
  d["raw"] = singularities_dict(field.raw);
  d["smoothed"] = singularities_dict(field.smoothed);
  d["euler_characteristic"] = euler_characteristic;
  d["solved_singularity_count"] = field.solved_singularity_count;
  d["cancelled_pairs"] = field.cancelled_pairs;
  d["raw_energy"] = field.raw_energy;
  d["smoothed_energy"] = field.smoothed_energy;
  return d;
}

py::tuple conjugate_field_directions(const py::array& k1_in, const py::array& k2_in,
                                     const py::array& d1_in, const py::array& d2_in,
                                     const py::array& c1_in, const py::array& c2_in, double eps,
                                     bool stretch) {
  check_free_threshold(eps);
  if (k1_in.ndim() != 1) throw InvalidMeshError("k1 must have shape (m,), got " + shape_of(k1_in));
  const Eigen::Index m = k1_in.shape(0);
  const Scalars k1 = per_face(k1_in, m, 1, "k1"), k2 = per_face(k2_in, m, 1, "k2");
  const Vectors3 d1 = per_face(d1_in, m, 3, "d1"), d2 = per_face(d2_in, m, 3, "d2");
  const Vectors3 c1 = per_face(c1_in, m, 3, "c1"), c2 = per_face(c2_in, m, 3, "c2");
  std::vector<char> is_free;
  FieldDirections field;
  {
    py::gil_scoped_release release;
    is_free = free_faces(k1, k2, eps);
    field = stretch ? conjugate_directions(k1, k2, d1, d2, c1, c2, is_free)
                    : FieldDirections{c1, c2};
  }
  py::array_t<bool> free_out(static_cast<py::ssize_t>(m));
  std::copy(is_free.begin(), is_free.end(), free_out.mutable_data());
  return py::make_tuple(field.u, field.v, free_out);
}


}  // namespace

PYBIND11_MODULE(_sspq, m) {
  m.doc() = "SSPQ compiled helper: mesh checks, mesh I/O and the pipeline stages.";

  // Translate into the package's exception classes (one set of types for Python and C++).
  const py::module_ errors = py::module_::import("sspq_workbench.errors");
  static py::object invalid_mesh = errors.attr("InvalidMeshError");
  static py::object mesh_io = errors.attr("MeshIOError");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidMeshError& e) {
      PyErr_SetString(invalid_mesh.ptr(), e.what());
    } catch (const MeshIOError& e) {
      PyErr_SetString(mesh_io.ptr(), e.what());
    }
  });

  m.def("validate_mesh", &validate, py::arg("V"), py::arg("F"),
        "Checks a triangle mesh; returns its edge adjacency ('face_across', m x 3, -1 on "
        "the boundary) and edge counts. Raises InvalidMeshError naming what is wrong.");
  m.def("curvature", &curvature, py::arg("V"), py::arg("F"), py::arg("method"),
        "Per-face principal curvatures: (k1, k2, d1, d2, support), k1 <= k2, C dr = dn.");
  m.def("read_mesh", &read_mesh_file, py::arg("path"),
        "Reads OBJ/PLY/OFF/STL: (V, F, number of polygons that were triangulated).");
  m.def("write_mesh", &write_mesh_file, py::arg("path"), py::arg("V"), py::arg("F"),
        "Writes a triangle mesh: OBJ/OFF exactly, PLY in single precision, binary STL.");
  m.def("read_polygon_mesh", &read_polygon_mesh_file, py::arg("path"),
        "Reads OBJ/PLY/OFF/STL as written: (V, face offsets (m + 1), corner indices).");
  m.def("write_polygon_mesh", &write_polygon_mesh_file, py::arg("path"), py::arg("V"),
        py::arg("start"), py::arg("index"),
        "Writes a polygon mesh given as V, face offsets and corner indices (STL: triangles).");
  m.def("cross_field", &cross_field, py::arg("V"), py::arg("F"), py::arg("k1"), py::arg("k2"),
        py::arg("d1"), py::arg("alignment"), py::arg("eps"), py::arg("cancel_distance"),
        "Smoothed principal cross field: dict with c1, c2 (m x 3), alignment_weight, matching "
        "(m x 3), the raw and smoothed singularities (vertices, quarter_turns, on_boundary), "
        "euler_characteristic (V - E + F over the vertices in use), "
        "solved_singularity_count (before the pair moves), cancelled_pairs and the "
        "smoothness energies raw_energy, smoothed_energy. cancel_distance is a fraction of "
        "the bounding-box diagonal.");
  m.def("conjugate_directions", &conjugate_field_directions, py::arg("k1"), py::arg("k2"),
        py::arg("d1"), py::arg("d2"), py::arg("c1"), py::arg("c2"), py::arg("eps"),
        py::arg("stretch"),
        "Free faces and field directions: (u, v, free); with stretch, u, v = S c1, S c2 "
        "(normalised) on free faces, else c1, c2.");
}
