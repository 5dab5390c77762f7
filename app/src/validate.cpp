#include "silo/app/validate.hpp"

#include "silo/app/atomic_file.hpp"
#include "silo/app/dem_driver.hpp"
#include "silo/app/figures.hpp"
#include "silo/app/json_fields.hpp"
#include "silo/app/manifest.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/parameters.hpp"
#include "silo/app/report.hpp"
#include "silo/app/stop_signal.hpp"
#include "silo/app/validation_table.hpp"
#include "silo/app/version.hpp"
#include "silo/coupling/dem_output.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace silo::app {

namespace fs = std::filesystem;

namespace {

const double nan_value = std::nan("");

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(trim(f));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

using json_fields::flag;
using json_fields::num;

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}
std::string percent(double rel) { return std::isfinite(rel) ? fixed(100.0 * rel, 1) + " %" : "-"; }

/// One condition of the validation set: its deck and, if the study measured it, the outcome.
struct Condition {
  int moisture_pct = 0;
  int orifice_mm = 0;
  fs::path deck;
  CaseParameters params;
  const MeasuredOutcome* measured = nullptr;
  std::string name() const { return condition_name(moisture_pct, orifice_mm); }
};

/// How many seeds a condition runs: its --seeds-for count, else --seeds.
unsigned int seeds_of(const ValidateOptions& o, const Condition& c) {
  const auto it = o.seeds_for.find(c.name());
  return it != o.seeds_for.end() ? it->second : o.seeds;
}

/// "1 seeds", or "1 seeds (soy60_d40: 3)" where --seeds-for gives some conditions another count.
std::string seeds_text(const ValidateOptions& o) {
  std::string text = std::to_string(o.seeds) + " seeds";
  if (o.seeds_for.empty()) return text;
  std::string each;
  for (const auto& [name, n] : o.seeds_for)
    each += (each.empty() ? "" : ", ") + name + ": " + std::to_string(n);
  return text + " (" + each + ")";
}

/// One seed of one condition, as `silo dem` left it.
struct RunResult : SeedOutcome {
  std::size_t condition = 0;
  unsigned int seed = 0;
  fs::path directory;
  std::string failure;  ///< why not finished, when not
  double mfi_v_wall_m_s = nan_value;
  double mfi_v_center_m_s = nan_value;
  double mfi_n_wall = nan_value;
  double mfi_n_center = nan_value;
  double mfi_standard_error = nan_value;  ///< from the markers' spread (MarkerLayer::Result)
  double bulk_density_kg_m3 = nan_value;
  double wall_clock_s = nan_value;
  std::vector<double> time_s, discharged_kg;  ///< the load cell
};

void read_run_files(RunResult& r);

/// Reads a run's outputs; a run whose files cannot be read has not finished (r.failure says why).
void read_run(RunResult& r) {
  try {
    read_run_files(r);
  } catch (const std::exception& e) {
    r.finished = false;
    r.failure = std::string(e.what()) + " (remove the run's folder to run it again)";
  }
}

void read_run_files(RunResult& r) {
  const fs::path dem = r.directory / "dem";
  std::ifstream in(dem / "summary.json");
  if (!in) {
    r.failure = "no dem/summary.json";
    return;
  }
  nlohmann::json s;
  try {
    in >> s;
  } catch (const std::exception& e) {
    r.failure = std::string("dem/summary.json unreadable: ") + e.what();
    return;
  }
  r.finished = true;
  r.jammed = flag(s, "jammed");
  r.emptied = flag(s, "emptied");
  r.stopped_with_residue = flag(s, "stopped_with_residue");
  r.charge_kg = num(s, "charge_kg");
  // (bodies_inserted less n_particles: the beans that went over the brim while pouring)
  r.brim_full = num(s, "bodies_inserted") > num(s, "n_particles");
  r.flow_rate_kg_s = num(s, "flow_rate_kg_s");
  r.discharge_time_s = num(s, "discharge_time_s");
  r.mfi_v_wall_m_s = num(s, "mfi_v_wall_m_s");
  r.mfi_v_center_m_s = num(s, "mfi_v_center_m_s");
  r.mfi_n_wall = num(s, "mfi_n_wall");
  r.mfi_n_center = num(s, "mfi_n_center");
  r.mfi_standard_error = num(s, "mfi_standard_error");  // (NaN from builds before it was written)
  r.mfi = marker_mfi(r.mfi_v_wall_m_s, r.mfi_v_center_m_s, r.mfi_n_wall, r.mfi_n_center);
  r.wall_clock_s = num(s, "wall_clock_s");
  if (const auto rest = s.find("rest"); rest != s.end())
    r.bulk_density_kg_m3 = num(*rest, "bulk_density_kg_m3");

  const coupling::NumericTable load_cell = coupling::read_numeric_csv(dem / "mass.csv");
  r.time_s = load_cell["time_s"];
  r.discharged_kg = load_cell["discharged_kg"];

  // The wall sensors over the middle half of the discharge (sensor clock: since the run started),
  // as bench/paper-sensor-table reads them; a jammed run has no discharge to read.
  if (r.jammed || !std::isfinite(r.discharge_time_s)) return;
  const double open = num(s, "open_time_s");
  const double t0 = open + 0.25 * r.discharge_time_s, t1 = open + 0.75 * r.discharge_time_s;
  const coupling::NumericTable sensors = coupling::read_numeric_csv(dem / "wall_sensors.csv");
  const auto& t = sensors["time_s"];
  const std::vector<std::string>& sensor_names = wall_sensor_names();
  for (std::size_t k = 0; k < sensor_names.size(); ++k) {
    const auto& p = sensors[sensor_names[k] + "_Pa"];
    std::vector<double> in_window;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t0 && t[i] <= t1) in_window.push_back(p[i]);
    r.sensor_mean_Pa[k] = sample_mean(in_window);
  }
  double highest = -1.0;
  for (std::size_t k = 0; k < sensor_names.size(); ++k)
    if (std::isfinite(r.sensor_mean_Pa[k]) && r.sensor_mean_Pa[k] > highest) {
      highest = r.sensor_mean_Pa[k];
      r.peak_sensor = sensor_names[k];
    }
}

