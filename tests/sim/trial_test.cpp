#include "sim/trial.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/baseline_agents.h"
#include "tests/support/scenarios.h"

namespace mmrl::sim {
namespace {

bool SameTrace(const TrialResult& a, const TrialResult& b) {
  if (a.trace.size() != b.trace.size()) return false;
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    const TraceStep &x = a.trace[i], &y = b.trace[i];
    if (std::memcmp(&x.robot_x, &y.robot_x, 7 * sizeof(double)) != 0 || x.action != y.action ||
        x.behaviour != y.behaviour || x.ball_cell != y.ball_cell || x.opp_cell != y.opp_cell) {
      return false;
    }
  }
  return true;
}

TEST(Trial, SameSeedReplaysTheSameTrial) {
  const TrialSpec spec = test::DefaultSpec();
  core::RandomAgent agent(spec.Actions().Size());
  TrialOptions options;
  options.record_trace = true;
  const TrialResult a = RunTrial(spec, agent, 42, options);
  const TrialResult b = RunTrial(spec, agent, 42, options);
  const TrialResult c = RunTrial(spec, agent, 43, options);
  ASSERT_FALSE(a.trace.empty());
  EXPECT_TRUE(SameTrace(a, b));
  EXPECT_FALSE(SameTrace(a, c));
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(Trial, ChaserCatchesMostBallsAndSometimesHitsTheOpponent) {
  const TrialSpec spec = test::DefaultSpec();
  core::ChaserAgent chaser(spec.Actions());
  int caught = 0, collided = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const TrialResult r = RunTrial(spec, chaser, seed);
    caught += r.outcome == Outcome::kCaught;
    collided += r.outcome == Outcome::kCollided;
    if (r.outcome == Outcome::kCaught) EXPECT_LT(r.final_ball_distance, 0.25) << "seed " << seed;
  }
  EXPECT_GT(caught, 100);   // the chaser reaches the ball...
  EXPECT_GT(collided, 10);  // ...but the opponent stands in its way often enough to matter
}

TEST(Trial, TransitionsEndInTheTerminalCells) {
  const TrialSpec spec = test::DefaultSpec();
  const core::CellLayout cells = spec.camera.Layout();
  core::ChaserAgent chaser(spec.Actions());
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    core::Observation last_to;
    int n = 0;
    TrialOptions options;
    options.on_transition = [&](const core::Observation&, int, const core::Observation& to) {
      last_to = to;
      ++n;
    };
    const TrialResult r = RunTrial(spec, chaser, seed, options);
    EXPECT_EQ(n, r.steps);
    EXPECT_EQ(last_to.ball_cell == cells.Terminal(), r.outcome == Outcome::kCaught) << "seed " << seed;
    EXPECT_EQ(last_to.opp_cell == cells.Terminal(), r.outcome == Outcome::kCollided) << "seed " << seed;
  }
}

TEST(Trial, BehaviourSwitchesFollowTheConfiguredPeriod) {
  TrialSpec spec = test::DefaultSpec();
  spec.opponent.switch_period = 0.33;  // 10 control steps
  spec.episode.max_steps = 300;
  ASSERT_EQ(spec.SwitchSteps(), 10);
  core::RandomAgent agent(spec.Actions().Size());
  TrialOptions options;
  options.record_trace = true;
  int switches = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const TrialResult r = RunTrial(spec, agent, seed, options);
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      if (r.trace[i].behaviour != r.trace[i - 1].behaviour) {
        EXPECT_EQ(r.trace[i].step % 10, 0) << "seed " << seed;
        ++switches;
      }
    }
  }
  EXPECT_GT(switches, 20);
}

}  // namespace
}  // namespace mmrl::sim
