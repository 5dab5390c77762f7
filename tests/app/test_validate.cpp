// `silo validate` as a user runs it: the quick validation set (cases/validation/quick, 200-bean
// charges, two seeds), what its files must say of each other and of the measured outcomes, and the
// refusals of bad input.
#include "cli_support.hpp"

#include <fcntl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <csignal>
#include <map>
#include <set>

using namespace silo_cli_test;

namespace {

/// A CSV as rows of named text fields ('#' comment lines skipped).
std::vector<std::map<std::string, std::string>> read_table(const fs::path& file,
                                                           std::vector<std::string>* header = nullptr) {
  std::ifstream in(file);
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.emplace_back();
    if (names.empty()) {
      names = fields;
      continue;
    }
    EXPECT_EQ(fields.size(), names.size()) << file << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < fields.size(); ++i) row[names[i]] = fields[i];
    rows.push_back(row);
  }
  if (header) *header = names;
  return rows;
}

double number(const std::string& s) { return s.empty() ? std::nan("") : std::stod(s); }

const fs::path source(SILO_SOURCE_DIR);

/// `silo validate` of the one deck of `set`, one seed, no timed checkpoints, started in a process
/// group of its own; returns once its run is stepping (its log reports the settle phase), or -1
/// (a test failure) if it never does.
pid_t start_validate_until_stepping(const fs::path& set, const fs::path& out, const fs::path& log) {
  const pid_t pid = start_in_own_group({"validate", "--cases", set.string(), "--seeds", "1",
                                        "--checkpoint-interval", "0", "--out", out.string()},
                                       log);
  if (pid > 0 && !wait_for_text(out / "runs" / "soy12_d60" / "seed1.log", ": settle\n")) {
    ADD_FAILURE() << "the run never reached its settle phase: " << read(log);
    ::kill(pid, SIGTERM);  // validate passes it on to its run, which stops
    ::waitpid(pid, nullptr, 0);
    return -1;
  }
  return pid;
}

/// Every condition of the quick set ran with its seeds, and the printed table names each.
void every_condition_ran(const fs::path& out, const Result& quick) {
  const auto rows = read_table(out / "validation.csv");
  ASSERT_EQ(rows.size(), 12u);
  std::set<std::string> roles;
  for (const auto& r : rows) {
    const std::string name = "soy" + r.at("moisture_pct") + "_d" + r.at("orifice_mm");
    EXPECT_NE(quick.output.find("| " + name + " |"), std::string::npos)
        << name << " missing from the printed table";
    EXPECT_EQ(r.at("seeds_count"), "2");
    EXPECT_EQ(r.at("finished_count"), "2");
    for (int seed : {1, 2})
      EXPECT_TRUE(fs::exists(out / "runs" / name / ("seed" + std::to_string(seed)) / "dem" / "summary.json"))
          << name;
    // 12 % and 60 % are the study's calibration set; 20 % and 40 % are withheld.
    const bool measured = r.at("moisture_pct") == "12" || r.at("moisture_pct") == "60";
    EXPECT_EQ(r.at("role"), measured ? "calibration" : "prediction") << name;
    // A reduced charge is never compared with the study's MFI or peak sensor (they need 7 kg).
    if (measured && r.at("flow_class") != "no-flow") {
      EXPECT_EQ(r.at("check_mfi").rfind("n/a", 0), 0u) << name;
    }
  }
  // The procedure's density: every model bean, sphere or clump, carries the mass of a 12 % bean of
  // 1200 kg/m3 and d_mean 7.88 mm whose dry matter soaking kept, m_12 (1 - 0.12) / (1 - w). The
  // engine computes the clump's volume itself (the union of its spheres), so this checks the
  // generator's union volume too.
  const double m12 = 1200.0 * M_PI / 6.0 * std::pow(7.88e-3, 3);
  for (const auto& r : read_table(out / "runs.csv")) {
    const double w = number(r.at("moisture_pct")) / 100.0;
    // (the decks' densities have six digits)
    EXPECT_NEAR(number(r.at("charge_kg")) / 200.0 / (m12 * (1.0 - 0.12) / (1.0 - w)), 1.0, 1e-4)
        << r.at("moisture_pct") << " % beans";
  }
  // The seeds are different fills: their flow rates differ.
  const auto runs = read_table(out / "runs.csv");
  ASSERT_EQ(runs.size(), 24u);
  EXPECT_NE(runs[0].at("flow_rate_kg_s"), runs[1].at("flow_rate_kg_s"));
}

