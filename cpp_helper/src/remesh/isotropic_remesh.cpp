#include "isotropic_remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "edge_topology.h"
#include "face_geometry.h"
#include "mesh_error.h"
#include "parallel_exceptions.h"
#include "reference_surface.h"
#include "validate_mesh.h"

namespace sspq {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// CGAL splits every edge longer than this many target lengths (remesh.h: 4/3).
constexpr double kSplitRatio = 4.0 / 3.0;

std::string rounded(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x;
  return out.str();
}

IsotropicRemeshSize estimate(const Vertices& V, const Faces& F, const EdgeTopology& topology,
                             double target) {
  IsotropicRemeshSize size;
  double boundary_vertices = 0.0, splits = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int across = topology.face_across(f, c);
      if (across >= 0 && across < f) continue;  // each interior edge once
      const double length = (V.row(F(f, (c + 1) % 3)) - V.row(F(f, c))).norm();
      if (across < 0) {
        const double pieces = std::max(1.0, std::ceil(length / target));
        boundary_vertices += pieces;
        splits += pieces - 1.0;                 // one more face each
      } else {
        splits += 2.0 * std::max(0.0, std::ceil(length / (kSplitRatio * target)) - 1.0);
      }
    }
  const double area = face_geometry(V, F).area.sum();
  size.faces = area / (std::sqrt(3.0) / 4.0 * target * target) + boundary_vertices;
  size.peak_faces = static_cast<double>(F.rows()) + splits;
  return size;
}

}  // namespace

IsotropicRemeshSize isotropic_remesh_size(const Vertices& V, const Faces& F,
                                          double target_edge_length) {
  const EdgeTopology topology = validate_mesh(V, F);
  return estimate(V, F, topology, target_edge_length);
}

IsotropicRemesh isotropic_remesh(const Vertices& V, const Faces& F, double target_edge_length,
                                 int iterations, long long max_faces,
                                 long long max_peak_faces, const Progress& progress) {
  const EdgeTopology topology = validate_mesh(V, F);
  if (!(std::isfinite(target_edge_length) && target_edge_length > 0.0))
    throw InvalidMeshError("isotropic remeshing: the target edge length must be a positive "
                           "number, got " + std::to_string(target_edge_length));
  if (iterations < 1)
    throw InvalidMeshError("isotropic remeshing: at least one iteration is needed");
  const IsotropicRemeshSize size = estimate(V, F, topology, target_edge_length);
  if (!(size.faces <= static_cast<double>(max_faces)))
    throw ResourceLimitError("isotropic remeshing to an edge length of " +
                             rounded(target_edge_length) + " would make about " +
                             rounded(size.faces) + " faces, more than the limit of " +
                             std::to_string(max_faces));
  if (!(size.peak_faces <= static_cast<double>(max_peak_faces)))
    throw ResourceLimitError(
        "isotropic remeshing to an edge length of " + rounded(target_edge_length) +
        " would first split the input's long edges into about " + rounded(size.peak_faces) +
        " faces (needles: edges far longer than the triangles are wide), more than the limit "
        "of " + std::to_string(max_peak_faces));

  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertex(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    vertex[v] = mesh.add_vertex(Kernel::Point_3(V(v, 0), V(v, 1), V(v, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (mesh.add_face(vertex[F(f, 0)], vertex[F(f, 1)], vertex[F(f, 2)]) ==
        Mesh::null_face())
      throw InvalidMeshError("isotropic remeshing: face " + std::to_string(f) +
                             " cannot be added to a halfedge mesh");

  // As CGAL's own example: split the boundary first, then keep it (boundary edges are the
  // default constraints), so the boundary's vertices stay on the input's polyline.
  std::vector<Mesh::Edge_index> border;
  PMP::border_halfedges(faces(mesh), mesh,
                        boost::make_function_output_iterator(
                            [&](Mesh::Halfedge_index h) { border.push_back(mesh.edge(h)); }));
  PMP::split_long_edges(border, target_edge_length, mesh);
  progress.report(0.0);

  // One iteration per call, so that progress is told and the size checked in between; the
  // vertices are projected onto the input surface itself (not onto the last iteration's
  // mesh), as one call of `iterations` iterations does.
  const ReferenceSurface input(V, F);
  const auto onto_input = [&](Mesh::Vertex_index v) {
    const Kernel::Point_3& p = mesh.point(v);
    const Eigen::Vector3d q = input.closest_point(Eigen::Vector3d(p.x(), p.y(), p.z()));
    return Kernel::Point_3(q.x(), q.y(), q.z());
  };
  for (int iteration = 0; iteration < iterations; ++iteration) {
    PMP::isotropic_remeshing(faces(mesh), target_edge_length, mesh,
                             CGAL::parameters::number_of_iterations(1)
                                 .protect_constraints(true)
                                 .projection_functor(onto_input));
    if (static_cast<long long>(mesh.number_of_faces()) > max_faces)
      throw ResourceLimitError("isotropic remeshing to an edge length of " +
                               rounded(target_edge_length) + " made " +
                               std::to_string(mesh.number_of_faces()) +
                               " faces, more than the limit of " + std::to_string(max_faces));
    progress.report(static_cast<double>(iteration + 1) / iterations);
  }
  // Flips and projections can leave a triangle with exactly collinear corners where the
  // surface is flat (three vertices on a straight support line of a flat strip; which
  // triangles, depends on the order and last bits of the input): collapsed here.
  PMP::remove_degenerate_faces(mesh);
  mesh.collect_garbage();

  IsotropicRemesh out;
  out.V.resize(mesh.number_of_vertices(), 3);
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Kernel::Point_3& p = mesh.point(v);
    out.V.row(v.idx()) << p.x(), p.y(), p.z();
  }
  out.F.resize(mesh.number_of_faces(), 3);
  for (Mesh::Face_index f : mesh.faces()) {
    int corner = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      out.F(f.idx(), corner++) = static_cast<int>(v.idx());
  }
  out.origin_face.resize(out.F.rows());
  ParallelExceptions errors;
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < out.F.rows(); ++f)
    errors.run([&] {
      out.origin_face(f) = input.closest_face(
          (out.V.row(out.F(f, 0)) + out.V.row(out.F(f, 1)) + out.V.row(out.F(f, 2))).transpose() /
          3.0);
    });
  errors.rethrow();
  return out;
}

}  // namespace sspq
