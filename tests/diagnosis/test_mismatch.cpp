// Locating mismatches: windows and rates against closed forms, the noise estimate against a known
// noise, and the verdicts on synthetic discharges with a known difference (and with none).
#include "silo/diagnosis/mismatch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace silo::diagnosis;

namespace {

struct Discharge {
  double flow_rate_kg_s = 0.4;
  double charge_kg = 7.0;
  double mass_noise_kg = 0.0;  ///< load cell sample noise (sd)
  double pressure_noise_Pa = 0.0;
  double dead_time_s = 0.0;  ///< the flow starts this late after the gate opened
  std::vector<double> pressure_Pa = {900.0, 1050.0, 600.0, 280.0, 50.0};  ///< A-E, steady
};

/// A linear discharge (sampled every 0.05 s, a plateau after it), five sensors at constant means,
/// white noise on both instruments.
Observation make(const Discharge& d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  Observation o;
  const double end_s = d.charge_kg / d.flow_rate_kg_s + 3.0;
  for (double t = 0.0; t <= end_s; t += 0.05) {
    o.time_s.push_back(t);
    o.mass_kg.push_back(std::min(d.flow_rate_kg_s * std::max(t - d.dead_time_s, 0.0), d.charge_kg) +
                        d.mass_noise_kg * unit(rng));
  }
  o.sensors = {"A", "B", "C", "D", "E"};
  o.pressure_time_s = o.time_s;
  o.pressure_Pa.resize(5);
  for (std::size_t k = 0; k < 5; ++k)
    for (std::size_t i = 0; i < o.time_s.size(); ++i)
      o.pressure_Pa[k].push_back(d.pressure_Pa[k] + d.pressure_noise_Pa * unit(rng));
  o.jammed = false;
  return o;
}

/// n seeds whose flow rate and pressures scatter by 1 % (the DEM's seed-to-seed scatter).
std::vector<Observation> seeds(const Discharge& d, int n, unsigned first_seed) {
  std::vector<Observation> out;
  std::mt19937_64 rng(first_seed);
  std::normal_distribution<double> scatter(1.0, 0.01);
  for (int i = 0; i < n; ++i) {
    Discharge s = d;
    s.flow_rate_kg_s *= scatter(rng);
    for (double& p : s.pressure_Pa) p *= scatter(rng);
    out.push_back(make(s, first_seed + 100u + unsigned(i)));
  }
  return out;
}

const Mismatch* find(const std::vector<Mismatch>& ms, const std::string& channel, const std::string& window) {
  for (const auto& m : ms)
    if (m.channel == channel && m.window == window) return &m;
  return nullptr;
}

int significant_count(const std::vector<Mismatch>& ms) {
  int n = 0;
  for (const auto& m : ms) n += m.significant ? 1 : 0;
  return n;
}

}  // namespace

TEST(DischargeWindows, AreTheFractionsOfALinearDischargeInClosedForm) {
  const Observation o = make({}, 1);
  const auto windows = discharge_windows(o, 0.2);
  ASSERT_EQ(windows.size(), 4u);
  // m = 0.4 t up to 7 kg: fraction f is reached at f 7 / 0.4 s.
  EXPECT_EQ(windows[0].name, "start-up");
  EXPECT_NEAR(windows[0].end_s, 0.10 * 17.5, 1e-9);
  EXPECT_EQ(windows[1].name, "steady");
  EXPECT_NEAR(windows[1].begin_s, 0.20 * 17.5, 1e-9);
  EXPECT_NEAR(windows[1].end_s, 0.80 * 17.5, 1e-9);
  EXPECT_EQ(windows[2].name, "barrel-empty");
  EXPECT_NEAR(windows[2].begin_s, 0.75 * 17.5, 1e-9);
  EXPECT_NEAR(windows[2].end_s, 0.85 * 17.5, 1e-9);
  EXPECT_EQ(windows[3].name, "end");
  EXPECT_NEAR(windows[3].end_s, 0.995 * 17.5, 1e-9);
  EXPECT_EQ(discharge_windows(o, std::nullopt).size(), 3u);
  EXPECT_NEAR(*flow_rate_over(o, windows[1].begin_s, windows[1].end_s), 0.4, 1e-12);
}