ConditionOutcome combine(const Condition& c, const std::vector<RunResult>& runs, std::size_t index) {
  std::vector<SeedOutcome> seeds;
  for (const RunResult& r : runs)
    if (r.condition == index) seeds.push_back(r);
  // The study's charge is the deck's Fill mass; a deck with a Fill count charges fewer beans.
  return combine_seeds(seeds, c.params.procedure.fill_mass_kg, c.measured);
}

/// How a run is started: afresh in a new folder, afresh over what an earlier attempt left in its
/// folder, or continued from its checkpoint.
enum class RunStart { fresh, redo, resume };

fs::path checkpoint_of(const RunResult& r) { return r.directory / "dem" / "checkpoint.bin"; }

/// Starts `silo dem` for one run; returns its pid. Its stdout and stderr go to DIR.log (appended
/// to when the run is continued, so that the log tells the whole run).
pid_t start_run(const ValidateOptions& o, const Condition& c, const RunResult& r, RunStart how) {
  std::vector<std::string> args = {o.executable.string(),
                                   "dem",
                                   c.deck.string(),
                                   "--seed",
                                   std::to_string(r.seed),
                                   "--threads",
                                   std::to_string(o.threads_per_run),
                                   "--checkpoint-interval",
                                   csv_number(o.checkpoint_interval_s),
                                   "--out",
                                   r.directory.string()};
  if (how == RunStart::redo) args.emplace_back("--force");
  if (how == RunStart::resume) args.emplace_back("--resume");
  const std::string log = r.directory.string() + ".log";
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("silo validate: cannot start a run (fork failed)");
  if (pid == 0) {
    // A process group of its own: a Ctrl-C or a group kill reaches validate alone, which passes
    // one SIGTERM on (silo dem takes a second signal as "end at once, no checkpoint").
    ::setpgid(0, 0);
    const int fd =
        ::open(log.c_str(), O_WRONLY | O_CREAT | (how == RunStart::resume ? O_APPEND : O_TRUNC), 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // (also here: the group must exist before a signal is passed on)
  return pid;
}

/// The last progress line of a run's log ("[discharge] t = 12.3 s simulated, ..."), without its
/// "silo: " prefix; empty before the first.
std::string last_progress_line(const RunResult& r) {
  std::ifstream log(r.directory.string() + ".log");
  std::string line, last;
  while (std::getline(log, line))
    if (line.rfind("silo: [", 0) == 0) last = line.substr(6);
  return last;
}

volatile std::sig_atomic_t validate_stop_signal = 0;
volatile std::sig_atomic_t validate_stop_signals = 0;  ///< how many requests have come
StopSignalClock first_validate_stop_signal_ns{0};
extern "C" void on_validate_stop_signal(int signal_number) {
  // (a signal within the repeat window of the first is the same request: stop_signal.hpp)
  if (!stop_signal_is_new_request(first_validate_stop_signal_ns)) return;
  if (validate_stop_signal == 0) validate_stop_signal = signal_number;
  validate_stop_signals = validate_stop_signals + 1;
}

/// SIGINT, SIGTERM and SIGHUP ask the runs to stop at a checkpoint instead of ending validate at
/// once; restored on leaving. The runs are in process groups of their own, so validate passes the
/// first request on as one SIGTERM, which stops them at a checkpoint; a second request (a second
/// or more after the first) ends them at once with SIGKILL, as a second signal does a `silo dem`
/// run in a terminal (a SIGTERM could fall in the runs' own repeat window).
class ValidateStopGuard {
public:
  ValidateStopGuard() {
    validate_stop_signal = 0;
    validate_stop_signals = 0;
    first_validate_stop_signal_ns = 0;
    struct sigaction action = {};
    action.sa_handler = on_validate_stop_signal;
    sigemptyset(&action.sa_mask);
    for (const int s : signals_) sigaddset(&action.sa_mask, s);
    for (std::size_t k = 0; k < signals_.size(); ++k) sigaction(signals_[k], &action, &old_[k]);
  }
  ~ValidateStopGuard() {
    for (std::size_t k = 0; k < signals_.size(); ++k) sigaction(signals_[k], &old_[k], nullptr);
  }
  ValidateStopGuard(const ValidateStopGuard&) = delete;
  ValidateStopGuard& operator=(const ValidateStopGuard&) = delete;

private:
  static constexpr std::array<int, 3> signals_ = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_ = {};
};

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  std::ostringstream out;
  if (s < 120)
    out << static_cast<long>(std::lround(s)) << " s";
  else
    out << fixed(s / 60.0, 1) << " min";
  return out.str();
}

/// Runs every run without a summary.json (all of them unless --resume), --jobs at a time, seed by
/// seed. Returns 0, or the signal that stopped it (its runs stopped at a checkpoint).
int run_all(const ValidateOptions& o, const std::vector<Condition>& conditions,
            std::vector<RunResult>& runs) {
  std::vector<std::size_t> todo;
  std::size_t continued = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (o.resume && fs::exists(runs[i].directory / "dem" / "summary.json")) continue;
    todo.push_back(i);
    if (o.resume && fs::exists(checkpoint_of(runs[i]))) ++continued;
  }
  std::stable_sort(todo.begin(), todo.end(),
                   [&](std::size_t a, std::size_t b) { return runs[a].seed < runs[b].seed; });
  std::cout << "silo validate: " << conditions.size() << " conditions x " << seeds_text(o) << " = "
            << runs.size() << " runs";
  if (todo.size() != runs.size())
    std::cout << " (" << runs.size() - todo.size() << " kept from an earlier run)";
  if (continued > 0) std::cout << ", " << continued << " continued from their checkpoints";
  std::cout << ", " << o.jobs << " at a time, " << o.threads_per_run << " thread(s) each" << std::endl;

  const ValidateStopGuard stop_guard;
  const auto start = std::chrono::steady_clock::now();
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto last_status = start;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  std::sig_atomic_t passed_on = 0;  // the stop signals sent on to the runs
  while (done < todo.size() && !(validate_stop_signal != 0 && running.empty())) {
    while (validate_stop_signal == 0 && running.size() < o.jobs && next < todo.size()) {
      RunResult& r = runs[todo[next++]];
      const RunStart how = o.resume && fs::exists(checkpoint_of(r)) ? RunStart::resume
                           : o.force || fs::exists(r.directory)     ? RunStart::redo
                                                                    : RunStart::fresh;
      // A redo's folder may hold an earlier run's summary, which `silo dem --force` leaves until
      // its own: a redo stopped before that must not pass for finished at the next --resume.
      if (how == RunStart::redo) fs::remove(r.directory / "dem" / "summary.json");
      running[start_run(o, conditions[r.condition], r, how)] = todo[next - 1];
    }
    if (passed_on < validate_stop_signals) {
      for (const auto& [pid, index] : running) ::kill(pid, passed_on == 0 ? SIGTERM : SIGKILL);
      std::cout << "silo validate: "
                << (passed_on == 0
                        ? "stopping on signal " + std::to_string(validate_stop_signal) + ": the " +
                              std::to_string(running.size()) + " run(s) in progress write their checkpoints"
                        : "a second signal: the runs end at once, from their last checkpoints")
                << std::endl;
      passed_on = validate_stop_signals;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR)
      throw std::runtime_error("silo validate: lost track of its runs (waitpid failed)");
    if (pid <= 0) {
      if (validate_stop_signal == 0 && !running.empty() &&
          seconds_since(last_status) >= o.progress_interval_s) {
        last_status = std::chrono::steady_clock::now();
        for (const auto& [run_pid, index] : running) {
          const RunResult& r = runs[index];
          const std::string line = last_progress_line(r);
          std::cout << "silo validate: running " << conditions[r.condition].name() << " seed " << r.seed
                    << ": " << (line.empty() ? "starting" : line) << std::endl;
        }
      }
      ::usleep(200000);  // a signal ends the sleep early
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    RunResult& r = runs[it->second];
    running.erase(it);
    if (validate_stop_signal != 0 && !fs::exists(r.directory / "dem" / "summary.json")) {
      std::cout << "silo validate: " << conditions[r.condition].name() << " seed " << r.seed << ": "
                << (fs::exists(checkpoint_of(r))
                        ? "stopped at its checkpoint"
                        : "stopped before its first checkpoint (--resume starts it again)")
                << std::endl;
      continue;
    }
    ++done;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    read_run(r);
    if (code != 0) {
      r.finished = false;
      r.failure = "silo dem exited with " + std::to_string(code) + " (see " +
                  r.directory.filename().string() + ".log)";
    }
    const double elapsed = seconds_since(start);
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(todo.size() - done);
    std::cout << "silo validate: " << done << "/" << todo.size() << " " << conditions[r.condition].name()
              << " seed " << r.seed << ": ";
    if (!r.finished)
      std::cout << "FAILED, " << r.failure;
    else if (r.jammed)
      std::cout << "jammed";
    else
      std::cout << fixed(r.flow_rate_kg_s, 3) << " kg/s, MFI " << fixed(r.mfi, 2);
    std::cout << "; elapsed " << duration_text(elapsed) << ", ETA " << duration_text(eta) << std::endl;
  }
  if (validate_stop_signal != 0) return validate_stop_signal;
  for (RunResult& r : runs)
    if (!r.finished && r.failure.empty()) read_run(r);  // the runs kept by --resume
  return 0;
}

/// predictions.csv: every condition as the model predicts it, in the study's columns, written
/// once (merge_predictions): a later run adds rows and changes none, but by --force; where it
/// would change one, its rows go to predictions.new.csv instead, with a warning. A condition with
/// a failed run gets no row.
void write_predictions(const ValidateOptions& o, const std::vector<Condition>& conditions,
                       const std::vector<ConditionOutcome>& results) {
  const fs::path file = o.output_directory / "predictions.csv";
  std::map<std::pair<int, int>, std::string> rows;
  std::string fresh = std::string(predictions_header) + "\n";
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const Condition& c = conditions[i];
    const ConditionOutcome& x = results[i];
    std::string& row = rows[{c.moisture_pct, c.orifice_mm}];
    if (x.finished < x.runs) {
      std::cerr << "silo validate: no prediction for " << c.name() << ": a run of it did not finish\n";
      continue;
    }
    row = prediction_row(c.moisture_pct, c.orifice_mm, x);
    fresh += row + "\n";
  }
  std::string earlier;
  if (std::ifstream in(file); in) {
    std::ostringstream text;
    text << in.rdbuf();
    earlier = text.str();
  }
  const PredictionsMerge merge = merge_predictions(earlier, rows, o.force);
  if (!merge.earlier_readable || !merge.changed.empty()) {
    write_atomically(o.output_directory / "predictions.new.csv", [&](std::ostream& f) { f << fresh; });
    std::string names;
    for (const std::string& n : merge.changed) names += (names.empty() ? "" : ", ") + n;
    std::cerr << "silo validate: WARNING: " << file.string()
              << (merge.earlier_readable ? " already predicts " + names + " otherwise"
                                         : " is not a predictions table of this form")
              << (o.force ? "; --force replaced it"
                          : "; the predictions are written once, so it keeps its rows")
              << ", and this run's are in predictions.new.csv\n";
  }
  if (merge.file_changes) write_atomically(file, [&](std::ostream& f) { f << merge.file_text; });
}

