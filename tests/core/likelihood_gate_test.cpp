#include "core/likelihood_gate.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace mmrl::core {
namespace {

TEST(LikelihoodGate, IsTheSumOfLogsOverTheWindow) {
  LikelihoodGate gate(2, GateConfig{.kind = "likelihood", .window = 3});
  const double steps[4][2] = {{0.9, 0.1}, {0.2, 0.8}, {0.5, 0.25}, {0.1, 0.9}};
  for (int t = 0; t < 3; ++t) gate.Observe(steps[t]);
  EXPECT_NEAR(gate.LogSignals()[0], std::log(0.9 * 0.2 * 0.5), 1e-12);
  EXPECT_NEAR(gate.LogSignals()[1], std::log(0.1 * 0.8 * 0.25), 1e-12);
  EXPECT_EQ(gate.Selected(), 0);  // 0.09 > 0.02
  // Normalised = the likelihood ratio of the window: 0.09 / (0.09 + 0.02).
  EXPECT_NEAR(gate.Normalised()[0], 0.09 / 0.11, 1e-12);

  // The fourth step pushes the first out: 0.2 * 0.5 * 0.1 = 0.01 against 0.8 * 0.25 * 0.9 = 0.18.
  gate.Observe(steps[3]);
  EXPECT_NEAR(gate.LogSignals()[0], std::log(0.01), 1e-12);
  EXPECT_NEAR(gate.LogSignals()[1], std::log(0.18), 1e-12);
  EXPECT_EQ(gate.Selected(), 1);
  EXPECT_NEAR(gate.Normalised()[1], 0.18 / 0.19, 1e-12);
}

TEST(LikelihoodGate, HasNoFreeScale) {
  // lambda does not enter: the same observations under two lambdas give the same gates.
  LikelihoodGate a(2, GateConfig{.kind = "likelihood", .lambda = 1.0, .window = 5});
  LikelihoodGate b(2, GateConfig{.kind = "likelihood", .lambda = 50.0, .window = 5});
  const double p[2] = {0.3, 0.6};
  a.Observe(p);
  b.Observe(p);
  EXPECT_DOUBLE_EQ(a.Normalised()[0], b.Normalised()[0]);
  EXPECT_NEAR(a.Normalised()[0], 1.0 / 3.0, 1e-12);
}

TEST(LikelihoodGate, TiesGoToTheLowestModuleAndResetForgets) {
  LikelihoodGate gate(3, GateConfig{.kind = "likelihood", .window = 4});
  EXPECT_EQ(gate.Selected(), 0);
  EXPECT_NEAR(gate.Normalised()[2], 1.0 / 3.0, 1e-15);
  const double tie[3] = {0.2, 0.4, 0.4};
  gate.Observe(tie);
  EXPECT_EQ(gate.Selected(), 1);  // modules 1 and 2 tie: the lower one
  const double third[3] = {0.1, 0.1, 0.9};
  gate.Observe(third);
  EXPECT_EQ(gate.Selected(), 2);
  gate.Reset();
  EXPECT_EQ(gate.Selected(), 0);
  EXPECT_DOUBLE_EQ(gate.LogSignals()[2], 0.0);
}

TEST(LikelihoodGate, AnImpossibleTransitionLeavesWithItsStep) {
  LikelihoodGate gate(2, GateConfig{.kind = "likelihood", .window = 2});
  const double zero[2] = {0.0, 0.5};
  const double even[2] = {0.5, 0.5};
  const double favour0[2] = {0.9, 0.1};
  gate.Observe(zero);
  gate.Observe(favour0);
  EXPECT_EQ(gate.Selected(), 1);
  EXPECT_EQ(gate.Normalised()[0], 0.0);
  gate.Observe(even);  // the zero leaves the window
  EXPECT_NEAR(gate.LogSignals()[0], std::log(0.9 * 0.5), 1e-12);
  EXPECT_EQ(gate.Selected(), 0);
  // Every module calling every step impossible: uniform, not NaN.
  gate.Observe(std::array<double, 2>{0.0, 0.0});
  gate.Observe(std::array<double, 2>{0.0, 0.0});
  EXPECT_DOUBLE_EQ(gate.Normalised()[0], 0.5);
  EXPECT_EQ(gate.Selected(), 0);
}

TEST(LikelihoodGate, IsRegisteredAndChecksItsSettings) {
  EXPECT_TRUE(IsKnownGate("likelihood"));
  GateConfig c{.kind = "likelihood", .window = 7};
  const auto gate = MakeGate(3, c);
  ASSERT_NE(dynamic_cast<LikelihoodGate*>(gate.get()), nullptr);
  c.window = 0;
  EXPECT_THROW(MakeGate(3, c), ParameterError);
  EXPECT_THROW(LikelihoodGate(0, GateConfig{.kind = "likelihood"}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
