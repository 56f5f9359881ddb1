// The positive control of the learning machinery (configs/synthetic.yaml): the same explore, fit,
// plan, gate, evaluate and diagnostics path as the paper's experiment, on the synthetic world whose
// behaviours have a known per-step KL. Where KL x window is large the gates must identify the
// behaviour (>= 95% of steps) and the oracle must beat every fixed module (the behaviours need
// different actions); where KL is 0 they must sit at chance. And the identifiability ceiling must
// find the closed-form KL and mutual information from the simulated transitions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bench/experiment/ceiling.h"
#include "bench/experiment/experiment.h"
#include "sim/synthetic_world.h"
#include "tests/bench/experiment/agent_runs.h"

namespace mmrl::bench {
namespace {

using test::Accuracy;
using test::Agent;
using test::Rate;

const std::string kConfig = std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml";

ExperimentConfig Synthetic(std::vector<std::string> overrides) {
  overrides.push_back("learn.seeds=3");
  overrides.push_back("eval.trials=300");
  return LoadExperimentConfig(kConfig, overrides);
}

const char* kGates[] = {"multi-module", "likelihood-gate", "filter-gate"};
const char* kFixed[] = {"fixed-stop", "fixed-left", "fixed-right"};

TEST(PositiveControl, GatesIdentifyAndTheOracleWinsWhereTheBehavioursDiffer) {
  const ExperimentResult r = RunExperiment(Synthetic({}), kConfig, {0, false});
  ASSERT_EQ(r.seeds.size(), 3u);
  for (const auto& seed : r.seeds) {
    for (const char* gate : kGates) {
      EXPECT_GE(Accuracy(Agent(seed, gate)), 0.95) << gate << " on learning seed " << seed.index;
    }
    const double oracle = Rate(Agent(seed, "oracle"));
    for (const char* fixed : kFixed) {
      EXPECT_GT(oracle - Rate(Agent(seed, fixed)), 0.15) << fixed << " on learning seed " << seed.index;
    }
    EXPECT_GT(Rate(Agent(seed, "multi-module")) - Rate(Agent(seed, "shuffled-gate")), 0.15);
    EXPECT_GT(Rate(Agent(seed, "multi-module")) - Rate(Agent(seed, "one-module")), 0.15);
    EXPECT_NEAR(Accuracy(Agent(seed, "shuffled-gate")), 1.0 / 3, 0.06);  // blind: chance
  }
}

TEST(PositiveControl, EverythingSitsAtChanceWhereTheBehavioursAreTheSame) {
  const ExperimentResult r = RunExperiment(Synthetic({"synthetic.move_prob=0"}), kConfig, {0, false});
  double accuracy[3] = {0, 0, 0}, gap = 0.0;
  for (const auto& seed : r.seeds) {
    for (int g = 0; g < 3; ++g) accuracy[g] += Accuracy(Agent(seed, kGates[g])) / 3;
    double best = 0.0;
    for (const char* fixed : kFixed) best = std::max(best, Rate(Agent(seed, fixed)));
    gap += (Rate(Agent(seed, "oracle")) - best) / 3;
  }
  for (int g = 0; g < 3; ++g) EXPECT_NEAR(accuracy[g], 1.0 / 3, 0.05) << kGates[g];
  EXPECT_LT(gap, 0.03);  // knowing the behaviour is worth nothing when there is nothing to know
}

// (1/B) sum_b KL(P_b || mean of the laws): the mutual information when every behaviour is as
// likely in every state, as the synthetic world's symmetry makes it.
double SyntheticMi(const sim::SyntheticConfig& c, const std::vector<std::string>& names) {
  std::vector<double> mix(5, 0.0);
  for (const auto& n : names) {
    const auto law = sim::SyntheticMoveLaw(c, n);
    for (int k = 0; k < 5; ++k) mix[k] += law[k] / static_cast<double>(names.size());
  }
  double mi = 0.0;
  for (const auto& n : names) {
    const auto law = sim::SyntheticMoveLaw(c, n);
    for (int k = 0; k < 5; ++k)
      mi += law[k] > 0 ? law[k] * std::log(law[k] / mix[k]) / static_cast<double>(names.size()) : 0.0;
  }
  return mi;
}

TEST(PositiveControl, TheCeilingFindsTheClosedFormInformation) {
  // A moderate KL (so every next cell has mass and the estimate is not at the prior's mercy).
  const ExperimentConfig config = Synthetic({"synthetic.move_prob=0.3", "synthetic.noise=0.2"});
  const auto& names = config.spec.opponent.behaviours;
  CeilingOptions options;
  options.fit_episodes = 8000;
  options.test_episodes = 4000;
  options.learned = false;
  const Ceiling c = MeasureCeiling(config, options);
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (i == j) continue;
      const double truth = sim::SyntheticKl(config.spec.synthetic, names[i], names[j]);
      const core::Estimate& e = c.ceiling.kl[i][j];
      EXPECT_LT(e.se, 0.1 * truth) << names[i] << " || " << names[j];
      EXPECT_NEAR(e.mean, truth, 4 * e.se) << names[i] << " || " << names[j];
    }
  }
  const double mi = SyntheticMi(config.spec.synthetic, names);
  EXPECT_NEAR(c.ceiling.mutual_information.mean, mi, 4 * c.ceiling.mutual_information.se);
  EXPECT_GT(c.ceiling.accuracy.mean, 0.6);  // a period of 60 exploration steps tells the behaviours apart
}