/// validation.csv is the mean of runs.csv against the measured file.
void table_adds_up(const fs::path& out) {
  const auto measured = read_table(source / "cases" / "data" / "paper_calibration_outcomes.csv");
  const auto runs = read_table(out / "runs.csv");
  for (const auto& r : read_table(out / "validation.csv")) {
    const std::string name = r.at("moisture_pct") + "/" + r.at("orifice_mm");
    std::vector<double> rates;
    unsigned int jams = 0;
    for (const auto& run : runs)
      if (run.at("moisture_pct") == r.at("moisture_pct") && run.at("orifice_mm") == r.at("orifice_mm")) {
        if (run.at("jammed_1") == "1")
          ++jams;
        else
          rates.push_back(number(run.at("flow_rate_kg_s")));
      }
    EXPECT_EQ(std::to_string(jams), r.at("jammed_count")) << name;
    // The procedure's jam: at least half the seeds; a jammed condition has no flow rate.
    const bool jammed = jams > 0 && 2 * jams >= jams + rates.size();
    EXPECT_EQ(r.at("flow_class") == "no-flow", jammed) << name;
    if (jammed) {
      EXPECT_EQ(r.at("flow_rate_kg_s"), "") << name;
      continue;
    }
    double mean = 0.0;
    for (double x : rates) mean += x / static_cast<double>(rates.size());
    if (!rates.empty()) {
      EXPECT_NEAR(number(r.at("flow_rate_kg_s")), mean, 1e-12 * mean) << name;
    }
    for (const auto& m : measured) {
      if (m.at("moisture_pct") != r.at("moisture_pct") || m.at("orifice_mm") != r.at("orifice_mm")) continue;
      EXPECT_EQ(m.at("flow_class"), r.at("measured_flow_class")) << name;
      if (m.at("flow_rate_kg_s").empty() || rates.empty()) continue;
      const double meas = number(m.at("flow_rate_kg_s"));
      EXPECT_DOUBLE_EQ(number(r.at("measured_flow_rate_kg_s")), meas) << name;
      EXPECT_NEAR(number(r.at("flow_rate_error_1")), (mean - meas) / meas, 1e-12) << name;
      const bool within = std::abs(number(r.at("flow_rate_error_1"))) <= 0.10 &&
                          std::abs(number(r.at("discharge_time_error_1"))) <= 0.10;
      // ("fail (N seeds still flowing at the time limit)" is a fail too)
      EXPECT_EQ(r.at("check_flow").substr(0, 4), within ? "pass" : "fail") << name;
    }
  }
}

/// mfi.csv carries each run's marker layer as its summary.json has it, the index's standard error
/// included: the first-order error of v_wall / v_center from the classes' spread, and none where a
/// class had fewer than two markers or the centre did not descend.
void mfi_table_is_the_runs_marker_layers(const fs::path& out) {
  const auto rows = read_table(out / "mfi.csv");
  ASSERT_EQ(rows.size(), 24u);
  std::size_t with_error = 0;
  for (const auto& r : rows) {
    const fs::path run = out / "runs" / ("soy" + r.at("moisture_pct") + "_d" + r.at("orifice_mm")) /
                         ("seed" + r.at("seed_1")) / "dem" / "summary.json";
    const auto s = nlohmann::json::parse(read(run));
    const double n_w = s.at("mfi_n_wall").get<double>(), n_c = s.at("mfi_n_center").get<double>();
    EXPECT_EQ(number(r.at("markers_wall_count")), n_w) << run;
    EXPECT_EQ(number(r.at("markers_center_count")), n_c) << run;
    const double v_w = s.at("mfi_v_wall_m_s").get<double>(), v_c = s.at("mfi_v_center_m_s").get<double>();
    if (n_w < 2 || n_c < 2 || !(v_c > 0.0)) {
      EXPECT_EQ(r.at("mfi_standard_error_1"), "") << run;
      EXPECT_TRUE(s.at("mfi_standard_error").is_null()) << run;
      continue;
    }
    // (written as the ratio's relative errors: the same first-order error, another form)
    const double w = s.at("mfi_v_wall_sd_m_s").get<double>(),
                 c = s.at("mfi_v_center_sd_m_s").get<double>() / v_c;
    const double se = std::sqrt(w * w / n_w / (v_c * v_c) + (v_w / v_c) * (v_w / v_c) * c * c / n_c);
    EXPECT_NEAR(number(r.at("mfi_standard_error_1")), se, 1e-12 + 1e-9 * se) << run;
    ++with_error;
  }
  // (the quick set's classes hold 2-6 centre markers: most rows have an error to check)
  EXPECT_GT(with_error, 0u);
}

