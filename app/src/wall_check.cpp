#include "silo/app/wall_check.hpp"

#include "silo/app/atomic_file.hpp"
#include "silo/app/manifest.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/report.hpp"
#include "silo/app/shell_outputs.hpp"
#include "silo/coupling/dem_output.hpp"
#include "silo/coupling/load_cases.hpp"
#include "silo/coupling/traction_projection.hpp"
#include "silo/coupling/wall_assessment.hpp"
#include "silo/coupling/wall_load_transfer.hpp"
#include "silo/fem/silo_shell_model.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace silo::app {

namespace {

namespace fs = std::filesystem;
using coupling::CaseAssessment;
using coupling::DemLoadCase;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The wall loads while the sliding gate clears the orifice, against those after: the largest mean
/// normal traction on one silo-wall triangle over one impulse window.
struct GateOpeningLoads {
  double start_s = 0.0, end_s = 0.0;  ///< the windows whose middle lies in the gate's travel
  std::size_t windows = 0;
  double largest_traction_Pa = 0.0;
  geometry::WallLocation at{geometry::WallRegion::hopper, 0.0, 0.0};
  double largest_traction_after_Pa = 0.0;  ///< over every window after the gate's travel
};

GateOpeningLoads gate_opening_loads(const coupling::WallLoadHistory& history,
                                    const geometry::SiloGeometry& geometry, double open_s, double clear_s) {
  GateOpeningLoads g;
  const auto& windows = history.windows();
  const auto& elements = history.elements();
  const auto [first, last] = history.windows_centred_in(open_s, clear_s);
  g.windows = last - first;
  if (first < last) {
    g.start_s = windows[first].start_s;
    g.end_s = windows[last - 1].end_s;
  }
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const bool during = w >= first && w < last;
    if (!during && windows[w].start_s < clear_s - 1e-9) continue;
    for (std::size_t r = windows[w].first; r < windows[w].last; ++r) {
      const coupling::WallElement& el = elements[history.row_element(r)];
      if (el.region != 0 && el.region != 1) continue;
      const double traction =
          -(history.row_impulse_N_s(r) * el.normal) / (windows[w].duration_s() * el.area_m2);
      if (!during) {
        g.largest_traction_after_Pa = std::max(g.largest_traction_after_Pa, traction);
      } else if (traction > g.largest_traction_Pa) {
        g.largest_traction_Pa = traction;
        g.at = geometry::locate_on_wall(
            geometry, Eigen::Vector3d(el.centroid_m[0], el.centroid_m[1], el.centroid_m[2]));
      }
    }
  }
  return g;
}

/// The mean normal pressure (outwards) and downward wall shear of the DEM loads by bands of
/// height: hopper and barrel each cut into equal bands of about `band_m`.
std::vector<ProfileRow> dem_pressure_profile(const std::vector<coupling::WallElement>& elements,
                                             const std::vector<dealii::Tensor<1, 3>>& force,
                                             const geometry::SiloGeometry& geometry, double band_m) {
  const double z_t = geometry.transition_z_m(), top = geometry.top_z_m();
  const unsigned int n_h = std::max(1u, static_cast<unsigned int>(std::ceil(z_t / band_m - 1e-9)));
  const unsigned int n_b = std::max(1u, static_cast<unsigned int>(std::ceil((top - z_t) / band_m - 1e-9)));
  std::vector<ProfileRow> rows(n_h + n_b);
  for (unsigned int k = 0; k < n_h; ++k) rows[k] = {z_t * k / n_h, z_t * (k + 1) / n_h, 1, 0.0, 0.0, 0.0};
  for (unsigned int k = 0; k < n_b; ++k)
    rows[n_h + k] = {z_t + (top - z_t) * k / n_b, z_t + (top - z_t) * (k + 1) / n_b, 0, 0.0, 0.0, 0.0};
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const coupling::WallElement& el = elements[e];
    if (el.region != 0 && el.region != 1) continue;
    const double z = el.centroid_m[2];
    unsigned int k = 0;
    if (el.region == 1)
      k = std::min(n_h - 1, static_cast<unsigned int>(std::max(0.0, z) / z_t * n_h));
    else
      k = n_h + std::min(n_b - 1, static_cast<unsigned int>(std::max(0.0, z - z_t) / (top - z_t) * n_b));
    // Down the meridian on the wall: n x e_h (n the inward normal, e_h the hoop direction).
    dealii::Tensor<1, 3> e_h({-el.centroid_m[1], el.centroid_m[0], 0.0});
    if (e_h.norm() == 0.0) continue;
    e_h /= e_h.norm();
    const dealii::Tensor<1, 3> down = dealii::cross_product_3d(el.normal, e_h);
    rows[k].area_m2 += el.area_m2;
    rows[k].normal_Pa += -(force[e] * el.normal);
    rows[k].shear_down_Pa += force[e] * down;
  }
  for (ProfileRow& r : rows)
    if (r.area_m2 > 0.0) {
      r.normal_Pa /= r.area_m2;
      r.shear_down_Pa /= r.area_m2;
    }
  return rows;
}

