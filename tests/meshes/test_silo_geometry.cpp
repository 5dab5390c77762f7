// The silo geometry: derived sizes, validation, wall identity and sensors.
#include "silo/geometry/silo_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using silo::geometry::SiloGeometry;
using silo::geometry::WallLocation;
using silo::geometry::WallRegion;
using silo::geometry::WallSensor;

constexpr double pi = 3.14159265358979323846;
double radians(double deg) { return deg * pi / 180.0; }

SiloGeometry with_orifice(double d_m) {
  SiloGeometry g;
  g.orifice_diameter_m = d_m;
  return g;
}

TEST(SiloGeometry, HopperHeightOfTheThreeStudyOrifices) {
  // Literal values: (0.075 - d/2) tan(55 deg), computed independently (Python).
  const std::vector<std::pair<double, double>> cases{
      {0.040, 0.07854814037081628}, {0.050, 0.07140740033710571}, {0.060, 0.06426666030339515}};
  for (const auto& [d, h_expected] : cases) {
    const SiloGeometry g = with_orifice(d);
    EXPECT_NEAR(g.hopper_height_m(), h_expected, 1e-14) << "d = " << d;
    // The same height through the half-angle from the vertical: h = (R - r_o) / tan(beta).
    EXPECT_NEAR(g.hopper_height_m(), (0.075 - 0.5 * d) / std::tan(radians(35.0)), 1e-14);
    EXPECT_DOUBLE_EQ(g.transition_z_m(), g.hopper_height_m());
    EXPECT_DOUBLE_EQ(g.top_z_m(), g.hopper_height_m() + 0.5);
    EXPECT_NEAR(g.hopper_slant_length_m(), std::hypot(0.075 - 0.5 * d, h_expected), 1e-14);
  }
}

TEST(SiloGeometry, AngleConventions) {
  const SiloGeometry g;
  EXPECT_DOUBLE_EQ(g.barrel_radius_m(), 0.075);
  EXPECT_DOUBLE_EQ(g.orifice_radius_m(), 0.020);
  EXPECT_DOUBLE_EQ(g.hopper_half_angle_from_vertical_deg(), 35.0);
  EXPECT_NEAR(g.hopper_half_angle_from_vertical_rad(), radians(35.0), 1e-15);
  EXPECT_NEAR(g.hopper_angle_to_horizontal_rad(), radians(55.0), 1e-15);
  EXPECT_DOUBLE_EQ(silo::geometry::angle_to_horizontal_from_half_angle_deg(35.0), 55.0);
  EXPECT_DOUBLE_EQ(silo::geometry::angle_to_horizontal_from_half_angle_deg(20.0), 70.0);
}

TEST(SiloGeometry, InnerRadiusAlongTheWall) {
  const SiloGeometry g;
  const double z_t = g.transition_z_m();
  EXPECT_DOUBLE_EQ(g.inner_radius_at(0.0), 0.020);
  EXPECT_DOUBLE_EQ(g.inner_radius_at(z_t), 0.075);
  EXPECT_NEAR(g.inner_radius_at(0.5 * z_t), 0.5 * (0.075 + 0.020), 1e-15);
  // On the cone dr/dz = 1 / tan(alpha).
  EXPECT_NEAR(g.inner_radius_at(0.01), 0.020 + 0.01 / std::tan(radians(55.0)), 1e-15);
  EXPECT_DOUBLE_EQ(g.inner_radius_at(z_t + 0.3), 0.075);
  EXPECT_DOUBLE_EQ(g.inner_radius_at(-1.0), 0.020);
  EXPECT_DOUBLE_EQ(g.inner_radius_at(10.0), 0.075);
}

TEST(SiloGeometry, InnerVolumeClosedFormAndItsDerivative) {
  const SiloGeometry g;
  const double R = 0.075;
  const double r_o = 0.020;
  const double h = g.hopper_height_m();
  const double frustum = pi * h / 3.0 * (R * R + R * r_o + r_o * r_o);
  EXPECT_NEAR(g.inner_volume_below(h), frustum, 1e-15);
  EXPECT_NEAR(g.inner_volume_below(g.top_z_m()), frustum + pi * R * R * 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(g.inner_volume_below(0.0), 0.0);
  EXPECT_DOUBLE_EQ(g.inner_volume_below(5.0), g.inner_volume_below(g.top_z_m()));
  // dV/dz = pi r(z)^2 (the cross-section), by central differences in the hopper and the barrel.
  for (const double z : {0.2 * h, 0.7 * h, h + 0.1, h + 0.45}) {
    const double dz = 1e-6;
    const double derivative = (g.inner_volume_below(z + dz) - g.inner_volume_below(z - dz)) / (2 * dz);
    const double r = g.inner_radius_at(z);
    EXPECT_NEAR(derivative, pi * r * r, 1e-8 * pi * R * R) << "z = " << z;
  }
}

TEST(SiloGeometry, ValidateAcceptsTheDefaults) {
  EXPECT_NO_THROW(silo::geometry::validate(SiloGeometry{}));
  EXPECT_NO_THROW(silo::geometry::validate(with_orifice(0.060)));
}

void expect_rejected(const std::function<void(SiloGeometry&)>& spoil, const std::string& field) {
  SiloGeometry g;
  spoil(g);
  try {
    silo::geometry::validate(g);
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos)
        << "message '" << error.what() << "' does not name " << field;
  }
}

