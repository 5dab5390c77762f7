// A cone (or frustum) about the z axis as a deal.II manifold for a shell midsurface (dim = 2,
// spacedim = 3).
//
// deal.II 9.4 offers CylindricalManifold and SphericalManifold but no cone for Triangulation<2, 3>.
// The cone r(z) = r_0 + (dr/dz) (z - z_0) is charted by (phi, z): the circumferential angle and the
// height. The chart is linear along the meridian and periodic in phi (2 pi), so a new point made by
// averaging chart coordinates (refinement, MappingQ support points) lies exactly on the cone. The
// axis itself (r = 0) is excluded: the chart is singular there, and a silo hopper ends at its orifice
// ring long before the apex.
#pragma once

#include <deal.II/base/derivative_form.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/manifold.h>

#include <memory>

namespace silo::fem {

class ConicalManifold : public dealii::ChartManifold<2, 3, 2> {
public:
  /// The cone through the ring of radius `radius_at_z0_m` at height `z0_m`, whose radius changes by
  /// `dr_dz` per metre of height (1 / tan(alpha) for a wall inclined at alpha to the horizontal; 0 is
  /// a cylinder). Throws std::invalid_argument for a non-positive radius or a non-finite input.
  ConicalManifold(double radius_at_z0_m, double z0_m, double dr_dz);

  std::unique_ptr<dealii::Manifold<2, 3>> clone() const override;

  /// (phi, z) of a point, phi = atan2(y, x) in (-pi, pi]. The point is not required to lie on the
  /// cone: the chart is the cylindrical projection along the radius.
  dealii::Point<2> pull_back(const dealii::Point<3>& space_point) const override;

  /// (r(z) cos phi, r(z) sin phi, z).
  dealii::Point<3> push_forward(const dealii::Point<2>& chart_point) const override;

  /// Columns d x / d phi and d x / d z.
  dealii::DerivativeForm<1, 2, 3> push_forward_gradient(const dealii::Point<2>& chart_point) const override;

  /// r(z) = r_0 + (dr/dz) (z - z_0): the cone's radius at height z.
  double radius_at(double z_m) const { return radius_at_z0_m_ + dr_dz_ * (z_m - z0_m_); }

private:
  double radius_at_z0_m_;
  double z0_m_;
  double dr_dz_;
};

}  // namespace silo::fem
