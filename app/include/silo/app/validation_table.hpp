// How `silo validate` judges one condition from its seeds: the procedure's rules for a jam, the
// flow class, the wall-pressure peak and the targets' checks (cases/validation/README.md), kept
// apart from the running of the seeds so that they can be tested on seeds made up for the purpose.
#pragma once

#include "silo/app/validate.hpp"

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace silo::app {

/// The rig's wall pressure sensors, A (in the hopper) to E (the highest in the barrel).
const std::vector<std::string>& wall_sensor_names();

/// A number as the validation's CSV files write it: every digit a double needs; empty for NaN.
std::string csv_number(double v);

/// A condition's name: "soy12_d40" for 12 % moisture through 40 mm.
std::string condition_name(int moisture_pct, int orifice_mm);

/// The mean of `v`; NaN when it is empty.
double sample_mean(const std::vector<double>& v);
/// The sample standard deviation (n - 1); NaN for fewer than two values.
double sample_sd(const std::vector<double>& v);

/// The study's reading of the mass flow index: "no-flow" when jammed, else "mass" for an MFI above
/// 0.3 and "funnel" up to it (the study calls its 60 % / 60 mm MFI of 0.30 funnel flow); "" for no
/// MFI (NaN).
std::string flow_class_of(bool jammed, double mfi);

/// A run's MFI, v_wall / v_center, or NaN where the marker layer measured nothing: no marker in a
/// class, or no descent at the centre (the marker layer's own ratio is then 0, which is not funnel
/// flow but no measurement).
double marker_mfi(double v_wall_m_s, double v_center_m_s, double markers_wall, double markers_center);

/// One seed of one condition as `silo dem` ended it (its dem/summary.json and sensor files).
struct SeedOutcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool finished = false;              ///< summary.json written by a run that exited cleanly
  bool jammed = false;                ///< flow stopped with more than the residue left
  bool emptied = false;               ///< the charge left (but for the deck's Empty fraction)
  bool stopped_with_residue = false;  ///< flow stopped with a residue of a few beans: emptied
  double charge_kg = nan;
  /// Beans went over the brim while pouring: the silo was full (the rig's fill height) with
  /// whatever of the deck's Fill mass it held.
  bool brim_full = false;
  double flow_rate_kg_s = nan;
  double discharge_time_s = nan;
  double mfi = nan;  ///< marker_mfi: NaN where the marker layer measured nothing
  /// Each sensor's mean normal pressure over the middle half of the discharge, Pa.
  std::array<double, 5> sensor_mean_Pa{nan, nan, nan, nan, nan};
  std::string peak_sensor;  ///< the sensor with the highest of those means

  bool flowed() const { return finished && !jammed; }
  /// Still flowing when the deck's Maximum discharge time ended the run: its discharge time is
  /// the limit, not the charge's.
  bool time_limited() const { return flowed() && !emptied && !stopped_with_residue; }
};

/// The seeds of one condition combined (means and sample sd over the seeds that flowed).
struct ConditionOutcome {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  unsigned int runs = 0, finished = 0, jams = 0;
  unsigned int time_limited = 0;  ///< flowing seeds ended by the time limit
  unsigned int mfi_seeds = 0;     ///< flowing seeds whose marker layer measured an MFI
  // (time_limited, mfi_seeds and peak_votes count the flowing seeds, of a jammed condition too)
  /// The procedure's jam: at least half the finished seeds jammed. A jammed condition has no flow
  /// rate, discharge time, MFI or peak sensor (its flowing minority's are in runs.csv).
  bool jammed = false;
  double charge_kg = nan;
  double flow_rate = nan, flow_rate_sd = nan;
  double discharge_time = nan, discharge_time_sd = nan;  ///< NaN when a flowing seed hit the time limit
  bool discharge_time_scaled = false;  ///< a reduced charge: the study's charge at the simulated rate
  bool study_charge = false;           ///< the runs' charge is the study's (within 5 %)
  /// Short of the study's charge only because the silo was full to the brim (every finished seed
  /// spilled while pouring): the rig's fill height, so its MFI and peak sensor are judged.
  bool brim_full = false;
  double mfi = nan, mfi_sd = nan;
  std::string flow_class;
  /// The sensor with the highest pressure over the middle half of the discharge, averaged over the
  /// flowing seeds (not a vote, which two seeds can tie).
  std::string peak_sensor;
  std::string
      peak_votes;  ///< each flowing seed's own peak sensor counted, e.g. "A:2 B:1" (no comma: a CSV field)
  double flow_rate_error = nan, discharge_time_error = nan;  ///< (simulated - measured) / measured
  std::string check_flow, check_jam, check_mfi, check_peak;  ///< "pass", "fail" or "n/a (...)"
};

/// Combines the seeds of one condition (finished or not) whose deck's Fill mass is
/// `study_charge_kg`, and checks them against `measured` (null for a prediction): flow rate and
/// discharge time within 10 %, the jam, the MFI's side of 0.3 (its flow class) and nearness (two
/// measured sd), the peak sensor.
ConditionOutcome combine_seeds(const std::vector<SeedOutcome>& seeds, double study_charge_kg,
                               const MeasuredOutcome* measured);

/// predictions.csv's header: the study's columns.
extern const char* const predictions_header;

/// One condition's row of predictions.csv (its study columns), from its combined seeds.
std::string prediction_row(int moisture_pct, int orifice_mm, const ConditionOutcome& x);

/// What a run does to predictions.csv, which is written once (merge_predictions).
struct PredictionsMerge {
  bool earlier_readable = true;      ///< the earlier text was a predictions table of this header
  bool file_changes = false;         ///< predictions.csv is to be (re)written with `file_text`
  std::string file_text;             ///< the merged table
  std::vector<std::string> changed;  ///< conditions ("soy20_d40") whose earlier row differs from this run's
};

/// Merges this run's rows (by moisture and orifice; an empty row: the condition has a failed run,
/// no prediction) into an earlier predictions.csv's text ("" when there is none). The earlier rows
/// of conditions this run did not include are kept as they are, and conditions new to the table are
/// added. An earlier row that this run would change is kept and its condition named in `changed`;
/// with `replace` (--force) this run's rows take the places of its conditions' earlier rows
/// instead (a failed condition's row is dropped). An earlier text that is not a predictions table
/// is left alone, unless `replace`. Line ends (CR LF) and blank lines of the earlier text do not
/// count; `file_changes` is false when the table would say the same.
PredictionsMerge merge_predictions(const std::string& earlier,
                                   const std::map<std::pair<int, int>, std::string>& rows, bool replace);

}  // namespace silo::app
