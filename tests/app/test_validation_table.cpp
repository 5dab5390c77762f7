// How `silo validate` judges a condition from its seeds (app/include/silo/app/validation_table.hpp),
// on seeds made up so that each rule of the procedure decides the outcome, and the refusals of a
// measured-outcomes file that contradicts itself.
#include "silo/app/validation_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace silo::app;
namespace fs = std::filesystem;

namespace {

/// A 7 kg seed that emptied at `rate`, its discharge time the charge's at that rate.
SeedOutcome flowing(double rate, double mfi = 0.8,
                    const std::array<double, 5>& pressure = {900, 800, 700, 600, 500}) {
  SeedOutcome s;
  s.finished = true;
  s.emptied = true;
  s.charge_kg = 7.0;
  s.flow_rate_kg_s = rate;
  s.discharge_time_s = 7.0 / rate;
  s.mfi = mfi;
  s.sensor_mean_Pa = pressure;
  std::size_t top = 0;
  for (std::size_t k = 1; k < pressure.size(); ++k)
    if (pressure[k] > pressure[top]) top = k;
  s.peak_sensor = wall_sensor_names()[top];
  return s;
}

SeedOutcome jammed() {
  SeedOutcome s;
  s.finished = true;
  s.jammed = true;
  s.charge_kg = 7.0;
  s.flow_rate_kg_s = 0.01;  // the few beans before the arch
  s.discharge_time_s = 0.3;
  return s;
}

MeasuredOutcome measured_flow(double rate, double time, double mfi, double mfi_sd, const std::string& peak) {
  MeasuredOutcome m;
  m.flow_rate_kg_s = rate;
  m.discharge_time_s = time;
  m.mfi = mfi;
  m.mfi_sd = mfi_sd;
  m.flow_class = flow_class_of(false, mfi);
  m.peak_pressure_sensor = peak;
  return m;
}

MeasuredOutcome measured_jam() {
  MeasuredOutcome m;
  m.jammed = true;
  m.flow_class = "no-flow";
  m.flow_rate_kg_s = m.discharge_time_s = m.mfi = m.mfi_sd = std::nan("");
  return m;
}

}  // namespace

TEST(ValidationTable, MeanAndSampleSdOverTheSeedsThatFlowed) {
  // Rates 0.3, 0.4, 0.5: mean 0.4, sample sd 0.1 (n - 1); the jammed fourth seed is left out.
  const MeasuredOutcome m = measured_flow(0.4, 17.5, 0.5, 0.02, "");
  const ConditionOutcome x = combine_seeds({flowing(0.3), flowing(0.4), flowing(0.5), jammed()}, 7.0, &m);
  EXPECT_EQ(x.runs, 4u);
  EXPECT_EQ(x.finished, 4u);
  EXPECT_EQ(x.jams, 1u);
  EXPECT_FALSE(x.jammed);
  EXPECT_NEAR(x.flow_rate, 0.4, 1e-12);
  EXPECT_NEAR(x.flow_rate_sd, 0.1, 1e-12);
  EXPECT_NEAR(x.discharge_time, (7 / 0.3 + 7 / 0.4 + 7 / 0.5) / 3, 1e-12);
  EXPECT_NEAR(x.flow_rate_error, 0.0, 1e-12);
  EXPECT_EQ(x.check_jam, "pass (1/4 seeds jammed)");
  // The mean time 17.9 s is 2.3 % off the 17.5 measured: within 10 % as the rate is.
  EXPECT_EQ(x.check_flow, "pass");
  // One seed has no spread.
  const ConditionOutcome one = combine_seeds({flowing(0.3)}, 7.0, nullptr);
  EXPECT_NEAR(one.flow_rate, 0.3, 1e-12);
  EXPECT_TRUE(std::isnan(one.flow_rate_sd));
  EXPECT_TRUE(std::isnan(one.mfi_sd));
}

