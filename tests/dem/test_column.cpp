// A settled column of beans in a cylinder: global equilibrium of the wall loads and Janssen's
// saturating wall pressure.
#include "dem_test_support.hpp"

#include "silo/dem/insertion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace silo::dem {
namespace {

TEST(SettledColumn, WallAndFloorCarryTheWeightAndThePressureSaturatesAsJanssen) {
  const double radius = 0.03, height = 0.40, d = 7.88e-3, r = 0.5 * d, rho = 1200.0;
  SimulationSettings settings;
  settings.time_step_s = 2e-5;
  settings.domain_min_m = Vec3(-radius - 0.01, -radius - 0.01, -0.01);
  settings.domain_max_m = Vec3(radius + 0.01, radius + 0.01, height + 0.01);
  Simulation sim(settings);
  const int m = sim.add_material({"bean", rho, 5e7, 0.138});
  const int w = sim.add_material(testing::acrylic());
  sim.set_interaction(m, m, {0.367, 0.3, 0.05});
  sim.set_interaction(m, w, {0.367, 0.5, 0.043});
  sim.add_wall(TriangleMeshWall("barrel", testing::cylinder_inner_surface(radius, height, 32, 40), w));
  sim.add_plane(testing::floor_plane(w));
  const int shape = sim.add_shape(make_sphere_shape(d, rho, m));

  // Rain-filled from above, as a silo is filled, then left to settle.
  RainInsertionSettings fill;
  fill.region = {0.0, 0.0, radius - r - 0.001, 0.22, 0.30};
  fill.rate_per_s = 4000.0;
  fill.target_count = 1000;
  fill.seed = 5;
  RainInserter rain(fill, shape);
  while (!rain.done()) {
    rain.insert_due(sim);
    sim.step();
  }
  for (int k = 0; k < 40000; ++k) {
    sim.step();
    if (k > 10000 && k % 500 == 0 && sim.kinetic_energy_J() / 1000.0 < 1e-8) break;
  }
  // Janssen's state needs the wall friction mobilised upwards on the beans, as when a filling
  // silo's contents settle along its wall. A poured bed ends in an arbitrary state of wall
  // friction (pouring from height even gives a floor load above the weight, the reverse Janssen
  // effect: here -0.06 N on the wall, 4.15 N on the floor for a 3.02 N bed), so the tube is pulled
  // up by 3 mm at 1 cm/s (Vanel and Clement, Eur. Phys. J. B 11, 1999), the bed rests, and the
  // loads are averaged over 0.1 s. Lowering the floor instead would stretch the bed vertically and
  // raise K towards the passive state; averaging during the pull (a dilating shear layer at the
  // wall) gives K = 1.05.
  sim.wall(0).set_velocity(Vec3(0, 0, 0.01));
  sim.run_steps(15000);
  sim.wall(0).set_velocity(Vec3::Zero());
  sim.run_steps(5000);
  sim.reset_wall_impulses();
  sim.run_steps(5000);
  const double window = sim.wall_impulse_window_s();
  const double weight = sim.total_mass_kg() * 9.81;
  Vec3 total = Vec3::Zero();
  for (const auto& e : sim.wall_impulses()) total += e.impulse_N_s / window;
  const Vec3 floor = sim.wall_impulses()[sim.plane_element(0)].impulse_N_s / window;
  const Vec3 wall = total - floor;
  // Vertical equilibrium: wall friction plus floor reaction carry the weight.
  EXPECT_NEAR(-(wall.z() + floor.z()), weight, 0.01 * weight);
  EXPECT_GT(-wall.z(), 0.1 * weight);  // the wall carries a real share (Janssen's arching)

  // Wall pressure and shear against depth, in bins of 2 cm of height (two rings of triangles).
  double top = 0.0;
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) top = std::max(top, sim.body_position(b).z() + r);
  const double bin_height = 0.02;
  const int bins = static_cast<int>(std::ceil(top / bin_height));
  std::vector<double> normal(bins, 0.0), shear(bins, 0.0), area(bins, 0.0);
  const TriangleMeshWall& barrel = sim.wall(0);
  for (std::size_t t = 0; t < barrel.num_triangles(); ++t) {
    const int bin = static_cast<int>(barrel.centroid(t).z() / bin_height);
    if (bin >= bins) continue;
    const Vec3 f = sim.wall_impulses()[sim.wall_element(0, t)].impulse_N_s / window;
    normal[bin] += -f.dot(barrel.face_normal(t));  // the beans push outwards
    shear[bin] += -f.z();                          // and drag the wall down
    area[bin] += barrel.area(t);
  }
  // Skip the bins at the floor and at the free surface.
  std::vector<double> depth, pressure;
  double sum_p = 0.0, sum_tau = 0.0;
  for (int b = 1; b < bins - 1; ++b) {
    depth.push_back(top - (b + 0.5) * bin_height);
    pressure.push_back(normal[b] / area[b]);
    sum_p += normal[b] / area[b];
    sum_tau += shear[b] / area[b];
  }
  const double mu_mobilised = sum_tau / sum_p;
  // Janssen's K by its definition, p_h / p_v, with the mean vertical stress at each bin from the
  // equilibrium of the slice above it: weight of the beans above minus the wall friction above.
  const double cross_section = pi * radius * radius;
  std::vector<double> vertical_stress(bins, 0.0);
  double k_sum = 0.0;
  int k_count = 0;
  for (int b = 1; b < bins - 1; ++b) {
    const double z = (b + 0.5) * bin_height;
    double weight_above = 0.0;
    for (std::size_t i = 0; i < sim.num_bodies(); ++i) {
      if (sim.body_position(i).z() > z) weight_above += sim.body_mass(i) * 9.81;
    }
    double friction_above = 0.5 * shear[b];
    for (int c = b + 1; c < bins; ++c) friction_above += shear[c];
    const double p_v = (weight_above - friction_above) / cross_section;
    vertical_stress[b] = p_v;
    k_sum += normal[b] / area[b] / p_v;
    ++k_count;
  }

