#include "silo/diagnosis/mismatch.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

namespace silo::diagnosis {

namespace {

/// The share of the final reading whose first crossing times the onset of the flow: enough above the
/// load cell's noise (5 % of the reduced case's 0.46 kg is 23 g against 1 g a sample).
constexpr double onset_share = 0.05;

/// The running maximum of a load cell's profile: a discharge's mass only grows, so its stages are
/// read off the envelope, not off the noisy samples.
std::vector<double> envelope(const std::vector<double>& mass_kg) {
  std::vector<double> e(mass_kg.size());
  double high = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mass_kg.size(); ++i) e[i] = high = std::max(high, mass_kg[i]);
  return e;
}

/// First time the envelope reaches `target`, linear between samples; absent if it never does.
std::optional<double> time_at(const std::vector<double>& time_s, const std::vector<double>& env,
                              double target) {
  for (std::size_t i = 0; i < env.size(); ++i) {
    if (env[i] < target) continue;
    if (i == 0 || env[i] == env[i - 1]) return time_s[i];
    return time_s[i - 1] + (target - env[i - 1]) / (env[i] - env[i - 1]) * (time_s[i] - time_s[i - 1]);
  }
  return std::nullopt;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

/// A feature of one discharge with the sd of its own measurement noise (0 for a simulation).
struct Feature {
  double value = 0.0;
  double noise_sd = 0.0;
  bool reported_sd = false;  ///< noise_sd is the repeats' reported sd, not the instrument's noise
};

using Features = std::map<std::pair<std::string, std::string>, Feature>;  // (channel, window)

std::string window_words(const std::string& window) {
  if (window == "start-up") return "at start-up";
  if (window == "steady") return "during steady discharge";
  if (window == "barrel-empty") return "as the last beans leave the barrel";
  if (window == "end") return "at the end of the discharge";
  return "over the discharge";
}

std::string number(double x, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

/// The features of one discharge over its own windows (`fallback`: the windows to use when it
/// has no mass profile of its own, e.g. a recording of sensors alone).
Features features_of(const Observation& o, const std::optional<double>& hopper_fraction,
                     const std::vector<DischargeWindow>& fallback) {
  Features f;
  auto windows = discharge_windows(o, hopper_fraction);
  const bool own_windows = !windows.empty();
  if (!own_windows) windows = fallback;
  const double mass_noise = o.mass_kg.size() >= 3 ? sample_noise_sd(o.mass_kg) : 0.0;
  // Each sensor's sample noise from its whole series (a window may hold too few samples to tell).
  std::vector<double> sensor_noise(o.sensors.size(), 0.0);
  for (std::size_t k = 0; k < o.sensors.size(); ++k) sensor_noise[k] = sample_noise_sd(o.pressure_Pa[k]);
  for (const auto& w : windows) {
    if (own_windows && w.name != "whole") {
      if (const auto rate = flow_rate_over(o, w.begin_s, w.end_s)) {
        // The slope's standard error under white sample noise: sigma / sqrt(sum (t - t_mean)^2).
        double t_sum = 0.0, n = 0.0;
        for (double t : o.time_s)
          if (t >= w.begin_s && t <= w.end_s) t_sum += t, n += 1.0;
        const double t_mean = t_sum / n;
        double sxx = 0.0;
        for (double t : o.time_s)
          if (t >= w.begin_s && t <= w.end_s) sxx += (t - t_mean) * (t - t_mean);
        f[{"flow_rate", w.name}] = {*rate, sxx > 0.0 ? mass_noise / std::sqrt(sxx) : 0.0};
      }
    }
    for (std::size_t k = 0; k < o.sensors.size(); ++k) {
      std::vector<double> in_window;
      for (std::size_t i = 0; i < o.pressure_time_s.size(); ++i)
        if (o.pressure_time_s[i] >= w.begin_s && o.pressure_time_s[i] <= w.end_s)
          in_window.push_back(o.pressure_Pa[k][i]);
      if (in_window.empty()) continue;
      const double noise = sensor_noise[k] / std::sqrt(double(in_window.size()));
      f[{"wall_pressure_" + o.sensors[k], w.name}] = {mean(in_window), noise};
    }
  }
  const int repeats = std::max(1, o.repeats);
  const std::vector<double> env = own_windows ? envelope(o.mass_kg) : std::vector<double>{};
  if (!f.count({"flow_rate", "steady"}) && o.flow_rate_kg_s)
    f[{"flow_rate", "steady"}] = {*o.flow_rate_kg_s, o.flow_rate_sd_kg_s.value_or(0.0),
                                  bool(o.flow_rate_sd_kg_s)};
  if (o.discharge_time_s) {
    f[{"discharge_time", "whole"}] = {*o.discharge_time_s, o.discharge_time_sd_s.value_or(0.0),
                                      bool(o.discharge_time_sd_s)};
  } else if (own_windows) {
    if (const auto t = time_at(o.time_s, env, 0.99 * env.back())) {
      const auto rate = f.count({"flow_rate", "steady"}) ? f[{"flow_rate", "steady"}].value : 0.0;
      f[{"discharge_time", "whole"}] = {*t, rate > 0.0 ? mass_noise / rate : 0.0};
    }
  }
  // The onset: when the reading first shows onset_share of its final mass, since the gate opened.
  // The start of the profile holds what its slopes do not: a dead time (the stream's fall onto the
  // box) against a lag (the cell's response, which starts at once), and the beans held back a few
  // milliseconds at the opening (capillary bridges: bench/rival-signatures). Its noise: the
  // reading's over the start-up rate.
  if (own_windows) {
    const auto t = time_at(o.time_s, env, onset_share * env.back());
    const auto rate = f.find({"flow_rate", "start-up"});
    if (t && rate != f.end())
      f[{"onset", "start-up"}] = {*t, rate->second.value > 0.0 ? mass_noise / rate->second.value : 0.0};
  }
  if (o.mfi) f[{"mfi", "whole"}] = {*o.mfi, o.mfi_sd.value_or(0.0), bool(o.mfi_sd)};
  // A reported sd is the repeats' scatter: the recording's mean carries sd^2 / R of it.
  for (auto& [key, feature] : f)
    if (feature.reported_sd) feature.noise_sd /= std::sqrt(double(repeats));
  return f;
}

/// Fisher's exact test, one-sided: P(X >= a) (upper) or P(X <= a) for the rig's jammed count X
/// among its R repeats, given the margins (K jammed among N discharges of rig and simulation).
double fisher_one_sided(int a, int rig_n, int sim_jammed, int sim_n, bool upper) {
  const int n_total = rig_n + sim_n, k_total = a + sim_jammed;
  auto log_choose = [](int n, int k) {
    return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  };
  double p = 0.0;
  for (int x = std::max(0, k_total - sim_n); x <= std::min(rig_n, k_total); ++x) {
    if (upper ? x < a : x > a) continue;
    p += std::exp(log_choose(k_total, x) + log_choose(n_total - k_total, rig_n - x) -
                  log_choose(n_total, rig_n));
  }
  return std::min(1.0, p);
}

}  // namespace

double sample_noise_sd(const std::vector<double>& values) {
  if (values.size() < 3) return 0.0;
  std::vector<double> d2(values.size() - 2);
  for (std::size_t i = 0; i + 2 < values.size(); ++i) d2[i] = values[i + 2] - 2.0 * values[i + 1] + values[i];
  auto median = [](std::vector<double> v) {
    const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));
  };
  const double centre = median(d2);
  for (double& x : d2) x = std::abs(x - centre);
  return 1.4826 * median(d2) / std::sqrt(6.0);
}

