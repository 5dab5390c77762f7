// A compliant wall behind a Hertz contact: the wall's local normal compliance C (m/N, its
// deflection under a point load per newton) in series with the Hertz spring.
//
// The sphere's penetration delta of the undeformed wall surface splits into the Hertz overlap
// delta_c and the wall's deflection w = C F_e, with F_e = K delta_c^(3/2), K = 4/3 E* sqrt(R*):
//
//     delta_c + C K delta_c^(3/2) = delta                                                  (1)
//
// The wall is massless, so the Hertz spring compresses at s v_n, s = d delta_c / d delta =
// 1 / (1 + C k_t) with k_t = 3/2 K sqrt(delta_c) its tangent stiffness (two springs in series).
// The contact law then acts on delta_c and s v_n: its damping, Mindlin spring and rolling
// resistance are those of the Hertz contact the wall lets the bean make. C = 0 is the rigid wall,
// delta_c = delta and s = 1 exactly.
//
// The barrel's own C, for the plausible range: a thin shell under a radial point load P deflects
// w = P R sqrt(3 (1 - nu^2)) / (4 E t^2) under the load (Reissner's shallow-shell result; the same
// as a plate of rigidity D = E t^3 / (12 (1 - nu^2)) on the elastic foundation of the hoop
// stiffness k = E t / R^2, w = P / (8 sqrt(D k)): Hertz's floating plate, in Timoshenko & Woinowsky-Krieger's
// chapter on plates on an elastic foundation). It
// holds while the bending length (D / k)^(1/4) is well below R.
#pragma once

#include <algorithm>
#include <cmath>

namespace silo::dem {

struct CompliantWallOverlap {
  double hertz_overlap_m = 0.0;  ///< delta_c of (1)
  double rate_factor = 1.0;      ///< s = d delta_c / d delta
};

/// Solves (1) for delta_c by Newton's method on x = sqrt(delta_c): f(x) = x^2 + a x^3 - delta,
/// a = C K, is increasing and convex for x > 0, and both sqrt(delta) and cbrt(delta / a) lie at or
/// above its root, so Newton from the smaller of them descends monotonically onto it.
inline CompliantWallOverlap hertz_overlap_behind_compliant_wall(double overlap_m, double effective_youngs_Pa,
                                                                double effective_radius_m,
                                                                double compliance_m_per_N) {
  CompliantWallOverlap r;
  r.hertz_overlap_m = overlap_m;
  if (!(compliance_m_per_N > 0.0) || !(overlap_m > 0.0)) return r;
  const double hertz_constant = (4.0 / 3.0) * effective_youngs_Pa * std::sqrt(effective_radius_m);  // K
  const double a = compliance_m_per_N * hertz_constant;
  double x = std::min(std::sqrt(overlap_m), std::cbrt(overlap_m / a));
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double f = x * x + a * x * x * x - overlap_m;
    const double step = f / (2.0 * x + 3.0 * a * x * x);
    x -= step;
    if (!(std::abs(step) > 1e-14 * x)) break;
  }
  r.hertz_overlap_m = x * x;
  r.rate_factor = 1.0 / (1.0 + compliance_m_per_N * 1.5 * hertz_constant * x);
  return r;
}

/// The local point-load compliance of a thin cylindrical (or conical, with R its second principal
/// radius) shell, m/N: R sqrt(3 (1 - nu^2)) / (4 E t^2).
inline double shell_point_load_compliance_m_per_N(double youngs_modulus_Pa, double poisson_ratio,
                                                  double thickness_m, double radius_m) {
  return radius_m * std::sqrt(3.0 * (1.0 - poisson_ratio * poisson_ratio)) /
         (4.0 * youngs_modulus_Pa * thickness_m * thickness_m);
}

}  // namespace silo::dem
