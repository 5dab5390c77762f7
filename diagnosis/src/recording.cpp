#include "silo/diagnosis/recording.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace silo::diagnosis {

namespace fs = std::filesystem;

namespace {

std::string describe(const fs::path& file, std::size_t line, std::size_t column, const std::string& message) {
  std::ostringstream s;
  s << file.string();
  if (line > 0) s << ", line " << line;
  if (column > 0) s << ", column " << column;
  s << ": " << message;
  return s.str();
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

/// One CSV file: its header and its rows, each row with the line it came from.
struct CsvTable {
  fs::path file;
  std::size_t header_line = 0;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> row_lines;

  [[noreturn]] void fail(std::size_t line, std::size_t column, const std::string& message) const {
    throw RecordingError(file, line, column, message);
  }
};

CsvTable read_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw RecordingError(file, 0, 0, "cannot be read");
  CsvTable table;
  table.file = file;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    auto cells = split_cells(text);
    if (table.header.empty()) {
      table.header = std::move(cells);
      table.header_line = number;
      continue;
    }
    if (cells.size() != table.header.size())
      table.fail(number, std::min(cells.size(), table.header.size()) + 1,
                 "has " + std::to_string(cells.size()) + " cells where the header (line " +
                     std::to_string(table.header_line) + ") has " + std::to_string(table.header.size()));
    table.rows.push_back(std::move(cells));
    table.row_lines.push_back(number);
  }
  if (table.header.empty()) table.fail(0, 0, "has no header line");
  return table;
}

/// A finite number, the whole cell; `what` names the quantity for the message.
double parse_number(const CsvTable& t, std::size_t row, std::size_t column, const std::string& what) {
  const std::string& cell = t.rows[row][column];
  const std::size_t line = t.row_lines[row];
  if (cell.empty()) t.fail(line, column + 1, what + " is empty");
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE)
    t.fail(line, column + 1, what + " '" + cell + "' is not a number");
  if (!std::isfinite(value)) t.fail(line, column + 1, what + " is " + cell + ", not a finite number");
  return value;
}

/// The quantity part of a header name and its unit, split at the unit the project writes:
/// "mass_kg" -> ("mass", "kg"), "v_wall_m_s" -> ("v_wall", "m_s").
struct QuantityUnit {
  std::string quantity;
  std::string unit;
};

/// Checks that header column `column` is `expected` (e.g. "mass_kg"); a name of the same quantity
/// in another unit ("mass_g") is named as a wrong unit, anything else as the wrong column.
void expect_column(const CsvTable& t, std::size_t column, const QuantityUnit& expected) {
  const std::string want = expected.quantity + "_" + expected.unit;
  if (column >= t.header.size())
    t.fail(t.header_line, column + 1,
           "the column " + want + " is missing (header: " + t.header.front() + ", ...)");
  const std::string& name = t.header[column];
  if (name == want) return;
  if (name.rfind(expected.quantity + "_", 0) == 0)
    t.fail(t.header_line, column + 1,
           "'" + name + "' is in the wrong unit: " + expected.quantity + " must be in " + expected.unit +
               " (" + want + ")");
  t.fail(t.header_line, column + 1, "is '" + name + "' where " + want + " is expected");
}

void expect_width(const CsvTable& t, std::size_t width, const std::string& columns) {
  if (t.header.size() > width)
    t.fail(t.header_line, width + 1,
           "unexpected column '" + t.header[width] + "': the file has the columns " + columns);
}

/// The first column, time_s, must increase strictly from row to row.
std::vector<double> read_time(const CsvTable& t) {
  std::vector<double> time_s(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    time_s[i] = parse_number(t, i, 0, "time_s");
    if (i > 0 && time_s[i] <= time_s[i - 1])
      t.fail(t.row_lines[i], 1,
             "time goes backwards or stands still: " + t.rows[i][0] + " s after " + t.rows[i - 1][0] +
                 " s (line " + std::to_string(t.row_lines[i - 1]) + ")");
  }
  if (t.rows.empty()) t.fail(0, 0, "has a header but no samples");
  return time_s;
}

std::vector<double> read_column(const CsvTable& t, std::size_t column) {
  std::vector<double> values(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) values[i] = parse_number(t, i, column, t.header[column]);
  return values;
}

LoadCellRecord read_load_cell(const fs::path& file) {
  const CsvTable t = read_csv(file);
  expect_column(t, 0, {"time", "s"});
  expect_column(t, 1, {"mass", "kg"});
  expect_width(t, 2, "time_s,mass_kg");
  return {read_time(t), read_column(t, 1)};
}

