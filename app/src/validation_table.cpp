#include "silo/app/validation_table.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace silo::app {

const std::vector<std::string>& wall_sensor_names() {
  static const std::vector<std::string> names = {"A", "B", "C", "D", "E"};
  return names;
}

double sample_mean(const std::vector<double>& v) {
  return v.empty() ? SeedOutcome::nan
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return SeedOutcome::nan;
  const double m = sample_mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string flow_class_of(bool jammed, double mfi) {
  if (jammed) return "no-flow";
  if (!std::isfinite(mfi)) return "";
  return mfi > 0.3 ? "mass" : "funnel";
}

double marker_mfi(double v_wall_m_s, double v_center_m_s, double markers_wall, double markers_center) {
  if (!(markers_wall > 0.0) || !(markers_center > 0.0) || !(v_center_m_s > 0.0) || !std::isfinite(v_wall_m_s))
    return SeedOutcome::nan;
  return v_wall_m_s / v_center_m_s;
}

ConditionOutcome combine_seeds(const std::vector<SeedOutcome>& seeds, double study_charge_kg,
                               const MeasuredOutcome* m) {
  ConditionOutcome out;
  std::vector<double> rate, time, mfi, charge;
  std::map<std::string, unsigned int> votes;
  std::array<std::vector<double>, 5> pressure;
  unsigned int spilled = 0;  // finished seeds whose pour went over the brim
  for (const SeedOutcome& s : seeds) {
    ++out.runs;
    if (!s.finished) continue;
    ++out.finished;
    charge.push_back(s.charge_kg);
    if (s.brim_full) ++spilled;
    if (s.jammed) {
      ++out.jams;
      continue;
    }
    if (s.time_limited()) ++out.time_limited;
    if (std::isfinite(s.flow_rate_kg_s) && s.flow_rate_kg_s > 0.0) rate.push_back(s.flow_rate_kg_s);
    if (!s.time_limited()) time.push_back(s.discharge_time_s);
    if (std::isfinite(s.mfi)) mfi.push_back(s.mfi);
    if (!s.peak_sensor.empty()) ++votes[s.peak_sensor];
    for (std::size_t k = 0; k < pressure.size(); ++k)
      if (std::isfinite(s.sensor_mean_Pa[k])) pressure[k].push_back(s.sensor_mean_Pa[k]);
  }
  out.charge_kg = sample_mean(charge);
  // The procedure's jam (cases/validation/README.md, step 3): at least half the seeds.
  out.jammed = out.jams > 0 && 2 * out.jams >= out.finished;
  out.study_charge =
      std::isfinite(out.charge_kg) && std::abs(out.charge_kg - study_charge_kg) <= 0.05 * study_charge_kg;
  out.discharge_time_scaled = out.finished > 0 && !out.study_charge;
  // A lighter bed that fills the silo (the deck's charge did not fit) has the rig's fill height,
  // where the marker layer and the sensors sit as the rig's do; one that does not fill it is a
  // reduced charge, whose MFI and pressures are not the full silo's.
  out.brim_full = !out.study_charge && out.finished > 0 && spilled == out.finished;
  const bool rig_fill = out.study_charge || out.brim_full;
  out.mfi_seeds = static_cast<unsigned int>(mfi.size());
  out.flow_class = out.finished == 0 ? "" : flow_class_of(out.jammed, sample_mean(mfi));
  for (const auto& [sensor, n] : votes)
    out.peak_votes += (out.peak_votes.empty() ? "" : " ") + sensor + ":" + std::to_string(n);
  if (!out.jammed) {
    out.flow_rate = sample_mean(rate);
    out.flow_rate_sd = sample_sd(rate);
    if (out.study_charge) {
      if (out.time_limited == 0) {
        out.discharge_time = sample_mean(time);
        out.discharge_time_sd = sample_sd(time);
      }
    } else if (out.flow_rate > 0.0) {
      // The study's charge at the mean rate, so that its error is the rate's; sd to first order.
      out.discharge_time = study_charge_kg / out.flow_rate;
      out.discharge_time_sd = out.discharge_time * out.flow_rate_sd / out.flow_rate;
    }
    out.mfi = sample_mean(mfi);
    out.mfi_sd = sample_sd(mfi);
    double highest = -1.0;
    for (std::size_t k = 0; k < pressure.size(); ++k) {
      const double p = sample_mean(pressure[k]);
      if (std::isfinite(p) && p > highest) highest = p, out.peak_sensor = wall_sensor_names()[k];
    }
  }

  if (!m) return out;
  const auto rel = [](double sim, double meas) {
    return std::isfinite(sim) && std::isfinite(meas) && meas != 0.0 ? (sim - meas) / meas : SeedOutcome::nan;
  };
  out.flow_rate_error = rel(out.flow_rate, m->flow_rate_kg_s);
  out.discharge_time_error = rel(out.discharge_time, m->discharge_time_s);
  if (out.finished == 0) {
    out.check_flow = out.check_jam = out.check_mfi = out.check_peak = "n/a (no finished run)";
    return out;
  }
  const std::string share = std::to_string(out.jams) + "/" + std::to_string(out.finished) + " seeds jammed";
  if (out.jammed != m->jammed)
    out.check_jam = "fail (" + share + ")";
  else
    out.check_jam = out.jams > 0 && !out.jammed ? "pass (" + share + ")" : "pass";
  if (m->jammed || out.jammed)
    out.check_flow = "n/a (jam)";
  else if (out.study_charge && out.time_limited > 0)
    out.check_flow = "fail (" + std::to_string(out.time_limited) + " seeds still flowing at the time limit)";
  else
    out.check_flow =
        std::abs(out.flow_rate_error) <= 0.10 && std::abs(out.discharge_time_error) <= 0.10 ? "pass" : "fail";
  const std::string reduced = "n/a (reduced charge)";
  if (m->jammed || out.jammed)
    out.check_mfi = "n/a";
  else if (!rig_fill)
    out.check_mfi = reduced;
  else if (!std::isfinite(out.mfi))
    out.check_mfi = "n/a (no MFI measured)";
  else {
    // On the right side of 0.3 (the flow class, as the study reads its own boundary row), and
    // within two measured standard deviations where possible.
    const bool side = out.flow_class == m->flow_class;
    const bool near =
        std::isfinite(m->mfi) && std::isfinite(m->mfi_sd) && std::abs(out.mfi - m->mfi) <= 2.0 * m->mfi_sd;
    out.check_mfi = side ? (near ? "pass" : "pass (side of 0.3 only)") : "fail";
  }
  if (m->peak_pressure_sensor.empty() || m->jammed || out.jammed)
    out.check_peak = "n/a";
  else if (!rig_fill)
    out.check_peak = reduced;
  else if (out.peak_sensor.empty())
    out.check_peak = "n/a (no sensor reading)";
  else
    out.check_peak = out.peak_sensor == m->peak_pressure_sensor ? "pass" : "fail";
  return out;
}

const char* const predictions_header =
    "moisture_pct,orifice_mm,jammed,flow_rate_kg_s,flow_rate_sd,discharge_time_s,mfi,mfi_sd,flow_class,"
    "peak_pressure_sensor";

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(std::numeric_limits<double>::max_digits10);
  s << v;
  return s.str();
}

