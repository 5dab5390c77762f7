// What the contact laws read and write at one contact, independent of who the partners are.
#pragma once

#include "silo/dem/types.hpp"

namespace silo::dem {

/// Geometry and kinematics of one contact, seen from particle i (partner j may be a wall).
struct ContactKinematics {
  Vec3 normal;                     ///< unit normal pointing from j to i
  double overlap_m;                ///< delta > 0
  Vec3 relative_velocity;          ///< velocity of i's material point minus j's, at the contact point
  Vec3 relative_angular_velocity;  ///< omega_i - omega_j
  double effective_radius_m;       ///< R* = r_i r_j / (r_i + r_j); r_i against a wall
  double effective_mass_kg;        ///< m* = m_i m_j / (m_i + m_j); m_i against a wall
  double rolling_inertia_kg_m2;    ///< equivalent rolling inertia (Ai et al. 2011, eq. 8)
};

/// History carried by one contact across time steps.
struct ContactHistory {
  Vec3 tangential_displacement = Vec3::Zero();  ///< Mindlin spring elongation xi (m)
  Vec3 rolling_torque = Vec3::Zero();           ///< type C elastic rolling torque (N m)
};

/// What a contact law returns: the force on i (j receives -force) and the torque on i from
/// rolling resistance (j receives its negative). The torque of the tangential force about the
/// sphere centres is added by the caller, which knows the lever arms.
struct ContactResult {
  Vec3 force = Vec3::Zero();
  Vec3 rolling_torque = Vec3::Zero();
  double normal_force_N = 0.0;
};

/// Rotates a history vector into the current tangent plane keeping its length: the contact plane
/// turns as the partners roll and slide (the rotation used by LIGGGHTS' tangential history).
inline void rotate_into_tangent_plane(Vec3& v, const Vec3& normal) {
  const double length_sq = v.squaredNorm();
  if (length_sq == 0.0) return;
  v -= v.dot(normal) * normal;
  const double projected_sq = v.squaredNorm();
  if (projected_sq > 0.0) v *= std::sqrt(length_sq / projected_sq);
}

}  // namespace silo::dem
