// Reproducibility: the same seed gives the same run, and so does any number of threads (every
// parallel loop writes only what it owns and sums in a fixed order).
#include "dem_test_support.hpp"

#include "silo/dem/insertion.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

namespace silo::dem {
namespace {

std::vector<double> rain_into_a_box(std::uint64_t seed, int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto settings = testing::small_box_settings(2e-5, 0.1);
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.138});
  const int w = sim.add_material(testing::acrylic());
  sim.set_interaction(m, m, {0.4, 0.3, 0.05});
  sim.set_interaction(m, w, {0.4, 0.27, 0.04});
  sim.add_wall(TriangleMeshWall("floor", testing::flat_square(0.1, 6), w));
  sim.add_wall(TriangleMeshWall("sides", testing::cylinder_inner_surface(0.04, 0.08, 24, 8), w));
  const int sphere = sim.add_shape(make_sphere_shape(0.008, 1200.0, m));
  const int clump = sim.add_shape(make_three_sphere_bean(0.0146, 0.0087, 0.0097, 1200.0, m));
  RainInsertionSettings fill;
  fill.region = {0.0, 0.0, 0.025, 0.04, 0.07};
  fill.rate_per_s = 4000;
  fill.target_count = 80;
  fill.seed = seed;
  RainInserter spheres(fill, sphere);
  fill.seed = seed + 1000;
  RainInserter clumps(fill, clump);
  for (int k = 0; k < 6000; ++k) {
    spheres.insert_due(sim);
    clumps.insert_due(sim);
    sim.step();
  }
  std::vector<double> state = testing::dynamic_state(sim);
  omp_set_num_threads(saved);
  return state;
}

TEST(Determinism, SameSeedSameRunAndThreadCountDoesNotMatter) {
  const auto a = rain_into_a_box(11, 2);
  const auto b = rain_into_a_box(11, 2);
  const auto one_thread = rain_into_a_box(11, 1);
  const auto other_seed = rain_into_a_box(12, 2);
  ASSERT_GT(a.size(), 160u * 7u);
  EXPECT_EQ(a, b);           // bitwise
  EXPECT_EQ(a, one_thread);  // bitwise, for 1 and 2 threads
  EXPECT_NE(a, other_seed);
}

}  // namespace
}  // namespace silo::dem