/// The sensors a run recorded (dem/sensor_elements.csv: the wall elements each patch summed) must be
/// this build's: the check rates the wall of the peak sensor's patch as this build places it, and a
/// run recorded by a build that placed a sensor elsewhere (B sat wholly on the barrel before it was
/// centred on the transition) read another patch. A patch's place is the area-weighted mean arc
/// position of its elements; it must lie within a quarter side of the sensor's centre. A run
/// without the file (older than it) is taken as it is. Throws DemOutputError naming the file.
void require_recorded_sensors_here(const fs::path& dem_dir,
                                   const std::vector<coupling::WallElement>& elements,
                                   const geometry::SiloGeometry& geometry) {
  const fs::path file = dem_dir / "sensor_elements.csv";
  if (!fs::exists(file)) return;
  const coupling::NumericTable patches = coupling::read_numeric_csv(file);
  const std::vector<geometry::WallSensor> sensors = geometry::default_sensors(geometry);
  std::vector<double> arc_area(sensors.size(), 0.0), area(sensors.size(), 0.0);
  for (std::size_t r = 0; r < patches.rows(); ++r) {
    const double k = patches["sensor_1"][r], e = patches["element_1"][r];
    if (k < 0 || k >= static_cast<double>(sensors.size()) || e < 0 ||
        e >= static_cast<double>(elements.size()))
      throw coupling::DemOutputError(file, patches.line_of_row[r],
                                     "sensor " + fixed(k, 0) + " or element " + fixed(e, 0) +
                                         " is not one of this run's (dem/wall_elements.csv)");
    const coupling::WallElement& el = elements[static_cast<std::size_t>(e)];
    const Eigen::Vector3d c(el.centroid_m[0], el.centroid_m[1], el.centroid_m[2]);
    const geometry::WallLocation at = geometry::locate_on_wall(geometry, c);
    arc_area[static_cast<std::size_t>(k)] +=
        el.area_m2 * geometry::meridional_position_m(geometry, at.region, at.z_m);
    area[static_cast<std::size_t>(k)] += el.area_m2;
  }
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    if (area[k] <= 0.0) continue;
    const geometry::WallSensor& sensor = sensors[k];
    const double recorded = arc_area[k] / area[k];
    const double here = geometry::sensor_centre_position_m(geometry, sensor);
    if (std::abs(recorded - here) > 0.25 * sensor.side_m)
      throw coupling::DemOutputError(
          file, 0,
          "sensor " + sensor.name + " of this run sat " + fixed(recorded * 1e3, 1) +
              " mm of wall arc above the orifice, this build's sensor " + sensor.name + " sits at " +
              fixed(here * 1e3, 1) +
              " mm: the run was recorded by a build that placed it elsewhere (B was centred on the "
              "transition on 2026-12-23); check it with that build (manifest.json's git_commit)");
  }
}

/// Mean of each sensor's normal pressure over (t0, t1] from wall_sensors.csv.
std::vector<SensorMean> sensor_means(const coupling::NumericTable& sensors,
                                     const geometry::SiloGeometry& geometry, double t0, double t1) {
  std::vector<SensorMean> means;
  const auto& t = sensors["time_s"];
  for (const geometry::WallSensor& s : geometry::default_sensors(geometry)) {
    const auto& p = sensors[s.name + "_Pa"];
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t r = 0; r < t.size(); ++r)
      if (t[r] > t0 && t[r] <= t1 + 1e-9) {
        sum += p[r];
        ++n;
      }
    // A patch over the transition ring (sensor B) is on neither region alone.
    const double s_centre = geometry::sensor_centre_position_m(geometry, s);
    const double s_transition = geometry.hopper_slant_length_m();
    const bool over_transition = std::abs(s_centre - s_transition) < 0.5 * s.side_m;
    const char* region = s.region == geometry::WallRegion::barrel ? "barrel" : "hopper";
    if (over_transition) region = "transition";
    means.push_back({s.name, s.z_center_m, region, n > 0 ? sum / static_cast<double>(n) : 0.0, n});
  }
  return means;
}

