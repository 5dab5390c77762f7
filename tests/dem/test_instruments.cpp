// The rig's instruments: a wall pressure gauge reads the weight of what rests on its patch, split
// into normal and tangential traction; the marker layer's velocities and MFI from known motions;
// the load cell's flow rate from a known discharge curve.
#include "dem_test_support.hpp"

#include "silo/dem/instruments.hpp"
#include "silo/dem/silo_discharge.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace silo::dem {
namespace {

using testing::acrylic;
using testing::small_box_settings;

/// A sphere resting on a flat plate tilted by `tilt` about the x axis, sticking by friction.
struct RestingOnPlate {
  Simulation sim;
  int wall = -1;
  double weight = 0.0;
  explicit RestingOnPlate(double tilt) : sim(small_box_settings(2e-5, 0.2)) {
    const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
    const int w = sim.add_material(acrylic());
    sim.set_interaction(m, m, {0.5, 0.3, 0.0});
    sim.set_interaction(m, w, {0.3, 0.8, 0.3});  // high friction and rolling: it stays put on the slope
    SurfaceTriangulation plate = testing::flat_square(0.08, 4);
    const double c = std::cos(tilt), s = std::sin(tilt);
    for (auto& v : plate.vertices) v = Vec3(v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z());
    wall = sim.add_wall(TriangleMeshWall("plate", plate, w));
    const double r = 0.004;
    const Vec3 normal(0.0, -s, c);
    sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), 1.001 * r * normal);
    sim.run_steps(30000);  // settle
    weight = sim.body_mass(0) * 9.81;
  }
};

TEST(WallPatchGauge, ReadsTheWeightOfARestingSphereAsNormalAndShearTraction) {
  for (const double tilt : {0.0, 0.3}) {
    RestingOnPlate rig(tilt);
    std::vector<std::size_t> all(rig.sim.wall(rig.wall).num_triangles());
    for (std::size_t t = 0; t < all.size(); ++t) all[t] = t;
    WallPatchGauge gauge("plate", rig.sim, rig.wall, all);
    EXPECT_NEAR(gauge.area_m2(), 0.08 * 0.08, 1e-12);
    const Vec3 v0 = rig.sim.body_velocity(0);
    rig.sim.run_steps(5000);
    const WallPatchGauge::Reading r = gauge.read(rig.sim);
    EXPECT_NEAR(r.interval_s, 5000 * 2e-5, 1e-12);
    // Momentum balance of the sphere: the wall's impulse on it is m dv - m g T, so the sphere's push on
    // the wall is the opposite; resolved along the plate's normal n and in its plane. (On the slope the
    // sphere creeps: the friction is then a little under W sin(tilt), the balance still exact.)
    const double c = std::cos(tilt), s = std::sin(tilt);
    const Vec3 n(0.0, -s, c);
    const Vec3 push = -(rig.sim.body_mass(0) * (rig.sim.body_velocity(0) - v0) -
                        rig.sim.body_mass(0) * Vec3(0.0, 0.0, -9.81) * r.interval_s) /
                      r.interval_s;
    const double normal = -push.dot(n);
    const double shear = (push + normal * n).norm();
    EXPECT_NEAR(r.normal_Pa * gauge.area_m2(), normal, 1e-9 * rig.weight) << tilt;
    EXPECT_NEAR(r.shear_Pa * gauge.area_m2(), shear, 1e-9 * rig.weight) << tilt;
    EXPECT_NEAR(normal, rig.weight * c, 1e-3 * rig.weight) << tilt;
    if (tilt == 0.0) {
      EXPECT_LT(shear, 1e-6 * rig.weight);
    }
    // The next interval starts where this one ended: the same reading again.
    rig.sim.run_steps(2500);
    const WallPatchGauge::Reading again = gauge.read(rig.sim);
    EXPECT_NEAR(again.interval_s, 2500 * 2e-5, 1e-12);
    EXPECT_NEAR(again.normal_Pa, r.normal_Pa, 1e-6 * r.normal_Pa);
  }
}