TEST(ValidationTable, AConditionJamsWhenAtLeastHalfItsSeedsDoAndThenHasNoFlowNumbers) {
  const MeasuredOutcome jam = measured_jam();
  // Two of four: the procedure's "at least half" (bench/calibrate's rule too).
  const ConditionOutcome half =
      combine_seeds({jammed(), jammed(), flowing(0.05, 0.2), flowing(0.06, 0.2)}, 7.0, &jam);
  EXPECT_TRUE(half.jammed);
  EXPECT_EQ(half.flow_class, "no-flow");
  EXPECT_EQ(half.check_jam, "pass");
  EXPECT_EQ(half.check_flow, "n/a (jam)");
  // The flowing minority's numbers are not the condition's.
  EXPECT_TRUE(std::isnan(half.flow_rate));
  EXPECT_TRUE(std::isnan(half.discharge_time));
  EXPECT_TRUE(std::isnan(half.mfi));
  EXPECT_TRUE(half.peak_sensor.empty());
  EXPECT_TRUE(std::isnan(half.flow_rate_error));
  // Half of the seeds that finished: a failed seed is not a flowing one.
  SeedOutcome failed;
  const ConditionOutcome of_finished = combine_seeds({jammed(), flowing(0.05), failed, failed}, 7.0, &jam);
  EXPECT_EQ(of_finished.runs, 4u);
  EXPECT_EQ(of_finished.finished, 2u);
  EXPECT_TRUE(of_finished.jammed);
  // No seed finished: nothing is known, not a flow.
  const ConditionOutcome none = combine_seeds({failed, failed}, 7.0, &jam);
  EXPECT_FALSE(none.jammed);
  EXPECT_EQ(none.flow_class, "");
  EXPECT_EQ(none.check_jam, "n/a (no finished run)");
  EXPECT_FALSE(none.discharge_time_scaled);
  // One of three flows on: not jammed, and the study's jam is missed.
  const ConditionOutcome third = combine_seeds({jammed(), flowing(0.05), flowing(0.06)}, 7.0, &jam);
  EXPECT_FALSE(third.jammed);
  EXPECT_EQ(third.check_jam, "fail (1/3 seeds jammed)");
}

TEST(ValidationTable, TheMassFunnelBoundaryIsTheStudysOwn) {
  // The study calls its 60 % / 60 mm MFI of 0.30 funnel flow.
  EXPECT_EQ(flow_class_of(false, 0.30), "funnel");
  EXPECT_EQ(flow_class_of(false, 0.3000001), "mass");
  EXPECT_EQ(flow_class_of(false, 0.27), "funnel");
  EXPECT_EQ(flow_class_of(true, 0.9), "no-flow");
  EXPECT_EQ(flow_class_of(false, std::nan("")), "");

  const MeasuredOutcome m = measured_flow(0.72, 9.9, 0.30, 0.02, "C");
  ASSERT_EQ(m.flow_class, "funnel");
  // 0.285: funnel as measured, 0.015 from 0.30, within two sd.
  const ConditionOutcome near = combine_seeds({flowing(0.72, 0.29), flowing(0.72, 0.28)}, 7.0, &m);
  EXPECT_EQ(near.flow_class, "funnel");
  EXPECT_EQ(near.check_mfi, "pass");
  // 0.31 is within two sd of the number but on the mass side of the boundary.
  const ConditionOutcome over = combine_seeds({flowing(0.72, 0.31), flowing(0.72, 0.31)}, 7.0, &m);
  EXPECT_EQ(over.flow_class, "mass");
  EXPECT_EQ(over.check_mfi, "fail");
  // 0.2: funnel but farther than two sd.
  const ConditionOutcome far = combine_seeds({flowing(0.72, 0.2), flowing(0.72, 0.2)}, 7.0, &m);
  EXPECT_EQ(far.check_mfi, "pass (side of 0.3 only)");
}

