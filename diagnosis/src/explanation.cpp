#include "silo/diagnosis/explanation.hpp"

#include "silo/diagnosis/mismatch.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace silo::diagnosis {

const char* to_string(CandidateKind kind) {
  switch (kind) {
    case CandidateKind::physics:
      return "physics";
    case CandidateKind::instrument:
      return "instrument";
    case CandidateKind::recalibration:
      return "recalibration";
  }
  return "?";
}

double bic(double chi2, std::size_t parameters, std::size_t n_features) {
  return chi2 + double(parameters) * std::log(double(std::max<std::size_t>(n_features, 1)));
}

double chi_square_quantile(double q, std::size_t dof) {
  if (dof == 0) return 0.0;
  // Wilson-Hilferty: (X / k)^(1/3) is nearly normal with mean 1 - 2 / (9k) and variance 2 / (9k).
  const double k = double(dof);
  const double z = normal_quantile_upper(1.0 - q);
  const double c = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

namespace {

/// Fits the signatures (columns of S, in noise units) to the residual r: a* and its covariance.
ModelFit fit_linear(const std::string& name, CandidateKind kind,
                    const std::vector<const CandidateSignature*>& members, const Eigen::VectorXd& r,
                    const Eigen::VectorXd& sigma, std::size_t n, const SelectionOptions& options) {
  const auto k = Eigen::Index(members.size());
  Eigen::MatrixXd s(r.size(), k);
  for (Eigen::Index j = 0; j < k; ++j) s.col(j) = members[std::size_t(j)]->shift.cwiseQuotient(sigma);
  ModelFit fit;
  fit.name = name;
  fit.kind = kind;
  // Normal equations through a rank-revealing decomposition: a signature that moves nothing (or
  // two that move the same) is not fitted, its value stays at the baseline.
  const Eigen::MatrixXd normal = s.transpose() * s;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(normal);
  const Eigen::VectorXd a = cod.solve(s.transpose() * r);
  const Eigen::MatrixXd covariance = cod.pseudoInverse();
  fit.chi2 = (r - s * a).squaredNorm();
  fit.bic = bic(fit.chi2, std::size_t(k), n);
  for (Eigen::Index j = 0; j < k; ++j) {
    const CandidateSignature& c = *members[std::size_t(j)];
    const double step = c.probe_value - c.baseline_value;
    const double value = c.baseline_value + a[j] * step;
    const double half = 1.96 * std::sqrt(std::max(covariance(j, j), 0.0)) * std::abs(step);
    fit.parameters.push_back(c.name);
    fit.values.push_back(value);
    fit.half_interval.push_back(half);
    const bool in_range = value >= c.plausible_low && value <= c.plausible_high;
    const bool clear = std::abs(value - c.baseline_value) > half && covariance(j, j) > 0.0;
    fit.clear_of_baseline.push_back(clear);
    fit.plausible = fit.plausible && in_range && (kind == CandidateKind::recalibration || clear);
  }
  fit.within_noise =
      fit.chi2 <= chi_square_quantile(options.noise_quantile, n > std::size_t(k) ? n - std::size_t(k) : 1);
  return fit;
}

/// The candidates other than `named`, plausible and within the noise, whose BIC is within the
/// margin of its (candidates sorted by BIC).
std::vector<ModelFit> rivals_of(const ModelFit& named, const std::vector<ModelFit>& candidates,
                                double bic_before, const SelectionOptions& options) {
  std::vector<ModelFit> rivals;
  // A rival could have been named in the named one's place: it beats the baseline by the margin
  // itself. One that only fits the noise of a channel nothing was located in (a drift of a sensor
  // no bean loads) comes within the margin of the named one without explaining what was located.
  for (const ModelFit& c : candidates)
    if (c.name != named.name && c.plausible && c.within_noise && c.bic < named.bic + options.bic_margin &&
        c.bic <= bic_before - options.bic_margin)
      rivals.push_back(c);
  return rivals;
}

}  // namespace

Explanation decide(double chi2_before, std::size_t n_features, bool significant_mismatch,
                   std::vector<ModelFit> candidates, const ModelFit& recalibration,
                   const SelectionOptions& options) {
  Explanation e;
  e.chi2_before = chi2_before;
  e.bic_before = bic(chi2_before, 0, n_features);
  e.significant_mismatch = significant_mismatch;
  e.chi2_after = chi2_before;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const ModelFit& a, const ModelFit& b) { return a.bic < b.bic; });
  e.candidates = candidates;
  e.recalibration = recalibration;
  const bool baseline_within_noise =
      chi2_before <= chi_square_quantile(options.noise_quantile, std::max<std::size_t>(n_features, 1));
  if (!significant_mismatch && baseline_within_noise) {
    e.verdict = "no-missing-physics";
    return e;
  }
  const bool has_recalibration = !recalibration.name.empty();
  const double recalibration_bic = has_recalibration ? recalibration.bic : e.bic_before;
  // The best candidate that beats the baseline and the re-tuning by the margin, plausibly and
  // within the noise.
  for (const ModelFit& c : e.candidates) {
    if (c.bic > e.bic_before - options.bic_margin || c.bic > recalibration_bic - options.bic_margin) break;
    if (c.plausible && c.within_noise) {
      e.verdict = "missing-physics";
      e.accepted.push_back(c);
      e.chi2_after = c.chi2;
      e.rivals = rivals_of(c, e.candidates, e.bic_before, options);
      return e;
    }
  }
  // No candidate by the margin: the re-tuning, if it explains the residual and no candidate does
  // better than it by the margin.
  const bool candidate_rivals =
      !e.candidates.empty() && e.candidates.front().bic <= recalibration_bic - options.bic_margin;
  if (has_recalibration && !candidate_rivals && recalibration.bic <= e.bic_before - options.bic_margin &&
      recalibration.within_noise && recalibration.plausible) {
    e.verdict = "recalibrate";
    for (std::size_t j = 0; j < recalibration.parameters.size(); ++j)
      if (recalibration.clear_of_baseline[j]) e.recalibrate.push_back(recalibration.parameters[j]);
    if (e.recalibrate.empty()) e.recalibrate = recalibration.parameters;
    e.chi2_after = recalibration.chi2;
    e.rivals = rivals_of(recalibration, e.candidates, e.bic_before, options);
    return e;
  }
  e.verdict = "unexplained";
  return e;
}

