// The array types every stage takes: V, n x 3 vertex positions (model units, FreeCAD: mm),
// F, m x 3 vertex indices per triangle, counter-clockwise around the face normal.
#pragma once
#include <Eigen/Core>

namespace sspq {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Vectors3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Scalars = Eigen::VectorXd;

}  // namespace sspq