TEST(SampleNoise, RecoversTheSdOfWhiteNoiseOnASmoothSignal) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) v.push_back(0.4 * 0.01 * i + 0.2 * std::sin(0.001 * i) + noise(rng));
  EXPECT_NEAR(sample_noise_sd(v), 0.003, 0.00015);
  EXPECT_NEAR(normal_quantile_upper(0.025), 1.959964, 1e-6);
  EXPECT_NEAR(normal_quantile_upper(0.5), 0.0, 1e-12);
}

TEST(LocateMismatches, FindsNothingWhereTheRigIsAnotherSeedOfTheSameModel) {
  Discharge d;
  d.mass_noise_kg = 0.005;
  d.pressure_noise_Pa = 30.0;
  const auto sims = seeds(d, 4, 10);
  const auto rig = seeds(d, 1, 50).front();
  LocateOptions options;
  options.hopper_mass_fraction = 0.2;
  const auto ms = locate_mismatches(rig, sims, options);
  EXPECT_GE(ms.size(), 20u);  // flow rate and five sensors in four windows, time, jam
  EXPECT_EQ(significant_count(ms), 0) << ms.front().description;
}

TEST(LocateMismatches, NamesALowFlowRateInWordsAndNumbers) {
  Discharge d;
  d.mass_noise_kg = 0.005;
  const auto sims = seeds(d, 3, 10);
  Discharge slow = d;
  slow.flow_rate_kg_s = 0.4 * 0.78;
  const auto ms = locate_mismatches(make(slow, 77), sims);
  const Mismatch* m = find(ms, "flow_rate", "steady");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->significant);
  EXPECT_LT(m->z, -3.0);
  EXPECT_NEAR(m->measured, 0.312, 0.002);
  EXPECT_NE(m->description.find("flow rate 22 % low during steady discharge"), std::string::npos)
      << m->description;
  const Mismatch* t = find(ms, "discharge_time", "whole");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->significant);
  EXPECT_NE(t->description.find("long"), std::string::npos);
  // The sensors read the same: none of them is blamed.
  for (const auto& x : ms)
    if (x.channel.rfind("wall_pressure_", 0) == 0) {
      EXPECT_FALSE(x.significant) << x.description;
    }
}

TEST(LocateMismatches, TimesTheOnsetOfTheFlowAndNamesALateStart) {
  // A flow of 0.4 kg/s has 5 % of its 7 kg out at 0.875 s; started 0.3 s late, at 1.175 s, with the
  // same rate: only the onset (and the discharge time, which carries the delay) part.
  Discharge d;
  d.mass_noise_kg = 0.005;
  const auto sims = seeds(d, 3, 10);
  Discharge late = d;
  late.dead_time_s = 0.3;
  const auto ms = locate_mismatches(make(late, 77), sims);
  const Mismatch* onset = find(ms, "onset", "start-up");
  ASSERT_NE(onset, nullptr);
  // (The envelope of a noisy reading crosses a little early: 5 g of noise at 0.4 kg/s is 12 ms.)
  EXPECT_NEAR(onset->measured, 0.875 + 0.3, 0.03);
  EXPECT_NEAR(onset->simulated, 0.875, 0.03);
  EXPECT_EQ(onset->unit, "s");
  EXPECT_TRUE(onset->significant) << onset->description;
  EXPECT_NE(onset->description.find("the flow starts 2"), std::string::npos) << onset->description;
  EXPECT_NE(onset->description.find(" ms late: 5 % of the charge out at 1.1"), std::string::npos)
      << onset->description;
  const Mismatch* rate = find(ms, "flow_rate", "steady");
  ASSERT_NE(rate, nullptr);
  EXPECT_FALSE(rate->significant) << rate->description;
  // And no onset where the rig started with the simulation.
  const auto same = locate_mismatches(make(d, 78), sims);
  ASSERT_NE(find(same, "onset", "start-up"), nullptr);
  EXPECT_FALSE(find(same, "onset", "start-up")->significant) << find(same, "onset", "start-up")->description;
}