  // The wall loads agree with the stress inside the bed. Love's formula, sigma = 1/V sum f (x) l
  // over the sphere pairs whose midpoint lies in a slice (wall contacts left out), gives the mean
  // horizontal stress next to the wall and the mean vertical stress across the slice: summed over
  // the slices they match the wall pressure and the equilibrium p_v within 15 % (a slice holds a
  // few hundred contacts; the missing wall-contact term is a few per cent).
  double sum_wall_p_h = 0.0, sum_love_h = 0.0, sum_love_v = 0.0, sum_p_v = 0.0, love_k = 0.0;
  for (int b = 1; b < bins - 1; ++b) {
    const double z_lo = b * bin_height, z_hi = (b + 1) * bin_height;
    Mat3 love = Mat3::Zero();
    sim.for_each_contact([&](std::size_t a, std::size_t c, const Vec3& f) {
      const Vec3 mid = 0.5 * (sim.sphere_position(a) + sim.sphere_position(c));
      if (mid.z() >= z_lo && mid.z() < z_hi)
        love += f * (sim.sphere_position(a) - sim.sphere_position(c)).transpose();
    });
    love /= cross_section * bin_height;
    sum_wall_p_h += normal[b] / area[b];
    sum_love_h += 0.5 * (love(0, 0) + love(1, 1));
    sum_love_v += love(2, 2);
    sum_p_v += vertical_stress[b];
    love_k += 0.5 * (love(0, 0) + love(1, 1)) / love(2, 2) / (bins - 2);
  }
  EXPECT_NEAR(sum_love_h, sum_wall_p_h, 0.15 * sum_wall_p_h);
  EXPECT_NEAR(sum_love_v, sum_p_v, 0.15 * sum_p_v);

  // Janssen (REFERENCE.md): p(z) = gamma R / (2 mu_w) (1 - exp(-z / z0)), z0 = R / (2 K mu_w), with
  // the bulk unit weight gamma of the bed and the friction the wall actually mobilises. One free
  // parameter, K, fitted by least squares over a fine grid.
  const double gamma = weight / (cross_section * top);
  const double p_janssen = gamma * radius / (2.0 * mu_mobilised);
  double best_k = 0.0, best_sse = 1e300;
  for (double k = 0.05; k < 3.0; k += 0.0005) {
    const double z0 = radius / (2.0 * k * mu_mobilised);
    double sse = 0.0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
      const double e = pressure[i] - p_janssen * (1.0 - std::exp(-depth[i] / z0));
      sse += e * e;
    }
    if (sse < best_sse) {
      best_sse = sse;
      best_k = k;
    }
  }
  double mean = 0.0, sst = 0.0;
  for (const double p : pressure) mean += p / static_cast<double>(pressure.size());
  for (const double p : pressure) sst += (p - mean) * (p - mean);
  const double r_squared = 1.0 - best_sse / sst;
  const double z0 = radius / (2.0 * best_k * mu_mobilised);
  std::printf(
      "column: top %.3f m, weight %.3f N, wall %.3f N, floor %.3f N; mu_w,mob %.3f, K %.3f, z0 %.3f m, "
      "p_inf %.0f Pa, R2 %.3f; mean p_h / p_v %.2f; in the bed (Love) K %.2f, sum p_h wall %.0f / bed %.0f "
      "Pa, "
      "sum p_v equilibrium %.0f / bed %.0f Pa\n",
      top, weight, -wall.z(), -floor.z(), mu_mobilised, best_k, z0, p_janssen, r_squared, k_sum / k_count,
      love_k, sum_wall_p_h, sum_love_h, sum_p_v, sum_love_v);
  EXPECT_GT(mu_mobilised, 0.1);  // the wall friction is mobilised upwards on the beans
  EXPECT_GT(r_squared, 0.5);     // Janssen's curve explains most of the scatter of the profile
  EXPECT_LT(z0, top);            // and the pressure saturates within the column
  // K lies between Rankine's active value for the beans' friction and the isotropic (fluid) 1.
  // This column gives K = 0.90 (p_h / p_v bin by bin 1.04, Love's K inside the bed 0.9-1.0), above
  // the 0.3-0.8 usually quoted for grains in wide silos: the poured, monodisperse sphere bed itself
  // is that isotropic; the wall merely reports it (checked above).
  const double phi = std::atan(0.3);
  EXPECT_GT(best_k, (1.0 - std::sin(phi)) / (1.0 + std::sin(phi)));
  EXPECT_LT(best_k, 1.0);
  EXPECT_NEAR(best_k, k_sum / k_count, 0.15);  // the fit and the direct ratio agree
}

}  // namespace
}  // namespace silo::dem
