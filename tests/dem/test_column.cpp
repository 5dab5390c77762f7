// A settled column of beans in a cylinder: global equilibrium of the wall loads and Janssen's
// saturating wall pressure.
#include "dem_test_support.hpp"

#include "silo/dem/insertion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace silo::dem {
namespace {

/// The wall loads of a resting column, averaged over the last impulse window, and what they say.
struct ColumnState {
  double top = 0.0, weight = 0.0, wall = 0.0, floor = 0.0;  // wall and floor: upward force on the beans
  double mu_mobilised = 0.0;                                // wall shear / wall pressure, summed over bins
  double k_fit = 0.0, z0 = 0.0, p_janssen = 0.0, r_squared = 0.0;
  double k_direct = 0.0;  // sum over the bins of p_h over that of p_v, p_v from the slice equilibrium
  double k_love = 0.0;    // mean over the bins of Love's horizontal / vertical stress inside the bed
  double sum_wall_p_h = 0.0, sum_love_h = 0.0, sum_p_v = 0.0, sum_love_v = 0.0;
};

ColumnState analyse(const Simulation& sim, double radius, double r) {
  ColumnState s;
  const double window = sim.wall_impulse_window_s();
  s.weight = sim.total_mass_kg() * 9.81;
  Vec3 total = Vec3::Zero();
  for (const auto& e : sim.wall_impulses()) total += e.impulse_N_s / window;
  const Vec3 floor = sim.wall_impulses()[sim.plane_element(0)].impulse_N_s / window;
  s.wall = -(total - floor).z();
  s.floor = -floor.z();

  // Wall pressure and shear against depth, in bins of 2 cm of height (two rings of triangles).
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) s.top = std::max(s.top, sim.body_position(b).z() + r);
  const double bin_height = 0.02;
  const int bins = static_cast<int>(std::ceil(s.top / bin_height));
  std::vector<double> normal(bins, 0.0), shear(bins, 0.0), area(bins, 0.0);
  const TriangleMeshWall& barrel = sim.wall(0);
  for (std::size_t t = 0; t < barrel.num_triangles(); ++t) {
    const int bin = static_cast<int>(std::floor(barrel.centroid(t).z() / bin_height));
    if (bin < 0 || bin >= bins) continue;
    const Vec3 f = sim.wall_impulses()[sim.wall_element(0, t)].impulse_N_s / window;
    normal[bin] += -f.dot(barrel.face_normal(t));  // the beans push outwards
    shear[bin] += -f.z();                          // and drag the wall down
    area[bin] += barrel.area(t);
  }
  // Skip the bins at the floor and at the free surface. Janssen's K by its definition, p_h / p_v,
  // with the mean vertical stress at each bin from the equilibrium of the slice above it: weight of
  // the beans above minus the wall friction above. Love's formula, sigma = 1/V sum f (x) l over the
  // sphere pairs whose midpoint lies in a slice, gives the mean stress inside the bed (k_love). The
  // slice's whole mean stress also holds its wall contacts: a normal force F at branch length r
  // adds F r n n^T, i.e. (r / 2) (total normal force) / V to the mean horizontal stress, which is
  // p_h r / R, 13 % of the wall pressure.
  const double cross_section = pi * radius * radius;
  std::vector<double> depth, pressure;
  double sum_tau = 0.0;
  for (int b = 1; b < bins - 1; ++b) {
    const double z_lo = b * bin_height, z_hi = (b + 1) * bin_height, z = 0.5 * (z_lo + z_hi);
    const double p_h = normal[b] / area[b];
    depth.push_back(s.top - z);
    pressure.push_back(p_h);
    s.sum_wall_p_h += p_h;
    sum_tau += shear[b] / area[b];
    double weight_above = 0.0;
    for (std::size_t i = 0; i < sim.num_bodies(); ++i) {
      if (sim.body_position(i).z() > z) weight_above += sim.body_mass(i) * 9.81;
    }
    double friction_above = 0.5 * shear[b];
    for (int c = b + 1; c < bins; ++c) friction_above += shear[c];
    const double p_v = (weight_above - friction_above) / cross_section;
    s.sum_p_v += p_v;
    Mat3 love = Mat3::Zero();
    sim.for_each_contact([&](std::size_t a, std::size_t c, const Vec3& f) {
      const Vec3 mid = 0.5 * (sim.sphere_position(a) + sim.sphere_position(c));
      if (mid.z() >= z_lo && mid.z() < z_hi)
        love += f * (sim.sphere_position(a) - sim.sphere_position(c)).transpose();
    });
    love /= cross_section * bin_height;
    s.sum_love_h += 0.5 * (love(0, 0) + love(1, 1)) + 0.5 * r * normal[b] / (cross_section * bin_height);
    s.sum_love_v += love(2, 2);
    s.k_love += 0.5 * (love(0, 0) + love(1, 1)) / love(2, 2) / (bins - 2);
  }
  s.mu_mobilised = sum_tau / s.sum_wall_p_h;
  s.k_direct = s.sum_wall_p_h / s.sum_p_v;  // weighted by the load: the deep bins count most, as in the fit