namespace {

/// The regularised incomplete beta function I_x(a, b) by its continued fraction (Numerical
/// Recipes' betacf form, evaluated with Lentz's method), on the side where it converges fast.
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
  constexpr double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  d = 1.0 / (std::abs(d) < tiny ? tiny : d);
  double f = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    for (int half = 0; half < 2; ++half) {
      const double numerator = half == 0 ? m * (b - m) * x / ((a + m2 - 1.0) * (a + m2))
                                         : -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
      d = 1.0 + numerator * d;
      d = 1.0 / (std::abs(d) < tiny ? tiny : d);
      c = 1.0 + numerator / c;
      if (std::abs(c) < tiny) c = tiny;
      f *= c * d;
      if (half == 1 && std::abs(c * d - 1.0) < 1e-15) return std::exp(log_front) * f / a;
    }
  }
  return std::exp(log_front) * f / a;
}

}  // namespace

double student_t_upper(double t, double dof) {
  // P(T > t) = I_{nu / (nu + t^2)}(nu / 2, 1/2) / 2 for t >= 0, and 1 minus that for t < 0.
  const double tail = 0.5 * incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? tail : 1.0 - tail;
}

double normal_quantile_upper(double p) {
  if (!(p > 0.0 && p < 1.0))
    return p <= 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  // Bisection on P(Z > z) = erfc(z / sqrt 2) / 2, monotone in z; 200 halvings reach round-off.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<DischargeWindow> discharge_windows(const Observation& o,
                                               const std::optional<double>& hopper_mass_fraction) {
  std::vector<DischargeWindow> windows;
  if (o.mass_kg.size() < 3) return windows;
  const auto env = envelope(o.mass_kg);
  const double charge = env.back();
  if (!(charge > 0.0)) return windows;
  auto add = [&](const std::string& name, std::optional<double> begin, std::optional<double> end) {
    if (begin && end && *end > *begin) windows.push_back({name, *begin, *end});
  };
  auto at = [&](double fraction) { return time_at(o.time_s, env, fraction * charge); };
  add("start-up", 0.0, at(0.10));
  add("steady", at(0.20), at(0.80));
  if (hopper_mass_fraction) {
    const double barrel_empty = 1.0 - *hopper_mass_fraction;
    if (barrel_empty - 0.05 > 0.10 && barrel_empty + 0.05 < 0.95)
      add("barrel-empty", at(barrel_empty - 0.05), at(barrel_empty + 0.05));
  }
  add("end", at(0.95), at(0.995));
  return windows;
}

