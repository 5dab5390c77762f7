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
