// The instruments' forward models: each returns the true signal exactly at its neutral parameters,
// and each add-on matches its closed form: the load cell's steady offset W (v0 / g - tau), its fall
// delay and mass conservation; the pressure sensor's play of +-h, drift, gain and offset; the MFI's
// sampling spread against a Monte Carlo of a few tracked beans.
#include "silo/diagnosis/instrument_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::diagnosis {
namespace {

/// The message of the std::invalid_argument that `f` throws ("none" when it does not throw).
template <class F>
std::string invalid_argument_message(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "none";
}

#define EXPECT_INVALID_ARGUMENT_NAMING(call, name)                       \
  do {                                                                   \
    const std::string message = invalid_argument_message([&] { call; }); \
    EXPECT_NE(message.find(name), std::string::npos) << message;         \
  } while (false)

std::vector<double> uniform_times_s(double end_s, int steps) {
  std::vector<double> t(static_cast<std::size_t>(steps) + 1);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = end_s * static_cast<double>(i) / steps;
  return t;
}

double fall_time_s(const LoadCellModel& m) {
  const double v = m.exit_velocity_m_s, g = m.gravity_m_s2;
  return (std::sqrt(v * v + 2.0 * g * m.drop_height_m) - v) / g;
}

double impact_speed_m_s(const LoadCellModel& m) {
  const double v = m.exit_velocity_m_s;
  return std::sqrt(v * v + 2.0 * m.gravity_m_s2 * m.drop_height_m);
}

TEST(LoadCellModel, NeutralParametersReturnTheDischargedMassExactly) {
  const std::vector<double> t = {0.0, 0.013, 0.05, 0.051, 0.2, 0.7, 1.31};
  const std::vector<double> m = {0.0, 0.004, 0.031, 0.0312, 0.17, 0.66, 0.66};
  EXPECT_EQ(load_cell_reading_kg(LoadCellModel{}, t, m), m);
  EXPECT_TRUE(load_cell_reading_kg(LoadCellModel{}, {}, {}).empty());
  EXPECT_EQ(load_cell_reading_kg(LoadCellModel{}, {0.5}, {0.25}), std::vector<double>{0.25});
}

TEST(LoadCellModel, SteadyStreamReadsTheDischargedMassPlusExitMomentumLessTheLag) {
  // m = W t: after the transients, reading = gain (m(t) + W (v0 / g - tau)). With v0 = 0 the mass in
  // flight, W t_f, is exactly the impact W v_imp / g: only the lag shifts the reading.
  const double rate_kg_s = 0.8;
  const std::vector<double> t = uniform_times_s(4.0, 400);
  std::vector<double> m(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) m[i] = rate_kg_s * t[i];
  for (const double v0 : {0.0, 0.3}) {
    for (const double tau : {0.0, 0.05}) {
      for (const double gain : {1.0, 1.04}) {
        SCOPED_TRACE("v0 = " + std::to_string(v0) + ", tau = " + std::to_string(tau) +
                     ", gain = " + std::to_string(gain));
        LoadCellModel model;
        model.drop_height_m = 0.4;
        model.exit_velocity_m_s = v0;
        model.time_constant_s = tau;
        model.gain = gain;
        const std::vector<double> reading = load_cell_reading_kg(model, t, m);
        const double settled_s = fall_time_s(model) + 40.0 * tau + 0.01;
        int checked = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
          if (t[i] < settled_s) continue;
          const double expected = gain * (m[i] + rate_kg_s * (v0 / model.gravity_m_s2 - tau));
          EXPECT_NEAR(reading[i], expected, 1e-9 * expected);
          ++checked;
        }
        EXPECT_GT(checked, 100);
      }
    }
  }
}

