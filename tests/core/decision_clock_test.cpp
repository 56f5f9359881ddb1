// Decisions at state changes (core/decision_clock.h): when the clock decides, that every learned
// agent holds its action until the observed state changes or the cap passes, and that the gates
// score one transition per hold with the product of its steps' probabilities.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/baseline_agents.h"
#include "core/filter_gate.h"
#include "core/learned_agents.h"
#include "core/likelihood_gate.h"
#include "core/shuffled_agent.h"
#include "solver/value_iteration.h"

namespace mmrl::core {
namespace {

Observation At(int ball, int opp, int heading = 0) {
  Observation o;
  o.ball_cell = ball;
  o.opp_cell = opp;
  o.heading = heading;
  o.true_behaviour = 1;
  return o;
}

TEST(DecisionClock, DecidesWhenAnyFactorChangesOrTheCapPasses) {
  DecisionClock clock({.every = 1, .max_hold = 3});
  clock.Reset();
  EXPECT_TRUE(clock.Decide(At(0, 0)));  // the episode's first step
  EXPECT_FALSE(clock.Decide(At(0, 0)));
  EXPECT_EQ(clock.Held(), 2);
  EXPECT_TRUE(clock.Decide(At(1, 0)));     // ball cell
  EXPECT_TRUE(clock.Decide(At(1, 2)));     // opponent cell
  EXPECT_TRUE(clock.Decide(At(1, 2, 1)));  // heading sector
  EXPECT_FALSE(clock.Decide(At(1, 2, 1)));
  EXPECT_FALSE(clock.Decide(At(1, 2, 1)));
  EXPECT_TRUE(clock.Decide(At(1, 2, 1)));  // held 3 steps: the cap
  EXPECT_FALSE(clock.Decide(At(1, 2, 1)));
  clock.Reset();
  EXPECT_TRUE(clock.Decide(At(1, 2, 1)));  // a new episode decides at once

  DecisionClock every({.every = 2, .max_hold = 0});  // the fixed rule ignores the state
  every.Reset();
  const bool expected[] = {true, false, true, false, true};
  for (int t = 0; t < 5; ++t) EXPECT_EQ(every.Decide(At(t, t)), expected[t]) << "step " << t;
}

TEST(DecisionClock, RandomExplorationHoldsUntilTheStateChanges) {
  RandomAgent agent(50, DecisionRule{.every = 1, .max_hold = 4});
  Rng rng(3);
  agent.Reset(At(0, 0));
  int a = agent.Act(At(0, 0), rng), changes = 0;
  for (int t = 1; t < 4; ++t) EXPECT_EQ(agent.Act(At(0, 0), rng), a) << "step " << t;
  for (int t = 0; t < 20; ++t) {  // a new heading every step: a new draw every step (50 actions: repeats are rare)
    const int b = agent.Act(At(0, 0, t % 2 == 0 ? 1 : 0), rng);
    changes += b != a;
    a = b;
  }
  EXPECT_GE(changes, 17);
}

// Two modules over 3 cells per object (CellLayout{1, 1}); module m's opponent, from cell 0 under
// action a, moves to cell (a + m) % 3, so whether it stays depends on the action held; module m's
// greedy action in state s is (s + m) % 3.
constexpr int kActions = 3;
const CellLayout kCells{1, 1};

std::shared_ptr<LearnedSystem> System(int cap) {
  auto sys = std::make_shared<LearnedSystem>();
  sys->cells = kCells;
  sys->map = ModuleMap::OnePerBehaviour({"zero", "one"});
  sys->gate_context = GateContext::UniformDraws(sys->map, 0);
  sys->max_hold = cap;
  for (int m = 0; m < 2; ++m) {
    TransitionCounts opp(kCells.Count(), kActions);
    for (int a = 0; a < kActions; ++a) opp.Add(0, a, (a + m) % 3, 100);
    PlannedModule p;
    p.name = sys->map.Name(m);
    p.opponent = std::make_shared<const CategoricalModel>(opp, kCells, 0.5);
    p.Q = Eigen::MatrixXd::Zero(kCells.States(), kActions);
    for (int s = 0; s < kCells.States(); ++s) p.Q(s, (s + m) % 3) = 1.0;
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[1];
  return sys;
}

// The ball's cell at step t: 0 0 0 1 1 2 2 2 2 2 2 0 ... (holds of 3, 2 and 6 steps); opponent in 0.
int BallAt(int t) { return t < 3 ? 0 : t < 5 ? 1 : t < 11 ? 2 : 0; }

TEST(DecisionsAtChanges, TheShuffledControlHoldsUntilTheStateChangesOrTheCap) {
  // Its replayed module runs (1 and 2 steps) change the module inside every hold, so deciding
  // every step would change the action. (The gated agents' holds are checked by the gate tests
  // below and the oracle's by the next test. A fixed or one-module agent acts greedily on one Q, so
  // in an unchanged state it repeats its action whether it holds or not: holding changes only its
  // plan, the semi-MDP of tests/solver/held_actions_test.cpp.)
  constexpr int cap = 4;
  const auto sys = System(cap);
  const auto runs = std::make_shared<const std::vector<ModuleRun>>(std::vector<ModuleRun>{{0, 1}, {1, 2}});
  ShuffledModuleAgent agent(sys, runs);
  Rng rng(1);
  agent.Reset(At(0, 0));
  DecisionClock clock(sys->Decisions(1));
  clock.Reset();
  int held = -1, decisions = 0, modules_seen_in_holds = 0;
  for (int t = 0; t < 16; ++t) {
    const Observation obs = At(BallAt(t), 0);
    const int a = agent.Act(obs, rng);
    if (clock.Decide(obs)) {
      ++decisions;
      held = a;
    } else {
      EXPECT_EQ(a, held) << "step " << t << ": the action changed within a hold";
      modules_seen_in_holds += agent.ActiveModule();
    }
  }
  EXPECT_EQ(decisions, 6);              // steps 0, 3, 5, 9 (cap), 11, 15 (cap)
  EXPECT_GT(modules_seen_in_holds, 0);  // the module did change inside holds
}

TEST(DecisionsAtChanges, TheOracleKeepsItsActionWhenTheBehaviourChangesInsideAHold) {
  // The state stays; the true behaviour changes inside the hold (0 1 0 1, then 1 at the cap).
  // Deciding every step, the oracle would follow it between module 0's and module 1's greedy
  // actions; holding, it keeps the first until the cap (4 steps), then decides for behaviour 1.
  constexpr int cap = 4;
  for (const int rule_cap : {0, cap}) {
    ModuleAgent oracle(System(rule_cap), AgentKind::kOracle);
    Rng rng(1);
    Observation obs = At(0, 0);
    oracle.Reset(obs);
    std::vector<int> actions;
    const int behaviour[] = {0, 1, 0, 1, 1, 1};
    for (int t = 0; t < 6; ++t) {
      obs.true_behaviour = behaviour[t];
      actions.push_back(oracle.Act(obs, rng));
    }
    if (rule_cap == 0) {
      EXPECT_NE(actions[0], actions[1]);  // per step: the behaviour's module decides at once
    } else {
      for (int t = 1; t < cap; ++t) EXPECT_EQ(actions[static_cast<std::size_t>(t)], actions[0]) << "step " << t;
      EXPECT_NE(actions[cap], actions[0]);  // step 4 decides anew, with module 1
    }
  }
}

TEST(DecisionsAtChanges, AHoldEndedByTheCapIsScoredWithAllItsSteps) {
  // The state never changes; cap 3: the likelihood gate sees one hold of 3 steps at step 3, its
  // log-probability the sum of the 3 steps' (the opponent staying in cell 0 under the held action).
  const auto sys = System(3);
  ModuleAgent agent(sys, AgentKind::kMultiModule, {GateConfig{.kind = "likelihood", .window = 50}});
  Rng rng(1);
  agent.Reset(At(0, 0));
  const int a0 = agent.Act(At(0, 0), rng);
  for (int t = 1; t < 3; ++t) {
    EXPECT_EQ(agent.Act(At(0, 0), rng), a0);
    EXPECT_EQ(agent.Gates()[0], 0.5) << "nothing scored inside the hold";
  }
  agent.Act(At(0, 0), rng);  // step 3: the cap ends the hold
  double log_g[2];
  for (int i = 0; i < 2; ++i)
    log_g[i] = 3.0 * std::log(sys->modules[static_cast<std::size_t>(i)].opponent->Prob(0, a0, 0));
  EXPECT_NEAR(agent.Gates()[0], 1.0 / (1.0 + std::exp(log_g[1] - log_g[0])), 1e-12);
  EXPECT_GT(std::abs(agent.Gates()[0] - 0.5), 0.05);
}

TEST(DecisionsAtChanges, TheGateScoresEachHoldWithTheProductOfItsSteps) {
  // Eq. 3 on holds: log g_i = sum over holds of lambda P_i - logsumexp_j lambda P_j, where P_i is the
  // product over the hold's steps of module i's probability of the opponent staying in cell 0
  // under the held action. Between decisions the gates do not move.
  constexpr int cap = 30;
  for (const bool likelihood : {false, true}) {
    const GateConfig gate =
        likelihood ? GateConfig{.kind = "likelihood", .window = 50} : GateConfig{.lambda = 3.0, .window = 50};
    const auto sys = System(cap);
    const double lambda = gate.lambda;
    ModuleAgent agent(sys, AgentKind::kMultiModule, {gate});
    Rng rng(1);
    agent.Reset(At(0, 0));
    double log_g[2] = {0.0, 0.0}, hold[2] = {0.0, 0.0};
    int previous = agent.Act(At(BallAt(0), 0), rng);
    std::vector<double> before(agent.Gates().begin(), agent.Gates().end());
    int holds = 0;
    for (int t = 1; t < 14; ++t) {
      for (int i = 0; i < 2; ++i) hold[i] += std::log(sys->modules[i].opponent->Prob(0, previous, 0));
      const bool ends = BallAt(t) != BallAt(t - 1);
      if (ends) {
        if (likelihood) {
          for (int i = 0; i < 2; ++i) log_g[i] += hold[i];
        } else {
          const double p0 = std::exp(hold[0]), p1 = std::exp(hold[1]);
          const double lse = std::log(std::exp(lambda * p0) + std::exp(lambda * p1));
          log_g[0] += lambda * p0 - lse;
          log_g[1] += lambda * p1 - lse;
        }
        hold[0] = hold[1] = 0.0;
        ++holds;
      }
      previous = agent.Act(At(BallAt(t), 0), rng);
      ASSERT_EQ(agent.Gates().size(), 2u);
      if (ends) {
        EXPECT_NEAR(agent.Gates()[0], 1.0 / (1.0 + std::exp(log_g[1] - log_g[0])), 1e-12) << "step " << t;
      } else {
        EXPECT_EQ(agent.Gates()[0], before[0]) << "step " << t << ": the gate moved within a hold";
      }
      before.assign(agent.Gates().begin(), agent.Gates().end());
    }
    EXPECT_EQ(holds, 3);
    EXPECT_GT(std::abs(agent.Gates()[0] - 0.5), 0.01) << "the holds' evidence counted";
  }
}

TEST(DecisionsAtChanges, TheFilterOnAHoldIsItsStepsUnlessARedrawFallsInside) {
  const GateConfig config{.kind = "filter"};
  const GateContext context{.switch_steps = 6, .prior = {}};
  const std::vector<std::vector<double>> steps = {{0.9, 0.2}, {0.8, 0.3}, {0.7, 0.6}};
  FilterGate per_step(2, config, context), held(2, config, context);
  std::vector<double> log_p(2, 0.0);
  for (const auto& p : steps) {
    per_step.Observe(p);
    for (int i = 0; i < 2; ++i) log_p[static_cast<std::size_t>(i)] += std::log(p[static_cast<std::size_t>(i)]);
  }
  held.ObserveHeld(log_p, 3);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(held.LogBelief()[i], per_step.LogBelief()[i], 1e-12);
  EXPECT_GT(held.Normalised()[0], 0.8);
  held.ObserveHeld(log_p, 4);  // steps 3..6 run over the redraw before step 6: back to the prior
  EXPECT_NEAR(held.Normalised()[0], 0.5, 1e-12);
  EXPECT_THROW(held.ObserveHeld(log_p, 0), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