std::string condition_name(int moisture_pct, int orifice_mm) {
  return "soy" + std::to_string(moisture_pct) + "_d" + std::to_string(orifice_mm);
}

namespace {

/// The rows of a predictions table by condition; false when the text is not one (another header, a
/// row whose condition cannot be read, a condition twice).
bool parse_predictions(const std::string& text, std::map<std::pair<int, int>, std::string>& rows) {
  std::istringstream in(text);
  bool header = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!header) {
      if (line != predictions_header) return false;
      header = true;
      continue;
    }
    std::istringstream fields(line);
    std::string moisture, orifice;
    if (!std::getline(fields, moisture, ',') || !std::getline(fields, orifice, ',')) return false;
    try {
      std::size_t used_m = 0, used_o = 0;
      const std::pair<int, int> key{std::stoi(moisture, &used_m), std::stoi(orifice, &used_o)};
      if (used_m != moisture.size() || used_o != orifice.size()) return false;
      if (!rows.insert({key, line}).second) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return header;
}

}  // namespace

std::string prediction_row(int moisture_pct, int orifice_mm, const ConditionOutcome& x) {
  std::ostringstream row;
  row << moisture_pct << "," << orifice_mm << "," << (x.finished ? (x.jammed ? "yes" : "no") : "") << ","
      << csv_number(x.flow_rate) << "," << csv_number(x.flow_rate_sd) << "," << csv_number(x.discharge_time)
      << "," << csv_number(x.mfi) << "," << csv_number(x.mfi_sd) << "," << x.flow_class << ","
      << x.peak_sensor;
  return row.str();
}

PredictionsMerge merge_predictions(const std::string& earlier,
                                   const std::map<std::pair<int, int>, std::string>& rows, bool replace) {
  PredictionsMerge out;
  std::map<std::pair<int, int>, std::string> table, before;
  if (!earlier.empty() && !parse_predictions(earlier, before)) {
    out.earlier_readable = false;
    if (!replace) return out;
    before.clear();
  }
  table = before;
  for (const auto& [condition, row] : rows) {
    const auto at = table.find(condition);
    if (row.empty()) {  // a failed condition: no prediction
      if (replace && at != table.end()) table.erase(at);
      continue;
    }
    if (at == table.end())
      table.emplace(condition, row);
    else if (at->second != row) {
      if (replace)
        at->second = row;
      else
        out.changed.push_back(condition_name(condition.first, condition.second));
    }
  }
  out.file_changes = earlier.empty() || !out.earlier_readable || table != before;
  out.file_text = std::string(predictions_header) + "\n";
  for (const auto& [condition, row] : table) out.file_text += row + "\n";
  return out;
}

}  // namespace silo::app