TEST(LoadCellModel, FirstReadingArrivesAfterTheFallTime) {
  LoadCellModel model;
  model.drop_height_m = 0.3;
  model.exit_velocity_m_s = 0.2;
  const double t_f = fall_time_s(model), rate_kg_s = 0.5;
  std::vector<double> t = uniform_times_s(1.0, 100);
  t.push_back(t_f - 1e-9);  // the stream's front is just above the box
  t.push_back(t_f);
  std::sort(t.begin(), t.end());
  std::vector<double> m(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) m[i] = rate_kg_s * t[i];
  const std::vector<double> reading = load_cell_reading_kg(model, t, m);
  const auto first = static_cast<std::size_t>(
      std::find_if(reading.begin(), reading.end(), [](double r) { return r != 0.0; }) - reading.begin());
  ASSERT_LT(first, t.size());
  EXPECT_EQ(t[first], t_f);
  // From then on the box holds the delayed mass and feels the stream's impact, W v_imp / g at once.
  for (std::size_t i = first; i < t.size(); ++i)
    EXPECT_NEAR(reading[i], rate_kg_s * (t[i] - t_f + impact_speed_m_s(model) / model.gravity_m_s2), 1e-12);
}

TEST(LoadCellModel, ReadingReturnsToTheDischargedMassOnceTheStreamStops) {
  // The impact adds force, not mass: once the last bean has landed and the lag has died away, the
  // cell reads the total discharged, whatever the fall, the exit speed and the lag.
  LoadCellModel model;
  model.drop_height_m = 0.4;
  model.exit_velocity_m_s = 0.3;
  model.time_constant_s = 0.05;
  model.gain = 1.03;
  const double rate_kg_s = 0.8, stop_s = 1.0;
  const std::vector<double> t = uniform_times_s(4.0, 400);
  std::vector<double> m(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) m[i] = rate_kg_s * std::min(t[i], stop_s);
  const std::vector<double> reading = load_cell_reading_kg(model, t, m);
  const double landed_s = stop_s + fall_time_s(model) + 40.0 * model.time_constant_s;
  int checked = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < landed_s) continue;
    EXPECT_NEAR(reading[i], model.gain * m.back(), 1e-9 * m.back()) << "t = " << t[i];
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(LoadCellModel, LagIsExactBetweenUnevenlySpacedSamples) {
  // A ramp sampled at random spacings, the onset of the stream at t_f falling inside an interval:
  // the reading still matches the lag's closed form, y = r - W tau + (W tau - r(t_f)) e^{-(t - t_f)/tau}.
  LoadCellModel model;
  model.drop_height_m = 0.4;
  model.exit_velocity_m_s = 0.3;
  model.time_constant_s = 0.05;
  const double rate_kg_s = 0.8, t_f = fall_time_s(model), tau = model.time_constant_s;
  const double impact_kg = rate_kg_s * impact_speed_m_s(model) / model.gravity_m_s2;
  std::mt19937_64 random(2024);
  std::uniform_real_distribution<double> spacing_s(0.001, 0.04);
  std::vector<double> t = {0.0};
  while (t.back() < 1.5) t.push_back(t.back() + spacing_s(random));
  std::vector<double> m(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) m[i] = rate_kg_s * t[i];
  ASSERT_TRUE(std::find(t.begin(), t.end(), t_f) == t.end());
  const std::vector<double> reading = load_cell_reading_kg(model, t, m);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double u = t[i] - t_f;
    const double expected =
        u < 0.0 ? 0.0
                : rate_kg_s * (u - tau) + impact_kg + (rate_kg_s * tau - impact_kg) * std::exp(-u / tau);
    EXPECT_NEAR(reading[i], expected, 1e-12) << "t = " << t[i];
  }
}

