#include "silo/coupling/dem_output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace silo::coupling {

namespace {

std::string where(const std::filesystem::path& file, std::size_t line) {
  return file.string() + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
}

/// Splits a CSV line at commas (silo writes no quoted fields).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(
        line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return fields;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

double number_at(const nlohmann::json& summary, const std::filesystem::path& file, const std::string& key) {
  const nlohmann::json* value = &summary;
  std::istringstream path(key);
  std::string part;
  while (std::getline(path, part, '/')) {
    if (!value->is_object() || !value->contains(part))
      throw DemOutputError(file, 0, "no field '" + key + "' (a run that did not reach the discharge?)");
    value = &(*value)[part];
  }
  if (!value->is_number()) throw DemOutputError(file, 0, "field '" + key + "' is not a number");
  return value->get<double>();
}

}  // namespace

DemOutputError::DemOutputError(const std::filesystem::path& file, std::size_t line,
                               const std::string& message)
    : std::runtime_error(where(file, line) + message) {}

std::size_t NumericTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw DemOutputError(file, 0, "no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

NumericTable read_numeric_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw DemOutputError(file, 0, "cannot be read (missing?)");
  NumericTable table;
  table.file = file;
  std::string line;
  std::size_t line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trimmed(line);
    if (text.empty() || text.front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(text);
    if (!have_header) {
      std::set<std::string> seen;
      for (std::string_view f : fields) {
        const std::string name(trimmed(f));
        if (name.empty()) throw DemOutputError(file, line_number, "an empty column name in the header");
        if (!seen.insert(name).second)
          throw DemOutputError(file, line_number, "column '" + name + "' repeated");
        table.columns.push_back(name);
      }
      table.values.resize(table.columns.size());
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size())
      throw DemOutputError(
          file, line_number,
          std::to_string(fields.size()) + " fields, the header has " + std::to_string(table.columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = trimmed(fields[c]);
      double value = 0.0;
      const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
      if (error != std::errc() || end != f.data() + f.size() || !std::isfinite(value))
        throw DemOutputError(
            file, line_number,
            "column '" + table.columns[c] + "': '" + std::string(f) + "' is not a finite number");
      table.values[c].push_back(value);
    }
    table.line_of_row.push_back(line_number);
  }
  if (!have_header) throw DemOutputError(file, 0, "no header line (an empty file?)");
  return table;
}

WallLoadHistory::WallLoadHistory(std::vector<WallElement> elements, std::vector<ImpulseWindow> windows,
                                 std::vector<std::uint32_t> element,
                                 std::vector<dealii::Tensor<1, 3>> impulse_N_s)
    : elements_(std::move(elements)),
      windows_(std::move(windows)),
      element_(std::move(element)),
      impulse_(std::move(impulse_N_s)) {
  if (element_.size() != impulse_.size())
    throw std::invalid_argument("WallLoadHistory: as many element indices as impulses are needed");
  for (std::uint32_t e : element_)
    if (e >= elements_.size()) throw std::invalid_argument("WallLoadHistory: an element index out of range");
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    const ImpulseWindow& win = windows_[w];
    if (!(win.end_s > win.start_s) || win.last < win.first || win.last > element_.size() ||
        (w > 0 && (win.first != windows_[w - 1].last || win.start_s < windows_[w - 1].end_s - 1e-9)))
      throw std::invalid_argument(
          "WallLoadHistory: windows must be in time order and cover the rows in order");
  }
}

WallLoadHistory WallLoadHistory::read(const std::filesystem::path& dem_directory) {
  const NumericTable el = read_numeric_csv(dem_directory / "wall_elements.csv");
  std::vector<WallElement> elements(el.rows());
  {
    const auto& index = el["element_1"];
    const auto& wall = el["wall_1"];
    const auto& cx = el["centroid_x_m"];
    const auto& cy = el["centroid_y_m"];
    const auto& cz = el["centroid_z_m"];
    const auto& nx = el["normal_x_1"];
    const auto& ny = el["normal_y_1"];
    const auto& nz = el["normal_z_1"];
    const auto& area = el["area_m2"];
    const auto& region = el["region_1"];
    for (std::size_t r = 0; r < el.rows(); ++r) {
      if (index[r] != static_cast<double>(r))
        throw DemOutputError(el.file, el.line_of_row[r],
                             "column 'element_1': elements must be numbered 0, 1, 2, ... in order");
      WallElement& e = elements[r];
      e.centroid_m = dealii::Point<3>(cx[r], cy[r], cz[r]);
      e.normal = dealii::Tensor<1, 3>({nx[r], ny[r], nz[r]});
      e.area_m2 = area[r];
      e.wall = static_cast<int>(wall[r]);
      e.region = static_cast<int>(region[r]);
      if (std::abs(e.normal.norm() - 1.0) > 1e-6)
        throw DemOutputError(el.file, el.line_of_row[r], "the normal is not a unit vector");
      if (e.region < -1 || e.region > 1)
        throw DemOutputError(el.file, el.line_of_row[r], "column 'region_1': -1, 0 or 1 expected");
    }
  }

  const NumericTable loads = read_numeric_csv(dem_directory / "wall_loads.csv");
  const auto& start = loads["window_start_s"];
  const auto& end = loads["window_end_s"];
  const auto& element = loads["element_1"];
  const auto& ix = loads["impulse_x_N_s"];
  const auto& iy = loads["impulse_y_N_s"];
  const auto& iz = loads["impulse_z_N_s"];
  std::vector<ImpulseWindow> windows;
  std::vector<std::uint32_t> row_element(loads.rows());
  std::vector<dealii::Tensor<1, 3>> row_impulse(loads.rows());
  for (std::size_t r = 0; r < loads.rows(); ++r) {
    const std::size_t line = loads.line_of_row[r];
    if (element[r] < 0.0 || element[r] >= static_cast<double>(elements.size()) ||
        element[r] != std::floor(element[r]))
      throw DemOutputError(
          loads.file, line,
          "column 'element_1': no element " + std::to_string(element[r]) + " in wall_elements.csv");
    row_element[r] = static_cast<std::uint32_t>(element[r]);
    row_impulse[r] = dealii::Tensor<1, 3>({ix[r], iy[r], iz[r]});
    if (windows.empty() || start[r] != windows.back().start_s || end[r] != windows.back().end_s) {
      if (!(end[r] > start[r]))
        throw DemOutputError(loads.file, line, "a window that does not end after it starts");
      if (!windows.empty() && start[r] < windows.back().end_s - 1e-9)
        throw DemOutputError(loads.file, line, "windows out of time order or overlapping");
      if (!windows.empty()) windows.back().last = r;
      windows.push_back({start[r], end[r], r, r});
    }
  }
  if (!windows.empty()) windows.back().last = loads.rows();
  return WallLoadHistory(std::move(elements), std::move(windows), std::move(row_element),
                         std::move(row_impulse));
}