nlohmann::json case_json(const CaseAssessment& a, const DemLoadCase* dem) {
  nlohmann::json j;
  j["source"] = a.source;
  j["description"] = a.description;
  j["max_von_mises_Pa"] = a.shell.max_von_mises_Pa.value;
  j["max_von_mises_at"] = location_json(a.shell.max_von_mises_Pa.at);
  j["max_principal_Pa"] = a.shell.max_principal_Pa.value;
  j["max_principal_at"] = location_json(a.shell.max_principal_Pa.at);
  j["max_deflection_m"] = a.shell.max_deflection_m.value;
  j["max_deflection_at"] = location_json(a.shell.max_deflection_m.at);
  j["lba_factor"] = a.shell.lba_factor ? nlohmann::json(*a.shell.lba_factor) : nlohmann::json();
  j["utilization"] = a.utilization;
  j["utilization_parts"] = {
      {"von_mises", a.von_mises_ratio},
      {"tension", a.tension_ratio},
      {"deflection", a.deflection_ratio},
      {"buckling", a.buckling_ratio ? nlohmann::json(*a.buckling_ratio) : nlohmann::json()}};
  j["governing_criterion"] = a.governing;
  j["governing_location"] = location_json(a.governing_at);
  j["verdict"] = a.safe ? "SAFE" : "NOT SAFE";
  if (a.zone)
    j["peak_location"] = {{"zone", a.zone->zone.name},
                          {"utilization", a.zone->utilization},
                          {"utilization_parts",
                           {{"von_mises", a.zone->von_mises_ratio},
                            {"tension", a.zone->tension_ratio},
                            {"deflection", a.zone->deflection_ratio}}},
                          {"governing_criterion", a.zone->governing},
                          {"governing_location", location_json(a.zone->governing_at)},
                          {"verdict", a.zone->safe ? "SAFE" : "NOT SAFE"}};
  j["total_applied_force_N"] = vector_json(a.shell.total_applied_force_N);
  j["support_reaction_N"] = vector_json(a.shell.support_reaction_N);
  j["relative_residual"] = a.shell.relative_residual;
  if (!a.shell.hopper_class.empty()) j["hopper_class"] = a.shell.hopper_class;
  if (dem) {
    j["window_start_s"] = dem->start_s;
    j["window_end_s"] = dem->end_s;
    j["impulse_windows"] = dem->windows;
    j["force_conservation_rel_error"] = a.force_rel_error;
    j["moment_conservation_rel_error"] = a.moment_rel_error;
    j["dem_wall_force_N"] = vector_json(a.element_resultant->force_N);
    j["shell_nodal_force_N"] = vector_json(a.nodal_resultant->force_N);
  }
  return j;
}

}  // namespace

CaseParameters parameters_of_run(const fs::path& run_directory) {
  const fs::path file = run_directory / "manifest.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "", "cannot be read: is this the folder of a `silo dem` run?");
  nlohmann::json manifest;
  try {
    in >> manifest;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!manifest.contains("parameters") || !manifest["parameters"].is_object())
    throw InputError(file.string(), 0, "", "no 'parameters' record (not written by `silo dem`?)");
  std::ostringstream deck;
  for (const auto& [subsection, entries] : manifest["parameters"].items()) {
    if (!entries.is_object()) continue;
    deck << "subsection " << subsection << "\n";
    for (const auto& [entry, value] : entries.items())
      deck << "  set " << entry << " = " << (value.is_string() ? value.get<std::string>() : value.dump())
           << "\n";
    deck << "end\n";
  }
  return parse_case_text(deck.str(), file.string() + " (the deck the run recorded)");
}

