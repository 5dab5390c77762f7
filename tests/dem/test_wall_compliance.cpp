// A compliant wall behind the Hertz contact (contact/wall_compliance.hpp): the split of the
// penetration solves the series-spring equation, a resting sphere sinks by the wall's deflection
// C m g on top of its Hertz overlap, and an elastic rebound keeps the energy of both springs.
#include "dem_test_support.hpp"
#include "silo/dem/contact/wall_compliance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silo::dem {
namespace {

using testing::acrylic;
using testing::floor_plane;
using testing::small_box_settings;

TEST(WallCompliance, SplitSolvesTheSeriesSpringEquation) {
  const double e_star = 5e7, radius = 0.004;
  const double hertz_constant = (4.0 / 3.0) * e_star * std::sqrt(radius);
  for (const double delta : {1e-9, 1e-6, 1e-4}) {
    const CompliantWallOverlap rigid = hertz_overlap_behind_compliant_wall(delta, e_star, radius, 0.0);
    EXPECT_EQ(rigid.hertz_overlap_m, delta);  // exactly the rigid wall
    EXPECT_EQ(rigid.rate_factor, 1.0);
    for (const double c : {1e-7, 1e-4, 1e-1}) {
      const CompliantWallOverlap split = hertz_overlap_behind_compliant_wall(delta, e_star, radius, c);
      const double dc = split.hertz_overlap_m;
      ASSERT_GT(dc, 0.0);
      ASSERT_LT(dc, delta);
      // (1): delta_c + C K delta_c^(3/2) = delta
      EXPECT_NEAR(dc + c * hertz_constant * std::pow(dc, 1.5), delta, 1e-12 * delta) << delta << " " << c;
      // s = d delta_c / d delta, against a central difference
      const double h = 1e-6 * delta;
      const double fd = (hertz_overlap_behind_compliant_wall(delta + h, e_star, radius, c).hertz_overlap_m -
                         hertz_overlap_behind_compliant_wall(delta - h, e_star, radius, c).hertz_overlap_m) /
                        (2.0 * h);
      EXPECT_NEAR(split.rate_factor, fd, 1e-5 * fd);
    }
  }
}

TEST(WallCompliance, ShellPointLoadComplianceOfTheAcrylicBarrel) {
  // R sqrt(3 (1 - nu^2)) / (4 E t^2) for the 150 mm, 3 mm PMMA barrel; and the same number as a
  // plate of rigidity D on the hoop foundation k = E t / R^2: 1 / (8 sqrt(D k)).
  const double e = 3.3e9, nu = 0.37, t = 0.003, r = 0.075;
  const double d = e * t * t * t / (12.0 * (1.0 - nu * nu)), k = e * t / (r * r);
  const double c = shell_point_load_compliance_m_per_N(e, nu, t, r);
  EXPECT_NEAR(c, 1.0 / (8.0 * std::sqrt(d * k)), 1e-12 * c);
  EXPECT_NEAR(c, 1.0159e-6, 1e-10);
  EXPECT_LT(std::pow(d / k, 0.25), 0.2 * r);  // the bending length: where the estimate holds
}

/// A sphere settled on a floor (a mesh or a plane) whose walls have compliance c: its height.
double settled_height(double compliance, bool mesh) {
  auto settings = small_box_settings(2e-5, 0.2);
  settings.wall_compliance_m_per_N = compliance;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.3, 0.3, 0.05});
  if (mesh) {
    sim.add_wall(TriangleMeshWall("plate", testing::flat_square(0.08, 4), w));
  } else {
    sim.add_plane(floor_plane(w));
  }
  const double r = 0.004;
  sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), Vec3(0.013, -0.007, r));
  sim.run_steps(30000);
  EXPECT_LT(sim.body_velocity(0).norm(), 1e-6);
  return sim.body_position(0).z();
}

TEST(WallCompliance, RestingSphereSinksByTheWallsDeflectionUnderItsWeight) {
  const double c = 2e-3;  // m/N: a support soft enough that C m g is a few micrometres
  const double r = 0.004, weight = 1200.0 * pi / 6.0 * std::pow(2 * r, 3) * 9.81;
  for (const bool mesh : {false, true}) {
    // The same force, the same Hertz overlap: the compliant wall adds w = C m g below it.
    const double sink = settled_height(0.0, mesh) - settled_height(c, mesh);
    EXPECT_NEAR(sink, c * weight, 1e-3 * c * weight) << (mesh ? "mesh" : "plane");
  }
}

/// Elastic (e = 1, frictionless) head-on impact at 1 m/s on a plane of compliance c, no gravity:
/// the rebound speed, the contact's duration and the largest drift of kinetic plus elastic energy.
struct Rebound {
  double speed_ratio = 0.0, duration_s = 0.0, energy_drift = 0.0;
};

Rebound elastic_rebound(double compliance) {
  auto settings = small_box_settings(1e-7, 0.2);
  settings.gravity_m_s2 = Vec3::Zero();
  settings.wall_compliance_m_per_N = compliance;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {1.0, 0.0, 0.0});
  sim.set_interaction(m, w, {1.0, 0.0, 0.0});
  sim.add_plane(floor_plane(w));
  const double r = 0.004, v_in = 1.0;
  sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), Vec3(0, 0, r + 1e-6), Quat::Identity(),
               Vec3(0, 0, -v_in));
  const double e0 = sim.kinetic_energy_J();
  Rebound out;
  double in_contact = 0.0;
  while (sim.body_velocity(0).z() < 0.0 || sim.body_position(0).z() < r) {
    sim.step();
    if (sim.body_position(0).z() < r) in_contact += sim.time_step_s();
    const double drift = std::abs(sim.kinetic_energy_J() + sim.elastic_energy_J() - e0) / e0;
    out.energy_drift = std::max(out.energy_drift, drift);
  }
  out.speed_ratio = sim.body_velocity(0).z() / v_in;
  out.duration_s = in_contact;
  return out;
}

TEST(WallCompliance, ElasticReboundKeepsTheEnergyOfBothSprings) {
  const Rebound rigid = elastic_rebound(0.0);
  const double c = 1e-4;  // m/N: about the Hertz contact's own compliance at the peak force
  const Rebound soft = elastic_rebound(c);
  for (const Rebound& b : {rigid, soft}) {
    EXPECT_NEAR(b.speed_ratio, 1.0, 1e-4);
    EXPECT_LT(b.energy_drift, 1e-4);
  }
  // Two springs in series are softer than either: the contact lasts longer than the rigid wall's
  // Hertz contact and than half a period of the wall's spring alone on the sphere, pi sqrt(m C).
  const double mass = 1200.0 * pi / 6.0 * std::pow(0.008, 3);
  EXPECT_GT(soft.duration_s, 1.05 * rigid.duration_s);
  EXPECT_GT(soft.duration_s, pi * std::sqrt(mass * c));
}

}  // namespace
}  // namespace silo::dem