TEST(WallPatchGauge, APatchOffTheContactReadsNothingAndBadPatchesAreRefused) {
  RestingOnPlate rig(0.0);
  // The sphere sits at the plate's centre: the four corner triangles of the 4 x 4 grid carry none.
  const TriangleMeshWall& plate = rig.sim.wall(rig.wall);
  std::vector<std::size_t> far;
  for (std::size_t t = 0; t < plate.num_triangles(); ++t)
    if (plate.centroid(t).head<2>().norm() > 0.035) far.push_back(t);
  ASSERT_FALSE(far.empty());
  WallPatchGauge gauge("corner", rig.sim, rig.wall, far);
  rig.sim.run_steps(1000);
  EXPECT_EQ(gauge.read(rig.sim).normal_Pa, 0.0);
  EXPECT_THROW(WallPatchGauge("empty", rig.sim, rig.wall, {}), std::invalid_argument);
  EXPECT_THROW(WallPatchGauge("bad", rig.sim, rig.wall, {plate.num_triangles()}), std::invalid_argument);
}

TEST(WallBandProfile, ResolvesTheRestingSphereIntoPressureAndDownhillFriction) {
  const double tilt = 0.3;
  RestingOnPlate rig(tilt);
  // The tilted plate spans z in +-0.04 sin(tilt); three bands over it, one below it (empty).
  const double h = 0.04 * std::sin(tilt);
  WallBandProfile profile(rig.sim, rig.wall, {-2 * h, -h, -h / 3, h / 3, 1.01 * h});
  const Vec3 v0 = rig.sim.body_velocity(0);
  const double t0 = rig.sim.time_s();
  rig.sim.run_steps(5000);
  const auto bands = profile.read(rig.sim);
  ASSERT_EQ(bands.size(), 4u);
  const double interval = rig.sim.time_s() - t0;
  const Vec3 push = -(rig.sim.body_mass(0) * (rig.sim.body_velocity(0) - v0) -
                      rig.sim.body_mass(0) * Vec3(0.0, 0.0, -9.81) * interval) /
                    interval;
  const Vec3 n(0.0, -std::sin(tilt), std::cos(tilt));
  const Vec3 downhill(0.0, -std::cos(tilt), -std::sin(tilt));
  double normal = 0.0, shear = 0.0, force_z = 0.0, area = 0.0;
  for (const auto& b : bands) {
    normal += b.normal_Pa * b.area_m2;
    shear += b.shear_down_Pa * b.area_m2;
    force_z += b.force_z_N;
    area += b.area_m2;
  }
  EXPECT_EQ(bands[0].area_m2, 0.0);
  EXPECT_NEAR(area, 0.08 * 0.08, 1e-12);
  EXPECT_NEAR(normal, -push.dot(n), 1e-9 * rig.weight);
  EXPECT_NEAR(shear, push.dot(downhill), 1e-9 * rig.weight);
  EXPECT_NEAR(force_z, push.z(), 1e-9 * rig.weight);
  // The sphere pushes the wall down and drags it downhill: W sin(tilt), up to its slow creep.
  EXPECT_NEAR(force_z, -rig.weight, 1e-2 * rig.weight);
  EXPECT_NEAR(shear, rig.weight * std::sin(tilt), 2e-2 * rig.weight);
  // Only the middle band holds the contact (the sphere sits at the plate's centre).
  EXPECT_GT(bands[2].normal_Pa, 0.0);
  EXPECT_EQ(bands[1].normal_Pa, 0.0);
  EXPECT_EQ(bands[3].normal_Pa, 0.0);
  EXPECT_THROW(WallBandProfile(rig.sim, rig.wall, {0.0}), std::invalid_argument);
  EXPECT_THROW(WallBandProfile(rig.sim, rig.wall, {0.0, 0.0}), std::invalid_argument);
}

TEST(BedSurface, MeanOfTheHighestBodyPerCell) {
  Simulation sim(small_box_settings(1e-4, 0.3));
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  const int shape = sim.add_shape(make_sphere_shape(0.01, 1200.0, m));
  // Two cells of 0.05 m: the first holds bodies at 0.10 and 0.12, the second one at 0.20; one body
  // below the cut-off height is ignored.
  for (const Vec3& x :
       {Vec3(0.01, 0.01, 0.10), Vec3(0.03, 0.02, 0.12), Vec3(0.07, 0.01, 0.20), Vec3(0.01, 0.07, -0.05)})
    sim.add_body(shape, x);
  EXPECT_NEAR(bed_surface_height_m(sim, 0.05), 0.5 * (0.125 + 0.205), 1e-12);
  EXPECT_NEAR(bed_surface_height_m(sim, 0.05, 0.15), 0.205, 1e-12);
  EXPECT_THROW(bed_surface_height_m(sim, 0.0), std::invalid_argument);
}

