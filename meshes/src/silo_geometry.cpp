#include "silo/geometry/silo_geometry.hpp"

#include "silo/dem/types.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace silo::geometry {

namespace {

constexpr double deg_to_rad = silo::dem::pi / 180.0;
constexpr double rad_to_deg = 180.0 / silo::dem::pi;

[[noreturn]] void reject(const std::string& field, double value, const std::string& unit,
                         const std::string& requirement) {
  std::ostringstream message;
  message << "silo geometry: " << field << " (" << value << ' ' << unit << ") " << requirement;
  throw std::invalid_argument(message.str());
}

void require_positive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(field, value, "m", "must be positive and finite");
}

/// Clamps z into the z range of a region of the wall.
double clamp_to_region(const SiloGeometry& g, WallRegion region, double z_m) {
  return region == WallRegion::hopper ? std::clamp(z_m, 0.0, g.transition_z_m())
                                      : std::clamp(z_m, g.transition_z_m(), g.top_z_m());
}

/// Angle of (x, y) from +x towards +y in degrees, in [0, 360); 0 on the axis.
double polar_angle_deg(double x, double y) {
  if (x == 0.0 && y == 0.0) return 0.0;
  double theta = std::atan2(y, x) * rad_to_deg;  // (-180, 180]
  if (theta < 0.0) theta += 360.0;
  if (theta >= 360.0) theta = 0.0;  // -tiny + 360 rounds to 360
  return theta;
}

/// Signed angular difference a - b wrapped into [-180, 180) degrees.
double angle_difference_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d < -180.0) d += 360.0;
  if (d >= 180.0) d -= 360.0;
  return d;
}

}  // namespace

double angle_to_horizontal_from_half_angle_deg(double half_angle_from_vertical_deg) {
  return 90.0 - half_angle_from_vertical_deg;
}

double SiloGeometry::hopper_angle_to_horizontal_rad() const {
  return hopper_angle_to_horizontal_deg * deg_to_rad;
}

double SiloGeometry::hopper_half_angle_from_vertical_deg() const {
  return 90.0 - hopper_angle_to_horizontal_deg;
}

double SiloGeometry::hopper_half_angle_from_vertical_rad() const {
  return hopper_half_angle_from_vertical_deg() * deg_to_rad;
}

double SiloGeometry::hopper_height_m() const {
  return (barrel_radius_m() - orifice_radius_m()) * std::tan(hopper_angle_to_horizontal_rad());
}

double SiloGeometry::hopper_slant_length_m() const {
  return (barrel_radius_m() - orifice_radius_m()) / std::cos(hopper_angle_to_horizontal_rad());
}

double SiloGeometry::inner_radius_at(double z_m) const {
  if (z_m >= transition_z_m()) return barrel_radius_m();
  if (z_m <= 0.0) return orifice_radius_m();
  // On the cone the radius grows by dr = dz / tan(alpha); written as a linear interpolation so that
  // r(z_t) = R exactly.
  const double fraction = z_m / transition_z_m();
  return orifice_radius_m() + fraction * (barrel_radius_m() - orifice_radius_m());
}

double SiloGeometry::inner_volume_below(double z_m) const {
  const double z = std::clamp(z_m, 0.0, top_z_m());
  const double r_o = orifice_radius_m();
  const double z_hopper = std::min(z, transition_z_m());
  const double r = inner_radius_at(z_hopper);
  // Frustum of a cone: V = pi h / 3 (r1^2 + r1 r2 + r2^2).
  const double hopper_volume = silo::dem::pi * z_hopper / 3.0 * (r_o * r_o + r_o * r + r * r);
  const double R = barrel_radius_m();
  const double barrel_volume = silo::dem::pi * R * R * std::max(0.0, z - transition_z_m());
  return hopper_volume + barrel_volume;
}

void validate(const SiloGeometry& g) {
  require_positive("barrel_inner_diameter_m", g.barrel_inner_diameter_m);
  require_positive("barrel_height_m", g.barrel_height_m);
  require_positive("orifice_diameter_m", g.orifice_diameter_m);
  const double alpha = g.hopper_angle_to_horizontal_deg;
  if (!(std::isfinite(alpha) && alpha > 0.0 && alpha < 90.0)) {
    reject("hopper_angle_to_horizontal_deg", alpha, "deg", "must lie strictly between 0 and 90 deg");
  }
  if (!(g.orifice_diameter_m < g.barrel_inner_diameter_m)) {
    std::ostringstream requirement;
    requirement << "must be smaller than barrel_inner_diameter_m (" << g.barrel_inner_diameter_m << " m)";
    reject("orifice_diameter_m", g.orifice_diameter_m, "m", requirement.str());
  }
  const double R = g.barrel_radius_m();
  for (const auto& [field, thickness] :
       {std::pair<const char*, double>{"barrel_wall_thickness_m", g.barrel_wall_thickness_m},
        std::pair<const char*, double>{"hopper_wall_thickness_m", g.hopper_wall_thickness_m}}) {
    require_positive(field, thickness);
    if (!(thickness < R)) {
      std::ostringstream requirement;
      requirement << "must be smaller than the barrel radius (" << R << " m)";
      reject(field, thickness, "m", requirement.str());
    }
  }
}

