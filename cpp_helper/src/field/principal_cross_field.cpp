#include "principal_cross_field.h"

#include <Eigen/Geometry>

#include "cancel_singularity_pairs.h"
#include "comb_cross_field.h"
#include "cross_field.h"
#include "cross_field_energy.h"
#include "cross_field_matching.h"
#include "cross_field_smooth.h"
#include "face_geometry.h"
#include "face_transport.h"
#include "principal_alignment_weight.h"
#include "vertex_faces.h"

namespace sspq {

PrincipalCrossField principal_cross_field(const Vertices& V, const Faces& F,
                                          const EdgeTopology& topology, const Scalars& k1,
                                          const Scalars& k2, const Vectors3& d1,
                                          const CrossFieldParameters& parameters,
                                          const Progress& progress) {
  // Where each step ends, as a share of the time on the 200k-face dome (0.66 s).
  constexpr double kGeometry = 0.01, kTransport = 0.05, kPrepared = 0.07, kSmoothed = 0.78,
                   kSolvedSingularities = 0.86, kCancelled = 0.88, kCombed = 0.92;
  progress.report(0.0);
  const Eigen::Index m = F.rows();
  const FaceGeometry geometry = face_geometry(V, F);
  progress.report(kGeometry);
  const FaceTransport transport = face_transport(V, F, topology, geometry);
  progress.report(kTransport);
  Scalars principal(m);
  for (Eigen::Index f = 0; f < m; ++f) principal(f) = angle_in_face(geometry, f, d1.row(f));
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();

  const VertexFaces faces_at = vertex_faces(F, static_cast<int>(V.rows()));

  PrincipalCrossField field;
  field.alignment_weight =
      principal_alignment_weight(k1, k2, diagonal, parameters.alignment, parameters.eps);
  progress.report(kPrepared);
  const Scalars solved = cross_field_smooth(geometry, transport, principal,
                                            field.alignment_weight,
                                            progress.part(kPrepared, kSmoothed));
  const CrossFieldSingularities solved_singularities =
      cross_field_singularities(V, F, topology, geometry, transport, faces_at, solved);
  field.solved_singularity_count = static_cast<int>(solved_singularities.vertex.size());
  progress.report(kSolvedSingularities);
  CancelledField cancelled = cancel_singularity_pairs(
      V, F, topology, geometry, transport, faces_at, solved, solved_singularities,
      parameters.cancel_distance * diagonal, progress.part(kSolvedSingularities, kCancelled));
  field.cancelled_pairs = cancelled.cancelled_pairs;
  field.smoothed = std::move(cancelled.singularities);  // relabelling keeps the indices
  progress.report(kCancelled);
  field.angle = comb_cross_field(topology, transport, cancelled.angle, principal);
  field.matching = cross_field_matching(topology, transport, field.angle);
  field.c1.resize(m, 3);
  field.c2.resize(m, 3);
  for (Eigen::Index f = 0; f < m; ++f) {
    const Eigen::Vector3d c = vector_in_face(geometry, f, field.angle(f));
    const Eigen::Vector3d n = geometry.normal.row(f);
    field.c1.row(f) = c;
    field.c2.row(f) = n.cross(c);
  }
  progress.report(kCombed);
  field.raw = cross_field_singularities(V, F, topology, geometry, transport, faces_at, principal);
  field.raw_energy = cross_field_energy(transport, principal);
  field.smoothed_energy = cross_field_energy(transport, field.angle);
  return field;
}

}  // namespace sspq
