// Cross fields on the faces of a triangle mesh: the representation the field stages share.
//
// A cross is the four unit tangent vectors c, n x c, -c, -n x c of a face. It is stored by
// the angle theta (radians) of c in the face frame (e1, e2) of face_geometry:
// c = cos(theta) e1 + sin(theta) e2. theta and theta + k pi/2 are the same cross; which of
// the four vectors is called c (the labelling) matters only for matchings and combing.
#pragma once
#include <cmath>

#include <Eigen/Core>

#include "face_geometry.h"
#include "triangle_mesh.h"

namespace sspq {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuarterTurn = kPi / 2.0;

// x reduced modulo pi/2 into [-pi/4, pi/4).
inline double wrap_quarter_turn(double x) {
  return x - kQuarterTurn * std::floor(x / kQuarterTurn + 0.5);
}

// x reduced modulo 2 pi into [-pi, pi).
inline double wrap_full_turn(double x) { return x - 2.0 * kPi * std::floor(x / (2.0 * kPi) + 0.5); }

// Angle of the tangent vector t in the frame (e1, e2) of face f.
inline double angle_in_face(const FaceGeometry& g, Eigen::Index f, const Eigen::Vector3d& t) {
  return std::atan2(t.dot(g.e2.row(f).transpose()), t.dot(g.e1.row(f).transpose()));
}

// The unit vector at angle theta in the frame of face f.
inline Eigen::Vector3d vector_in_face(const FaceGeometry& g, Eigen::Index f, double theta) {
  return std::cos(theta) * g.e1.row(f).transpose() + std::sin(theta) * g.e2.row(f).transpose();
}

}  // namespace sspq
