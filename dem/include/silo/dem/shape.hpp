// Body shapes: a single sphere or a rigid clump of (possibly overlapping) spheres.
#pragma once

#include "silo/dem/types.hpp"

#include <string>
#include <vector>

namespace silo::dem {

struct ClumpSphere {
  Vec3 centre_m;  ///< in the frame the clump was described in
  double radius_m;
};

/// Mass properties of a homogeneous solid: the union of the spheres (overlaps counted once).
struct MassProperties {
  double volume_m3 = 0.0;
  double mass_kg = 0.0;
  Vec3 centre_of_mass_m = Vec3::Zero();
  Mat3 inertia_kg_m2 = Mat3::Zero();  ///< about the centre of mass, in the description frame
};

/// Volume, centre of mass and inertia tensor of the union of spheres at uniform density.
///
/// Overlapping spheres must not simply be summed (that counts the lenses twice). The union is
/// integrated exactly along z for every column of a (resolution x resolution) grid over x-y: in a
/// column the union of the spheres' chords is a union of intervals whose moments in z are closed
/// forms, and the x-y integration is a midpoint rule with the exact cell-moment correction
/// (h^2 / 12) for the second moments. The error falls as 1 / resolution^1.5 (columns that cut a
/// sphere's rim); resolution 400 gives about 1e-5 relative for a three-sphere bean.
/// A clump whose spheres do not overlap is handled exactly by the closed forms instead.
MassProperties union_mass_properties(const std::vector<ClumpSphere>& spheres, double density_kg_m3,
                                     int resolution = 400);

/// A body shape ready for the simulation: spheres in the principal-axis frame of the body
/// (origin at the centre of mass), mass and principal moments of inertia.
struct BodyShape {
  std::string name;
  int material = 0;
  std::vector<ClumpSphere> spheres;  ///< centres relative to the centre of mass, principal frame
  double mass_kg = 0.0;
  double volume_m3 = 0.0;
  Vec3 principal_inertia_kg_m2 = Vec3::Zero();
  /// Rotation taking principal-frame coordinates to the frame the clump was described in.
  Quat principal_to_description = Quat::Identity();
  Vec3 centre_of_mass_in_description_m = Vec3::Zero();
  double bounding_radius_m = 0.0;  ///< largest |centre| + radius: the body fits in this sphere

  bool is_single_sphere() const { return spheres.size() == 1; }
};

/// A single sphere of the given diameter.
BodyShape make_sphere_shape(double diameter_m, double density_kg_m3, int material,
                            const std::string& name = "sphere");

/// A rigid clump: mass properties from `union_mass_properties`, then moved to the principal frame.
BodyShape make_clump_shape(const std::vector<ClumpSphere>& spheres, double density_kg_m3, int material,
                           const std::string& name = "clump");

/// The three-sphere bean (the reference study's model for 60 % moisture): three equal spheres on
/// the long axis, of diameter sqrt(W T) (the bean's mean cross-section), the end spheres touching
/// the bean's length L: centres at 0 and +-(L - sqrt(W T)) / 2. Requires L >= sqrt(W T).
BodyShape make_three_sphere_bean(double length_m, double width_m, double thickness_m, double density_kg_m3,
                                 int material);

/// The size factors of a size distribution's `classes` equally likely classes: 1 + s z_k / z_rms,
/// z_k the standard normal quantiles at (k + 1/2) / classes and z_rms their root mean square, so
/// that the classes' mean factor is exactly 1 and their standard deviation exactly s (the relative
/// sd of the bean size). Requires 0 <= s <= 0.3 (the smallest class stays above half the mean) and
/// an odd number of classes >= 1; s = 0 gives `classes` factors of 1.
std::vector<double> size_class_factors(double relative_sd, int classes = 5);

}  // namespace silo::dem