/// No gravity, no contacts: 8 mm spheres that drift straight down at set speeds (m/s).
void add_drifting_spheres(Simulation& sim, const std::vector<Vec3>& at, const std::vector<double>& speed) {
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  const int shape = sim.add_shape(make_sphere_shape(0.008, 1200.0, m));
  for (std::size_t i = 0; i < at.size(); ++i)
    sim.add_body(shape, at[i], Quat::Identity(), Vec3(0.0, 0.0, -speed[i]));
}

SimulationSettings without_gravity() {
  SimulationSettings settings = small_box_settings(1e-4, 0.3);
  settings.gravity_m_s2 = Vec3::Zero();
  return settings;
}

/// A layer one 8 mm bean thick at z = 0.2 m in a barrel of radius 75 mm; its window ends at 0.1 m.
MarkerLayer::Settings layer_at_0_2_m() {
  MarkerLayer::Settings s;
  s.z_min_m = 0.196;
  s.z_max_m = 0.204;
  s.wall_radius_m = 0.075;
  s.diameter_m = 0.008;
  s.end_z_m = 0.1;
  return s;
}

TEST(MarkerLayer, VelocitiesAndMassFlowIndexOfAKnownMotion) {
  // Faster at the axis than at the wall.
  Simulation sim(without_gravity());
  // At the wall (r = 0.070), at the axis (r = 0.003), in between (r = 0.04: in neither class), and
  // one outside the band (away from the others' paths: no collisions).
  add_drifting_spheres(sim,
                       {{0.070, 0.0, 0.2},
                        {0.0, -0.070, 0.2},
                        {0.003, 0.0, 0.2},
                        {0.04, 0.0, 0.2},
                        {0.0, 0.04, 0.2},
                        {-0.05, -0.05, 0.25}},
                       {0.01, 0.01, 0.05, 0.03, 0.03, 0.2});
  MarkerLayer layer(sim, layer_at_0_2_m());
  EXPECT_EQ(layer.result().n_tagged, 5u);
  for (int k = 0; k < 10; ++k) {
    sim.run_steps(100);
    layer.update(sim);
  }
  const MarkerLayer::Result r = layer.result();
  EXPECT_EQ(r.n_wall, 2u);
  EXPECT_EQ(r.n_center, 1u);
  EXPECT_NEAR(r.v_wall_m_s, 0.01, 1e-9);
  EXPECT_NEAR(r.v_center_m_s, 0.05, 1e-9);
  EXPECT_NEAR(r.mfi(), 0.2, 1e-7);
  EXPECT_FALSE(r.window_closed);
  // The window closes when the fastest marker passes the end height (0.1 m: after 2 s at 0.05 m/s),
  // and the velocities freeze there.
  for (int k = 0; k < 30; ++k) {
    sim.run_steps(1000);
    layer.update(sim);
  }
  EXPECT_TRUE(layer.result().window_closed);
  EXPECT_NEAR(layer.result().window_s, 2.0, 0.11);
  EXPECT_NEAR(layer.result().mfi(), 0.2, 1e-7);
  // One centre marker: its class has no spread, so the MFI has no standard error.
  EXPECT_NEAR(layer.result().v_wall_sd_m_s, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(layer.result().v_center_sd_m_s));
  EXPECT_TRUE(std::isnan(layer.result().mfi_standard_error()));
}

