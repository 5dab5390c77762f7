#include "silo/app/diagnose.hpp"

#include "silo/app/atomic_file.hpp"
#include "silo/app/dem_driver.hpp"
#include "silo/app/figures.hpp"
#include "silo/app/json_fields.hpp"
#include "silo/app/output_directory.hpp"
#include "silo/app/parameters.hpp"
#include "silo/app/report.hpp"
#include "silo/app/validation_table.hpp"
#include "silo/app/version.hpp"
#include "silo/coupling/dem_output.hpp"
#include "silo/dem/contact/wall_compliance.hpp"
#include "silo/diagnosis/explanation.hpp"
#include "silo/diagnosis/fit.hpp"
#include "silo/diagnosis/instrument_models.hpp"
#include "silo/diagnosis/mismatch.hpp"
#include "silo/diagnosis/recording.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

namespace silo::app {

namespace fs = std::filesystem;
using diagnosis::CandidateKind;
using diagnosis::Observation;

namespace {

/// One candidate of the catalogue: what it changes, from which baseline value, probed where, and
/// the range a fitted value must fall in to be believed.
struct Candidate {
  std::string name;
  CandidateKind kind = CandidateKind::physics;
  std::string parameter;  ///< in words, with its unit
  double baseline = 0.0, probe = 0.0, low = 0.0, high = 0.0;
  /// Physics and re-tuning: the deck at parameter value p.
  std::function<void(CaseParameters&, double)> apply_to_case;
  /// Instruments: what the instrument at parameter value p reads of one run.
  std::function<Observation(const Observation&, double)> apply_to_observation;
  /// A discrete model switch besides the value (rolling_model): one parameter more in the BIC, and
  /// no "distinct from the baseline value" test of plausibility (the switch is the difference).
  bool switches_model = false;
};

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

/// A changed entry as the run's manifest records it (the deck as parsed, then changed).
void record_entry(CaseParameters& p, const std::string& subsection, const std::string& entry, double value) {
  std::ostringstream s;
  s << std::setprecision(17) << value;
  p.as_parsed[subsection][entry] = s.str();
}

/// The catalogue for a case: its baseline values come from the deck.
std::vector<Candidate> catalogue(const CaseParameters& base) {
  std::vector<Candidate> c;
  const double d = base.bean.shape == "clump"
                       ? std::cbrt(base.bean.length_m * base.bean.width_m * base.bean.thickness_m)
                       : base.bean.diameter_m;
  const double bean_volume = dem::pi / 6.0 * d * d * d;
  // Capillary bridges: the probe's liquid volume is 0.1 % of a bean's (a film of about 1 um over
  // each contact's neighbourhood); plausible up to 5 % (beyond that the bed is a slurry).
  c.push_back({"cohesion", CandidateKind::physics, "liquid bridge volume, m3", 0.0, 1e-3 * bean_volume, 0.0,
               0.05 * bean_volume,
               [](CaseParameters& p, double v) {
                 p.particle_particle.liquid_bridge_volume_m3 = std::max(v, 0.0);
                 record_entry(p, "Particle-particle", "Liquid bridge volume", std::max(v, 0.0));
               },
               nullptr});
  // Shape: a sphere baseline's beans elongated by e = L / W - 1 into the three-sphere bean
  // (shape.hpp) at the same geometric-mean diameter, L W T = d^3 with W = T: L = d (1 + e)^(2/3),
  // W = d (1 + e)^(-1/3). e = 0 is the sphere itself (not three coincident spheres, which would
  // triple every contact). Soybeans swell to L / W of about 1.1-1.4; plausible up to 1.
  if (base.bean.shape == "sphere")
    c.push_back({"shape", CandidateKind::physics, "elongation L/W - 1 of the three-sphere bean", 0.0, 0.25,
                 0.0, 1.0,
                 [d](CaseParameters& p, double e) {
                   if (!(e > 1e-3)) return;  // below a micrometre of elongation: the sphere
                   p.bean.shape = "clump";
                   p.bean.length_m = d * std::pow(1.0 + e, 2.0 / 3.0);
                   p.bean.width_m = p.bean.thickness_m = d * std::pow(1.0 + e, -1.0 / 3.0);
                   p.as_parsed["Bean"]["Shape"] = "clump";
                   record_entry(p, "Bean", "Length", p.bean.length_m);
                   record_entry(p, "Bean", "Width", p.bean.width_m);
                   record_entry(p, "Bean", "Thickness", p.bean.thickness_m);
                 },
                 nullptr});
  // Size spread: the beans drawn from five size classes of relative sd s (dem/shape.hpp,
  // Bean/Size spread); soaked beans swell unevenly. Plausible up to 0.3 (the deck's limit).
  c.push_back({"size_spread", CandidateKind::physics, "relative sd of the bean size", base.bean.size_spread,
               std::max(base.bean.size_spread, 0.0) + 0.1, 0.0, 0.3,
               [](CaseParameters& p, double s) {
                 p.bean.size_spread = std::clamp(s, 0.0, 0.3);
                 record_entry(p, "Bean", "Size spread", p.bean.size_spread);
               },
               nullptr});
  // Wall compliance: the acrylic gives way behind each contact (dem/.../wall_compliance.hpp), a
  // spring in series with the Hertz contact. The plausible range ends at three times the barrel's
  // own point-load compliance (Reissner's shallow-shell estimate; a cylinder is somewhat softer than
  // the shallow shell, and the hopper, of smaller radius, stiffer), which is also where it is probed:
  // a softer wall than that is not this rig's.
  {
    const auto& wm = base.wall_material;
    const double c_barrel = dem::shell_point_load_compliance_m_per_N(
        wm.youngs_modulus_Pa, wm.poisson_ratio, base.geometry.barrel_wall_thickness_m,
        0.5 * base.geometry.barrel_inner_diameter_m);
    const double c0 = wm.contact_compliance_m_per_N;
    const double high = std::max(3.0 * c_barrel, 2.0 * c0);
    c.push_back({"wall_compliance", CandidateKind::physics, "wall compliance behind a contact, m/N", c0, high,
                 0.0, high,
                 [](CaseParameters& p, double v) {
                   p.wall_material.contact_compliance_m_per_N = std::max(v, 0.0);
                   record_entry(p, "Wall material", "Contact compliance", std::max(v, 0.0));
                 },
                 nullptr});
  }
  // The load cell, two candidates: the box below the orifice at a drop height h (the stream's fall
  // time and impact), and the cell's own first-order lag tau (the cell, the box and the weighing
  // indicator's filter; a 3 Hz filter is tau = 0.05 s), both of the load cell (instrument_models.hpp).
  const auto load_cell_reading = [](void (*set)(diagnosis::LoadCellModel&, double)) {
    return [set](const Observation& o, double v) {
      Observation read = o;
      diagnosis::LoadCellModel cell;
      set(cell, std::max(v, 0.0));
      if (!o.time_s.empty()) read.mass_kg = diagnosis::load_cell_reading_kg(cell, o.time_s, o.mass_kg);
      return read;
    };
  };
  c.push_back({"load_cell", CandidateKind::instrument, "drop height of the stream onto the load cell, m", 0.0,
               0.2, 0.0, 2.0, nullptr,
               load_cell_reading([](diagnosis::LoadCellModel& m, double h) { m.drop_height_m = h; })});
  c.push_back({"load_cell:lag", CandidateKind::instrument, "time constant of the load cell's response, s",
               0.0, 0.05, 0.0, 1.0, nullptr,
               load_cell_reading([](diagnosis::LoadCellModel& m, double tau) { m.time_constant_s = tau; })});
  // A membrane sensor's errors, one candidate per sensor and kind; the diagnosis reports the best of
  // them as pressure_sensor. Its gain (a calibration error); its hysteresis, the half-width h of the
  // play between loading and unloading (an FSR406 reads about 10 % apart on the two branches: h of
  // 5 % of the load); and its zero drift, in Pa/s over the record (instrument_models.hpp). An FSR406
  // creeps by under 5 % of its load per decade of time: after the rig's 30 min at rest, 300 Pa creep
  // by 0.004 Pa/s; the plausible drift, +-1 Pa/s, is the sensor's own noise (2 Pa) over a reduced
  // discharge, and a faster one is a fault, not a drift.
  const auto sensor_reading = [](const std::string& sensor,
                                 void (*set)(diagnosis::PressureSensorModel&, double)) {
    return [sensor, set](const Observation& o, double v) {
      Observation read = o;
      for (std::size_t k = 0; k < o.sensors.size(); ++k)
        if (o.sensors[k] == sensor) {
          diagnosis::PressureSensorModel model;
          set(model, v);
          read.pressure_Pa[k] =
              diagnosis::pressure_sensor_reading_Pa(model, o.pressure_time_s, o.pressure_Pa[k]);
        }
      return read;
    };
  };
  for (const std::string& sensor : wall_sensor_names()) {
    c.push_back({"pressure_sensor:" + sensor, CandidateKind::instrument, "gain of sensor " + sensor, 1.0, 1.2,
                 0.3, 3.0, nullptr, sensor_reading(sensor, [](diagnosis::PressureSensorModel& m, double g) {
                   m.gain = std::max(g, 1e-6);
                 })});
    c.push_back({"pressure_sensor:" + sensor + ":hysteresis", CandidateKind::instrument,
                 "hysteresis of sensor " + sensor + " (half-width of its play), Pa", 0.0, 5.0, 0.0, 1000.0,
                 nullptr, sensor_reading(sensor, [](diagnosis::PressureSensorModel& m, double h) {
                   m.hysteresis_Pa = std::max(h, 0.0);
                 })});
    c.push_back({"pressure_sensor:" + sensor + ":drift", CandidateKind::instrument,
                 "zero drift of sensor " + sensor + ", Pa/s", 0.0, 0.5, -1.0, 1.0, nullptr,
                 sensor_reading(sensor, [](diagnosis::PressureSensorModel& m, double rate) {
                   m.drift_Pa_per_s = rate;
                 })});
  }
  // Re-tuning a bean-on-bean coefficient of the deck: probed `factor` above its value (at `floor`
  // from zero), plausible in [0, high].
  const auto retune = [&](const char* name, const char* what, const char* entry,
                          double InteractionParameters::*member, double factor, double floor, double high) {
    const double v0 = base.particle_particle.*member;
    c.push_back({name, CandidateKind::recalibration, what, v0, v0 > 0.0 ? factor * v0 : floor, 0.0, high,
                 [member, entry](CaseParameters& p, double v) {
                   p.particle_particle.*member = std::max(v, 0.0);
                   record_entry(p, "Particle-particle", entry, std::max(v, 0.0));
                 },
                 nullptr});
  };
  retune("pp_friction", "bean-on-bean sliding friction", "Friction", &InteractionParameters::friction, 1.2,
         0.05, 2.0);
  retune("pp_rolling_friction", "bean-on-bean rolling friction", "Rolling friction",
         &InteractionParameters::rolling_friction, 1.5, 0.02, 1.0);
  const double mu_r = base.particle_particle.rolling_friction;
  // The rolling resistance model type: the other of type A (constant torque) and type C (elastic-
  // plastic spring-dashpot, rolling_resistance.hpp), its mu_r refitted (a mu_r fitted to one model
  // does not carry to the other). A discrete switch: its parameter is the mu_r under the other
  // model, probed at the baseline's; it does not reduce to the baseline at any value, so its BIC
  // counts the switch as one parameter more than the value. Its linearisation scales the switch's
  // effect with mu_r from 0 (p_0 = 0: only to rank it; its refit runs the model itself).
  if (base.contact_model.rolling_resistance != "none") {
    const std::string other = base.contact_model.rolling_resistance == "type A" ? "type C" : "type A";
    c.push_back({"rolling_model", CandidateKind::physics, "rolling friction mu_r under " + other, 0.0,
                 mu_r > 0.0 ? mu_r : 0.02, 0.0, 1.0,
                 [other](CaseParameters& p, double v) {
                   p.contact_model.rolling_resistance = other;
                   p.as_parsed["Contact model"]["Rolling resistance"] = other;
                   p.particle_particle.rolling_friction = std::max(v, 0.0);
                   record_entry(p, "Particle-particle", "Rolling friction", std::max(v, 0.0));
                 },
                 nullptr, true});
  }
  const double rho = base.bean.density_kg_m3;
  c.push_back({"density", CandidateKind::recalibration, "bean density, kg/m3", rho, 1.05 * rho, 0.5 * rho,
               1.5 * rho,
               [](CaseParameters& p, double v) {
                 p.bean.density_kg_m3 = v;
                 record_entry(p, "Bean", "Density", v);
               },
               nullptr});
  return c;
}

std::string public_name(const std::string& name) { return name.substr(0, name.find(':')); }

/// One seed of the case as `silo dem` leaves it, read as the rig's instruments would: the load
/// cell, the wall sensors (their clock moved to the gate's opening), the MFI, the jam.
Observation read_run(const fs::path& run) {
  const fs::path dem = run / "dem";
  std::ifstream in(dem / "summary.json");
  if (!in) throw std::runtime_error("the run " + run.string() + " has no dem/summary.json");
  nlohmann::json s;
  in >> s;
  Observation o;
  o.jammed = json_fields::flag(s, "jammed");
  const double charged = json_fields::num(s, "charged_mass_kg");
  if (charged > 0.0) o.discharged_fraction = json_fields::num(s, "discharged_kg") / charged;
  const double mfi = json_fields::num(s, "mfi");
  if (std::isfinite(mfi) && mfi > 0.0) o.mfi = mfi;
  const auto load_cell = coupling::read_numeric_csv(dem / "mass.csv");
  o.time_s = load_cell["time_s"];
  o.mass_kg = load_cell["discharged_kg"];
  const double open = json_fields::num(s, "open_time_s");
  const auto sensors = coupling::read_numeric_csv(dem / "wall_sensors.csv");
  for (const double t : sensors["time_s"]) o.pressure_time_s.push_back(t - open);
  for (const std::string& name : wall_sensor_names()) {
    o.sensors.push_back(name);
    o.pressure_Pa.push_back(sensors[name + "_Pa"]);
  }
  // Only the discharge is compared: the sensors before the gate opened are the fill and the rest.
  std::size_t first = 0;
  while (first < o.pressure_time_s.size() && o.pressure_time_s[first] < 0.0) ++first;
  o.pressure_time_s.erase(o.pressure_time_s.begin(), o.pressure_time_s.begin() + std::ptrdiff_t(first));
  for (auto& p : o.pressure_Pa) p.erase(p.begin(), p.begin() + std::ptrdiff_t(first));
  return o;
}

/// The rig's recording as an Observation.
Observation measured_observation(const diagnosis::Recording& r) {
  Observation o;
  if (r.load_cell) {
    o.time_s = r.load_cell->time_s;
    o.mass_kg = r.load_cell->mass_kg;
  }
  if (r.wall_pressure) {
    o.pressure_time_s = r.wall_pressure->time_s;
    o.sensors = r.wall_pressure->sensors;
    o.pressure_Pa = r.wall_pressure->pressure_Pa;
  }
  if (r.markers && r.markers->time_s.size() >= 2) {
    // The index of the layer's mean velocities, its error from the samples' spread.
    const double w = sample_mean(r.markers->v_wall_m_s), sw = sample_sd(r.markers->v_wall_m_s);
    const double c = sample_mean(r.markers->v_center_m_s), sc = sample_sd(r.markers->v_center_m_s);
    const int n = int(r.markers->time_s.size());
    if (c > 0.0) {
      o.mfi = w / c;
      o.mfi_sd = diagnosis::mfi_sampling_sd(w, sw, n, c, sc, n);
    }
  }
  const auto& m = r.outcomes;
  if (m.jammed) o.jammed = *m.jammed;
  // A discharge that did not flow at all left its whole charge before the jam.
  if (m.jammed.value_or(false) && m.flow_class.value_or("") == "no-flow") o.discharged_fraction = 0.0;
  o.flow_rate_kg_s = m.flow_rate_kg_s;
  o.flow_rate_sd_kg_s = m.flow_rate_sd_kg_s;
  o.discharge_time_s = m.discharge_time_s;
  o.discharge_time_sd_s = m.discharge_time_sd_s;
  if (m.mfi) {
    o.mfi = m.mfi;
    o.mfi_sd = m.mfi_sd;
  }
  o.repeats = m.repeats;
  return o;
}

std::string key_of(const diagnosis::Mismatch& m) { return m.channel + "/" + m.window; }

/// The jam and the no-flow are counts of discharges, judged by Fisher's exact test (mismatch.hpp):
/// no t, no relative difference.
bool judged_by_counts(const diagnosis::Mismatch& m) { return m.channel == "jam" || m.channel == "no_flow"; }

/// The simulated mean of each located feature of `runs` against the recording.
std::map<std::string, double> simulated_features(const Observation& measured,
                                                 const std::vector<Observation>& runs,
                                                 const diagnosis::LocateOptions& locate) {
  std::map<std::string, double> f;
  for (const auto& m : diagnosis::locate_mismatches(measured, runs, locate)) f[key_of(m)] = m.simulated;
  return f;
}

/// What an earlier diagnosis left of one run in its folder: nothing usable, a finished run of this
/// DEM engine and deck (kept), or a stopped one with a checkpoint of both (resumed).
enum class EarlierRun { none, finished, stopped };

EarlierRun earlier_run(const fs::path& dir, const CaseParameters& p) {
  std::ifstream in(dir / "manifest.json");
  if (!in) return EarlierRun::none;
  try {
    nlohmann::json m;
    in >> m;
    if (m.value("dem_engine", "") != dem_engine() ||
        results_relevant_parameters(m.at("parameters")) != results_relevant_parameters(p.as_parsed))
      return EarlierRun::none;
    if (fs::exists(dir / "dem" / "summary.json") && !m.contains("interrupted") && m.contains("result"))
      return EarlierRun::finished;
    const fs::path checkpoint = dir / "dem" / "checkpoint.bin";
    if (!fs::exists(dir / "dem" / "summary.json") && fs::exists(checkpoint) &&
        dem_checkpoint_engine(checkpoint) == dem_engine())
      return EarlierRun::stopped;
  } catch (const std::exception&) {
    // an unreadable manifest or checkpoint: run it again
  }
  return EarlierRun::none;
}

/// Runs the case at the given seeds into DIR/seed<k>, one after the other (each with the deck's
/// threads or --threads), and reads them.
class Runner {
public:
  Runner(const DiagnoseOptions& o, fs::path runs) : options_(o), runs_(std::move(runs)) {}

