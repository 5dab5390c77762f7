// Velocity Verlet for translation, DLM splitting for clump rotation, placement of the spheres.
#include "silo/dem/rigid_body_rotation.hpp"
#include "silo/dem/simulation.hpp"

#include <algorithm>
#include <cmath>

namespace silo::dem {

void Simulation::kick(double half_dt) {
  const auto n = static_cast<std::int64_t>(num_bodies());
#pragma omp parallel for schedule(dynamic, 256) if (n > parallel_threshold)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto b = static_cast<std::size_t>(i);
    velocity_[b] += (half_dt * inverse_mass_[b]) * force_[b];
    angular_momentum_[b] += half_dt * torque_[b];
    if (body_num_spheres_[b] == 1) {
      // A sphere's inertia is isotropic: omega = L / I in any frame.
      angular_velocity_[b] = inverse_inertia_[b].x() * angular_momentum_[b];
    } else {
      const Quat& q = orientation_[b];
      angular_velocity_[b] = q * inverse_inertia_[b].cwiseProduct(q.conjugate() * angular_momentum_[b]);
    }
  }
}

void Simulation::drift(double dt) {
  const auto n = static_cast<std::int64_t>(num_bodies());
  double max_displacement_sq = 0.0;
#pragma omp parallel for schedule(dynamic, 256) reduction(max \
                                                          : max_displacement_sq) if (n > parallel_threshold)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto b = static_cast<std::size_t>(i);
    position_[b] += dt * velocity_[b];
    if (body_num_spheres_[b] > 1) {
      Vec3 l_body = orientation_[b].conjugate() * angular_momentum_[b];
      free_rotation_dlm(orientation_[b], l_body, inverse_inertia_[b], dt);
      angular_velocity_[b] = orientation_[b] * inverse_inertia_[b].cwiseProduct(l_body);
    }
    const std::uint32_t first = body_first_sphere_[b];
    const std::uint32_t end = first + body_num_spheres_[b];
    for (std::uint32_t s = first; s < end; ++s) {
      if (sphere_offset_[s].isZero(0.0)) {
        // A sphere at its body's centre (every single-sphere bean): no lever arm to rotate; the
        // rotation would give the same numbers, adding zeros, at the cost of a quaternion product.
        sphere_position_[s] = position_[b];
        sphere_velocity_[s] = velocity_[b];
      } else {
        const Vec3 arm = orientation_[b] * sphere_offset_[s];
        sphere_position_[s] = position_[b] + arm;
        sphere_velocity_[s] = velocity_[b] + angular_velocity_[b].cross(arm);
      }
      max_displacement_sq =
          std::max(max_displacement_sq, (sphere_position_[s] - sphere_position_at_build_[s]).squaredNorm());
    }
  }

  double wall_step = 0.0;
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    TriangleMeshWall& w = walls_[iw];
    // A mesh switched on since the lists were built has no candidates yet (one switched off
    // keeps its candidates until the next rebuild; the force loop skips them).
    if (w.enabled() && iw < wall_enabled_at_build_.size() && !wall_enabled_at_build_[iw])
      lists_valid_ = false;
    if (w.velocity().squaredNorm() > 0.0) {
      w.translate(dt * w.velocity());
      wall_step = std::max(wall_step, dt * w.velocity().norm());
    }
  }
  for (auto& p : planes_) {
    p.point_m += dt * p.velocity;
    wall_step = std::max(wall_step, dt * p.velocity.norm());
  }
  wall_displacement_since_build_ += wall_step;

  // Verlet criterion: two spheres approach by at most twice the largest displacement, a sphere
  // and a wall by the sum of the two.
  const double max_displacement = std::sqrt(max_displacement_sq);
  if (2.0 * max_displacement > skin_ || max_displacement + wall_displacement_since_build_ > skin_) {
    lists_valid_ = false;
  }
}

}  // namespace silo::dem
