// Hertz-Mindlin no-slip contact with viscous damping from restitution and a Coulomb slider.
//
//   k_n = 4/3 E* sqrt(R* delta),   S_n = 2 E* sqrt(R* delta),   S_t = 8 G* sqrt(R* delta)
//   F_n = k_n delta - 2 sqrt(5/6) beta sqrt(S_n m*) v_n                       (normal)
//   F_t = -S_t xi - 2 sqrt(5/6) beta sqrt(S_t m*) v_t,  |F_t| <= mu max(F_n, 0)  (tangential)
//
// with beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992; the form of EDEM, STAR-CCM+ and
// LIGGGHTS, REFERENCE.md). The normal force is not clipped at zero: with the attractive tail at the
// end of a contact the rebound restitution equals the input e exactly (clipping it raises e.g. an
// input of 0.367 to a measured 0.447), which is what the physics tests check.
#pragma once

#include "silo/dem/contact/contact_state.hpp"
#include "silo/dem/materials.hpp"

#include <cmath>

namespace silo::dem {

struct HertzMindlin {
  /// Normal and tangential force on i; updates the tangential spring xi in `history`.
  /// Also returns the current normal tangent stiffness S_n through `normal_stiffness` (needed by
  /// the type C rolling spring).
  static SILO_DEM_FORCE_INLINE ContactResult force(const ContactKinematics& c, const PairCoefficients& p,
                                                   ContactHistory& history, double dt,
                                                   double& normal_stiffness) {
    constexpr double two_sqrt_five_sixths = 1.8257418583505538;  // 2 sqrt(5/6)
    const double sqrt_r_delta = std::sqrt(c.effective_radius_m * c.overlap_m);
    const double s_n = 2.0 * p.effective_youngs_Pa * sqrt_r_delta;
    const double s_t = 8.0 * p.effective_shear_Pa * sqrt_r_delta;
    const double k_n = (2.0 / 3.0) * s_n;  // 4/3 E* sqrt(R* delta)
    normal_stiffness = s_n;

    const double v_n = c.relative_velocity.dot(c.normal);
    const double gamma_n = -two_sqrt_five_sixths * p.beta * std::sqrt(s_n * c.effective_mass_kg);
    const double f_n = k_n * c.overlap_m - gamma_n * v_n;

    const Vec3 v_t = c.relative_velocity - v_n * c.normal;
    rotate_into_tangent_plane(history.tangential_displacement, c.normal);
    history.tangential_displacement += v_t * dt;
    const double gamma_t = -two_sqrt_five_sixths * p.beta * std::sqrt(s_t * c.effective_mass_kg);
    Vec3 f_t = -s_t * history.tangential_displacement - gamma_t * v_t;

    const double f_t_max = p.friction * std::max(f_n, 0.0);
    const double f_t_sq = f_t.squaredNorm();
    if (f_t_sq > f_t_max * f_t_max) {
      // Sliding: the force sits on the Coulomb cap and the spring holds exactly that force, so
      // that sticking resumes without a jump when the slip reverses.
      f_t *= f_t_max / std::sqrt(f_t_sq);
      history.tangential_displacement = (s_t > 0.0) ? Vec3(-f_t / s_t) : Vec3(Vec3::Zero());
    }

    ContactResult r;
    r.force = f_n * c.normal + f_t;
    r.normal_force_N = f_n;
    return r;
  }
};

}  // namespace silo::dem
