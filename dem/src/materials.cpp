#include "silo/dem/materials.hpp"

#include <cmath>
#include <stdexcept>

namespace silo::dem {

double damping_beta(double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0)) {
    throw std::invalid_argument("restitution must lie in (0, 1]");
  }
  if (restitution == 1.0) return 0.0;
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + pi * pi);
}

double rupture_distance_m(const InteractionProperties& interaction) {
  if (!(interaction.liquid_bridge_volume_m3 > 0.0)) return 0.0;
  return (1.0 + 0.5 * interaction.contact_angle_rad) * std::cbrt(interaction.liquid_bridge_volume_m3);
}

PairCoefficients make_pair_coefficients(const MaterialProperties& a, const MaterialProperties& b,
                                        const InteractionProperties& interaction) {
  PairCoefficients c;
  c.effective_youngs_Pa = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                                 (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
  c.effective_shear_Pa =
      1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus_Pa() + (2.0 - b.poisson_ratio) / b.shear_modulus_Pa());
  c.beta = damping_beta(interaction.restitution);
  c.friction = interaction.friction;
  c.rolling_friction = interaction.rolling_friction;
  if (!(interaction.liquid_bridge_volume_m3 >= 0.0) || !std::isfinite(interaction.liquid_bridge_volume_m3))
    throw std::invalid_argument("the liquid bridge volume must be finite and not negative");
  if (!(interaction.surface_tension_N_m >= 0.0) || !std::isfinite(interaction.surface_tension_N_m))
    throw std::invalid_argument("the surface tension must be finite and not negative");
  if (!(interaction.contact_angle_rad >= 0.0 && interaction.contact_angle_rad < 0.5 * pi))
    throw std::invalid_argument(
        "the contact angle must lie in [0, pi/2): a liquid that does not wet pulls nothing");
  if (interaction.liquid_bridge_volume_m3 > 0.0) {
    c.bridge_volume_m3 = interaction.liquid_bridge_volume_m3;
    c.capillary_tension_N_m =
        2.0 * pi * interaction.surface_tension_N_m * std::cos(interaction.contact_angle_rad);
    c.rupture_distance_m = rupture_distance_m(interaction);
  }
  return c;
}

void PairTable::resize(int materials) {
  n_ = materials;
  table_.assign(static_cast<std::size_t>(n_ * n_), PairCoefficients{});
  set_.assign(static_cast<std::size_t>(n_ * n_), 0);
}

void PairTable::set(int a, int b, const PairCoefficients& c) {
  table_[a * n_ + b] = c;
  table_[b * n_ + a] = c;
  set_[a * n_ + b] = set_[b * n_ + a] = 1;
}

}  // namespace silo::dem
