// Free rotation of a rigid body by the symplectic splitting of Dullweber, Leimkuhler and McLachlan
// (J. Chem. Phys. 107, 5840, 1997): the free-rotor Hamiltonian H = sum_k L_k^2 / (2 I_k) is split
// into its three principal parts, each of which is an exact rotation about one body axis, composed
// symmetrically  x(h/2) y(h/2) z(h) y(h/2) x(h/2). The map is symplectic and time-reversible: |L|
// is kept to round-off and the energy error stays bounded (no drift) over long runs.
#pragma once

#include "silo/dem/types.hpp"

#include <cmath>

namespace silo::dem {

/// Rotates the body (orientation q: body -> world) and its body-frame angular momentum L_body over
/// a step h of free motion. `inverse_inertia` holds 1 / I_k of the principal moments.
inline void free_rotation_dlm(Quat& q, Vec3& angular_momentum_body, const Vec3& inverse_inertia, double h) {
  auto rotate_about = [&](int axis, double tau) {
    const double angle = angular_momentum_body[axis] * inverse_inertia[axis] * tau;
    if (angle == 0.0) return;
    const double c = std::cos(0.5 * angle);
    const double s = std::sin(0.5 * angle);
    Quat r(c, 0.0, 0.0, 0.0);
    r.vec()[axis] = s;
    q = q * r;  // the body turns by `angle` about its own axis
    // The world-frame L is fixed during free motion, so in the turned body frame it reads R^T L.
    angular_momentum_body = r.conjugate() * angular_momentum_body;
  };
  rotate_about(0, 0.5 * h);
  rotate_about(1, 0.5 * h);
  rotate_about(2, h);
  rotate_about(1, 0.5 * h);
  rotate_about(0, 0.5 * h);
  q.normalize();
}

}  // namespace silo::dem
