// Gate diagnostics and the shuffled-gate control, on hand-made briefs and a tiny learned system.
#include "bench/experiment/diagnostics.h"

#include <gtest/gtest.h>

#include <map>

#include "core/shuffled_agent.h"

namespace mmrl::bench {
namespace {

// Two modules over three behaviours (0 -> module 0; 1, 2 -> module 1); 3 cells per object. Module
// m's greedy action is m everywhere except joint state 0, where both choose action 2.
std::shared_ptr<core::LearnedSystem> TinySystem() {
  auto sys = std::make_shared<core::LearnedSystem>();
  sys->cells = core::CellLayout{1, 1};
  sys->map = core::ModuleMap({"still", "moving"}, {0, 1, 1});
  for (int m = 0; m < 2; ++m) {
    core::PlannedModule p;
    p.name = sys->map.Name(m);
    p.Q = Eigen::MatrixXd::Zero(9, 3);
    p.Q.col(m).setOnes();
    p.Q(0, 2) = 2.0;
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[0];
  return sys;
}

// A trial whose steps have these (behaviour, module) pairs, all in joint state `state`.
sim::TrialResult Trial(const std::vector<std::pair<int, int>>& steps, int state = 4) {
  sim::TrialResult t;
  for (const auto& [b, m] : steps) {
    t.brief.push_back({static_cast<std::int16_t>(state / 3), static_cast<std::int16_t>(state % 3),
                       static_cast<std::int8_t>(b), static_cast<std::int8_t>(m), 0, false, 0.5f});
  }
  return t;
}

TEST(Diagnose, CountsAccuracyConfusionLatencyAndDisagreement) {
  const auto sys = TinySystem();
  // Behaviour 0 for 3 steps, then 1 (module 1) for 4; the agent switches 2 steps late.
  std::vector<sim::TrialResult> trials = {Trial({{0, 0}, {0, 0}, {0, 0}, {1, 0}, {1, 0}, {1, 1}, {1, 1}})};
  // A switch 0 -> 2 that is never identified (censored at the trial's end), and 1 -> 2 is no switch
  // of module.
  trials.push_back(Trial({{1, 1}, {2, 1}, {0, 1}, {0, 1}}, 0));
  const records::DiagnosticsRecord d = Diagnose(trials, *sys, 3);
  EXPECT_EQ(d.steps, 11);
  EXPECT_EQ(d.correct, 3 + 2 + 2);
  EXPECT_EQ(d.confusion[0][0], 3);
  EXPECT_EQ(d.confusion[0][1], 2);
  EXPECT_EQ(d.confusion[1][0], 2);
  EXPECT_EQ(d.confusion[1][1], 3);
  EXPECT_EQ(d.confusion[2][1], 1);
  ASSERT_EQ(d.latencies.size(), 2u);
  EXPECT_EQ(d.latencies[0].time, 2);
  EXPECT_FALSE(d.latencies[0].censored);
  EXPECT_EQ(d.latencies[1].time,
            1);  // switched at step 2 of a 4-step trial: steps 2 and 3 observed, latencies 0 and 1
  EXPECT_TRUE(d.latencies[1].censored);
  EXPECT_EQ(d.entropy_steps, 11);
  EXPECT_NEAR(d.entropy_sum, 5.5, 1e-6);
  EXPECT_EQ(d.disagree, 7) << "state 4: modules differ; state 0: both take action 2";
  EXPECT_EQ(d.costly, 2) << "wrong module in a state where it matters: steps 4 and 5 of the first trial";
}

TEST(Diagnose, CountsPinnedStepsPerTrueBehaviour) {
  const auto sys = TinySystem();
  std::vector<sim::TrialResult> trials = {Trial({{1, 0}, {1, 1}, {1, 1}, {2, 0}, {0, 0}})};
  trials[0].brief[1].pinned = trials[0].brief[2].pinned = trials[0].brief[3].pinned = true;
  const records::DiagnosticsRecord d = Diagnose(trials, *sys, 3);
  EXPECT_EQ(d.pinned, (std::vector<int>{0, 2, 1}));
}

TEST(Diagnose, SwitchingAgainBeforeIdentificationCensors) {
  const auto sys = TinySystem();
  const std::vector<sim::TrialResult> trials = {Trial({{0, 0}, {1, 0}, {0, 0}, {0, 0}})};
  const records::DiagnosticsRecord d = Diagnose(trials, *sys, 3);
  ASSERT_EQ(d.latencies.size(), 2u);
  EXPECT_TRUE(d.latencies[0].censored);  // 0 -> 1 at step 1, back at step 2 before the agent followed
  EXPECT_EQ(d.latencies[0].time, 0) << "only latency 0 (step 1) was observed";
  EXPECT_FALSE(d.latencies[1].censored);  // back to module 0, already in control
  EXPECT_EQ(d.latencies[1].time, 0);
}

TEST(Diagnose, RefusesBriefsOfAnotherSystem) {
  const auto sys = TinySystem();
  EXPECT_THROW(Diagnose(std::vector<sim::TrialResult>{Trial({{5, 0}})}, *sys, 3), std::invalid_argument);
  EXPECT_THROW(Diagnose(std::vector<sim::TrialResult>{Trial({{0, 4}})}, *sys, 3), std::invalid_argument);
}

TEST(ModuleRuns, SplitsEachTrialIntoRuns) {
  const std::vector<sim::TrialResult> trials = {Trial({{0, 0}, {0, 0}, {0, 1}}), Trial({{0, 1}, {0, 1}})};
  const auto runs = ModuleRuns(trials);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].module, 0);
  EXPECT_EQ(runs[0].length, 2);
  EXPECT_EQ(runs[1].module, 1);
  EXPECT_EQ(runs[1].length, 1);
  EXPECT_EQ(runs[2].length, 2) << "a new trial starts a new run";
}

TEST(ShuffledModuleAgent, ReplaysRunsWithTheGatesTimeShares) {
  const auto sys = TinySystem();
  // Module 0 in runs of 1, module 1 in runs of 3: drawn equally often, module 1 holds 3/4 of the time.
  auto runs = std::make_shared<const std::vector<core::ModuleRun>>(std::vector<core::ModuleRun>{{0, 1}, {1, 3}});
  core::ShuffledModuleAgent agent(sys, runs);
  core::Rng rng(3);
  const core::Observation obs{1, 1, 0};
  agent.Reset(obs);
  std::map<int, long> steps;
  int previous = -1, length = 0;
  for (int t = 0; t < 40000; ++t) {
    const int action = agent.Act(obs, rng);
    const int m = agent.ActiveModule();
    EXPECT_EQ(action, m) << "greedy on the active module";
    ++steps[m];
    if (m == previous)
      ++length;
    else {
      if (previous == 1) EXPECT_EQ(length % 3, 0) << "module 1 runs come in multiples of 3";
      length = 1;
    }
    previous = m;
  }
  EXPECT_NEAR(static_cast<double>(steps[1]) / 40000, 0.75, 0.02);
  EXPECT_THROW(core::ShuffledModuleAgent(sys, std::make_shared<const std::vector<core::ModuleRun>>()),
               std::invalid_argument);
  EXPECT_THROW(core::ShuffledModuleAgent(
                   sys, std::make_shared<const std::vector<core::ModuleRun>>(std::vector<core::ModuleRun>{{2, 1}})),
               std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::bench
