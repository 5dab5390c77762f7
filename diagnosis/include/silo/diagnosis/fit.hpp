// The derivative-free fit of a candidate's parameters: NLopt's BOBYQA (Powell 2009), a bounded
// quadratic-model method that needs no gradient, which the DEM cannot give. The objective is
// chi^2 of the located features, from simulations with common random numbers (the same seeds at
// every parameter value), so it is a deterministic function of the parameters.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace silo::diagnosis {

struct FitOptions {
  int max_evaluations = 40;          ///< each one is a set of simulations: the budget
  double relative_tolerance = 1e-3;  ///< on the parameters, relative to the bounds' span
  std::string algorithm = "bobyqa";  ///< bobyqa, cobyla or neldermead (NLopt's LN_ methods)
};

struct FitResult {
  std::vector<double> parameters;
  double objective = 0.0;
  int evaluations = 0;
  std::string stop_reason;  ///< NLopt's, in words
};

/// Minimises f over the box [lower, upper] from x0 (clamped into the box). Throws
/// std::invalid_argument for mismatched sizes, an empty box or an unknown algorithm; an objective
/// that throws ends the fit with that exception.
FitResult minimise(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                   const std::vector<double>& lower, const std::vector<double>& upper,
                   const FitOptions& options = {});

/// The 95 % interval of a one-parameter fit from the evaluations (value, chi^2) it made: on each
/// side of the minimum chi2_min at `best`, out to the outermost evaluation whose chi^2 is within
/// 3.84 of the minimum, then along the line to the next evaluation beyond it to where it crosses
/// that level; a side with no evaluation beyond reaches its bound (low or high), since the
/// evaluations made cannot exclude it. The outermost, not the nearest: chi^2 of a few seeds has a
/// scatter of its own, and a value whose evaluation lies inside the level is not excluded by a
/// nearer one that lies above it. Coarse, but, unlike a parabola through the evaluations nearest
/// the minimum, it cannot be narrowed by such a bump, nor by a profile that flattens away from the
/// minimum (capillary cohesion saturates with its liquid volume).
std::pair<double, double> evaluated_profile_interval(std::vector<std::pair<double, double>> evaluations,
                                                     double best, double chi2_min, double low, double high);

}  // namespace silo::diagnosis