  // Janssen (REFERENCE.md): p(z) = gamma R / (2 mu_w) (1 - exp(-z / z0)), z0 = R / (2 K mu_w), with
  // the bulk unit weight gamma of the bed and the friction the wall actually mobilises. One free
  // parameter, K, fitted by least squares over a fine grid.
  if (s.mu_mobilised <= 0.0) return s;  // friction pointing down on the beans: no Janssen state
  const double gamma = s.weight / (cross_section * s.top);
  s.p_janssen = gamma * radius / (2.0 * s.mu_mobilised);
  double best_sse = 1e300;
  for (double k = 0.05; k < 3.0; k += 0.0005) {
    const double z0 = radius / (2.0 * k * s.mu_mobilised);
    double sse = 0.0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
      const double e = pressure[i] - s.p_janssen * (1.0 - std::exp(-depth[i] / z0));
      sse += e * e;
    }
    if (sse < best_sse) {
      best_sse = sse;
      s.k_fit = k;
    }
  }
  double mean = 0.0, sst = 0.0;
  for (const double p : pressure) mean += p / static_cast<double>(pressure.size());
  for (const double p : pressure) sst += (p - mean) * (p - mean);
  s.r_squared = 1.0 - best_sse / sst;
  s.z0 = radius / (2.0 * s.k_fit * s.mu_mobilised);
  return s;
}

void print(const char* label, const ColumnState& s) {
  std::printf(
      "column %s: top %.3f m, weight %.3f N, wall %.3f N, floor %.3f N; mu_w,mob %.3f, K %.3f, z0 %.3f m, "
      "p_inf %.0f Pa, R2 %.3f; sum p_h / sum p_v %.2f; in the bed (Love) K %.2f; "
      "sum p_h wall %.0f / Love %.0f Pa, sum p_v equilibrium %.0f / Love %.0f Pa\n",
      label, s.top, s.weight, s.wall, s.floor, s.mu_mobilised, s.k_fit, s.z0, s.p_janssen, s.r_squared,
      s.k_direct, s.k_love, s.sum_wall_p_h, s.sum_love_h, s.sum_p_v, s.sum_love_v);
}