TEST(LoadCellModel, RejectsInvalidRecordsAndParameters) {
  const std::vector<double> t = {0.0, 0.1, 0.2}, m = {0.0, 0.1, 0.2};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_INVALID_ARGUMENT_NAMING(load_cell_reading_kg({}, t, {0.0, 0.1}), "discharged_kg");
  EXPECT_INVALID_ARGUMENT_NAMING(load_cell_reading_kg({}, {0.0, 0.1, 0.1}, m), "time_s[2]");
  EXPECT_INVALID_ARGUMENT_NAMING(load_cell_reading_kg({}, {0.0, nan, 0.2}, m), "time_s[1]");
  EXPECT_INVALID_ARGUMENT_NAMING(load_cell_reading_kg({}, t, {0.0, 0.1, nan}), "discharged_kg[2]");
  const auto with = [&](LoadCellModel model) { return load_cell_reading_kg(model, t, m); };
  EXPECT_INVALID_ARGUMENT_NAMING(with({-0.1, 0.0, 0.0, 1.0, 9.81}), "drop_height_m");
  EXPECT_INVALID_ARGUMENT_NAMING(with({0.1, -0.2, 0.0, 1.0, 9.81}), "exit_velocity_m_s");
  EXPECT_INVALID_ARGUMENT_NAMING(with({0.1, 0.2, nan, 1.0, 9.81}), "time_constant_s");
  EXPECT_INVALID_ARGUMENT_NAMING(with({0.1, 0.2, 0.0, 0.0, 9.81}), "gain");
  EXPECT_INVALID_ARGUMENT_NAMING(with({0.1, 0.2, 0.0, 1.0, 0.0}), "gravity_m_s2");
}

TEST(PressureSensorModel, NeutralParametersReturnThePressureExactly) {
  const std::vector<double> t = {0.0, 0.02, 0.05, 0.3, 0.31};
  const std::vector<double> p = {120.0, 1530.5, 1490.25, -3.0, 2200.0};
  EXPECT_EQ(pressure_sensor_reading_Pa(PressureSensorModel{}, t, p), p);
  EXPECT_TRUE(pressure_sensor_reading_Pa(PressureSensorModel{}, {}, {}).empty());
}

TEST(PressureSensorModel, PlayTrailsByTheHysteresisOnLoadingAndLeadsOnUnloading) {
  // A triangle 0 -> 1000 Pa -> 0: the play first takes up its slack (h), then reads p - h while
  // loading; at the turn it holds the peak less h until the pressure has fallen 2 h, then reads
  // p + h while unloading.
  PressureSensorModel model;
  model.hysteresis_Pa = 50.0;
  const double h = model.hysteresis_Pa, peak_Pa = 1000.0;
  std::vector<double> t(201), p(201);
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = 0.01 * static_cast<double>(k);
    p[k] = 10.0 * static_cast<double>(std::min<std::size_t>(k, 200 - k));
  }
  const std::vector<double> reading = pressure_sensor_reading_Pa(model, t, p);
  for (std::size_t k = 0; k < t.size(); ++k) {
    SCOPED_TRACE("k = " + std::to_string(k));
    if (k <= 100)
      EXPECT_DOUBLE_EQ(reading[k], p[k] <= h ? 0.0 : p[k] - h);
    else if (peak_Pa - p[k] <= 2.0 * h)
      EXPECT_DOUBLE_EQ(reading[k], peak_Pa - h);
    else
      EXPECT_DOUBLE_EQ(reading[k], p[k] + h);
  }
}

TEST(PressureSensorModel, DriftAddsALinearRampToAConstantPressure) {
  PressureSensorModel model;
  model.drift_Pa_per_s = 2.5;
  const std::vector<double> t = {1.0, 1.5, 3.0, 10.0, 61.0};
  const std::vector<double> p(t.size(), 800.0);
  const std::vector<double> reading = pressure_sensor_reading_Pa(model, t, p);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_DOUBLE_EQ(reading[k], 800.0 + 2.5 * (t[k] - t[0]));
}

TEST(PressureSensorModel, GainAndOffsetAreExact) {
  PressureSensorModel model;
  model.gain = 0.87;
  model.offset_Pa = -35.0;
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const std::vector<double> p = {0.0, 400.0, 1200.0, 300.0};
  const std::vector<double> reading = pressure_sensor_reading_Pa(model, t, p);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_DOUBLE_EQ(reading[k], 0.87 * p[k] - 35.0);
}