void write_outputs(const ValidateOptions& o, const std::vector<Condition>& conditions,
                   const std::vector<RunResult>& runs, const std::vector<ConditionOutcome>& results) {
  const fs::path& dir = o.output_directory;
  write_atomically(dir / "runs.csv", [&](std::ostream& f) {
    f << "# silo validate: one row per run (seed) of every condition; jammed/emptied/finished 1 or 0;\n"
      << "# time_limited 1: still flowing when the deck's Maximum discharge time ended the run\n"
      << "moisture_pct,orifice_mm,seed_1,finished_1,jammed_1,emptied_1,charge_kg,flow_rate_kg_s,"
         "discharge_time_s,mfi_1,bulk_density_at_rest_kg_m3,A_discharge_Pa,B_discharge_Pa,C_discharge_Pa,"
         "D_discharge_Pa,E_discharge_Pa,peak_pressure_sensor,wall_clock_s,stopped_with_residue_1,time_"
         "limited_1\n";
    for (const RunResult& r : runs) {
      const Condition& c = conditions[r.condition];
      f << c.moisture_pct << "," << c.orifice_mm << "," << r.seed << "," << r.finished << "," << r.jammed
        << "," << r.emptied << "," << csv_number(r.charge_kg) << "," << csv_number(r.flow_rate_kg_s) << ","
        << csv_number(r.discharge_time_s) << "," << csv_number(r.mfi) << ","
        << csv_number(r.bulk_density_kg_m3);
      for (double p : r.sensor_mean_Pa) f << "," << csv_number(p);
      f << "," << r.peak_sensor << "," << csv_number(r.wall_clock_s) << "," << r.stopped_with_residue << ","
        << r.time_limited() << "\n";
    }
  });
  write_atomically(dir / "mfi.csv", [&](std::ostream& f) {
    f << "# silo validate: the marker layer of every run (MFI = v_wall / v_center, beans tracked in each "
         "class; mfi_standard_error_1 from the spread of the markers' velocities, empty below two "
         "markers in a class or where the centre did not descend)\n"
      << "moisture_pct,orifice_mm,seed_1,mfi_1,v_wall_m_s,v_center_m_s,markers_wall_count,markers_center_"
         "count,"
         "charge_kg,mfi_standard_error_1\n";
    for (const RunResult& r : runs) {
      const Condition& c = conditions[r.condition];
      f << c.moisture_pct << "," << c.orifice_mm << "," << r.seed << "," << csv_number(r.mfi) << ","
        << csv_number(r.mfi_v_wall_m_s) << "," << csv_number(r.mfi_v_center_m_s) << ","
        << csv_number(r.mfi_n_wall) << "," << csv_number(r.mfi_n_center) << "," << csv_number(r.charge_kg)
        << "," << csv_number(r.mfi_standard_error) << "\n";
    }
  });
  write_atomically(dir / "mass_profiles.csv", [&](std::ostream& f) {
    f << "# silo validate: every run's load cell, discharged mass against time since the gate opened\n"
      << "moisture_pct,orifice_mm,seed_1,time_s,discharged_kg\n";
    for (const RunResult& r : runs)
      for (std::size_t i = 0; i < r.time_s.size(); ++i)
        f << conditions[r.condition].moisture_pct << "," << conditions[r.condition].orifice_mm << ","
          << r.seed << "," << csv_number(r.time_s[i]) << "," << csv_number(r.discharged_kg[i]) << "\n";
  });
  write_atomically(dir / "validation.csv", [&](std::ostream& f) {
    f << "# silo validate: simulated (mean and sample sd over the seeds) against measured; errors are\n"
      << "# (simulated - measured) / measured. discharge_time_basis: run = the run's own discharge;\n"
      << "# scaled = the study's charge (the deck's Fill mass) at the simulated flow rate, for a reduced "
         "charge.\n"
      << "# A condition is jammed when at least half its finished seeds jammed (the procedure's rule); it\n"
      << "# then has no flow rate, time, MFI or peak sensor (runs.csv has its flowing seeds'). The peak\n"
      << "# sensor is the highest mean pressure over the middle half of the discharge, averaged over the\n"
      << "# flowing seeds; peak_sensor_votes counts each seed's own. Flow class: mass for an MFI above 0.3.\n"
      << "moisture_pct,orifice_mm,role,seeds_count,finished_count,jammed_count,charge_kg,flow_rate_kg_s,"
         "flow_rate_sd_kg_s,measured_flow_rate_kg_s,flow_rate_error_1,discharge_time_s,discharge_time_sd_s,"
         "discharge_time_basis,measured_discharge_time_s,discharge_time_error_1,mfi_1,mfi_sd_1,measured_mfi_"
         "1,"
         "measured_mfi_sd_1,flow_class,measured_flow_class,peak_pressure_sensor,measured_peak_pressure_"
         "sensor,"
         "check_flow,check_jam,check_mfi,check_peak,time_limited_count,mfi_seeds_count,peak_sensor_votes\n";
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      const Condition& c = conditions[i];
      const ConditionOutcome& x = results[i];
      const MeasuredOutcome* m = c.measured;
      f << c.moisture_pct << "," << c.orifice_mm << "," << (m ? "calibration" : "prediction") << "," << x.runs
        << "," << x.finished << "," << x.jams << "," << csv_number(x.charge_kg) << ","
        << csv_number(x.flow_rate) << "," << csv_number(x.flow_rate_sd) << ","
        << (m ? csv_number(m->flow_rate_kg_s) : "") << "," << csv_number(x.flow_rate_error) << ","
        << csv_number(x.discharge_time) << "," << csv_number(x.discharge_time_sd) << ","
        << (x.discharge_time_scaled ? "scaled" : "run") << "," << (m ? csv_number(m->discharge_time_s) : "")
        << "," << csv_number(x.discharge_time_error) << "," << csv_number(x.mfi) << ","
        << csv_number(x.mfi_sd) << "," << (m ? csv_number(m->mfi) : "") << ","
        << (m ? csv_number(m->mfi_sd) : "") << "," << x.flow_class << "," << (m ? m->flow_class : "") << ","
        << x.peak_sensor << "," << (m ? m->peak_pressure_sensor : "") << "," << x.check_flow << ","
        << x.check_jam << "," << x.check_mfi << "," << x.check_peak << "," << x.time_limited << ","
        << x.mfi_seeds << "," << x.peak_votes << "\n";
    }
  });
  write_predictions(o, conditions, results);
}

