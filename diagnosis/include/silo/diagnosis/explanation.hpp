// Explaining located mismatches: which candidate physics (or instrument, or re-tuned existing
// parameter) accounts for the residual between a recording and the baseline simulation, judged by
// a stated model-selection criterion.
//
// The features are the located channels and windows (mismatch.hpp), each with its combined noise
// sd sigma_i. The residual in noise units is r_i = (measured_i - baseline_i) / sigma_i, and the
// baseline's misfit chi^2_0 = |r|^2.
//
// A candidate's signature is what switching it on does to the features: paired simulations (the
// same seeds, so the seeds' scatter cancels) at a probe value of its parameter, s_i = (probe_i -
// baseline_i) / sigma_i. Linearised, the features at parameter p are baseline + a s with
// a = (p - p_0) / (p_probe - p_0), and the best a is the weighted least-squares one:
//   a* = (s . r) / (s . s),  chi^2 = |r - a* s|^2,  sd(a*) = 1 / |s|.
// Existing parameters (recalibration) are fitted jointly, a* = (S^T S)^-1 S^T r over their
// signatures, since a plain re-tuning may move several at once: every subset of them, the one of
// lowest BIC kept (so a re-tuning of one parameter does not pay for the others).
//
// The criterion is the Bayesian information criterion of the fit with k parameters over N
// features, BIC = chi^2 + k ln N (Schwarz 1978; the noise is known, so chi^2 is -2 ln L up to a
// constant). A model is preferred over another when its BIC is lower by at least `bic_margin`
// (default 10, "very strong" on the scale of Kass and Raftery 1995). The verdict:
//   no-missing-physics  no located mismatch is significant and chi^2_0 is within the noise;
//   recalibrate         the joint re-tuning of existing parameters is the best model, by the margin
//                       over the baseline, and leaves a misfit within the noise;
//   missing-physics     a candidate (physics or an instrument) is the best model, by the margin over
//                       both the baseline and the re-tuning, with its parameter inside its plausible
//                       range and its interval clear of zero, and leaves a misfit within the noise;
//   unexplained         anything else: no cause is named.
// With a recalibrate or missing-physics verdict go its rivals: the other models, plausible and
// within the noise, that beat the baseline by the margin themselves and whose BIC is within the
// margin of the one named. The criterion prefers none of
// them to it, nor it to them, by the margin: the recordings cannot tell them apart (a concealed
// capillary cohesion and a re-tuned bean-bean friction, which on a reduced case both only slow the
// flow, are such a pair), and a user is told so rather than left with the one name.
// "Within the noise" is chi^2 at most the 99 % quantile of chi^2 with N - k degrees of freedom.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace silo::diagnosis {

enum class CandidateKind { physics, instrument, recalibration };

const char* to_string(CandidateKind kind);

/// One candidate and its paired-simulation signature.
struct CandidateSignature {
  std::string name;  ///< a stable identifier: cohesion, pp_friction, load_cell, density, ...
  CandidateKind kind = CandidateKind::physics;
  std::string parameter;        ///< what its parameter is, with its unit (e.g. "liquid bridge volume, m3")
  double baseline_value = 0.0;  ///< p_0: the baseline's value (0 for an add-on)
  double probe_value = 0.0;     ///< the value of the paired simulation
  double plausible_low = 0.0;   ///< the physically plausible range of the parameter
  double plausible_high = 0.0;
  Eigen::VectorXd shift;  ///< probe features - baseline features, per feature (not yet in noise units)
};

/// The features compared: the recording's, the baseline's, and the sd of their difference.
struct FeatureSet {
  std::vector<std::string> keys;  ///< "channel/window", as located
  Eigen::VectorXd measured, baseline, noise_sd;
};

/// One model fitted to the residual: a candidate alone, or the joint re-tuning.
struct ModelFit {
  std::string name;  ///< the candidate, or "recalibrate" for the joint re-tuning
  CandidateKind kind = CandidateKind::physics;
  std::vector<std::string> parameters;  ///< the candidates' names whose parameters it fits
  std::vector<double> values;           ///< the fitted parameter values
  std::vector<double> half_interval;    ///< 1.96 sd of each (the linearised 95 % interval)
  /// A refitted model's 95 % interval where it was found from the misfit itself (the profile
  /// chi^2 <= min + 3.84, or the parabola through the fit's evaluations): may be asymmetric.
  /// Empty: value -+ half_interval.
  std::vector<double> interval_low, interval_high;
  std::vector<bool> clear_of_baseline;  ///< each value's interval excludes the baseline value
  double chi2 = 0.0;
  double bic = 0.0;
  /// Every value in its plausible range; for a candidate alone also its interval clear of the
  /// baseline value (a re-tuning names only its parameters that are).
  bool plausible = true;
  bool within_noise = false;  ///< chi2 at most the 99 % chi-square quantile
};

struct SelectionOptions {
  double bic_margin = 10.0;
  double noise_quantile = 0.99;
};

struct Explanation {
  std::string verdict;  ///< no-missing-physics, recalibrate, missing-physics, unexplained
  double chi2_before = 0.0;
  double bic_before = 0.0;
  bool significant_mismatch = false;
  std::vector<ModelFit> candidates;      ///< every physics and instrument candidate alone, best BIC first
  ModelFit recalibration;                ///< the joint re-tuning (empty name when there is none)
  std::vector<ModelFit> accepted;        ///< the accepted candidate (missing-physics), or none
  std::vector<std::string> recalibrate;  ///< the parameters to re-tune (recalibrate)
  double chi2_after = 0.0;               ///< of the accepted model, or of the baseline
  /// The models as good as the one named, within the margin (recalibrate or missing-physics only),
  /// best BIC first: physics and instrument candidates, or the re-tuning ("recalibrate").
  std::vector<ModelFit> rivals;
};

/// Fits every candidate alone and the recalibration candidates jointly (linearised, above) and
/// returns the verdict. `significant_mismatch` is what the locator said (any significant mismatch).
Explanation explain(const FeatureSet& features, const std::vector<CandidateSignature>& candidates,
                    bool significant_mismatch, const SelectionOptions& options = {});

/// Decides the verdict from fitted models (the linearised ones of explain, or ones refitted on
/// simulations): the rules of the header. `candidates` sorted or not; `recalibration` may be empty.
Explanation decide(double chi2_before, std::size_t n_features, bool significant_mismatch,
                   std::vector<ModelFit> candidates, const ModelFit& recalibration,
                   const SelectionOptions& options = {});

/// BIC = chi2 + k ln N.
double bic(double chi2, std::size_t parameters, std::size_t n_features);

/// The q quantile of chi-square with `dof` degrees of freedom (Wilson and Hilferty 1931: within
/// 1 % of the exact value from 3 degrees of freedom up); dof 0 gives 0.
double chi_square_quantile(double q, std::size_t dof);

}  // namespace silo::diagnosis