WallLocation locate_on_wall(const SiloGeometry& g, const Eigen::Vector3d& point) {
  // A surface of revolution's nearest point to P lies in the meridional half-plane through P, so the
  // search reduces to the nearest point of the wall's meridian: the hopper segment from (r_o, 0) to
  // (R, z_t) and the barrel segment from (R, z_t) to (R, top), in (r, z) coordinates.
  const double r = std::hypot(point.x(), point.y());
  const double z = point.z();
  const double alpha = g.hopper_angle_to_horizontal_rad();
  const double cos_a = std::cos(alpha);
  const double sin_a = std::sin(alpha);
  const double r_o = g.orifice_radius_m();
  const double R = g.barrel_radius_m();

  // Hopper: project onto the unit meridian direction (cos alpha, sin alpha) from the orifice ring.
  const double s = std::clamp((r - r_o) * cos_a + z * sin_a, 0.0, g.hopper_slant_length_m());
  const double z_hopper = std::min(s * sin_a, g.transition_z_m());
  const double distance_hopper = std::hypot(r - g.inner_radius_at(z_hopper), z - z_hopper);

  // Barrel: the vertical segment r = R.
  const double z_barrel = std::clamp(z, g.transition_z_m(), g.top_z_m());
  const double distance_barrel = std::hypot(r - R, z - z_barrel);

  const double theta = polar_angle_deg(point.x(), point.y());
  if (distance_barrel <= distance_hopper) return {WallRegion::barrel, z_barrel, theta};
  return {WallRegion::hopper, z_hopper, theta};
}

Eigen::Vector3d wall_point(const SiloGeometry& g, const WallLocation& location) {
  const double z = clamp_to_region(g, location.region, location.z_m);
  const double r = location.region == WallRegion::barrel ? g.barrel_radius_m() : g.inner_radius_at(z);
  const double theta = location.theta_deg * deg_to_rad;
  return {r * std::cos(theta), r * std::sin(theta), z};
}

Eigen::Vector3d inward_normal(const SiloGeometry& g, const WallLocation& location) {
  const double theta = location.theta_deg * deg_to_rad;
  const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0.0);
  if (location.region == WallRegion::barrel) return -radial;
  // The cone's meridian rises along (cos alpha) e_r + (sin alpha) e_z; its normal towards the axis is
  // that direction turned by +90 deg in the (r, z) plane: -(sin alpha) e_r + (cos alpha) e_z.
  const double alpha = g.hopper_angle_to_horizontal_rad();
  return -std::sin(alpha) * radial + std::cos(alpha) * Eigen::Vector3d::UnitZ();
}

double meridional_position_m(const SiloGeometry& g, WallRegion region, double z_m) {
  const double z = clamp_to_region(g, region, z_m);
  if (region == WallRegion::hopper) return z / std::sin(g.hopper_angle_to_horizontal_rad());
  return g.hopper_slant_length_m() + (z - g.transition_z_m());
}

std::vector<WallSensor> default_sensors(const SiloGeometry& g) {
  validate(g);
  const double side = WallSensor{}.side_m;
  if (g.barrel_height_m < side) {
    std::ostringstream requirement;
    requirement << "must be at least one sensor side (" << side << " m) to carry the sensors B-E";
    reject("barrel_height_m", g.barrel_height_m, "m", requirement.str());
  }
  const double z_t = g.transition_z_m();
  // Highest centre at which a barrel patch still ends at or below the open top.
  const double z_highest = g.top_z_m() - 0.5 * side;
  auto barrel_sensor = [&](const char* name, double z_nominal) {
    return WallSensor{name, WallRegion::barrel, std::min(z_nominal, z_highest), 0.0, side};
  };
  return {
      WallSensor{"A", WallRegion::hopper, 0.5 * g.hopper_height_m(), 0.0, side},
      // Centred on the transition ring, half on the barrel and half on the cone: where the study puts
      // it, and where the switch pressure of a mass-flow discharge peaks (just below the kink).
      barrel_sensor("B", z_t),
      barrel_sensor("C", z_t + 0.100),
      barrel_sensor("D", z_t + 0.200),
      barrel_sensor("E", z_t + 0.300),
  };
}

double sensor_centre_position_m(const SiloGeometry& g, const WallSensor& sensor) {
  return meridional_position_m(g, sensor.region, sensor.z_center_m);
}

bool sensor_contains(const SiloGeometry& g, const WallSensor& sensor, const Eigen::Vector3d& point) {
  // Tolerance so that a point computed exactly on a patch edge is not lost to rounding.
  constexpr double edge_tolerance_m = 1e-12;
  const double half_side = 0.5 * sensor.side_m;
  const WallLocation location = locate_on_wall(g, point);

  const double s_point = meridional_position_m(g, location.region, location.z_m);
  const double s_center = sensor_centre_position_m(g, sensor);
  if (std::abs(s_point - s_center) > half_side + edge_tolerance_m) return false;

  const double r_point = g.inner_radius_at(location.z_m);
  const double arc =
      r_point * std::abs(angle_difference_deg(location.theta_deg, sensor.theta_deg)) * deg_to_rad;
  return arc <= half_side + edge_tolerance_m;
}

}  // namespace silo::geometry
