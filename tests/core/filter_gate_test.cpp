#include "core/filter_gate.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace mmrl::core {
namespace {

const GateConfig kFilter{.kind = "filter"};

TEST(FilterGate, IsTheExactPosteriorWithinABlock) {
  // Uniform prior, S = 3. By hand:
  //   1: p = (0.8, 0.2)  -> b = (0.8, 0.2)
  //   2: p = (0.5, 0.25) -> b proportional to (0.4, 0.05) = (8/9, 1/9)
  FilterGate gate(2, kFilter, GateContext{.switch_steps = 3, .prior = {}});
  EXPECT_NEAR(gate.Normalised()[0], 0.5, 1e-15);
  gate.Observe(std::array<double, 2>{0.8, 0.2});
  EXPECT_NEAR(gate.Normalised()[0], 0.8, 1e-12);
  EXPECT_NEAR(gate.Normalised()[1], 0.2, 1e-12);
  gate.Observe(std::array<double, 2>{0.5, 0.25});
  EXPECT_NEAR(gate.Normalised()[0], 8.0 / 9.0, 1e-12);
  EXPECT_NEAR(gate.Normalised()[1], 1.0 / 9.0, 1e-12);
  EXPECT_NEAR(std::exp(gate.LogBelief()[1]), 1.0 / 9.0, 1e-12);
  EXPECT_EQ(gate.Selected(), 0);
  // A 3-module case with a non-uniform prior: prior (0.5, 0.3, 0.2), p = (0.1, 0.5, 0.5)
  // -> (0.05, 0.15, 0.1) / 0.3.
  FilterGate three(3, kFilter, GateContext{.switch_steps = 0, .prior = {5, 3, 2}});
  three.Observe(std::array<double, 3>{0.1, 0.5, 0.5});
  const auto b = three.Normalised();
  EXPECT_NEAR(b[0], 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(b[1], 0.5, 1e-12);
  EXPECT_NEAR(b[2], 1.0 / 3.0, 1e-12);
  EXPECT_EQ(three.Selected(), 1);
}

TEST(FilterGate, ResetsToThePriorExactlyAtMultiplesOfS) {
  FilterGate gate(2, kFilter, GateContext{.switch_steps = 3, .prior = {}});
  const std::array<double, 2> p{0.9, 0.3};
  for (int n = 1; n <= 9; ++n) {
    gate.Observe(p);
    const double b0 = gate.Normalised()[0];
    if (n % 3 == 0) {
      EXPECT_DOUBLE_EQ(b0, 0.5) << "after observation " << n;
    } else {
      const int k = n % 3;  // observations since the last redraw
      const double expected = std::pow(0.9, k) / (std::pow(0.9, k) + std::pow(0.3, k));
      EXPECT_NEAR(b0, expected, 1e-12) << "after observation " << n;
    }
  }
  // Reset() restarts the count: two observations, Reset, then the reset comes at the third.
  gate.Reset();
  gate.Observe(p);
  gate.Observe(p);
  gate.Reset();
  gate.Observe(p);
  gate.Observe(p);
  EXPECT_NEAR(gate.Normalised()[0], 0.9, 1e-12);  // 0.81 / (0.81 + 0.09)
  gate.Observe(p);
  EXPECT_DOUBLE_EQ(gate.Normalised()[0], 0.5);
}

TEST(FilterGate, WithoutSwitchingItNeverResetsNorUnderflows) {
  FilterGate gate(2, kFilter, GateContext{.switch_steps = 0, .prior = {}});
  const std::array<double, 2> p{1e-200, 1e-201};
  for (int n = 0; n < 5000; ++n) gate.Observe(p);
  EXPECT_TRUE(std::isfinite(gate.LogBelief()[1]));
  EXPECT_EQ(gate.Selected(), 0);
  EXPECT_NEAR(gate.Normalised()[0], 1.0, 1e-12);
  // An observation every module calls impossible carries no comparison: b is kept.
  FilterGate kept(2, kFilter, GateContext{.switch_steps = 0, .prior = {}});
  kept.Observe(std::array<double, 2>{0.6, 0.2});
  kept.Observe(std::array<double, 2>{0.0, 0.0});
  EXPECT_NEAR(kept.Normalised()[0], 0.75, 1e-12);
}

TEST(FilterGate, PriorIsTheShareOfBehavioursOfEachModule) {
  const ModuleMap map({"still", "moving"}, {0, 1, 1});  // stop -> still; left, right -> moving
  const GateContext c = GateContext::UniformDraws(map, 4);
  EXPECT_EQ(c.switch_steps, 4);
  ASSERT_EQ(c.prior.size(), 2u);
  EXPECT_NEAR(c.prior[0], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(c.prior[1], 2.0 / 3.0, 1e-15);
  const auto gate = MakeGate(2, kFilter, c);
  ASSERT_NE(dynamic_cast<FilterGate*>(gate.get()), nullptr);
  EXPECT_NEAR(gate->Normalised()[1], 2.0 / 3.0, 1e-12);
  EXPECT_EQ(gate->Selected(), 1);
  // Evidence 2:1 for "still" exactly cancels the prior: a tie, to the lower module.
  gate->Observe(std::array<double, 2>{0.4, 0.2});
  EXPECT_NEAR(gate->Normalised()[0], 0.5, 1e-12);
  EXPECT_EQ(gate->Selected(), 0);
  // The prior comes back at the redraw (4th observation), not before.
  for (int n = 2; n <= 3; ++n) gate->Observe(std::array<double, 2>{0.4, 0.2});
  EXPECT_GT(gate->Normalised()[0], 0.7);
  gate->Observe(std::array<double, 2>{0.4, 0.2});
  EXPECT_NEAR(gate->Normalised()[1], 2.0 / 3.0, 1e-12);
  // One module per behaviour: uniform.
  EXPECT_EQ(GateContext::UniformDraws(ModuleMap::OnePerBehaviour({"a", "b", "c"}), 1).prior,
            std::vector<double>(3, 1.0 / 3.0));
}

TEST(FilterGate, RefusesAContextThatDoesNotFit) {
  EXPECT_THROW(FilterGate(3, kFilter, GateContext{.switch_steps = 2, .prior = {0.5, 0.5}}), std::invalid_argument);
  EXPECT_THROW(FilterGate(2, kFilter, GateContext{.switch_steps = 2, .prior = {0.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(FilterGate(2, kFilter, GateContext{.switch_steps = 2, .prior = {-1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(FilterGate(2, kFilter, GateContext{.switch_steps = -1, .prior = {}}), std::invalid_argument);
  EXPECT_THROW(FilterGate(0, kFilter, GateContext{}), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::core
