// cross_field_energy: the smoothness energy of a cross field, sum_e w_e |z_b - exp(4 i rho_e) z_a|^2
// with z = exp(4 i theta) per face (the first term of cross_field_smooth's energy, for unit
// crosses): 0 for a parallel field, 4 w_e sin^2(2 delta) per edge whose crosses differ by
// delta after transport.
//
// Input:  face transport, the cross angle per face.
// Output: the energy (dimensionless; a discrete int |grad z|^2 dA).
#pragma once
#include "face_transport.h"
#include "triangle_mesh.h"

namespace sspq {

double cross_field_energy(const FaceTransport& transport, const Scalars& angle);

}  // namespace sspq
