#include "sim/trial.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <thread>

#include "core/baseline_agents.h"
#include "sim/opponent.h"
#include "tests/support/scenarios.h"

namespace mmrl::sim {
namespace {

bool Same(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

// Field by field, bit for bit (not memcmp over the struct's layout).
bool SameTrace(const TrialResult& a, const TrialResult& b) {
  if (a.trace.size() != b.trace.size()) return false;
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    const TraceStep &x = a.trace[i], &y = b.trace[i];
    const bool positions = Same(x.robot_x, y.robot_x) && Same(x.robot_y, y.robot_y) &&
                           Same(x.robot_theta, y.robot_theta) && Same(x.ball_x, y.ball_x) && Same(x.ball_y, y.ball_y) &&
                           Same(x.opp_x, y.opp_x) && Same(x.opp_y, y.opp_y);
    if (!positions || x.action != y.action || x.behaviour != y.behaviour || x.ball_cell != y.ball_cell ||
        x.opp_cell != y.opp_cell || x.module != y.module || x.gates != y.gates) {
      return false;
    }
  }
  return true;
}

// A driven opponent that stops moving (it reaches a side wall) is marked pinned on exactly the
// steps it moved less than 2 mm (checked against the trace's positions); a stopped one never is.
TEST(Trial, ADrivenOpponentThatDoesNotMoveIsPinned) {
  TrialSpec spec = test::DefaultSpec();
  spec.opponent.speed = 0.8;  // reaches a wall of the 3 m field within about 4 s (120 steps)
  spec.episode.max_steps = 300;
  for (const std::string behaviour : {"left", "stop"}) {
    spec.opponent.behaviours = {behaviour};
    long pinned = 0, steps = 0, disagree = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      core::RandomAgent agent(spec.Actions().Size(), 8);
      std::vector<bool> flags;
      TrialOptions options;
      options.record_trace = true;
      options.on_transition = [&](const core::Observation& from, int, const core::Observation&) {
        flags.push_back(from.opponent_pinned);
      };
      const TrialResult r = RunTrial(spec, agent, seed, options);
      ASSERT_EQ(flags.size(), r.trace.size());
      for (std::size_t i = 0; i < flags.size(); ++i) {
        pinned += flags[i];
        ++steps;
        if (i == 0 || behaviour == "stop") continue;  // the trace has positions after each step only
        const bool still = std::abs(r.trace[i].opp_x - r.trace[i - 1].opp_x) < 0.002;
        disagree += still != flags[i];
      }
    }
    if (behaviour == "stop") {
      EXPECT_EQ(pinned, 0) << "a stopped opponent is never pinned";
    } else {
      EXPECT_GT(pinned, steps / 10) << "a fast opponent spends a good share of 300 steps at a wall";
      EXPECT_LT(pinned, steps) << "it moves before it gets there";
      EXPECT_EQ(disagree, 0) << "pinned is the driven opponent not moving across the step";
    }
  }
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

// A period longer than any int number of steps means "never switch", not an overflowed count.
TEST(Trial, HugeSwitchPeriodNeverSwitches) {
  TrialSpec spec = test::DefaultSpec();
  for (double period : {1.0e8, 1.0e12, 1.0e300}) {
    spec.opponent.switch_period = period;
    EXPECT_GE(spec.SwitchSteps(), spec.episode.max_steps) << "switch_period " << period;
  }
  spec.opponent.switch_period = 1.0e8;
  core::RandomAgent agent(spec.Actions().Size());
  TrialOptions options;
  options.record_trace = true;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const TrialResult r = RunTrial(spec, agent, seed, options);
    for (const auto& t : r.trace)
      EXPECT_EQ(t.behaviour, r.trace.front().behaviour) << "seed " << seed << ", step " << t.step;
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

// Defect 10: asking for the same step again does not draw again (step 0 was drawn twice).
TEST(BehaviourSchedule, EachStepIsDrawnOnce) {
  BehaviourSchedule schedule(3, 10);
  core::Rng rng(7), reference(7);
  const int first = schedule.At(0, rng);
  EXPECT_EQ(schedule.At(0, rng), first);
  reference.Index(3);
  EXPECT_EQ(rng.Next(), reference.Next()) << "At(0) twice consumed more than one draw";
}

// Defect 10: a non-finite step ends the trial as invalid and never reaches the models.
TEST(Trial, NonFiniteStepsNeverReachTheSink) {
  TrialSpec spec = test::DefaultSpec();
  spec.robot.max_wheel_force = 1e300;  // a finite setting, but infinite as Box2D's float
  core::RandomAgent agent(spec.Actions().Size());
  int invalid = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    int sunk = 0;
    bool finite = true;
    TrialOptions options;
    options.on_transition = [&](const core::Observation&, int, const core::Observation&) { ++sunk; };
    options.record_trace = true;
    const TrialResult r = RunTrial(spec, agent, seed, options);
    for (const auto& s : r.trace) finite = finite && std::isfinite(s.robot_x) && std::isfinite(s.ball_x);
    EXPECT_TRUE(finite) << "seed " << seed;
    if (r.outcome == Outcome::kInvalid) {
      ++invalid;
      EXPECT_EQ(sunk, r.steps - 1) << "seed " << seed;
    }
  }
  EXPECT_GT(invalid, 0) << "the overflow no longer produces a non-finite state: pick another force";
}

// Defect 14: worlds can be built on many threads at once with no warm-up call by anyone
// (ThreadSanitizer, in CI, checks Box2D's lazily built contact tables here).
TEST(SoccerWorld, BuildsOnManyThreadsWithoutAWarmUpCall) {
  const TrialSpec spec = test::DefaultSpec();
  core::ChaserAgent chaser(spec.Actions());
  std::vector<TrialResult> out(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      core::ChaserAgent mine(spec.Actions());
      out[t] = RunTrial(spec, mine, 100 + t);
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    const TrialResult alone = RunTrial(spec, chaser, 100 + t);
    EXPECT_EQ(out[t].outcome, alone.outcome);
    EXPECT_EQ(out[t].steps, alone.steps);
    EXPECT_TRUE(Same(out[t].final_ball_distance, alone.final_ball_distance));
    EXPECT_TRUE(Same(out[t].final_opponent_distance, alone.final_opponent_distance));
  }
}

}  // namespace
}  // namespace mmrl::sim
