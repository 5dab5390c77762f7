// Time-step limits of an explicit DEM integration.
#pragma once

namespace silo::dem {

/// Rayleigh time step dt_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))
/// (REFERENCE.md): the time a Rayleigh surface wave needs to cross a sphere.
double rayleigh_time_step(double radius_m, double density_kg_m3, double youngs_modulus_Pa,
                          double poisson_ratio);

}  // namespace silo::dem