TEST(ValidationTable, AMarkerLayerThatMeasuredNothingIsNoMfi) {
  // No bean in the centre class, or none that descended: no measurement, not an MFI of 0.
  EXPECT_TRUE(std::isnan(marker_mfi(0.02, 0.0, 56, 0)));
  EXPECT_TRUE(std::isnan(marker_mfi(0.02, 0.0, 56, 3)));
  EXPECT_TRUE(std::isnan(marker_mfi(0.02, 0.03, 0, 3)));
  EXPECT_TRUE(std::isnan(marker_mfi(0.02, 0.03, 56, 0)));
  EXPECT_TRUE(std::isnan(marker_mfi(0.02, -0.01, 56, 3)));
  EXPECT_NEAR(marker_mfi(0.02, 0.025, 56, 3), 0.8, 1e-12);

  const MeasuredOutcome m = measured_flow(0.40, 18.2, 0.27, 0.02, "");
  const ConditionOutcome one = combine_seeds({flowing(0.4, std::nan("")), flowing(0.4, 0.25)}, 7.0, &m);
  EXPECT_EQ(one.mfi_seeds, 1u);
  EXPECT_NEAR(one.mfi, 0.25, 1e-12);
  const ConditionOutcome none =
      combine_seeds({flowing(0.4, std::nan("")), flowing(0.4, std::nan(""))}, 7.0, &m);
  EXPECT_TRUE(std::isnan(none.mfi));
  EXPECT_EQ(none.flow_class, "");
  EXPECT_EQ(none.check_mfi, "n/a (no MFI measured)");
}

TEST(ValidationTable, ASeedStillFlowingAtTheTimeLimitHasNoDischargeTime) {
  SeedOutcome dribble = flowing(0.05);
  dribble.emptied = false;  // ended by Maximum discharge time
  dribble.discharge_time_s = 120.0;
  ASSERT_TRUE(dribble.time_limited());
  SeedOutcome residue = flowing(0.06);
  residue.emptied = false;
  residue.stopped_with_residue = true;  // emptied but for a bean in a crease
  ASSERT_FALSE(residue.time_limited());

  const MeasuredOutcome m = measured_flow(0.055, 127.0, 0.5, 0.02, "");
  const ConditionOutcome x = combine_seeds({dribble, residue, flowing(0.055)}, 7.0, &m);
  EXPECT_EQ(x.time_limited, 1u);
  EXPECT_TRUE(std::isnan(x.discharge_time)) << "120 s is the limit, not a discharge time";
  EXPECT_NEAR(x.flow_rate, 0.055, 1e-12);
  EXPECT_EQ(x.check_flow, "fail (1 seeds still flowing at the time limit)");
  const ConditionOutcome done = combine_seeds({residue, flowing(0.055)}, 7.0, &m);
  EXPECT_NEAR(done.discharge_time, (7 / 0.06 + 7 / 0.055) / 2, 1e-12);
}

TEST(ValidationTable, ThePeakSensorIsTheHighestMeanPressureNotAVote) {
  // Two flowing seeds, one peaking at B, one at C (a tie of votes); C is higher on average.
  const MeasuredOutcome m = measured_flow(0.72, 9.72, 0.5, 0.02, "C");
  const ConditionOutcome x = combine_seeds({flowing(0.72, 0.5, {500, 1000, 990, 400, 300}),
                                            flowing(0.72, 0.5, {500, 900, 1100, 400, 300}), jammed()},
                                           7.0, &m);
  EXPECT_EQ(x.peak_votes, "B:1 C:1");  // (no comma: it is a field of validation.csv)
  EXPECT_EQ(x.peak_sensor, "C");
  EXPECT_EQ(x.check_peak, "pass");
}

TEST(ValidationTable, AReducedChargeGetsTheStudysChargeAtItsMeanRate) {
  SeedOutcome a = flowing(0.2), b = flowing(0.3);
  a.charge_kg = b.charge_kg = 0.46;  // 1,500 beans, not the deck's 7 kg Fill mass
  const MeasuredOutcome m = measured_flow(0.25, 28.0, 0.5, 0.02, "B");
  const ConditionOutcome x = combine_seeds({a, b}, 7.0, &m);
  EXPECT_FALSE(x.study_charge);
  EXPECT_TRUE(x.discharge_time_scaled);
  EXPECT_NEAR(x.discharge_time, 7.0 / 0.25, 1e-12);
  // So the time's error is the rate's, to first order the other way.
  EXPECT_NEAR(x.discharge_time_error, 0.0, 1e-12);
  EXPECT_EQ(x.check_mfi, "n/a (reduced charge)");
  EXPECT_EQ(x.check_peak, "n/a (reduced charge)");
  // Its time comes from the rate, so a seed that was still flowing at the limit does not remove it.
  SeedOutcome dribble = a;
  dribble.emptied = false;
  const ConditionOutcome limited = combine_seeds({dribble, b}, 7.0, &m);
  EXPECT_EQ(limited.time_limited, 1u);
  EXPECT_NEAR(limited.discharge_time, 7.0 / 0.25, 1e-12);
  EXPECT_EQ(limited.check_flow, "pass");
}