WallPressureRecord read_wall_pressure(const fs::path& file, const std::vector<std::string>& rig_sensors) {
  const CsvTable t = read_csv(file);
  expect_column(t, 0, {"time", "s"});
  if (t.header.size() < 2)
    t.fail(t.header_line, 2, "names no sensor: the columns are time_s, then <sensor>_Pa");
  WallPressureRecord record;
  for (std::size_t c = 1; c < t.header.size(); ++c) {
    const std::string& name = t.header[c];
    const auto underscore = name.rfind('_');
    if (underscore == std::string::npos || underscore == 0)
      t.fail(t.header_line, c + 1, "'" + name + "' is not <sensor>_Pa");
    const std::string sensor = name.substr(0, underscore);
    const std::string unit = name.substr(underscore + 1);
    if (unit != "Pa")
      t.fail(t.header_line, c + 1,
             "'" + name + "' is in the wrong unit: wall pressures are in Pa (" + sensor + "_Pa)");
    if (std::find(rig_sensors.begin(), rig_sensors.end(), sensor) == rig_sensors.end()) {
      std::string known;
      for (const auto& s : rig_sensors) known += (known.empty() ? "" : ", ") + s;
      t.fail(t.header_line, c + 1, "sensor '" + sensor + "' is not one of the rig's (" + known + ")");
    }
    if (std::find(record.sensors.begin(), record.sensors.end(), sensor) != record.sensors.end())
      t.fail(t.header_line, c + 1, "sensor '" + sensor + "' has a second column");
    record.sensors.push_back(sensor);
  }
  record.time_s = read_time(t);
  for (std::size_t c = 1; c < t.header.size(); ++c) record.pressure_Pa.push_back(read_column(t, c));
  return record;
}

MarkerRecord read_markers(const fs::path& file) {
  const CsvTable t = read_csv(file);
  expect_column(t, 0, {"time", "s"});
  expect_column(t, 1, {"v_wall", "m_s"});
  expect_column(t, 2, {"v_center", "m_s"});
  expect_width(t, 3, "time_s,v_wall_m_s,v_center_m_s");
  return {read_time(t), read_column(t, 1), read_column(t, 2)};
}

MeasuredOutcomes read_outcomes(const fs::path& file, const std::vector<std::string>& rig_sensors) {
  const CsvTable t = read_csv(file);
  // The quantities a study's table may report, each with its unit (empty: none).
  const std::vector<QuantityUnit> known = {{"jammed", ""},
                                           {"flow_rate_sd", "kg_s"},
                                           {"flow_rate", "kg_s"},
                                           {"discharge_time_sd", "s"},
                                           {"discharge_time", "s"},
                                           {"mfi_sd", ""},
                                           {"mfi", ""},
                                           {"flow_class", ""},
                                           {"peak_pressure_sensor", ""},
                                           {"repeats", ""}};
  auto full_name = [](const QuantityUnit& q) {
    return q.unit.empty() ? q.quantity : q.quantity + "_" + q.unit;
  };
  if (t.rows.size() != 1)
    t.fail(t.rows.empty() ? 0 : t.row_lines[1], 0,
           "must hold one row of outcomes under its header, not " + std::to_string(t.rows.size()));
  MeasuredOutcomes out;
  std::vector<std::string> seen;
  const std::size_t line = t.row_lines[0];
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& name = t.header[c];
    const auto match =
        std::find_if(known.begin(), known.end(), [&](const auto& q) { return full_name(q) == name; });
    if (match == known.end()) {
      // The same quantity in another unit, or a name the format does not have.
      for (const auto& q : known)
        if (!q.unit.empty() && name.rfind(q.quantity + "_", 0) == 0)
          t.fail(t.header_line, c + 1,
                 "'" + name + "' is in the wrong unit: " + q.quantity + " must be in " + q.unit + " (" +
                     full_name(q) + ")");
      std::string names;
      for (const auto& q : known) names += (names.empty() ? "" : ", ") + full_name(q);
      t.fail(t.header_line, c + 1, "'" + name + "' is not an outcome of the format (" + names + ")");
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      t.fail(t.header_line, c + 1, "'" + name + "' has a second column");
    seen.push_back(name);
    const std::string& cell = t.rows[0][c];
    if (cell.empty()) continue;  // not reported
    if (name == "jammed") {
      if (cell == "yes" || cell == "true" || cell == "1")
        out.jammed = true;
      else if (cell == "no" || cell == "false" || cell == "0")
        out.jammed = false;
      else
        t.fail(line, c + 1, "jammed is '" + cell + "': yes or no");
    } else if (name == "flow_class") {
      if (cell != "mass" && cell != "funnel" && cell != "no-flow")
        t.fail(line, c + 1, "flow_class is '" + cell + "': mass, funnel or no-flow");
      out.flow_class = cell;
    } else if (name == "peak_pressure_sensor") {
      if (std::find(rig_sensors.begin(), rig_sensors.end(), cell) == rig_sensors.end())
        t.fail(line, c + 1, "peak_pressure_sensor '" + cell + "' is not one of the rig's sensors");
      out.peak_pressure_sensor = cell;
    } else if (name == "repeats") {
      const double n = parse_number(t, 0, c, name);
      if (n < 1 || n != std::floor(n) || n > 1e6)
        t.fail(line, c + 1, "repeats is " + cell + ": a whole number >= 1");
      out.repeats = static_cast<int>(n);
    } else {
      const double value = parse_number(t, 0, c, name);
      if (value < 0) t.fail(line, c + 1, name + " is " + cell + ": it cannot be negative");
      if ((name == "flow_rate_kg_s" || name == "discharge_time_s") && value == 0)
        t.fail(line, c + 1, name + " is 0: leave it empty for a jammed discharge");
      std::optional<double>* field = name == "flow_rate_kg_s"        ? &out.flow_rate_kg_s
                                     : name == "flow_rate_sd_kg_s"   ? &out.flow_rate_sd_kg_s
                                     : name == "discharge_time_s"    ? &out.discharge_time_s
                                     : name == "discharge_time_sd_s" ? &out.discharge_time_sd_s
                                     : name == "mfi"                 ? &out.mfi
                                                                     : &out.mfi_sd;
      *field = value;
    }
  }
  if (out.jammed.value_or(false) && (out.flow_rate_kg_s || out.discharge_time_s))
    t.fail(line, 0, "reports a jam and a flow rate or discharge time: a jammed discharge has neither");
  return out;
}