/// "(0.012)", or "(-)" where there is no sd (one seed).
std::string sd_text(double sd, int decimals) {
  return "(" + (std::isfinite(sd) ? fixed(sd, decimals) : "-") + ")";
}

/// The table as printed and as the report shows it (Markdown).
std::string table_text(const std::vector<Condition>& conditions,
                       const std::vector<ConditionOutcome>& results) {
  std::ostringstream t;
  t << "| condition | seeds (jammed) | flow rate kg/s sim (sd) / measured | error | discharge time s sim / "
       "measured | error | MFI sim (sd) / measured | flow class sim / measured | peak sensor sim / measured "
       "| "
       "checks: flow, jam, MFI, peak |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const Condition& c = conditions[i];
    const ConditionOutcome& x = results[i];
    const MeasuredOutcome* m = c.measured;
    const std::string meas = m ? "" : "(prediction)";
    t << "| " << c.name() << " | " << x.finished << "/" << x.runs << " (" << x.jams << ") | "
      << (x.jammed ? "jammed" : fixed(x.flow_rate, 3) + " " + sd_text(x.flow_rate_sd, 3)) << " / "
      << (m ? (m->jammed ? "jammed" : fixed(m->flow_rate_kg_s, 3)) : meas) << " | "
      << percent(x.flow_rate_error) << " | "
      << (x.jammed ? "-"
          : x.study_charge && x.time_limited > 0
              ? "time limit (" + std::to_string(x.time_limited) + " seeds)"
              : fixed(x.discharge_time, 1) + (x.discharge_time_scaled ? " (scaled)" : ""))
      << " / " << (m ? (m->jammed ? "-" : fixed(m->discharge_time_s, 1)) : meas) << " | "
      << percent(x.discharge_time_error) << " | "
      << (x.jammed || !std::isfinite(x.mfi) ? "-" : fixed(x.mfi, 2) + " " + sd_text(x.mfi_sd, 2)) << " / "
      << (m ? (std::isfinite(m->mfi) ? fixed(m->mfi, 2) : "-") : meas) << " | " << x.flow_class << " / "
      << (m ? m->flow_class : meas) << " | " << (x.peak_sensor.empty() ? "-" : x.peak_sensor) << " / "
      << (m ? (m->peak_pressure_sensor.empty() ? "-" : m->peak_pressure_sensor) : meas) << " | ";
    if (m)
      t << x.check_flow << ", " << x.check_jam << ", " << x.check_mfi << ", " << x.check_peak;
    else
      t << "-";
    t << " |\n";
  }
  return t.str();
}

