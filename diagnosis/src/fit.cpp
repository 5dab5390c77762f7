#include "silo/diagnosis/fit.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <exception>
#include <limits>
#include <stdexcept>

namespace silo::diagnosis {

namespace {

struct Objective {
  const std::function<double(const std::vector<double>&)>* f = nullptr;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  std::exception_ptr error;
};

double call(unsigned n, const double* x, double* gradient, void* data) {
  (void)gradient;  // derivative-free methods ask for none
  auto& o = *static_cast<Objective*>(data);
  std::vector<double> point(x, x + n);
  double value = 0.0;
  try {
    value = (*o.f)(point);
  } catch (...) {
    o.error = std::current_exception();
    throw nlopt::forced_stop();
  }
  ++o.evaluations;
  if (value < o.best) {
    o.best = value;
    o.best_x = point;
  }
  return value;
}

const char* reason(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "converged";
    case nlopt::STOPVAL_REACHED:
      return "objective reached its stop value";
    case nlopt::FTOL_REACHED:
      return "objective converged (relative tolerance)";
    case nlopt::XTOL_REACHED:
      return "parameters converged (relative tolerance)";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget spent";
    case nlopt::MAXTIME_REACHED:
      return "time budget spent";
    default:
      return "stopped";
  }
}

}  // namespace

FitResult minimise(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                   const std::vector<double>& lower, const std::vector<double>& upper,
                   const FitOptions& options) {
  const std::size_t n = x0.size();
  if (n == 0 || lower.size() != n || upper.size() != n)
    throw std::invalid_argument("minimise: the start and the bounds differ in size (or are empty)");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(lower[i] < upper[i]))
      throw std::invalid_argument("minimise: an empty box in parameter " + std::to_string(i));
    x0[i] = std::clamp(x0[i], lower[i], upper[i]);
  }
  nlopt::algorithm algorithm;
  if (options.algorithm == "bobyqa")
    algorithm = n == 1 ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA;  // BOBYQA needs two or more parameters
  else if (options.algorithm == "cobyla")
    algorithm = nlopt::LN_COBYLA;
  else if (options.algorithm == "neldermead")
    algorithm = nlopt::LN_NELDERMEAD;
  else
    throw std::invalid_argument("minimise: unknown algorithm '" + options.algorithm +
                                "' (bobyqa, cobyla, neldermead)");
  nlopt::opt opt(algorithm, unsigned(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_maxeval(options.max_evaluations);
  std::vector<double> tolerance(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    tolerance[i] = options.relative_tolerance * (upper[i] - lower[i]);
    step[i] = 0.25 * (upper[i] - lower[i]);
  }
  opt.set_xtol_abs(tolerance);
  opt.set_initial_step(step);
  Objective objective;
  objective.f = &f;
  opt.set_min_objective(call, &objective);
  FitResult result;
  double value = 0.0;
  try {
    result.stop_reason = reason(opt.optimize(x0, value));
  } catch (const nlopt::forced_stop&) {
    if (objective.error) std::rethrow_exception(objective.error);
    result.stop_reason = "stopped";
  } catch (const nlopt::roundoff_limited&) {
    result.stop_reason = "limited by round-off";
  }
  if (objective.error) std::rethrow_exception(objective.error);
  result.parameters = objective.best_x.empty() ? x0 : objective.best_x;
  result.objective = objective.best;
  result.evaluations = objective.evaluations;
  return result;
}

std::pair<double, double> evaluated_profile_interval(std::vector<std::pair<double, double>> evaluations,
                                                     double best, double chi2_min, double low, double high) {
  const double level = chi2_min + 3.84;
  std::sort(evaluations.begin(), evaluations.end());
  // On each side of the minimum, the outermost evaluation at or below the level, then the line to
  // the next one beyond it (above the level); none beyond: the bound.
  auto edge = [&](bool upward) {
    std::vector<std::pair<double, double>> side;
    for (const auto& e : evaluations)
      if (upward ? e.first > best : e.first < best) side.push_back(e);
    if (!upward) std::reverse(side.begin(), side.end());  // outward from the minimum
    double inside = best, inside_chi2 = chi2_min;
    std::size_t beyond = 0;  // the first evaluation past the outermost one at or below the level
    for (std::size_t i = 0; i < side.size(); ++i)
      if (side[i].second <= level) {
        inside = side[i].first;
        inside_chi2 = side[i].second;
        beyond = i + 1;
      }
    if (beyond >= side.size()) return upward ? high : low;
    const auto& out = side[beyond];
    const double t = (level - inside_chi2) / (out.second - inside_chi2);
    return inside + std::clamp(t, 0.0, 1.0) * (out.first - inside);
  };
  return {edge(false), edge(true)};
}

}  // namespace silo::diagnosis