  std::vector<Observation> run(const std::string& name, const CaseParameters& params) {
    std::vector<Observation> out;
    for (unsigned int k = 0; k < options_.seeds; ++k) {
      const unsigned int seed = options_.first_seed + k;
      CaseParameters p = params;
      p.run.seed = seed;
      p.as_parsed["Run"]["Seed"] = std::to_string(seed);
      if (options_.threads > 0) p.run.threads = options_.threads;
      p.output.snapshot_interval_s = 0.0;  // the diagnosis reads no particle snapshots
      p.as_parsed["Output"]["Snapshot interval"] = "0";
      // A long run (a full charge) leaves a checkpoint every so often, so that a diagnosis stopped
      // with it resumes where the run stood.
      p.output.checkpoint_interval_s = options_.checkpoint_interval_s;
      p.as_parsed["Output"]["Checkpoint interval"] = number_text(options_.checkpoint_interval_s);
      DemRunOptions run;
      run.output_directory = runs_ / name / ("seed" + std::to_string(seed));
      // A finished run of the same DEM engine and deck (an interrupted diagnosis given the same OUT
      // again) is kept: a run is bitwise the same for any thread count, so it would come out equal;
      // a stopped one continues from its checkpoint.
      const EarlierRun earlier = earlier_run(run.output_directory, p);
      if (earlier == EarlierRun::finished) {
        std::cout << "silo diagnose: run " << name << " seed " << seed << ": kept (same DEM engine and deck)"
                  << std::endl;
        out.push_back(read_run(run.output_directory));
        continue;
      }
      run.resume = earlier == EarlierRun::stopped;
      run.force = !run.resume;
      run.command_line =
          options_.command_line + " (diagnosis run " + name + ", seed " + std::to_string(seed) + ")";
      run.case_file = p.source;
      ++count_;
      std::cout << "silo diagnose: run " << count_ << ": " << name << " seed " << seed
                << (run.resume ? " (resumed from its checkpoint)" : "") << std::endl;
      const auto start = std::chrono::steady_clock::now();
      const int code = run_dem_case(p, run);
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (code != 0)
        throw std::runtime_error("silo diagnose: the run " + run.output_directory.string() +
                                 " failed (exit " + std::to_string(code) + ")");
      out.push_back(read_run(run.output_directory));
    }
    return out;
  }
  unsigned int count() const { return count_; }
  double seconds() const { return seconds_; }

private:
  const DiagnoseOptions& options_;
  fs::path runs_;
  unsigned int count_ = 0;
  double seconds_ = 0.0;
};

/// chi^2 of a set of runs against the recording over the explanation's features.
double chi2_of(const diagnosis::FeatureSet& features, const std::map<std::string, double>& simulated) {
  double chi2 = 0.0;
  for (std::size_t i = 0; i < features.keys.size(); ++i) {
    const auto it = simulated.find(features.keys[i]);
    // A feature the runs do not have (they jammed): as far off as the recording is from zero.
    const double sim = it != simulated.end() ? it->second : 0.0;
    const double r = (features.measured[Eigen::Index(i)] - sim) / features.noise_sd[Eigen::Index(i)];
    chi2 += r * r;
  }
  return chi2;
}

/// A fit's 95 % interval of parameter k: found from the misfit where the refit did, else linearised.
std::pair<double, double> interval_of(const diagnosis::ModelFit& f, std::size_t k) {
  if (k < f.interval_low.size()) return {f.interval_low[k], f.interval_high[k]};
  return {f.values[k] - f.half_interval[k], f.values[k] + f.half_interval[k]};
}

/// The 95 % interval of a one-parameter fit from chi^2 itself: where chi^2(p) = chi^2_min + 3.84
/// (the profile likelihood's interval), by bisection on each side of the minimum within [low,
/// high]; a side that stays below the level reaches the bound. For the cheap candidates only
/// (each evaluation is a model applied to runs already made).
std::pair<double, double> profile_interval(const std::function<double(double)>& chi2, double best,
                                           double chi2_min, double low, double high) {
  const double level = chi2_min + 3.84;
  auto side = [&](double bound) {
    if (chi2(bound) <= level) return bound;
    double inside = best, outside = bound;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (inside + outside);
      (chi2(mid) <= level ? inside : outside) = mid;
    }
    return 0.5 * (inside + outside);
  };
  return {side(low), side(high)};
}

/// The 95 % interval from the parabola through the evaluations nearest the minimum (at least three
/// distinct values): chi^2 ~ a (p - p*)^2 + b (p - p*) + c, half-width sqrt(3.84 / a). None where
/// the points are too few or the parabola opens downward.
std::optional<double> parabola_half_interval(std::vector<std::pair<double, double>> evaluations,
                                             double best) {
  std::sort(evaluations.begin(), evaluations.end(), [&](const auto& x, const auto& y) {
    return std::abs(x.first - best) < std::abs(y.first - best);
  });
  evaluations.erase(std::unique(evaluations.begin(), evaluations.end(),
                                [](const auto& x, const auto& y) { return x.first == y.first; }),
                    evaluations.end());
  if (evaluations.size() < 3) return std::nullopt;
  evaluations.resize(std::min<std::size_t>(evaluations.size(), 5));
  Eigen::MatrixXd A(Eigen::Index(evaluations.size()), 3);
  Eigen::VectorXd y(Eigen::Index(evaluations.size()));
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const double d = evaluations[i].first - best;
    A.row(Eigen::Index(i)) << d * d, d, 1.0;
    y[Eigen::Index(i)] = evaluations[i].second;
  }
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(y);
  if (!(abc[0] > 0.0)) return std::nullopt;
  return std::sqrt(3.84 / abc[0]);
}