std::optional<double> flow_rate_over(const Observation& o, double begin_s, double end_s) {
  double n = 0.0, st = 0.0, sm = 0.0;
  for (std::size_t i = 0; i < o.time_s.size(); ++i)
    if (o.time_s[i] >= begin_s && o.time_s[i] <= end_s) n += 1.0, st += o.time_s[i], sm += o.mass_kg[i];
  if (n < 3.0) return std::nullopt;
  const double t_mean = st / n, m_mean = sm / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < o.time_s.size(); ++i)
    if (o.time_s[i] >= begin_s && o.time_s[i] <= end_s) {
      sxy += (o.time_s[i] - t_mean) * (o.mass_kg[i] - m_mean);
      sxx += (o.time_s[i] - t_mean) * (o.time_s[i] - t_mean);
    }
  if (sxx <= 0.0) return std::nullopt;
  return sxy / sxx;
}

namespace {

/// A count of discharges, the rig's R repeats (all or none) against n seeds (the jam, the no-flow):
/// the two shares; for the fit, a scale of their difference, their binomial sd with Laplace's rule
/// of succession (no share is known to be exactly 0 or 1 from a few discharges); Fisher's one-sided
/// p of the rig's count as z (p >= 1/2 is no evidence either way: z = 0 there, not negative),
/// significant when the majorities differ and p <= jam_p_value. Returns p, for the words.
double weigh_counts(Mismatch& m, bool rig_verdict, int repeats, int sim_count, int sim_n,
                    const LocateOptions& options) {
  const int rig_count = rig_verdict ? repeats : 0;
  m.window = "whole";
  m.measured = rig_verdict ? 1.0 : 0.0;
  m.simulated = double(sim_count) / double(sim_n);
  const double share = double(rig_count + sim_count + 1) / double(repeats + sim_n + 2);
  m.noise_sd = std::sqrt(share * (1.0 - share) * (1.0 / repeats + 1.0 / sim_n));
  const double p = fisher_one_sided(rig_count, repeats, sim_count, sim_n, rig_verdict);
  m.z = (rig_verdict ? 1.0 : -1.0) * std::clamp(normal_quantile_upper(p), 0.0, 40.0);
  m.significant = rig_verdict != (2 * sim_count >= sim_n) && p <= options.jam_p_value;
  return p;
}

/// Where the rig and the seeds jammed (mismatch.hpp, no_flow): the rig's discharges that did not
/// flow at all when opened against the seeds', Fisher's exact test as for the jam. None where no seed
/// says how much of its charge it discharged.
std::optional<Mismatch> no_flow(double rig_share, int repeats, const std::vector<Observation>& simulated,
                                const LocateOptions& options) {
  int sim_n = 0, sim_no_flow = 0;
  double discharged = 0.0;  // the seeds' mean share before their jam, for the words
  for (const auto& s : simulated)
    if (s.discharged_fraction) {
      ++sim_n;
      discharged += *s.discharged_fraction;
      if (s.jammed.value_or(false) && *s.discharged_fraction <= options.no_flow_share) ++sim_no_flow;
    }
  if (sim_n == 0) return std::nullopt;
  const bool rig_verdict = rig_share <= options.no_flow_share;
  const int rig_no_flow = rig_verdict ? repeats : 0;
  const bool sim_verdict = 2 * sim_no_flow >= sim_n;
  Mismatch m;
  m.channel = "no_flow";
  const double p = weigh_counts(m, rig_verdict, repeats, sim_no_flow, sim_n, options);
  std::ostringstream words;
  words << (rig_verdict ? "the rig did not flow when opened" : "the rig flowed before it jammed") << " ("
        << rig_no_flow << " of " << repeats << " repeats without flow), the simulation "
        << (sim_verdict ? "did not flow either" : "flowed before it jammed") << " (" << sim_no_flow << " of "
        << sim_n << " seeds without flow, " << number(100.0 * discharged / sim_n, 2)
        << " % of the charge out before the jam on average; one-sided Fisher p = " << number(p, 2) << ")";
  m.description = words.str();
  return m;
}

}  // namespace