TEST(SiloGeometry, ValidateRejectsEachBadField) {
  expect_rejected([](SiloGeometry& g) { g.barrel_inner_diameter_m = 0.0; }, "barrel_inner_diameter_m");
  expect_rejected([](SiloGeometry& g) { g.barrel_inner_diameter_m = -0.1; }, "barrel_inner_diameter_m");
  expect_rejected([](SiloGeometry& g) { g.barrel_inner_diameter_m = std::nan(""); },
                  "barrel_inner_diameter_m");
  expect_rejected([](SiloGeometry& g) { g.barrel_height_m = 0.0; }, "barrel_height_m");
  expect_rejected([](SiloGeometry& g) { g.orifice_diameter_m = -0.04; }, "orifice_diameter_m");
  expect_rejected([](SiloGeometry& g) { g.orifice_diameter_m = 0.15; }, "orifice_diameter_m");
  expect_rejected([](SiloGeometry& g) { g.hopper_angle_to_horizontal_deg = 0.0; },
                  "hopper_angle_to_horizontal_deg");
  expect_rejected([](SiloGeometry& g) { g.hopper_angle_to_horizontal_deg = 90.0; },
                  "hopper_angle_to_horizontal_deg");
  expect_rejected([](SiloGeometry& g) { g.hopper_angle_to_horizontal_deg = 120.0; },
                  "hopper_angle_to_horizontal_deg");
  expect_rejected([](SiloGeometry& g) { g.barrel_wall_thickness_m = 0.0; }, "barrel_wall_thickness_m");
  expect_rejected([](SiloGeometry& g) { g.barrel_wall_thickness_m = 0.075; }, "barrel_wall_thickness_m");
  expect_rejected([](SiloGeometry& g) { g.hopper_wall_thickness_m = -0.003; }, "hopper_wall_thickness_m");
  expect_rejected([](SiloGeometry& g) { g.hopper_wall_thickness_m = 0.1; }, "hopper_wall_thickness_m");
}

TEST(SiloGeometry, OrificeMessageNamesBothDiameters) {
  SiloGeometry g;
  g.orifice_diameter_m = 0.2;
  try {
    silo::geometry::validate(g);
    FAIL() << "accepted an orifice wider than the barrel";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("orifice_diameter_m (0.2 m) must be smaller than barrel_inner_diameter_m "
                        "(0.15 m)"),
              std::string::npos)
        << what;
  }
}

