// Capillary (liquid-bridge) cohesion between wet beans: a pendular bridge of liquid volume V
// pulls two spheres together along their centre line.
//
// The force of Rabinovich et al. (2005, Langmuir 21, eq. 7 without its small second term) for two
// spheres at a surface gap H >= 0, with the Derjaguin radius R = 2 R* = 2 r_i r_j / (r_i + r_j):
//   F(H) = 2 pi R gamma cos(theta) / (1 + H / (2 d_sp)),   d_sp = (H / 2) (-1 + sqrt(1 + 2 V / (pi R H^2)))
// which at contact (H = 0, and through the overlap: the bridge wets the contact zone) is the
// classic 2 pi R gamma cos(theta), and falls as the gap opens. H / (2 d_sp) is evaluated as
// (sqrt(1 + q) + 1) / q with q = 2 V / (pi R H^2), exact algebra that keeps its precision at small H.
// The bridge ruptures at the gap of Lian et al. (1993): H_r = (1 + theta / 2) V^(1/3).
//
// A bridge forms when two beans touch and lasts until the gap exceeds H_r (hysteresis: two beans
// approaching each other feel nothing until they touch). The force adds to the Hertz-Mindlin
// force, so the Coulomb limit of the tangential force reads the elastic normal force, which
// already carries the compression the bridge causes. V = 0 is the dry baseline: no force, no state.
#pragma once

#include "silo/dem/materials.hpp"

#include <cmath>

namespace silo::dem {

/// No cohesion: the dry contact laws alone.
struct CapillaryNone {
  static constexpr bool enabled = false;
};

/// The pendular liquid bridge of the header.
struct CapillaryBridge {
  static constexpr bool enabled = true;

  /// Attractive force magnitude (N) at the surface gap gap_m (<= 0 while touching); zero for a
  /// dry pair. effective_radius_m is R* = r_i r_j / (r_i + r_j). The caller drops the bridge
  /// beyond p.rupture_distance_m.
  static SILO_DEM_FORCE_INLINE double force_N(double gap_m, double effective_radius_m,
                                              const PairCoefficients& p) {
    if (p.bridge_volume_m3 <= 0.0) return 0.0;
    const double derjaguin_radius = 2.0 * effective_radius_m;
    const double at_contact = p.capillary_tension_N_m * derjaguin_radius;  // 2 pi gamma cos(theta) R
    if (gap_m <= 0.0) return at_contact;
    const double q = 2.0 * p.bridge_volume_m3 / (pi * derjaguin_radius * gap_m * gap_m);
    return at_contact / (1.0 + (std::sqrt(1.0 + q) + 1.0) / q);
  }
};

}  // namespace silo::dem