TEST(SyntheticWorld, KlOfTheMoveLaws) {
  sim::SyntheticConfig c;
  c.move_prob = 0.9;
  c.noise = 0.05;
  const auto left = sim::SyntheticMoveLaw(c, "left");
  ASSERT_EQ(left.size(), 5u);  // -2 .. +2 sectors
  EXPECT_NEAR(left[1] + left[2] + left[3], 1.0, 1e-15);
  EXPECT_EQ(left[0] + left[4], 0.0);
  EXPECT_NEAR(left[3], 0.9 + 0.1 * 0.025, 1e-15);
  const auto fast = sim::SyntheticMoveLaw(c, "fast-right");
  EXPECT_NEAR(fast[0], 0.9, 1e-15);
  EXPECT_NEAR(fast[1], 0.1 * 0.025, 1e-15);
  // fast-right moves where right never does: P_right(-2) = 0, so KL(fast-right || right) is infinite.
  EXPECT_TRUE(std::isinf(sim::SyntheticKl(c, "fast-right", "right")));
  EXPECT_NEAR(sim::SyntheticKl(c, "stop", "left"),
              0.025 * std::log(0.025 / 0.0025) + 0.95 * std::log(0.95 / 0.095) + 0.025 * std::log(0.025 / 0.9025),
              1e-12);
  EXPECT_EQ(sim::SyntheticKl(c, "left", "left"), 0.0);
  c.move_prob = 0.0;
  EXPECT_EQ(sim::SyntheticKl(c, "left", "right"), 0.0);
}

TEST(SyntheticWorld, RefusesWhatItCannotRun) {
  EXPECT_THROW(Synthetic({"camera.sectors=2"}), ConfigError);
  EXPECT_THROW(Synthetic({"robot.wheel_levels=[0, 1]", "camera.sectors=4"}), ConfigError);
  EXPECT_THROW(Synthetic({"opponent.behaviours=[stop, block]"}), ConfigError);
  EXPECT_THROW(Synthetic({"opponent.behaviours=[stop, left, fast-left]"}), ConfigError);  // 3 sectors: +2 is -1
  EXPECT_NO_THROW(
      Synthetic({"opponent.behaviours=[stop, left, fast-left]", "camera.sectors=5", "eval.agents=[multi-module]"}));
}

}  // namespace
}  // namespace mmrl::bench