void write_report_page(const ValidateOptions& o, const std::vector<Condition>& conditions,
                       const std::vector<RunResult>& runs, const std::vector<ConditionOutcome>& results,
                       const std::string& table) {
  const fs::path report = o.output_directory / "report";
  FigureDrawer drawer(report / "plots");
  std::vector<Figure> figures;
  {  // The parity plot: simulated against measured flow rate, the seeds' sd as error bars.
    std::ostringstream d;
    d << "# measured_kg_s,simulated_kg_s,simulated_sd_kg_s,moisture_pct,orifice_mm\n";
    double top = 0.0;
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      const MeasuredOutcome* m = conditions[i].measured;
      // (a condition the model jammed and the study saw flow is a point at no flow)
      const double simulated = results[i].jammed ? 0.0 : results[i].flow_rate;
      if (!m || m->jammed || !std::isfinite(simulated)) continue;
      d << csv_number(m->flow_rate_kg_s) << "," << csv_number(simulated) << ","
        << csv_number(std::isfinite(results[i].flow_rate_sd) ? results[i].flow_rate_sd : 0.0) << ","
        << conditions[i].moisture_pct << "," << conditions[i].orifice_mm << "\n";
      top = std::max({top, m->flow_rate_kg_s, simulated});
    }
    top = top > 0.0 ? 1.15 * top : 1.0;
    std::ostringstream p;
    p << "set xlabel 'measured flow rate [kg/s]'\nset ylabel 'simulated flow rate [kg/s]'\nset size square\n"
      << "set xrange [0:" << top << "]\nset yrange [0:" << top << "]\nset key inside left top\n"
      << "plot x with lines lc rgb 'black' title 'parity', 1.1*x with lines dt 2 lc rgb 'gray50' title '+-10 "
         "%', "
         "0.9*x with lines dt 2 lc rgb 'gray50' notitle, "
         "data using 1:($4==12?$2:1/0):3 with yerrorbars pt 7 ps 1.2 lc rgb '#1f77b4' title '12 %', "
         "data using 1:($4!=12?$2:1/0):3 with yerrorbars pt 5 ps 1.2 lc rgb '#d62728' title 'wetter', "
         "data using 1:2:(sprintf('%d/%d', $4, $5)) with labels offset 2.5,0.6 font ',9' notitle\n";
    figures.push_back(drawer.draw(
        "parity", "Simulated against measured flow rate (mean and sd over the seeds).", d.str(), p.str()));
  }
  {  // The mass profiles: every run, one colour per condition.
    std::ostringstream d;
    d << "# time_s,discharged_kg (one block per run; blocks separated by two blank lines)\n";
    std::ostringstream p;
    p << "set xlabel 'time since the gate opened [s]'\nset ylabel 'discharged mass [kg]'\nplot ";
    unsigned int block = 0;
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      bool titled = false;
      for (const RunResult& r : runs) {
        if (r.condition != c || r.time_s.empty()) continue;
        for (std::size_t i = 0; i < r.time_s.size(); i += 5)
          d << csv_number(r.time_s[i]) << "," << csv_number(r.discharged_kg[i]) << "\n";
        d << "\n\n";
        p << (block ? ", " : "") << "data index " << block << " using 1:2 with lines lw 1.5 lc " << c + 1
          << (titled ? " notitle" : " title '" + conditions[c].name() + "'");
        titled = true;
        ++block;
      }
    }
    if (block == 0) p << "0 notitle";
    p << "\n";
    figures.push_back(drawer.draw(
        "mass_profiles", "The load cell of every run: discharged mass against time.", d.str(), p.str()));
  }
  // The page: the table (Markdown converted to an HTML table) and the figures.
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>silo validate</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}"
       "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;padding:3px 6px}"
       "th{background:#eee}.note{color:#a00}figure{margin:1.5em 0}</style></head><body>\n"
    << "<h1>Validation against the reference study</h1>\n<p>" << html_escape(o.command_line) << "</p>\n"
    << "<p>Validation set " << html_escape(o.cases_directory.string()) << ", measured outcomes "
    << html_escape(o.measured_file.string()) << ", " << html_escape(seeds_text(o))
    << " per condition.</p>\n<table>\n";
  std::istringstream lines(table);
  unsigned int row = 0;
  for (std::string line; std::getline(lines, line); ++row) {
    if (row == 1) continue;  // the Markdown separator
    std::vector<std::string> cells;
    std::stringstream cs(line);
    std::string cell;
    std::getline(cs, cell, '|');  // before the first bar
    while (std::getline(cs, cell, '|')) cells.push_back(trim(cell));
    h << "<tr>";
    for (const std::string& x : cells)
      h << (row == 0 ? "<th>" : "<td>") << html_escape(x) << (row == 0 ? "</th>" : "</td>");
    h << "</tr>\n";
  }
  h << "</table>\n<p>Files: <a href=\"../validation.csv\">validation.csv</a>, <a "
       "href=\"../runs.csv\">runs.csv</a>, "
       "<a href=\"../mfi.csv\">mfi.csv</a>, <a href=\"../mass_profiles.csv\">mass_profiles.csv</a>, "
       "<a href=\"../predictions.csv\">predictions.csv</a>.</p>\n";
  for (const Figure& f : figures) h << figure_html(f, "");
  h << "</body></html>\n";
  write_atomically(report / "index.html", [&](std::ostream& out) { out << h.str(); });
}

}  // namespace

