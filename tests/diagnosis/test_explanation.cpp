// The explanation's selection rules on a synthetic linear world: known signatures, a residual
// made of one of them (or of none, or of something else) plus unit noise, and the verdict that
// each must give.
#include "silo/diagnosis/explanation.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace silo::diagnosis;

namespace {

constexpr int n_features = 24;

Eigen::VectorXd random_vector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd v(n_features);
  for (int i = 0; i < n_features; ++i) v[i] = scale * unit(rng);
  return v;
}

/// Four candidates with distinct signatures (each moves the features by about 3 noise sd per
/// feature at its probe), and a recording made of `truth` plus unit noise.
struct World {
  std::vector<CandidateSignature> candidates;
  FeatureSet features;

  World() {
    std::mt19937_64 rng(11);
    candidates = {
        {"cohesion", CandidateKind::physics, "liquid bridge volume, m3", 0.0, 1e-10, 0.0, 1e-8,
         random_vector(rng, 3.0)},
        {"load_cell", CandidateKind::instrument, "drop height, m", 0.0, 0.2, 0.0, 1.0,
         random_vector(rng, 3.0)},
        {"pp_friction", CandidateKind::recalibration, "bean-on-bean friction", 0.3, 0.36, 0.0, 1.5,
         random_vector(rng, 3.0)},
        {"density", CandidateKind::recalibration, "bean density, kg/m3", 893.0, 938.0, 500.0, 1500.0,
         random_vector(rng, 3.0)},
    };
    features.baseline = random_vector(rng, 10.0);
    features.noise_sd = Eigen::VectorXd::Ones(n_features);
    for (int i = 0; i < n_features; ++i) features.keys.push_back("feature" + std::to_string(i));
  }
  /// The recording: baseline + truth + unit noise (its own seed).
  void record(const Eigen::VectorXd& truth, unsigned seed) {
    std::mt19937_64 rng(seed);
    features.measured = features.baseline + truth + random_vector(rng, 1.0);
  }
  const Eigen::VectorXd& shift(const std::string& name) const {
    for (const auto& c : candidates)
      if (c.name == name) return c.shift;
    throw std::logic_error(name);
  }
};

}  // namespace

TEST(ChiSquareQuantile, MatchesTabulatedValues) {
  EXPECT_NEAR(chi_square_quantile(0.99, 10), 23.209, 0.01 * 23.209);
  EXPECT_NEAR(chi_square_quantile(0.99, 30), 50.892, 0.005 * 50.892);
  EXPECT_NEAR(chi_square_quantile(0.95, 5), 11.070, 0.01 * 11.070);
  EXPECT_DOUBLE_EQ(bic(12.0, 2, 20), 12.0 + 2.0 * std::log(20.0));
}

TEST(Explain, NoEffectIsNoMissingPhysics) {
  World w;
  w.record(Eigen::VectorXd::Zero(n_features), 1);
  const Explanation e = explain(w.features, w.candidates, false);
  EXPECT_EQ(e.verdict, "no-missing-physics");
  EXPECT_TRUE(e.accepted.empty());
}

TEST(Explain, AConcealedPhysicsEffectIsNamedWithItsParameter) {
  World w;
  w.record(2.0 * w.shift("cohesion"), 2);  // twice the probe's effect: V = 2e-10 m3
  const Explanation e = explain(w.features, w.candidates, true);
  ASSERT_EQ(e.verdict, "missing-physics");
  ASSERT_EQ(e.accepted.size(), 1u);
  EXPECT_EQ(e.accepted[0].name, "cohesion");
  EXPECT_NEAR(e.accepted[0].values[0], 2e-10, e.accepted[0].half_interval[0]);
  EXPECT_LT(e.accepted[0].half_interval[0], 0.2e-10);
  EXPECT_EQ(e.candidates.front().name, "cohesion");  // ranked first
  EXPECT_LT(e.chi2_after, 0.2 * e.chi2_before);
  EXPECT_TRUE(e.rivals.empty());
}

TEST(Explain, AnInstrumentEffectIsBlamedOnTheInstrument) {
  World w;
  w.record(1.5 * w.shift("load_cell"), 3);
  const Explanation e = explain(w.features, w.candidates, true);
  ASSERT_EQ(e.verdict, "missing-physics");
  EXPECT_EQ(e.accepted[0].name, "load_cell");
  EXPECT_EQ(e.accepted[0].kind, CandidateKind::instrument);
}

