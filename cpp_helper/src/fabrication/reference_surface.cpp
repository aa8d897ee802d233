#include "reference_surface.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

#include "parallel_exceptions.h"
#include "validate_mesh.h"

namespace sspq {

namespace {

// Closest points need no exact predicates: double coordinates throughout.
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangles = std::vector<Kernel::Triangle_3>;
using Segments = std::vector<Kernel::Segment_3>;
using TriangleTree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>>>;
using SegmentTree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_segment_primitive<Kernel, Segments::const_iterator>>>;

Point point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d vector(const Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct ReferenceSurface::Trees {
  Triangles triangles;
  Segments segments;
  TriangleTree triangle_tree;
  SegmentTree segment_tree;
};

ReferenceSurface::ReferenceSurface(const Vertices& V, const Faces& F)
    : trees_(std::make_unique<Trees>()) {
  const EdgeTopology topology = validate_mesh(V, F);
  auto at = [&](int i) { return point(V.row(i).transpose()); };
  trees_->triangles.reserve(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    trees_->triangles.emplace_back(at(F(f, 0)), at(F(f, 1)), at(F(f, 2)));
    for (int c = 0; c < 3; ++c)
      if (topology.face_across(f, c) < 0)
        trees_->segments.emplace_back(at(F(f, c)), at(F(f, (c + 1) % 3)));
  }
  trees_->triangle_tree.insert(trees_->triangles.begin(), trees_->triangles.end());
  trees_->triangle_tree.build();
  trees_->triangle_tree.accelerate_distance_queries();
  if (!trees_->segments.empty()) {
    trees_->segment_tree.insert(trees_->segments.begin(), trees_->segments.end());
    trees_->segment_tree.build();
    trees_->segment_tree.accelerate_distance_queries();
  }
}

ReferenceSurface::~ReferenceSurface() = default;

Eigen::Vector3d ReferenceSurface::closest_point(const Eigen::Vector3d& p) const {
  return vector(trees_->triangle_tree.closest_point(point(p)));
}

Eigen::Vector3d ReferenceSurface::closest_point(const Eigen::Vector3d& p,
                                                const Eigen::Vector3d& hint) const {
  return vector(trees_->triangle_tree.closest_point(point(p), point(hint)));
}

Eigen::Vector3d ReferenceSurface::closest_boundary_point(const Eigen::Vector3d& p) const {
  if (!has_boundary()) return closest_point(p);
  return vector(trees_->segment_tree.closest_point(point(p)));
}

int ReferenceSurface::closest_face(const Eigen::Vector3d& p) const {
  const auto hit = trees_->triangle_tree.closest_point_and_primitive(point(p));
  return static_cast<int>(hit.second - trees_->triangles.cbegin());
}

bool ReferenceSurface::has_boundary() const { return !trees_->segments.empty(); }

Eigen::Index ReferenceSurface::triangle_count() const {
  return static_cast<Eigen::Index>(trees_->triangles.size());
}

namespace {

// |closest(p) - p| for each row p of P, in parallel.
template <class Closest>
Scalars distances(const Vertices& P, const Closest& closest) {
  Scalars distance(P.rows());
  ParallelExceptions errors;
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    errors.run([&] {
      const Eigen::Vector3d p = P.row(i).transpose();
      distance(i) = (closest(p) - p).norm();
    });
  errors.rethrow();
  return distance;
}

}  // namespace

Scalars distances_to_surface(const ReferenceSurface& surface, const Vertices& P) {
  return distances(P, [&](const Eigen::Vector3d& p) { return surface.closest_point(p); });
}

Scalars distances_to_boundary(const ReferenceSurface& surface, const Vertices& P) {
  return distances(P, [&](const Eigen::Vector3d& p) { return surface.closest_boundary_point(p); });
}

}  // namespace sspq
