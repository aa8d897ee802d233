// Python bindings of the helper (module sspq_workbench._sspq).
//
// Arrays in, arrays out: V as an (n, 3) float array, F as an (m, 3) integer array. Every
// argument is checked here before any stage runs, and every C++ exception becomes an
// exception of sspq_workbench.errors, so no input can take the Python process down.
// Long computations release the GIL. Those that take a `progress` callable (fraction 0..1
// -> bool, or None) call it with the GIL held, from the calling thread, at most once per
// `progress_interval` seconds; a false return (None goes on) raises Cancelled, an exception
// raised by the callable propagates as itself, and either way no result is returned.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "curvature_normal_fit.h"
#include "conjugate_directions.h"
#include "curvature_rusinkiewicz.h"
#include "free_faces.h"
#include "isotropic_remesh.h"
#include "mesh_error.h"
#include "mesh_io.h"
#include "principal_cross_field.h"
#include "planarize_quad_mesh.h"
#include "polygon_planes.h"
#include "polygon_vertex_rings.h"
#include "progress_callback.h"
#include "quad_extraction.h"
#include "quad_mesh_measures.h"
#include "reference_surface.h"
#include "sparse_cholesky.h"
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

// The binary exponent e of the largest coordinate extent of V (2^(e-1) <= extent < 2^e).
int size_exponent(const Vertices& V) {
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
  int exponent = 0;
  if (extent > 0 && std::isfinite(extent)) std::frexp(extent, &exponent);
  return exponent;
}

struct TriangleArrays {
  Vertices V;
  Faces F;
};

TriangleArrays triangles_from(const py::array& V_in, const py::array& F_in) {
  return {vertices_from(V_in), faces_from(F_in)};
}

template <class T>
py::array_t<T> array_of(const std::vector<T>& values) {
  return py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data());
}

// Per-element flags (stored as char) as a bool array.
py::array_t<bool> bool_array_of(const std::vector<char>& flags) {
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
  std::copy(flags.begin(), flags.end(), out.mutable_data());
  return out;
}

// Least time between two progress calls, in seconds: fine enough for a progress bar, and
// the GIL is then taken 20 times a second at most (each time it may wait for another
// Python thread's switch interval, 5 ms).
constexpr double kProgressInterval = 0.05;

// The Progress of one call from a Python callable or None (see the header comment). The
// computation runs without the GIL, so the callable is called with it taken. What it raises
// is kept and the computation stopped with Cancelled, so that the stages unwind as they do
// for a cancel; run() raises it again once the GIL is back.
class PythonProgress {
 public:
  PythonProgress(const py::object& callable, const char* call, double interval)
      : callable_(callable) {
    if (callable.is_none()) return;
    if (!PyCallable_Check(callable.ptr()))
      throw py::type_error("progress must be a callable (fraction -> bool) or None");
    progress_ = Progress([this](double fraction) { return call_python(fraction); }, call,
                         interval);
  }
  PythonProgress(const PythonProgress&) = delete;
  PythonProgress& operator=(const PythonProgress&) = delete;

  // work(progress), a function that releases the GIL itself.
  template <class Work>
  auto run(Work&& work) {
    try {
      return work(progress_);
    } catch (const Cancelled&) {
      if (error_) std::rethrow_exception(error_);
      throw;
    }
  }