TEST(WallIdentity, LocateOnWallRoundTripsWallPointsAndPointsOffTheWall) {
  for (const double d : {0.040, 0.050, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    const double z_t = g.transition_z_m();
    std::vector<WallLocation> locations;
    for (const double theta : {0.0, 17.5, 90.0, 181.0, 270.0, 359.5}) {
      for (const double f : {0.05, 0.3, 0.6, 0.9}) {
        locations.push_back({WallRegion::hopper, f * z_t, theta});
        locations.push_back({WallRegion::barrel, z_t + 0.05 + f * 0.4, theta});
      }
    }
    for (const WallLocation& expected : locations) {
      const Eigen::Vector3d on_wall = silo::geometry::wall_point(g, expected);
      const Eigen::Vector3d normal = silo::geometry::inward_normal(g, expected);
      // On the wall, 2 mm inside the silo and 2 mm outside the wall: the same nearest wall point.
      for (const double offset : {0.0, 0.002, -0.002}) {
        const WallLocation found = silo::geometry::locate_on_wall(g, on_wall + offset * normal);
        EXPECT_EQ(found.region, expected.region) << "z " << expected.z_m << " offset " << offset;
        EXPECT_NEAR(found.z_m, expected.z_m, 1e-12);
        EXPECT_NEAR(found.theta_deg, expected.theta_deg, 1e-9);
      }
    }
  }
}

TEST(WallIdentity, ThetaRangeAndTheTransitionRing) {
  const SiloGeometry g;
  const double R = g.barrel_radius_m();
  const double z_t = g.transition_z_m();
  auto theta_of = [&](double deg) {
    return silo::geometry::locate_on_wall(
               g, Eigen::Vector3d(R * std::cos(radians(deg)), R * std::sin(radians(deg)), z_t + 0.1))
        .theta_deg;
  };
  EXPECT_NEAR(theta_of(-10.0), 350.0, 1e-9);
  EXPECT_NEAR(theta_of(-90.0), 270.0, 1e-9);
  EXPECT_NEAR(theta_of(180.0), 180.0, 1e-9);
  EXPECT_GE(theta_of(-1e-14), 0.0);
  EXPECT_LT(theta_of(-1e-14), 360.0);
  // A point of the transition ring, and one on the axis (theta 0 by convention).
  const WallLocation junction = silo::geometry::locate_on_wall(g, Eigen::Vector3d(0.0, R, z_t));
  EXPECT_EQ(junction.region, WallRegion::barrel);
  EXPECT_NEAR(junction.z_m, z_t, 1e-15);
  EXPECT_NEAR(junction.theta_deg, 90.0, 1e-12);
  const WallLocation axis = silo::geometry::locate_on_wall(g, Eigen::Vector3d(0.0, 0.0, z_t + 0.2));
  EXPECT_EQ(axis.region, WallRegion::barrel);
  EXPECT_DOUBLE_EQ(axis.theta_deg, 0.0);
  // Far below the orifice: the orifice ring.
  const WallLocation below = silo::geometry::locate_on_wall(g, Eigen::Vector3d(0.01, 0.0, -0.5));
  EXPECT_EQ(below.region, WallRegion::hopper);
  EXPECT_DOUBLE_EQ(below.z_m, 0.0);
}

TEST(WallIdentity, InwardNormalIsTheSurfaceNormalTowardsTheAxis) {
  const SiloGeometry g;
  for (const WallLocation location :
       {WallLocation{WallRegion::hopper, 0.03, 40.0}, WallLocation{WallRegion::barrel, 0.3, 200.0}}) {
    // Tangents by finite differences of wall_point along the meridian (z) and the circumference.
    const double h = 1e-6;
    auto at = [&](double dz, double dtheta) {
      return silo::geometry::wall_point(g, {location.region, location.z_m + dz, location.theta_deg + dtheta});
    };
    const Eigen::Vector3d meridian = (at(h, 0) - at(-h, 0)).normalized();
    const Eigen::Vector3d circumference = (at(0, 1e-4) - at(0, -1e-4)).normalized();
    const Eigen::Vector3d n = silo::geometry::inward_normal(g, location);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_NEAR(n.dot(meridian), 0.0, 1e-8);
    EXPECT_NEAR(n.dot(circumference), 0.0, 1e-8);
    const Eigen::Vector3d p = at(0, 0);
    EXPECT_LT(n.dot(Eigen::Vector3d(p.x(), p.y(), 0.0)), 0.0) << "normal points away from the axis";
  }
  // On the hopper the normal also points up, towards the material resting on the cone.
  EXPECT_GT(silo::geometry::inward_normal(g, {WallRegion::hopper, 0.03, 0.0}).z(), 0.0);
}

TEST(Sensors, DefaultsSitWhereDocumented) {
  const SiloGeometry g;
  const double z_t = g.transition_z_m();
  const std::vector<WallSensor> sensors = silo::geometry::default_sensors(g);
  ASSERT_EQ(sensors.size(), 5u);
  const std::vector<std::string> names{"A", "B", "C", "D", "E"};
  const std::vector<double> heights{0.5 * z_t, z_t, z_t + 0.100, z_t + 0.200, z_t + 0.300};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(sensors[i].name, names[i]);
    EXPECT_EQ(sensors[i].region, i == 0 ? WallRegion::hopper : WallRegion::barrel);
    EXPECT_NEAR(sensors[i].z_center_m, heights[i], 1e-15) << names[i];
    EXPECT_DOUBLE_EQ(sensors[i].theta_deg, 0.0);
    EXPECT_DOUBLE_EQ(sensors[i].side_m, 0.038);
  }
  // B is centred on the transition ring in meridional arc length (its edges: ContainsAtThePatchEdges).
  const double s_b = silo::geometry::sensor_centre_position_m(g, sensors[1]);
  EXPECT_NEAR(s_b, g.hopper_slant_length_m(), 1e-15);
  // A's patch lies on the cone, its centre half-way up the cone's slant (z = h_h / 2).
  const double s_a = silo::geometry::sensor_centre_position_m(g, sensors[0]);
  EXPECT_NEAR(s_a, 0.5 * g.hopper_slant_length_m(), 1e-15);
  EXPECT_GT(s_a - 0.019, 0.0);
  EXPECT_LT(s_a + 0.019, g.hopper_slant_length_m());
  // C is 0.100 m of wall above the transition: on the barrel, arc length and height advance alike.
  EXPECT_NEAR(silo::geometry::sensor_centre_position_m(g, sensors[2]) - s_b, 0.100, 1e-15);
}

