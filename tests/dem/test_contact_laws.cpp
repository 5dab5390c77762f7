// Physics tests of the contact laws: restitution, Coulomb sliding, rolling resistance, energy and
// momentum. Each compares a measured quantity with the closed form it must reproduce.
#include "dem_test_support.hpp"

#include "silo/dem/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silo::dem {
namespace {

using testing::acrylic;
using testing::floor_plane;
using testing::small_box_settings;
using testing::soybean_properties;

/// A time step of 2 % of the Rayleigh step of the bean, as fine as a contact test needs.
double fine_step(const testing::SoybeanRow& bean, double density) {
  return 0.02 * rayleigh_time_step(0.5 * bean.d_mean_m, density, bean.youngs_Pa, bean.poisson);
}

constexpr double bean_density = 1200.0;

/// Drops a bean (no gravity, 2.2 m/s: the study's 250 mm drop) onto an acrylic wall and returns
/// the measured restitution; `mesh` selects a triangle mesh wall instead of an analytic plane.
double wall_rebound(const testing::SoybeanRow& bean, bool mesh) {
  auto settings = small_box_settings(fine_step(bean, bean_density));
  settings.gravity_m_s2 = Vec3::Zero();
  Simulation sim(settings);
  const int m_bean = sim.add_material({"bean", bean_density, bean.youngs_Pa, bean.poisson});
  const int m_wall = sim.add_material(acrylic());
  sim.set_interaction(m_bean, m_bean, {bean.cor_pp, 0.3, 0.0});
  sim.set_interaction(m_bean, m_wall, {bean.cor_pw, bean.friction_pw, bean.rolling_pw});
  if (mesh) {
    sim.add_wall(TriangleMeshWall("plate", testing::flat_square(0.1, 4), m_wall));
  } else {
    sim.add_plane(floor_plane(m_wall));
  }
  const int shape = sim.add_shape(make_sphere_shape(bean.d_mean_m, bean_density, m_bean));
  const double r = 0.5 * bean.d_mean_m;
  const double v_in = std::sqrt(2.0 * 9.81 * 0.25);
  // Off-centre on the mesh, so that the sphere lands inside a triangle face.
  sim.add_body(shape, Vec3(0.004, 0.002, r + 0.0005), Quat::Identity(), Vec3(0, 0, -v_in));
  while (sim.body_velocity(0).z() < 0.0 || sim.body_position(0).z() < r) sim.step();
  return sim.body_velocity(0).z() / v_in;
}

TEST(Restitution, BeanOnAcrylicPlaneMatchesInputForEveryMoisture) {
  for (const auto& bean : soybean_properties()) {
    const double e = wall_rebound(bean, false);
    EXPECT_NEAR(e, bean.cor_pw, 0.02 * bean.cor_pw) << "moisture " << bean.moisture_pct << " %";
  }
}

TEST(Restitution, BeanOnAcrylicTriangleMeshMatchesInputForEveryMoisture) {
  for (const auto& bean : soybean_properties()) {
    const double e = wall_rebound(bean, true);
    EXPECT_NEAR(e, bean.cor_pw, 0.02 * bean.cor_pw) << "moisture " << bean.moisture_pct << " %";
  }
}

TEST(Restitution, HeadOnBeanPairMatchesInputAndKeepsMomentum) {
  for (const auto& bean : soybean_properties()) {
    auto settings = small_box_settings(fine_step(bean, bean_density));
    settings.gravity_m_s2 = Vec3::Zero();
    Simulation sim(settings);
    const int m = sim.add_material({"bean", bean_density, bean.youngs_Pa, bean.poisson});
    sim.set_interaction(m, m, {bean.cor_pp, 0.3, 0.05});
    const int shape = sim.add_shape(make_sphere_shape(bean.d_mean_m, bean_density, m));
    const double d = bean.d_mean_m, v = 1.0;
    sim.add_body(shape, Vec3(-0.5 * d - 1e-4, 0, 0), Quat::Identity(), Vec3(v, 0, 0));
    sim.add_body(shape, Vec3(0.5 * d + 1e-4, 0, 0), Quat::Identity(), Vec3(-v, 0, 0));
    const Vec3 p0 = sim.linear_momentum();
    // Until they have met and parted again.
    while (sim.body_velocity(1).x() - sim.body_velocity(0).x() < 0.0 ||
           (sim.body_position(1) - sim.body_position(0)).norm() < d) {
      sim.step();
    }
    const double e = (sim.body_velocity(1).x() - sim.body_velocity(0).x()) / (2.0 * v);
    EXPECT_NEAR(e, bean.cor_pp, 0.02 * bean.cor_pp) << "moisture " << bean.moisture_pct << " %";
    // Equal and opposite pair forces: momentum is kept to round-off.
    EXPECT_LT((sim.linear_momentum() - p0).norm(), 1e-15) << "moisture " << bean.moisture_pct << " %";
  }
}

/// A flat three-sphere clump (an equilateral triangle of touching spheres) on a plane under
/// gravity tilted by `angle`: it cannot roll, only stick or slide. Returns the displacement along
/// the slope during `time` and the speed gained in it.
std::pair<double, double> slide_on_incline(double mu, double angle, double time) {
  const double g = 9.81;
  auto settings = small_box_settings(2e-5, 0.1);
  settings.gravity_m_s2 = Vec3(g * std::sin(angle), 0.0, -g * std::cos(angle));
  settings.rolling_resistance = RollingResistanceModel::none;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", bean_density, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.5, mu, 0.0});
  sim.add_plane(floor_plane(w));
  const double r = 0.004;
  const double a = 2.0 * r / std::sqrt(3.0);  // centre-to-centroid distance of touching spheres
  std::vector<ClumpSphere> spheres;
  for (int k = 0; k < 3; ++k) {
    const double phi = 2.0 * pi * k / 3.0;
    spheres.push_back({Vec3(a * std::cos(phi), a * std::sin(phi), 0.0), r});
  }
  BodyShape shape = make_clump_shape(spheres, bean_density, m);
  const int s = sim.add_shape(shape);
  // Place it so the spheres rest on the plane: the shape's principal frame differs from the
  // description frame, so orient it back.
  sim.add_body(s, Vec3(0, 0, r), shape.principal_to_description);
  // Let it settle on the slope, then measure from there.
  sim.run_steps(static_cast<std::uint64_t>(0.05 / settings.time_step_s));
  const double x0 = sim.body_position(0).x();
  const double v0 = sim.body_velocity(0).x();
  sim.run_steps(static_cast<std::uint64_t>(time / settings.time_step_s));
  return {sim.body_position(0).x() - x0, sim.body_velocity(0).x() - v0};
}

TEST(CoulombFriction, SlidingStartsWhereTanAngleEqualsMu) {
  const double mu = 0.267;  // 12 % beans on acrylic
  const double g = 9.81, time = 0.3;
  // Just below the friction angle: the clump sticks (only elastic creep, far below a millimetre).
  const auto [stuck, v_stuck] = slide_on_incline(mu, std::atan(0.98 * mu), time);
  EXPECT_LT(std::abs(stuck), 1e-5);
  EXPECT_LT(std::abs(v_stuck), 1e-4);
  // Just above it: it slides with a = g (sin a - mu cos a), a closed form.
  const double angle = std::atan(1.02 * mu);
  const auto [slid, v_slid] = slide_on_incline(mu, angle, time);
  const double accel = g * (std::sin(angle) - mu * std::cos(angle));
  EXPECT_NEAR(v_slid, accel * time, 0.05 * accel * time);
  EXPECT_GT(slid, 0.5 * accel * time * time);
}

/// A sphere rolling on a plane with type A resistance stops after d = 0.7 v0^2 / (mu_r g):
/// the work of the constant torque mu_r r m g over the rolled angle d / r equals the kinetic
/// energy of rolling (7/10) m v0^2.
/// Rolls a sphere on a plane from v0 (omega = v0 / r) until it stops; returns the distance.
double rolling_stop_distance(RollingResistanceModel model, double mu_r, double v0) {
  auto settings = small_box_settings(2e-5);
  settings.domain_min_m = Vec3(-0.6, -0.05, -0.05);
  settings.domain_max_m = Vec3(0.6, 0.05, 0.05);
  settings.rolling_resistance = model;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", bean_density, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, mu_r});
  sim.set_interaction(m, w, {0.5, 0.5, mu_r});
  sim.add_plane(floor_plane(w));
  const double r = 0.00394;
  const int s = sim.add_shape(make_sphere_shape(2 * r, bean_density, m));
  // Resting overlap m g / k first (so no bounce), rolling start v0, omega = v0 / r about +y.
  sim.add_body(s, Vec3(-0.5, 0, r - 2.5e-6), Quat::Identity(), Vec3(v0, 0, 0), Vec3(0, v0 / r, 0));
  const double x0 = sim.body_position(0).x();
  while (sim.body_velocity(0).x() > 1e-4 && sim.time_s() < 5.0) sim.step();
  return sim.body_position(0).x() - x0;
}

TEST(RollingResistance, TypeAStopsWhereMuRPredicts) {
  const double mu_r = 0.043, v0 = 0.5, g = 9.81;
  const double expected = 0.7 * v0 * v0 / (mu_r * g);
  EXPECT_NEAR(rolling_stop_distance(RollingResistanceModel::constant_torque, mu_r, v0), expected,
              0.05 * expected);
}

TEST(RollingResistance, TypeCStopsWhereMuRPredicts) {
  // Once its spring is mobilised the EPSD torque is the same mu_r R F_n, so the same distance.
  const double mu_r = 0.043, v0 = 0.5, g = 9.81;
  const double expected = 0.7 * v0 * v0 / (mu_r * g);
  EXPECT_NEAR(rolling_stop_distance(RollingResistanceModel::epsd, mu_r, v0), expected, 0.05 * expected);
}

TEST(EnergyConservation, UndampedSphereBounces100TimesWithin0p1Percent) {
  // Velocity Verlet is symplectic: the energy oscillates during each contact but does not drift.
  // Measured out of contact, after every bounce, against the energy of the drop m g h. The step
  // resolves a contact with about 80 steps; at 20 the error per bounce is about 0.3 %, bounded.
  auto settings = small_box_settings(5e-6, 0.1);
  settings.rolling_resistance = RollingResistanceModel::none;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", bean_density, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {1.0, 0.0, 0.0});
  sim.set_interaction(m, w, {1.0, 0.0, 0.0});
  sim.add_plane(floor_plane(w));
  const double r = 0.00394, h = 0.002;
  const int s = sim.add_shape(make_sphere_shape(2 * r, bean_density, m));
  sim.add_body(s, Vec3(0, 0, r + h));
  const double drop_energy = sim.body_mass(0) * 9.81 * h;
  auto energy = [&] {
    return sim.kinetic_energy_J() + sim.body_mass(0) * 9.81 * (sim.body_position(0).z() - r);
  };
  int bounces = 0;
  bool in_contact = false;
  double worst = 0.0;
  while (bounces < 100) {
    sim.step();
    const bool touching = sim.body_position(0).z() < r;
    if (touching && !in_contact) ++bounces;
    if (!touching) worst = std::max(worst, std::abs(energy() - drop_energy));
    in_contact = touching;
  }
  EXPECT_LT(worst, 1e-3 * drop_energy) << "after " << bounces << " bounces, " << sim.time_s() << " s";
}

TEST(MomentumConservation, CloudOfCollidingBeansKeepsLinearAndAngularMomentum) {
  auto settings = small_box_settings(2e-5, 0.1);
  settings.gravity_m_s2 = Vec3::Zero();
  Simulation sim(settings);
  const int m = sim.add_material({"bean", bean_density, 5e7, 0.25});
  sim.set_interaction(m, m, {0.4, 0.5, 0.1});
  const int sphere = sim.add_shape(make_sphere_shape(0.008, bean_density, m));
  const int clump = sim.add_shape(make_three_sphere_bean(0.0146, 0.0087, 0.0097, bean_density, m));
  // A converging cloud: everything heads for the origin, with spin.
  int k = 0;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      for (int l = -1; l <= 1; ++l, ++k) {
        const Vec3 x(0.018 * i, 0.018 * j, 0.018 * l);
        const Vec3 v = -0.5 * x / 0.018 + Vec3(0.01 * (k % 3), 0.0, 0.02);
        sim.add_body(k % 2 ? sphere : clump, x, Quat(Eigen::AngleAxisd(0.3 * k, Vec3(1, 2, 3).normalized())),
                     v, Vec3(5.0 * (k % 5), -3.0, 2.0));
      }
    }
  }
  const Vec3 p0 = sim.linear_momentum();
  const Vec3 l0 = sim.angular_momentum_about_origin();
  std::uint64_t most_contacts = 0;
  for (int i = 0; i < 3000; ++i) {
    sim.step();
    most_contacts = std::max(most_contacts, sim.neighbor_statistics().contacts);
  }
  EXPECT_GT(most_contacts, 20u);  // they did collide
  const double p_scale = sim.total_mass_kg() * 0.5;
  EXPECT_LT((sim.linear_momentum() - p0).norm(), 1e-12 * p_scale);
  EXPECT_LT((sim.angular_momentum_about_origin() - l0).norm(), 1e-9 * l0.norm());
}