Explanation explain(const FeatureSet& features, const std::vector<CandidateSignature>& candidates,
                    bool significant_mismatch, const SelectionOptions& options) {
  const auto n = features.measured.size();
  if (features.baseline.size() != n || features.noise_sd.size() != n ||
      Eigen::Index(features.keys.size()) != n)
    throw std::invalid_argument("explain: the feature vectors differ in length");
  if ((features.noise_sd.array() <= 0.0).any())
    throw std::invalid_argument("explain: a feature has no noise sd");
  for (const auto& c : candidates) {
    if (c.shift.size() != n)
      throw std::invalid_argument("explain: the signature of " + c.name + " has another length");
    if (c.probe_value == c.baseline_value)
      throw std::invalid_argument("explain: the probe of " + c.name + " is its baseline value");
  }
  const Eigen::VectorXd r = (features.measured - features.baseline).cwiseQuotient(features.noise_sd);
  std::vector<ModelFit> alone;
  std::vector<const CandidateSignature*> recalibration_members;
  for (const auto& c : candidates) {
    if (c.kind == CandidateKind::recalibration) {
      recalibration_members.push_back(&c);
      continue;
    }
    alone.push_back(fit_linear(c.name, c.kind, {&c}, r, features.noise_sd, std::size_t(n), options));
  }
  // The re-tuning: every non-empty subset of the existing parameters, the lowest BIC kept.
  ModelFit recalibration;
  const std::size_t k = recalibration_members.size();
  if (k > 12) throw std::invalid_argument("explain: more than 12 recalibration parameters");
  for (std::size_t subset = 1; subset < (std::size_t(1) << k); ++subset) {
    std::vector<const CandidateSignature*> members;
    for (std::size_t j = 0; j < k; ++j)
      if (subset & (std::size_t(1) << j)) members.push_back(recalibration_members[j]);
    ModelFit fit = fit_linear("recalibrate", CandidateKind::recalibration, members, r, features.noise_sd,
                              std::size_t(n), options);
    if (recalibration.name.empty() || fit.bic < recalibration.bic) recalibration = std::move(fit);
  }
  return decide(r.squaredNorm(), std::size_t(n), significant_mismatch, std::move(alone), recalibration,
                options);
}

}  // namespace silo::diagnosis