TEST(ValidationTable, ALighterBedThatFillsTheSiloIsJudgedAtTheRigsFillHeight) {
  // 7 kg of light clumps does not fit: every seed filled the silo to the brim with 5.6 kg and spilled
  // the rest. Its MFI and peak sensor are the full silo's; its time is still the 7 kg at its rate.
  SeedOutcome a = flowing(0.2, 0.8, {900, 800, 700, 600, 500}),
              b = flowing(0.3, 0.6, {950, 800, 700, 600, 500});
  a.charge_kg = b.charge_kg = 5.6;
  a.brim_full = b.brim_full = true;
  const MeasuredOutcome m = measured_flow(0.25, 28.0, 0.7, 0.05, "C");
  const ConditionOutcome x = combine_seeds({a, b}, 7.0, &m);
  EXPECT_FALSE(x.study_charge);
  EXPECT_TRUE(x.brim_full);
  EXPECT_TRUE(x.discharge_time_scaled);
  EXPECT_NEAR(x.discharge_time, 7.0 / 0.25, 1e-12);
  EXPECT_EQ(x.check_mfi, "pass");
  EXPECT_EQ(x.check_peak, "fail");  // A against the study's C
  // One seed that did not fill the silo makes the condition a reduced charge again.
  b.brim_full = false;
  const ConditionOutcome y = combine_seeds({a, b}, 7.0, &m);
  EXPECT_FALSE(y.brim_full);
  EXPECT_EQ(y.check_mfi, "n/a (reduced charge)");
  EXPECT_EQ(y.check_peak, "n/a (reduced charge)");
  // The study's charge that also spilled a few beans is just the study's charge.
  SeedOutcome c = flowing(0.25), d = flowing(0.25);
  c.brim_full = d.brim_full = true;
  const ConditionOutcome z = combine_seeds({c, d}, 7.0, &m);
  EXPECT_TRUE(z.study_charge);
  EXPECT_FALSE(z.brim_full);
  EXPECT_FALSE(z.discharge_time_scaled);
}

TEST(ValidationTable, PredictionsAreWrittenOnceAndAddedTo) {
  const std::string header = predictions_header;
  const std::string r20 = "20,40,no,0.3,0.01,23,0.8,0.02,mass,A", r40 = "40,40,yes,,,,,,no-flow,";
  // A first run writes its rows.
  PredictionsMerge first = merge_predictions("", {{{20, 40}, r20}, {{40, 40}, r40}}, false);
  EXPECT_TRUE(first.file_changes);
  EXPECT_TRUE(first.changed.empty());
  EXPECT_EQ(first.file_text, header + "\n" + r20 + "\n" + r40 + "\n");
  // A run of another moisture adds its rows and keeps the others (rows sorted by condition).
  const std::string r12 = "12,40,no,0.37,0.01,19,0.8,0.02,mass,A";
  PredictionsMerge more = merge_predictions(first.file_text, {{{12, 40}, r12}}, false);
  EXPECT_EQ(more.file_text, header + "\n" + r12 + "\n" + r20 + "\n" + r40 + "\n");
  // The same rows again (CR LF line ends, a blank line): nothing to write.
  PredictionsMerge same =
      merge_predictions(header + "\r\n" + r20 + "\r\n\r\n" + r40 + "\r\n", {{{20, 40}, r20}}, false);
  EXPECT_FALSE(same.file_changes);
  EXPECT_TRUE(same.changed.empty());
  // A row this run would change is kept and named; --force replaces it and keeps the rest.
  const std::string r20b = "20,40,no,0.31,0.01,22.5,0.8,0.02,mass,A";
  PredictionsMerge changed = merge_predictions(first.file_text, {{{20, 40}, r20b}}, false);
  EXPECT_EQ(changed.changed, std::vector<std::string>{"soy20_d40"});
  EXPECT_FALSE(changed.file_changes);
  PredictionsMerge forced = merge_predictions(first.file_text, {{{20, 40}, r20b}}, true);
  EXPECT_TRUE(forced.changed.empty());
  EXPECT_EQ(forced.file_text, header + "\n" + r20b + "\n" + r40 + "\n");
  // A condition with a failed run has no row: an earlier one stays, but for --force.
  EXPECT_EQ(merge_predictions(first.file_text, {{{40, 40}, ""}}, false).file_text, first.file_text);
  EXPECT_EQ(merge_predictions(first.file_text, {{{40, 40}, ""}}, true).file_text, header + "\n" + r20 + "\n");
  // Another file is left alone (but for --force), and so is a table with a condition twice.
  PredictionsMerge foreign = merge_predictions("a,b\n1,2\n", {{{20, 40}, r20}}, false);
  EXPECT_FALSE(foreign.earlier_readable);
  EXPECT_FALSE(foreign.file_changes);
  EXPECT_FALSE(merge_predictions(first.file_text + r20 + "\n", {{{20, 40}, r20}}, false).earlier_readable);
  EXPECT_TRUE(merge_predictions("a,b\n1,2\n", {{{20, 40}, r20}}, true).file_changes);
}

