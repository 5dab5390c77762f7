#include "silo/diagnosis/instrument_models.hpp"

#include "silo/dem/instruments.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace silo::diagnosis {
namespace {

[[noreturn]] void fail(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + ": " + what);
}

std::string entry(const char* name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void require_finite(const char* function, const std::string& name, double value) {
  if (!std::isfinite(value)) fail(function, name + " must be finite (got " + number(value) + ")");
}

void require_non_negative(const char* function, const std::string& name, double value) {
  if (!std::isfinite(value) || value < 0.0)
    fail(function, name + " must be finite and non-negative (got " + number(value) + ")");
}

void require_positive(const char* function, const std::string& name, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    fail(function, name + " must be finite and positive (got " + number(value) + ")");
}

/// A record: equal sizes, finite values, strictly increasing times.
void check_record(const char* function, const std::vector<double>& time_s, const char* values_name,
                  const std::vector<double>& values) {
  if (time_s.size() != values.size())
    fail(function, "time_s has " + std::to_string(time_s.size()) + " samples but " + values_name + " has " +
                       std::to_string(values.size()));
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    require_finite(function, entry("time_s", i), time_s[i]);
    require_finite(function, entry(values_name, i), values[i]);
    if (i > 0 && !(time_s[i] > time_s[i - 1]))
      fail(function, entry("time_s", i) + " = " + number(time_s[i]) + " does not exceed " +
                         entry("time_s", i - 1) + " = " + number(time_s[i - 1]));
  }
}

/// The load the stream puts on the cell, as a function of the time s the mass crossed the orifice:
/// r = m(s) + W(s) v_imp / g on the record's segments. Segment k >= 1 is [t_{k-1}, t_k), where m is
/// linear and W its slope; segment 0 is before the record, where both are zero.
class StreamLoad {
public:
  StreamLoad(const std::vector<double>& time_s, const std::vector<double>& mass_kg, double impact_factor_s)
      : time_s_(time_s), mass_kg_(mass_kg), impact_factor_s_(impact_factor_s) {}

  /// The segment holding s: the number of samples at or before s.
  std::size_t segment(double s) const {
    return static_cast<std::size_t>(std::upper_bound(time_s_.begin(), time_s_.end(), s) - time_s_.begin());
  }
  /// The end of segment k (the start of k + 1), for k < n.
  double end_s(std::size_t k) const { return time_s_[k]; }
  /// W on segment k, kg/s.
  double rate_kg_s(std::size_t k) const {
    if (k == 0) return 0.0;
    return (mass_kg_[k] - mass_kg_[k - 1]) / (time_s_[k] - time_s_[k - 1]);
  }
  /// r(s) on segment k < n, for s in [t_{k-1}, t_k): its limit from the right at the segment's
  /// start, where it is the sample itself plus the impact (a neutral model returns the record).
  double load_kg(std::size_t k, double s) const {
    if (k == 0) return 0.0;
    return mass_kg_[k - 1] + rate_kg_s(k) * (s - time_s_[k - 1]) + rate_kg_s(k) * impact_factor_s_;
  }
  /// r(s) for any s <= t_{n-1}; at the last sample the stream goes on as it was last seen.
  double load_at_kg(double s) const {
    const std::size_t n = time_s_.size(), k = segment(s);
    if (k < n) return load_kg(k, s);
    return mass_kg_[n - 1] + (n > 1 ? rate_kg_s(n - 1) : 0.0) * impact_factor_s_;
  }
  /// The load's rate of change on segment k, kg/s.
  double slope_kg_s(std::size_t k) const { return rate_kg_s(k); }

private:
  const std::vector<double>& time_s_;
  const std::vector<double>& mass_kg_;
  double impact_factor_s_;  ///< v_imp / g: the momentum flux W v_imp read as a mass
};

/// One exact step of the lag tau dy/dt = r - y over a time d in which r = r_a + b (s - s_a):
/// y(s_a + d) = r(s_a + d) - b tau + (y_a - r_a + b tau) e^{-d/tau}, written with expm1 so that a
/// short step loses no digits.
double lag_step(double y_a, double r_a, double b, double d, double tau) {
  return y_a + b * d + (y_a - r_a + b * tau) * std::expm1(-d / tau);
}

}  // namespace

