// Materials of particles and walls, and the contact coefficients of every pair of them.
#pragma once

#include "silo/dem/types.hpp"

#include <string>
#include <vector>

namespace silo::dem {

/// Elastic properties of one material (a bean type or a wall).
struct MaterialProperties {
  std::string name;
  double density_kg_m3 = 1000.0;
  double youngs_modulus_Pa = 1e7;
  double poisson_ratio = 0.3;

  /// Shear modulus G = E / (2 (1 + nu)).
  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

/// What a pair of materials does at a contact: restitution, sliding and rolling friction.
struct InteractionProperties {
  double restitution = 0.5;       ///< coefficient of restitution, in (0, 1]
  double friction = 0.5;          ///< Coulomb sliding coefficient mu
  double rolling_friction = 0.0;  ///< rolling resistance coefficient mu_r (dimensionless)
  /// Capillary cohesion (contact/capillary_bridge.hpp): the liquid volume of one bridge, m3;
  /// 0 is a dry contact.
  double liquid_bridge_volume_m3 = 0.0;
  double surface_tension_N_m = 0.072;  ///< of the bridge liquid (water at 25 C)
  double contact_angle_rad = 0.0;      ///< of the liquid on the beans, in [0, pi/2)
};

/// The pair constants of the Hertz-Mindlin law, precomputed once per pair of materials.
struct PairCoefficients {
  double effective_youngs_Pa = 0.0;  ///< E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)
  double effective_shear_Pa = 0.0;   ///< G* = 1 / ((2 - nu1)/G1 + (2 - nu2)/G2)
  double beta = 0.0;                 ///< ln e / sqrt(ln^2 e + pi^2); zero for e = 1
  double friction = 0.0;
  double rolling_friction = 0.0;
  double bridge_volume_m3 = 0.0;       ///< liquid bridge volume V; 0: no cohesion
  double capillary_tension_N_m = 0.0;  ///< 2 pi gamma cos(theta): the bridge force per Derjaguin radius
  double rupture_distance_m = 0.0;     ///< H_r = (1 + theta / 2) V^(1/3) (Lian et al. 1993)
};

/// beta(e) of the damping term; the form of Tsuji et al. (1992) used by EDEM and LIGGGHTS.
double damping_beta(double restitution);

/// The gap at which a liquid bridge of the interaction ruptures, H_r = (1 + theta / 2) V^(1/3)
/// (Lian et al. 1993); 0 for a dry interaction.
double rupture_distance_m(const InteractionProperties& interaction);

/// E*, G* and beta for one pair of materials (REFERENCE.md, Hertz-Mindlin no-slip).
PairCoefficients make_pair_coefficients(const MaterialProperties& a, const MaterialProperties& b,
                                        const InteractionProperties& interaction);

/// Dense table of PairCoefficients over materials (particles and walls share one index space).
class PairTable {
public:
  void resize(int materials);
  int size() const { return n_; }
  void set(int a, int b, const PairCoefficients& c);
  const PairCoefficients& operator()(int a, int b) const { return table_[a * n_ + b]; }
  bool is_set(int a, int b) const { return set_[a * n_ + b] != 0; }

private:
  int n_ = 0;
  std::vector<PairCoefficients> table_;
  std::vector<char> set_;
};

}  // namespace silo::dem
