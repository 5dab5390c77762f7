// `silo dem`: builds the DEM system of a silo case and runs the lab procedure on it, writing the
// outputs (manifest.json, load_cell.csv, summary.json, particles/*.vtp + particles.pvd).
#pragma once

#include "silo/app/parameters.hpp"
#include "silo/dem/silo_discharge.hpp"
#include "silo/dem/simulation.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace silo::app {

struct DemRunOptions {
  std::filesystem::path output_directory;
  bool force = false;
  std::string command_line;
  std::string case_file;           ///< as given on the command line (empty: the embedded case), for messages
  unsigned int seed_override = 0;  ///< --seed, if given (0: the deck's), for the resume hint
  /// Continue the run in output_directory from its checkpoint (dem/checkpoint.bin) instead of
  /// starting one: the deck must be the one the run started with (Run/Threads, Run/Progress
  /// interval and Output/Checkpoint interval aside).
  bool resume = false;
  /// Write a checkpoint and stop once the simulated time reaches this (s; 0: run to the end).
  double stop_at_s = 0.0;
};

/// The DEM wall surface of the case: generated from the geometry, or read from the deck's wall mesh
/// file (STL or Gmsh), with its wall regions (assign_wall_regions). The case is already checked, so a
/// file that fails here changed since.
dem::SurfaceTriangulation wall_surface(const CaseParameters& params);

/// A ready DEM system for the case: materials (with the stiffness reduction, if any), the bean
/// shape, the wall mesh and the closed gate. Everything that can fail on input fails here, before
/// any output is written.
struct SiloDemModel {
  std::unique_ptr<dem::Simulation> simulation;
  geometry::SiloGeometry geometry;
  int bean_shape = -1;           ///< the mean-size bean (the only shape without a size spread)
  std::vector<int> bean_shapes;  ///< every size class's shape, the fill's (dem/shape.hpp)
  int silo_wall = -1;
  int gate_wall = -1;
  dem::SiloDischargeSettings procedure;
  double bean_diameter_m = 0.0;  ///< sphere-equivalent diameter (L W T)^(1/3) of a clump; the sphere's
  std::string stiffness_note;    ///< what the stiffness reduction did, for the log and the manifest
};
SiloDemModel build_silo_dem_model(const CaseParameters& params);

/// The DEM engine (dem_engine(), version.hpp) of the build that wrote a run's checkpoint
/// (dem/checkpoint.bin): only a build of that engine may resume it. Throws dem::CheckpointError for
/// a file that is not a `silo dem` checkpoint.
std::string dem_checkpoint_engine(const std::filesystem::path& checkpoint_file);

/// Where a run's deck (its manifest.json's "parameters") differs from `deck` (a deck's as_parsed) in
/// an entry that can change the results: "Section/Entry: how"; empty when they agree. Run/Threads,
/// Run/Progress interval and Output/Checkpoint interval do not count.
std::string deck_difference(const nlohmann::json& run_parameters, const nlohmann::json& deck);

/// Runs the case; returns the process exit code (0 on success, also when the silo jammed: a jam
/// is a result, not an error).
int run_dem_case(const CaseParameters& params, const DemRunOptions& options);

/// The deck as a checkpoint (or a diagnosis's reuse of a finished run) compares it: every entry
/// but those that cannot change the results (threads, progress and checkpoint intervals: a run is
/// bitwise the same for any thread count).
std::string results_relevant_parameters(const nlohmann::json& as_parsed);

}  // namespace silo::app
