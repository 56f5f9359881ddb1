// LearnedSystem::decision_steps: learned agents choose a new action every k control steps and hold
// it between, while the gate still observes every step's transition with the executed action.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/learned_agents.h"
#include "core/shuffled_agent.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

const CellLayout kCells{1, 1};  // 3 cells per object, 9 joint states
constexpr int kActions = 3;

// Module m's greedy action in joint state s is (s + m) % 3, so it changes with the ball's cell.
// Module m's opponent model: from cell 0, action a moves the opponent to cell (a + m) % 3, so the
// probability of the observed "stays in cell 0" depends on the action executed.
// How the agents act: deciding every `k` steps, with `gate`.
ActingSettings Acting(int k, GateConfig gate = {.lambda = 3.0, .window = 50}) { return {gate, k}; }

std::shared_ptr<LearnedSystem> System() {
  auto sys = std::make_shared<LearnedSystem>();
  sys->cells = kCells;
  sys->map = ModuleMap::OnePerBehaviour({"zero", "one"});
  sys->gate_context = GateContext::UniformDraws(sys->map, 0);
  for (int m = 0; m < 2; ++m) {
    TransitionCounts opp(kCells.Count(), kActions);
    for (int a = 0; a < kActions; ++a) opp.Add(0, a, (a + m) % 3, 100);
    PlannedModule p;
    p.name = sys->map.Name(m);
    p.opponent = std::make_shared<const CategoricalModel>(opp, kCells, 0.5);
    p.Q = Eigen::MatrixXd::Zero(9, kActions);
    for (int s = 0; s < 9; ++s) p.Q(s, (s + m) % 3) = 1.0;
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[1];
  return sys;
}

// Step t sees the ball in cell t % 3 and the opponent in cell 0, the truth being behaviour 1.
Observation At(int t) { return Observation{t % 3, 0, 1}; }

std::vector<std::unique_ptr<Agent>> EveryKind(const std::shared_ptr<LearnedSystem>& sys, int k) {
  std::vector<std::unique_ptr<Agent>> agents;
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kFixed, Acting(k), 0));
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kFixed, Acting(k), 1));
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kOracle, Acting(k)));
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kOneModule, Acting(k)));
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kMultiModule, Acting(k)));
  agents.push_back(std::make_unique<ModuleAgent>(sys, AgentKind::kMultiModule,
                                                 Acting(k, GateConfig{.kind = "filter", .act = "qmdp"})));
  agents.push_back(
      std::make_unique<ModuleAgent>(sys, AgentKind::kMultiModule, Acting(k, GateConfig{.kind = "likelihood"})));
  return agents;
}

TEST(DecisionSteps, EveryLearnedAgentHoldsItsActionKSteps) {
  constexpr int k = 3, steps = 13;
  const auto sys = System();
  for (auto& agent : EveryKind(sys, k)) {
    Rng rng(1);
    agent->Reset(At(0));
    int held = -1;
    for (int t = 0; t < steps; ++t) {
      const int a = agent->Act(At(t), rng);
      if (t % k == 0) {
        // A decision: the greedy action of the module in control now, in this step's state (the
        // one-module agent's is the pooled Q, here module 1's; qmdp may differ, so only its hold is checked).
        const int m = agent->ActiveModule() < 0 ? 1 : agent->ActiveModule();
        if (agent->Gates().empty() || t == 0) {
          EXPECT_EQ(a, solver::GreedyAction(sys->modules[m].Q, JointState(t % 3, 0, kCells.Count()))) << "step " << t;
        }
        held = a;
      } else {
        EXPECT_EQ(a, held) << "step " << t << ": the action changed between decision steps";
      }
    }
  }
}