TEST(LocateMismatches, ASensorThatReadsALoadNoBeanMakesIsLocated) {
  // Sensor E sits above the bed: the seeds put nothing on it. The rig's E reads 15 Pa (its zero
  // off, or the play of its hysteresis) under 2 Pa of noise: z is far above 3, and a difference from
  // nothing is not a small relative one.
  Discharge d;
  d.mass_noise_kg = 0.005;
  d.pressure_Pa[4] = 0.0;
  const auto sims = seeds(d, 3, 10);
  Discharge rig = d;
  rig.pressure_Pa[4] = 15.0;
  rig.pressure_noise_Pa = 2.0;
  const auto ms = locate_mismatches(make(rig, 77), sims);
  const Mismatch* e = find(ms, "wall_pressure_E", "steady");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->simulated, 0.0);
  EXPECT_TRUE(e->significant) << e->description;
  EXPECT_NE(e->description.find("sensor E reads 15"), std::string::npos) << e->description;
  EXPECT_NE(e->description.find("where no bean of the simulation loads it"), std::string::npos)
      << e->description;
  // Its noise alone, where the seeds put nothing either, is not.
  Discharge quiet = d;
  quiet.pressure_noise_Pa = 2.0;
  for (const auto& m : locate_mismatches(make(quiet, 78), sims))
    if (m.channel == "wall_pressure_E") {
      EXPECT_FALSE(m.significant) << m.description;
    }
}

TEST(LocateMismatches, NamesTheOneSensorThatReadsHigh) {
  Discharge d;
  d.pressure_noise_Pa = 30.0;
  const auto sims = seeds(d, 3, 10);
  Discharge high_c = d;
  high_c.pressure_Pa[2] *= 1.8;
  const auto ms = locate_mismatches(make(high_c, 78), sims);
  const Mismatch* m = find(ms, "wall_pressure_C", "steady");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->significant);
  EXPECT_NE(m->description.find("sensor C reads 1.8"), std::string::npos) << m->description;
  EXPECT_NE(m->description.find("x the simulation during steady discharge"), std::string::npos)
      << m->description;
  for (const auto& x : ms)
    if (x.channel != "wall_pressure_C") {
      EXPECT_FALSE(x.significant) << x.description;
    }
  EXPECT_EQ(ms.front().channel, "wall_pressure_C");  // the largest |z| first
}

TEST(LocateMismatches, AJamTheSimulationMissesNeedsEnoughRepeatsToBeSignificant) {
  const auto sims = seeds({}, 3, 10);
  Observation rig;
  rig.jammed = true;
  rig.repeats = 5;  // the study: five repeats, all jammed
  auto ms = locate_mismatches(rig, sims);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0].channel, "jam");
  EXPECT_TRUE(ms[0].significant);
  EXPECT_NEAR(ms[0].z, normal_quantile_upper(1.0 / 56.0), 1e-9);  // Fisher: C(5,5) C(3,0) / C(8,5)
  // The fit's scale of the two shares: q = (5 + 0 + 1) / (5 + 3 + 2), sqrt(q (1 - q) (1/5 + 1/3)).
  EXPECT_NEAR(ms[0].noise_sd, std::sqrt(0.6 * 0.4 * (0.2 + 1.0 / 3.0)), 1e-12);
  EXPECT_NE(ms[0].description.find("the rig jammed (5 of 5 repeats), the simulation flowed (0 of 3"),
            std::string::npos)
      << ms[0].description;
  rig.repeats = 1;  // one jammed discharge against three flowing seeds: p = 1/4
  ms = locate_mismatches(rig, sims);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_FALSE(ms[0].significant);
}

