#include "face_transport.h"

#include "cross_field.h"

namespace sspq {

FaceTransport face_transport(const Vertices& V, const Faces& F, const EdgeTopology& topology,
                             const FaceGeometry& geometry) {
  const Eigen::Index m = F.rows();
  FaceTransport t;
  t.edge_of = Faces::Constant(m, 3, -1);
  t.faces.resize(topology.interior_edge_count, 2);
  t.rotation.resize(topology.interior_edge_count);
  t.weight.resize(topology.interior_edge_count);
  int e = 0;
  for (Eigen::Index a = 0; a < m; ++a)
    for (int i = 0; i < 3; ++i) {
      const int b = topology.face_across(a, i);
      if (b < a) continue;  // boundary, or listed from the other side
      const int from = F(a, i), to = F(a, (i + 1) % 3);
      const Eigen::Vector3d edge = V.row(to) - V.row(from);
      // The shared edge keeps its direction under unfolding, so the frame rotation is the
      // difference of its angles in the two frames.
      t.rotation(e) = wrap_full_turn(angle_in_face(geometry, b, edge) -
                                     angle_in_face(geometry, a, edge));
      t.weight(e) = 1.5 * edge.squaredNorm() / (geometry.area(a) + geometry.area(b));
      t.faces(e, 0) = static_cast<int>(a);
      t.faces(e, 1) = b;
      t.edge_of(a, i) = e;
      for (int j = 0; j < 3; ++j)
        if (F(b, j) == to && F(b, (j + 1) % 3) == from) t.edge_of(b, j) = e;
      ++e;
    }
  return t;
}

}  // namespace sspq
