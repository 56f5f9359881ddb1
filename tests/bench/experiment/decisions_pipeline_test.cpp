// Decisions at state changes through the whole pipeline (decisions.at_state_changes): exploration
// holds its random actions until the state changes, the modules are planned as the semi-MDP of
// holds, the agents decide by the same rule, the results do not depend on the thread count, the
// ceiling tool takes the config's rule, and settings that cannot work are refused at their keys.
#include <gtest/gtest.h>

#include <string>

#include "bench/config/config_error.h"
#include "bench/experiment/ceiling.h"
#include "bench/experiment/experiment.h"
#include "bench/experiment/stages.h"

namespace mmrl::bench {
namespace {

const std::string kSmoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";

ExperimentConfig Small(bool at_changes, std::vector<std::string> more = {}) {
  std::vector<std::string> overrides = {"explore.episodes=300", "explore.heldout_episodes=100", "eval.trials=60",
                                        "eval.agents=[multi-module, one-module, oracle, filter-gate, shuffled-gate]",
                                        std::string("decisions.at_state_changes=") + (at_changes ? "true" : "false")};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return LoadExperimentConfig(kSmoke, overrides);
}

std::string ErrorOf(const std::vector<std::string>& overrides) {
  try {
    LoadExperimentConfig(kSmoke, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DecisionsPipeline, ExplorationAndPlansFollowTheRule) {
  const ExperimentConfig held = Small(true, {"decisions.max_hold=20"}), every = Small(false);
  const ExploredSeed e_held = ExploreSeed(held, 0, {2, false}), e_every = ExploreSeed(every, 0, {2, false});
  // Exploration's random actions differ from explore.hold_steps' (same episode seeds, another rule).
  EXPECT_NE(e_held.fitted->Transitions(), e_every.fitted->Transitions());
  const LearnedSeed l_held = LearnSeed(e_held, held, {2, false});
  EXPECT_EQ(l_held.system->max_hold, 20);
  for (const auto& plan : l_held.plans) EXPECT_TRUE(plan.converged) << plan.name;
  // The semi-MDP plans differ from per-step plans of the same experience.
  ExperimentConfig same_data = every;
  const LearnedSeed l_every = LearnSeed(e_held, same_data, {2, false});
  EXPECT_EQ(l_every.system->max_hold, 0);
  EXPECT_GT((l_held.system->modules[0].Q - l_every.system->modules[0].Q).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(DecisionsPipeline, SameResultsAtAnyThreadCountAndTheCeilingTakesTheRule) {
  const ExperimentConfig config = Small(true);
  const ExperimentResult one = RunExperiment(config, "smoke.yaml", {1, false});
  const ExperimentResult two = RunExperiment(config, "smoke.yaml", {2, false});
  ASSERT_EQ(one.seeds.size(), 1u);
  long caught = 0;
  for (std::size_t a = 0; a < one.seeds[0].agents.size(); ++a) {
    const auto &x = one.seeds[0].agents[a].trials, &y = two.seeds[0].agents[a].trials;
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t t = 0; t < x.size(); ++t) {
      EXPECT_EQ(x[t].outcome, y[t].outcome);
      EXPECT_EQ(x[t].steps, y[t].steps);
      caught += x[t].Success();
    }
  }
  EXPECT_GT(caught, 0);  // the semi-MDP modules do catch balls

  CeilingOptions options;
  options.fit_episodes = 300;
  options.test_episodes = 100;
  options.threads = 2;
  options.learned = false;
  EXPECT_EQ(MeasureCeiling(config, options).decide_at_changes, config.decisions.max_hold);
  options.decide_at_changes = 0;  // the option overrides the config
  EXPECT_EQ(MeasureCeiling(config, options).decide_at_changes, 0);
}

TEST(DecisionsPipeline, TheCeilingsHoldsEndAtHeadingChangesHoweverTheHeadingIsAskedFor) {
  CeilingOptions options;
  options.fit_episodes = 200;
  options.test_episodes = 60;
  options.threads = 2;
  options.learned = false;
  options.heading_sectors = 4;
  const Ceiling by_option = MeasureCeiling(Small(true), options);
  options.heading_sectors = 0;  // the config's
  const Ceiling by_key = MeasureCeiling(Small(true, {"camera.heading_sectors=4"}), options);
  EXPECT_EQ(by_option.heading_sectors, 4);
  EXPECT_EQ(by_key.heading_sectors, 4);
  EXPECT_EQ(by_option.ceiling.test_steps, by_key.ceiling.test_steps);
  EXPECT_EQ(by_option.ceiling.accuracy.mean, by_key.ceiling.accuracy.mean);
}

TEST(DecisionsPipeline, SettingsThatCannotWorkAreRefusedAtTheirKeys) {
  EXPECT_NE(ErrorOf({"decisions.at_state_changes=true", "eval.decision_steps=4"}).find("eval.decision_steps"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"decisions.at_state_changes=true", "planner.method=policy-iteration"}).find("planner.method"),
            std::string::npos);
  EXPECT_NE(ErrorOf({"decisions.max_hold=0"}).find("decisions.max_hold"), std::string::npos);
  EXPECT_NE(ErrorOf({"decisions.at_state_changes=maybe"}).find("decisions.at_state_changes"), std::string::npos);
  EXPECT_EQ(ErrorOf({"eval.decision_steps=4"}), "");  // without the rule, as before
  EXPECT_EQ(ErrorOf({"decisions.at_state_changes=true"}), "");
}

}  // namespace
}  // namespace mmrl::bench
