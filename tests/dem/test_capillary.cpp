// Capillary cohesion (contact/capillary_bridge.hpp): the bridge force against Rabinovich's closed
// form in its original algebra, the overlap two bridged beans settle to, the kinetic energy a
// separating pair gives up to the bridge, and the hysteresis of a bridge that forms only on contact.
#include "dem_test_support.hpp"

#include "silo/dem/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace silo::dem {
namespace {

constexpr double diameter = 0.008, density = 1200.0, youngs = 5e7, poisson = 0.3;
constexpr double volume = 1e-10;  // 0.1 microlitre per bridge
constexpr double gamma_water = 0.072;

InteractionProperties wet(double restitution, double v = volume, double gamma = gamma_water,
                          double theta = 0.0) {
  InteractionProperties i{restitution, 0.3, 0.0};
  i.liquid_bridge_volume_m3 = v;
  i.surface_tension_N_m = gamma;
  i.contact_angle_rad = theta;
  return i;
}

/// Two beans on the x axis, no gravity, the given pair interaction; a time step of 1 % of the
/// Rayleigh step.
struct Pair {
  std::unique_ptr<Simulation> sim;
  explicit Pair(const InteractionProperties& interaction, double gap_m, double closing_speed_m_s) {
    auto settings =
        testing::small_box_settings(0.01 * rayleigh_time_step(0.5 * diameter, density, youngs, poisson));
    settings.gravity_m_s2 = Vec3::Zero();
    sim = std::make_unique<Simulation>(settings);
    const int m = sim->add_material({"bean", density, youngs, poisson});
    sim->set_interaction(m, m, interaction);
    const int shape = sim->add_shape(make_sphere_shape(diameter, density, m));
    const double half = 0.5 * (diameter + gap_m);
    sim->add_body(shape, Vec3(-half, 0, 0), Quat::Identity(), Vec3(0.5 * closing_speed_m_s, 0, 0));
    sim->add_body(shape, Vec3(half, 0, 0), Quat::Identity(), Vec3(-0.5 * closing_speed_m_s, 0, 0));
  }
  double distance() const { return (sim->body_position(1) - sim->body_position(0)).norm(); }
  double separating_speed() const { return sim->body_velocity(1).x() - sim->body_velocity(0).x(); }
};

double bean_mass() { return density * pi / 6.0 * diameter * diameter * diameter; }

TEST(CapillaryBridge, ForceIsRabinovichsClosedFormAndRupturesAtLiansGap) {
  const MaterialProperties bean{"bean", density, youngs, poisson};
  const double theta = 0.3;
  const PairCoefficients c = make_pair_coefficients(bean, bean, wet(0.5, volume, gamma_water, theta));
  const double r_star = 0.25 * diameter;  // r r / (r + r)
  const double derjaguin = 2.0 * r_star;  // R = 2 R*: the bean's radius for two equal beans
  const double at_contact = 2.0 * pi * derjaguin * gamma_water * std::cos(theta);
  EXPECT_NEAR(CapillaryBridge::force_N(0.0, r_star, c), at_contact, 1e-15);
  EXPECT_NEAR(CapillaryBridge::force_N(-1e-6, r_star, c), at_contact, 1e-15);  // through the overlap
  double previous = at_contact;
  for (const double gap : {1e-7, 1e-6, 1e-5, 1e-4, 3e-4}) {
    // Rabinovich et al. (2005), eq. 7 as printed: the half-width of the meniscus d_sp first.
    const double d_sp = 0.5 * gap * (-1.0 + std::sqrt(1.0 + 2.0 * volume / (pi * derjaguin * gap * gap)));
    const double expected = at_contact / (1.0 + gap / (2.0 * d_sp));
    const double f = CapillaryBridge::force_N(gap, r_star, c);
    EXPECT_NEAR(f, expected, 1e-10 * expected) << "gap " << gap;
    EXPECT_LT(f, previous) << "gap " << gap;
    previous = f;
  }
  EXPECT_NEAR(c.rupture_distance_m, (1.0 + 0.5 * theta) * std::cbrt(volume), 1e-18);
  // Dry: no force, no rupture gap; impossible inputs refused.
  const PairCoefficients dry = make_pair_coefficients(bean, bean, {0.5, 0.3, 0.0});
  EXPECT_EQ(CapillaryBridge::force_N(0.0, r_star, dry), 0.0);
  EXPECT_EQ(dry.rupture_distance_m, 0.0);
  EXPECT_THROW(make_pair_coefficients(bean, bean, wet(0.5, -1e-10)), std::invalid_argument);
  EXPECT_THROW(make_pair_coefficients(bean, bean, wet(0.5, volume, gamma_water, 0.5 * pi)),
               std::invalid_argument);
}

TEST(CapillaryBridge, TwoBridgedBeansSettleToTheHertzOverlapThatBalancesTheBridge) {
  // Touching at rest (a 1 nm overlap forms the bridge); the damped contact settles where the Hertz
  // force equals the bridge's: 4/3 E* sqrt(R*) delta^(3/2) = 2 pi R gamma.
  Pair pair(wet(0.3), -1e-9, 0.0);
  pair.sim->run_steps(60000);
  const double e_star = youngs / (2.0 * (1.0 - poisson * poisson));
  const double r_star = 0.25 * diameter;
  const double f_bridge = 2.0 * pi * (2.0 * r_star) * gamma_water;
  const double expected = std::pow(3.0 * f_bridge / (4.0 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
  EXPECT_NEAR(diameter - pair.distance(), expected, 1e-3 * expected);
  EXPECT_NEAR(pair.separating_speed(), 0.0, 1e-6);
  // Dry, the same start stays at its 1 nm (the contact's only force is the tiny repulsion).
  Pair dry({0.3, 0.3, 0.0}, -1e-9, 0.0);
  dry.sim->run_steps(60000);
  EXPECT_LT(diameter - dry.distance(), 1e-9);
}

TEST(CapillaryBridge, ASeparatingPairGivesUpTheBridgesWorkOfRupture) {
  const MaterialProperties bean{"bean", density, youngs, poisson};
  const PairCoefficients c = make_pair_coefficients(bean, bean, wet(1.0));
  const double r_star = 0.25 * diameter;
  // W = integral of F over the gap from 0 to the rupture (Simpson, 20,000 intervals).
  const int n = 20000;
  const double h = c.rupture_distance_m / n;
  double work =
      CapillaryBridge::force_N(0.0, r_star, c) + CapillaryBridge::force_N(c.rupture_distance_m, r_star, c);
  for (int i = 1; i < n; ++i) work += (i % 2 == 1 ? 4.0 : 2.0) * CapillaryBridge::force_N(i * h, r_star, c);
  work *= h / 3.0;
  const double reduced_mass = 0.5 * bean_mass();
  // Just touching and moving apart at v0, with no damping (e = 1): after the rupture the pair
  // moves apart at sqrt(v0^2 - 2 W / m*).
  const double v0 = std::sqrt(4.0 * 2.0 * work / reduced_mass);  // kinetic energy 4 W
  Pair pair(wet(1.0), -1e-9, -v0);
  while (pair.distance() < diameter + 2.0 * c.rupture_distance_m) pair.sim->step();
  const double expected = std::sqrt(v0 * v0 - 2.0 * work / reduced_mass);
  EXPECT_NEAR(pair.separating_speed(), expected, 2e-3 * expected) << "dry would keep " << v0;
  // With less kinetic energy than W the bridge holds the pair: it turns back before the rupture.
  Pair bound(wet(1.0), -1e-9, -0.9 * std::sqrt(2.0 * work / reduced_mass));
  bool turned = false;
  for (int i = 0; i < 400000 && !turned; ++i) {
    bound.sim->step();
    turned = bound.separating_speed() < 0.0;
  }
  EXPECT_TRUE(turned);
  EXPECT_LT(bound.distance(), diameter + c.rupture_distance_m);
}

TEST(CapillaryBridge, BeansThatHaveNotTouchedFeelNoBridge) {
  const MaterialProperties bean{"bean", density, youngs, poisson};
  const double rupture = make_pair_coefficients(bean, bean, wet(1.0)).rupture_distance_m;
  // Approaching from half the rupture gap: nothing acts until they touch.
  const double v = 0.01;
  Pair pair(wet(1.0), 0.5 * rupture, v);
  while (pair.distance() > diameter + 1e-7) {
    pair.sim->step();
    ASSERT_EQ(pair.separating_speed(), -v) << "a force acted at distance " << pair.distance();
  }
}

}  // namespace
}  // namespace silo::dem
