#include "core/learned_agents.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace mmrl::core {
namespace {

const CellLayout kCells{1, 1};  // 3 cells per object, 9 joint states
constexpr int kActions = 3;

// Module 0 would take action 0 (value 1), module 1 action 1; action 2 is worth 0.8 under both,
// so under an even enough belief it is the best action on average though no module picks it.
// Module 0's opponent stays put, module 1's moves 0 -> 1; `ball` mostly goes 0 -> 2.
std::shared_ptr<LearnedSystem> TwoModuleSystem(const ModuleMap& map) {
  auto sys = std::make_shared<LearnedSystem>();
  sys->cells = kCells;
  sys->map = map;
  sys->gate_context = GateContext::UniformDraws(map, 10);
  for (int m = 0; m < 2; ++m) {
    TransitionCounts opp(kCells.Count(), kActions);
    for (int a = 0; a < kActions; ++a) opp.Add(0, a, m == 0 ? 0 : 1, 100);
    PlannedModule p;
    p.name = map.Name(m);
    p.opponent = std::make_shared<const CategoricalModel>(opp, kCells, 0.5);
    p.Q = Eigen::MatrixXd::Zero(9, kActions);
    p.Q.col(m).setOnes();
    p.Q.col(2).setConstant(0.8);
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[0];
  TransitionCounts ball(kCells.Count(), kActions);
  for (int a = 0; a < kActions; ++a) {
    ball.Add(0, a, 2, 10);
    ball.Add(0, a, 1, 1);
  }
  sys->ball = std::make_shared<const CategoricalModel>(ball, kCells, 0.5);
  return sys;
}

const ModuleMap kStillMoving({"still", "moving"}, {0, 1, 1});  // prior (1/3, 2/3) under the filter

TEST(GateAct, QmdpTakesTheBeliefWeightedActionWhereSelectTakesTheModules) {
  const auto sys = TwoModuleSystem(kStillMoving);
  Rng rng(1);
  const Observation start{0, 0, 0};
  ModuleAgent select(sys, AgentKind::kMultiModule, {GateConfig{.kind = "filter", .act = "select"}});
  ModuleAgent qmdp(sys, AgentKind::kMultiModule, {GateConfig{.kind = "filter", .act = "qmdp"}});
  select.Reset(start);
  qmdp.Reset(start);
  // Belief = prior (1/3, 2/3): select follows module 1 (action 1, worth 2/3 on average);
  // QMDP weighs (1/3, 2/3, 0.8) and takes action 2.
  EXPECT_EQ(select.Act(start, rng), 1);
  EXPECT_EQ(qmdp.Act(start, rng), 2);
  EXPECT_EQ(qmdp.ActiveModule(), 1);  // still the most probable module
  ASSERT_EQ(qmdp.Gates().size(), 2u);
  EXPECT_NEAR(qmdp.Gates()[1], 2.0 / 3.0, 1e-12);
  // The opponent moves 0 -> 1: module 1 becomes near certain and QMDP agrees with select.
  const Observation moved{0, 1, 1};
  EXPECT_EQ(qmdp.Act(moved, rng), 1);
  EXPECT_GT(qmdp.Gates()[1], 0.99);
  // A fresh instance keeps the overriding settings.
  const auto fresh = qmdp.Fresh();
  fresh->Reset(start);
  EXPECT_EQ(fresh->Act(start, rng), 2);
}

TEST(GateAct, QmdpWorksWithEveryGateKind) {
  // Under eq. 3 and the likelihood gate all gates start equal: select takes module 0's action 0,
  // QMDP weighs (0.5, 0.5, 0.8) and takes action 2.
  for (const char* kind : {"softmax-product", "likelihood"}) {
    const auto sys = TwoModuleSystem(kStillMoving);
    Rng rng(1);
    const Observation start{0, 0, 0};
    ModuleAgent select(sys, AgentKind::kMultiModule, {GateConfig{.kind = kind}});
    ModuleAgent qmdp(sys, AgentKind::kMultiModule, {GateConfig{.kind = kind, .act = "qmdp"}});
    select.Reset(start);
    qmdp.Reset(start);
    EXPECT_EQ(select.Act(start, rng), 0) << kind;
    EXPECT_EQ(qmdp.Act(start, rng), 2) << kind;
  }
}

// The gates the softmax-product agent reports after one transition fed p = (p0, p1).
double FirstGate(double lambda, double p0, double p1) {
  return std::exp(lambda * p0) / (std::exp(lambda * p0) + std::exp(lambda * p1));
}

TEST(GateSignal, JointMultipliesByTheBallsProbability) {
  const GateConfig opponent{.lambda = 5.0, .window = 4};
  GateConfig joint = opponent;
  joint.signal = "joint";
  const auto sys = TwoModuleSystem(ModuleMap::OnePerBehaviour({"still", "moving"}));
  Rng rng(1);
  const Observation start{0, 0, 0};
  const Observation next{1, 1, 1};  // ball 0 -> 1 (unlikely), opponent 0 -> 1
  ModuleAgent a(sys, AgentKind::kMultiModule, {opponent});
  ModuleAgent b(sys, AgentKind::kMultiModule, {joint});
  a.Reset(start);
  b.Reset(start);
  const int action = a.Act(start, rng);
  ASSERT_EQ(b.Act(start, rng), action);
  a.Act(next, rng);
  b.Act(next, rng);
  const double pb = sys->ball->Prob(0, action, 1);
  const double p0 = sys->modules[0].opponent->Prob(0, action, 1), p1 = sys->modules[1].opponent->Prob(0, action, 1);
  ASSERT_LT(pb, 0.2);
  EXPECT_NEAR(a.Gates()[0], FirstGate(5.0, p0, p1), 1e-12);
  EXPECT_NEAR(b.Gates()[0], FirstGate(5.0, pb * p0, pb * p1), 1e-12);
  EXPECT_GT(std::abs(a.Gates()[0] - b.Gates()[0]), 0.05);  // eq. 3 is not scale-free

  // The filter's posterior does not see the shared factor.
  GateConfig filter_joint{.kind = "filter", .signal = "joint"};
  ModuleAgent f(sys, AgentKind::kMultiModule, {filter_joint});
  f.Reset(start);
  f.Act(start, rng);
  f.Act(next, rng);
  EXPECT_NEAR(f.Gates()[1], p1 / (p0 + p1), 1e-12);
}

TEST(GateSignal, JointNeedsTheBallModel) {
  auto sys = TwoModuleSystem(kStillMoving);
  sys->ball.reset();
  EXPECT_NO_THROW((ModuleAgent{sys, AgentKind::kMultiModule}));
  try {
    ModuleAgent agent(sys, AgentKind::kMultiModule, {GateConfig{.signal = "joint"}});
    FAIL() << "joint signal built without a ball model";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ball model"), std::string::npos) << e.what();
  }
}

TEST(GateConfig, UnknownActOrSignalIsNamed) {
  const auto sys = TwoModuleSystem(kStillMoving);
  for (const auto& [key, config] :
       {std::pair{"act", GateConfig{.act = "vote"}}, std::pair{"signal", GateConfig{.signal = "ball"}}}) {
    try {
      ModuleAgent agent(sys, AgentKind::kMultiModule, {config});
      FAIL() << key << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.Parameters().front(), key);
    }
  }
}

}  // namespace
}  // namespace mmrl::core
