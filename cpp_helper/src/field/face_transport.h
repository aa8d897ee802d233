// face_transport: discrete Levi-Civita transport of tangent directions between the faces on
// either side of each interior edge, and the edge weights of a face field's Dirichlet energy.
//
// Input:  F (m x 3) a validated mesh, its edge topology, its face geometry (normals, frames,
//         areas) and V for the edge vectors.
// Output, one entry per interior edge e (ordered by the smaller face, then its local edge):
//   faces(e, 0) = a < faces(e, 1) = b, the two faces;
//   rotation(e) = rho: a tangent direction at angle theta in a's frame (e1, e2) lies at angle
//     theta + rho in b's frame once b is unfolded onto a's plane about the shared edge (its
//     angle to the shared edge is kept); radians, in [-pi, pi);
//   weight(e) = 3 l^2 / (2 (A_a + A_b)): the edge length over the distance between the two
//     centroids measured across it, the finite-volume weight of int |grad z|^2 dA for a
//     field constant per face; dimensionless, so energies do not depend on the mesh's scale.
// And edge_of(f, i): the index e of the edge from F(f, i) to F(f, (i + 1) % 3), -1 on the
// boundary.
#pragma once
#include "edge_topology.h"
#include "face_geometry.h"
#include "triangle_mesh.h"

namespace sspq {

struct FaceTransport {
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> faces;
  Scalars rotation, weight;
  Faces edge_of;

  // Rotation from face `from` to the other face of edge e (rho or -rho).
  double rotation_from(int e, int from) const {
    return faces(e, 0) == from ? rotation(e) : -rotation(e);
  }
};

FaceTransport face_transport(const Vertices& V, const Faces& F, const EdgeTopology& topology,
                             const FaceGeometry& geometry);

}  // namespace sspq