TEST(Explain, AParameterErrorIsRecalibrationNotNewPhysics) {
  World w;
  w.record(1.0 * w.shift("density"), 4);  // a 5 % density error
  const Explanation e = explain(w.features, w.candidates, true);
  ASSERT_EQ(e.verdict, "recalibrate");
  EXPECT_EQ(e.recalibrate, std::vector<std::string>{"density"});
  EXPECT_TRUE(e.accepted.empty());
  ASSERT_EQ(e.recalibration.values.size(), 1u);  // the subset of one parameter won
  EXPECT_NEAR(e.recalibration.values[0], 938.0, e.recalibration.half_interval[0]);
  EXPECT_TRUE(e.rivals.empty());  // distinct signatures: no other model comes near
}

TEST(Explain, ACandidateThatMimicsARetuningIsNotNamed) {
  World w;
  // Cohesion's signature made nearly that of the friction: a friction error must not be read as
  // cohesion, even though cohesion alone fits it too.
  for (auto& c : w.candidates)
    if (c.name == "cohesion") c.shift = w.shift("pp_friction") * 1.02;
  w.record(1.2 * w.shift("pp_friction"), 5);
  const Explanation e = explain(w.features, w.candidates, true);
  EXPECT_EQ(e.verdict, "recalibrate");
  EXPECT_EQ(e.recalibrate, std::vector<std::string>{"pp_friction"});
  // ... but the user is told that cohesion explains it as well: the recordings cannot tell them apart.
  ASSERT_EQ(e.rivals.size(), 1u);
  EXPECT_EQ(e.rivals[0].name, "cohesion");
  EXPECT_LT(std::abs(e.rivals[0].bic - e.recalibration.bic), SelectionOptions{}.bic_margin);
}

TEST(Decide, ARivalMustExplainWhatWasLocatedNotOnlyTheNoise) {
  // density1260's case: the re-tuning of density takes chi2 from 41.1 to 24.0 over 22 features; a
  // sensor's drift fitted to a channel where nothing was located takes it to 32.9, within the margin
  // of the re-tuning's BIC but not by the margin below the baseline's: no rival. A cohesion that
  // fits as well as the re-tuning is one.
  const auto fit = [](const char* name, CandidateKind kind, double chi2) {
    ModelFit f;
    f.name = name;
    f.kind = kind;
    f.parameters = {name};
    f.values = {1.0};
    f.half_interval = {0.1};
    f.clear_of_baseline = {true};
    f.chi2 = chi2;
    f.bic = bic(chi2, 1, 22);
    f.plausible = true;
    f.within_noise = chi2 <= chi_square_quantile(0.99, 21);
    return f;
  };
  const ModelFit retune = fit("density", CandidateKind::recalibration, 24.0);
  const ModelFit drift = fit("pressure_sensor", CandidateKind::instrument, 32.9);
  const ModelFit cohesion = fit("cohesion", CandidateKind::physics, 25.0);
  ASSERT_LT(drift.bic, retune.bic + SelectionOptions{}.bic_margin);  // within the margin of the named
  const Explanation alone = decide(41.1, 22, true, {drift}, retune);
  EXPECT_EQ(alone.verdict, "recalibrate");
  EXPECT_TRUE(alone.rivals.empty());
  const Explanation both = decide(41.1, 22, true, {drift, cohesion}, retune);
  EXPECT_EQ(both.verdict, "recalibrate");
  ASSERT_EQ(both.rivals.size(), 1u);
  EXPECT_EQ(both.rivals[0].name, "cohesion");
}

TEST(Explain, AnEffectNoCandidateHasIsUnexplained) {
  World w;
  std::mt19937_64 rng(99);
  w.record(random_vector(rng, 3.0), 6);
  const Explanation e = explain(w.features, w.candidates, true);
  EXPECT_EQ(e.verdict, "unexplained");
  EXPECT_TRUE(e.accepted.empty());
}

TEST(Explain, AnImplausibleParameterIsNotAccepted) {
  World w;
  w.record(-2.0 * w.shift("cohesion"), 7);  // a negative liquid volume would fit
  const Explanation e = explain(w.features, w.candidates, true);
  EXPECT_NE(e.verdict, "missing-physics");
  ASSERT_FALSE(e.candidates.empty());
  EXPECT_EQ(e.candidates.front().name, "cohesion");
  EXPECT_FALSE(e.candidates.front().plausible);
}
