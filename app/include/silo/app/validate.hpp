// `silo validate`: the study's conditions run by one parameter set per moisture, several seeds
// each, against the study's measured outcomes.
//
// A validation set is a folder of case decks (*.prm), one per condition; each deck names its
// condition by its own Bean/Moisture content and Geometry/Orifice diameter. The measured outcomes
// are a CSV in the form of cases/data/paper_calibration_outcomes.csv (moisture_pct, orifice_mm,
// jammed, discharge_time_s, flow_rate_kg_s, mfi, mfi_sd, flow_class, peak_pressure_sensor); a
// condition without a measured row is a prediction.
//
// Every run is `silo dem DECK --seed S` in its own process (the executable itself), so that one
// failed run does not end the others and `--jobs` runs share the cores. The runs go seed by seed
// (seed 1 of every condition first), so that an unfinished set already has one run of each.
//
// Full 7 kg charges take hours a run, more than one sitting: every run writes a checkpoint every
// --checkpoint-interval of wall clock, a validate stopped by SIGINT, SIGTERM or SIGHUP stops its
// runs at a checkpoint (and writes no table), and `--resume` continues each run from its checkpoint
// (to the bitwise same result) with the build that wrote it. The folder DIR gets:
//   runs/soy<m>_d<o>/seed<S>/      each run's `silo dem` output, and its log beside it
//   runs.csv                       one row per run
//   validation.csv                 one row per condition: simulated (mean, sd over the seeds)
//                                  against measured, the relative errors and the targets' checks
//   mfi.csv                        the marker-layer measurement of every run
//   mass_profiles.csv              every run's load cell (discharged mass against time)
//   predictions.csv                every condition as the model predicts it (the study's columns),
//                                  written once: a later run (--resume, another --moisture) adds
//                                  rows but changes none; a changed row goes to predictions.new.csv
//                                  with a warning (--force replaces the file)
//   summary.json, manifest.json, report/index.html (the table, the parity plot, the mass profiles)
#pragma once

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::app {

/// One row of the measured-outcomes CSV. Numbers the study does not give are NaN.
struct MeasuredOutcome {
  int moisture_pct = 0;
  int orifice_mm = 0;
  bool jammed = false;
  double discharge_time_s = 0.0;
  double flow_rate_kg_s = 0.0;
  double mfi = 0.0;
  double mfi_sd = 0.0;
  std::string flow_class;            ///< "mass", "funnel" or "no-flow"
  std::string peak_pressure_sensor;  ///< "A".."E" or "" when the study does not say
};

/// A measured-outcomes file that cannot be used: what() reads "FILE:LINE: column COLUMN: what is wrong".
class MeasuredOutcomeError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Reads the measured outcomes ('#' comment lines, a header, one row per condition). Throws
/// MeasuredOutcomeError for a missing column, a field that is not what its column holds, or a
/// condition given twice.
std::vector<MeasuredOutcome> read_measured_outcomes(const std::filesystem::path& file);

struct ValidateOptions {
  std::filesystem::path output_directory;
  std::filesystem::path cases_directory;  ///< the validation set's decks
  std::filesystem::path measured_file;    ///< the measured outcomes
  std::filesystem::path executable;       ///< this `silo` (runs `silo dem` per seed)
  unsigned int seeds = 3;                 ///< seeds 1..seeds per condition
  /// Seeds 1..N for the named conditions ("soy60_d40"), instead of `seeds`: more seeds where a jam
  /// decides (a friction fit's grid point), without paying for them at every orifice.
  std::map<std::string, unsigned int> seeds_for;
  unsigned int jobs = 1;             ///< runs at a time
  unsigned int threads_per_run = 1;  ///< each run's Run/Threads
  bool force = false;
  /// Keep the finished runs found in DIR/runs (their summary.json), continue the checkpointed ones
  /// (dem/checkpoint.bin), redo the rest.
  bool resume = false;
  std::vector<int> moistures;          ///< only the conditions of these moistures (%); empty: all
  double checkpoint_interval_s = 600;  ///< wall clock between each run's checkpoints; 0: none
  double progress_interval_s = 300;    ///< wall clock between the status lines of the running runs
  std::string command_line;
};

/// Runs the validation set; prints the table. Returns 0 when every run finished (a jam is a
/// result), 1 when a run failed (the table marks it), 128 + N when signal N stopped it (the runs
/// checkpointed, no table written). Throws InputError for a bad deck or a --moisture without one,
/// MeasuredOutcomeError for a bad measured file, OutputDirectoryError for a folder in use or a
/// checkpoint another build wrote, before any run starts.
int run_validation(const ValidateOptions& options);

}  // namespace silo::app
