// The reference silo's procedure as a user runs it, judged against physics: the settled bed
// carries its weight on the walls and presses on them as Janssen's form says; the quick preset
// empties at a rate that repeats from seed to seed and agrees with Beverloo's correlation.
//
// These runs take tens of seconds each (thousands of beans), so they sit apart from the command's
// fast tests (label `silo` in ctest).
#include "cli_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace silo_cli_test;

namespace {

constexpr double pi = 3.14159265358979323846;

/// Least-squares fit of Janssen's saturating form p(h) = p_inf (1 - exp(-h / z0)) to pressures at
/// depths h below the bed surface: p_inf is linear given z0, so z0 is scanned (1 mm steps).
struct JanssenFit {
  double p_inf = 0.0, z0 = 0.0, r_squared = 0.0, rms = 0.0;
};

JanssenFit fit_janssen(const std::vector<double>& h, const std::vector<double>& p) {
  double mean = 0.0;
  for (const double v : p) mean += v / static_cast<double>(p.size());
  double total = 0.0;
  for (const double v : p) total += (v - mean) * (v - mean);
  JanssenFit best;
  double best_residual = std::numeric_limits<double>::infinity();
  for (double z0 = 0.001; z0 < 2.0; z0 += 0.001) {
    double yy = 0.0, yp = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const double y = 1.0 - std::exp(-h[i] / z0);
      yy += y * y;
      yp += y * p[i];
    }
    const double p_inf = yp / yy;
    double residual = 0.0;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const double e = p[i] - p_inf * (1.0 - std::exp(-h[i] / z0));
      residual += e * e;
    }
    if (residual < best_residual) {
      best_residual = residual;
      best = {p_inf, z0, 1.0 - residual / total, std::sqrt(residual / static_cast<double>(h.size()))};
    }
  }
  return best;
}

/// Root-mean-square residual of the best straight line through the origin, p = a h: the
/// hydrostatic-like profile a bed without wall friction would show.
double linear_rms(const std::vector<double>& h, const std::vector<double>& p) {
  double hh = 0.0, hp = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    hh += h[i] * h[i];
    hp += h[i] * p[i];
  }
  double residual = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) residual += std::pow(p[i] - hp / hh * h[i], 2);
  return std::sqrt(residual / static_cast<double>(h.size()));
}

/// A column of the study's 12 % beans (measured bean-wall friction and restitution, the decks'
/// bean-bean values) in a narrow silo, 80 mm across and filled about 0.25 m deep: three barrel
/// diameters, enough for the wall pressure to level off. Only the settled bed is of interest: the
/// run stops 10 ms after the gate opens.
fs::path write_column_case(const fs::path& dir) {
  const fs::path deck = dir / "column.prm";
  std::ofstream out(deck);
  out << "subsection Geometry\n  set Barrel height = 0.25\n  set Barrel inner diameter = 0.08\n"
         "  set Orifice diameter = 0.03\nend\n"
         "subsection Bean\n  set Diameter = 0.00788\n  set Density = 1200\n  set Young's modulus = 2.9329e9\n"
         "  set Poisson's ratio = 0.138\nend\n"
         "subsection Particle-particle\n  set Restitution = 0.434\n  set Friction = 0.45\n"
         "  set Rolling friction = 0.05\nend\n"
         "subsection Particle-wall\n  set Restitution = 0.367\n  set Friction = 0.267\n"
         "  set Rolling friction = 0.043\nend\n"
         "subsection Integration\n  set Reduced Young's modulus = 5e7\nend\n"
         "subsection Procedure\n  set Fill count = 2600\n  set Insertion rate = 4000\n  set Rest time = 0.1\n"
         "  set Maximum settle time = 2\n  set Settled kinetic energy = 1e-7\n"
         "  set Maximum discharge time = 0.01\nend\n"
         "subsection Output\n  set Snapshot interval = 0\n  set Profile band height = 0.02\nend\n";
  return deck;
}