std::vector<MeasuredOutcome> read_measured_outcomes(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw MeasuredOutcomeError(file.string() + ": cannot read the measured outcomes");
  const std::vector<std::string> required = {"moisture_pct",     "orifice_mm",     "jammed",
                                             "discharge_time_s", "flow_rate_kg_s", "mfi",
                                             "mfi_sd",           "flow_class",     "peak_pressure_sensor"};
  std::map<std::string, std::size_t> column;
  std::vector<MeasuredOutcome> rows;
  std::set<std::pair<int, int>> seen;
  unsigned int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> fields = split_csv(line);
    const auto where = [&](const std::string& col) {
      return file.string() + ":" + std::to_string(line_no) + ": column " + col + ": ";
    };
    if (column.empty()) {
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (!column.insert({fields[i], i}).second)
          throw MeasuredOutcomeError(where(fields[i]) + "given twice in the header");
      for (const std::string& r : required)
        if (!column.count(r))
          throw MeasuredOutcomeError(where(r) + "missing from the header (it needs " + r + ")");
      continue;
    }
    if (fields.size() != column.size())
      throw MeasuredOutcomeError(file.string() + ":" + std::to_string(line_no) + ": " +
                                 std::to_string(fields.size()) + " fields where the header has " +
                                 std::to_string(column.size()));
    const auto field = [&](const std::string& col) { return fields[column.at(col)]; };
    const auto integer = [&](const std::string& col) {
      const std::string v = field(col);
      std::size_t used = 0;
      int x = 0;
      try {
        x = std::stoi(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (v.empty() || used != v.size() || x <= 0)
        throw MeasuredOutcomeError(where(col) + "'" + v + "' is not a positive whole number");
      return x;
    };
    // A measured number, or empty where the study gives none (NaN).
    const auto number = [&](const std::string& col) {
      const std::string v = field(col);
      if (v.empty()) return nan_value;
      std::size_t used = 0;
      double x = nan_value;
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || !std::isfinite(x) || x < 0)
        throw MeasuredOutcomeError(where(col) + "'" + v + "' is not a non-negative number");
      return x;
    };
    MeasuredOutcome m;
    m.moisture_pct = integer("moisture_pct");
    m.orifice_mm = integer("orifice_mm");
    const std::string jam = field("jammed");
    if (jam != "yes" && jam != "no")
      throw MeasuredOutcomeError(where("jammed") + "'" + jam + "' is not yes or no");
    m.jammed = jam == "yes";
    m.discharge_time_s = number("discharge_time_s");
    m.flow_rate_kg_s = number("flow_rate_kg_s");
    m.mfi = number("mfi");
    m.mfi_sd = number("mfi_sd");
    m.flow_class = field("flow_class");
    if (m.flow_class != "mass" && m.flow_class != "funnel" && m.flow_class != "no-flow")
      throw MeasuredOutcomeError(where("flow_class") + "'" + m.flow_class +
                                 "' is not mass, funnel or no-flow");
    if ((m.flow_class == "no-flow") != m.jammed)
      throw MeasuredOutcomeError(where("flow_class") + "'" + m.flow_class + "' contradicts jammed = " + jam);
    m.peak_pressure_sensor = field("peak_pressure_sensor");
    if (!m.peak_pressure_sensor.empty() && std::find(wall_sensor_names().begin(), wall_sensor_names().end(),
                                                     m.peak_pressure_sensor) == wall_sensor_names().end())
      throw MeasuredOutcomeError(where("peak_pressure_sensor") + "'" + m.peak_pressure_sensor +
                                 "' is not a sensor of the rig (A-E)");
    for (const char* col : {"flow_rate_kg_s", "discharge_time_s", "mfi", "mfi_sd"})
      if (m.jammed && !field(col).empty())
        throw MeasuredOutcomeError(where(col) + "'" + field(col) +
                                   "' given for a condition that jammed (no flow)");
    if (!m.jammed && !std::isfinite(m.flow_rate_kg_s))
      throw MeasuredOutcomeError(where("flow_rate_kg_s") + "empty for a condition that flowed");
    if (!m.jammed && !std::isfinite(m.discharge_time_s))
      throw MeasuredOutcomeError(where("discharge_time_s") + "empty for a condition that flowed");
    if (!m.jammed && std::isfinite(m.mfi) && flow_class_of(false, m.mfi) != m.flow_class)
      throw MeasuredOutcomeError(where("flow_class") + "'" + m.flow_class + "' contradicts mfi = " +
                                 field("mfi") + " (mass flow above 0.3, funnel flow up to it)");
    if (!seen.insert({m.moisture_pct, m.orifice_mm}).second)
      throw MeasuredOutcomeError(file.string() + ":" + std::to_string(line_no) + ": " +
                                 condition_name(m.moisture_pct, m.orifice_mm) + " is given a second time");
    rows.push_back(m);
  }
  if (column.empty()) throw MeasuredOutcomeError(file.string() + ": no header line");
  return rows;
}