nlohmann::json fit_json(const diagnosis::ModelFit& f, const std::vector<Candidate>& cat, double bic_before) {
  nlohmann::json j;
  j["name"] = public_name(f.name);
  j["kind"] = diagnosis::to_string(f.kind);
  j["score"] = bic_before - f.bic;  // the BIC it gains over the baseline (higher: better)
  j["chi2"] = f.chi2;
  j["bic"] = f.bic;
  j["plausible"] = f.plausible;
  j["within_noise"] = f.within_noise;
  // Each parameter by what it is ("liquid bridge volume, m3"): its value and 95 % interval.
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    std::string what = f.parameters[k];
    for (const auto& c : cat)
      if (c.name == f.parameters[k]) what = c.parameter;
    params[what] = {{"candidate", public_name(f.parameters[k])},
                    {"value", f.values[k]},
                    {"interval", {interval_of(f, k).first, interval_of(f, k).second}}};
  }
  j["parameters"] = params;
  return j;
}

std::string html_table_row(const std::vector<std::string>& cells) {
  std::string row = "<tr>";
  for (const auto& c : cells) row += "<td>" + html_escape(c) + "</td>";
  return row + "</tr>\n";
}

/// Writes a recording folder's CSV files from an Observation.
void write_recording_files(const fs::path& dir, const Observation& o, const std::optional<double>& mfi,
                           const std::optional<double>& mfi_sd, bool jammed) {
  write_atomically(dir / "load_cell.csv", [&](std::ostream& out) {
    out << "# load cell under the orifice: mass on the cell against time since the gate "
           "opened\ntime_s,mass_kg\n";
    for (std::size_t i = 0; i < o.time_s.size(); ++i) out << o.time_s[i] << "," << o.mass_kg[i] << "\n";
  });
  write_atomically(dir / "wall_pressure.csv", [&](std::ostream& out) {
    out << "# wall pressure sensors, time since the gate opened\ntime_s";
    for (const auto& s : o.sensors) out << "," << s << "_Pa";
    out << "\n";
    for (std::size_t i = 0; i < o.pressure_time_s.size(); ++i) {
      out << o.pressure_time_s[i];
      for (const auto& p : o.pressure_Pa) out << "," << p[i];
      out << "\n";
    }
  });
  write_atomically(dir / "outcomes.csv", [&](std::ostream& out) {
    out << "jammed,mfi,mfi_sd,repeats\n" << (jammed ? "yes" : "no") << ",";
    if (mfi) out << *mfi;
    out << ",";
    if (mfi_sd) out << *mfi_sd;
    out << ",1\n";
  });
}

}  // namespace

