// The derivative-free fit: known minima of smooth functions, bounds, the evaluation budget.
#include "silo/diagnosis/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

using namespace silo::diagnosis;

TEST(Minimise, FindsTheRosenbrockValley) {
  const auto rosenbrock = [](const std::vector<double>& x) {
    return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
  };
  FitOptions options;
  options.max_evaluations = 2000;
  options.relative_tolerance = 1e-8;
  const FitResult r = minimise(rosenbrock, {-1.0, 2.0}, {-3.0, -3.0}, {3.0, 3.0}, options);
  EXPECT_NEAR(r.parameters[0], 1.0, 1e-3);
  EXPECT_NEAR(r.parameters[1], 1.0, 2e-3);
  EXPECT_LT(r.objective, 1e-6);
  EXPECT_LE(r.evaluations, 2000);
}

TEST(Minimise, OneParameterAndAMinimumBeyondTheBoundStopsAtTheBound) {
  // chi^2 of a parameter whose best value (2.5) lies above the plausible range [0, 2].
  const auto chi2 = [](const std::vector<double>& x) { return 4.0 * (x[0] - 2.5) * (x[0] - 2.5) + 3.0; };
  const FitResult r = minimise(chi2, {0.5}, {0.0}, {2.0});
  EXPECT_NEAR(r.parameters[0], 2.0, 1e-3);
  EXPECT_NEAR(r.objective, 4.0, 1e-2);
  const FitResult inside =
      minimise([](const std::vector<double>& x) { return std::pow(x[0] - 0.7, 2); }, {0.1}, {0.0}, {2.0});
  EXPECT_NEAR(inside.parameters[0], 0.7, 3e-3);
}

TEST(Minimise, KeepsToItsBudgetAndPassesOnTheObjectivesError) {
  int calls = 0;
  FitOptions options;
  options.max_evaluations = 7;
  const FitResult r = minimise(
      [&](const std::vector<double>& x) {
        ++calls;
        return std::pow(x[0] - 1.0, 2) + std::pow(x[1] + 0.5, 2);
      },
      {0.0, 0.0}, {-2.0, -2.0}, {2.0, 2.0}, options);
  EXPECT_EQ(r.evaluations, 7);
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(r.stop_reason, "evaluation budget spent");
  EXPECT_THROW(
      minimise([](const std::vector<double>&) -> double { throw std::runtime_error("a run failed"); }, {0.0},
               {-1.0}, {1.0}),
      std::runtime_error);
  EXPECT_THROW(minimise([](const std::vector<double>&) { return 0.0; }, {0.0}, {1.0}, {1.0}),
               std::invalid_argument);
  FitOptions unknown;
  unknown.algorithm = "gradient descent";
  EXPECT_THROW(minimise([](const std::vector<double>&) { return 0.0; }, {0.0}, {0.0}, {1.0}, unknown),
               std::invalid_argument);
}

// The profile interval of a Gaussian likelihood, chi^2 = ((p - 2) / 0.5)^2 + 10, is 2 +- 1.96 x 0.5
// exactly; from evaluations every 0.25 the linear interpolation between them is within a tenth.
TEST(EvaluatedProfileInterval, OfAParabolaIsTheProfileLikelihoodsWithinItsSpacing) {
  std::vector<std::pair<double, double>> evaluations;
  for (double p = 0.0; p <= 4.0; p += 0.25) evaluations.emplace_back(p, std::pow((p - 2.0) / 0.5, 2) + 10.0);
  const auto [lo, hi] = evaluated_profile_interval(evaluations, 2.0, 10.0, 0.0, 4.0);
  EXPECT_NEAR(lo, 2.0 - 1.96 * 0.5, 0.1);
  EXPECT_NEAR(hi, 2.0 + 1.96 * 0.5, 0.1);
}

// An effect that saturates: chi^2 30 at the baseline 0, 12 from 1 on. Below the minimum the edge
// lies between 0 and 1 where the line reaches 12 + 3.84; above it nothing was ever worse, so the
// interval reaches the bound: the evaluations cannot exclude a larger value.
TEST(EvaluatedProfileInterval, OfASaturatingEffectIsOpenTowardsItsBound) {
  const std::vector<std::pair<double, double>> evaluations{
      {3.0, 12.0}, {0.0, 30.0}, {1.0, 12.1}, {2.0, 12.05}, {5.0, 12.2}};
  const auto [lo, hi] = evaluated_profile_interval(evaluations, 3.0, 12.0, 0.0, 9.0);
  EXPECT_NEAR(lo, 1.0 - (15.84 - 12.1) / (30.0 - 12.1), 1e-12);
  EXPECT_EQ(hi, 9.0);
}

// A profile with the scatter of a few seeds in it: the evaluation at 3 lies above the level, the
// one at 4 below it again, so 4 is not excluded; the edges run from the outermost evaluations
// inside the level (1 and 4) to the next ones beyond (0 and 6).
TEST(EvaluatedProfileInterval, IsNotCutShortByABumpOfTheScatter) {
  const std::vector<std::pair<double, double>> evaluations{{0.0, 30.0}, {1.0, 13.0}, {2.0, 12.0},
                                                           {3.0, 20.0}, {4.0, 14.0}, {6.0, 25.0}};
  const auto [lo, hi] = evaluated_profile_interval(evaluations, 2.0, 12.0, 0.0, 9.0);
  EXPECT_NEAR(lo, 1.0 - (15.84 - 13.0) / (30.0 - 13.0), 1e-12);
  EXPECT_NEAR(hi, 4.0 + 2.0 * (15.84 - 14.0) / (25.0 - 14.0), 1e-12);
}
