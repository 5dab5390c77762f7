// The `silo` command: a thin layer over the libraries.
#include "silo/app/dem_driver.hpp"
#include "silo/app/diagnose.hpp"
#include "silo/app/embedded_default_case.hpp"
#include "silo/app/fem_driver.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/parameters.hpp"
#include "silo/app/validate.hpp"
#include "silo/app/version.hpp"
#include "silo/app/wall_check.hpp"
#include "silo/coupling/dem_output.hpp"
#include "silo/coupling/wall_load_transfer.hpp"

#include <deal.II/base/mpi.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"silo: coupled DEM-FEM silo wall stress analysis"};
  app.require_subcommand(0, 1);
  app.set_version_flag(
      "--version", std::string("silo ") + silo::app::version() + " (commit " + silo::app::git_commit() + ")");
  // The engine's identity alone: two binaries that print the same run a deck to the same files, so
  // their finished runs may be shared (bench/diagnosis-campaign keys its pool of runs by it).
  app.add_flag_callback(
      "--dem-engine",
      [] {
        std::cout << silo::app::dem_engine() << "\n";
        throw CLI::Success();
      },
      "Print the DEM engine's identity (the hash runs are kept and resumed by) and exit");

  auto* params_cmd = app.add_subcommand("params", "Print the documented template of a case deck (.prm)");

  auto* dem_cmd =
      app.add_subcommand("dem", "Run the DEM silo procedure: fill, settle, rest, open, discharge");
  std::string case_file;
  std::string out_dir;
  bool force = false;
  dem_cmd->add_option("case", case_file, "Case deck (.prm); the embedded reference case if omitted")
      ->check(CLI::ExistingFile);
  dem_cmd->add_option("--out,-o", out_dir, "Output folder (created; must be empty unless --force)")
      ->required();
  dem_cmd->add_flag("--force", force, "Write into a non-empty output folder");
  bool resume = false;
  dem_cmd
      ->add_flag("--resume", resume,
                 "Continue the run in --out from its checkpoint (dem/checkpoint.bin), with the deck and the "
                 "build that started it")
      ->excludes("--force");
  double stop_at = 0.0;
  dem_cmd
      ->add_option("--stop-at", stop_at,
                   "Write a checkpoint and stop once the simulated time reaches this, in s (resume later)")
      ->check(CLI::PositiveNumber);
  unsigned int seed_override = 0;
  dem_cmd
      ->add_option("--seed", seed_override,
                   "Seed of the fill's random insertion, replacing the deck's Run/Seed (for ensembles)")
      ->check(CLI::PositiveNumber);
  unsigned int threads_override = 0;
  dem_cmd
      ->add_option("--threads", threads_override,
                   "OpenMP threads, replacing the deck's Run/Threads (silo validate runs each seed on one)")
      ->check(CLI::PositiveNumber);
  double checkpoint_interval_override = 0.0;
  dem_cmd
      ->add_option("--checkpoint-interval", checkpoint_interval_override,
                   "Wall-clock seconds between checkpoints, replacing the deck's Output/Checkpoint interval "
                   "(0: none; the results do not depend on it)")
      ->check(CLI::Range(0.0, 1e7));

  auto* fem_cmd = app.add_subcommand(
      "fem",
      "Run the shell model of the case's silo under a standalone load case (mpirun -np N for N ranks)");
  std::string fem_case;
  std::string fem_out;
  std::string fem_load;
  bool fem_force = false;
  fem_cmd->add_option("case", fem_case, "Case deck (.prm); the embedded reference case if omitted")
      ->check(CLI::ExistingFile);
  fem_cmd
      ->add_option(
          "--load", fem_load,
          "Load case: pressure:PA (uniform internal pressure in Pa), en1991-filling, en1991-discharge")
      ->required();
  fem_cmd->add_option("--out,-o", fem_out, "Output folder (created; must be empty unless --force)")
      ->required();
  fem_cmd->add_flag("--force", fem_force, "Write into a non-empty output folder");

  auto* run_cmd = app.add_subcommand(
      "run", "The main job: the DEM discharge, then the wall check of its loads, the verdict and the report");
  std::string run_case;
  std::string run_out;
  bool run_force = false;
  bool run_full = false;
  run_cmd->add_option("case", run_case, "Case deck (.prm); the embedded quick preset if omitted")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out,-o", run_out, "Output folder (created; must be empty unless --force)")
      ->required();
  run_cmd->add_flag("--force", run_force, "Write into a non-empty output folder");
  run_cmd
      ->add_flag(
          "--full", run_full,
          "The embedded case with the study's whole 7 kg charge (cases/paper/soy12_d40.prm) instead of "
          "the quick preset")
      ->excludes("case");

  auto* check_cmd = app.add_subcommand(
      "check",
      "The wall check of a finished `silo dem` run folder: load cases, shell model, verdict, report");
  std::string check_dir;
  std::string check_case;
  bool check_force = false;
  check_cmd->add_option("dir", check_dir, "The run folder (holds dem/ and manifest.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  check_cmd
      ->add_option("--case", check_case,
                   "Deck whose shell and wall-check entries to use instead of the run's recorded deck "
                   "(its geometry must be the run's)")
      ->check(CLI::ExistingFile);
  check_cmd->add_flag("--force", check_force, "Replace the outputs of an earlier check");

  auto* validate_cmd = app.add_subcommand(
      "validate",
      "The study's conditions, several seeds each, against its measured outcomes: the validation table, "
      "the parity plot, the mass profiles, the MFI table and predictions.csv");
  silo::app::ValidateOptions validate;
  std::string validate_out, validate_cases, validate_measured;
  bool validate_quick = false;
  validate_cmd->add_option("--out,-o", validate_out, "Output folder (created; must be empty unless --force)")
      ->required();
  validate_cmd->add_flag(
      "--quick", validate_quick,
      "The reduced validation set for CI (cases/validation/quick: small charges, two seeds)");
  validate_cmd
      ->add_option("--cases", validate_cases,
                   "Folder of the validation set's decks, one per condition (default: the source tree's "
                   "cases/validation)")
      ->check(CLI::ExistingDirectory)
      ->excludes("--quick");
  validate_cmd
      ->add_option(
          "--measured", validate_measured,
          "The measured outcomes (default: the source tree's cases/data/paper_calibration_outcomes.csv)")
      ->check(CLI::ExistingFile);
  unsigned int validate_seeds = 0;
  validate_cmd->add_option("--seeds", validate_seeds, "Seeds per condition, 1..N (default 3; 2 with --quick)")
      ->check(CLI::Range(1, 100));
  std::vector<std::string> validate_seeds_for;
  validate_cmd
      ->add_option("--seeds-for", validate_seeds_for,
                   "Another seed count for named conditions, NAME=N (comma-separated, e.g. soy60_d40=3): "
                   "more seeds where a jam decides")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& entry) -> std::string {
            const std::size_t eq = entry.find('=');
            const std::string name = entry.substr(0, eq);
            const bool named = eq != std::string::npos && name.size() > 3 && name.rfind("soy", 0) == 0 &&
                               name.find("_d") != std::string::npos;
            const std::string count = eq == std::string::npos ? "" : entry.substr(eq + 1);
            const bool counted = !count.empty() && count.size() <= 3 &&
                                 count.find_first_not_of("0123456789") == std::string::npos &&
                                 std::stoul(count) >= 1 && std::stoul(count) <= 100;
            return named && counted ? "" : "expected CONDITION=N, a condition as soy60_d40 and N in 1..100";
          },
          "CONDITION=N"));
  unsigned int validate_jobs = 0;
  validate_cmd->add_option("--jobs", validate_jobs, "Runs at a time (default: the cores over --threads)")
      ->check(CLI::Range(1, 256));
  validate_cmd->add_option("--threads", validate.threads_per_run, "OpenMP threads of each run (default 1)")
      ->check(CLI::Range(1, 256));
  validate_cmd->add_flag("--force", validate.force,
                         "Write into a non-empty output folder, redoing every run");
  validate_cmd
      ->add_flag("--resume", validate.resume,
                 "Keep the runs of an interrupted validate in --out that finished, continue those with a "
                 "checkpoint (same build only), run the others")
      ->excludes("--force");
  validate_cmd
      ->add_option("--moisture", validate.moistures,
                   "Run only the conditions of these moisture contents, in % (comma-separated, e.g. 20,40)")
      ->delimiter(',')
      ->check(CLI::Range(0, 100));
  validate_cmd
      ->add_option("--checkpoint-interval", validate.checkpoint_interval_s,
                   "Wall-clock seconds between each run's checkpoints (default 600; 0: none). A validate "
                   "stopped by Ctrl-C or SIGTERM checkpoints its runs and continues with --resume")
      ->check(CLI::Range(0.0, 1e7));
  validate_cmd
      ->add_option("--progress", validate.progress_interval_s,
                   "Seconds between the status lines of the runs in progress (default 300)")
      ->check(CLI::Range(1.0, 1e6));

  silo::app::DiagnoseOptions diagnose;
  auto* diagnose_cmd = app.add_subcommand(
      "diagnose",
      "Locate where a rig's recording and the simulation of its case part, name the missing physics (or the "
      "instrument, or the parameter to re-tune), fit it and show the fit improve");
  std::vector<std::string> diagnose_recordings, diagnose_cases;
  std::string diagnose_out;
  diagnose_cmd
      ->add_option("--recording", diagnose_recordings,
                   "The recording folder (README: the recording format); repeat it for several recordings of "
                   "the same beans on the same rig, weighed together")
      ->required()
      ->check(CLI::ExistingDirectory);
  diagnose_cmd
      ->add_option("--case", diagnose_cases,
                   "The model's case deck (default: the recording's case.prm); with several recordings, one "
                   "for each, in their order")
      ->check(CLI::ExistingFile);
  diagnose_cmd->add_option("--out,-o", diagnose_out, "Output folder (created; must be empty unless --force)")
      ->required();
  diagnose_cmd
      ->add_option("--seeds", diagnose.seeds, "Seeds of the baseline and of every paired run (default 3)")
      ->check(CLI::Range(2, 100));
  diagnose_cmd->add_option("--first-seed", diagnose.first_seed, "The first seed (default 1)")
      ->check(CLI::Range(1, 1000000));
  diagnose_cmd->add_option("--threads", diagnose.threads, "OpenMP threads of each run (default: the deck's)")
      ->check(CLI::Range(1, 256));
  diagnose_cmd
      ->add_option("--candidates", diagnose.candidates,
                   "Weigh only these candidates of the catalogue (comma-separated; default: all)")
      ->delimiter(',');
  diagnose_cmd
      ->add_option("--fit-evaluations", diagnose.fit_evaluations,
                   "Trial values of the best physics candidate's parameter the fit may run (default 6)")
      ->check(CLI::Range(1, 200));
  diagnose_cmd
      ->add_option(
          "--checkpoint-interval", diagnose.checkpoint_interval_s,
          "Wall-clock seconds between each run's checkpoints (default 600; 0: none). Given the same "
          "--out again (with --force), a diagnosis keeps its finished runs and resumes a stopped one")
      ->check(CLI::Range(0.0, 1e7));
  diagnose_cmd->add_flag("--force", diagnose.force, "Write into a non-empty output folder");

  silo::app::ConcealOptions conceal;
  auto* conceal_cmd = app.add_subcommand(
      "conceal",
      "Write a recording from the DEM with effects switched on that a diagnosis is not told about");
  std::string conceal_case, conceal_out;
  std::vector<std::string> conceal_effects;
  conceal_cmd->add_option("case", conceal_case, "The case deck (.prm): the recording's condition")
      ->required()
      ->check(CLI::ExistingFile);
  conceal_cmd->add_option("--out,-o", conceal_out, "The recording folder (the truth goes to OUT.truth.json)")
      ->required();
  conceal_cmd
      ->add_option(
          "--effect", conceal_effects,
          "NAME=VALUE, a catalogue candidate switched on (repeatable): cohesion (liquid bridge volume, "
          "m3), shape (elongation L/W - 1), size_spread (relative sd of the size), rolling_model (mu_r "
          "under the other rolling model), wall_compliance (m/N), "
          "load_cell (drop height, m), load_cell:lag (the cell's time constant, s), pressure_sensor:C "
          "(sensor C's gain), pressure_sensor:C:hysteresis (its play's half-width, Pa), "
          "pressure_sensor:C:drift (its zero drift, Pa/s), pp_friction, "
          "pp_rolling_friction, density (kg/m3)")
      ->check(CLI::Validator(
          [](std::string& e) -> std::string {
            const auto eq = e.find('=');
            if (eq == std::string::npos || eq == 0) return "expected NAME=VALUE";
            try {
              std::size_t used = 0;
              std::stod(e.substr(eq + 1), &used);
              return used == e.size() - eq - 1 ? "" : "VALUE is not a number";
            } catch (const std::exception&) {
              return "VALUE is not a number";
            }
          },
          "NAME=VALUE"));
  conceal_cmd->add_option("--seed", conceal.seed, "Packing seed of the run (default 1001)")
      ->check(CLI::Range(1, 1000000000));
  conceal_cmd
      ->add_option("--time-step-factor", conceal.time_step_factor,
                   "The run's time step over the deck's (default 0.8)")
      ->check(CLI::Range(0.1, 1.0));
  conceal_cmd->add_flag("--no-noise", "Write the instruments' readings without noise");
  conceal_cmd->add_option("--noise-seed", conceal.noise_seed, "Seed of the instrument noise (default 7)");
  conceal_cmd->add_option("--threads", conceal.threads, "OpenMP threads of the run (default: the deck's)")
      ->check(CLI::Range(1, 256));
  conceal_cmd->add_flag("--force", conceal.force, "Write into a non-empty recording folder");

  CLI11_PARSE(app, argc, argv);

  std::ostringstream command;
  for (int i = 0; i < argc; ++i) command << (i ? " " : "") << argv[i];

  try {
    if (params_cmd->parsed()) {
      silo::app::print_parameter_template(std::cout);
      return 0;
    }
    if (dem_cmd->parsed()) {
      silo::app::CaseParameters params =
          case_file.empty() ? silo::app::parse_case_text(silo::app::embedded_default_case_text(),
                                                         silo::app::embedded_default_case_name())
                            : silo::app::parse_case_file(case_file);
      if (dem_cmd->count("--seed") > 0) {
        params.run.seed = seed_override;
        params.as_parsed["Run"]["Seed"] = std::to_string(seed_override);  // as the deck would hold it
      }
      if (dem_cmd->count("--checkpoint-interval") > 0) {
        params.output.checkpoint_interval_s = checkpoint_interval_override;
        params.as_parsed["Output"]["Checkpoint interval"] = std::to_string(checkpoint_interval_override);
      }
      if (dem_cmd->count("--threads") > 0) {
        params.run.threads = threads_override;
        params.as_parsed["Run"]["Threads"] = std::to_string(threads_override);
      }
      silo::app::DemRunOptions options;
      options.output_directory = out_dir;
      options.force = force;
      options.command_line = command.str();
      options.case_file = case_file;
      if (dem_cmd->count("--seed") > 0) options.seed_override = seed_override;
      options.resume = resume;
      options.stop_at_s = stop_at;
      return silo::app::run_dem_case(params, options);
    }
    if (fem_cmd->parsed()) {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const silo::app::CaseParameters params =
          fem_case.empty() ? silo::app::parse_case_text(silo::app::embedded_default_case_text(),
                                                        silo::app::embedded_default_case_name())
                           : silo::app::parse_case_file(fem_case);
      silo::app::FemRunOptions options;
      options.output_directory = fem_out;
      options.force = fem_force;
      options.command_line = command.str();
      options.load = fem_load;
      return silo::app::run_fem_case(params, options);
    }
    if (run_cmd->parsed()) {
      const silo::app::CaseParameters params =
          !run_case.empty() ? silo::app::parse_case_file(run_case)
          : run_full        ? silo::app::parse_case_text(silo::app::embedded_full_case_text(),
                                                         silo::app::embedded_full_case_name())
                            : silo::app::parse_case_text(silo::app::embedded_default_case_text(),
                                                         silo::app::embedded_default_case_name());
      silo::app::DemRunOptions dem;
      dem.output_directory = run_out;
      dem.force = run_force;
      dem.command_line = command.str();
      dem.case_file = run_case;
      const int rc = silo::app::run_dem_case(params, dem);
      if (rc != 0) return rc;
      if (!std::filesystem::exists(std::filesystem::path(run_out) / "dem" / "summary.json")) {
        std::cerr << "silo run: the DEM run stopped before its end; no wall check\n";
        return 1;
      }
      // MPI (for PETSc and SLEPc) starts only now: the DEM's OpenMP threads run before it.
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      silo::app::WallCheckOptions check;
      check.run_directory = run_out;
      check.force = run_force;
      check.command_line = command.str();
      check.quick_preset = params.procedure.fill_count > 0;
      return silo::app::run_wall_check(params, check);
    }
    if (check_cmd->parsed()) {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      silo::app::CaseParameters recorded = silo::app::parameters_of_run(check_dir);
      silo::app::CaseParameters params =
          check_case.empty() ? recorded : silo::app::parse_case_file(check_case);
      silo::app::WallCheckOptions check;
      check.run_directory = check_dir;
      check.force = check_force;
      check.command_line = command.str();
      check.quick_preset = recorded.procedure.fill_count > 0;
      return silo::app::run_wall_check(params, check);
    }
    if (conceal_cmd->parsed()) {
      conceal.case_file = conceal_case;
      conceal.output_directory = conceal_out;
      conceal.noise = conceal_cmd->count("--no-noise") == 0;
      for (const std::string& e : conceal_effects) {
        const auto eq = e.find('=');
        conceal.effects.emplace_back(e.substr(0, eq), std::stod(e.substr(eq + 1)));
      }
      conceal.command_line = command.str();
      return silo::app::run_conceal(conceal);
    }
    if (diagnose_cmd->parsed()) {
      diagnose.recordings.assign(diagnose_recordings.begin(), diagnose_recordings.end());
      diagnose.case_files.assign(diagnose_cases.begin(), diagnose_cases.end());
      diagnose.output_directory = diagnose_out;
      diagnose.command_line = command.str();
      return silo::app::run_diagnose(diagnose);
    }
    if (validate_cmd->parsed()) {
      const std::filesystem::path source(SILO_SOURCE_DIR);
      validate.output_directory = validate_out;
      validate.cases_directory = !validate_cases.empty() ? std::filesystem::path(validate_cases)
                                 : validate_quick        ? source / "cases" / "validation" / "quick"
                                                         : source / "cases" / "validation";
      validate.measured_file = !validate_measured.empty()
                                   ? std::filesystem::path(validate_measured)
                                   : source / "cases" / "data" / "paper_calibration_outcomes.csv";
      validate.seeds = validate_seeds ? validate_seeds : validate_quick ? 2u : 3u;
      for (const std::string& entry : validate_seeds_for) {  // (checked above: NAME=N)
        const std::size_t eq = entry.find('=');
        if (!validate.seeds_for.emplace(entry.substr(0, eq), std::stoul(entry.substr(eq + 1))).second)
          throw silo::app::InputError("--seeds-for", 0, "", "names " + entry.substr(0, eq) + " twice");
      }
      validate.jobs = validate_jobs
                          ? validate_jobs
                          : std::max(1u, std::thread::hardware_concurrency() / validate.threads_per_run);
      validate.executable = std::filesystem::read_symlink("/proc/self/exe");
      validate.command_line = command.str();
      return silo::app::run_validation(validate);
    }
    std::cout << app.help();
    return 0;
  } catch (const silo::app::InputError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 2;
  } catch (const silo::coupling::GeometryMismatchError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 2;
  } catch (const silo::coupling::DemOutputError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 2;
  } catch (const silo::app::MeasuredOutcomeError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 2;
  } catch (const silo::app::OutputDirectoryError& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "silo: error: " << e.what() << "\n";
    return 1;
  }
}
