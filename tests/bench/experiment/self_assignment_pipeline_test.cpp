// Self module assignment through the whole pipeline (explore, assign, fit, plan, evaluate,
// diagnose) on the synthetic world, whose behaviours and their KL are known: it must not split one
// behaviour, and it must recover three and five behaviours with pure modules wherever the
// supervised gate identifies them (issue 18's criteria).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "bench/experiment/experiment.h"
#include "sim/synthetic_world.h"
#include "tests/bench/experiment/agent_runs.h"

namespace mmrl::bench {
namespace {

using test::Accuracy;
using test::Agent;
using test::Rate;

const std::string kConfig = std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml";

ExperimentConfig SelfAssigning(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"learn.assignment=self", "eval.trials=200",
                                       "eval.agents=[multi-module,self-assignment,one-module,oracle]"});
  return LoadExperimentConfig(kConfig, overrides);
}

TEST(SelfAssignmentPipeline, OneBehaviourIsOneModuleOnAtLeastNineSeedsOfTen) {
  const ExperimentConfig config = SelfAssigning({"opponent.behaviours=[left]", "explore.episodes=1500"});
  int single = 0;
  for (int k = 0; k < 10; ++k) {
    const ExploredSeed explored = ExploreSeed(config, k, {2, false});
    ASSERT_TRUE(explored.stream);
    EXPECT_EQ(explored.stream->Steps(), explored.fitted->Transitions()) << "every fitted transition, in order";
    const LearnedSeed learned = LearnSeed(explored, config, {2, false});
    ASSERT_TRUE(learned.self);
    single += learned.self->assignment.modules <= 1;
  }
  EXPECT_GE(single, 9);
}

// Runs 3 learning seeds; per seed the modules created must be the behaviours, each >= 0.9 pure;
// where the supervised gate identifies >= 90% of steps (`gate_identifies`: asserted first), the
// self-assigned modules must identify as well and act as well as the labelled ones.
void ExpectRecovered(const std::vector<std::string>& overrides, int behaviours, bool gate_identifies = true) {
  std::vector<std::string> o = overrides;
  o.push_back("learn.seeds=3");
  const ExperimentConfig config = SelfAssigning(o);
  const ExperimentResult r = RunExperiment(config, kConfig, {2, false});
  for (const auto& seed : r.seeds) {
    ASSERT_TRUE(seed.self_assignment);
    const auto& a = *seed.self_assignment;
    EXPECT_EQ(a.behaviours, behaviours);
    EXPECT_EQ(a.modules, behaviours) << "learning seed " << seed.index;
    for (const double p : a.purity) EXPECT_GE(p, 0.9) << "learning seed " << seed.index;
    EXPECT_GE(a.ari, 0.9);
    std::vector<int> majority = a.majority;
    std::sort(majority.begin(), majority.end());
    EXPECT_EQ(std::unique(majority.begin(), majority.end()) - majority.begin(), behaviours)
        << "one module per behaviour";
    const AgentRun& self = Agent(seed, "self-assignment");
    ASSERT_TRUE(self.diagnostics);
    EXPECT_EQ(self.diagnostics->confusion.size(), static_cast<std::size_t>(behaviours));
    EXPECT_EQ(self.diagnostics->confusion[0].size(), static_cast<std::size_t>(behaviours))
        << "columns by majority behaviour";
    if (!gate_identifies) continue;
    ASSERT_GE(Accuracy(Agent(seed, "multi-module")), 0.9) << "the control: the supervised gate identifies them";
    EXPECT_GE(Accuracy(self), 0.9);
    EXPECT_NEAR(Rate(self), Rate(Agent(seed, "multi-module")), 0.03);
    EXPECT_GT(Rate(self) - Rate(Agent(seed, "one-module")), 0.1);
  }
}

TEST(SelfAssignmentPipeline, RecoversThreeBehaviours) { ExpectRecovered({}, 3); }

TEST(SelfAssignmentPipeline, RecoversThreeBehavioursThatSwitchWithinEpisodes) {
  // Redrawn every 0.5 s (15 steps) in 60-step exploration episodes: the stream must be cut too.
  // Evaluation switches as often, where no gate with a 30-step window keeps up (66%): only the
  // assignment is asserted.
  ExpectRecovered({"opponent.switch_period=0.5"}, 3, false);
}

TEST(SelfAssignmentPipeline, RecoversFiveBehaviours) {
  ExpectRecovered({"opponent.behaviours=[stop,left,right,fast-left,fast-right]", "camera.sectors=5"}, 5);
}

TEST(SelfAssignmentPipeline, ConfigChecksNameTheKeys) {
  try {
    LoadExperimentConfig(kConfig, {"eval.agents=[multi-module,self-assignment]"});
    FAIL() << "self-assignment without learn.assignment: self";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("learn.assignment"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadExperimentConfig(kConfig, {"learn.assignment=labels"}), ConfigError);
  EXPECT_THROW(LoadExperimentConfig(kConfig, {"learn.assignment=self", "learn.self.hazard=1"}), ConfigError);
  EXPECT_THROW(LoadExperimentConfig(kConfig, {"learn.assignment=self", "learn.self.max_modules=0"}), ConfigError);
  // Supervised runs explore no stream; how modules are assigned is not the exploration's key.
  const ExperimentConfig plain = LoadExperimentConfig(kConfig, {"explore.episodes=20", "explore.heldout_episodes=5"});
  EXPECT_FALSE(ExploreSeed(plain, 0, {1, false}).stream);
}

}  // namespace
}  // namespace mmrl::bench