TEST(Sensors, ShortBarrelClipsTheUpperSensors) {
  SiloGeometry g;
  g.barrel_height_m = 0.2;
  const double top = g.top_z_m();
  const std::vector<WallSensor> sensors = silo::geometry::default_sensors(g);
  ASSERT_EQ(sensors.size(), 5u);
  EXPECT_NEAR(sensors[2].z_center_m, g.transition_z_m() + 0.100, 1e-15);  // C fits
  EXPECT_NEAR(sensors[3].z_center_m, top - 0.019, 1e-15);                 // D clipped
  EXPECT_NEAR(sensors[4].z_center_m, top - 0.019, 1e-15);                 // E clipped
  g.barrel_height_m = 0.02;
  EXPECT_THROW(silo::geometry::default_sensors(g), std::invalid_argument);
}

TEST(Sensors, ContainsAtThePatchEdges) {
  const SiloGeometry g;
  const std::vector<WallSensor> sensors = silo::geometry::default_sensors(g);
  const double half = 0.019;
  const double eps = 1e-6;
  const double alpha = radians(55.0);

  // Barrel sensor C: meridional edges are height edges; circumferential edges at R dtheta = side/2.
  const WallSensor& c = sensors[2];
  auto barrel = [&](double z, double theta) {
    return silo::geometry::wall_point(g, {WallRegion::barrel, z, theta});
  };
  EXPECT_TRUE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, 0.0)));
  EXPECT_TRUE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m + half - eps, 0.0)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m + half + eps, 0.0)));
  EXPECT_TRUE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m - half + eps, 0.0)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m - half - eps, 0.0)));
  const double dtheta_in = (half - eps) / 0.075 * 180.0 / pi;
  const double dtheta_out = (half + eps) / 0.075 * 180.0 / pi;
  EXPECT_TRUE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, dtheta_in)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, dtheta_out)));
  // Across theta = 0: 360 - dtheta is the same side of the patch.
  EXPECT_TRUE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, 360.0 - dtheta_in)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, 360.0 - dtheta_out)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, c, barrel(c.z_center_m, 180.0)));

  // Hopper sensor A: the meridional edge is half a side along the slant, i.e. z +- (side/2) sin alpha.
  const WallSensor& a = sensors[0];
  auto hopper = [&](double z, double theta) {
    return silo::geometry::wall_point(g, {WallRegion::hopper, z, theta});
  };
  EXPECT_TRUE(
      silo::geometry::sensor_contains(g, a, hopper(a.z_center_m + (half - eps) * std::sin(alpha), 0)));
  EXPECT_FALSE(
      silo::geometry::sensor_contains(g, a, hopper(a.z_center_m + (half + eps) * std::sin(alpha), 0)));
  EXPECT_TRUE(
      silo::geometry::sensor_contains(g, a, hopper(a.z_center_m - (half - eps) * std::sin(alpha), 0)));
  EXPECT_FALSE(
      silo::geometry::sensor_contains(g, a, hopper(a.z_center_m - (half + eps) * std::sin(alpha), 0)));
  // Circumferentially at the local radius of the cone (not the barrel radius).
  const double r_a = g.inner_radius_at(a.z_center_m);
  EXPECT_TRUE(silo::geometry::sensor_contains(g, a, hopper(a.z_center_m, (half - eps) / r_a * 180.0 / pi)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, a, hopper(a.z_center_m, (half + eps) / r_a * 180.0 / pi)));

  // B is centred on the transition ring: half a side up the barrel and half a side down the cone.
  const WallSensor& b = sensors[1];
  const double z_t = g.transition_z_m();
  EXPECT_TRUE(silo::geometry::sensor_contains(g, b, barrel(z_t, 0.0)));
  EXPECT_TRUE(silo::geometry::sensor_contains(g, b, barrel(z_t + half - eps, 0.0)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, b, barrel(z_t + half + eps, 0.0)));
  EXPECT_TRUE(silo::geometry::sensor_contains(g, b, hopper(z_t - (half - eps) * std::sin(alpha), 0.0)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, b, hopper(z_t - (half + eps) * std::sin(alpha), 0.0)));

  // A patch straddling the transition measures along the bent meridian.
  const WallSensor straddling{"X", WallRegion::barrel, z_t + 0.010, 0.0, 0.038};
  EXPECT_TRUE(silo::geometry::sensor_contains(g, straddling, hopper(z_t - 0.008 * std::sin(alpha), 0)));
  EXPECT_FALSE(silo::geometry::sensor_contains(g, straddling, hopper(z_t - 0.0095 * std::sin(alpha), 0)));
}

}  // namespace
