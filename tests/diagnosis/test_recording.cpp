// The recording format's reader: what a well-formed folder gives, and that every malformed file
// is refused with its file, line and column.
#include "silo/diagnosis/recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using silo::diagnosis::read_recording;
using silo::diagnosis::RecordingError;

namespace {

class RecordingFolder : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("silo_recording_" + std::to_string(::getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write("case.prm", "subsection Geometry\nend\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }

  /// The error read_recording throws; fails the test if it throws none.
  RecordingError error() const {
    try {
      read_recording(dir_);
    } catch (const RecordingError& e) {
      return e;
    }
    ADD_FAILURE() << "read_recording accepted a malformed recording";
    return RecordingError(dir_, 0, 0, "none");
  }
  void expect_error(const std::string& file, std::size_t line, std::size_t column,
                    const std::string& words) const {
    const RecordingError e = error();
    EXPECT_EQ(e.file().filename().string(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
  fs::path dir_;
};

}  // namespace

TEST_F(RecordingFolder, ReadsEveryFileOfAWellFormedRecording) {
  write("load_cell.csv", "# the rig's cell\ntime_s,mass_kg\n0,0\n0.5,0.18\n1.0,0.37\n");
  write("wall_pressure.csv", "time_s,A_Pa,C_Pa\n0,900,600\n0.5,880.5,610\n");
  write("markers.csv", "time_s,v_wall_m_s,v_center_m_s\n2,0.010,0.022\n2.5,0.011,0.021\n");
  write("outcomes.csv",
        "jammed,flow_rate_kg_s,discharge_time_s,mfi,mfi_sd,flow_class,peak_pressure_sensor,repeats\n"
        "no,0.37,19.0,0.45,0.01,mass,B,5\n");
  const auto r = read_recording(dir_);
  EXPECT_FALSE(r.condition.is_reference);
  EXPECT_EQ(r.condition.case_file, dir_ / "case.prm");
  ASSERT_TRUE(r.load_cell);
  ASSERT_EQ(r.load_cell->time_s.size(), 3u);
  EXPECT_DOUBLE_EQ(r.load_cell->mass_kg[2], 0.37);
  ASSERT_TRUE(r.wall_pressure);
  EXPECT_EQ(r.wall_pressure->sensors, (std::vector<std::string>{"A", "C"}));
  EXPECT_DOUBLE_EQ(r.wall_pressure->pressure_Pa[0][1], 880.5);
  EXPECT_DOUBLE_EQ(r.wall_pressure->pressure_Pa[1][1], 610.0);
  ASSERT_TRUE(r.markers);
  EXPECT_DOUBLE_EQ(r.markers->v_center_m_s[0], 0.022);
  EXPECT_EQ(r.outcomes.jammed, false);
  EXPECT_DOUBLE_EQ(*r.outcomes.flow_rate_kg_s, 0.37);
  EXPECT_DOUBLE_EQ(*r.outcomes.mfi_sd, 0.01);
  EXPECT_EQ(*r.outcomes.peak_pressure_sensor, "B");
  EXPECT_EQ(r.outcomes.repeats, 5);
}

TEST_F(RecordingFolder, AnySubsetIsARecordingAndEmptyCellsAreNotReported) {
  write("outcomes.csv", "jammed,flow_rate_kg_s,mfi\nyes,,\n");
  const auto r = read_recording(dir_);
  EXPECT_FALSE(r.load_cell);
  EXPECT_FALSE(r.wall_pressure);
  EXPECT_EQ(r.outcomes.jammed, true);
  EXPECT_FALSE(r.outcomes.flow_rate_kg_s);
  EXPECT_FALSE(r.outcomes.mfi);
}

TEST_F(RecordingFolder, AConditionByReferenceKeepsItsOverridesAndLineNumbers) {
  fs::remove(dir_ / "case.prm");
  write("deck.prm", "subsection Geometry\nend\n");
  write("condition.prm",
        "# the 60 % beans at another friction\nset Case = deck.prm\n"
        "subsection Particle-particle\n  set Friction = 0.3\nend\n");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n");
  const auto r = read_recording(dir_);
  EXPECT_TRUE(r.condition.is_reference);
  EXPECT_EQ(r.condition.case_file, dir_ / "deck.prm");
  EXPECT_EQ(r.condition.overrides_prm.find("set Case"), std::string::npos);
  EXPECT_NE(r.condition.overrides_prm.find("set Friction = 0.3"), std::string::npos);
  // Line 4 of condition.prm is line 4 of the overrides, so a deck error points at the file's line.
  std::istringstream lines(r.condition.overrides_prm);
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(lines, line);
  EXPECT_EQ(line, "  set Friction = 0.3");
}

TEST_F(RecordingFolder, RefusesAFolderWithoutAConditionOrWithoutMeasurements) {
  write("load_cell.csv", "time_s,mass_kg\n0,0\n");
  fs::remove(dir_ / "case.prm");
  EXPECT_NE(std::string(error().what()).find("holds no condition"), std::string::npos);
  write("case.prm", "");
  write("condition.prm", "set Case = case.prm\n");
  EXPECT_NE(std::string(error().what()).find("both case.prm and condition.prm"), std::string::npos);
  fs::remove(dir_ / "condition.prm");
  fs::remove(dir_ / "load_cell.csv");
  EXPECT_NE(std::string(error().what()).find("holds no measurement"), std::string::npos);
}

TEST_F(RecordingFolder, ConditionByReferenceErrorsNameTheirLine) {
  fs::remove(dir_ / "case.prm");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n");
  write("condition.prm", "# no deck here\n\nset Case = missing.prm\n");
  expect_error("condition.prm", 3, 0, "does not exist");
  write("condition.prm", "subsection Geometry\n  set Case = x.prm\nend\n");
  expect_error("condition.prm", 2, 0, "outside every subsection");
  write("condition.prm", "subsection Geometry\nend\n");
  expect_error("condition.prm", 0, 0, "names no deck");
}

TEST_F(RecordingFolder, MissingColumnsAndWrongUnitsAreNamedWithTheirColumn) {
  write("load_cell.csv", "time_s\n0\n");
  expect_error("load_cell.csv", 1, 2, "mass_kg is missing");
  write("load_cell.csv", "time_s,mass_g\n0,0\n");
  expect_error("load_cell.csv", 1, 2, "wrong unit: mass must be in kg");
  write("load_cell.csv", "# header on line 2\ntime_ms,mass_kg\n0,0\n");
  expect_error("load_cell.csv", 2, 1, "wrong unit: time must be in s");
  write("load_cell.csv", "time_s,mass_kg,force_N\n0,0,0\n");
  expect_error("load_cell.csv", 1, 3, "unexpected column 'force_N'");
  fs::remove(dir_ / "load_cell.csv");
  write("wall_pressure.csv", "time_s,A_Pa,B_kPa\n0,1,1\n");
  expect_error("wall_pressure.csv", 1, 3, "wrong unit: wall pressures are in Pa");
  write("markers.csv", "time_s,v_wall_mm_s,v_center_m_s\n0,1,1\n");
  fs::remove(dir_ / "wall_pressure.csv");
  expect_error("markers.csv", 1, 2, "wrong unit: v_wall must be in m_s");
  fs::remove(dir_ / "markers.csv");
  write("outcomes.csv", "flow_rate_g_s\n370\n");
  expect_error("outcomes.csv", 1, 1, "wrong unit: flow_rate must be in kg_s");
  write("outcomes.csv", "flow_rate_kg_s,colour\n0.3,red\n");
  expect_error("outcomes.csv", 1, 2, "'colour' is not an outcome");
}

TEST_F(RecordingFolder, ASensorTheRigDoesNotHaveIsRefused) {
  write("wall_pressure.csv", "time_s,A_Pa,F_Pa\n0,1,1\n");
  expect_error("wall_pressure.csv", 1, 3, "sensor 'F' is not one of the rig's (A, B, C, D, E)");
  write("wall_pressure.csv", "time_s,A_Pa,A_Pa\n0,1,1\n");
  expect_error("wall_pressure.csv", 1, 3, "second column");
  fs::remove(dir_ / "wall_pressure.csv");
  write("outcomes.csv", "peak_pressure_sensor\nG\n");
  expect_error("outcomes.csv", 2, 1, "not one of the rig's sensors");
}

TEST_F(RecordingFolder, TimeGoingBackwardsNaNAndShortRowsNameTheirLineAndColumn) {
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5,0.1\n0.4,0.2\n");
  expect_error("load_cell.csv", 4, 1, "time goes backwards");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5,0.1\n0.5,0.2\n");
  expect_error("load_cell.csv", 4, 1, "stands still");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5,nan\n");
  expect_error("load_cell.csv", 3, 2, "not a finite number");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5,0.1kg\n");
  expect_error("load_cell.csv", 3, 2, "is not a number");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5\n");
  expect_error("load_cell.csv", 3, 2, "has 1 cells where the header (line 1) has 2");
  write("load_cell.csv", "time_s,mass_kg\n0,0\n0.5,\n");
  expect_error("load_cell.csv", 3, 2, "mass_kg is empty");
  write("load_cell.csv", "time_s,mass_kg\n");
  expect_error("load_cell.csv", 0, 0, "no samples");
}

TEST_F(RecordingFolder, OutcomeValuesAreChecked) {
  const std::vector<std::function<void()>> cases = {
      [&] {
        write("outcomes.csv", "jammed\nperhaps\n");
        expect_error("outcomes.csv", 2, 1, "yes or no");
      },
      [&] {
        write("outcomes.csv", "mfi,flow_class\n0.4,plug\n");
        expect_error("outcomes.csv", 2, 2, "mass, funnel or no-flow");
      },
      [&] {
        write("outcomes.csv", "flow_rate_kg_s\n-0.3\n");
        expect_error("outcomes.csv", 2, 1, "cannot be negative");
      },
      [&] {
        write("outcomes.csv", "repeats\n2.5\n");
        expect_error("outcomes.csv", 2, 1, "whole number");
      },
      [&] {
        write("outcomes.csv", "jammed,flow_rate_kg_s\nyes,0.2\n");
        expect_error("outcomes.csv", 2, 0, "a jammed discharge has neither");
      },
      [&] {
        write("outcomes.csv", "mfi\n0.4\n0.5\n");
        expect_error("outcomes.csv", 3, 0, "one row of outcomes");
      },
  };
  for (const auto& c : cases) c();
}

// The study's 60 % recordings (cases/recordings/): each reads, its condition is the full-charge
// deck of its orifice, and its outcomes are the study's table (cases/data/paper_calibration_outcomes.csv).
TEST(StudyRecordings, The60PercentRecordingsCarryTheTablesOutcomes) {
  const fs::path source(SILO_SOURCE_DIR);
  std::ifstream table(source / "cases" / "data" / "paper_calibration_outcomes.csv");
  ASSERT_TRUE(table) << "no outcomes table";
  std::string line;
  int checked = 0;
  while (std::getline(table, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("moisture_pct", 0) == 0) continue;
    std::vector<std::string> cell;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cell.push_back(c);
    if (cell.at(0) != "60") continue;
    const std::string orifice = cell.at(1);
    const auto r = read_recording(source / "cases" / "recordings" / ("study60_d" + orifice));
    EXPECT_EQ(r.condition.case_file.filename().string(), "soy60_d" + orifice + ".prm");
    EXPECT_TRUE(fs::exists(r.condition.case_file)) << r.condition.case_file;
    ASSERT_TRUE(r.outcomes.jammed);
    EXPECT_EQ(*r.outcomes.jammed, cell.at(2) == "yes") << orifice;
    EXPECT_EQ(r.outcomes.repeats, 5);  // BRIEF.md: each condition was repeated five times
    if (cell.at(4).empty()) {
      EXPECT_FALSE(r.outcomes.flow_rate_kg_s) << orifice;
    } else {
      ASSERT_TRUE(r.outcomes.flow_rate_kg_s) << orifice;
      EXPECT_DOUBLE_EQ(*r.outcomes.flow_rate_kg_s, std::stod(cell.at(4))) << orifice;
    }
    if (!cell.at(5).empty()) {
      ASSERT_TRUE(r.outcomes.mfi && r.outcomes.mfi_sd && r.outcomes.discharge_time_s) << orifice;
      EXPECT_DOUBLE_EQ(*r.outcomes.discharge_time_s, std::stod(cell.at(3))) << orifice;
      EXPECT_DOUBLE_EQ(*r.outcomes.mfi, std::stod(cell.at(5))) << orifice;
      EXPECT_DOUBLE_EQ(*r.outcomes.mfi_sd, std::stod(cell.at(6))) << orifice;
    }
    EXPECT_EQ(r.outcomes.flow_class.value_or(""), cell.at(7)) << orifice;
    ++checked;
  }
  EXPECT_EQ(checked, 3);

  // The 40 mm jam alone, on the reduced charge of the same condition.
  const auto jam = read_recording(source / "cases" / "recordings" / "study60_d40_jam");
  EXPECT_EQ(jam.condition.case_file.parent_path().filename().string(), "reduced");
  EXPECT_EQ(jam.condition.case_file.filename().string(), "soy60_d40.prm");
  EXPECT_TRUE(fs::exists(jam.condition.case_file)) << jam.condition.case_file;
  ASSERT_TRUE(jam.outcomes.jammed);
  EXPECT_TRUE(*jam.outcomes.jammed);
  EXPECT_EQ(jam.outcomes.repeats, 5);
  EXPECT_EQ(jam.outcomes.flow_class.value_or(""), "no-flow");  // nothing discharged before the jam
  EXPECT_FALSE(jam.outcomes.flow_rate_kg_s || jam.outcomes.discharge_time_s || jam.outcomes.mfi);
}