std::vector<double> load_cell_reading_kg(const LoadCellModel& model, const std::vector<double>& time_s,
                                         const std::vector<double>& discharged_kg) {
  const char* function = "load_cell_reading_kg";
  require_non_negative(function, "drop_height_m", model.drop_height_m);
  require_non_negative(function, "exit_velocity_m_s", model.exit_velocity_m_s);
  require_non_negative(function, "time_constant_s", model.time_constant_s);
  require_positive(function, "gain", model.gain);
  require_positive(function, "gravity_m_s2", model.gravity_m_s2);
  check_record(function, time_s, "discharged_kg", discharged_kg);
  const std::size_t n = time_s.size();
  std::vector<double> reading(n);
  if (n == 0) return reading;

  // Free fall from the orifice plane: h = v0 t_f + g t_f^2 / 2, v_imp = v0 + g t_f.
  const double g = model.gravity_m_s2, v0 = model.exit_velocity_m_s;
  const double impact_speed_m_s = std::sqrt(v0 * v0 + 2.0 * g * model.drop_height_m);
  const double fall_time_s = (impact_speed_m_s - v0) / g;
  const StreamLoad load(time_s, discharged_kg, impact_speed_m_s / g);

  const double tau = model.time_constant_s;
  if (tau == 0.0) {
    for (std::size_t i = 0; i < n; ++i) reading[i] = model.gain * load.load_at_kg(time_s[i] - fall_time_s);
    return reading;
  }
  // The lag is integrated exactly over each piece on which r is linear: between two samples of the
  // reading, r changes slope (and jumps, with W) wherever a sample time of the record, delayed by
  // the fall, falls inside.
  double y = load.load_at_kg(time_s[0] - fall_time_s);
  reading[0] = model.gain * y;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    double s = time_s[i] - fall_time_s;
    const double s_end = time_s[i + 1] - fall_time_s;
    std::size_t k = load.segment(s);  // s < t_{n-1}: k < n
    while (s < s_end) {
      const double next_s = std::min(s_end, load.end_s(k));
      y = lag_step(y, load.load_kg(k, s), load.slope_kg_s(k), next_s - s, tau);
      if (next_s < s_end) ++k;
      s = next_s;
    }
    reading[i + 1] = model.gain * y;
  }
  return reading;
}

std::vector<double> pressure_sensor_reading_Pa(const PressureSensorModel& model,
                                               const std::vector<double>& time_s,
                                               const std::vector<double>& pressure_Pa) {
  const char* function = "pressure_sensor_reading_Pa";
  require_positive(function, "gain", model.gain);
  require_finite(function, "offset_Pa", model.offset_Pa);
  require_finite(function, "drift_Pa_per_s", model.drift_Pa_per_s);
  require_non_negative(function, "hysteresis_Pa", model.hysteresis_Pa);
  check_record(function, time_s, "pressure_Pa", pressure_Pa);
  std::vector<double> reading(time_s.size());
  const double h = model.hysteresis_Pa;
  double play = 0.0;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    // The play operator (Krasnosel'skii-Pokrovskii): the output moves only when the input pushes it
    // from either side of the band [p - h, p + h]; with h = 0 it is the input itself.
    const double p = pressure_Pa[i];
    play = i == 0 ? p : std::min(p + h, std::max(p - h, play));
    reading[i] = model.gain * play + model.offset_Pa + model.drift_Pa_per_s * (time_s[i] - time_s[0]);
  }
  return reading;
}

double mfi_sampling_sd(double v_wall_mean_m_s, double v_wall_sd_m_s, int n_wall, double v_center_mean_m_s,
                       double v_center_sd_m_s, int n_center) {
  const char* function = "mfi_sampling_sd";
  if (n_wall < 2)
    fail(function, "n_wall must be at least 2, a class with a spread (got " + std::to_string(n_wall) + ")");
  if (n_center < 2)
    fail(function,
         "n_center must be at least 2, a class with a spread (got " + std::to_string(n_center) + ")");
  require_finite(function, "v_wall_mean_m_s", v_wall_mean_m_s);
  require_positive(function, "v_center_mean_m_s", v_center_mean_m_s);
  require_non_negative(function, "v_wall_sd_m_s", v_wall_sd_m_s);
  require_non_negative(function, "v_center_sd_m_s", v_center_sd_m_s);
  // The marker layer's own standard error (dem/, MarkerLayer::Result): one formula for the
  // simulated and the recorded index.
  dem::MarkerLayer::Result layer;
  layer.v_wall_m_s = v_wall_mean_m_s;
  layer.v_center_m_s = v_center_mean_m_s;
  layer.v_wall_sd_m_s = v_wall_sd_m_s;
  layer.v_center_sd_m_s = v_center_sd_m_s;
  layer.n_wall = static_cast<std::size_t>(n_wall);
  layer.n_center = static_cast<std::size_t>(n_center);
  return layer.mfi_standard_error();
}

}  // namespace silo::diagnosis
