// The load-case report of a wall check: DIR/report/index.html, one self-contained page (no network:
// the plots are SVG inlined in the page, the styles in a <style> element) with the case and its
// parameters, the mass profile and flow rate, the wall pressure at A-E against time, the pressure
// against height of every load case beside the EN 1991-4 curves, the meridional and hoop stresses and
// the deflection along a meridian, the utilization table and the verdict, the checks, and links to
// the ParaView files. The plots are drawn by gnuplot (Debian's gnuplot-nox, installed by
// scripts/install-deps.sh); their data and scripts stay in DIR/report/plots/ so that a figure can be
// redrawn or restyled.
#pragma once

#include "silo/app/figures.hpp"
#include "silo/app/parameters.hpp"
#include "silo/coupling/dem_output.hpp"
#include "silo/coupling/wall_assessment.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace silo::app {

/// One band of a pressure-against-height profile.
struct ProfileRow {
  double z_bottom_m, z_top_m;
  int region;  ///< 0 barrel, 1 hopper
  double area_m2;
  double normal_Pa;      ///< outwards
  double shear_down_Pa;  ///< down the meridian
};

/// A sensor's mean normal pressure over the steady discharge.
struct SensorMean {
  std::string name;
  double z_m;
  std::string region;
  double mean_Pa;
  std::size_t samples;
};

struct ReportInput {
  std::filesystem::path run_directory;
  const CaseParameters* params = nullptr;
  const nlohmann::json* summary = nullptr;  ///< DIR/summary.json's content
  const std::vector<coupling::CaseAssessment>* results = nullptr;
  const std::vector<std::vector<ProfileRow>>* profiles = nullptr;  ///< one per result, same bands
  const coupling::NumericTable* sensors = nullptr;                 ///< wall_sensors.csv
  const coupling::NumericTable* load_cell = nullptr;               ///< mass.csv
  std::vector<SensorMean> sensor_means;
  bool quick_preset = false;
  int dem_threads = 0;  ///< OpenMP threads of the DEM run (its manifest), 0 if not recorded
};

struct ReportOutcome {
  std::filesystem::path page;
  unsigned int plots = 0;  ///< SVG figures drawn (0 when gnuplot is missing: the page says so)
};

/// Writes `directory`/index.html (through a .partial file and a rename) and its plots.
ReportOutcome write_report(const ReportInput& input, const std::filesystem::path& directory);

/// The HTML text of `text` with & < > " escaped.
std::string html_escape(const std::string& text);

/// A drawn figure as an HTML <figure> (id `id_prefix` + its id): the inline SVG, or the reason it
/// could not be drawn, and its caption.
std::string figure_html(const Figure& f, const std::string& id_prefix);

}  // namespace silo::app
