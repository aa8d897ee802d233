// cancel_singularity_pairs: the paper's singularity moves (Sec. 3.3: singularities of
// opposite index attract and cancel) as local re-solves of the smoothed cross field.
//
// Input:  the mesh, its topology, geometry, transport and vertex faces; the cross angle per
//         face and its singularities; cancel_distance (length; 0 does nothing).
// A round takes the singular vertices (cross_field_singularities; interior and boundary
// alike), pairs those of opposite sign closer than cancel_distance (closest pairs first,
// each vertex in one pair at most) and, for each pair, re-solves the faces within
// 0.75 d + 2 h of the pair's midpoint (d their distance, h the mean edge length; connected
// across edges, at most kMaxRegionFaces) for the smoothest field with the field outside
// held fixed and no alignment inside (a Dirichlet problem; Eigen's sparse LDLT). Without
// the alignment that pinned them, the surrounding field either annihilates the pair or
// leaves it; the move is kept when the sum of |index| over the region's vertices drops,
// otherwise undone. Regions of one round are disjoint. Rounds repeat while a move is kept,
// at most 4 times.
// Same-index singularities need no move of their own: the smoothness energy already keeps
// them apart (a -1/2 umbilic of the principal field comes out as two -1/4 a distance apart).
// Progress: per pair tried, each round a quarter.
// Output: the new angle per face, its singularities and the number of pairs cancelled.
// Throws Cancelled when progress asks to stop.
#pragma once
#include "cross_field_singularities.h"
#include "edge_topology.h"
#include "face_geometry.h"
#include "face_transport.h"
#include "progress_callback.h"
#include "triangle_mesh.h"
#include "vertex_faces.h"

namespace sspq {

struct CancelledField {
  Scalars angle;
  CrossFieldSingularities singularities;
  int cancelled_pairs = 0;
};

CancelledField cancel_singularity_pairs(const Vertices& V, const Faces& F,
                                        const EdgeTopology& topology,
                                        const FaceGeometry& geometry,
                                        const FaceTransport& transport,
                                        const VertexFaces& vertex_faces, const Scalars& angle,
                                        const CrossFieldSingularities& singularities,
                                        double cancel_distance,
                                        const Progress& progress = {});

}  // namespace sspq