int run_wall_check(const CaseParameters& params, const WallCheckOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const fs::path out = options.run_directory;
  const fs::path dem_dir = out / "dem";
  const fs::path wall_dir = out / "wall";
  const fs::path report_dir = out / "report";
  const WallCheckParameters& check = params.wall_check;

  // Everything is read and checked before anything is written.
  const coupling::DemRunRecord run = coupling::read_dem_run(dem_dir);
  const coupling::WallLoadHistory history = coupling::WallLoadHistory::read(dem_dir);
  const coupling::NumericTable load_cell = coupling::read_numeric_csv(dem_dir / "mass.csv");
  const coupling::NumericTable sensors = coupling::read_numeric_csv(dem_dir / "wall_sensors.csv");
  const coupling::NumericTable rest_profile = coupling::read_numeric_csv(dem_dir / "rest_wall_profile.csv");
  if (!options.force && fs::exists(out / "summary.json"))
    throw OutputDirectoryError(out.string() +
                               " already holds a wall check (summary.json); pass --force to replace it");

  const fem::SiloShellSettings settings = shell_settings(params);
  const geometry::SiloGeometry& geometry = settings.geometry;
  require_recorded_sensors_here(dem_dir, history.elements(), geometry);
  coupling::AssessmentLimits limits;
  limits.allowable_stress_Pa = check.allowable_stress_Pa;
  limits.deflection_limit_m = check.deflection_limit_m;
  limits.required_lba_factor = check.required_lba_factor;
  limits.buckling_analysis = check.buckling_analysis;

  if (root) std::cerr << "silo check: the shell model and the load transfer\n";
  fem::SiloShellModel model(settings, comm);
  const coupling::WallLoadTransfer transfer(model, history.elements(), check.geometry_tolerance_m);
  if (root)
    std::cerr << "silo check: " << model.triangulation().n_active_cells() << " shell cells, "
              << model.shell().dof_handler().n_dofs() << " DoFs (degree " << settings.shell.degree << "); "
              << transfer.n_transferred() << " DEM wall triangles mapped, the farthest "
              << fixed(transfer.largest_distance_m() * 1e3, 3) << " mm from the inner face\n";

  // The DEM load cases.
  std::vector<DemLoadCase> dem_cases;
  dem_cases.push_back(coupling::fill_load_case(history, run));
  std::string steady_note;
  double t20 = run.open_time_s, t80 = run.end_time_s;
  try {
    // The load cell's clock starts at the opening.
    const auto window = coupling::discharge_window_s(load_cell, 0.2, 0.8);
    t20 = run.open_time_s + window.first;
    t80 = run.open_time_s + window.second;
    steady_note = "the mean over the steady discharge, from 20 % to 80 % of the discharged mass";
  } catch (const coupling::DemOutputError&) {
    steady_note =
        "the mean over the whole discharge (the load cell never passed 20-80 % of a discharge: a jam?)";
  }
  dem_cases.push_back(coupling::centred_load_case(history, "discharge-mean", t20, t80, steady_note));
  unsigned int n_patches = 0;
  const std::vector<int> patches =
      coupling::wall_patches(history.elements(), geometry, check.envelope_patch_m, n_patches);
  // The envelope starts once the sliding gate has cleared the orifice. A bean caught between the
  // gate and the orifice rim while it slides is pressed by a wall of prescribed motion: the DEM's
  // gate never stalls and its beans never break, so the force on the rim grows with the overlap
  // without limit (the 60 % / 60 mm full run: 7.7 MPa on one rim triangle over 0.1 s). Those loads
  // are the gate model's, not the stored solid's; they are reported as a check of their own.
  const double gate_clear_s = std::min(run.end_time_s, run.open_time_s + gate_opening_duration_s(params));
  dem_cases.push_back(coupling::envelope_load_case(history, patches, n_patches, gate_clear_s, run.end_time_s,
                                                   check.envelope_window_s));
  dem_cases.back().description += " (" + std::to_string(n_patches) + " patches of about " +
                                  fixed(check.envelope_patch_m * 1e3, 0) + " mm; from " +
                                  fixed(gate_clear_s, 3) + " s" + ", when the gate has cleared the orifice)";
  // The gate's travel: the largest mean normal traction on one wall triangle over the windows in it,
  // against the same over each window after it.
  const GateOpeningLoads gate_loads = gate_opening_loads(history, geometry, run.open_time_s, gate_clear_s);

  // The code loads of the same beans.
  const SiloLoadParameters& deck_solid = params.silo_loads;
  const coupling::DerivedSolid derived = coupling::derive_solid(
      rest_profile, run, geometry,
      fem::loads::BulkSolid{deck_solid.bulk_unit_weight_N_m3, deck_solid.lateral_pressure_ratio,
                            deck_solid.wall_friction_barrel, deck_solid.wall_friction_hopper,
                            deck_solid.internal_friction_angle_deg},
      params.integration.gravity_m_s2);
  std::vector<fem::SiloLoadCase> code_cases;
  for (const auto& [name, which] : {std::pair{"en1991-filling", fem::loads::LoadCase::filling},
                                    std::pair{"en1991-discharge", fem::loads::LoadCase::discharge}}) {
    fem::SiloLoadCase c = en1991_load_case(params, derived.solid, which, name);
    c.solid_options.surface_z_m = run.bed_surface_z_m;
    code_cases.push_back(c);
  }

  if (root) {
    fs::create_directories(wall_dir);
    fs::create_directories(report_dir);
  }

  // The flow pattern from where the mean wall pressure peaks during the steady discharge, and that
  // sensor's band of the wall (its meridional extent, all around), rated on its own in every case:
  // whether the wall is safe where the pressure peaks.
  const std::vector<SensorMean> means = sensor_means(sensors, geometry, t20, t80);
  std::size_t peak = 0;
  for (std::size_t i = 1; i < means.size(); ++i)
    if (means[i].mean_Pa > means[peak].mean_Pa) peak = i;
  const bool at_or_below_transition = means[peak].name == "A" || means[peak].name == "B";
  const std::string flow_pattern = at_or_below_transition ? "mass" : "funnel";
  coupling::WallZone peak_zone;
  for (const geometry::WallSensor& sensor : geometry::default_sensors(geometry))
    if (sensor.name == means[peak].name) {
      const double s_centre = geometry::sensor_centre_position_m(geometry, sensor);
      peak_zone = {"sensor " + sensor.name, s_centre - 0.5 * sensor.side_m, s_centre + 0.5 * sensor.side_m};
    }

  // The traction field of the DEM loads, for ParaView (the analysis uses the nodal loads).
  const coupling::TractionProjection traction_projection(model);

  // Solve and assess every case.
  std::vector<CaseAssessment> results;
  double traction_error = 0.0;
  std::vector<std::pair<std::string, std::string>> vtus;
  std::vector<std::vector<ProfileRow>> profiles;
  const double band = params.output.profile_band_height_m;
  for (const DemLoadCase& c : dem_cases) {
    const auto t_case = std::chrono::steady_clock::now();
    const dealii::Vector<double> nodal = transfer.nodal_loads(c.element_force_N);
    fem::SiloLoadCase load;
    load.name = c.name;
    CaseAssessment a = coupling::assess_load_case(model, load, &nodal, limits, &peak_zone);
    a.source = "DEM";
    a.description = c.description;
    a.element_resultant = transfer.element_resultant(c.element_force_N);
    a.nodal_resultant = transfer.nodal_resultant(nodal);
    const double f_scale = std::max(a.element_resultant->force_N.norm(), 1e-300);
    const double m_scale =
        std::max(a.element_resultant->moment_N_m.norm(), f_scale * geometry.barrel_radius_m());
    a.force_rel_error = (a.nodal_resultant->force_N - a.element_resultant->force_N).norm() / f_scale;
    a.moment_rel_error = (a.nodal_resultant->moment_N_m - a.element_resultant->moment_N_m).norm() / m_scale;
    const coupling::TractionField traction = traction_projection.project(nodal);
    traction_error = std::max(
        traction_error,
        (traction_projection.resultant_N(traction.traction_Pa) - a.element_resultant->force_N).norm() /
            f_scale);
    const std::string stem = file_stem(c.name);
    model.write_vtu(
        wall_dir.string(), stem,
        {{&traction_projection.vector_dof_handler(), &traction.traction_Pa, "dem_wall_traction_Pa"},
         {&traction_projection.scalar_dof_handler(), &traction.normal_pressure_Pa, "dem_wall_pressure_Pa"},
         {&traction_projection.scalar_dof_handler(), &traction.shear_traction_Pa, "dem_wall_shear_Pa"}});
    vtus.emplace_back(c.name, stem + ".vtu");
    if (root) write_meridian_csv(wall_dir / (stem + "_meridian.csv"), a.meridian, c.name);
    profiles.push_back(dem_pressure_profile(history.elements(), c.element_force_N, geometry, band));
    if (root)
      std::cerr << "silo check: load case " << c.name << ": utilization " << a.utilization << " ("
                << a.governing << "), " << fixed(seconds_since(t_case), 1) << " s\n";
    results.push_back(std::move(a));
  }
  for (const fem::SiloLoadCase& c : code_cases) {
    const auto t_case = std::chrono::steady_clock::now();
    CaseAssessment a = coupling::assess_load_case(model, c, nullptr, limits, &peak_zone);
    a.source = "EN 1991-4";
    a.description = std::string("EN 1991-4 style ") +
                    (c.solid_options.load_case == fem::loads::LoadCase::filling ? "filling" : "discharge") +
                    " pressures (Janssen barrel, hopper " + a.shell.hopper_class +
                    ") of the beans as the DEM bed gives them; equivalent surface at the bed surface z = " +
                    fixed(run.bed_surface_z_m, 3) + " m";
    const std::string stem = file_stem(c.name);
    model.write_vtu(wall_dir.string(), stem);
    vtus.emplace_back(c.name, stem + ".vtu");
    if (root) write_meridian_csv(wall_dir / (stem + "_meridian.csv"), a.meridian, c.name);
    std::vector<ProfileRow> rows = profiles.front();  // the same bands
    for (ProfileRow& r : rows) {
      const double z = 0.5 * (r.z_bottom_m + r.z_top_m);
      const fem::loads::WallPressures p =
          fem::loads::wall_pressures_at(geometry, *c.bulk_solid, c.solid_options, z);
      r.normal_Pa = p.normal_Pa;
      r.shear_down_Pa = p.friction_Pa;
    }
    profiles.push_back(rows);
    if (root)
      std::cerr << "silo check: load case " << c.name << ": utilization " << a.utilization << " ("
                << a.governing << "), " << fixed(seconds_since(t_case), 1) << " s\n";
    results.push_back(std::move(a));
  }

  // The checks.
  const CaseAssessment& fill = results.front();
  double gate_z_N = 0.0;
  for (std::size_t e = 0; e < history.elements().size(); ++e)
    if (history.elements()[e].region < 0) gate_z_N += dem_cases.front().element_force_N[e][2];
  const double wall_z_N = fill.nodal_resultant->force_N[2];
  const double vertical_error = std::abs(-(wall_z_N + gate_z_N) - run.bed_weight_N) / run.bed_weight_N;
  double force_error = 0.0, moment_error = 0.0;
  for (const CaseAssessment& a : results)
    if (a.element_resultant) {
      force_error = std::max(force_error, a.force_rel_error);
      moment_error = std::max(moment_error, a.moment_rel_error);
    }
  std::size_t governing = 0;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].utilization > results[governing].utilization) governing = i;

  // Mesh sensitivity: the governing case again on a mesh with half the cells in each direction
  // (one global refinement less where the base mesh was refined): the change of the peak stress
  // from that mesh to the base one bounds the base mesh's own error from above (for a converging
  // solution the error falls by 2^p per halving).
  std::optional<double> mesh_sensitivity, coarse_peak;
  std::string coarse_mesh;
  if (check.mesh_sensitivity) {
    if (root)
      std::cerr << "silo check: mesh sensitivity (" << results[governing].name << " on a coarser mesh)\n";
    fem::SiloShellSettings coarse_settings = settings;
    if (settings.resolution.global_refinements > 0) {
      coarse_settings.resolution.global_refinements -= 1;
      coarse_mesh = "one global refinement less";
    } else {
      const fem::MeridionalCells cells = fem::meridional_cells(model.midsurface(), settings.resolution);
      coarse_settings.resolution.circumferential_cells =
          std::max(4u, 4 * ((settings.resolution.circumferential_cells / 2 + 3) / 4));
      coarse_settings.resolution.barrel_meridional_cells = std::max(1u, cells.barrel / 2);
      coarse_settings.resolution.hopper_meridional_cells = std::max(1u, cells.hopper / 2);
      coarse_mesh = std::to_string(coarse_settings.resolution.circumferential_cells) + " x (" +
                    std::to_string(coarse_settings.resolution.barrel_meridional_cells) + " + " +
                    std::to_string(coarse_settings.resolution.hopper_meridional_cells) + ") cells against " +
                    std::to_string(settings.resolution.circumferential_cells) + " x (" +
                    std::to_string(cells.barrel) + " + " + std::to_string(cells.hopper) + ")";
    }
    fem::SiloShellModel coarse(coarse_settings, comm);
    coupling::AssessmentLimits no_lba = limits;
    no_lba.buckling_analysis = false;
    CaseAssessment a;
    if (governing < dem_cases.size()) {
      const coupling::WallLoadTransfer coarse_transfer(coarse, history.elements(),
                                                       check.geometry_tolerance_m);
      const dealii::Vector<double> nodal = coarse_transfer.nodal_loads(dem_cases[governing].element_force_N);
      fem::SiloLoadCase load;
      load.name = dem_cases[governing].name;
      a = coupling::assess_load_case(coarse, load, &nodal, no_lba);
    } else {
      a = coupling::assess_load_case(coarse, code_cases[governing - dem_cases.size()], nullptr, no_lba);
    }
    coarse_peak = a.shell.max_von_mises_Pa.value;
    mesh_sensitivity = std::abs(*coarse_peak - results[governing].shell.max_von_mises_Pa.value) /
                       results[governing].shell.max_von_mises_Pa.value;
  }

  // The wall where the pressure peaks: the worst case over that sensor's band.
  std::size_t peak_governing = 0;
  for (std::size_t i = 1; i < results.size(); ++i)
    if (results[i].zone->utilization > results[peak_governing].zone->utilization) peak_governing = i;
  const coupling::ZoneRating& at_peak = *results[peak_governing].zone;

  // One-way coupling: each DEM case's largest wall deflection against a bean's Hertz overlap on the
  // wall under its share (pi d^2 / 4) of that case's largest band pressure, and against its diameter.
  const double d = params.bean.shape == "clump"
                       ? std::cbrt(params.bean.length_m * params.bean.width_m * params.bean.thickness_m)
                       : params.bean.diameter_m;
  const double E_bean = params.integration.reduced_youngs_modulus_Pa > 0.0
                            ? params.integration.reduced_youngs_modulus_Pa
                            : params.bean.youngs_modulus_Pa;
  const double E_star =
      1.0 / ((1.0 - params.bean.poisson_ratio * params.bean.poisson_ratio) / E_bean +
             (1.0 - params.wall_material.poisson_ratio * params.wall_material.poisson_ratio) /
                 params.wall_material.youngs_modulus_Pa);
  double deflection = 0.0, overlap = 0.0, worst_ratio = -1.0;
  std::string worst_case;
  for (std::size_t i = 0; i < dem_cases.size(); ++i) {
    double p_max = 0.0;
    for (const ProfileRow& r : profiles[i]) p_max = std::max(p_max, r.normal_Pa);
    const double F_bean = p_max * M_PI * d * d / 4.0;
    const double delta = std::pow(3.0 * F_bean / (4.0 * E_star * std::sqrt(0.5 * d)), 2.0 / 3.0);
    const double u = results[i].shell.max_deflection_m.value;
    if (delta > 0.0 && u / delta > worst_ratio) {
      worst_ratio = u / delta;
      worst_case = results[i].name;
      deflection = u;
      overlap = delta;
    }
  }

  bool all_safe = true;
  for (const CaseAssessment& a : results) all_safe = all_safe && a.safe;

  // DIR/summary.json.
  nlohmann::json summary;
  summary["dem"] = run.summary;
  summary["verdict"] = all_safe ? "SAFE" : "NOT SAFE";
  summary["governing_load_case"] = results[governing].name;
  summary["governing_criterion"] = results[governing].governing;
  summary["governing_location"] = location_json(results[governing].governing_at);
  summary["utilization"] = results[governing].utilization;
  summary["flow_pattern"] = flow_pattern;
  summary["flow_pattern_rule"] =
      "the highest sensor mean of the wall pressure over the steady discharge: at or below the transition "
      "(A, "
      "B) reads as mass flow, above it (C, D, E) as funnel flow (the stagnant zone's upper edge)";
  summary["mfi"] = std::isfinite(run.mfi) ? nlohmann::json(run.mfi) : nlohmann::json();
  summary["peak_pressure_sensor"] = means[peak].name;
  summary["peak_pressure_z_m"] = means[peak].z_m;
  summary["peak_pressure_Pa"] = means[peak].mean_Pa;
  nlohmann::json sensor_json = nlohmann::json::object();
  for (const SensorMean& m : means)
    sensor_json[m.name] = {{"z_m", m.z_m}, {"mean_Pa", m.mean_Pa}, {"samples", m.samples}};
  summary["sensor_means_steady_discharge"] = sensor_json;
  summary["steady_discharge_s"] = {t20, t80};
  summary["peak_location"] = {
      {"sensor", means[peak].name},
      {"meridional_band_m", {peak_zone.s_min_m, peak_zone.s_max_m}},
      {"utilization", at_peak.utilization},
      {"governing_load_case", results[peak_governing].name},
      {"governing_criterion", at_peak.governing},
      {"governing_location", location_json(at_peak.governing_at)},
      {"verdict", at_peak.safe ? "SAFE" : "NOT SAFE"},
      {"wall_points_rated", at_peak.shell.points_rated},
      {"rule",
       "the wall of the peak-pressure sensor's band (its meridional extent, arc length s from the orifice "
       "ring, all around), rated in every load case on its own: von Mises, tension and deflection "
       "against the same limits; the buckling factor belongs to the whole shell and is left out here"}};
  nlohmann::json cases = nlohmann::json::object();
  for (std::size_t i = 0; i < results.size(); ++i)
    cases[results[i].name] = case_json(results[i], i < dem_cases.size() ? &dem_cases[i] : nullptr);
  summary["load_cases"] = cases;
  summary["checks"] = {
      {"force_conservation_rel_error", force_error},
      {"moment_conservation_rel_error", moment_error},
      {"vertical_equilibrium_rel_error", vertical_error},
      {"vertical_equilibrium",
       {{"within_1_percent", vertical_error <= 0.01},
        {"bean_weight_N", run.bed_weight_N},
        {"wall_vertical_force_N", wall_z_N},
        {"gate_vertical_force_N", gate_z_N}}},
      {"mesh_sensitivity_rel", mesh_sensitivity ? nlohmann::json(*mesh_sensitivity) : nlohmann::json()},
      {"mesh_sensitivity_case", results[governing].name},
      {"mesh_sensitivity_coarse_max_von_mises_Pa",
       coarse_peak ? nlohmann::json(*coarse_peak) : nlohmann::json()},
      {"mesh_sensitivity_coarse_mesh", coarse_mesh},
      {"largest_triangle_distance_m", transfer.largest_distance_m()},
      {"traction_field_resultant_rel_error", traction_error},
      {"gate_opening",
       {{"start_s", gate_loads.start_s},
        {"end_s", gate_loads.end_s},
        {"windows", gate_loads.windows},
        {"largest_triangle_traction_Pa", gate_loads.largest_traction_Pa},
        {"largest_triangle_traction_at", location_json(gate_loads.at)},
        {"largest_triangle_traction_after_Pa", gate_loads.largest_traction_after_Pa},
        {"note",
         "the largest mean normal traction on one silo-wall triangle over one impulse window while "
         "the sliding gate clears the orifice, and over every window after it. The gate's travel is "
         "left out of discharge-peak: a bean caught between the DEM's gate (prescribed motion, "
         "never stalls) and the orifice rim is pressed without limit, so those loads are the "
         "gate model's, not the stored solid's"}}}};
  summary["one_way_coupling"] = {
      {"load_case", worst_case},
      {"largest_wall_deflection_m", deflection},
      {"bean_diameter_m", d},
      {"estimated_bean_wall_overlap_m", overlap},
      {"deflection_over_overlap", overlap > 0.0 ? deflection / overlap : 0.0},
      {"deflection_over_diameter", deflection / d},
      {"note",
       "for the DEM load case with the largest ratio: its largest wall deflection against the Hertz "
       "overlap of one bean of the DEM's stiffness on the wall under its share pi d^2/4 of that case's "
       "largest band pressure, and against the bean diameter. A deflection far below the diameter leaves "
       "the bed's geometry as the DEM had it; one comparable to the overlap would change the contact "
       "forces of a bean pressed on the wall, so the coupling would need to be two-way there"}};
  summary["en1991_solid"] = {{"unit_weight_N_m3", derived.solid.unit_weight_N_m3},
                             {"unit_weight_source", derived.unit_weight_source},
                             {"lateral_pressure_ratio_K", derived.solid.lateral_pressure_ratio_K},
                             {"lateral_pressure_ratio_source", derived.lateral_ratio_source},
                             {"wall_friction_barrel", derived.solid.wall_friction_barrel_mu},
                             {"wall_friction_hopper", derived.solid.wall_friction_hopper_mu},
                             {"wall_friction_source", derived.wall_friction_source},
                             {"internal_friction_angle_deg", derived.solid.angle_of_internal_friction_deg},
                             {"internal_friction_source", derived.internal_friction_source}};
  summary["limits"] = {{"allowable_stress_Pa", limits.allowable_stress_Pa},
                       {"deflection_limit_m", limits.deflection_limit_m},
                       {"required_lba_factor", limits.required_lba_factor}};
  summary["shell"] = {{"n_dofs", model.shell().dof_handler().n_dofs()},
                      {"n_cells", model.triangulation().n_active_cells()},
                      {"degree", settings.shell.degree},
                      {"support", params.shell_model.support},
                      {"self_weight", params.shell_model.self_weight}};
  summary["quick_preset"] = options.quick_preset;
  summary["wall_check_wall_clock_s"] = seconds_since(t_start);
  summary["conventions"] =
      "SI units; z up, z = 0 at the orifice plane; locations are inner-wall points; stresses in the "
      "meridional / "
      "hoop frame, tension positive; forces of the beans on the wall";

  if (!root) return 0;
  write_pvd(wall_dir / "shell.pvd", vtus);
  {
    std::vector<std::string> names;
    for (const CaseAssessment& a : results) names.push_back(a.name);
    write_atomically(wall_dir / "pressure_profiles.csv", [&](std::ostream& o) {
      o << "# Wall pressure by bands of height for every load case: DEM cases from the transferred loads "
           "(mean "
           "over the band's\n# wall triangles), EN 1991-4 cases at the band's mid-height; normal_Pa "
           "outwards, "
           "shear_down_Pa down the meridian.\n";
      o << "z_bottom_m,z_top_m,region_1";
      for (const std::string& n : names)
        o << "," << file_stem(n) << "_normal_Pa," << file_stem(n) << "_shear_down_Pa";
      o << "\n";
      for (std::size_t r = 0; r < profiles.front().size(); ++r) {
        const ProfileRow& row = profiles.front()[r];
        o << row.z_bottom_m << "," << row.z_top_m << "," << row.region;
        for (const auto& p : profiles) o << "," << p[r].normal_Pa << "," << p[r].shear_down_Pa;
        o << "\n";
      }
    });
  }
  write_atomically(out / "summary.json", [&](std::ostream& o) { o << summary.dump(2) << "\n"; });

  ReportInput report;
  report.run_directory = out;
  report.params = &params;
  report.summary = &summary;
  report.results = &results;
  report.profiles = &profiles;
  report.sensors = &sensors;
  report.load_cell = &load_cell;
  report.sensor_means = means;
  report.quick_preset = options.quick_preset;
  // The DEM run's manifest, read once: its thread count goes into the report, and the check is
  // recorded in it beside the run (a missing or unreadable one is started afresh).
  nlohmann::json manifest;
  {
    std::ifstream in(out / "manifest.json");
    manifest = nlohmann::json::parse(in, nullptr, false);
    if (!manifest.is_object()) manifest = nlohmann::json::object();
  }
  const auto threads = manifest.find("threads");
  if (threads != manifest.end() && threads->is_number_integer()) report.dem_threads = threads->get<int>();
  const ReportOutcome written = write_report(report, report_dir);

  {
    nlohmann::json outputs = {{"summary", "summary.json"},
                              {"shell", "wall/shell.pvd"},
                              {"pressure_profiles", "wall/pressure_profiles.csv"},
                              {"report", "report/index.html"}};
    manifest["assessment"] = {{"command", options.command_line},
                              {"end_time", iso8601_utc(std::chrono::system_clock::now())},
                              {"wall_clock_s", seconds_since(t_start)},
                              {"verdict", summary["verdict"]},
                              {"outputs", outputs},
                              {"plots", written.plots}};
    write_atomically(out / "manifest.json", [&](std::ostream& o) { o << manifest.dump(2) << "\n"; });
  }

  std::printf("silo check: %s (governing: %s, %s, utilization %.3g at %s z = %.3f m, theta %.0f deg)\n",
              all_safe ? "SAFE" : "NOT SAFE", results[governing].name.c_str(),
              results[governing].governing.c_str(), results[governing].utilization,
              results[governing].governing_at.region == geometry::WallRegion::barrel ? "barrel" : "hopper",
              results[governing].governing_at.z_m, results[governing].governing_at.theta_deg);
  std::printf("silo check: %s flow (peak mean wall pressure on sensor %s, z = %.3f m; MFI %.3f)\n",
              flow_pattern.c_str(), means[peak].name.c_str(), means[peak].z_m, run.mfi);
  std::printf("silo check: the wall at sensor %s: %s (utilization %.3g, %s, %s, z = %.3f m)\n",
              means[peak].name.c_str(), at_peak.safe ? "SAFE" : "NOT SAFE", at_peak.utilization,
              results[peak_governing].name.c_str(), at_peak.governing.c_str(), at_peak.governing_at.z_m);
  std::printf("silo check: force kept to %.1e, vertical equilibrium of the fill %.2e, mesh sensitivity %s\n",
              force_error, vertical_error,
              mesh_sensitivity ? fixed(*mesh_sensitivity, 4).c_str() : "not computed");
  if (gate_loads.windows > 0)
    std::printf(
        "silo check: while the gate slid (%.3f-%.3f s, left out of discharge-peak) the largest triangle "
        "traction was %.3g Pa (%s z = %.3f m); %.3g Pa after it\n",
        gate_loads.start_s, gate_loads.end_s, gate_loads.largest_traction_Pa,
        gate_loads.at.region == geometry::WallRegion::barrel ? "barrel" : "hopper", gate_loads.at.z_m,
        gate_loads.largest_traction_after_Pa);
  std::printf("silo check: report %s\n", (report_dir / "index.html").string().c_str());
  return 0;
}

}  // namespace silo::app