TEST(ValidationTable, APredictionRowIsTheStudysColumns) {
  const ConditionOutcome x = combine_seeds({flowing(0.3, 0.8), flowing(0.5, 0.6)}, 7.0, nullptr);
  std::stringstream fields(prediction_row(20, 50, x));
  std::vector<std::string> f;
  for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
  ASSERT_EQ(f.size(), 10u);
  EXPECT_EQ(f[2], "no");
  EXPECT_NEAR(std::stod(f[3]), 0.4, 1e-12);
  EXPECT_NEAR(std::stod(f[4]), std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(std::stod(f[5]), (7 / 0.3 + 7 / 0.5) / 2, 1e-12);
  EXPECT_NEAR(std::stod(f[6]), 0.7, 1e-12);
  EXPECT_EQ(f[8], "mass");
  EXPECT_EQ(f[9], "A");
  // A jammed condition: no numbers, no sensor.
  EXPECT_EQ(prediction_row(60, 40, combine_seeds({jammed(), jammed(), flowing(0.05)}, 7.0, nullptr)),
            "60,40,yes,,,,,,no-flow,");
}

namespace {

/// The study's calibration file with `edit` applied to its text.
fs::path measured_file_with(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(fs::path(SILO_SOURCE_DIR) / "cases" / "data" / "paper_calibration_outcomes.csv");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  const fs::path file = fs::temp_directory_path() / ("silo_test_measured_" + name + ".csv");
  std::ofstream(file) << s;
  return file;
}

std::string refusal(const fs::path& file) {
  try {
    read_measured_outcomes(file);
  } catch (const MeasuredOutcomeError& e) {
    fs::remove(file);
    return e.what();
  }
  fs::remove(file);
  return "";
}

}  // namespace

TEST(ValidationTable, TheStudysFileReadsAndAContradictoryOneIsRefusedWithItsLineAndColumn) {
  const auto rows =
      read_measured_outcomes(fs::path(SILO_SOURCE_DIR) / "cases" / "data" / "paper_calibration_outcomes.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[5].flow_class, "funnel");  // 60 % / 60 mm, MFI 0.30
  EXPECT_NE(refusal(measured_file_with("twice", "peak_pressure_sensor\n", "mfi\n"))
                .find("column mfi: given twice in the header"),
            std::string::npos);
  EXPECT_NE(refusal(measured_file_with("notime", "12,50,no,11.50,", "12,50,no,,"))
                .find(":9: column discharge_time_s: empty"),
            std::string::npos);
  EXPECT_NE(refusal(measured_file_with("class", "12,60,no,6.20,1.15,0.55,0.02,mass",
                                       "12,60,no,6.20,1.15,0.25,0.02,mass"))
                .find(":10: column flow_class: 'mass' contradicts mfi = 0.25"),
            std::string::npos);
  EXPECT_NE(refusal(measured_file_with("jamrate", "60,40,yes,,,", "60,40,yes,,0.1,"))
                .find(":11: column flow_rate_kg_s: '0.1' given for a condition that jammed"),
            std::string::npos);
}