TEST(PressureSensorModel, RejectsInvalidRecordsAndParameters) {
  const std::vector<double> t = {0.0, 0.1}, p = {10.0, 20.0};
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({}, t, {1.0}), "pressure_Pa");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({}, {0.1, 0.0}, p), "time_s[1]");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({}, t, {10.0, inf}), "pressure_Pa[1]");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({1.0, 0.0, 0.0, -1.0}, t, p), "hysteresis_Pa");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({0.0, 0.0, 0.0, 0.0}, t, p), "gain");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({1.0, inf, 0.0, 0.0}, t, p), "offset_Pa");
  EXPECT_INVALID_ARGUMENT_NAMING(pressure_sensor_reading_Pa({1.0, 0.0, inf, 0.0}, t, p), "drift_Pa_per_s");
}

TEST(MfiSamplingSd, MatchesTheMonteCarloSpreadOfTheRatioOfMarkerMeans) {
  // 10 centre and 40 wall beans with normal speeds; both terms of the delta method carry weight here
  // (about 0.024 from the wall class alone, 0.028 from the centre alone, 0.037 together).
  const double v_wall = 0.012, sd_wall = 0.003, v_center = 0.02, sd_center = 0.003;
  const int n_wall = 40, n_center = 10, trials = 20000;
  std::mt19937_64 random(7);
  std::normal_distribution<double> wall_speed(v_wall, sd_wall), center_speed(v_center, sd_center);
  double sum = 0.0, sum_squares = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    double wall = 0.0, center = 0.0;
    for (int i = 0; i < n_wall; ++i) wall += wall_speed(random);
    for (int i = 0; i < n_center; ++i) center += center_speed(random);
    const double mfi = (wall / n_wall) / (center / n_center);
    sum += mfi;
    sum_squares += mfi * mfi;
  }
  const double mean = sum / trials;
  const double monte_carlo_sd = std::sqrt((sum_squares - trials * mean * mean) / (trials - 1));
  const double sd = mfi_sampling_sd(v_wall, sd_wall, n_wall, v_center, sd_center, n_center);
  EXPECT_NEAR(sd, monte_carlo_sd, 0.05 * monte_carlo_sd) << "Monte Carlo sd " << monte_carlo_sd;
}

TEST(MfiSamplingSd, ZeroSpreadsLeaveOnlyTheOtherClassesTerm) {
  EXPECT_EQ(mfi_sampling_sd(0.01, 0.0, 40, 0.02, 0.0, 10), 0.0);
  // Only the centre beans spread: sd = MFI s_c / (v_c sqrt(n_c)).
  EXPECT_DOUBLE_EQ(mfi_sampling_sd(0.01, 0.0, 40, 0.02, 0.004, 16), 0.5 * 0.004 / (0.02 * 4.0));
  // Only the wall beans spread: sd = s_w / (v_c sqrt(n_w)); a wall layer at rest included.
  EXPECT_DOUBLE_EQ(mfi_sampling_sd(0.01, 0.002, 25, 0.02, 0.0, 10), 0.002 / (0.02 * 5.0));
  EXPECT_DOUBLE_EQ(mfi_sampling_sd(0.0, 0.002, 25, 0.02, 0.003, 10), 0.002 / (0.02 * 5.0));
}

TEST(MfiSamplingSd, RejectsTooFewMarkersAndACentreAtRest) {
  EXPECT_INVALID_ARGUMENT_NAMING(mfi_sampling_sd(0.01, 0.001, 1, 0.02, 0.001, 10), "n_wall");
  EXPECT_INVALID_ARGUMENT_NAMING(mfi_sampling_sd(0.01, 0.001, 40, 0.02, 0.001, 1), "n_center");
  EXPECT_INVALID_ARGUMENT_NAMING(mfi_sampling_sd(0.01, 0.001, 40, 0.0, 0.001, 10), "v_center_mean_m_s");
  EXPECT_INVALID_ARGUMENT_NAMING(mfi_sampling_sd(0.01, -0.001, 40, 0.02, 0.001, 10), "v_wall_sd_m_s");
}

}  // namespace
}  // namespace silo::diagnosis
