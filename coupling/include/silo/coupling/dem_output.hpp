// The DEM run's outputs that the wall model reads, from a run folder's dem/ (written by `silo dem`):
//   wall_elements.csv   every wall triangle (and plane) with its centroid, normal, area and region;
//   wall_loads.csv      the beans' impulse on each element over consecutive windows of simulated time;
//   mass.csv            the load cell (discharged mass against time);
//   wall_sensors.csv    the mean normal traction on the sensor patches A-E against time;
//   rest_wall_profile.csv  the settled bed's wall pressure by bands of height;
//   summary.json        the procedure's times and the bed's rest record.
// Every reader checks what it reads and throws DemOutputError naming the file, the line and the
// column.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace silo::coupling {

/// A DEM output file that is missing or malformed: what() reads "FILE:LINE: what is wrong" (no
/// LINE when the problem has none).
class DemOutputError : public std::runtime_error {
public:
  DemOutputError(const std::filesystem::path& file, std::size_t line, const std::string& message);
};

/// A CSV file of numbers as `silo` writes them: '#' comment lines, one header of column names with
/// their units ("time_s"), then rows of numbers.
struct NumericTable {
  std::filesystem::path file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;  ///< values[column][row]
  std::vector<std::size_t> line_of_row;     ///< 1-based line of each row in the file

  std::size_t rows() const { return line_of_row.size(); }
  /// The index of a column; throws DemOutputError naming the file and the column when it is missing.
  std::size_t column(const std::string& name) const;
  const std::vector<double>& operator[](const std::string& name) const { return values[column(name)]; }
};

/// Reads a numeric CSV; throws DemOutputError for a missing file, no header, a repeated column, a
/// row with the wrong number of fields or a field that is not a finite number.
NumericTable read_numeric_csv(const std::filesystem::path& file);

/// One wall element of the DEM (a triangle of a mesh wall, or a plane).
struct WallElement {
  dealii::Point<3> centroid_m;
  dealii::Tensor<1, 3> normal;  ///< unit, pointing towards the particles (into the silo)
  double area_m2 = 0.0;
  int wall = -1;    ///< mesh wall index, -1 for a plane
  int region = -1;  ///< 0 barrel, 1 hopper, -1 not the silo wall (the gate)
};

/// One window of wall_loads.csv: the rows [first, last) of the history's flat arrays.
struct ImpulseWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  std::size_t first = 0;
  std::size_t last = 0;
  double duration_s() const { return end_s - start_s; }
};

/// The beans' impulse on every wall element, window by window (wall_elements.csv + wall_loads.csv).
/// The mean force of an element over a span of windows is its summed impulse over the span's
/// duration, so any span keeps the DEM's total force exactly.
class WallLoadHistory {
public:
  static WallLoadHistory read(const std::filesystem::path& dem_directory);

  /// Built from data in memory (tests): `windows` in time order, each element index < elements.
  WallLoadHistory(std::vector<WallElement> elements, std::vector<ImpulseWindow> windows,
                  std::vector<std::uint32_t> element, std::vector<dealii::Tensor<1, 3>> impulse_N_s);

  const std::vector<WallElement>& elements() const { return elements_; }
  const std::vector<ImpulseWindow>& windows() const { return windows_; }
  std::uint32_t row_element(std::size_t row) const { return element_[row]; }
  const dealii::Tensor<1, 3>& row_impulse_N_s(std::size_t row) const { return impulse_[row]; }

  /// The windows that lie inside [t0_s, t1_s] (their ends within half a micro-second outside
  /// count as inside): [first, last), empty when none.
  std::pair<std::size_t, std::size_t> windows_within(double t0_s, double t1_s) const;
  /// The windows whose mid-time lies inside [t0_s, t1_s] (a span that whole windows do not fit:
  /// the steady discharge of a short run): [first, last), empty when none.
  std::pair<std::size_t, std::size_t> windows_centred_in(double t0_s, double t1_s) const;
  /// The summed impulse of every element over the windows [first, last) (size: elements).
  std::vector<dealii::Tensor<1, 3>> summed_impulse_N_s(std::size_t first, std::size_t last) const;

private:
  std::vector<WallElement> elements_;
  std::vector<ImpulseWindow> windows_;
  std::vector<std::uint32_t> element_;
  std::vector<dealii::Tensor<1, 3>> impulse_;
};

/// The procedure's times and the bed at rest, from summary.json.
struct DemRunRecord {
  std::filesystem::path directory;  ///< the run's dem/ folder
  nlohmann::json summary;           ///< the whole summary.json
  double settle_end_s = 0.0;        ///< the rest starts here
  double open_time_s = 0.0;         ///< the gate opens here
  double end_time_s = 0.0;
  bool jammed = false;
  double mfi = 0.0;  ///< NaN when the run has none
  double bed_mass_kg = 0.0;
  double bed_weight_N = 0.0;
  double bulk_density_kg_m3 = 0.0;
  double bed_surface_z_m = 0.0;
  double flow_rate_kg_s = 0.0;
};

/// Reads DIR/summary.json (DIR the run's dem/ folder); throws DemOutputError when a field the wall
/// model needs is missing (a run that stopped before the gate opened has no rest record).
DemRunRecord read_dem_run(const std::filesystem::path& dem_directory);

/// The times (on the load cell's clock, which starts at the opening) at which the load cell first reaches
/// `low` and `high` (fractions, 0.2 and 0.8) of the finally discharged mass: the steady discharge window.
/// Throws DemOutputError when the load cell never gets there.
std::pair<double, double> discharge_window_s(const NumericTable& load_cell, double low, double high);

}  // namespace silo::coupling