/// predictions.csv has the study's columns and says what the table says; the page has its figures.
void predictions_and_page(const fs::path& out) {
  std::vector<std::string> header;
  const auto predictions = read_table(out / "predictions.csv", &header);
  EXPECT_EQ(header, (std::vector<std::string>{"moisture_pct", "orifice_mm", "jammed", "flow_rate_kg_s",
                                              "flow_rate_sd", "discharge_time_s", "mfi", "mfi_sd",
                                              "flow_class", "peak_pressure_sensor"}));
  const auto table = read_table(out / "validation.csv");
  ASSERT_EQ(predictions.size(), table.size());
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    const auto& p = predictions[i];
    EXPECT_EQ(p.at("moisture_pct"), table[i].at("moisture_pct"));
    EXPECT_EQ(p.at("flow_rate_kg_s"), table[i].at("flow_rate_kg_s"));
    ASSERT_TRUE(p.at("jammed") == "yes" || p.at("jammed") == "no") << p.at("jammed");
    // The study's reading of the index: no flow when jammed, mass flow above an MFI of 0.3 (its
    // 0.30 is funnel flow), no class where the marker layer measured nothing.
    const std::string expected = p.at("jammed") == "yes"     ? "no-flow"
                                 : p.at("mfi").empty()       ? ""
                                 : number(p.at("mfi")) > 0.3 ? "mass"
                                                             : "funnel";
    EXPECT_EQ(p.at("flow_class"), expected);
  }
  const std::string page = read(out / "report" / "index.html");
  EXPECT_NE(page.find("soy60_d60"), std::string::npos);
  EXPECT_NE(page.find("id=\"parity\""), std::string::npos);
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    std::size_t svgs = 0;
    for (std::size_t at = page.find("<svg"); at != std::string::npos; at = page.find("<svg", at + 1)) ++svgs;
    EXPECT_EQ(svgs, 2u) << "the parity plot and the mass profiles";
  }
}

// One process runs the quick set (ctest runs each test in a process of its own, so a shared fixture
// would run it once per test), then checks its files, a resume and a refusal.
TEST_F(SiloCli, ValidateQuickRunsTheSetAndItsFilesAgree) {
  const fs::path out = dir_ / "validate";
  const Result quick = run("validate --quick --out " + out.string());
  ASSERT_EQ(quick.exit_code, 0) << quick.output;
  every_condition_ran(out, quick);
  table_adds_up(out);
  mfi_table_is_the_runs_marker_layers(out);
  predictions_and_page(out);

  // --resume keeps the finished runs and writes the same table.
  const std::string before = read(out / "validation.csv");
  const Result again = run("validate --quick --resume --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("(24 kept from an earlier run)"), std::string::npos) << again.output;
  EXPECT_EQ(read(out / "validation.csv"), before);

  // The predictions are written once. A --resume that would change a row keeps the file's row and
  // writes its own rows to predictions.new.csv, with a warning naming the condition.
  const std::string predictions = read(out / "predictions.csv");
  const auto row = predictions.find("\n20,50,");
  ASSERT_NE(row, std::string::npos) << predictions;
  std::string edited = predictions;
  edited.replace(row + 1, predictions.find('\n', row + 1) - row - 1, "20,50,no,99,,,,,mass,");
  { std::ofstream(out / "predictions.csv") << edited; }
  const Result changed = run("validate --quick --resume --moisture 20 --out " + out.string());
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("WARNING"), std::string::npos) << changed.output;
  EXPECT_NE(changed.output.find("already predicts soy20_d50 otherwise"), std::string::npos) << changed.output;
  EXPECT_EQ(read(out / "predictions.csv"), edited);
  const auto fresh = read_table(out / "predictions.new.csv");
  ASSERT_EQ(fresh.size(), 3u);
  EXPECT_EQ(fresh[1].at("orifice_mm"), "50");
  EXPECT_NE(fresh[1].at("flow_rate_kg_s"), "99");
  // A run of one moisture keeps the other moistures' rows and adds none it already has.
  { std::ofstream(out / "predictions.csv") << predictions; }
  const Result one = run("validate --quick --resume --moisture 12 --out " + out.string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(one.output.find("WARNING"), std::string::npos) << one.output;
  EXPECT_EQ(read(out / "predictions.csv"), predictions);

  // A used folder is refused without --force.
  const Result refused = run("validate --quick --out " + out.string());
  EXPECT_EQ(refused.exit_code, 3) << refused.output;
  EXPECT_NE(refused.output.find("is not empty"), std::string::npos) << refused.output;
}

TEST_F(SiloCli, ValidateRefusesABadMeasuredFileWithItsLineAndColumnBeforeAnyRun) {
  const fs::path bad = dir_ / "measured.csv";
  std::ifstream in(source / "cases" / "data" / "paper_calibration_outcomes.csv");
  std::ofstream out(bad);
  unsigned int line_no = 0, bad_line = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.rfind("12,50,", 0) == 0) {
      line.replace(line.find(",mass,"), 6, ",plug,");
      bad_line = line_no;
    }
    out << line << "\n";
  }
  out.close();
  ASSERT_GT(bad_line, 0u);
  const fs::path result = dir_ / "out";
  const Result r = run("validate --quick --measured " + bad.string() + " --out " + result.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":" + std::to_string(bad_line) + ": column flow_class: 'plug'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(result)) << "nothing may be written for bad input";
}

