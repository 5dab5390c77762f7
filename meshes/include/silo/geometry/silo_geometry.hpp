// The one description of the silo's shape: barrel, hopper, orifice, wall identity and wall sensors.
//
// Every module that needs the silo's shape (the DEM walls, the shell FE mesh, the load transfer, the
// sensors) takes it from here, so that "the barrel", "the transition" and "sensor B" mean the same
// point on the wall everywhere.
//
// Coordinate convention (SI units, metres):
//   - z points up; z = 0 is the orifice plane (the bottom edge of the hopper);
//   - the silo axis is x = y = 0;
//   - the circumferential angle theta is measured from +x towards +y, in degrees, in [0, 360).
// The hopper is a cone (a frustum) from the orifice, inner radius r_o at z = 0, up to the barrel,
// inner radius R at z = z_t (the barrel-hopper transition). The barrel is a cylinder from z_t to
// z_t + H; its top is open. All radii are INNER radii: the wall thicknesses lie outside them.
//
// Assumptions (the study does not state them; see meshes/README.md and shared/BRIEF.md):
//   - the barrel inner diameter is 150 mm;
//   - the study's "55 degree angle of transition between the wall and the hopper" is the inclination
//     of the hopper wall to the HORIZONTAL (35 deg half-angle from the vertical), so the hopper height
//     h_h = (R - r_o) tan(55 deg) changes with the orifice;
//   - both walls are 3 mm acrylic.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace silo::geometry {

/// Inclination of a conical hopper wall to the horizontal [deg] from its half-angle from the
/// vertical [deg]: the two are complementary (alpha = 90 deg - beta).
double angle_to_horizontal_from_half_angle_deg(double half_angle_from_vertical_deg);

/// The silo's shape. The derived quantities assume a geometry that passes validate().
struct SiloGeometry {
  double barrel_inner_diameter_m = 0.150;        ///< 2 R (assumed: not stated by the study)
  double barrel_height_m = 0.500;                ///< H, height of the vertical wall
  double hopper_angle_to_horizontal_deg = 55.0;  ///< alpha, inclination of the hopper wall
  double orifice_diameter_m = 0.040;             ///< 2 r_o (40, 50 or 60 mm in the study)
  double barrel_wall_thickness_m = 0.003;        ///< acrylic (assumed)
  double hopper_wall_thickness_m = 0.003;        ///< acrylic (assumed)

  double barrel_radius_m() const { return 0.5 * barrel_inner_diameter_m; }  ///< R
  double orifice_radius_m() const { return 0.5 * orifice_diameter_m; }      ///< r_o
  double hopper_angle_to_horizontal_rad() const;                            ///< alpha
  double hopper_half_angle_from_vertical_deg() const;                       ///< beta = 90 - alpha
  double hopper_half_angle_from_vertical_rad() const;                       ///< beta
  /// h_h = (R - r_o) tan(alpha): the height of the hopper frustum (not of its virtual apex).
  double hopper_height_m() const;
  /// Slant (meridional) length of the hopper wall, s = (R - r_o) / cos(alpha).
  double hopper_slant_length_m() const;
  double transition_z_m() const { return hopper_height_m(); }            ///< z_t = h_h
  double top_z_m() const { return transition_z_m() + barrel_height_m; }  ///< z_t + H

  /// Inner radius of the wall at height z: r_o + z / tan(alpha) in the hopper, R in the barrel.
  /// Heights outside [0, top] are clamped to the nearest end (r_o below, R above).
  double inner_radius_at(double z_m) const;

  /// Volume inside the wall between the orifice plane and height z [m^3], in closed form:
  /// frustum pi z / 3 (r_o^2 + r_o r(z) + r(z)^2) below z_t, plus the cylinder pi R^2 (z - z_t)
  /// above. z is clamped to [0, top].
  double inner_volume_below(double z_m) const;
};

