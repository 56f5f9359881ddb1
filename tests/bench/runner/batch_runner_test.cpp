#include "bench/runner/batch_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/baseline_agents.h"
#include "tests/support/scenarios.h"

namespace mmrl::bench {
namespace {

// An agent with an indexing bug: on its first step it draws from the trial's RNG and, for about
// a quarter of the seeds, reads past the end of a vector with `.at()`. Counts its Fresh() copies.
class BuggyAgent final : public core::Agent {
 public:
  explicit BuggyAgent(std::shared_ptr<std::atomic<int>> copies) : copies_(std::move(copies)) {}
  void Reset(const core::Observation&) override { first_ = true; }
  int Act(const core::Observation&, core::Rng& rng) override {
    const int pick = first_ ? rng.Index(4) : 0;
    first_ = false;
    return std::vector<int>{0, 1, 2}.at(static_cast<std::size_t>(pick));
  }
  std::unique_ptr<core::Agent> Fresh() const override {
    copies_->fetch_add(1);
    return std::make_unique<BuggyAgent>(copies_);
  }

 private:
  std::shared_ptr<std::atomic<int>> copies_;
  bool first_ = true;
};

// RunBatch's error message, or nothing if it did not throw.
std::optional<std::string> BatchError(const sim::TrialSpec& spec, const core::Agent& agent, const SeedPlan& seeds,
                                      int count, int threads) {
  BatchOptions options;
  options.threads = threads;
  try {
    RunBatch(spec, agent, seeds, count, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return std::nullopt;
}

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
              std::bit_cast<std::uint64_t>(b[i].final_ball_distance))
        << i;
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

TEST(BatchRunner, AFailingTrialGivesOneErrorNamingTheLowestTrialAtAnyThreadCount) {
  const sim::TrialSpec spec = test::DefaultSpec();
  auto copies = std::make_shared<std::atomic<int>>(0);
  const BuggyAgent agent(copies);
  const SeedPlan seeds{3, 0, 0};
  constexpr int kCount = 32;
  int lowest = -1, failed = 0;  // the reference: each trial alone
  for (int i = 0; i < kCount; ++i) {
    auto fresh = agent.Fresh();
    try {
      sim::RunTrial(spec, *fresh, seeds.Seed(i));
    } catch (const std::out_of_range&) {
      if (lowest < 0) lowest = i;
      ++failed;
    }
  }
  ASSERT_GT(failed, 0) << "seed plan gives no failing trial; pick another base seed";
  ASSERT_LT(failed, kCount) << "seed plan gives no passing trial; pick another base seed";
  copies->store(0);
  const auto one = BatchError(spec, agent, seeds, kCount, 1);
  EXPECT_EQ(copies->exchange(0), kCount) << "every trial must run, failing or not";
  const auto two = BatchError(spec, agent, seeds, kCount, 2);
  EXPECT_EQ(copies->load(), kCount) << "every trial must run, failing or not";
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one, two);
  const std::string head =
      "trial " + std::to_string(lowest) + " (seed " + std::to_string(seeds.Seed(lowest)) + ") failed: ";
  EXPECT_EQ(one->rfind(head, 0), 0u) << *one;
  EXPECT_NE(one->find("(" + std::to_string(failed) + " of 32 failed"), std::string::npos) << *one;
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