std::vector<std::string> diagnosis_catalogue_names() {
  return {"cohesion",  "shape",           "size_spread", "rolling_model",       "wall_compliance",
          "load_cell", "pressure_sensor", "pp_friction", "pp_rolling_friction", "density"};
}

namespace {

/// The smallest difference from the simulation that this feature of the recording would have shown
/// as a significant mismatch (in the feature's unit): what a "no missing physics" cannot rule out.
double detectable_difference(const diagnosis::Mismatch& m, const diagnosis::LocateOptions& locate) {
  return std::max(locate.z_threshold * m.noise_sd, locate.min_relative_difference * std::abs(m.simulated));
}

/// One recording and the model of its condition: what the diagnosis runs and compares for it. A
/// diagnosis of several recordings (the same beans at several orifices) keeps each one's runs in
/// OUT/runs/NAME/ and its features as NAME:channel/window; the candidates' parameters are shared
/// (the same beans, the same rig).
struct Condition {
  std::string name;  ///< the recording folder's name; empty for a diagnosis of one recording
  fs::path recording_folder, case_file;
  CaseParameters base;
  Observation measured;
  std::vector<Candidate> catalogue;  ///< this deck's: its baselines and probes come from it
  std::unique_ptr<Runner> runner;
  std::vector<Observation> baseline;
  std::map<std::string, std::vector<Observation>> probe_runs;
  std::vector<diagnosis::Mismatch> mismatches;

  std::string prefix() const { return name.empty() ? std::string() : name + ":"; }
  std::string words(const std::string& description) const {
    return name.empty() ? description : "[" + name + "] " + description;
  }
  const Candidate& candidate(const std::string& n) const {
    return *std::find_if(catalogue.begin(), catalogue.end(), [&](const Candidate& c) { return c.name == n; });
  }
  /// The runs of candidate `n` at value v: an instrument's model on the baseline runs, or runs.
  std::vector<Observation> runs_at(const std::string& n, double v, const std::string& run_name) {
    const Candidate& c = candidate(n);
    std::vector<Observation> runs;
    if (c.apply_to_observation) {
      for (const auto& o : baseline) runs.push_back(c.apply_to_observation(o, v));
    } else if (v == c.baseline && !c.switches_model) {
      return baseline;  // an add-on at its baseline value is the baseline: its runs are made
    } else {
      CaseParameters p = base;
      c.apply_to_case(p, v);
      runs = runner->run(run_name, p);
    }
    return runs;
  }
};

/// The simulated features of every condition's runs (runs[k] of condition k), keyed by condition.
std::map<std::string, double> features_of(const std::vector<Condition>& conditions,
                                          const std::vector<std::vector<Observation>>& runs,
                                          const diagnosis::LocateOptions& locate) {
  std::map<std::string, double> f;
  for (std::size_t k = 0; k < conditions.size(); ++k)
    for (const auto& [key, value] : simulated_features(conditions[k].measured, runs[k], locate))
      f[conditions[k].prefix() + key] = value;
  return f;
}

}  // namespace