void expect_consistent(const ColumnState& s) {
  // Vertical equilibrium: wall friction plus floor reaction carry the weight.
  EXPECT_NEAR(s.wall + s.floor, s.weight, 0.01 * s.weight);
  // The wall loads agree with the stress inside the bed: summed over the slices, Love's mean
  // horizontal stress (wall contacts included) matches the wall pressure and Love's vertical stress
  // the equilibrium p_v, within 5 %: a slice holds a few hundred contacts, seen in one step, against
  // wall loads averaged over 0.1 s. Measured: 0.1 % and 0.3 % as filled, 1.4 % and 0.3 % after the
  // pull (without the wall-contact term the horizontal sum falls 12-13 % short).
  EXPECT_NEAR(s.sum_love_h, s.sum_wall_p_h, 0.05 * s.sum_wall_p_h);
  EXPECT_NEAR(s.sum_love_v, s.sum_p_v, 0.05 * s.sum_p_v);
  EXPECT_GT(s.r_squared, 0.5);   // Janssen's curve explains most of the scatter of the profile
  EXPECT_LT(s.z0, s.top / 2.0);  // and the pressure levels off: the bed is two z0 deep or more
  // The fit and the direct stress ratio agree within 0.2. Here the ratio reads 0.09-0.17 above the
  // fit (seeds 5-9; 0.08-0.11 after the pull): in a tube 7.6 beans across the mobilised wall friction varies
  // with depth (0.07 in the bin at the floor, 0.14-0.22 above), which a one-K, one-mu curve cannot follow. In
  // the decks' 150 mm barrel the two agree within 0.06 (bench/paper-janssen-k).
  EXPECT_NEAR(s.k_fit, s.k_direct, 0.2);
}