TEST_F(SiloCli, SettledBedCarriesItsWeightAndPressesAsJanssenSays) {
  const fs::path out = dir_ / "run";
  const Result r = run("dem " + write_column_case(dir_).string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read(out / "dem" / "summary.json"));
  ASSERT_TRUE(summary.contains("rest")) << summary.dump(2);
  ASSERT_TRUE(summary["settled"].get<bool>());
  const auto& rest = summary["rest"];

  // Global equilibrium of the resting bed: the walls and the gate carry its whole weight.
  const double weight = rest["bed_weight_N"].get<double>();
  EXPECT_NEAR(weight, summary["charge_kg"].get<double>() * 9.81, 1e-9 * weight);
  EXPECT_NEAR(rest["wall_support_z_N"].get<double>(), weight, 0.01 * weight);
  // A random packing of near-spheres: a solid fraction of 0.55-0.65 of the 1200 kg/m3 beans.
  const double bulk_density = rest["bulk_density_kg_m3"].get<double>();
  EXPECT_GT(bulk_density, 0.55 * 1200.0);
  EXPECT_LT(bulk_density, 0.65 * 1200.0);

  // The barrel's wall pressure against depth below the bed surface, over the bands wholly inside
  // the bed and at least a bean below its surface (the loose top layer is not a continuum).
  const double surface = rest["bed_surface_z_m"].get<double>();
  const double transition = 0.5 * (0.08 - 0.03) * std::tan(55.0 * pi / 180.0);
  std::vector<double> depth, pressure;
  double sum_shear = 0.0, sum_normal = 0.0, barrel_force_z = 0.0;
  double barrel_bottom = std::numeric_limits<double>::infinity();
  for (const auto& band : read_rows(out / "dem" / "rest_wall_profile.csv")) {
    if (band[2] != 0.0) continue;  // the hopper
    barrel_bottom = std::min(barrel_bottom, band[0]);
    barrel_force_z += band[6];
    sum_shear += band[5] * band[3];
    sum_normal += band[4] * band[3];
    if (band[1] > surface - 0.00788) continue;
    depth.push_back(surface - 0.5 * (band[0] + band[1]));
    pressure.push_back(band[4]);
  }
  ASSERT_GE(depth.size(), 8u);
  EXPECT_NEAR(barrel_bottom, transition, 1e-9);  // hopper and barrel bands meet at the transition

  // Bands run upwards from the transition: depth[0] is the deepest.
  // It rises with depth: the two deepest bands press several times harder than the two shallowest.
  const std::size_t n = pressure.size();
  EXPECT_GT(pressure[0] + pressure[1], 3.0 * (pressure[n - 1] + pressure[n - 2]));
  // And it levels off: Janssen's saturating form fits, bends within the bed (its decay length is
  // shorter than the bed is deep) and fits much better than the straight line of a bed without wall
  // friction.
  const JanssenFit fit = fit_janssen(depth, pressure);
  const double line_rms = linear_rms(depth, pressure);
  EXPECT_GT(fit.r_squared, 0.85);
  EXPECT_LT(fit.z0, depth[0]);
  EXPECT_LT(fit.rms, 0.7 * line_rms);
  // The wall friction never exceeds Coulomb's bound: a sum of contacts each within mu F_n.
  EXPECT_LT(std::abs(sum_shear), 0.267 * sum_normal);
  // The barrel's vertical load is what the friction drags down (the beans push it, no more).
  EXPECT_NEAR(-barrel_force_z, sum_shear, 1e-6 * std::abs(barrel_force_z) + 1e-9);

  // What the fit says, for the record (not asserted: the open question of the bed's K): with
  // z0 = R / (2 K mu_mob) and p_inf = gamma R / (2 mu_mob), K = p_inf / (gamma z0) and the wall
  // friction the fit implies is mu_mob = gamma R / (2 p_inf).
  const double gamma = bulk_density * 9.81;
  std::printf(
      "settled column: bulk density %.1f kg/m3, surface %.4f m, %zu bands; Janssen fit p_inf = %.1f Pa, "
      "z0 = %.4f m, R^2 = %.3f (line rms %.1f Pa, Janssen rms %.1f Pa); implied K = %.3f, "
      "mobilised wall friction = %.3f; barrel shear / pressure = %.3f\n",
      bulk_density, surface, depth.size(), fit.p_inf, fit.z0, fit.r_squared, line_rms, fit.rms,
      fit.p_inf / (gamma * fit.z0), gamma * 0.04 / (2.0 * fit.p_inf), sum_shear / sum_normal);
}

// The quick preset (the embedded default: 1500 beans of 12 %, 40 mm orifice) over three seeds.
TEST_F(SiloCli, QuickPresetEmptiesAtARepeatableRateNearBeverloo) {
  std::vector<double> rates;
  for (const int seed : {1, 2, 3}) {
    const fs::path out = dir_ / ("seed" + std::to_string(seed));
    const Result r = run("dem --seed " + std::to_string(seed) + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto summary = nlohmann::json::parse(read(out / "dem" / "summary.json"));
    const auto manifest = nlohmann::json::parse(read(out / "manifest.json"));
    EXPECT_EQ(manifest["seed"].get<int>(), seed);
    // Empties completely, bean for bean.
    EXPECT_TRUE(summary["emptied"].get<bool>()) << seed;
    EXPECT_FALSE(summary["jammed"].get<bool>()) << seed;
    EXPECT_EQ(summary["remaining_count"].get<int>(), 0) << seed;
    EXPECT_EQ(summary["n_particles"].get<int>(), 1500) << seed;
    EXPECT_EQ(summary["discharged_count"].get<int>(), 1500) << seed;
    // Beverloo, W = C rho_b sqrt(g) (D - k d)^(5/2) with the usual C = 0.58, k = 1.4 (REFERENCE.md)
    // and the bulk density of this run's own settled bed: within a factor two.
    const double rho_b = summary["rest"]["bulk_density_kg_m3"].get<double>();
    const double beverloo = 0.58 * rho_b * std::sqrt(9.81) * std::pow(0.040 - 1.4 * 0.00788, 2.5);
    const double rate = summary["flow_rate_kg_s"].get<double>();
    EXPECT_GT(rate, 0.5 * beverloo) << seed;
    EXPECT_LT(rate, 2.0 * beverloo) << seed;
    std::printf(
        "seed %d: flow rate %.4f kg/s, Beverloo %.4f kg/s (rho_b %.1f kg/m3), ratio %.3f, discharge %.3f s\n",
        seed, rate, beverloo, rho_b, rate / beverloo, summary["discharge_time_s"].get<double>());
    rates.push_back(rate);
  }
  double mean = 0.0, var = 0.0;
  for (const double w : rates) mean += w / static_cast<double>(rates.size());
  for (const double w : rates) var += (w - mean) * (w - mean) / static_cast<double>(rates.size() - 1);
  const double cv = std::sqrt(var) / mean;
  std::printf("quick preset over %zu seeds: mean flow rate %.4f kg/s, coefficient of variation %.4f\n",
              rates.size(), mean, cv);
  RecordProperty("flow_rate_cv", std::to_string(cv));
  EXPECT_LT(cv, 0.1);
}

}  // namespace