TEST(MarkerLayer, StandardErrorOfTheIndexFromTheMarkersSpread) {
  // Three wall markers at 0.010, 0.012 and 0.014 m/s, two centre ones at 0.050 and 0.060 (no
  // gravity, paths apart): the classes' sample sd are 0.002 and 0.005 sqrt(2) m/s, and
  // se = MFI sqrt((0.002^2 / 3) / 0.012^2 + (0.00707^2 / 2) / 0.055^2) = 0.0288822 at MFI 0.218182.
  Simulation sim(without_gravity());
  add_drifting_spheres(
      sim, {{0.070, 0.0, 0.2}, {0.0, -0.070, 0.2}, {-0.070, 0.0, 0.2}, {0.0, 0.005, 0.2}, {0.0, -0.005, 0.2}},
      {0.010, 0.012, 0.014, 0.050, 0.060});
  MarkerLayer layer(sim, layer_at_0_2_m());
  for (int k = 0; k < 5; ++k) {
    sim.run_steps(100);
    layer.update(sim);
  }
  const MarkerLayer::Result r = layer.result();
  ASSERT_EQ(r.n_wall, 3u);
  ASSERT_EQ(r.n_center, 2u);
  EXPECT_NEAR(r.v_wall_sd_m_s, 0.002, 1e-9);
  EXPECT_NEAR(r.v_center_sd_m_s, 0.005 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.mfi(), 0.012 / 0.055, 1e-7);
  EXPECT_NEAR(r.mfi_standard_error(), 0.0288822, 1e-6);
  // A wall class at rest on average (funnel flow's stagnant zone) still has an error: its spread
  // over the centre's speed, sqrt(0.001^2 / 4) / 0.05 = 0.01; a centre at rest has none.
  MarkerLayer::Result stagnant;
  stagnant.v_wall_m_s = 0.0;
  stagnant.v_wall_sd_m_s = 0.001;
  stagnant.n_wall = 4;
  stagnant.v_center_m_s = 0.05;
  stagnant.v_center_sd_m_s = 0.01;
  stagnant.n_center = 3;
  EXPECT_NEAR(stagnant.mfi_standard_error(), 0.01, 1e-12);
  stagnant.v_center_m_s = 0.0;
  EXPECT_TRUE(std::isnan(stagnant.mfi_standard_error()));
}

}  // namespace

// A discharge that starts slowly (quadratic), runs steadily at 0.4 kg/s through the middle and
// trails off: the 20-80 % window sees only the steady part, so the fit returns its slope to
// round-off, and a window that reaches into the start reads lower.
TEST(LoadCell, FlowRateIsTheSlopeOfTheSteadyWindow) {
  const double q = 0.4, total = 7.0, t_ramp = 1.0;  // ramp: m = q t^2 / (2 t_ramp), then steady
  const double m_ramp = 0.5 * q * t_ramp;
  std::vector<LoadCellSample> samples;
  for (int i = 0; i <= 4000; ++i) {
    const double t = 0.01 * i;
    double m = t < t_ramp ? 0.5 * q * t * t / t_ramp : m_ramp + q * (t - t_ramp);
    if (m > 0.9 * total) m = 0.9 * total + 0.1 * (m - 0.9 * total);  // slows near empty
    samples.push_back({t, std::min(m, total)});
  }
  EXPECT_NEAR(steady_flow_rate(samples, total), q, 1e-9);
  EXPECT_LT(steady_flow_rate(samples, total, 0.0, 0.8), q - 1e-3);
  EXPECT_EQ(steady_flow_rate({{0.0, 1.0}}, total), 0.0);  // one sample in the window: no slope
}

TEST(Progress, PhaseEtaCountsThePaceFromWhereThisProcessEnteredThePhase) {
  EXPECT_DOUBLE_EQ(phase_eta_s(10.0, 0.0, 0.25), 30.0);
  // Resumed at 50 %: 10 s took it to 60 %, so the remaining 40 % take 40 s (not 10 * 0.4 / 0.6).
  EXPECT_DOUBLE_EQ(phase_eta_s(10.0, 0.5, 0.6), 40.0);
  EXPECT_LT(phase_eta_s(10.0, 0.5, 0.5), 0.0);  // no progress yet: no estimate
}

TEST(Progress, ADischargeIsDoneByItsChargeOrItsTimeLimitWhicheverComesFirst) {
  // 7 kg at 0.1 kg/s would take 70 s; a 12 s limit ends it first: 6 s in it is half done, not 8.6 %.
  EXPECT_DOUBLE_EQ(discharge_fraction_done(0.6, 7.0, 6.0, 12.0), 0.5);
  EXPECT_DOUBLE_EQ(discharge_fraction_done(3.5, 7.0, 6.0, 120.0), 0.5);  // the charge first
  EXPECT_DOUBLE_EQ(discharge_fraction_done(0.0, 0.0, 0.0, 120.0), 0.0);
  EXPECT_DOUBLE_EQ(discharge_fraction_done(7.0, 7.0, 130.0, 120.0), 1.0);
}

}  // namespace silo::dem
