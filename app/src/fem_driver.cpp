#include "silo/app/fem_driver.hpp"

#include "silo/app/atomic_file.hpp"
#include "silo/app/dem_driver.hpp"
#include "silo/app/manifest.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/shell_outputs.hpp"
#include "silo/fem/silo_shell_model.hpp"

#include <deal.II/base/mpi.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace silo::app {

namespace {

fem::SiloLoadCase load_case_from(const std::string& load, const CaseParameters& params) {
  fem::SiloLoadCase c;
  c.name = load;
  const std::string prefix = "pressure:";
  if (load.rfind(prefix, 0) == 0) {
    const std::string value = load.substr(prefix.size());
    std::size_t used = 0;
    double p = 0.0;
    try {
      p = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || value.empty() || !std::isfinite(p))
      throw InputError("--load", 0, "",
                       "'" + load + "': the pressure must be a number in Pa, e.g. pressure:10000");
    c.pressure_Pa = p;
    return c;
  }
  if (load == "en1991-filling" || load == "en1991-discharge") {
    const SiloLoadParameters& s = params.silo_loads;
    return en1991_load_case(
        params,
        fem::loads::BulkSolid{s.bulk_unit_weight_N_m3, s.lateral_pressure_ratio, s.wall_friction_barrel,
                              s.wall_friction_hopper, s.internal_friction_angle_deg},
        load == "en1991-filling" ? fem::loads::LoadCase::filling : fem::loads::LoadCase::discharge, load);
  }
  throw InputError("--load", 0, "",
                   "'" + load + "' is not a load case (pressure:PA | en1991-filling | en1991-discharge)");
}

}  // namespace

int run_fem_case(const CaseParameters& params, const FemRunOptions& options) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const fem::SiloLoadCase load = load_case_from(options.load, params);

  const fem::SiloShellSettings settings = shell_settings(params);
  if (load.bulk_solid) {
    fem::loads::validate(*load.bulk_solid);
    fem::loads::validate(load.solid_options);
  }

  const std::filesystem::path out = options.output_directory;
  const std::filesystem::path fem_dir = out / "fem";
  if (root) {
    prepare_output_directory(out, options.force);
    std::filesystem::create_directories(fem_dir);
  }
  RunManifest manifest(options.command_line);
  manifest.set("case_file", params.source);
  manifest.set("parameters", params.as_parsed);
  manifest.set("load", options.load);
  manifest.set("mpi_ranks", dealii::Utilities::MPI::n_mpi_processes(comm));
  if (root) manifest.finish(out / "manifest.json");

  const auto t0 = std::chrono::steady_clock::now();
  fem::SiloShellModel model(settings, comm);
  if (root)
    std::cout << "silo fem: " << model.triangulation().n_active_cells() << " cells, "
              << model.shell().dof_handler().n_dofs() << " DoFs (degree " << settings.shell.degree << "), "
              << dealii::Utilities::MPI::n_mpi_processes(comm) << " MPI rank(s); solving '" << load.name
              << "'" << std::endl;
  model.solve(load);
  fem::SiloShellSummary summary = model.summary();
  if (params.shell_model.buckling_analysis) {
    if (root) std::cout << "silo fem: linear buckling analysis" << std::endl;
    summary.lba_factor = model.linear_buckling_factor();
  }
  const std::vector<fem::WallPointResult> meridian = model.meridian(8);
  const std::string vtu = model.write_vtu(fem_dir.string(), "shell");
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!root) return 0;

  nlohmann::json s;
  s["load_case"] = options.load;
  s["support"] = params.shell_model.support;
  s["self_weight"] = params.shell_model.self_weight;
  s["max_von_mises_Pa"] = summary.max_von_mises_Pa.value;
  s["max_von_mises_Pa_at"] = location_json(summary.max_von_mises_Pa.at);
  s["max_principal_Pa"] = summary.max_principal_Pa.value;
  s["max_principal_Pa_at"] = location_json(summary.max_principal_Pa.at);
  s["max_deflection_m"] = summary.max_deflection_m.value;
  s["max_deflection_m_at"] = location_json(summary.max_deflection_m.at);
  s["total_applied_force_N"] = vector_json(summary.total_applied_force_N);
  s["support_reaction_N"] = vector_json(summary.support_reaction_N);
  s["lba_factor"] = summary.lba_factor ? nlohmann::json(*summary.lba_factor) : nlohmann::json(nullptr);
  s["relative_residual"] = summary.relative_residual;
  s["n_dofs"] = summary.n_dofs;
  s["n_cells"] = summary.n_cells;
  s["degree"] = settings.shell.degree;
  s["mpi_ranks"] = summary.mpi_ranks;
  if (!summary.hopper_class.empty()) s["hopper_class"] = summary.hopper_class;
  s["wall_clock_s"] = solve_s;
  s["conventions"] =
      "z up, z = 0 at the orifice plane; locations are inner-wall points; stresses in the meridional / "
      "hoop frame, tension positive, inner face in contact with the solid; pressure:P acts on the "
      "inner wall";
  write_atomically(fem_dir / "summary.json", [&](std::ostream& o) { o << s.dump(2) << "\n"; });

  write_meridian_csv(fem_dir / "meridian.csv", meridian, options.load);
  write_pvd(fem_dir / "shell.pvd", {{options.load, "shell.vtu"}});

  nlohmann::json outputs = {"fem/summary.json", "fem/meridian.csv", "fem/shell.vtu", "fem/shell.pvd"};
  manifest.set("outputs", outputs);
  manifest.set("result", s);
  manifest.finish(out / "manifest.json");
  std::printf(
      "silo fem: max von Mises %.4g Pa (%s, z %.4f m, theta %.1f deg), max deflection %.4g m, applied z %.6g "
      "N, "
      "reaction z %.6g N%s\nsilo fem: outputs in %s\n",
      summary.max_von_mises_Pa.value,
      summary.max_von_mises_Pa.at.region == geometry::WallRegion::barrel ? "barrel" : "hopper",
      summary.max_von_mises_Pa.at.z_m, summary.max_von_mises_Pa.at.theta_deg, summary.max_deflection_m.value,
      summary.total_applied_force_N[2], summary.support_reaction_N[2],
      summary.lba_factor ? (", LBA factor " + std::to_string(*summary.lba_factor)).c_str() : "",
      out.string().c_str());
  (void)vtu;
  return 0;
}

}  // namespace silo::app
