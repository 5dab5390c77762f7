// `silo diagnose`: where a rig's recording and the simulation of its case part, which physics the
// model left out (or which instrument, or which of its own parameters is off), and the fit of it.
//
//   1. the baseline: the case with several seeds (the simulation's own scatter);
//   2. locate: every channel and window of the recording against the seeds (diagnosis/mismatch.hpp);
//   3. explain: each candidate of the catalogue is switched on at a probe value in paired runs (the
//      same seeds) and its signature on the located features weighed, linearised, against the
//      residual; the existing parameters' re-tuning likewise (diagnosis/explanation.hpp);
//   4. fit: the best physics candidate and every instrument candidate refitted by NLopt on runs at
//      trial values of their parameter (instruments: their model on the baseline runs);
//   5. decide: by BIC with the combined noise, a plausible parameter and a fit within the noise;
//   6. OUT/diagnosis.json, mismatches.csv, candidates.csv and report/index.html.
//
// The catalogue so far: cohesion (capillary bridges between beans, physics), load_cell (the
// stream's fall and impact, instrument), pressure_sensor (one sensor's gain, instrument), and the
// re-tuning of pp_friction, pp_rolling_friction and density (the inputs the study did not measure).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace silo::app {

struct DiagnoseOptions {
  /// The recording folders (diagnosis/recording.hpp): one, or several of the same beans on the
  /// same rig (at several orifices, say), weighed together with shared candidate parameters.
  std::vector<std::filesystem::path> recordings;
  /// The baseline model of each recording, in the same order; empty: each recording's own case.
  std::vector<std::filesystem::path> case_files;
  std::filesystem::path output_directory;
  bool force = false;
  unsigned int seeds = 3;               ///< seeds of the baseline and of every paired run
  unsigned int first_seed = 1;          ///< seeds first_seed .. first_seed + seeds - 1
  unsigned int threads = 0;             ///< OpenMP threads of each run (0: the deck's)
  std::vector<std::string> candidates;  ///< the catalogue's names to weigh (empty: all)
  int fit_evaluations = 6;              ///< NLopt's budget for a physics candidate (each: `seeds` runs)
  /// Wall-clock seconds between the runs' checkpoints (0: none): a diagnosis stopped and given the
  /// same OUT again keeps its finished runs and resumes its stopped one.
  double checkpoint_interval_s = 600.0;
  std::string command_line;
};

/// Runs the diagnosis; returns the process exit code (0 also when the verdict is "unexplained":
/// that is a result). Throws InputError for a bad recording, case or option, OutputDirectoryError
/// for an output folder it may not use.
int run_diagnose(const DiagnoseOptions& options);

/// The catalogue's candidate names, in the order they are weighed.
std::vector<std::string> diagnosis_catalogue_names();

/// `silo conceal`: a recording written from the DEM with effects switched on that the diagnosis is
/// not told about, for proving it blind. Each effect is a catalogue candidate at a value
/// ("cohesion" = liquid bridge volume in m3, "load_cell" = drop height in m, "pressure_sensor:C" =
/// sensor C's gain, "pp_friction", "pp_rolling_friction", "density"). The run uses its own packing
/// seed and a time step `time_step_factor` times the deck's, and the instruments add noise at the
/// levels of the rig's (unless `noise` is off): the load cell 1 g (sd, each 10 ms sample), the
/// membrane sensors 2 % of the reading plus 2 Pa, the MFI its finite markers' standard error.
struct ConcealOptions {
  std::filesystem::path case_file;
  std::filesystem::path output_directory;  ///< the recording folder; the truth goes to OUT.truth.json
  std::vector<std::pair<std::string, double>> effects;
  unsigned int seed = 1001;
  double time_step_factor = 0.8;
  bool noise = true;
  unsigned int noise_seed = 7;
  unsigned int threads = 0;
  bool force = false;
  std::string command_line;
};
int run_conceal(const ConcealOptions& options);

}  // namespace silo::app
