// planner.warm_start: each module's value iteration starts from the pooled model's values. It must
// converge to the cold start's values within the stopping rule's error bounds, in fewer sweeps,
// give the same bits at any thread count, and be refused where the method does not iterate.
#include <gtest/gtest.h>

#include <string>

#include "bench/config/config_error.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/stages.h"

namespace mmrl::bench {
namespace {

const std::string kSmoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";

ExperimentConfig Small(bool warm) {
  return LoadExperimentConfig(kSmoke, {"explore.episodes=300", "explore.heldout_episodes=100",
                                       std::string("planner.warm_start=") + (warm ? "true" : "false")});
}

TEST(WarmStart, ModulesStartFromThePooledValuesAndConvergeToTheColdOnes) {
  const ExperimentConfig cold = Small(false), warm = Small(true);
  const ExploredSeed explored = ExploreSeed(cold, 0, {2, false});
  const LearnedSeed c = LearnSeed(explored, cold, {2, false}), w = LearnSeed(explored, warm, {2, false});
  ASSERT_EQ(c.plans.size(), w.plans.size());
  ASSERT_EQ(c.plans.back().name, "pooled");
  EXPECT_EQ(c.plans.back().sweeps, w.plans.back().sweeps) << "the pooled model itself starts cold";
  EXPECT_EQ(c.system->pooled.Q, w.system->pooled.Q);
  for (std::size_t m = 0; m + 1 < c.plans.size(); ++m) {
    EXPECT_TRUE(w.plans[m].converged) << w.plans[m].name;
    EXPECT_LT(w.plans[m].sweeps, c.plans[m].sweeps) << w.plans[m].name << ": a start near the answer";
    // Both are within their error bound of the same fixed point.
    const double bound = c.plans[m].error_bound + w.plans[m].error_bound;
    const double gap = (c.system->modules[m].Q - w.system->modules[m].Q).cwiseAbs().maxCoeff();
    EXPECT_LE(gap, bound) << w.plans[m].name;
  }
  const LearnedSeed one = LearnSeed(explored, warm, {1, false});
  for (std::size_t m = 0; m < w.system->modules.size(); ++m)
    EXPECT_EQ(one.system->modules[m].Q, w.system->modules[m].Q) << "the thread count changes nothing";
}

TEST(WarmStart, IsRefusedWithPolicyIteration) {
  try {
    LoadExperimentConfig(kSmoke, {"planner.warm_start=true", "planner.method=policy-iteration"});
    FAIL() << "policy iteration does not iterate from a start";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.warm_start"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmrl::bench
