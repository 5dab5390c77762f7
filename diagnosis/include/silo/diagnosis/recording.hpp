// A rig's recording of one discharge: what `silo diagnose` compares the simulation with.
//
// The recording format (one folder; every file but the condition is optional, any subset may be
// present, and a file that is present is read whole and checked):
//
//   case.prm           the condition: a whole case deck (silo params), or instead
//   condition.prm      a deck's reference plus overrides: `set Case = PATH` (relative to the folder)
//                      and, after it, any deck entries in the deck's own subsections; they replace
//                      the named deck's values.
//   load_cell.csv      time_s,mass_kg: the load cell under the orifice, time since the gate opened.
//   wall_pressure.csv  time_s,<S>_Pa,...: one column per wall sensor of the rig (A-E), in Pa.
//   markers.csv        time_s,v_wall_m_s,v_center_m_s: the marker layer's velocities (video).
//   outcomes.csv       one header and one row of summary outcomes, for studies that report only
//                      tables: any of jammed (yes/no), flow_rate_kg_s, flow_rate_sd_kg_s,
//                      discharge_time_s, discharge_time_sd_s, mfi, mfi_sd, flow_class
//                      (mass/funnel/no-flow), peak_pressure_sensor, repeats (how many discharges
//                      the figures are over). A cell may be empty (not reported).
//
// CSV files may begin with comment lines (`#`); the first other line is the header, whose names
// carry their units as the project's outputs do. Times must increase strictly. Errors name the
// file, the line and the column (RecordingError).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::diagnosis {

/// A malformed recording: the file, the 1-based line (0: the file as a whole) and the 1-based
/// column (0: the line as a whole) where it is wrong; what() says all of it.
class RecordingError : public std::runtime_error {
public:
  RecordingError(std::filesystem::path file, std::size_t line, std::size_t column,
                 const std::string& message);
  const std::filesystem::path& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

private:
  std::filesystem::path file_;
  std::size_t line_;
  std::size_t column_;
};

/// The condition a recording is of.
struct RecordingCondition {
  std::filesystem::path file;       ///< case.prm or condition.prm in the recording folder
  bool is_reference = false;        ///< condition.prm: a deck's reference plus overrides
  std::filesystem::path case_file;  ///< the deck itself (case.prm, or the Case of condition.prm)
  /// The override entries of condition.prm (everything but its `set Case` line), as deck text.
  std::string overrides_prm;
};

/// The load cell: mass on the cell against time since the gate opened.
struct LoadCellRecord {
  std::vector<double> time_s;
  std::vector<double> mass_kg;
};

/// The wall pressure sensors: pressure_Pa[k][i] is sensor `sensors[k]` at time_s[i].
struct WallPressureRecord {
  std::vector<double> time_s;
  std::vector<std::string> sensors;
  std::vector<std::vector<double>> pressure_Pa;
};

/// The marker layer's velocities against time (video).
struct MarkerRecord {
  std::vector<double> time_s;
  std::vector<double> v_wall_m_s;
  std::vector<double> v_center_m_s;
};

/// Summary outcomes as a study reports them in a table; any field may be absent.
struct MeasuredOutcomes {
  std::optional<bool> jammed;
  std::optional<double> flow_rate_kg_s;
  std::optional<double> flow_rate_sd_kg_s;
  std::optional<double> discharge_time_s;
  std::optional<double> discharge_time_sd_s;
  std::optional<double> mfi;
  std::optional<double> mfi_sd;
  std::optional<std::string> flow_class;            ///< mass, funnel or no-flow
  std::optional<std::string> peak_pressure_sensor;  ///< one of the rig's sensors
  int repeats = 1;                                  ///< discharges the figures are over
};

struct Recording {
  std::filesystem::path folder;
  RecordingCondition condition;
  std::optional<LoadCellRecord> load_cell;
  std::optional<WallPressureRecord> wall_pressure;
  std::optional<MarkerRecord> markers;
  MeasuredOutcomes outcomes;  ///< from outcomes.csv, if present

  /// True when it holds no measurement at all (a condition alone).
  bool empty() const;
};

/// Reads and checks a recording folder. `rig_sensors` are the wall sensors the rig has (the case
/// deck's); a wall_pressure.csv column or a peak_pressure_sensor naming another is an error.
/// Throws RecordingError on anything malformed, and when the folder has neither case.prm nor
/// condition.prm (or both), or holds no measurement.
Recording read_recording(const std::filesystem::path& folder,
                         const std::vector<std::string>& rig_sensors = {"A", "B", "C", "D", "E"});

}  // namespace silo::diagnosis