 private:
  bool call_python(double fraction) {
    py::gil_scoped_acquire gil;
    try {
      const py::object answer = callable_(fraction);
      if (answer.is_none()) return true;
      const int truth = PyObject_IsTrue(answer.ptr());
      if (truth < 0) throw py::error_already_set();
      return truth == 1;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  py::object callable_;
  Progress progress_;
  std::exception_ptr error_;
};

py::tuple curvature(const py::array& V_in, const py::array& F_in, const std::string& method) {
  if (method != "paper" && method != "ring" && method != "rusinkiewicz")
    throw std::invalid_argument("unknown curvature method '" + method +
                                "': use 'paper', 'ring' or 'rusinkiewicz'");
  TriangleArrays mesh = triangles_from(V_in, F_in);
  auto compute = [&] {
    py::gil_scoped_release release;
    const EdgeTopology topology = validate_mesh(mesh.V, mesh.F);
    // In units of a power of two near the mesh's size: exact (curvatures scale back without
    // rounding), and coordinates of 1e100 or 1e-84 neither over- nor underflow.
    const int exponent = size_exponent(mesh.V);
    mesh.V = (mesh.V.array() * std::ldexp(1.0, -exponent)).matrix();
    PrincipalCurvature c = method == "rusinkiewicz"
                               ? curvature_rusinkiewicz(mesh.V, mesh.F)
                               : curvature_normal_fit(mesh.V, mesh.F, topology,
                                                      method == "paper" ? NormalFitMethod::paper
                                                                        : NormalFitMethod::ring);
    c.k1 *= std::ldexp(1.0, -exponent);
    c.k2 *= std::ldexp(1.0, -exponent);
    return c;
  };
  const PrincipalCurvature c = compute();
  py::array_t<std::uint8_t> support(static_cast<py::ssize_t>(c.support.size()));
  std::copy(c.support.begin(), c.support.end(),
            reinterpret_cast<CurvatureSupport*>(support.mutable_data()));
  return py::make_tuple(c.k1, c.k2, c.d1, c.d2, support);
}

py::dict validate(const py::array& V_in, const py::array& F_in) {
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  EdgeTopology topology;
  {
    py::gil_scoped_release release;
    topology = validate_mesh(mesh.V, mesh.F);
  }
  py::dict info;
  info["face_across"] = topology.face_across;
  info["boundary_edges"] = topology.boundary_edge_count;
  info["interior_edges"] = topology.interior_edge_count;
  return info;
}

py::tuple remesh_isotropically(const py::array& V_in, const py::array& F_in,
                                double target_edge_length, int iterations,
                                long long max_faces, long long max_peak_faces,
                                const py::object& progress, double progress_interval) {
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  PythonProgress reporter(progress, "isotropic remeshing", progress_interval);
  IsotropicRemesh out;
  reporter.run([&](const Progress& p) {
    py::gil_scoped_release release;
    p.report(0.0);  // a cancel asked for before the call stops it before any work
    out = isotropic_remesh(mesh.V, mesh.F, target_edge_length, iterations, max_faces,
                           max_peak_faces, p);
    p.finish();
  });
  return py::make_tuple(out.V, out.F, out.origin_face);
}

py::dict remesh_size(const py::array& V_in, const py::array& F_in, double target_edge_length) {
  if (!(std::isfinite(target_edge_length) && target_edge_length > 0.0))
    throw std::invalid_argument("the target edge length must be a positive number, got " +
                                std::to_string(target_edge_length));
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  IsotropicRemeshSize size;
  {
    py::gil_scoped_release release;
    size = isotropic_remesh_size(mesh.V, mesh.F, target_edge_length);
  }
  py::dict d;
  d["faces"] = size.faces;
  d["peak_faces"] = size.peak_faces;
  return d;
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
  return py::make_tuple(mesh.V, array_of(mesh.start), array_of(mesh.index));
}

void write_mesh_file(const std::string& path, const py::array& V_in, const py::array& F_in) {
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  py::gil_scoped_release release;
  validate_mesh(mesh.V, mesh.F);
  write_polygon_mesh(path, polygon_mesh_from_triangles(mesh.V, mesh.F));
}

// A 1-D array of integers as int, whatever its integer dtype (int32, int64, unsigned,
// byte-swapped). NumPy 2 makes int64 the default integer on every platform, so each value is
// checked against the range of int before the cast (a corner 2^32 must not become vertex 0);
// `what(k)` names entry k in the error. An empty array may have any dtype (np.array([]) is
// float64).
template <class Error, class Name>
std::vector<int> int_values_from(const py::array& array, const std::string& name, Name what) {
  if (array.ndim() != 1) throw Error(name + " must be a 1-D array, got shape " + shape_of(array));
  const char kind = array.dtype().kind();
  if (array.size() > 0 && kind != 'i' && kind != 'u')
    throw Error(name + " must be integers, got dtype " + std::string(py::str(array.dtype())));
  std::vector<int> out(static_cast<size_t>(array.size()));
  if (out.empty()) return out;
  const auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>(array);
  const long long* p = wide.data();
  for (size_t k = 0; k < out.size(); ++k) {
    if (p[k] < 0 || p[k] > std::numeric_limits<int>::max())
      throw Error(what(k) + " is " + std::to_string(p[k]) + ", which is out of range");
    out[k] = static_cast<int>(p[k]);
  }
  return out;
}

template <class Error>
std::vector<int> int_values_from(const py::array& array, const std::string& name) {
  return int_values_from<Error>(array, name,
                                [&](size_t k) { return name + " entry " + std::to_string(k); });
}

// A polygon mesh from V (n, 3), face offsets (m + 1) and corner indices, checked.
PolygonMesh polygon_mesh_from(const py::array& V_in, const py::array& start,
                              const py::array& index) {
  PolygonMesh mesh;
  mesh.V = vertices_from(V_in);
  mesh.start = int_values_from<InvalidMeshError>(
      start, "face offsets", [](size_t f) { return "face offset " + std::to_string(f); });
  if (mesh.start.empty())
    throw InvalidMeshError("a polygon mesh needs face offsets (m + 1 of them), got none");
  mesh.index = int_values_from<InvalidMeshError>(index, "corner indices", [&](size_t k) {
    // The face of corner k: the last offset <= k (offsets are checked below; here only named).
    const auto after = std::upper_bound(mesh.start.begin(), mesh.start.end(), static_cast<int>(k));
    const long face = std::max<long>(0, static_cast<long>(after - mesh.start.begin()) - 1);
    return "corner " + std::to_string(k) + " of the corner list (face " + std::to_string(face) +
           ")";
  });
  check_polygon_mesh(mesh);
  return mesh;
}

void write_polygon_mesh_file(const std::string& path, const py::array& V_in,
                             const py::array& start, const py::array& index) {
  const PolygonMesh mesh = polygon_mesh_from(V_in, start, index);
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
  d["vertices"] = array_of(s.vertex);
  d["quarter_turns"] = array_of(s.quarter_turns);
  d["on_boundary"] = bool_array_of(s.on_boundary);
  return d;
}

py::dict cross_field(const py::array& V_in, const py::array& F_in, const py::array& k1_in,
                     const py::array& k2_in, const py::array& d1_in, double alignment,
                     double eps, double cancel_distance, const py::object& progress,
                     double progress_interval) {
  if (!std::isfinite(alignment) || alignment < 0.0)
    throw std::invalid_argument("alignment must be a finite number >= 0, got " +
                                std::to_string(alignment));
  if (!std::isfinite(cancel_distance) || cancel_distance < 0.0)
    throw std::invalid_argument("cancel_distance must be a finite number >= 0, got " +
                                std::to_string(cancel_distance));
  check_free_threshold(eps);
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  const Vertices& V = mesh.V;
  const Faces& F = mesh.F;
  const Scalars k1 = per_face(k1_in, F.rows(), 1, "k1");
  const Scalars k2 = per_face(k2_in, F.rows(), 1, "k2");
  const Vectors3 d1 = per_face(d1_in, F.rows(), 3, "d1");
  PythonProgress reporter(progress, "cross field", progress_interval);
  PrincipalCrossField field;
  int euler_characteristic = 0;
  reporter.run([&](const Progress& p) {
    py::gil_scoped_release release;
    p.report(0.0);  // a cancel asked for before the call stops it before any work
    const EdgeTopology topology = validate_mesh(V, F);
    field = principal_cross_field(V, F, topology, k1, k2, d1,
                                  CrossFieldParameters{alignment, eps, cancel_distance}, p);
    std::vector<char> used(static_cast<size_t>(V.rows()), 0);
    for (Eigen::Index k = 0; k < F.size(); ++k) used[F.data()[k]] = 1;
    euler_characteristic = static_cast<int>(std::count(used.begin(), used.end(), 1)) -
                           topology.boundary_edge_count - topology.interior_edge_count +
                           static_cast<int>(F.rows());
    p.finish();
  });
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
  return py::make_tuple(field.u, field.v, bool_array_of(is_free));
}


// --- Quad extraction ---

// An (m, 3) integer table per face (adjacency, twins, matchings; -1 allowed), its values
// checked by the stage.
Faces face_table_from(const py::array& array, Eigen::Index m, const char* name) {
  if (array.ndim() != 2 || array.shape(0) != m || array.shape(1) != 3) {
    std::ostringstream s;
    s << name << " must have shape (" << m << ", 3) (one row per face), got " << shape_of(array);
    throw InvalidMeshError(s.str());
  }
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InvalidMeshError(std::string(name) + " must be integers, got dtype " +
                           std::string(py::str(array.dtype())));
  const auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>(array);
  Faces table(m, 3);
  for (Eigen::Index k = 0; k < table.size(); ++k) {
    const long long value = wide.data()[k];
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      std::ostringstream s;
      s << name << " of face " << k / 3 << " is " << value << ", which is out of range";
      throw InvalidMeshError(s.str());
    }
    table.data()[k] = static_cast<int>(value);
  }
  return table;
}

// uv (m, 3, 2): (s, t) per face corner, as one row of six per face (checked by the stage).
CornerParameters corner_parameters_from(const py::array& array, Eigen::Index m) {
  if (array.ndim() != 3 || array.shape(0) != m || array.shape(1) != 3 || array.shape(2) != 2) {
    std::ostringstream s;
    s << "uv must have shape (" << m << ", 3, 2) ((s, t) per face corner), got "
      << shape_of(array);
    throw InvalidMeshError(s.str());
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InvalidMeshError("uv must be numbers, got dtype " + std::string(py::str(array.dtype())));
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>(array);
  return Eigen::Map<const CornerParameters>(values.data(), m, 6);
}

py::dict extract_quad_mesh(const py::array& V_in, const py::array& F_in,
                           const py::array& across_in, const py::array& twin_in,
                           const py::array& matching_in, const py::array& uv_in,
                           double boundary_corner_deg) {
  const TriangleArrays mesh = triangles_from(V_in, F_in);
  const Eigen::Index m = mesh.F.rows();
  const Faces across = face_table_from(across_in, m, "across");
  const Faces twin = face_table_from(twin_in, m, "twin");
  const Faces matching = face_table_from(matching_in, m, "matching");
  const CornerParameters uv = corner_parameters_from(uv_in, m);
  ExtractedQuads out;
  {
    py::gil_scoped_release release;
    out = extract_quads(mesh.V, mesh.F, across, twin, matching, uv, boundary_corner_deg);
  }
  py::dict d;
  d["V"] = out.mesh.V;
  d["start"] = array_of(out.mesh.start);
  d["index"] = array_of(out.mesh.index);
  d["face"] = out.face;
  d["barycentric"] = out.barycentric;
  d["on_boundary"] = bool_array_of(out.on_boundary);
  d["dropped_faces"] = out.dropped_faces;
  return d;
}


// --- Planarisation and panel measures (issue 5) ---

py::dict planarize(const py::array& V_in, const py::array& start, const py::array& index,
                   const ReferenceSurface& reference, double tolerance, int max_iterations,
                   double planarity_weight, double closeness_weight, double boundary_weight,
                   double fairness_weight, double position_weight, int history,
                   double distance_slack, double boundary_slack, const py::object& progress,
                   double progress_interval) {
  const PolygonMesh mesh = polygon_mesh_from(V_in, start, index);
  const PlanarizeParameters parameters{tolerance,       max_iterations,  planarity_weight,
                                       closeness_weight, boundary_weight, fairness_weight,
                                       position_weight, history,         distance_slack,
                                       boundary_slack};
  PythonProgress reporter(progress, "planarisation", progress_interval);
  PlanarizeResult result;
  reporter.run([&](const Progress& p) {
    py::gil_scoped_release release;
    p.report(0.0);
    result = planarize_quad_mesh(mesh, reference, parameters, p);
    p.finish();
  });
  std::vector<double> deviation, mean_distance, max_distance, weight;
  for (const PlanarizeIteration& it : result.history) {
    deviation.push_back(it.max_deviation);
    mean_distance.push_back(it.mean_distance);
    max_distance.push_back(it.max_distance);
    weight.push_back(it.planarity_weight);
  }
  py::dict d;
  d["V"] = result.V;
  d["max_deviation"] = array_of(deviation);
  d["mean_distance"] = array_of(mean_distance);
  d["max_distance"] = array_of(max_distance);
  d["planarity_weight"] = array_of(weight);
  d["stop_reason"] = result.stop == PlanarizeStop::tolerance ? "tolerance"
                     : result.stop == PlanarizeStop::stalled ? "stalled"
                     : result.stop == PlanarizeStop::folding ? "folding"
                                                             : "iteration limit";
  d["held_boundary"] = bool_array_of(result.held);
  d["folding_faces"] = array_of(result.folding_faces);
  return d;
}

py::tuple planes_of_polygons(const py::array& V_in, const py::array& start,
                             const py::array& index) {
  const PolygonMesh mesh = polygon_mesh_from(V_in, start, index);
  PolygonPlanes planes;
  {
    py::gil_scoped_release release;
    planes = polygon_planes(mesh);
  }
  return py::make_tuple(planes.centroid, planes.normal, planes.deviation);
}

py::dict measures_of_quad_mesh(const py::array& V_in, const py::array& start,
                               const py::array& index) {
  const PolygonMesh mesh = polygon_mesh_from(V_in, start, index);
  QuadMeshMeasures measures;
  {
    py::gil_scoped_release release;
    polygon_planes(mesh);  // rejects degenerate faces, whose quad area would be zero
    measures = quad_mesh_measures(mesh, polygon_vertex_rings(mesh));
  }
  py::dict d;
  d["gamma"] = measures.gamma;
  d["phi"] = measures.phi;
  d["quad_count"] = measures.quad_count;
  d["regular_vertex_count"] = measures.regular_vertex_count;
  return d;
}

py::tuple vertex_rings(const py::array& V_in, const py::array& start, const py::array& index) {
  const PolygonMesh mesh = polygon_mesh_from(V_in, start, index);
  VertexRings rings;
  {
    py::gil_scoped_release release;
    rings = polygon_vertex_rings(mesh);
  }
  return py::make_tuple(array_of(rings.start), array_of(rings.neighbour),
                        bool_array_of(rings.on_boundary));
}

// Coordinates beyond this are refused by the distance queries, as by the Python side
// (polygon_mesh.MAX_COORDINATE): their squared distances would overflow to infinity.
constexpr double kMaxCoordinate = 1e150;

void check_coordinate_range(const Vertices& P, const char* what) {
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (P.row(i).cwiseAbs().maxCoeff() > kMaxCoordinate)
      throw InvalidMeshError(std::string(what) + " " + std::to_string(i) +
                             " has a coordinate beyond 1e150: squared distances would "
                             "overflow double precision; check the length unit or rescale");
}

// The trees of a reference surface (V, F), built without the GIL.
std::unique_ptr<ReferenceSurface> reference_tree_of(const py::array& V_in, const py::array& F_in) {
  const TriangleArrays reference_mesh = triangles_from(V_in, F_in);
  check_coordinate_range(reference_mesh.V, "vertex");
  py::gil_scoped_release release;
  return std::make_unique<ReferenceSurface>(reference_mesh.V, reference_mesh.F);
}

py::tuple distances_with(const ReferenceSurface& reference, const py::array& points_in) {
  const Vertices P = vertices_from(points_in);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (!P.row(i).allFinite())
      throw InvalidMeshError("point " + std::to_string(i) + " has a NaN or infinite coordinate");
  check_coordinate_range(P, "point");
  Scalars to_surface, to_boundary;
  {
    py::gil_scoped_release release;
    to_surface = distances_to_surface(reference, P);
    to_boundary = distances_to_boundary(reference, P);
  }
  return py::make_tuple(to_surface, to_boundary);
}

py::tuple reference_distances(const py::array& points_in, const py::array& reference_V,
                              const py::array& reference_F) {
  return distances_with(*reference_tree_of(reference_V, reference_F), points_in);
}

// The functions of a polygon mesh alone take the same three arguments.
template <class Function>
void def_on_polygon_mesh(py::module_& m, const char* name, Function function, const char* doc) {
  m.def(name, function, py::arg("V"), py::arg("start"), py::arg("index"), doc);
}

// The CSC arrays of an n x n scipy.sparse matrix (indptr, indices, data), checked for size.
// (scipy gives int32 or int64 index arrays, depending on the matrix's size and version.)
struct CscArrays {
  std::vector<int> start, row;
  py::array_t<double, py::array::c_style | py::array::forcecast> value;
};

CscArrays csc_arrays(int n, const py::array& indptr, const py::array& indices,
                     const py::array& data) {
  CscArrays csc{int_values_from<std::invalid_argument>(indptr, "sparse Cholesky: indptr"),
                int_values_from<std::invalid_argument>(indices, "sparse Cholesky: indices"),
                data};
  if (n <= 0 || csc.start.size() != static_cast<size_t>(n) + 1)
    throw std::invalid_argument("sparse Cholesky: indptr must have n + 1 entries");
  const int entries = csc.start[n];
  if (entries < 0 || csc.value.ndim() != 1 || csc.row.size() < static_cast<size_t>(entries) ||
      csc.value.shape(0) < entries)
    throw std::invalid_argument("sparse Cholesky: indices and data must have indptr[n] entries");
  return csc;
}

std::unique_ptr<SparseCholesky> sparse_cholesky_of(int n, const py::array& indptr,
                                                   const py::array& indices,
                                                   const py::array& data) {
  const CscArrays csc = csc_arrays(n, indptr, indices, data);
  py::gil_scoped_release release;
  // CHOLMOD's METIS ordering draws from the C library's rand(), which METIS seeds at each
  // call: two analyses at once (convert checks the input shell on a worker thread beside
  // the map's factorisation) would interleave the draws, and the orderings, hence the last
  // bits of the results, would differ from a run one after the other. One at a time.
  static std::mutex analysis;
  const std::lock_guard<std::mutex> one_analysis_at_a_time(analysis);
  return std::make_unique<SparseCholesky>(n, csc.start.data(), csc.row.data(), csc.value.data());
}

void refactor_with(SparseCholesky& factor, int n, const py::array& indptr,
                   const py::array& indices, const py::array& data) {
  const CscArrays csc = csc_arrays(n, indptr, indices, data);
  py::gil_scoped_release release;
  factor.refactor(n, csc.start.data(), csc.row.data(), csc.value.data());
}

Eigen::MatrixXd solve_with(const SparseCholesky& factor, const Eigen::MatrixXd& B) {
  py::gil_scoped_release release;
  return factor.solve(B);
}

Eigen::VectorXd solve_vector_with(const SparseCholesky& factor, const Eigen::VectorXd& b) {
  py::gil_scoped_release release;
  return factor.solve(b);
}

}  // namespace

PYBIND11_MODULE(_sspq, m) {
  m.doc() = "SSPQ compiled helper: mesh checks, mesh I/O and the pipeline stages.";
  // What the loader (sspq_workbench._native) checks before the module is used: the Python
  // it was built for, and the pybind11 that wrote its array code (>= 2.12: NumPy 1 and 2).
  py::dict build_info;
  build_info["python"] = std::to_string(PY_MAJOR_VERSION) + "." + std::to_string(PY_MINOR_VERSION);
  build_info["pybind11"] = std::to_string(PYBIND11_VERSION_MAJOR) + "." +
                           std::to_string(PYBIND11_VERSION_MINOR);
  m.attr("build_info") = build_info;
  m.attr("MAX_FACTOR_ENTRIES") = kMaxFactorEntries;
  m.attr("MAX_FACTOR_FLOPS") = kMaxFactorFlops;

  // Translate into the package's exception classes (one set of types for Python and C++).
  const py::module_ errors = py::module_::import("sspq_workbench.errors");
  static py::object invalid_mesh = errors.attr("InvalidMeshError");
  static py::object mesh_io = errors.attr("MeshIOError");
  static py::object cancelled = errors.attr("Cancelled");
  static py::object out_of_memory = errors.attr("ResourceLimitError");
  // The message as text even if it holds bytes that are not UTF-8 (they become U+FFFD).
  static const auto raise = [](const py::object& type, const std::string& message) {
    PyObject* text = PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()),
                                          "replace");
    PyErr_SetObject(type.ptr(), text);
    Py_XDECREF(text);
  };
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidMeshError& e) {
      raise(invalid_mesh, e.what());
    } catch (const MeshIOError& e) {
      raise(mesh_io, e.what());
    } catch (const Cancelled& e) {
      raise(cancelled, e.what());
    } catch (const ResourceLimitError& e) {
      raise(out_of_memory, e.what());
    } catch (const std::bad_alloc&) {
      raise(out_of_memory, "the helper ran out of memory: the input is too large for the "
                           "memory available to this process");
    } catch (const std::length_error& e) {
      raise(out_of_memory, std::string("the input is too large: ") + e.what());
    }
  });
  const auto with_progress = [](const char* doc) {
    return std::string(doc) +
           " progress: None or a callable fraction (0..1, never decreasing) -> bool, called "
           "with the GIL held at most once per progress_interval seconds and with 1 at the "
           "end; a false return (None goes on) raises sspq_workbench.errors.Cancelled, an "
           "exception it raises propagates; either way nothing is returned.";
  };

  m.def("validate_mesh", &validate, py::arg("V"), py::arg("F"),
        "Checks a triangle mesh; returns its edge adjacency ('face_across', m x 3, -1 on "
        "the boundary) and edge counts. Raises InvalidMeshError naming what is wrong.");
  m.def("curvature", &curvature, py::arg("V"), py::arg("F"), py::arg("method"),
        "Per-face principal curvatures: (k1, k2, d1, d2, support), k1 <= k2, C dr = dn.");
  m.def("isotropic_remesh", &remesh_isotropically, py::arg("V"), py::arg("F"),
        py::arg("target_edge_length"), py::arg("iterations") = 5,
        py::arg("max_faces") = 2000000, py::arg("max_peak_faces") = 500000,
        py::arg("progress") = py::none(),
        py::arg("progress_interval") = kProgressInterval,
        with_progress(
            "CGAL's isotropic remeshing to the target edge length (unit of V): (V, F, "
            "origin_face: per new face the input face nearest its centroid). Interior "
            "vertices on the input surface, boundary split to the target and then kept on "
            "the input's boundary polyline. Raises InvalidMeshError for a bad mesh or "
            "parameter, ResourceLimitError when the estimated size "
            "(isotropic_remesh_size: faces, or peak_faces against max_peak_faces) or the "
            "mesh after an iteration exceeds max_faces faces; progress is told after each "
            "iteration.")
            .c_str());
  m.def("isotropic_remesh_size", &remesh_size, py::arg("V"), py::arg("F"),
        py::arg("target_edge_length"),
        "The estimated size of isotropic_remesh (faces, as floats): {'faces': at the end "
        "(area over an equilateral triangle of the target, plus the kept boundary "
        "vertices), 'peak_faces': after the long edges are split to 4/3 of the target}.");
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
        py::arg("progress") = py::none(), py::arg("progress_interval") = kProgressInterval,
        with_progress(
            "Smoothed principal cross field: dict with c1, c2 (m x 3), alignment_weight, "
            "matching (m x 3), the raw and smoothed singularities (vertices, quarter_turns, "
            "on_boundary), euler_characteristic (V - E + F over the vertices in use), "
            "solved_singularity_count (before the pair moves), cancelled_pairs and the "
            "smoothness energies raw_energy, smoothed_energy. cancel_distance is a fraction "
            "of the bounding-box diagonal.")
            .c_str());
  m.def("conjugate_directions", &conjugate_field_directions, py::arg("k1"), py::arg("k2"),
        py::arg("d1"), py::arg("d2"), py::arg("c1"), py::arg("c2"), py::arg("eps"),
        py::arg("stretch"),
        "Free faces and field directions: (u, v, free); with stretch, u, v = S c1, S c2 "
        "(normalised) on free faces, else c1, c2.");
  m.def("extract_quads", &extract_quad_mesh, py::arg("V"), py::arg("F"), py::arg("across"),
        py::arg("twin"), py::arg("matching"), py::arg("uv"), py::arg("boundary_corner_deg"),
        "The polygon mesh of the integer iso-lines of a seamless integer-grid map and the "
        "boundary. across, twin, matching (m, 3): adjacency, the edge's index in the face "
        "across, transition R^p x + T into that face's chart; uv (m, 3, 2): (s, t) per "
        "corner in panels. Boundary vertices turning less than boundary_corner_deg are "
        "dropped from the faces. Returns a dict: V (k, 3), faces as start (faces + 1) and "
        "index (CSR, counter-clockwise), per vertex face (k,) and barycentric (k, 3) on the "
        "input triangles and on_boundary (k,) bool, dropped_faces (fold-overs).");
  py::class_<ReferenceSurface>(m, "ReferenceTree",
                               "The closest-point trees (CGAL AABB trees of the triangles and "
                               "of the boundary edges, with the kd-tree that starts their "
                               "searches) of a triangle surface, built once for many queries "
                               "and planarisations. Raises InvalidMeshError for an unusable "
                               "mesh.")
      .def(py::init(&reference_tree_of), py::arg("V"), py::arg("F"),
           "From the triangle surface (V (n, 3), F (m, 3)).")
      .def("distances", &distances_with, py::arg("points"),
           "Distances of points (k, 3) to the surface and to its boundary edges (the surface "
           "itself when it has none): two (k,) arrays.")
      .def_property_readonly("triangle_count", &ReferenceSurface::triangle_count)
      .def_property_readonly("has_boundary", &ReferenceSurface::has_boundary);
  m.def("planarize_polygon_mesh", &planarize, py::arg("V"), py::arg("start"), py::arg("index"),
        py::arg("reference"), py::arg("tolerance"), py::arg("max_iterations"),
        py::arg("planarity_weight"), py::arg("closeness_weight"), py::arg("boundary_weight"),
        py::arg("fairness_weight"), py::arg("position_weight"), py::arg("history"),
        py::arg("distance_slack") = 0.0, py::arg("boundary_slack") = 0.0,
        py::arg("progress") = py::none(), py::arg("progress_interval") = kProgressInterval,
        with_progress(
            "Planarises a polygon mesh (V, face offsets, corner indices) near the triangle "
            "surface of `reference` (a ReferenceTree; closeness pulls only beyond "
            "distance_slack from it, the boundary beyond boundary_slack): dict with V and, per "
            "iteration (0: the input), max_deviation, mean_distance, max_distance (length unit "
            "of V) and planarity_weight; stop_reason ('tolerance', 'stalled': no progress at "
            "the largest planarity weight, 'folding': the next step would have folded a face, "
            "'iteration limit'); held_boundary (n,) bool: the vertices kept on the "
            "reference's boundary; folding_faces: the faces that step would have folded "
            "(empty unless 'folding').")
            .c_str());
  def_on_polygon_mesh(m, "polygon_planes", &planes_of_polygons,
                      "Best-fit plane of every face: (centroid (m, 3), unit normal (m, 3), "
                      "deviation (m,): largest corner distance from the plane).");
  def_on_polygon_mesh(m, "quad_mesh_measures", &measures_of_quad_mesh,
                      "gamma (Eq. 9, over the quads), phi (Eq. 8, radians, over interior "
                      "valence-4 vertices) and the counts quad_count, regular_vertex_count.");
  def_on_polygon_mesh(m, "polygon_vertex_rings", &vertex_rings,
                      "Neighbours of each vertex in order around it, CSR (start (n + 1), "
                      "neighbour), and on_boundary (n,) bool.");
  m.def("reference_distances", &reference_distances, py::arg("points"), py::arg("reference_V"),
        py::arg("reference_F"),
        "Distances of points (k, 3) to the triangle surface (reference_V, reference_F) and "
        "to its boundary edges (the surface itself when it has none): two (k,) arrays; "
        "ReferenceTree(reference_V, reference_F).distances(points).");
  py::class_<SparseCholesky>(m, "SparseCholesky",
                             "CHOLMOD factorisation of a sparse symmetric positive definite "
                             "matrix, for many solves. Raises RuntimeError when the matrix "
                             "is not positive definite, ValueError for malformed arrays, "
                             "ResourceLimitError when CHOLMOD predicts a factor beyond "
                             "2.5e8 entries or 1e11 operations.")
      .def(py::init(&sparse_cholesky_of), py::arg("n"), py::arg("indptr"), py::arg("indices"),
           py::arg("data"),
           "From the CSC arrays of an n x n matrix (scipy.sparse.csc_matrix's indptr, "
           "indices, data); only the lower triangle is read.")
      .def("refactor", &refactor_with, py::arg("n"), py::arg("indptr"), py::arg("indices"),
           py::arg("data"),
           "Factor again for new values on the same pattern (the same indptr and indices), "
           "reusing the ordering and symbolic analysis; ValueError for another pattern.")
      .def_property_readonly("size", &SparseCholesky::size)
      .def_property_readonly("factor_entries", &SparseCholesky::factor_entries,
                             "CHOLMOD's predicted entries of L for its ordering")
      .def_property_readonly("factor_flops", &SparseCholesky::factor_flops,
                             "CHOLMOD's predicted floating-point operations of a factorisation")
      .def("solve", &solve_vector_with, py::arg("b"), "x with A x = b, b of shape (n,).")
      .def("solve", &solve_with, py::arg("B"), "X with A X = B, B of shape (n, k).");
}