std::pair<std::size_t, std::size_t> WallLoadHistory::windows_within(double t0_s, double t1_s) const {
  constexpr double slack_s = 5e-7;
  std::size_t first = windows_.size(), last = 0;
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    if (windows_[w].start_s >= t0_s - slack_s && windows_[w].end_s <= t1_s + slack_s) {
      first = std::min(first, w);
      last = w + 1;
    }
  }
  if (first >= last) return {0, 0};
  return {first, last};
}

std::pair<std::size_t, std::size_t> WallLoadHistory::windows_centred_in(double t0_s, double t1_s) const {
  std::size_t first = windows_.size(), last = 0;
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    const double mid = 0.5 * (windows_[w].start_s + windows_[w].end_s);
    if (mid >= t0_s && mid <= t1_s) {
      first = std::min(first, w);
      last = w + 1;
    }
  }
  if (first >= last) return {0, 0};
  return {first, last};
}

std::vector<dealii::Tensor<1, 3>> WallLoadHistory::summed_impulse_N_s(std::size_t first,
                                                                      std::size_t last) const {
  std::vector<dealii::Tensor<1, 3>> sum(elements_.size());
  for (std::size_t w = first; w < last && w < windows_.size(); ++w)
    for (std::size_t r = windows_[w].first; r < windows_[w].last; ++r) sum[element_[r]] += impulse_[r];
  return sum;
}

DemRunRecord read_dem_run(const std::filesystem::path& dem_directory) {
  const std::filesystem::path file = dem_directory / "summary.json";
  std::ifstream in(file);
  if (!in) throw DemOutputError(file, 0, "cannot be read (missing? the DEM run did not finish)");
  DemRunRecord r;
  r.directory = dem_directory;
  try {
    in >> r.summary;
  } catch (const nlohmann::json::exception& e) {
    throw DemOutputError(file, 0, std::string("not valid JSON: ") + e.what());
  }
  r.settle_end_s = number_at(r.summary, file, "settle_end_s");
  r.open_time_s = number_at(r.summary, file, "open_time_s");
  r.end_time_s = number_at(r.summary, file, "end_time_s");
  r.bed_mass_kg = number_at(r.summary, file, "rest/bed_mass_kg");
  r.bed_weight_N = number_at(r.summary, file, "rest/bed_weight_N");
  r.bulk_density_kg_m3 = number_at(r.summary, file, "rest/bulk_density_kg_m3");
  r.bed_surface_z_m = number_at(r.summary, file, "rest/bed_surface_z_m");
  const auto flow = r.summary.find("flow_rate_kg_s");
  if (flow != r.summary.end() && flow->is_number()) r.flow_rate_kg_s = flow->get<double>();
  const auto jammed = r.summary.find("jammed");
  if (jammed != r.summary.end() && jammed->is_boolean()) r.jammed = jammed->get<bool>();
  r.mfi = std::numeric_limits<double>::quiet_NaN();
  const auto mfi = r.summary.find("mfi");
  if (mfi != r.summary.end() && mfi->is_number()) r.mfi = mfi->get<double>();
  if (!(r.open_time_s >= r.settle_end_s && r.end_time_s >= r.open_time_s))
    throw DemOutputError(file, 0, "settle_end_s <= open_time_s <= end_time_s does not hold");
  return r;
}

std::pair<double, double> discharge_window_s(const NumericTable& load_cell, double low, double high) {
  const auto& t = load_cell["time_s"];
  const auto& m = load_cell["discharged_kg"];
  if (t.empty()) throw DemOutputError(load_cell.file, 0, "no rows");
  const double total = *std::max_element(m.begin(), m.end());
  if (!(total > 0.0)) throw DemOutputError(load_cell.file, 0, "nothing was discharged");
  double t_low = -1.0, t_high = -1.0;
  for (std::size_t r = 0; r < t.size(); ++r) {
    if (t_low < 0.0 && m[r] >= low * total) t_low = t[r];
    if (t_high < 0.0 && m[r] >= high * total) t_high = t[r];
  }
  if (!(t_high > t_low))
    throw DemOutputError(load_cell.file, 0, "the discharged mass does not rise through the steady window");
  return {t_low, t_high};
}

}  // namespace silo::coupling
