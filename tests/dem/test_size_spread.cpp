// A size distribution: the classes' factors against their defining moments, and a fill drawn from
// several shapes (each class equally likely, the inserted mass the bodies' own, the fill's spread
// that of the classes), reproducible and kept by a checkpoint.
#include "dem_test_support.hpp"

#include "silo/dem/checkpoint.hpp"
#include "silo/dem/insertion.hpp"
#include "silo/dem/shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <vector>

namespace silo::dem {
namespace {

TEST(SizeClassFactors, HaveMeanOneAndTheStatedSdExactly) {
  for (const double s : {0.0, 0.05, 0.1, 0.3}) {
    const auto f = size_class_factors(s, 5);
    ASSERT_EQ(f.size(), 5u);
    const double mean = std::accumulate(f.begin(), f.end(), 0.0) / 5.0;
    double var = 0.0;
    for (const double x : f) var += (x - mean) * (x - mean);
    EXPECT_NEAR(mean, 1.0, 1e-14) << s;
    EXPECT_NEAR(std::sqrt(var / 5.0), s, 1e-12) << s;  // the classes' (population) sd
    for (std::size_t k = 1; k < 5; ++k) EXPECT_GE(f[k], f[k - 1]);
    EXPECT_DOUBLE_EQ(f[2], 1.0);  // the middle class is the mean bean
  }
  // The quantiles: at s = 0.1 the outer class is 1 + 0.1 z(0.9) / z_rms, z(0.9) = 1.28155.
  const double z1 = 1.2815516, z2 = 0.5244005, z_rms = std::sqrt((2 * z1 * z1 + 2 * z2 * z2) / 5.0);
  EXPECT_NEAR(size_class_factors(0.1, 5)[4], 1.0 + 0.1 * z1 / z_rms, 1e-6);
  EXPECT_EQ(size_class_factors(0.1, 1), std::vector<double>{1.0});
  EXPECT_THROW(size_class_factors(0.31, 5), std::invalid_argument);
  EXPECT_THROW(size_class_factors(-0.01, 5), std::invalid_argument);
  EXPECT_THROW(size_class_factors(0.1, 4), std::invalid_argument);
}

struct Fill {
  std::unique_ptr<Simulation> sim;
  std::vector<int> shapes;
  std::unique_ptr<RainInserter> inserter;
};

/// `count` spheres of 8 mm mean diameter at relative sd `s` rained into a wide, floorless region
/// (they only fall: placement is what is tested).
Fill rain(double s, std::uint64_t count, std::uint64_t seed) {
  Fill f;
  f.sim = std::make_unique<Simulation>(testing::small_box_settings(2e-5, 0.4));
  const int m = f.sim->add_material({"bean", 1200.0, 5e7, 0.138});
  f.sim->set_interaction(m, m, {0.4, 0.3, 0.05});
  for (const double x : size_class_factors(s, 5))
    f.shapes.push_back(f.sim->add_shape(make_sphere_shape(x * 0.008, 1200.0, m)));
  RainInsertionSettings settings;
  settings.region = {0.0, 0.0, 0.15, 0.0, 0.35};
  settings.rate_per_s = 1e7;  // all at once
  settings.target_count = count;
  settings.seed = seed;
  f.inserter = std::make_unique<RainInserter>(settings, f.shapes);
  for (int k = 0; k < 100 && !f.inserter->done(); ++k) {
    f.inserter->insert_due(*f.sim);
    f.sim->step();
  }
  return f;
}

TEST(SizeSpreadFill, DrawsEveryClassEquallyAndCountsEachBodysOwnMass) {
  const double s = 0.1;
  Fill f = rain(s, 2000, 5);
  ASSERT_EQ(f.inserter->inserted(), 2000u);
  ASSERT_EQ(f.sim->num_bodies(), 2000u);
  std::vector<int> per_class(5, 0);
  double mass = 0.0, sum_d = 0.0, sum_d2 = 0.0;
  for (std::size_t b = 0; b < f.sim->num_bodies(); ++b) {
    const int shape = f.sim->body_shape(b);
    const auto it = std::find(f.shapes.begin(), f.shapes.end(), shape);
    ASSERT_NE(it, f.shapes.end());
    ++per_class[std::size_t(it - f.shapes.begin())];
    mass += f.sim->shape(shape).mass_kg;
    const double d = 2.0 * f.sim->shape(shape).spheres.front().radius_m;
    sum_d += d;
    sum_d2 += d * d;
  }
  // Binomial(2000, 1/5): sd 17.9; 4 sd either way.
  for (const int n : per_class) EXPECT_NEAR(n, 400, 72);
  EXPECT_NEAR(f.inserter->inserted_mass_kg(), mass, 1e-12 * mass);
  const double mean_d = sum_d / 2000.0, sd_d = std::sqrt(sum_d2 / 2000.0 - mean_d * mean_d);
  EXPECT_NEAR(mean_d, 0.008, 0.008 * 0.01);
  EXPECT_NEAR(sd_d / mean_d, s, 0.01);
  // The mean mass the fill's target uses is the classes' mean (larger than the mean bean's: m ~ d^3).
  const double m0 = f.sim->shape(f.shapes[2]).mass_kg;
  EXPECT_GT(f.inserter->mean_body_mass_kg(*f.sim), m0 * (1.0 + 2.9 * s * s));
  EXPECT_LT(f.inserter->mean_body_mass_kg(*f.sim), m0 * (1.0 + 3.1 * s * s));
}

TEST(SizeSpreadFill, IsReproducibleFromTheSeedAndAnotherSeedDrawsOtherClasses) {
  Fill a = rain(0.1, 300, 9), b = rain(0.1, 300, 9), c = rain(0.1, 300, 10);
  std::vector<int> sa, sb, sc;
  for (std::size_t i = 0; i < 300; ++i) {
    sa.push_back(a.sim->body_shape(i));
    sb.push_back(b.sim->body_shape(i));
    sc.push_back(c.sim->body_shape(i));
  }
  EXPECT_EQ(sa, sb);
  EXPECT_NE(sa, sc);
}

TEST(SizeSpreadFill, CheckpointRefusesAnotherSetOfClasses) {
  Fill a = rain(0.1, 50, 3);
  std::stringstream bytes;
  {
    CheckpointWriter out(bytes);
    a.inserter->save_state(out);
  }
  Fill same = rain(0.1, 1, 3);
  {
    std::stringstream copy(bytes.str());
    CheckpointReader in(copy, "test");
    EXPECT_NO_THROW(same.inserter->load_state(in));
    EXPECT_EQ(same.inserter->inserted(), 50u);
  }
  // One shape where the checkpoint has five: refused.
  RainInsertionSettings settings;
  settings.target_count = 1;
  RainInserter single(settings, a.shapes.front());
  std::stringstream copy(bytes.str());
  CheckpointReader in(copy, "test");
  EXPECT_THROW(single.load_state(in), CheckpointError);
}

}  // namespace
}  // namespace silo::dem