int run_validation(const ValidateOptions& o) {
  // Everything that can fail on input fails before anything is written.
  const std::vector<MeasuredOutcome> measured = read_measured_outcomes(o.measured_file);
  if (!fs::is_directory(o.cases_directory))
    throw InputError(o.cases_directory.string(), 0, "", "the validation set is not a folder of decks");
  std::vector<fs::path> decks;
  for (const auto& e : fs::directory_iterator(o.cases_directory))
    if (e.is_regular_file() && e.path().extension() == ".prm") decks.push_back(e.path());
  std::sort(decks.begin(), decks.end());
  if (decks.empty()) throw InputError(o.cases_directory.string(), 0, "", "holds no deck (*.prm)");
  std::vector<Condition> conditions;
  std::map<std::pair<int, int>, fs::path> by_condition;
  for (const fs::path& deck : decks) {
    Condition c;
    c.deck = fs::absolute(deck);
    c.params = parse_case_file(deck.string());
    c.moisture_pct = static_cast<int>(std::lround(c.params.bean.moisture_content_pct));
    c.orifice_mm = static_cast<int>(std::lround(c.params.geometry.orifice_diameter_m * 1000.0));
    const auto [it, fresh] = by_condition.insert({{c.moisture_pct, c.orifice_mm}, deck});
    if (!fresh)
      throw InputError(deck.string(), 0, "",
                       "is condition " + c.name() + " (Bean/Moisture content, Geometry/" +
                           "Orifice diameter) as " + it->second.string() + " is");
    for (const MeasuredOutcome& m : measured)
      if (m.moisture_pct == c.moisture_pct && m.orifice_mm == c.orifice_mm) c.measured = &m;
    conditions.push_back(std::move(c));
  }
  std::sort(conditions.begin(), conditions.end(), [](const Condition& a, const Condition& b) {
    return std::tie(a.moisture_pct, a.orifice_mm) < std::tie(b.moisture_pct, b.orifice_mm);
  });
  if (!o.moistures.empty()) {
    for (const int m : o.moistures)
      if (std::none_of(conditions.begin(), conditions.end(),
                       [m](const Condition& c) { return c.moisture_pct == m; }))
        throw InputError(o.cases_directory.string(), 0, "",
                         "has no deck of " + std::to_string(m) + " % moisture (--moisture)");
    conditions.erase(std::remove_if(conditions.begin(), conditions.end(),
                                    [&](const Condition& c) {
                                      return std::find(o.moistures.begin(), o.moistures.end(),
                                                       c.moisture_pct) == o.moistures.end();
                                    }),
                     conditions.end());
  }
  for (const auto& [name, n] : o.seeds_for)
    if (std::none_of(conditions.begin(), conditions.end(),
                     [&](const Condition& c) { return c.name() == name; }))
      throw InputError(o.cases_directory.string(), 0, "",
                       "has no deck of condition " + name +
                           (o.moistures.empty() ? "" : " among --moisture's") + " (--seeds-for " + name +
                           "=" + std::to_string(n) + ")");
  // A measured condition without a deck in the set is not validated: said, not passed over.
  for (const MeasuredOutcome& m : measured)
    if ((o.moistures.empty() ||
         std::find(o.moistures.begin(), o.moistures.end(), m.moisture_pct) != o.moistures.end()) &&
        std::none_of(conditions.begin(), conditions.end(),
                     [&](const Condition& c) { return c.measured == &m; }))
      std::cout << "silo validate: the measured " << condition_name(m.moisture_pct, m.orifice_mm)
                << " has no deck in " << o.cases_directory.string() << ": not validated" << std::endl;
  if (o.resume) {
    fs::create_directories(o.output_directory);
  } else {
    prepare_output_directory(o.output_directory, o.force);
  }

  std::vector<RunResult> runs;
  for (std::size_t i = 0; i < conditions.size(); ++i)
    for (unsigned int seed = 1; seed <= seeds_of(o, conditions[i]); ++seed) {
      RunResult r;
      r.condition = i;
      r.seed = seed;
      r.directory =
          fs::absolute(o.output_directory / "runs" / conditions[i].name() / ("seed" + std::to_string(seed)));
      runs.push_back(r);
    }
  if (o.resume) {
    // A checkpoint continues only with a build of the engine that wrote it (silo dem refuses
    // another): say so now, before any run starts, rather than fail those runs one by one hours
    // into the set.
    for (const RunResult& r : runs) {
      if (!fs::exists(checkpoint_of(r)) || fs::exists(r.directory / "dem" / "summary.json")) continue;
      const std::string written_by = dem_checkpoint_engine(checkpoint_of(r));
      if (written_by != dem_engine())
        throw OutputDirectoryError("cannot resume " + r.directory.string() +
                                   ": its checkpoint was written by a silo build of DEM engine " +
                                   written_by + ", this binary's is " + dem_engine() + " (commit " +
                                   git_commit() +
                                   "); resume with a build of that engine, or remove the run's folder to "
                                   "start it again");
    }
  }
  if (o.resume) {
    // A finished run is kept only if it ran the deck as it is now: a validation set whose decks
    // changed since (a new fit) must not mix runs of two parameter sets in one table.
    for (const RunResult& r : runs) {
      if (!fs::exists(r.directory / "dem" / "summary.json")) continue;
      const fs::path manifest_file = r.directory / "manifest.json";
      nlohmann::json manifest_json;
      if (std::ifstream in(manifest_file); in) manifest_json = nlohmann::json::parse(in, nullptr, false);
      const auto parameters =
          manifest_json.is_object() ? manifest_json.find("parameters") : manifest_json.end();
      if (!manifest_json.is_object() || parameters == manifest_json.end())
        throw OutputDirectoryError("cannot keep the finished run " + r.directory.string() + ": " +
                                   manifest_file.string() + " does not say which deck it ran");
      nlohmann::json deck = conditions[r.condition].params.as_parsed;
      deck["Run"]["Seed"] = std::to_string(r.seed);  // as `silo dem --seed` writes it
      if (const std::string difference = deck_difference(*parameters, deck); !difference.empty())
        throw OutputDirectoryError("cannot keep the finished run " + r.directory.string() +
                                   ": it ran another deck than " + conditions[r.condition].deck.string() +
                                   " (" + difference +
                                   "); remove its folder to run it again, or --force to redo every run");
    }
  }
  for (const RunResult& r : runs) fs::create_directories(r.directory.parent_path());

  RunManifest manifest(o.command_line);
  manifest.set("cases_directory", fs::absolute(o.cases_directory).string());
  manifest.set("measured_file", fs::absolute(o.measured_file).string());
  manifest.set("seeds", o.seeds);
  if (!o.seeds_for.empty()) {
    nlohmann::json seeds_for = nlohmann::json::object();
    for (const auto& [name, n] : o.seeds_for) seeds_for[name] = n;
    manifest.set("seeds_for", seeds_for);
  }
  manifest.set("jobs", o.jobs);
  manifest.set("threads_per_run", o.threads_per_run);
  manifest.finish(o.output_directory / "manifest.json");

  if (const int stopped_by = run_all(o, conditions, runs); stopped_by != 0) {
    std::size_t finished = 0, checkpointed = 0;
    for (const RunResult& r : runs) {
      if (fs::exists(r.directory / "dem" / "summary.json"))
        ++finished;
      else if (fs::exists(checkpoint_of(r)))
        ++checkpointed;
    }
    manifest.set("interrupted", "stopped by signal " + std::to_string(stopped_by) + ": " +
                                    std::to_string(finished) + " of " + std::to_string(runs.size()) +
                                    " runs finished, " + std::to_string(checkpointed) +
                                    " at a checkpoint; continue with --resume");
    manifest.finish(o.output_directory / "manifest.json");
    std::string again = o.command_line;  // the same command, --resume instead of --force
    if (const auto at = again.find(" --force"); o.force && at != std::string::npos) again.erase(at, 8);
    std::cout << "silo validate: stopped by signal " << stopped_by << ": " << finished << " of "
              << runs.size() << " runs finished, " << checkpointed
              << " at a checkpoint; no table written. Continue with: " << again
              << (o.resume ? "" : " --resume") << std::endl;
    return 128 + stopped_by;
  }

  std::vector<ConditionOutcome> results;
  for (std::size_t i = 0; i < conditions.size(); ++i) results.push_back(combine(conditions[i], runs, i));
  write_outputs(o, conditions, runs, results);
  const std::string table = table_text(conditions, results);
  write_report_page(o, conditions, runs, results, table);

  unsigned int failed = 0;
  nlohmann::json s;
  s["conditions"] = nlohmann::json::array();
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const ConditionOutcome& x = results[i];
    nlohmann::json c = {{"moisture_pct", conditions[i].moisture_pct},
                        {"orifice_mm", conditions[i].orifice_mm},
                        {"deck", conditions[i].deck.string()},
                        {"role", conditions[i].measured ? "calibration" : "prediction"},
                        {"runs", x.runs},
                        {"finished", x.finished},
                        {"jammed_runs", x.jams},
                        {"jammed", x.jammed},
                        {"time_limited_runs", x.time_limited},
                        {"mfi_runs", x.mfi_seeds},
                        {"peak_pressure_sensor", x.peak_sensor},
                        {"peak_sensor_votes", x.peak_votes},
                        {"flow_class", x.flow_class},
                        {"study_charge", x.study_charge},
                        {"brim_full", x.brim_full}};
    const auto put = [&](const char* key, double v) {
      c[key] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
    };
    put("flow_rate_kg_s", x.flow_rate);
    put("flow_rate_sd_kg_s", x.flow_rate_sd);
    put("flow_rate_error", x.flow_rate_error);
    put("discharge_time_s", x.discharge_time);
    put("discharge_time_error", x.discharge_time_error);
    put("mfi", x.mfi);
    put("mfi_sd", x.mfi_sd);
    if (conditions[i].measured)
      c["checks"] = {
          {"flow", x.check_flow}, {"jam", x.check_jam}, {"mfi", x.check_mfi}, {"peak", x.check_peak}};
    s["conditions"].push_back(c);
    failed += x.runs - x.finished;
  }
  s["failed_runs"] = failed;
  write_atomically(o.output_directory / "summary.json", [&](std::ostream& f) { f << s.dump(2) << "\n"; });
  manifest.set("failed_runs", failed);
  manifest.finish(o.output_directory / "manifest.json");

  std::cout << "\n"
            << table << "\nsilo validate: wrote " << (o.output_directory / "validation.csv").string()
            << ", predictions.csv, runs.csv, mfi.csv, mass_profiles.csv and report/index.html" << std::endl;
  for (const RunResult& r : runs)
    if (!r.finished)
      std::cerr << "silo validate: " << conditions[r.condition].name() << " seed " << r.seed
                << " did not finish: " << r.failure << "\n";
  return failed ? 1 : 0;
}

}  // namespace silo::app
