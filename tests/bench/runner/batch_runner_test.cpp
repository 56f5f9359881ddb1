#include "bench/runner/batch_runner.h"

#include <gtest/gtest.h>

#include <bit>

#include "core/baseline_agents.h"
#include "tests/support/scenarios.h"

namespace mmrl::bench {
namespace {

TEST(BatchRunner, OneAndTwoThreadsGiveBitIdenticalResults) {
  const sim::TrialSpec spec = test::DefaultSpec();
  core::ChaserAgent chaser(spec.Actions());
  BatchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SeedPlan seeds{5, 0, 0};
  const auto a = RunBatch(spec, chaser, seeds, 64, one);
  const auto b = RunBatch(spec, chaser, seeds, 64, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].outcome, b[i].outcome) << i;
    EXPECT_EQ(a[i].steps, b[i].steps) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i].final_ball_distance),
              std::bit_cast<std::uint64_t>(b[i].final_ball_distance)) << i;
  }
  EXPECT_EQ(HashResults(a), HashResults(b));
}

TEST(BatchRunner, ResultsDependOnTheTrialIndexNotTheBatch) {
  const sim::TrialSpec spec = test::DefaultSpec();
  core::RandomAgent agent(spec.Actions().Size());
  const SeedPlan seeds{9, 0, 0};
  const auto batch = RunBatch(spec, agent, seeds, 8, {});
  for (int i : {0, 5, 7}) {
    const sim::TrialResult alone = sim::RunTrial(spec, agent, seeds.Seed(i));
    EXPECT_EQ(alone.steps, batch[i].steps);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(alone.final_ball_distance),
              std::bit_cast<std::uint64_t>(batch[i].final_ball_distance));
  }
}

TEST(BatchRunner, HashSeesEveryTrial) {
  const sim::TrialSpec spec = test::DefaultSpec();
  core::ChaserAgent chaser(spec.Actions());
  auto results = RunBatch(spec, chaser, {1, 0, 0}, 16, {});
  const auto h = HashResults(results);
  EXPECT_NE(h, HashResults(RunBatch(spec, chaser, {2, 0, 0}, 16, {})));
  results[15].steps += 1;
  EXPECT_NE(h, HashResults(results));
}

TEST(BatchRunner, TracesOnlyTheTrialsAskedFor) {
  const sim::TrialSpec spec = test::DefaultSpec();
  core::ChaserAgent chaser(spec.Actions());
  BatchOptions options;
  options.traced = {2};
  const auto results = RunBatch(spec, chaser, {1, 0, 0}, 4, options);
  EXPECT_TRUE(results[0].trace.empty());
  EXPECT_EQ(static_cast<int>(results[2].trace.size()), results[2].steps);
}

TEST(SeedPlan, SeedsDifferByEveryCoordinate) {
  const SeedPlan base{1, 0, 0};
  EXPECT_NE(base.Seed(0), base.Seed(1));
  EXPECT_NE(base.Seed(0), (SeedPlan{2, 0, 0}.Seed(0)));
  EXPECT_NE(base.Seed(0), (SeedPlan{1, 1, 0}.Seed(0)));
  EXPECT_NE(base.Seed(0), (SeedPlan{1, 0, 1}.Seed(0)));
}

}  // namespace
}  // namespace mmrl::bench