TEST(DecisionSteps, OneIsADecisionEveryStep) {
  // k = 1: the greedy action changes with the ball's cell every step, as before decision_steps existed.
  const auto sys = System();
  for (auto& agent : EveryKind(sys, 1)) {
    Rng rng(1);
    agent->Reset(At(0));
    for (int t = 0; t < 7; ++t) {
      const int a = agent->Act(At(t), rng);
      if (!agent->Gates().empty() && t > 0) continue;  // gated: the module may change; checked below
      const int m = agent->ActiveModule() < 0 ? 1 : agent->ActiveModule();
      EXPECT_EQ(a, solver::GreedyAction(sys->modules[m].Q, JointState(t % 3, 0, kCells.Count()))) << "step " << t;
    }
  }
  // The paper's gated agent at k = 1: at every step the selected module's greedy action.
  ModuleAgent gated(sys, AgentKind::kMultiModule, Acting(1));
  Rng rng(1);
  gated.Reset(At(0));
  for (int t = 0; t < 7; ++t) {
    const int a = gated.Act(At(t), rng);
    EXPECT_EQ(a, solver::GreedyAction(sys->modules[gated.ActiveModule()].Q, JointState(t % 3, 0, kCells.Count())));
  }
}

TEST(DecisionSteps, TheGateObservesEveryStepWithTheExecutedAction) {
  // Eq. 3 by hand: log g_i = sum over the observed steps of lambda p_i - logsumexp_j lambda p_j,
  // with p_i = module i's probability of the opponent staying in cell 0 under the action executed
  // at the previous step (held, not re-decided). Checked after every step, decision or not.
  constexpr int k = 4;
  const auto sys = System();
  const double lambda = Acting(k).gate.lambda;
  ModuleAgent agent(sys, AgentKind::kMultiModule, Acting(k));
  Rng rng(1);
  agent.Reset(At(0));
  double log_g[2] = {0.0, 0.0};
  int previous = agent.Act(At(0), rng);
  int observed = 0;
  for (int t = 1; t < 11; ++t) {
    double p[2];
    for (int i = 0; i < 2; ++i) p[i] = sys->modules[i].opponent->Prob(0, previous, 0);
    const double lse = std::log(std::exp(lambda * p[0]) + std::exp(lambda * p[1]));
    for (int i = 0; i < 2; ++i) log_g[i] += lambda * p[i] - lse;
    previous = agent.Act(At(t), rng);
    ++observed;
    ASSERT_EQ(agent.Gates().size(), 2u);
    const double g0 = 1.0 / (1.0 + std::exp(log_g[1] - log_g[0]));
    EXPECT_NEAR(agent.Gates()[0], g0, 1e-12) << "step " << t;
  }
  EXPECT_EQ(observed, 10);
  // The gates moved away from even: the evidence of the held steps counted.
  EXPECT_GT(std::abs(agent.Gates()[0] - 0.5), 0.1);
}

TEST(DecisionSteps, ShuffledAgentAdvancesRunsEveryStepAndHoldsActions) {
  constexpr int k = 3;
  const auto runs = std::make_shared<const std::vector<ModuleRun>>(std::vector<ModuleRun>{{0, 1}, {1, 2}});
  ShuffledModuleAgent every(System(), runs, 1), held(System(), runs, k);
  Rng rng_every(7), rng_held(7);
  every.Reset(At(0));
  held.Reset(At(0));
  int decided = -1;
  bool changed_within_hold = false;
  for (int t = 0; t < 30; ++t) {
    const int a1 = every.Act(At(t), rng_every);
    const int ak = held.Act(At(t), rng_held);
    EXPECT_EQ(held.ActiveModule(), every.ActiveModule()) << "step " << t << ": the runs advance every step";
    if (t % k == 0) {
      EXPECT_EQ(ak, a1) << "step " << t;
      decided = ak;
    } else {
      EXPECT_EQ(ak, decided) << "step " << t;
      changed_within_hold |= a1 != decided;
    }
  }
  EXPECT_TRUE(changed_within_hold);  // the test would notice an agent that re-decided
}

TEST(DecisionSteps, ZeroIsRejected) {
  const auto sys = System();
  EXPECT_THROW((ModuleAgent{sys, AgentKind::kFixed, Acting(0), 0}), std::invalid_argument);
  const auto runs = std::make_shared<const std::vector<ModuleRun>>(std::vector<ModuleRun>{{0, 1}});
  EXPECT_THROW((ShuffledModuleAgent{sys, runs, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