// Both jammed, but the rig at the opening ("no-flow": nothing discharged) in its five repeats and the
// seeds after a fifth of the charge: counted as discharges without flow, by Fisher's exact test.
TEST(LocateMismatches, AJamAtTheOpeningIsNotAJamAfterAFifthOfTheCharge) {
  auto jammed_after = [](const std::vector<double>& shares) {
    std::vector<Observation> out;
    for (const double f : shares) {
      Observation o;
      o.jammed = true;
      o.discharged_fraction = f;
      out.push_back(o);
    }
    return out;
  };
  Observation rig;
  rig.jammed = true;
  rig.discharged_fraction = 0.0;
  rig.repeats = 5;
  auto ms = locate_mismatches(rig, jammed_after({0.30, 0.18, 0.19}));
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_FALSE(find(ms, "jam", "whole")->significant);  // both jammed: the verdicts agree
  const Mismatch* opening = find(ms, "no_flow", "whole");
  ASSERT_NE(opening, nullptr);
  EXPECT_EQ(opening->measured, 1.0);
  EXPECT_EQ(opening->simulated, 0.0);
  EXPECT_TRUE(opening->significant);
  EXPECT_NEAR(opening->z, normal_quantile_upper(1.0 / 56.0), 1e-9);                 // C(5,5) C(3,0) / C(8,5)
  EXPECT_NEAR(opening->noise_sd, std::sqrt(0.6 * 0.4 * (0.2 + 1.0 / 3.0)), 1e-12);  // as the jam's
  EXPECT_NE(opening->description.find("the rig did not flow when opened (5 of 5"), std::string::npos)
      << opening->description;

  // Two seeds of three jam at the opening (a few beans out, under 2 % of the charge): agreement.
  ms = locate_mismatches(rig, jammed_after({0.0, 0.015, 0.30}));
  opening = find(ms, "no_flow", "whole");
  ASSERT_NE(opening, nullptr);
  EXPECT_NEAR(opening->simulated, 2.0 / 3.0, 1e-12);
  EXPECT_FALSE(opening->significant);
  // A rig that does not say when it jammed: no count.
  rig.discharged_fraction.reset();
  EXPECT_EQ(find(locate_mismatches(rig, jammed_after({0.30, 0.18, 0.19})), "no_flow", "whole"), nullptr);
}

TEST(LocateMismatches, ATableOfOutcomesIsComparedWithItsReportedScatter) {
  const auto sims = seeds({}, 3, 10);  // 0.40 kg/s
  Observation rig;
  rig.flow_rate_kg_s = 0.37;
  rig.flow_rate_sd_kg_s = 0.01;
  rig.repeats = 5;
  rig.mfi = 0.27;
  rig.mfi_sd = 0.02;
  std::vector<Observation> with_mfi = sims;
  for (auto& s : with_mfi) s.mfi = 0.44;
  const auto ms = locate_mismatches(rig, with_mfi);
  const Mismatch* rate = find(ms, "flow_rate", "steady");
  ASSERT_NE(rate, nullptr);
  EXPECT_TRUE(rate->significant);
  // noise^2 = sim sd^2 / 3 + (0.01 / sqrt 5)^2
  EXPECT_GT(rate->noise_sd, 0.01 / std::sqrt(5.0));
  EXPECT_LT(rate->noise_sd, 0.01);
  const Mismatch* mfi = find(ms, "mfi", "whole");
  ASSERT_NE(mfi, nullptr);
  EXPECT_TRUE(mfi->significant);
  EXPECT_NE(mfi->description.find("funnel flow where the simulation has mass flow"), std::string::npos)
      << mfi->description;
}