int run_diagnose(const DiagnoseOptions& options) {
  // Everything that can fail on input fails before anything is written.
  for (const auto& name : options.candidates) {
    const auto names = diagnosis_catalogue_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InputError("--candidates", 0, "",
                       "'" + name + "' is not a candidate of the catalogue (" + known + ")");
    }
  }
  if (options.recordings.empty()) throw InputError("--recording", 0, "", "no recording given");
  if (!options.case_files.empty() && options.case_files.size() != options.recordings.size())
    throw InputError("--case", 0, "",
                     "give one --case for each --recording (" + std::to_string(options.recordings.size()) +
                         " recordings, " + std::to_string(options.case_files.size()) + " decks), or none");
  std::vector<Condition> conditions(options.recordings.size());
  for (std::size_t k = 0; k < conditions.size(); ++k) {
    Condition& c = conditions[k];
    c.recording_folder = options.recordings[k];
    diagnosis::Recording recording;
    try {
      recording = diagnosis::read_recording(c.recording_folder, wall_sensor_names());
    } catch (const diagnosis::RecordingError& e) {
      throw InputError(e.file().string(), unsigned(e.line()),
                       e.column() > 0 ? "column " + std::to_string(e.column()) : "", e.what());
    }
    c.case_file = options.case_files.empty() ? fs::path() : options.case_files[k];
    if (c.case_file.empty()) {
      if (recording.condition.is_reference && !recording.condition.overrides_prm.empty() &&
          recording.condition.overrides_prm.find("set ") != std::string::npos)
        throw InputError(recording.condition.file.string(), 0, "",
                         "a condition with overrides needs --case: give the model's deck");
      c.case_file = recording.condition.case_file;
    }
    c.base = parse_case_file(c.case_file.string());
    c.measured = measured_observation(recording);
    if (conditions.size() > 1) {
      const fs::path folder = fs::absolute(c.recording_folder).lexically_normal();
      c.name = (folder.has_filename() ? folder : folder.parent_path()).filename().string();
      for (std::size_t i = 0; i < k; ++i)
        if (conditions[i].name == c.name)
          throw InputError(c.recording_folder.string(), 0, "",
                           "two recordings are named '" + c.name +
                               "' (their folders' names): the runs and features are kept by it");
    }
    for (const auto& candidate : catalogue(c.base))
      if (options.candidates.empty() || std::find(options.candidates.begin(), options.candidates.end(),
                                                  public_name(candidate.name)) != options.candidates.end())
        c.catalogue.push_back(candidate);
  }
  // The candidates weighed: those of the first deck's catalogue that every deck has (shape only for
  // sphere baselines); their ranges and baselines are the first deck's.
  std::vector<Candidate> cat;
  for (const auto& candidate : conditions.front().catalogue)
    if (std::all_of(conditions.begin(), conditions.end(), [&](const Condition& c) {
          return std::any_of(c.catalogue.begin(), c.catalogue.end(),
                             [&](const Candidate& x) { return x.name == candidate.name; });
        }))
      cat.push_back(candidate);
  prepare_output_directory(options.output_directory, options.force);
  const auto started = std::chrono::steady_clock::now();
  for (auto& c : conditions)
    c.runner = std::make_unique<Runner>(options, c.name.empty() ? options.output_directory / "runs"
                                                                : options.output_directory / "runs" / c.name);
  auto run_count = [&] {
    unsigned int n = 0;
    for (const auto& c : conditions) n += c.runner->count();
    return n;
  };

  diagnosis::LocateOptions locate;
  // 1-2. The baseline and what it misses. Three seeds know their own scatter poorly (Student's t
  // with 2 degrees of freedom), so the location is made twice: a screen on the baseline alone, and,
  // where the screen sees a difference of |t| >= the threshold, the location again once the paired
  // runs are in, their scatter pooled with the baseline's (LocateOptions::scatter_groups).
  bool worth_probing = false;
  for (auto& c : conditions) {
    c.baseline = c.runner->run("baseline", c.base);
    c.mismatches = diagnosis::locate_mismatches(c.measured, c.baseline, locate);
    worth_probing =
        worth_probing || std::any_of(c.mismatches.begin(), c.mismatches.end(), [&](const auto& m) {
          return m.significant || (!judged_by_counts(m) && std::abs(m.t) >= locate.z_threshold &&
                                   std::abs(diagnosis::relative_difference(m.measured, m.simulated)) >=
                                       locate.min_relative_difference);
        });
  }

  // 3a. Paired runs (the same seeds) at each candidate's probe; an instrument's probe is its model
  // on the baseline runs.
  std::vector<diagnosis::LocateOptions> pooled(conditions.size(), locate);
  for (const auto& candidate : cat) {
    if (!worth_probing) break;
    for (std::size_t k = 0; k < conditions.size(); ++k) {
      Condition& c = conditions[k];
      const Candidate& own = c.candidate(candidate.name);
      std::vector<Observation> runs = c.runs_at(own.name, own.probe, own.name);
      // (an instrument's are the baseline's: not new scatter)
      if (!own.apply_to_observation) pooled[k].scatter_groups.push_back(runs);
      c.probe_runs[own.name] = std::move(runs);
    }
  }
  if (worth_probing)
    for (std::size_t k = 0; k < conditions.size(); ++k)
      conditions[k].mismatches =
          diagnosis::locate_mismatches(conditions[k].measured, conditions[k].baseline, pooled[k]);
  bool significant = false;
  std::size_t located = 0, significant_count = 0;
  diagnosis::FeatureSet features;
  std::vector<double> measured_v, baseline_v, noise_v;
  for (const auto& c : conditions)
    for (const auto& m : c.mismatches) {
      significant = significant || m.significant;
      ++located;
      significant_count += m.significant ? 1 : 0;
      // (a sensor that neither the rig nor the runs saw load has no noise: it tells nothing; the
      // jam is weighed on its shares, mismatch.hpp)
      if (!(m.noise_sd > 0.0)) continue;
      features.keys.push_back(c.prefix() + key_of(m));
      measured_v.push_back(m.measured);
      baseline_v.push_back(m.simulated);
      noise_v.push_back(m.noise_sd);
    }
  features.measured = Eigen::Map<Eigen::VectorXd>(measured_v.data(), Eigen::Index(measured_v.size()));
  features.baseline = Eigen::Map<Eigen::VectorXd>(baseline_v.data(), Eigen::Index(baseline_v.size()));
  features.noise_sd = Eigen::Map<Eigen::VectorXd>(noise_v.data(), Eigen::Index(noise_v.size()));
  std::cout << "silo diagnose: " << located << " features located"
            << (worth_probing ? " (the seeds' scatter pooled over the paired runs)" : "") << ", "
            << significant_count << " significant" << std::endl;
  for (const auto& c : conditions)
    for (const auto& m : c.mismatches)
      if (m.significant) std::cout << "silo diagnose:   " << c.words(m.description) << std::endl;
  if (significant_count == 0) {
    // What the recording could not have told: the smallest significant difference of each channel
    // that carries a signal (a sensor that read only its noise is left out).
    std::cout << "silo diagnose: the smallest differences it would have located:";
    for (const auto& c : conditions)
      for (const auto& m : c.mismatches)
        if (!judged_by_counts(m) && m.simulated != 0.0 && m.noise_sd > 0.0)
          std::cout << " " << c.prefix() << key_of(m) << " "
                    << number_text(100.0 * detectable_difference(m, locate) / std::abs(m.simulated)) << " %;";
    std::cout << std::endl;
  }

  // 3b. The signatures on the located features.
  auto baseline_runs = [&] {
    std::vector<std::vector<Observation>> runs;
    for (const auto& c : conditions) runs.push_back(c.baseline);
    return runs;
  };
  const std::map<std::string, double> base_features = features_of(conditions, baseline_runs(), locate);
  std::vector<diagnosis::CandidateSignature> signatures;
  const bool nothing_to_explain = features.keys.empty() || !significant;
  for (const auto& c : cat) {
    if (nothing_to_explain) break;
    std::vector<std::vector<Observation>> runs;
    for (const auto& condition : conditions) runs.push_back(condition.probe_runs.at(c.name));
    const auto probe = features_of(conditions, runs, locate);
    diagnosis::CandidateSignature s{
        c.name,  c.kind, c.parameter, c.baseline,
        c.probe, c.low,  c.high,      Eigen::VectorXd::Zero(Eigen::Index(features.keys.size()))};
    for (std::size_t i = 0; i < features.keys.size(); ++i) {
      const auto a = probe.find(features.keys[i]);
      const auto b = base_features.find(features.keys[i]);
      if (a != probe.end() && b != base_features.end()) s.shift[Eigen::Index(i)] = a->second - b->second;
    }
    signatures.push_back(std::move(s));
  }
  diagnosis::Explanation linear;
  if (nothing_to_explain) {
    linear = diagnosis::decide(
        features.measured.size()
            ? (features.measured - features.baseline).cwiseQuotient(features.noise_sd).squaredNorm()
            : 0.0,
        std::size_t(features.keys.size()), significant, {}, {});
  } else {
    linear = diagnosis::explain(features, signatures, significant);
  }

  // 4. The fits: every instrument (cheap: its model on the baseline runs) first, then the best
  // physics candidate (runs at trial values), from the linearised value. The physics refit costs
  // some fifteen runs; it is skipped where a refitted instrument, or the re-tuning of the existing
  // parameters, already leaves a misfit within the noise that is lower than the physics candidate's
  // linearised one by more than the BIC margin (to be named, the physics would have to gain more
  // than that over its own linearisation, and then the margin again: density1260, a plain density
  // error the re-tuning fits to chi2 23.7, spent 36 runs refitting the wall's compliance and the
  // size spread from linearised chi2 of 39.5 and more). Where
  // the refitted physics is still outside the noise, the next one is refitted too (two at most): the
  // linearisation ranks them from one probe each, and an effect that is far from linear at the probe
  // may rank second.
  std::vector<diagnosis::ModelFit> refitted;
  std::map<std::string, std::vector<std::vector<Observation>>> fitted_runs;
  bool physics_refitted = false;  // no more physics refits
  int physics_refits = 0;
  std::vector<diagnosis::ModelFit> fit_order;
  for (const int pass : {0, 1})
    for (const auto& f : linear.candidates)
      if ((f.kind == CandidateKind::instrument) == (pass == 0)) fit_order.push_back(f);
  const double margin = diagnosis::SelectionOptions{}.bic_margin;
  for (const diagnosis::ModelFit& f : fit_order) {
    const auto c = std::find_if(cat.begin(), cat.end(), [&](const Candidate& x) { return x.name == f.name; });
    if (c != cat.end() && c->kind == CandidateKind::physics && !physics_refitted) {
      double best_instrument = std::numeric_limits<double>::infinity();
      for (const auto& r : refitted)
        if (r.kind == CandidateKind::instrument && r.within_noise)
          best_instrument = std::min(best_instrument, r.chi2);
      const auto& retune = linear.recalibration;
      const double best_retune = !retune.name.empty() && retune.within_noise && retune.plausible
                                     ? retune.chi2
                                     : std::numeric_limits<double>::infinity();
      if (std::min(best_instrument, best_retune) + margin < f.chi2) {
        std::cout << "silo diagnose: " << public_name(f.name) << " not refitted: its linearised chi2 "
                  << number_text(f.chi2) << " is more than the margin above "
                  << (best_retune < best_instrument ? "the re-tuning's " : "a refitted instrument's ")
                  << number_text(std::min(best_instrument, best_retune)) << std::endl;
        physics_refitted = true;  // (the physics fit is spent: the rest keep their linearisation)
      }
    }
    // A physics candidate whose linearised value lies outside its plausible range explains the
    // residual only by running its effect backwards (less than no cohesion): the refit goes to the
    // next one (density1260, a denser bean, ranked cohesion first at a negative liquid volume, and
    // its refit spent eighteen runs at volumes of nothing).
    // (At the range's end where that end is the baseline, the add-on switched off, it is no better.)
    const bool backwards = c != cat.end() && c->kind == CandidateKind::physics && !physics_refitted &&
                           (!(f.values[0] >= c->low && f.values[0] <= c->high) ||
                            (f.values[0] <= c->low && c->baseline <= c->low));
    if (backwards)
      std::cout << "silo diagnose: " << public_name(f.name) << " not refitted: its linearised value "
                << number_text(f.values[0]) << " lies outside its plausible range [" << number_text(c->low)
                << ", " << number_text(c->high) << "]" << std::endl;
    if (c == cat.end() || backwards || (c->kind == CandidateKind::physics && physics_refitted)) {
      diagnosis::ModelFit g = f;
      if (c != cat.end() && c->switches_model)
        g.bic = diagnosis::bic(g.chi2, 2, std::size_t(features.keys.size()));
      refitted.push_back(g);
      continue;
    }
    std::vector<std::vector<Observation>> best_runs;
    double best_chi2 = std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, double>> evaluations;
    // The candidate at value v in every condition: chi^2 over all their features.
    auto chi2_at = [&](double v, std::vector<std::vector<Observation>>& runs) {
      std::ostringstream name;
      name << c->name << "_" << std::setprecision(6) << v;
      for (auto& condition : conditions) runs.push_back(condition.runs_at(c->name, v, name.str()));
      return chi2_of(features, features_of(conditions, runs, locate));
    };
    auto objective = [&](const std::vector<double>& x) {
      std::vector<std::vector<Observation>> runs;
      const double chi2 = chi2_at(x[0], runs);
      evaluations.emplace_back(x[0], chi2);
      if (chi2 < best_chi2) {
        best_chi2 = chi2;
        best_runs = runs;
      }
      return chi2;
    };
    diagnosis::FitOptions fit;
    fit.max_evaluations = c->kind == CandidateKind::physics ? options.fit_evaluations : 40;
    const double start = std::clamp(f.values[0], c->low, c->high);
    const auto result = diagnosis::minimise(objective, {start}, {c->low}, {c->high}, fit);
    diagnosis::ModelFit g = f;
    g.values = {result.parameters[0]};
    g.chi2 = result.objective;
    g.bic = diagnosis::bic(g.chi2, c->switches_model ? 2 : 1, std::size_t(features.keys.size()));
    for (const auto& [value, chi2] : evaluations)
      std::cout << "silo diagnose:   " << public_name(c->name) << " at " << number_text(value) << ": chi2 "
                << number_text(chi2) << std::endl;
    // The interval from chi^2 itself, not from the probe's linearisation: the profile for an
    // instrument (no runs needed); for physics the hull of the parabola through the fit's
    // evaluations nearest the minimum and of the profile of all of them, the baseline's among them
    // (its runs are the candidate's at the baseline value), within the plausible range.
    if (c->apply_to_observation) {
      const auto [lo, hi] = profile_interval(
          [&](double p) {
            std::vector<std::vector<Observation>> runs;
            return chi2_at(p, runs);
          },
          g.values[0], g.chi2, c->low, c->high);
      g.interval_low = {lo};
      g.interval_high = {hi};
    } else {
      std::vector<std::pair<double, double>> profile = evaluations;
      if (!c->switches_model) profile.emplace_back(c->baseline, linear.chi2_before);
      auto [lo, hi] = diagnosis::evaluated_profile_interval(profile, g.values[0], g.chi2, c->low, c->high);
      if (const auto half = parabola_half_interval(evaluations, g.values[0])) {
        lo = std::max(std::min(lo, g.values[0] - *half), c->low);
        hi = std::min(std::max(hi, g.values[0] + *half), c->high);
      }
      g.interval_low = {lo};
      g.interval_high = {hi};
    }
    const auto [lo, hi] = interval_of(g, 0);
    g.plausible = g.values[0] >= c->low && g.values[0] <= c->high &&
                  (c->switches_model || c->baseline < lo || c->baseline > hi);
    g.within_noise =
        g.chi2 <= diagnosis::chi_square_quantile(0.99, std::max<std::size_t>(features.keys.size(), 2) - 1);
    refitted.push_back(g);
    fitted_runs[c->name] = best_runs;
    if (c->kind == CandidateKind::physics) physics_refitted = g.within_noise || ++physics_refits >= 2;
    std::cout << "silo diagnose: fitted " << public_name(c->name) << " (" << c->parameter
              << ") = " << number_text(g.values[0]) << ", chi2 " << number_text(g.chi2) << " (linearised "
              << number_text(f.chi2) << "; " << result.evaluations << " evaluations, " << result.stop_reason
              << ")" << std::endl;
  }
  // Of the per-sensor gains only the best stands as pressure_sensor.
  {
    std::vector<diagnosis::ModelFit> kept;
    bool sensor_seen = false;
    std::stable_sort(refitted.begin(), refitted.end(),
                     [](const auto& a, const auto& b) { return a.bic < b.bic; });
    for (auto& f : refitted) {
      if (public_name(f.name) == "pressure_sensor") {
        if (sensor_seen) continue;
        sensor_seen = true;
      }
      kept.push_back(f);
    }
    refitted = std::move(kept);
  }
  const diagnosis::Explanation e = diagnosis::decide(linear.chi2_before, std::size_t(features.keys.size()),
                                                     significant, refitted, linear.recalibration);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // 6. The outputs.
  nlohmann::json j;
  j["silo_version"] = std::string(version()) + " (commit " + git_commit() + ")";
  j["dem_engine"] = dem_engine();
  j["command"] = options.command_line;
  j["recording"] = fs::absolute(conditions.front().recording_folder).string();
  j["case"] = fs::absolute(conditions.front().case_file).string();
  if (conditions.size() > 1) {
    j["conditions"] = nlohmann::json::array();
    for (const auto& c : conditions)
      j["conditions"].push_back({{"name", c.name},
                                 {"recording", fs::absolute(c.recording_folder).string()},
                                 {"case", fs::absolute(c.case_file).string()},
                                 {"runs", c.runner->count()}});
  }
  j["seeds"] = options.seeds;
  j["verdict"] = e.verdict;
  j["criterion"] =
      "BIC = chi2 + k ln N over the located features, margin 10; fit within the noise: chi2 <= the 99 % "
      "chi-square quantile";
  j["mismatches"] = nlohmann::json::array();
  for (const auto& c : conditions)
    for (const auto& m : c.mismatches)
      j["mismatches"].push_back({{"condition", c.name},
                                 {"channel", m.channel},
                                 {"window", m.window},
                                 {"measured", m.measured},
                                 {"simulated", m.simulated},
                                 {"simulated_sd", m.simulated_sd},
                                 {"noise_sd", m.noise_sd},
                                 {"z", m.z},
                                 {"t", m.t},
                                 {"degrees_of_freedom", m.degrees_of_freedom},
                                 {"significant", m.significant},
                                 {"unit", m.unit},
                                 {"detectable_difference", detectable_difference(m, locate)},
                                 {"description", c.words(m.description)}});
  j["candidates"] = nlohmann::json::array();
  for (const auto& f : e.candidates) j["candidates"].push_back(fit_json(f, cat, e.bic_before));
  if (!e.recalibration.name.empty()) j["recalibration"] = fit_json(e.recalibration, cat, e.bic_before);
  j["accepted"] = nlohmann::json::array();
  for (const auto& f : e.accepted) j["accepted"].push_back(fit_json(f, cat, e.bic_before));
  j["recalibrate"] = e.recalibrate;
  // The models as good as the one named: the recordings cannot tell them apart, and say so.
  j["rivals"] = nlohmann::json::array();
  for (const auto& f : e.rivals) j["rivals"].push_back(fit_json(f, cat, e.bic_before));
  if (!e.rivals.empty()) {
    const diagnosis::ModelFit& named = e.accepted.empty() ? e.recalibration : e.accepted.front();
    std::string named_text = e.accepted.empty() ? "the re-tuning of" : public_name(named.name);
    if (e.accepted.empty())
      for (const auto& r : e.recalibrate) named_text += " " + r;
    std::string rivals_text;
    for (const auto& f : e.rivals)
      rivals_text +=
          (rivals_text.empty() ? "" : ", ") + public_name(f.name) + " (BIC " + number_text(f.bic) + ")";
    j["ambiguity"] = "as well explained by " + rivals_text + " as by " + named_text + " (BIC " +
                     number_text(named.bic) + "), within the margin of " +
                     number_text(diagnosis::SelectionOptions{}.bic_margin) +
                     ": these recordings cannot tell them apart";
  }
  j["misfit_before"] = e.chi2_before;
  j["misfit_after"] = e.chi2_after;
  j["features"] = features.keys.size();
  j["runs"] = run_count();
  double run_seconds = 0.0;
  for (const auto& c : conditions) run_seconds += c.runner->seconds();
  j["run_seconds"] = run_seconds;
  j["wall_clock_s"] = seconds;
  if (e.verdict == "unexplained") {
    std::string where;
    for (const auto& c : conditions)
      for (const auto& m : c.mismatches)
        if (m.significant) where += (where.empty() ? "" : "; ") + c.words(m.description);
    j["unexplained"] =
        "unexplained mismatch in " + (where.empty() ? std::string("the misfit as a whole") : where);
  }
  write_atomically(options.output_directory / "diagnosis.json",
                   [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  write_atomically(options.output_directory / "mismatches.csv", [&](std::ostream& out) {
    out << "channel,window,measured,simulated,simulated_sd,noise_sd,z,t,degrees_of_freedom,significant,"
           "unit,condition,detectable_difference\n";
    for (const auto& c : conditions)
      for (const auto& m : c.mismatches)
        out << m.channel << "," << m.window << "," << m.measured << "," << m.simulated << ","
            << m.simulated_sd << "," << m.noise_sd << "," << m.z << "," << m.t << "," << m.degrees_of_freedom
            << "," << (m.significant ? "yes" : "no") << "," << m.unit << "," << c.name << ","
            << detectable_difference(m, locate) << "\n";
  });
  write_atomically(options.output_directory / "candidates.csv", [&](std::ostream& out) {
    out << "name,kind,parameter,value,interval_95_low,interval_95_high,chi2,bic,score,plausible,within_"
           "noise\n";
    auto row = [&](const diagnosis::ModelFit& f) {
      for (std::size_t k = 0; k < f.parameters.size(); ++k)
        out << public_name(f.name) << "," << diagnosis::to_string(f.kind) << "," << f.parameters[k] << ","
            << f.values[k] << "," << interval_of(f, k).first << "," << interval_of(f, k).second << ","
            << f.chi2 << "," << f.bic << "," << e.bic_before - f.bic << "," << (f.plausible ? "yes" : "no")
            << "," << (f.within_noise ? "yes" : "no") << "\n";
    };
    for (const auto& f : e.candidates) row(f);
    if (!e.recalibration.name.empty()) row(e.recalibration);
  });

  // The page: the verdict, the mismatches, the ranking and the load cell before and after.
  const fs::path report = options.output_directory / "report";
  FigureDrawer drawer(report / "plots");
  std::ostringstream profile;
  profile << "# series,time_s,mass_kg\n";
  auto add_series = [&](int series, const Observation& o) {
    for (std::size_t i = 0; i < o.time_s.size(); ++i)
      profile << series << "," << o.time_s[i] << "," << o.mass_kg[i] << "\n";
    profile << "\n\n";
  };
  // (of the first recording with a load cell, or the first one)
  std::size_t shown = 0;
  while (shown + 1 < conditions.size() && conditions[shown].measured.time_s.empty()) ++shown;
  const Condition& plotted = conditions[shown];
  add_series(0, plotted.measured);
  if (!plotted.baseline.empty()) add_series(1, plotted.baseline.front());
  const auto after = e.accepted.empty() ? fitted_runs.end() : fitted_runs.find(e.accepted.front().name);
  if (after != fitted_runs.end() && after->second.size() > shown && !after->second[shown].empty())
    add_series(2, after->second[shown].front());
  const Figure figure = drawer.draw(
      "load_cell",
      "The load cell" + (plotted.name.empty() ? std::string() : " of " + plotted.name) +
          ": the recording, the baseline (seed " + std::to_string(options.first_seed) +
          ") and, where a candidate is accepted, the fitted model",
      profile.str(),
      "set xlabel 'time since the gate opened, s'\nset ylabel 'discharged mass, kg'\nset key left top\n"
      "plot data index 0 using 2:3 with lines lw 2 title 'recording', data index 1 using 2:3 with lines "
      "title "
      "'baseline'" +
          std::string(after != fitted_runs.end() ? ", data index 2 using 2:3 with lines title 'fitted'"
                                                 : ""));
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>silo "
          "diagnose</title><style>body{font-family:"
          "sans-serif;max-width:60em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid "
          "#999;padding:"
          "2px 6px}</style></head><body>\n<h1>Diagnosis: "
       << html_escape(e.verdict) << "</h1>\n<p>";
  for (const auto& c : conditions)
    html << (c.name.empty() ? std::string() : html_escape(c.name) + ": ") << "recording "
         << html_escape(fs::absolute(c.recording_folder).string()) << ", case "
         << html_escape(fs::absolute(c.case_file).string()) << ". ";
  html << options.seeds << " seeds, " << run_count() << " runs. Misfit chi2 " << number_text(e.chi2_before)
       << " before, " << number_text(e.chi2_after) << " after, over " << features.keys.size()
       << " features.</p>\n";
  for (const char* note : {"unexplained", "ambiguity"})
    if (j.contains(note)) html << "<p>" << html_escape(j[note].get<std::string>()) << "</p>\n";
  html << "<h2>Mismatches</h2>\n<table><tr><th>channel</th><th>window</th><th>measured</th><th>simulated</"
          "th><th>z</th>"
          "<th>significant</th><th>smallest it would locate</th><th>in words</th></tr>\n";
  for (const auto& c : conditions)
    for (const auto& m : c.mismatches)
      html << html_table_row({m.channel, m.window, number_text(m.measured), number_text(m.simulated),
                              number_text(m.z), m.significant ? "yes" : "no",
                              number_text(detectable_difference(m, locate)) + " " + m.unit,
                              c.words(m.description)});
  html << "</table>\n<h2>Candidates (best BIC "
          "first)</h2>\n<table><tr><th>name</th><th>kind</th><th>value</th><th>chi2"
          "</th><th>score (BIC gained)</th><th>plausible</th><th>within the noise</th></tr>\n";
  for (const auto& f : e.candidates)
    html << html_table_row({public_name(f.name), diagnosis::to_string(f.kind), number_text(f.values.front()),
                            number_text(f.chi2), number_text(e.bic_before - f.bic),
                            f.plausible ? "yes" : "no", f.within_noise ? "yes" : "no"});
  if (!e.recalibration.name.empty()) {
    std::string values;
    for (std::size_t k = 0; k < e.recalibration.parameters.size(); ++k)
      values += (values.empty() ? "" : ", ") + e.recalibration.parameters[k] + " " +
                number_text(e.recalibration.values[k]);
    html << html_table_row({"recalibrate", "recalibration", values, number_text(e.recalibration.chi2),
                            number_text(e.bic_before - e.recalibration.bic),
                            e.recalibration.plausible ? "yes" : "no",
                            e.recalibration.within_noise ? "yes" : "no"});
  }
  html << "</table>\n" << figure_html(figure, "diagnosis") << "\n</body></html>\n";
  write_atomically(report / "index.html", [&](std::ostream& out) { out << html.str(); });

  std::cout << "silo diagnose: verdict " << e.verdict;
  if (!e.accepted.empty())
    std::cout << ": " << public_name(e.accepted.front().name) << " = "
              << number_text(e.accepted.front().values.front());
  if (!e.recalibrate.empty()) {
    std::cout << ": re-tune";
    for (const auto& r : e.recalibrate) std::cout << " " << r;
  }
  std::cout << " (chi2 " << number_text(e.chi2_before) << " -> " << number_text(e.chi2_after) << "; "
            << run_count() << " runs, " << number_text(seconds) << " s); wrote "
            << (options.output_directory / "diagnosis.json").string() << " and report/index.html"
            << std::endl;
  if (j.contains("ambiguity"))
    std::cout << "silo diagnose: " << j["ambiguity"].get<std::string>() << std::endl;
  return 0;
}

int run_conceal(const ConcealOptions& options) {
  CaseParameters params = parse_case_file(options.case_file.string());
  const std::vector<Candidate> cat = catalogue(params);
  std::vector<std::pair<const Candidate*, double>> effects;
  std::string names;  // the catalogue for this deck, in the error of an unknown effect
  // Each candidate once, the per-sensor ones by sensor A's standing for all five.
  const std::string sensor_a = "pressure_sensor:A";
  for (const auto& c : cat) {
    const bool of_sensor_a = c.name.rfind(sensor_a, 0) == 0;
    if (c.name.find(':') == std::string::npos || c.name == "load_cell:lag" || of_sensor_a)
      names += (names.empty() ? "" : ", ") +
               (of_sensor_a ? "pressure_sensor:A..E" + c.name.substr(sensor_a.size()) : c.name);
  }
  for (const auto& [name, value] : options.effects) {
    const auto c = std::find_if(cat.begin(), cat.end(), [&](const Candidate& x) { return x.name == name; });
    if (c == cat.end())
      throw InputError("--effect", 0, "", "'" + name + "' is not a candidate (" + names + ")");
    if (!(value >= c->low && value <= c->high) && c->kind != CandidateKind::recalibration)
      throw InputError("--effect", 0, "",
                       name + " = " + number_text(value) + " is outside its plausible range [" +
                           number_text(c->low) + ", " + number_text(c->high) + "] (" + c->parameter + ")");
    effects.emplace_back(&*c, value);
  }
  const fs::path run_dir = options.output_directory.string() + ".run";
  const fs::path truth_file = options.output_directory.string() + ".truth.json";
  prepare_output_directory(options.output_directory, options.force);
  for (const auto& [c, value] : effects)
    if (c->apply_to_case) c->apply_to_case(params, value);
  params.integration.time_step_s *= options.time_step_factor;
  record_entry(params, "Integration", "Time step", params.integration.time_step_s);
  params.run.seed = options.seed;
  if (options.threads > 0) params.run.threads = options.threads;
  params.output.snapshot_interval_s = 0.0;
  params.output.checkpoint_interval_s = 0.0;
  DemRunOptions run;
  run.output_directory = run_dir;
  run.force = true;
  run.command_line = options.command_line;
  run.case_file = options.case_file.string();
  const int code = run_dem_case(params, run);
  if (code != 0) throw std::runtime_error("silo conceal: the run failed (exit " + std::to_string(code) + ")");
  Observation o = read_run(run_dir);
  for (const auto& [c, value] : effects)
    if (c->apply_to_observation) o = c->apply_to_observation(o, value);
  std::ifstream in(run_dir / "dem" / "summary.json");
  nlohmann::json summary;
  in >> summary;
  std::optional<double> mfi = o.mfi, mfi_sd;
  const double se = json_fields::num(summary, "mfi_standard_error");
  if (std::isfinite(se) && se > 0.0) mfi_sd = se;
  if (options.noise) {
    std::mt19937_64 rng(options.noise_seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (double& m : o.mass_kg) m += 0.001 * unit(rng);
    for (auto& series : o.pressure_Pa)
      for (double& p : series) p += (0.02 * std::abs(p) + 2.0) * unit(rng);
    if (mfi && mfi_sd) mfi = *mfi + *mfi_sd * unit(rng);
  }
  fs::copy_file(options.case_file, options.output_directory / "case.prm",
                fs::copy_options::overwrite_existing);
  write_recording_files(options.output_directory, o, mfi, mfi_sd, o.jammed.value_or(false));
  nlohmann::json truth;
  truth["case"] = fs::absolute(options.case_file).string();
  truth["seed"] = options.seed;
  truth["time_step_s"] = params.integration.time_step_s;
  truth["noise"] = options.noise;
  truth["effects"] = nlohmann::json::array();
  for (const auto& [c, value] : effects)
    truth["effects"].push_back({{"name", public_name(c->name)},
                                {"candidate", c->name},
                                {"parameter", c->parameter},
                                {"value", value},
                                {"baseline_value", c->baseline}});
  write_atomically(truth_file, [&](std::ostream& out) { out << truth.dump(2) << "\n"; });
  std::cout << "silo conceal: wrote the recording " << options.output_directory.string() << " (its run in "
            << run_dir.string() << ", the truth in " << truth_file.string() << ")" << std::endl;
  return 0;
}

}  // namespace silo::app
