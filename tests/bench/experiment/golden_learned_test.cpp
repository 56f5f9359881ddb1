// A committed hash of a small learned run (explore, fit, plan, gate, evaluate on configs/smoke.yaml):
// any change to what the learning pipeline computes shows up in review as a change to this
// number, as Golden.SmallChaserBatchHashIsCommitted does for the simulator. Committed at the
// revision that added the heading factor, where configs/paper.yaml's trials.csv was still byte
// for byte the committed reference's. A deliberate change updates the constant and says why.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>

#include "bench/experiment/experiment.h"
#include "bench/runner/batch_runner.h"

namespace mmrl::bench {
namespace {

constexpr std::uint64_t kGoldenLearnedHash = 0xfc6ff423512b1868ULL;

TEST(Golden, SmallLearnedRunHashIsCommitted) {
  const ExperimentConfig config =
      LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml",
                           {"explore.episodes=300", "explore.heldout_episodes=0", "eval.trials=60", "learn.seeds=2",
                            "eval.agents=[multi-module, one-module, oracle, filter-gate, shuffled-gate]"});
  const ExperimentResult r = RunExperiment(config, "smoke.yaml", {2, false});
  std::uint64_t h = 0;
  for (const auto& seed : r.seeds) {
    for (const auto& agent : seed.agents) h = h * 0x100000001b3ULL ^ HashResults(agent.trials);
  }
  EXPECT_EQ(fmt::format("{:016x}", h), fmt::format("{:016x}", kGoldenLearnedHash))
      << "the learned run's results changed; if on purpose, update kGoldenLearnedHash and say why";
}

}  // namespace
}  // namespace mmrl::bench