TEST(SettledColumn, WallAndFloorCarryTheWeightAndThePressureSaturatesAsJanssen) {
  const double radius = 0.03, height = 0.50, d = 7.88e-3, r = 0.5 * d, rho = 1200.0;
  SimulationSettings settings;
  settings.time_step_s = 2e-5;
  settings.domain_min_m = Vec3(-radius - 0.01, -radius - 0.01, -0.01);
  settings.domain_max_m = Vec3(radius + 0.01, radius + 0.01, height + 0.01);
  Simulation sim(settings);
  const int m = sim.add_material({"bean", rho, 5e7, 0.138});
  const int w = sim.add_material(testing::acrylic());
  // Bean on bean: the study measured no friction between beans. Boac, Casada, Maghirang and Harner
  // (Trans. ASABE 53(4), 1201, 2010) calibrated a single-sphere soybean on bulk density and angle
  // of repose: static friction 0.45, rolling friction 0.05 (the 0.3 of the reference deck is a
  // guess). Bean on acrylic: the study's 12 % row (friction 0.267, rolling friction 0.043); this
  // test once used 0.5, which is no row of the study's.
  sim.set_interaction(m, m, {0.367, 0.45, 0.05});
  const double mu_wall = 0.267;
  sim.set_interaction(m, w, {0.367, mu_wall, 0.043});
  // Rings of 1 cm: two to a 2 cm bin of the profile.
  sim.add_wall(TriangleMeshWall("barrel", testing::cylinder_inner_surface(radius, height, 32, 50), w));
  sim.add_plane(testing::floor_plane(w));
  const int shape = sim.add_shape(make_sphere_shape(d, rho, m));

  // Filled gently, layer on layer: batches of 35 beans released at rest in a 2 cm slab that starts
  // 1 cm above the free surface (estimated from the count inserted and a packing fraction of 0.55;
  // the bed's is 0.52-0.55), at 1000 beans/s (0.31 kg/s, a hand pour). The beans land at 0.4-0.8
  // m/s, each layer is then loaded by the ones above it, and the bed settles against the wall,
  // which mobilises the wall friction upwards as in a filling silo: the normally consolidated state
  // in which EN 1991-4's test measures K, on a sample poured without compaction and then loaded.
  // Raining the beans from 0.22-0.30 m at 1 m/s instead (2.4 m/s impacts, the previous form of this
  // test) compacts them (packing fraction 0.56-0.58 with bean friction 0.3) and locks in a nearly
  // isotropic stress (in a column of 1000 beans): p_h / p_v 0.93-0.95 as filled, K 0.93-1.0. At
  // 4000 beans/s the impacts even push with more than the weight, so the floor ends with 4.0-4.1 N
  // for a 3.02 N bed and the wall friction points down on the beans (the reverse Janssen effect).
  const double cross_section = pi * radius * radius, bean_volume = pi / 6.0 * d * d * d;
  // 2500 beans, a bed 0.43 m deep: three decay lengths z0 (0.12-0.14 m), so the fit sees the
  // pressure level off. With 1000 beans (0.17 m, 1.3 z0) the profile barely bends and K and z0
  // trade against each other in the fit.
  const std::uint64_t count = 2500, batch = 35;
  for (std::uint64_t b = 0; sim.num_bodies() < count; ++b) {
    const double surface = static_cast<double>(sim.num_bodies()) * bean_volume / (0.55 * cross_section);
    RainInsertionSettings fill;
    fill.region = {0.0, 0.0, radius - r - 0.001, surface + 0.01 + r, surface + 0.03 + r};
    fill.rate_per_s = 1000.0;
    fill.target_count = std::min(batch, count - sim.num_bodies());
    fill.initial_velocity_m_s = Vec3::Zero();
    fill.seed = 5 + 1000 * b;
    RainInserter rain(fill, shape);
    while (!rain.done()) {
      rain.insert_due(sim);
      sim.step();
    }
  }
  for (int k = 0; k < 40000; ++k) {
    sim.step();
    if (k > 10000 && k % 500 == 0 && sim.kinetic_energy_J() / 1000.0 < 1e-8) break;
  }
  sim.reset_wall_impulses();
  sim.run_steps(5000);  // loads averaged over 0.1 s
  const ColumnState filled = analyse(sim, radius, r);
  print("as filled", filled);

  // Then the tube is pulled up by 0.5 mm at 1 cm/s (Vanel and Clement, Eur. Phys. J. B 11, 1999),
  // the bed rests 0.1 s, and the loads are averaged over 0.1 s. The pull takes the wall friction
  // close to its Coulomb bound (mu_w,mob 0.22 of 0.267: the spheres at the wall partly roll), and it
  // also unloads the bed: the wall takes an eighth of the weight off the floor and p_v falls more
  // than p_h, as in an overconsolidated soil (K_OC = K0 OCR^sin(phi)), so K rises.
  sim.wall(0).set_velocity(Vec3(0, 0, 0.01));
  sim.run_steps(2500);
  sim.wall(0).set_velocity(Vec3::Zero());
  sim.run_steps(5000);
  sim.reset_wall_impulses();
  sim.run_steps(5000);
  const ColumnState pulled = analyse(sim, radius, r);
  print("tube pulled 0.5 mm", pulled);

  // As filled: the wall carries a real share of the weight (Janssen's arching) with the friction
  // mobilised upwards by the bed's own settlement (mu_w,mob 0.17), two thirds of its bound.
  expect_consistent(filled);
  EXPECT_GT(filled.wall, 0.5 * filled.weight);
  EXPECT_GT(filled.mu_mobilised, 0.05);
  // Janssen's K as fitted, within the 0.3-0.8 of grains in silos. Measured here K = 0.685 (seeds
  // 5-9 of this fill: 0.685-0.72) and sum p_h / sum p_v 0.81 (0.79-0.86); the 7 kg beds of the
  // paper decks in the 150 mm barrel fit 0.57-0.70, with a ratio of 0.57-0.73
  // (bench/paper-janssen-k). Both lie at or above EN 1991-4's 1.1 (1 - sin phi_i) = 0.57 for soybeans
  // (phi_i 27-32 deg, Kibar, Int. Agrophys. 22, 2008): spheres roll where beans interlock, and
  // rolling friction 0.05 stands in for only part of the shape. The ratio stays below 0.9, short of
  // the isotropic state that raining the beans in from 0.2-0.3 m locks in (0.93-1.0 in this tube).
  EXPECT_GT(filled.k_fit, 0.3);
  EXPECT_LT(filled.k_fit, 0.8);
  EXPECT_LT(filled.k_direct, 0.9);

  // After the pull: the same equilibrium and agreement with the bed, the wall friction near its
  // bound (never past it), and a higher K from the unloading: here K 0.76 (seeds 5-9: 0.74-0.80).
  expect_consistent(pulled);
  EXPECT_GT(pulled.mu_mobilised, 0.75 * mu_wall);
  EXPECT_LT(pulled.mu_mobilised, mu_wall);
  EXPECT_GT(pulled.k_fit, filled.k_fit);
}

}  // namespace
}  // namespace silo::dem
