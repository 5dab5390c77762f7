#include "silo/fem/conical_manifold.hpp"

#include <deal.II/base/numbers.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace silo::fem {

namespace {
dealii::Tensor<1, 2> phi_periodicity() {
  dealii::Tensor<1, 2> period;
  period[0] = 2.0 * dealii::numbers::PI;  // phi wraps; z does not
  return period;
}
}  // namespace

ConicalManifold::ConicalManifold(double radius_at_z0_m, double z0_m, double dr_dz)
    : dealii::ChartManifold<2, 3, 2>(phi_periodicity()),
      radius_at_z0_m_(radius_at_z0_m),
      z0_m_(z0_m),
      dr_dz_(dr_dz) {
  if (!std::isfinite(radius_at_z0_m) || !std::isfinite(z0_m) || !std::isfinite(dr_dz) ||
      !(radius_at_z0_m > 0.0))
    throw std::invalid_argument("ConicalManifold: the radius at z0 must be positive and finite, got " +
                                std::to_string(radius_at_z0_m));
}

std::unique_ptr<dealii::Manifold<2, 3>> ConicalManifold::clone() const {
  return std::make_unique<ConicalManifold>(radius_at_z0_m_, z0_m_, dr_dz_);
}

dealii::Point<2> ConicalManifold::pull_back(const dealii::Point<3>& space_point) const {
  return {std::atan2(space_point[1], space_point[0]), space_point[2]};
}

dealii::Point<3> ConicalManifold::push_forward(const dealii::Point<2>& chart_point) const {
  const double r = radius_at(chart_point[1]);
  return {r * std::cos(chart_point[0]), r * std::sin(chart_point[0]), chart_point[1]};
}

dealii::DerivativeForm<1, 2, 3> ConicalManifold::push_forward_gradient(
    const dealii::Point<2>& chart_point) const {
  const double r = radius_at(chart_point[1]);
  const double c = std::cos(chart_point[0]);
  const double s = std::sin(chart_point[0]);
  dealii::DerivativeForm<1, 2, 3> gradient;
  gradient[0][0] = -r * s;  // d x / d phi
  gradient[1][0] = r * c;
  gradient[2][0] = 0.0;
  gradient[0][1] = dr_dz_ * c;  // d x / d z
  gradient[1][1] = dr_dz_ * s;
  gradient[2][1] = 1.0;
  return gradient;
}

}  // namespace silo::fem
