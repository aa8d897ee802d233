#include "vertex_index.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cross_field.h"

namespace sspq {

int vertex_index(const Vertices& V, const Faces& F, const EdgeTopology& topology,
                 const FaceGeometry& geometry, const FaceTransport& transport,
                 const VertexFaces& vertex_faces, const Scalars& angle, int v, bool& on_boundary) {
  const int* faces = vertex_faces.index.data() + vertex_faces.start[v];
  const int valence = vertex_faces.start[v + 1] - vertex_faces.start[v];
  auto corner_of = [&](int g) { return F(g, 0) == v ? 0 : (F(g, 1) == v ? 1 : 2); };
  // The faces already walked; valences are small, so a linear search is fastest.
  thread_local std::vector<int> walked;
  walked.clear();
  auto was_walked = [&](int g) { return std::find(walked.begin(), walked.end(), g) != walked.end(); };
  const Eigen::Vector3d p = V.row(v);
  double total = 0.0;
  on_boundary = false;
  for (int k = 0; k < valence; ++k) {
    if (was_walked(faces[k])) continue;
    // Counter-clockwise about the normal, the face after f (corner c at v) lies across f's
    // edge (c + 2) % 3, the one before it across edge c. Walk back to the fan's first face.
    int f = faces[k], c = corner_of(f);
    for (int steps = 0; steps < valence; ++steps) {
      const int before = topology.face_across(f, c);
      if (before < 0 || before == faces[k]) break;
      f = before;
      c = corner_of(f);
    }
    const bool open = topology.face_across(f, c) < 0;
    const int first = f, first_corner = c;
    double angle_sum = 0.0, turns = 0.0;
    for (int steps = 0; steps < valence; ++steps) {
      walked.push_back(f);
      const Eigen::Vector3d a = V.row(F(f, (c + 1) % 3)).transpose() - p;
      const Eigen::Vector3d b = V.row(F(f, (c + 2) % 3)).transpose() - p;
      angle_sum += std::atan2(a.cross(b).norm(), a.dot(b));
      const int edge = (c + 2) % 3, next = topology.face_across(f, edge);
      if (next < 0) {
        // f is the fan's last face: the boundary enters v along f's edge (c + 2) % 3 (from
        // b to v) and leaves along the first face's edge first_corner.
        const Eigen::Vector3d out = V.row(F(first, (first_corner + 1) % 3)).transpose() - p;
        const double psi_in = wrap_quarter_turn(angle(f) - angle_in_face(geometry, f, -b));
        const double psi_out =
            wrap_quarter_turn(angle(first) - angle_in_face(geometry, first, out));
        turns += psi_out - psi_in;
        break;
      }
      turns += wrap_quarter_turn(angle(next) - angle(f) -
                                 transport.rotation_from(transport.edge_of(f, edge), f));
      if (next == first) break;
      f = next;
      c = corner_of(f);
    }
    total += (open ? kPi : 2.0 * kPi) - angle_sum + turns;
    on_boundary = on_boundary || open;
  }
  return static_cast<int>(std::lround(total / kQuarterTurn));
}

}  // namespace sspq