double relative_difference(double measured, double simulated) {
  if (simulated != 0.0) return (measured - simulated) / std::abs(simulated);
  return measured != 0.0 ? std::copysign(std::numeric_limits<double>::infinity(), measured) : 0.0;
}

std::vector<Mismatch> locate_mismatches(const Observation& measured,
                                        const std::vector<Observation>& simulated,
                                        const LocateOptions& options) {
  std::vector<Mismatch> out;
  if (simulated.empty()) return out;
  const int repeats = std::max(1, measured.repeats);

  // The jam first: where the rig and the simulation disagree, nothing else is comparable.
  int sim_jammed = 0;
  for (const auto& s : simulated) sim_jammed += s.jammed.value_or(false) ? 1 : 0;
  const int sim_n = int(simulated.size());
  const bool sim_verdict = 2 * sim_jammed >= sim_n;
  // The rig's jam as recorded, or else read off its load cell: a profile with a steady window flowed.
  std::optional<bool> rig_jammed_recorded = measured.jammed;
  if (!rig_jammed_recorded) {
    const auto windows = discharge_windows(measured, options.hopper_mass_fraction);
    if (std::any_of(windows.begin(), windows.end(), [](const auto& w) { return w.name == "steady"; }))
      rig_jammed_recorded = false;
  }
  if (rig_jammed_recorded) {
    const bool rig_verdict = *rig_jammed_recorded;
    const int rig_jammed = rig_verdict ? repeats : 0;
    Mismatch m;
    m.channel = "jam";
    const double p = weigh_counts(m, rig_verdict, repeats, sim_jammed, sim_n, options);
    std::ostringstream words;
    words << (rig_verdict ? "the rig jammed" : "the rig flowed") << " (" << rig_jammed << " of " << repeats
          << " repeats), the simulation " << (sim_verdict ? "jammed" : "flowed") << " (" << sim_jammed
          << " of " << sim_n << " seeds jammed; one-sided Fisher p = " << number(p, 2) << ")";
    m.description = words.str();
    out.push_back(m);
    if (rig_verdict && sim_verdict && measured.discharged_fraction)
      if (const auto opening = no_flow(*measured.discharged_fraction, repeats, simulated, options))
        out.push_back(*opening);
    if (rig_verdict != sim_verdict || rig_verdict) return out;
  } else if (sim_verdict) {
    return out;  // the simulation jammed and the recording does not say: no rate to compare
  }

  // The seeds that flowed, their windows and features.
  std::vector<Observation> flowed;
  for (const auto& s : simulated)
    if (!s.jammed.value_or(false)) flowed.push_back(s);
  std::vector<Features> sim_features;
  std::vector<std::vector<DischargeWindow>> sim_windows;
  for (const auto& s : flowed) {
    sim_windows.push_back(discharge_windows(s, options.hopper_mass_fraction));
    sim_features.push_back(features_of(s, options.hopper_mass_fraction, {}));
  }
  // A recording without a load cell is read over the simulation's mean windows.
  std::vector<DischargeWindow> mean_windows;
  if (!sim_windows.empty())
    for (const auto& w : sim_windows.front()) {
      double b = 0.0, e = 0.0;
      int n = 0;
      for (const auto& ws : sim_windows)
        for (const auto& x : ws)
          if (x.name == w.name) b += x.begin_s, e += x.end_s, ++n;
      mean_windows.push_back({w.name, b / n, e / n});
    }
  const Features rig = features_of(measured, options.hopper_mass_fraction, mean_windows);
  // The other groups' features, for the pooled scatter (LocateOptions::scatter_groups).
  std::vector<std::vector<Features>> group_features;
  for (const auto& group : options.scatter_groups) {
    std::vector<Features> g;
    for (const auto& s : group)
      if (!s.jammed.value_or(false)) g.push_back(features_of(s, options.hopper_mass_fraction, {}));
    group_features.push_back(std::move(g));
  }

  for (const auto& [key, feature] : rig) {
    std::vector<double> values;
    for (const auto& f : sim_features)
      if (const auto it = f.find(key); it != f.end()) values.push_back(it->second.value);
    if (values.empty()) continue;
    const double n = double(values.size());
    const double sim_mean = mean(values);
    // The seeds' sd: pooled over the runs and the other groups, with its degrees of freedom.
    double sum_sq = 0.0, seed_dof = n - 1.0;
    for (const double v : values) sum_sq += (v - sim_mean) * (v - sim_mean);
    for (const auto& g : group_features) {
      std::vector<double> gv;
      for (const auto& f : g)
        if (const auto it = f.find(key); it != f.end()) gv.push_back(it->second.value);
      if (gv.size() < 2) continue;
      const double gm = mean(gv);
      for (const double v : gv) sum_sq += (v - gm) * (v - gm);
      seed_dof += double(gv.size()) - 1.0;
    }
    const double sim_sd = seed_dof > 0.0 ? std::sqrt(sum_sq / seed_dof) : 0.0;
    // The seeds' scatter stands for one discharge's; the rig's own reported scatter replaces it
    // for the rig's side when it has one (Feature::reported_sd, already divided by sqrt R).
    double variance = sim_sd * sim_sd / n + feature.noise_sd * feature.noise_sd;
    if (!feature.reported_sd) variance += sim_sd * sim_sd / double(repeats);
    const double scale = std::max(std::abs(feature.value), std::abs(sim_mean));
    const double noise = std::max(std::sqrt(variance), 1e-9 * scale);
    // The seeds' share of the variance, estimated from n runs: the statistic is Student's t.
    const double seeds_share = variance - feature.noise_sd * feature.noise_sd;
    Mismatch m;
    m.channel = key.first;
    m.window = key.second;
    m.measured = feature.value;
    m.simulated = sim_mean;
    m.simulated_sd = sim_sd;
    const double t = noise > 0.0 ? (feature.value - sim_mean) / noise : 0.0;
    m.z = t;
    m.t = t;
    m.noise_sd = noise;
    if (seeds_share > 0.0 && seed_dof >= 1.0) {
      const double dof = variance * variance * seed_dof / (seeds_share * seeds_share);
      m.degrees_of_freedom = dof;
      auto z_of = [&](double tt) {
        return std::min(normal_quantile_upper(std::max(student_t_upper(std::abs(tt), dof), 1e-300)), 37.0);
      };
      m.z = (t < 0.0 ? -1.0 : 1.0) * z_of(t);
      // The noise sd the z is in units of (the t's sd widened by t / z), so that a chi^2 over
      // features is a sum of the z^2, chi^2-distributed where nothing is missing.
      const double probe = std::max(std::abs(t), 1e-3);
      m.noise_sd = noise * probe / z_of(probe);
    }
    // (A sensor still reading 15 Pa at the end of the discharge, its play's half-width, where no bean
    // loads it: infinitely more than nothing, so the z alone decides.)
    const double relative = relative_difference(feature.value, sim_mean);
    m.significant =
        std::abs(m.z) >= options.z_threshold && std::abs(relative) >= options.min_relative_difference;
    std::ostringstream words;
    const std::string where = window_words(m.window);
    const std::string tail = " (z = " + number(m.z, 2) + ")";
    if (m.channel == "flow_rate") {
      m.unit = "kg_s";
      words << "flow rate " << number(std::abs(relative) * 100.0, 2) << " % "
            << (relative < 0 ? "low" : "high") << " " << where << ": " << number(m.measured)
            << " kg/s measured, " << number(m.simulated) << " simulated" << tail;
    } else if (m.channel == "onset") {
      m.unit = "s";
      words << "the flow starts " << number(std::abs(m.measured - m.simulated) * 1000.0) << " ms "
            << (m.measured > m.simulated ? "late" : "early") << ": " << number(100.0 * onset_share, 2)
            << " % of the charge out at " << number(m.measured) << " s measured, " << number(m.simulated)
            << " simulated" << tail;
    } else if (m.channel == "discharge_time") {
      m.unit = "s";
      words << "discharge time " << number(std::abs(relative) * 100.0, 2) << " % "
            << (relative < 0 ? "short" : "long") << ": " << number(m.measured) << " s measured, "
            << number(m.simulated) << " simulated" << tail;
    } else if (m.channel == "mfi") {
      words << "MFI " << number(m.measured, 2) << " measured, " << number(m.simulated, 2) << " simulated";
      const bool rig_mass = m.measured > 0.3, sim_mass = m.simulated > 0.3;
      if (rig_mass != sim_mass)
        words << ": " << (rig_mass ? "mass" : "funnel") << " flow where the simulation has "
              << (sim_mass ? "mass" : "funnel") << " flow";
      words << tail;
    } else {
      m.unit = "Pa";
      const std::string sensor = m.channel.substr(std::string("wall_pressure_").size());
      if (sim_mean != 0.0)
        words << "sensor " << sensor << " reads " << number(m.measured / sim_mean, 3) << "x the simulation "
              << where << ": " << number(m.measured, 4) << " Pa measured, " << number(m.simulated, 4)
              << " simulated" << tail;
      else
        words << "sensor " << sensor << " reads " << number(m.measured, 4) << " Pa " << where
              << ", where no bean of the simulation loads it" << tail;
    }
    m.description = words.str();
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Mismatch& a, const Mismatch& b) { return std::abs(a.z) > std::abs(b.z); });
  return out;
}

}  // namespace silo::diagnosis
