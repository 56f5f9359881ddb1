#include "core/gate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mmrl::core {
namespace {

// Two modules, T = 3, lambda = 2, by hand:
//   step 1: p = (0.9, 0.1): softmax of (1.8, 0.2) = (e^1.6 / (e^1.6 + 1), 1 / (e^1.6 + 1))
//   step 2: p = (0.2, 0.8): softmax of (0.4, 1.6)
//   step 3: p = (0.5, 0.5): (1/2, 1/2)
//   step 4: p = (0.1, 0.9): the first step leaves the window.
double Sm(double x, double y) { return std::exp(x) / (std::exp(x) + std::exp(y)); }

TEST(Gate, MatchesAHandComputedCase) {
  Gate gate(2, GateConfig{2.0, 3});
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
  Gate gate(3, GateConfig{5.0, 4});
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
  Gate gate(2, GateConfig{50.0, 2000});
  const double p[2] = {0.0, 1.0};
  for (int i = 0; i < 3000; ++i) gate.Observe(p);
  EXPECT_TRUE(std::isfinite(gate.LogSignals()[0]));
  EXPECT_EQ(gate.Selected(), 1);
  EXPECT_NEAR(gate.Normalised()[1], 1.0, 1e-12);
}

TEST(GateConfig, RefusesBadValues) {
  EXPECT_THROW(Gate(2, GateConfig{0.0, 3}), std::invalid_argument);
  EXPECT_THROW(Gate(2, GateConfig{1.0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
