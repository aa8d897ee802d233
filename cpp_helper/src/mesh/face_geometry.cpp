#include "face_geometry.h"

#include <Eigen/Geometry>

namespace sspq {

FaceGeometry face_geometry(const Vertices& V, const Faces& F) {
  const Eigen::Index m = F.rows();
  FaceGeometry g;
  g.normal.resize(m, 3);
  g.circumcenter.resize(m, 3);
  g.centroid.resize(m, 3);
  g.e1.resize(m, 3);
  g.e2.resize(m, 3);
  g.area.resize(m);
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d ab = b - a, ac = c - a, cross = ab.cross(ac);
    const double cross2 = cross.squaredNorm();
    const Eigen::Vector3d n = cross / std::sqrt(cross2);
    g.normal.row(f) = n;
    g.area(f) = 0.5 * std::sqrt(cross2);
    g.centroid.row(f) = (a + b + c) / 3.0;
    // Circumcenter relative to a: (|ac|^2 (ab x ac) x ab + |ab|^2 ac x (ab x ac)) / 2|ab x ac|^2.
    g.circumcenter.row(f) =
        a + (ac.squaredNorm() * cross.cross(ab) + ab.squaredNorm() * ac.cross(cross)) /
                (2.0 * cross2);
    const Eigen::Vector3d e1 = ab.normalized();
    g.e1.row(f) = e1;
    g.e2.row(f) = n.cross(e1);
  }
  return g;
}

}  // namespace sspq
