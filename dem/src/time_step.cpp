#include "silo/dem/time_step.hpp"

#include "silo/dem/types.hpp"

#include <cmath>

namespace silo::dem {

double rayleigh_time_step(double radius_m, double density_kg_m3, double youngs_modulus_Pa,
                          double poisson_ratio) {
  const double shear_modulus = youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio));
  return pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

}  // namespace silo::dem
