#include "isotropic_remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "face_geometry.h"
#include "mesh_error.h"
#include "reference_surface.h"
#include "validate_mesh.h"

namespace sspq {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

}  // namespace

IsotropicRemesh isotropic_remesh(const Vertices& V, const Faces& F, double target_edge_length,
                              int iterations, long long max_faces) {
  validate_mesh(V, F);
  if (!(std::isfinite(target_edge_length) && target_edge_length > 0.0))
    throw InvalidMeshError("isotropic remeshing: the target edge length must be a positive "
                           "number, got " + std::to_string(target_edge_length));
  if (iterations < 1)
    throw InvalidMeshError("isotropic remeshing: at least one iteration is needed");
  // Equilateral triangles of edge e have area sqrt(3)/4 e^2.
  const double expected = face_geometry(V, F).area.sum() /
                          (std::sqrt(3.0) / 4.0 * target_edge_length * target_edge_length);
  if (expected > static_cast<double>(max_faces))
    throw InvalidMeshError("isotropic remeshing: an edge length of " +
                           std::to_string(target_edge_length) + " would make about " +
                           std::to_string(static_cast<long long>(expected)) +
                           " faces, more than the limit of " + std::to_string(max_faces));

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
  PMP::isotropic_remeshing(faces(mesh), target_edge_length, mesh,
                           CGAL::parameters::number_of_iterations(iterations)
                               .protect_constraints(true));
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
  const ReferenceSurface input(V, F);
  out.origin_face.resize(out.F.rows());
#pragma omp parallel for schedule(static)
  for (Eigen::Index f = 0; f < out.F.rows(); ++f)
    out.origin_face(f) = input.closest_face(
        (out.V.row(out.F(f, 0)) + out.V.row(out.F(f, 1)) + out.V.row(out.F(f, 2))).transpose() /
        3.0);
  return out;
}

}  // namespace sspq
