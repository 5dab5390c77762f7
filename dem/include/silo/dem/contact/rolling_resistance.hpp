// Rolling resistance laws. Each acts on the rolling part of the relative rotation (the component
// in the contact's tangent plane; twisting about the normal is left free) and returns the torque
// on particle i; particle j receives the opposite torque, so the pair exerts a pure couple and
// angular momentum is kept.
//
// A mu_r calibrated for one type does not carry over to the other (REFERENCE.md).
#pragma once

#include "silo/dem/contact/contact_state.hpp"

#include <algorithm>
#include <cmath>

namespace silo::dem {

/// No rolling resistance: spheres roll freely.
struct RollingNone {
  static constexpr bool has_history = false;  ///< keeps no ContactHistory::rolling_torque
  static SILO_DEM_FORCE_INLINE Vec3 torque(const ContactKinematics&, double, double, double, ContactHistory&,
                                           double, double) {
    return Vec3::Zero();
  }
};

/// Type A, constant directional torque (EDEM's default; Ai et al. 2011, model A):
///   M_r = -mu_r R* F_n omega_r / |omega_r|.
/// A constant torque would flip sign every step once the rolling has (nearly) stopped; it is
/// therefore capped at the torque that brings the relative rolling rate of the contact to rest in
/// one step, I_r |omega_r| / dt, which makes it act like a stiff damper near rest instead of
/// chattering.
struct RollingConstantTorque {
  static constexpr bool has_history = false;
  static SILO_DEM_FORCE_INLINE Vec3 torque(const ContactKinematics& c, double mu_r, double normal_force_N,
                                           double /*normal_stiffness*/, ContactHistory& /*history*/,
                                           double dt, double /*damping_ratio*/) {
    if (mu_r <= 0.0 || normal_force_N <= 0.0) return Vec3::Zero();
    Vec3 omega_r = c.relative_angular_velocity;
    omega_r -= omega_r.dot(c.normal) * c.normal;
    const double rate = omega_r.norm();
    if (rate == 0.0) return Vec3::Zero();
    const double limit = mu_r * c.effective_radius_m * normal_force_N;
    const double stop_in_one_step = c.rolling_inertia_kg_m2 * rate / dt;
    return -(std::min(limit, stop_in_one_step) / rate) * omega_r;
  }
};

/// Type C, elastic-plastic spring-dashpot (EPSD; Ai et al. 2011, model C; Rocky's recommendation):
///   M_k(t + dt) = M_k(t) - k_r omega_r dt,  |M_k| <= M_m = mu_r R* F_n,
///   k_r = 2.25 k_n mu_r^2 R*^2 (Ai et al. 2011, eq. 10; k_n the normal tangent stiffness),
///   M_d = -eta_r 2 sqrt(I_r k_r) omega_r while the spring is below its limit, 0 once mobilised.
struct RollingEPSD {
  static constexpr bool has_history = true;  ///< the elastic rolling torque carries over
  static SILO_DEM_FORCE_INLINE Vec3 torque(const ContactKinematics& c, double mu_r, double normal_force_N,
                                           double normal_stiffness, ContactHistory& history, double dt,
                                           double damping_ratio) {
    if (mu_r <= 0.0) {
      history.rolling_torque.setZero();
      return Vec3::Zero();
    }
    Vec3 omega_r = c.relative_angular_velocity;
    omega_r -= omega_r.dot(c.normal) * c.normal;
    const double r = c.effective_radius_m;
    const double k_r = 2.25 * normal_stiffness * mu_r * mu_r * r * r;
    rotate_into_tangent_plane(history.rolling_torque, c.normal);
    history.rolling_torque -= k_r * dt * omega_r;
    const double limit = mu_r * r * std::max(normal_force_N, 0.0);
    const double spring = history.rolling_torque.norm();
    if (spring >= limit) {
      if (spring > 0.0) history.rolling_torque *= limit / spring;
      return history.rolling_torque;
    }
    const double c_r = damping_ratio * 2.0 * std::sqrt(c.rolling_inertia_kg_m2 * k_r);
    return history.rolling_torque - c_r * omega_r;
  }
};

}  // namespace silo::dem