TEST(TimeStep, RefusedAboveTheRayleighStepAndWarnedAbove20Percent) {
  const double dt_r = rayleigh_time_step(0.004, bean_density, 5e7, 0.25);
  auto make = [&](double fraction, std::string* log) {
    auto settings = small_box_settings(fraction * dt_r);
    auto sim = std::make_unique<Simulation>(settings);
    const int m = sim->add_material({"bean", bean_density, 5e7, 0.25});
    sim->set_interaction(m, m, {0.5, 0.5, 0.0});
    sim->add_body(sim->add_shape(make_sphere_shape(0.008, bean_density, m)), Vec3::Zero());
    sim->set_logger([log](const std::string& s) { *log += s; });
    return sim;
  };
  std::string log;
  EXPECT_NO_THROW(make(0.1, &log)->step());
  EXPECT_TRUE(log.empty());
  EXPECT_NO_THROW(make(0.5, &log)->step());
  EXPECT_NE(log.find("Rayleigh"), std::string::npos);
  EXPECT_THROW(make(1.2, &log)->step(), std::invalid_argument);
  // The closed form of REFERENCE.md for the 12 % bean: dt_R = 1.33e-5 s at 2932.9 MPa.
  EXPECT_NEAR(rayleigh_time_step(3.94e-3, 1200.0, 2932.9e6, 0.138), 1.33e-5, 0.01e-5);
  EXPECT_NEAR(rayleigh_time_step(3.94e-3, 1200.0, 5e7, 0.138), 1.02e-4, 0.01e-4);
}

}  // namespace
}  // namespace silo::dem
