#include "core/gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/rng.h"

namespace mmrl::core {
namespace {

// Two modules, T = 3, lambda = 2, by hand:
//   step 1: p = (0.9, 0.1): softmax of (1.8, 0.2) = (e^1.6 / (e^1.6 + 1), 1 / (e^1.6 + 1))
//   step 2: p = (0.2, 0.8): softmax of (0.4, 1.6)
//   step 3: p = (0.5, 0.5): (1/2, 1/2)
//   step 4: p = (0.1, 0.9): the first step leaves the window.
double Sm(double x, double y) { return std::exp(x) / (std::exp(x) + std::exp(y)); }

TEST(Gate, MatchesAHandComputedCase) {
  SoftmaxProductGate gate(2, GateConfig{.lambda = 2.0, .window = 3});
  const double steps[4][2] = {{0.9, 0.1}, {0.2, 0.8}, {0.5, 0.5}, {0.1, 0.9}};
  gate.Observe(steps[0]);
  gate.Observe(steps[1]);
  gate.Observe(steps[2]);
  const double g0 = Sm(1.8, 0.2) * Sm(0.4, 1.6) * 0.5;
  const double g1 = Sm(0.2, 1.8) * Sm(1.6, 0.4) * 0.5;
  EXPECT_NEAR(std::exp(gate.LogSignals()[0]), g0, 1e-12);
  EXPECT_NEAR(std::exp(gate.LogSignals()[1]), g1, 1e-12);
  EXPECT_EQ(gate.Selected(), g0 > g1 ? 0 : 1);
  EXPECT_NEAR(gate.Normalised()[0], g0 / (g0 + g1), 1e-12);

  gate.Observe(steps[3]);
  const double h0 = Sm(0.4, 1.6) * 0.5 * Sm(0.2, 1.8);
  const double h1 = Sm(1.6, 0.4) * 0.5 * Sm(1.8, 0.2);
  EXPECT_NEAR(std::exp(gate.LogSignals()[0]), h0, 1e-12);
  EXPECT_NEAR(std::exp(gate.LogSignals()[1]), h1, 1e-12);
  EXPECT_EQ(gate.Selected(), 1);
}

TEST(Gate, TiesGoToTheLowestModuleAndResetForgets) {
  SoftmaxProductGate gate(3, GateConfig{.lambda = 5.0, .window = 4});
  EXPECT_EQ(gate.Selected(), 0);  // no evidence yet
  const double equal[3] = {0.3, 0.3, 0.3};
  gate.Observe(equal);
  EXPECT_EQ(gate.Selected(), 0);
  const double third[3] = {0.1, 0.2, 0.9};
  gate.Observe(third);
  EXPECT_EQ(gate.Selected(), 2);
  gate.Reset();
  EXPECT_EQ(gate.Selected(), 0);
}

TEST(Gate, LongWindowsDoNotUnderflow) {
  SoftmaxProductGate gate(2, GateConfig{.lambda = 50.0, .window = 2000});
  const double p[2] = {0.0, 1.0};
  for (int i = 0; i < 3000; ++i) gate.Observe(p);
  EXPECT_TRUE(std::isfinite(gate.LogSignals()[0]));
  EXPECT_EQ(gate.Selected(), 1);
  EXPECT_NEAR(gate.Normalised()[1], 1.0, 1e-12);
}

// What the lambda x T sweep found: under eq. 3 the per-step normaliser logsumexp_j(lambda p_j) is
// the same for every module, so log g_i = lambda sum_t p_i^t - const and the module that acts,
// argmax_i g_i, is argmax_i sum_t p_i^t for every lambda > 0. Lambda only changes the gate values.
TEST(Gate, LambdaNeverChangesWhichModuleActs) {
  core::Rng rng(11);
  GateConfig low, high;
  low.lambda = 0.5;
  high.lambda = 500.0;
  low.window = high.window = 7;
  SoftmaxProductGate a(3, low), b(3, high);
  double entropy_a = 0, entropy_b = 0;
  for (int t = 0; t < 2000; ++t) {
    const std::vector<double> p = {rng.Uniform(), rng.Uniform(), rng.Uniform()};
    a.Observe(p);
    b.Observe(p);
    ASSERT_EQ(a.Selected(), b.Selected()) << "step " << t;
    for (double g : a.Normalised()) entropy_a -= g > 0 ? g * std::log(g) : 0;
    for (double g : b.Normalised()) entropy_b -= g > 0 ? g * std::log(g) : 0;
  }
  EXPECT_GT(entropy_a, 2 * entropy_b) << "but the gate values do depend on lambda";
}

TEST(GateConfig, RefusesBadValues) {
  EXPECT_THROW(SoftmaxProductGate(2, GateConfig{.lambda = 0.0, .window = 3}), std::invalid_argument);
  EXPECT_THROW(SoftmaxProductGate(2, GateConfig{.lambda = 1.0, .window = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core

#include "core/learned_agents.h"

namespace mmrl::core {
namespace {

// Defect 8: settings are checked before anything is sized, so the message names the setting.
TEST(GateConfig, BadWindowIsNamedNotALengthError) {
  try {
    SoftmaxProductGate gate(3, GateConfig{.lambda = 1.0, .window = -5});
    FAIL() << "accepted window -5";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.Parameters().front(), "window");
    EXPECT_NE(std::string(e.what()).find("expected an integer in [1, 100000]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SoftmaxProductGate(0, GateConfig{}), std::invalid_argument);
}

TEST(GateRegistry, BuildsRegisteredGatesAndRefusesOthers) {
  GateConfig c;
  EXPECT_TRUE(IsKnownGate("softmax-product"));
  EXPECT_EQ(MakeGate(4, c)->Modules(), 4);
  c.kind = "majority-vote";
  EXPECT_THROW(MakeGate(4, c), ParameterError);
}

// Every registered gate has its row in docs/gates.md (the test that fails when a gate is added
// without one) and is named in the help of gate.kind, which is built from the same rows.
TEST(GateRegistry, EveryRegisteredGateIsInTheHelpAndTheDocs) {
  std::ifstream in(std::string(MMRL_SOURCE_DIR) + "/docs/gates.md");
  ASSERT_TRUE(in) << "docs/gates.md is missing";
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string help = GateKindDoc();
  const auto gates = RegisteredGates();
  ASSERT_GE(gates.size(), 4u);
  for (const auto& [name, doc] : gates) {
    EXPECT_TRUE(IsKnownGate(name)) << name;
    EXPECT_NE(page.find("| `" + name + "` |"), std::string::npos) << "docs/gates.md has no row for gate " << name;
    EXPECT_NE(help.find(name + ": " + doc), std::string::npos) << "gate.kind's help lacks " << name;
    EXPECT_NE(KnownGateNames().find(name), std::string::npos) << name;
  }
}

TEST(ModuleAgent, NoModulesIsReportedAsSuch) {
  auto empty = std::make_shared<LearnedSystem>();
  empty->modules.clear();
  try {
    ModuleAgent agent(empty, AgentKind::kMultiModule);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the system has no modules"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmrl::core

namespace mmrl::core {
namespace {

TEST(ModuleAgent, OracleActsWithTheModuleOfTheTrueBehaviour) {
  auto sys = std::make_shared<LearnedSystem>();
  sys->cells = CellLayout{1, 1};  // 3 cells per object, 9 joint states
  sys->map = ModuleMap({"still", "moving"}, {0, 1, 1});
  for (int m = 0; m < 2; ++m) {
    PlannedModule p;
    p.name = sys->map.Name(m);
    p.Q = Eigen::MatrixXd::Zero(9, 3);
    p.Q.col(m).setOnes();  // module m's greedy action is m
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[0];
  ModuleAgent oracle(sys, AgentKind::kOracle);
  Observation obs{0, 0, 2};
  Rng rng(1);
  oracle.Reset(obs);
  EXPECT_EQ(oracle.Act(obs, rng), 1);  // behaviour 2 belongs to module 1
  EXPECT_EQ(oracle.ActiveModule(), 1);
  obs.true_behaviour = 0;
  EXPECT_EQ(oracle.Act(obs, rng), 0);
  ModuleAgent fixed(sys, AgentKind::kFixed, {}, 1);
  fixed.Reset(obs);
  EXPECT_EQ(fixed.Act(obs, rng), 1);
}

}  // namespace
}  // namespace mmrl::core
