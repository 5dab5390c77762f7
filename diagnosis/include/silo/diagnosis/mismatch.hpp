// Locating where a rig's recording and the simulation part: per channel (flow rate, discharge
// time, each wall sensor, MFI, jam) and per window of the discharge (start-up, steady discharge,
// the last beans leaving the barrel, the end), each difference weighed against the noise of both.
//
// Windows are fractions of each discharge's own charge, read off its own mass profile, so a rig
// that flows 20 % slower is compared at the same stage of its discharge, not at the same second:
//   start-up      gate opening to 10 % discharged
//   steady        20 % to 80 % discharged (the flow rate's window, as the study's slope)
//   barrel-empty  the hopper's share of the charge left, +-5 % of the charge: the last beans
//                 leave the barrel for the hopper (the 12 % rig's short dip in rate)
//   end           95 % discharged to the last sample
// Scalars that belong to no window (MFI, jam, discharge time) are given the window "whole".
//
// The noise of a difference (measured - simulated mean) combines
//   - the simulation's own scatter: the sample sd s over its n seeds, as the scatter of one
//     discharge about the mean of many, s^2 (1/R + 1/n), with R the rig's repeats (the seeds
//     stand in for the rig's repeat-to-repeat scatter where the recording reports none);
//   - the recording's: where it reports an sd over R repeats (outcomes.csv), sd^2 / R replaces
//     s^2 / R; for a feature of a recorded series, the instrument's sample noise propagated to
//     it (the noise from the series' second differences, robustly: sigma = 1.4826 MAD / sqrt(6)).
// t = difference / sqrt(variance). The seeds' sd is itself estimated from n runs, so t is read as
// Student's t with the Welch-Satterthwaite degrees of freedom nu = (a + b)^2 (n - 1) / a^2 (a the
// seeds' share of the variance, b the recording's, known), and reported as the normal z of the same
// tail probability: with three seeds a t of 3.6 is a z of 1.8, not a significant mismatch. A mismatch is
// significant when |z| >= z_threshold and the relative difference is at least min_relative_difference. A jam
// is judged by the verdicts (a discharge jammed when at least half its runs jammed, as `silo validate` does)
// and Fisher's exact test on jammed counts (rig: repeats, simulation: seeds), one-sided p as z = Phi^-1(1 -
// p), significant when the verdicts differ and p <= jam_p_value; its noise_sd, the scale on which a fit
// weighs the jam shares, is their binomial sd with Laplace's rule, sqrt(q (1 - q) (1/R + 1/n)), q =
// (jammed + 1) / (R + n + 2) over the R repeats and n seeds. Where both jammed and the rig says when
// (a "no-flow" discharge: nothing left before the jam), when is compared too: the channel no_flow,
// the share of the discharges that jammed at the opening (at most no_flow_share of the charge out)
// against the seeds', by Fisher's exact test and weighed in the fits as the jam is. An arch at the
// opening is not one after a fifth of the charge, and when a jam comes scatters too widely (from 3 to
// 80 % of the charge over paired seeds) for a mean to tell them apart.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace silo::diagnosis {

/// One discharge as the instruments read it: the rig's recording, or one seed of the simulation.
struct Observation {
  std::vector<double> time_s;                    ///< load cell samples, time since the gate opened
  std::vector<double> mass_kg;                   ///< mass discharged at time_s
  std::vector<double> pressure_time_s;           ///< wall sensor samples, time since the gate opened
  std::vector<std::string> sensors;              ///< names of the columns of pressure_Pa
  std::vector<std::vector<double>> pressure_Pa;  ///< [sensor][sample]
  std::optional<double> mfi;
  std::optional<bool> jammed;
  /// The share of the charge discharged by the end (of a jammed discharge: before the jam); the rig's
  /// is known where it did not flow at all (0).
  std::optional<double> discharged_fraction;
  // Summary outcomes, for a recording that reports only a table (used where no profile is given).
  std::optional<double> flow_rate_kg_s;
  std::optional<double> flow_rate_sd_kg_s;
  std::optional<double> discharge_time_s;
  std::optional<double> discharge_time_sd_s;
  std::optional<double> mfi_sd;
  int repeats = 1;  ///< discharges the figures are over (a recording of several repeats)
};

