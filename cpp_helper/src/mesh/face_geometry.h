// face_geometry: per-face quantities shared by the curvature estimators.
//
// Input:  V (n x 3), F (m x 3), a mesh that passed validate_mesh.
// Output (all per face, m rows): unit normal n (right-handed with the corner order),
//         circumcenter, centroid, area, and an orthonormal frame (e1, e2) of the face plane
//         with e1 along the first edge and e2 = n x e1.
#pragma once
#include "triangle_mesh.h"

namespace sspq {

struct FaceGeometry {
  Vectors3 normal, circumcenter, centroid, e1, e2;
  Scalars area;
};

FaceGeometry face_geometry(const Vertices& V, const Faces& F);

}  // namespace sspq
