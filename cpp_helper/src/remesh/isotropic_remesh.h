// isotropic_remesh: a triangle mesh remeshed to nearly equilateral triangles of a target
// edge length (CGAL's isotropic remeshing, Botsch & Kobbelt 2004: split, collapse, flip,
// tangential relaxation, projection onto the input), for inputs that are too coarse or too
// badly shaped (slivers, needles) for the direction field and the parameterisation.
//
// Input:  V (n x 3), F (m x 3), checked by validate_mesh (length unit L, FreeCAD: mm);
//         target_edge_length (L, > 0); iterations (>= 1); max_faces, the most faces the
//         mesh may have at the end or after an iteration; max_peak_faces, the most it may
//         have after the first split of the long edges (needles: see below); a Progress,
//         told after each iteration.
// Output: the new (V, F), counter-clockwise like the input, and per new face the input
//         face nearest its centroid (origin_face), to carry per-face data over. Interior
//         vertices are projected onto the input surface; the boundary is first split to the
//         target length and then kept (its edges are neither split nor collapsed again), so
//         every boundary vertex lies on the input's boundary polyline and every input
//         boundary vertex is kept.
// Bounded work: the size is estimated before anything is built (isotropic_remesh_size) and
// a remesh whose faces would exceed max_faces, or whose peak_faces max_peak_faces, is
// refused (on a healthy mesh the first split makes fewer faces than the end; where it makes
// far more, the input's long edges are needles, on which CGAL then spends about 100 times
// longer per face collapsing them again); the iterations run one at a time, each
// followed by a progress report (a cancel stops the remesh there) and a check of the face
// count.
// Throws InvalidMeshError for a bad mesh or parameter, ResourceLimitError for a remesh that
// would exceed a limit, Cancelled when the progress callback asks to stop.
#pragma once
#include "progress_callback.h"
#include "triangle_mesh.h"

namespace sspq {

struct IsotropicRemesh {
  Vertices V;
  Faces F;
  Eigen::VectorXi origin_face;
};

// The expected size of isotropic_remesh(V, F, target_edge_length), in faces (doubles: an
// estimate can exceed every integer type). faces: at the end, the input's area over that of
// an equilateral triangle of the target edge plus one face per boundary vertex (the
// boundary, split to the target, is kept, however short its input edges are). peak_faces:
// after the first split of every edge longer than 4/3 of the target (CGAL's split bound)
// into pieces of at most that length, two more faces per interior split and one per
// boundary split; for needles (long edges, small area) this is far above `faces`.
struct IsotropicRemeshSize {
  double faces = 0.0;
  double peak_faces = 0.0;
};

IsotropicRemeshSize isotropic_remesh_size(const Vertices& V, const Faces& F,
                                          double target_edge_length);

IsotropicRemesh isotropic_remesh(const Vertices& V, const Faces& F, double target_edge_length,
                                 int iterations, long long max_faces,
                                 long long max_peak_faces,
                                 const Progress& progress = Progress());

}  // namespace sspq