struct LocateOptions {
  double z_threshold = 3.0;
  double min_relative_difference = 0.02;
  double jam_p_value = 0.05;
  /// A jam with at most this share of the charge discharged did not flow at all (no_flow): a few
  /// beans may drop before the arch closes over the orifice.
  double no_flow_share = 0.02;
  /// The hopper's share of the charge (the barrel-empty window sits at 1 - this discharged);
  /// no barrel-empty window when absent.
  std::optional<double> hopper_mass_fraction;
  /// More runs of the same seeds at other parameter values (a diagnosis's paired runs): each
  /// group's scatter about its own mean is pooled with the runs' (the seeds' variance is taken to
  /// be the same at nearby parameter values), so that the seeds' sd is known to sum (n_g - 1)
  /// degrees of freedom, not n - 1. Groups with a different seed count are welcome.
  std::vector<std::vector<Observation>> scatter_groups;
};

/// One located difference. `channel`: flow_rate, onset (when 5 % of the final reading is out),
/// discharge_time, wall_pressure_<S>, mfi, jam;
/// `window`: start-up, steady, barrel-empty, end, whole.
struct Mismatch {
  std::string channel;
  std::string window;
  double measured = 0.0;
  double simulated = 0.0;     ///< the mean over the seeds that flowed (jam: the share that jammed)
  double simulated_sd = 0.0;  ///< sample sd over the seeds (pooled with LocateOptions::scatter_groups)
  double noise_sd = 0.0;      ///< sd of the difference (both noises combined), widened for Student's t: z =
                              ///< difference / noise_sd
  double z = 0.0;
  double t = 0.0;  ///< the difference over the un-widened noise: Student's t (z is its normal equivalent)
  double degrees_of_freedom = 0.0;  ///< of t (Welch-Satterthwaite; 0 where the seeds' share is nil)
  bool significant = false;
  std::string unit;         ///< kg_s, s, Pa, or empty
  std::string description;  ///< in words, e.g. "sensor C reads 1.80x the simulation during steady discharge"
};

/// The times (since the gate opened) at which a discharge's own profile reaches each window's
/// bounds; a window whose bound the profile never reaches is absent.
struct DischargeWindow {
  std::string name;
  double begin_s = 0.0;
  double end_s = 0.0;
};
std::vector<DischargeWindow> discharge_windows(const Observation& o,
                                               const std::optional<double>& hopper_mass_fraction);

/// Least-squares slope of mass against time over [begin_s, end_s] (kg/s); empty when the window
/// holds fewer than 3 samples.
std::optional<double> flow_rate_over(const Observation& o, double begin_s, double end_s);

/// The difference of a measured feature from the simulation's, relative to the simulation's: where
/// the simulation has nothing there at all (a sensor no bean reaches, the emptied silo), any reading
/// is infinitely more (signed), and only its z can judge it; 0 where both are 0.
double relative_difference(double measured, double simulated);

/// Every comparable feature of the recording against the simulation's seeds, significant or not,
/// the largest |z| first. Channels the recording does not have are not compared; when the rig and
/// the simulation disagree on the jam, only the jam is compared (a jammed discharge has no rates).
std::vector<Mismatch> locate_mismatches(const Observation& measured,
                                        const std::vector<Observation>& simulated,
                                        const LocateOptions& options = {});

/// Robust sd of a series' sample noise from its second differences (1.4826 MAD / sqrt(6)): a
/// smooth signal's second differences are near zero, white noise's have variance 6 sigma^2.
double sample_noise_sd(const std::vector<double>& values);

/// Upper tail of the standard normal's inverse: z with P(Z > z) = p, for p in (0, 1).
double normal_quantile_upper(double p);

/// Upper tail of Student's t with `dof` degrees of freedom (> 0, not necessarily whole): P(T > t),
/// from the regularised incomplete beta function (continued fraction, Lentz's method).
double student_t_upper(double t, double dof);

}  // namespace silo::diagnosis
