// `silo check DIR` (and the second half of `silo run`): the wall model on a finished DEM run.
//
// Reads DIR/dem/ (the wall loads, load cell, sensors, rest profile and summary), hands the
// time-averaged wall loads of the load cases fill, discharge-mean and discharge-peak to the shell
// model through the conservative transfer (coupling/), adds the EN 1991-4 style filling and discharge
// loads of the same beans, solves each with its LBA factor, and writes
//   DIR/summary.json        dem, verdict, flow_pattern, peak_pressure_sensor, peak_pressure_z_m,
//                           load_cases, checks, one_way_coupling
//   DIR/wall/<case>.vtu     each load case's shell fields (DIR/wall/shell.pvd lists them)
//   DIR/wall/<case>_meridian.csv, DIR/wall/pressure_profiles.csv, DIR/wall/sensor_means.csv
//   DIR/report/index.html   the load-case report (self-contained; plots by gnuplot when installed)
// and adds an `assessment` record to DIR/manifest.json. Every file goes through FILE.partial and a
// rename; an existing DIR/summary.json is refused unless --force.
#pragma once

#include "silo/app/parameters.hpp"

#include <filesystem>
#include <string>

namespace silo::app {

struct WallCheckOptions {
  std::filesystem::path run_directory;  ///< holds dem/ from `silo dem`
  bool force = false;                   ///< replace an earlier check's outputs
  std::string command_line;
  bool quick_preset = false;  ///< the run is the reduced-charge quick preset (said in the report)
};

/// Runs the check; returns the process exit code (0 also for a NOT SAFE verdict: it is a result).
/// Throws coupling::DemOutputError for a missing or malformed DEM output, GeometryMismatchError for a
/// shell that is not the DEM wall's silo, OutputDirectoryError for outputs it would overwrite.
int run_wall_check(const CaseParameters& params, const WallCheckOptions& options);

/// The deck of a run folder: the parameters its manifest.json recorded (`silo dem` writes them all),
/// parsed and checked as a deck. Throws InputError naming the manifest.
CaseParameters parameters_of_run(const std::filesystem::path& run_directory);

}  // namespace silo::app