TEST(StudentT, TailsMatchTabulatedQuantiles) {
  EXPECT_NEAR(student_t_upper(12.706, 1.0), 0.025, 1e-4);
  EXPECT_NEAR(student_t_upper(2.920, 2.0), 0.05, 1e-4);
  EXPECT_NEAR(student_t_upper(2.228, 10.0), 0.025, 1e-4);
  EXPECT_NEAR(student_t_upper(1.960, 1e6), 0.025, 1e-4);
  EXPECT_NEAR(student_t_upper(-2.228, 10.0), 0.975, 1e-4);
  EXPECT_DOUBLE_EQ(student_t_upper(0.0, 4.0), 0.5);
}

TEST(LocateMismatches, ThreeSeedsWeighADifferenceAsStudentsTNotAsANormalZ) {
  // A rig 3.6 seed-sd above three seeds with no instrument noise: t = 3.6 with 2 degrees of
  // freedom is a two-in-a-hundred tail (z 2.0), not a 3.6-sigma one.
  Observation rig;
  rig.flow_rate_kg_s = 0.0;
  std::vector<Observation> sims(3);
  const double values[3] = {0.99, 1.0, 1.01};
  for (int i = 0; i < 3; ++i) sims[std::size_t(i)].flow_rate_kg_s = values[i];
  const double sd = 0.01, noise = sd * std::sqrt(1.0 + 1.0 / 3.0);
  rig.flow_rate_kg_s = 1.0 + 3.6 * noise;
  const auto ms = locate_mismatches(rig, sims);
  const Mismatch* m = find(ms, "flow_rate", "steady");
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->z, normal_quantile_upper(student_t_upper(3.6, 2.0)), 1e-9);
  EXPECT_LT(m->z, 2.1);
  EXPECT_FALSE(m->significant);
}

TEST(LocateMismatches, PairedRunsPoolTheirScatterIntoTheSeedsDegreesOfFreedom) {
  // The same rig and seeds as above, and five more groups of three runs at other parameter values
  // (other means, the same scatter): the seeds' sd now has 2 + 5 x 2 = 12 degrees of freedom, so
  // the same difference of t = 3.6 weighs as t with 12, a much rarer tail (z above 2.8).
  std::vector<Observation> sims(3);
  const double values[3] = {0.99, 1.0, 1.01};
  for (int i = 0; i < 3; ++i) sims[std::size_t(i)].flow_rate_kg_s = values[i];
  const double sd = 0.01, noise = sd * std::sqrt(1.0 + 1.0 / 3.0);
  Observation rig;
  rig.flow_rate_kg_s = 1.0 + 3.6 * noise;
  LocateOptions options;
  for (int g = 0; g < 5; ++g) {
    std::vector<Observation> group(3);
    for (int i = 0; i < 3; ++i) group[std::size_t(i)].flow_rate_kg_s = 0.8 + 0.1 * g + values[i] - 1.0;
    options.scatter_groups.push_back(group);
  }
  const auto pooled = locate_mismatches(rig, sims, options);
  const Mismatch* m = find(pooled, "flow_rate", "steady");
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->degrees_of_freedom, 12.0, 1e-9);
  EXPECT_NEAR(m->t, 3.6, 1e-9);
  EXPECT_NEAR(m->z, normal_quantile_upper(student_t_upper(3.6, 12.0)), 1e-9);
  EXPECT_GT(m->z, 2.8);
  // The groups' means do not enter: the simulated value is the runs' own.
  EXPECT_NEAR(m->simulated, 1.0, 1e-12);
  // A group whose scatter is larger widens the seeds' sd (pooled, not replaced).
  options.scatter_groups.push_back({sims[0], sims[2]});
  options.scatter_groups.back()[0].flow_rate_kg_s = 0.9;
  options.scatter_groups.back()[1].flow_rate_kg_s = 1.1;
  const auto widened = locate_mismatches(rig, sims, options);
  const Mismatch* wide = find(widened, "flow_rate", "steady");
  ASSERT_NE(wide, nullptr);
  EXPECT_GT(wide->simulated_sd, 2.0 * sd);
}