TEST_F(SiloCli, ValidateRefusesTwoDecksOfOneCondition) {
  const fs::path set = dir_ / "set";
  fs::create_directories(set);
  fs::copy_file(source / "cases" / "validation" / "quick" / "soy12_d40.prm", set / "a.prm");
  fs::copy_file(source / "cases" / "validation" / "quick" / "soy12_d40.prm", set / "b.prm");
  const fs::path result = dir_ / "out";
  const Result r = run("validate --cases " + set.string() + " --out " + result.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is condition soy12_d40"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(result));
}

// A validate stopped by SIGTERM stops its runs at a checkpoint and writes no table; --resume
// continues them to the table an uninterrupted validate writes (the runs resume bitwise). The
// signal goes to validate's whole process group, as Ctrl-C and `timeout` send it: the runs must
// still get it once (silo dem takes a second signal as "end at once, without a checkpoint"). Two
// signals sent together often merge into one before silo dem sees them, so this test does not
// always catch validate passing on a signal its runs already had; it does catch a lost one.
TEST_F(SiloCli, ValidateStoppedBySignalResumesItsRunsFromTheirCheckpoints) {
  const fs::path set = dir_ / "set";
  fs::create_directories(set);
  fs::copy_file(source / "cases" / "validation" / "quick" / "soy12_d60.prm", set / "soy12_d60.prm");
  const std::string common = "validate --cases " + set.string() + " --seeds 1 --checkpoint-interval 0 --out ";

  const fs::path reference = dir_ / "reference";
  const Result whole = run(common + reference.string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;

  // Signal validate's whole process group (one of its own, so that the signal spares this test)
  // once its run is stepping (its log reports the settle phase).
  const fs::path out = dir_ / "stopped", log = dir_ / "stopped.log";
  const pid_t pid = start_validate_until_stepping(set, out, log);
  ASSERT_GT(pid, 0);
  ::kill(-pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  const std::string stopped = read(log);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << stopped;
  EXPECT_NE(stopped.find("soy12_d60 seed 1: stopped at its checkpoint"), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("no table written. Continue with: "), std::string::npos) << stopped;
  EXPECT_TRUE(fs::exists(out / "runs" / "soy12_d60" / "seed1" / "dem" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "validation.csv"));
  EXPECT_NE(read(out / "manifest.json").find("\"interrupted\""), std::string::npos);

  const Result resumed = run(common + out.string() + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("1 continued from their checkpoints"), std::string::npos) << resumed.output;
  const fs::path run_log = out / "runs" / "soy12_d60" / "seed1.log";
  EXPECT_NE(read(run_log).find("silo: resumed from"), std::string::npos) << read(run_log);
  EXPECT_EQ(read(out / "validation.csv"), read(reference / "validation.csv"));
  auto runs = read_table(out / "runs.csv"), reference_runs = read_table(reference / "runs.csv");
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_EQ(reference_runs.size(), 1u);
  runs[0].erase("wall_clock_s");
  reference_runs[0].erase("wall_clock_s");
  EXPECT_EQ(runs[0], reference_runs[0]);

  // A deck changed since (a new fit) does not keep the runs of the old one.
  std::string deck = read(set / "soy12_d60.prm");
  const std::string entry = "set Friction         = ";  // Particle-particle's, the first
  const std::size_t at = deck.find(entry);
  ASSERT_NE(at, std::string::npos);
  deck.replace(at + entry.size(), deck.find('\n', at) - at - entry.size(), "0.3");
  std::ofstream(set / "soy12_d60.prm") << deck;
  const Result stale = run(common + out.string() + " --resume");
  EXPECT_EQ(stale.exit_code, 3) << stale.output;
  EXPECT_NE(stale.output.find("it ran another deck than"), std::string::npos) << stale.output;
  EXPECT_NE(stale.output.find("(Particle-particle/Friction: "), std::string::npos) << stale.output;
}

// One request delivered twice (as `timeout` does, to the process and to its group, milliseconds
// apart) is one request: the runs stop at their checkpoints and are not ended at once. Before the
// repeat window (app stop_signal.hpp) validate took the second copy for "end at once".
TEST_F(SiloCli, ValidateTakesASignalDeliveredTwiceAsOneRequest) {
  const fs::path set = dir_ / "set";
  fs::create_directories(set);
  fs::copy_file(source / "cases" / "validation" / "quick" / "soy12_d60.prm", set / "soy12_d60.prm");
  const fs::path out = dir_ / "stopped", log = dir_ / "stopped.log";
  const pid_t pid = start_validate_until_stepping(set, out, log);
  ASSERT_GT(pid, 0);
  ::kill(pid, SIGTERM);
  ::usleep(5000);
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string stopped = read(log);
  ASSERT_TRUE(WIFEXITED(status)) << stopped;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << stopped;
  EXPECT_EQ(stopped.find("a second signal"), std::string::npos) << stopped;
  EXPECT_NE(stopped.find("soy12_d60 seed 1: stopped at its checkpoint"), std::string::npos) << stopped;
  EXPECT_TRUE(fs::exists(out / "runs" / "soy12_d60" / "seed1" / "dem" / "checkpoint.bin"));
}

// --seeds-for gives the named conditions another seed count (a fit's grid point: three seeds where
// the jam decides, one elsewhere); a name that is no condition of the set, or not NAME=N, is refused
// before anything is written.
TEST_F(SiloCli, ValidateRunsMoreSeedsOnlyWhereSeedsForNamesThem) {
  const fs::path result = dir_ / "out";
  const Result r =
      run("validate --quick --moisture 12 --seeds 1 --seeds-for soy12_d40=2 --out " + result.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 conditions x 1 seeds (soy12_d40: 2) = 4 runs"), std::string::npos) << r.output;
  std::map<std::string, int> runs_of;
  for (const auto& row : read_table(result / "runs.csv")) ++runs_of["soy12_d" + row.at("orifice_mm")];
  EXPECT_EQ(runs_of, (std::map<std::string, int>{{"soy12_d40", 2}, {"soy12_d50", 1}, {"soy12_d60", 1}}));
  for (const auto& row : read_table(result / "validation.csv"))
    EXPECT_EQ(row.at("seeds_count"), row.at("orifice_mm") == "40" ? "2" : "1") << row.at("orifice_mm");
  EXPECT_TRUE(fs::exists(result / "runs" / "soy12_d40" / "seed2" / "dem" / "summary.json"));
  EXPECT_FALSE(fs::exists(result / "runs" / "soy12_d50" / "seed2"));
  EXPECT_NE(read(result / "manifest.json").find("\"seeds_for\""), std::string::npos);

  const fs::path refused = dir_ / "refused";
  const Result unknown =
      run("validate --quick --moisture 12 --seeds-for soy60_d40=3 --out " + refused.string());
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(
      unknown.output.find("has no deck of condition soy60_d40 among --moisture's (--seeds-for soy60_d40=3)"),
      std::string::npos)
      << unknown.output;
  const Result malformed = run("validate --quick --seeds-for soy12_d40 --out " + refused.string());
  EXPECT_NE(malformed.exit_code, 0) << malformed.output;
  EXPECT_NE(malformed.output.find("expected CONDITION=N"), std::string::npos) << malformed.output;
  EXPECT_FALSE(fs::exists(refused));
}

TEST_F(SiloCli, ValidateRefusesAMoistureWithoutADeck) {
  const fs::path result = dir_ / "out";
  const Result r = run("validate --quick --moisture 12,30 --out " + result.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("has no deck of 30 % moisture (--moisture)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(result));
}

}  // namespace