/// Throws std::invalid_argument, naming the field and its value, unless every size is positive and
/// finite, 0 < hopper angle < 90 deg, the orifice is narrower than the barrel, and both wall
/// thicknesses are positive and smaller than the barrel radius R.
void validate(const SiloGeometry& geometry);

// ---------------------------------------------------------------------------------------------
// Wall identity, shared by the DEM walls and the shell FE mesh: purely geometric.
// ---------------------------------------------------------------------------------------------

enum class WallRegion { barrel = 0, hopper = 1 };

/// A point of the inner wall surface: which part, at what height, at what angle.
struct WallLocation {
  WallRegion region;
  double z_m;        ///< height of the wall point
  double theta_deg;  ///< in [0, 360)
};

/// The wall point nearest to `point` (in the meridional plane through the point, which contains the
/// nearest point of a surface of revolution). A point exactly at the transition ring belongs to the
/// barrel. A point on the axis gets theta = 0.
WallLocation locate_on_wall(const SiloGeometry& geometry, const Eigen::Vector3d& point);

/// The inverse of locate_on_wall: the inner-wall point of a location. z is clamped to the region's
/// range ([0, z_t] for the hopper, [z_t, top] for the barrel).
Eigen::Vector3d wall_point(const SiloGeometry& geometry, const WallLocation& location);

/// Unit normal of the inner wall at a location, pointing into the silo (towards the material):
/// (-cos theta, -sin theta, 0) on the barrel, (-sin alpha cos theta, -sin alpha sin theta, cos alpha)
/// on the hopper.
Eigen::Vector3d inward_normal(const SiloGeometry& geometry, const WallLocation& location);

/// Meridional arc length along the inner wall from the orifice ring up to height z of a region:
/// z / sin(alpha) in the hopper, s_h + (z - z_t) in the barrel (s_h the hopper slant length).
/// z is clamped to the region's range.
double meridional_position_m(const SiloGeometry& geometry, WallRegion region, double z_m);

// ---------------------------------------------------------------------------------------------
// Wall pressure sensors (FSR406 membranes, about 38 mm square, on the inner wall)
// ---------------------------------------------------------------------------------------------

struct WallSensor {
  std::string name;
  WallRegion region;
  double z_center_m;      ///< height of the patch centre on the wall
  double theta_deg;       ///< angle of the patch centre
  double side_m = 0.038;  ///< square patch: side along the meridian and along the circumference
};

/// The five sensors A-E, all at theta = 0. The study places B at the barrel-hopper transition and C
/// above it and states no other position; these defaults are ours:
///   A: hopper, at mid-height of the hopper (z = h_h / 2);
///   B: centred on the transition (z = z_t), its patch bent over it, half on the barrel and half on
///      the cone (until 2026-12-23 it sat wholly on the barrel, lower edge at the transition);
///   C: barrel, z = z_t + 0.100 m;
///   D: barrel, z = z_t + 0.200 m;
///   E: barrel, z = z_t + 0.300 m.
/// On a barrel too short for them, barrel sensors are lowered so that the patch's upper edge stays at
/// the top (z <= top - side / 2); they may then overlap. Throws std::invalid_argument if the barrel
/// is lower than one patch side or the geometry is invalid.
std::vector<WallSensor> default_sensors(const SiloGeometry& geometry);

/// Meridional arc length from the orifice ring to the centre of a sensor's patch
/// (meridional_position_m at the patch centre): the coordinate in which a patch's extent, +-side/2,
/// is measured, also where it bends over the transition.
double sensor_centre_position_m(const SiloGeometry& geometry, const WallSensor& sensor);

/// Whether the sensor's patch covers a wall point: within +-side/2 of the patch centre in meridional
/// arc length (along the wall, so a patch may bend over the transition or lie on the cone) and within
/// +-side/2 in circumferential arc length at the point's local radius. The point is first projected
/// onto the wall with locate_on_wall. The edges belong to the patch.
bool sensor_contains(const SiloGeometry& geometry, const WallSensor& sensor, const Eigen::Vector3d& point);

}  // namespace silo::geometry