RecordingCondition read_condition(const fs::path& folder) {
  const fs::path deck = folder / "case.prm";
  const fs::path reference = folder / "condition.prm";
  const bool has_deck = fs::exists(deck);
  const bool has_reference = fs::exists(reference);
  if (has_deck && has_reference)
    throw RecordingError(folder, 0, 0,
                         "holds both case.prm and condition.prm: the condition must be one of them");
  if (!has_deck && !has_reference)
    throw RecordingError(folder, 0, 0,
                         "holds no condition: case.prm (a case deck) or condition.prm (set Case = DECK, then "
                         "overrides)");
  RecordingCondition condition;
  if (has_deck) {
    condition.file = deck;
    condition.case_file = deck;
    return condition;
  }
  condition.file = reference;
  condition.is_reference = true;
  std::ifstream in(reference);
  if (!in) throw RecordingError(reference, 0, 0, "cannot be read");
  std::string line;
  std::size_t number = 0;
  std::size_t case_line = 0;
  int depth = 0;
  std::ostringstream overrides;
  while (std::getline(in, line)) {
    ++number;
    std::string text = trim(line.substr(0, line.find('#')));
    std::istringstream words(text);
    std::string first;
    words >> first;
    if (first == "subsection") ++depth;
    if (first == "end") --depth;
    std::string second;
    if (first == "set" && (words >> second) && second == "Case") {
      if (depth != 0) throw RecordingError(reference, number, 0, "set Case belongs outside every subsection");
      if (case_line != 0)
        throw RecordingError(reference, number, 0,
                             "a second set Case (the first is on line " + std::to_string(case_line) + ")");
      const auto equals = text.find('=');
      const std::string path = equals == std::string::npos ? "" : trim(text.substr(equals + 1));
      if (path.empty()) throw RecordingError(reference, number, 0, "set Case names no deck: set Case = PATH");
      condition.case_file = fs::path(path).is_absolute() ? fs::path(path) : folder / path;
      if (!fs::exists(condition.case_file))
        throw RecordingError(reference, number, 0,
                             "the deck " + condition.case_file.string() + " does not exist");
      case_line = number;
      overrides << "# (line " << number << ": the Case entry, read by the recording)\n";
      continue;
    }
    overrides << line << '\n';
  }
  if (case_line == 0) throw RecordingError(reference, 0, 0, "names no deck: it needs set Case = PATH");
  condition.overrides_prm = overrides.str();
  return condition;
}

}  // namespace

RecordingError::RecordingError(fs::path file, std::size_t line, std::size_t column,
                               const std::string& message)
    : std::runtime_error(describe(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

bool Recording::empty() const {
  const MeasuredOutcomes& o = outcomes;
  return !load_cell && !wall_pressure && !markers && !o.jammed && !o.flow_rate_kg_s && !o.discharge_time_s &&
         !o.mfi && !o.flow_class && !o.peak_pressure_sensor;
}

Recording read_recording(const fs::path& folder, const std::vector<std::string>& rig_sensors) {
  if (!fs::is_directory(folder)) throw RecordingError(folder, 0, 0, "is not a recording folder");
  Recording recording;
  recording.folder = folder;
  recording.condition = read_condition(folder);
  if (fs::exists(folder / "load_cell.csv")) recording.load_cell = read_load_cell(folder / "load_cell.csv");
  if (fs::exists(folder / "wall_pressure.csv"))
    recording.wall_pressure = read_wall_pressure(folder / "wall_pressure.csv", rig_sensors);
  if (fs::exists(folder / "markers.csv")) recording.markers = read_markers(folder / "markers.csv");
  if (fs::exists(folder / "outcomes.csv"))
    recording.outcomes = read_outcomes(folder / "outcomes.csv", rig_sensors);
  if (recording.empty())
    throw RecordingError(
        folder, 0, 0, "holds no measurement: load_cell.csv, wall_pressure.csv, markers.csv or outcomes.csv");
  return recording;
}

}  // namespace silo::diagnosis
