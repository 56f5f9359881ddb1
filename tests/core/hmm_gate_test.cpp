#include "core/hmm_gate.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace mmrl::core {
namespace {

GateConfig Hmm(int window) { return GateConfig{.kind = "hmm", .window = window}; }

TEST(HmmGate, PredictsWithTheHazardThenWeighsByTheModels) {
  // Two modules, uniform prior, T = 4 (h = 0.25). By hand:
  //   1: predict (0.5, 0.5); p = (0.8, 0.2) -> (0.4, 0.1) / 0.5 = (0.8, 0.2)
  //   2: predict 0.75 (0.8, 0.2) + 0.25 (0.5, 0.5) = (0.725, 0.275); p = (0.8, 0.2)
  //      -> (0.58, 0.055) / 0.635
  HmmGate gate(2, Hmm(4), GateContext{});
  EXPECT_DOUBLE_EQ(gate.Hazard(), 0.25);
  EXPECT_DOUBLE_EQ(gate.Belief()[0], 0.5);
  gate.Observe(std::array<double, 2>{0.8, 0.2});
  EXPECT_NEAR(gate.Belief()[0], 0.8, 1e-15);
  gate.Observe(std::array<double, 2>{0.8, 0.2});
  EXPECT_NEAR(gate.Belief()[0], 0.58 / 0.635, 1e-15);
  EXPECT_NEAR(gate.Belief()[1], 0.055 / 0.635, 1e-15);
  EXPECT_EQ(gate.Selected(), 0);
  std::vector<double> g;
  gate.NormalisedInto(g);
  EXPECT_NEAR(g[0] + g[1], 1.0, 1e-15);
  // A switch lands by the prior: prior (0.5, 0.3, 0.2), T = 2 (h = 0.5), from b = prior an
  // observation p = (0, 1, 0) gives b = (0, 1, 0); the next prediction is 0.5 b + 0.5 prior.
  HmmGate three(3, Hmm(2), GateContext{.switch_steps = 0, .prior = {5, 3, 2}});
  three.Observe(std::array<double, 3>{0.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(three.Belief()[1], 1.0);
  three.Observe(std::array<double, 3>{1.0, 1.0, 1.0});  // uninformative: the prediction itself
  EXPECT_NEAR(three.Belief()[0], 0.25, 1e-15);
  EXPECT_NEAR(three.Belief()[1], 0.65, 1e-15);
  EXPECT_NEAR(three.Belief()[2], 0.10, 1e-15);
}

// Not told the period, it follows a switch anyway, at a speed set by T: 60 steps of evidence for
// module 0 (likelihood ratio 2 each), then steps for module 1. The hazard floors the losing
// module's belief at about h / 2, so the log-odds never exceed about log(2 / h) and the hand-over
// takes about log2(2 / h) steps: ~4 at T = 10, ~11 at T = 1000, ~18 at T = 100000 (with no hazard
// at all it would take 60). Reset forgets; an impossible observation keeps the prediction.
TEST(HmmGate, FollowsASwitchAtASpeedSetByTheHazard) {
  const auto steps_to_switch = [](int window) {
    HmmGate gate(2, Hmm(window), GateContext{});
    for (int t = 0; t < 60; ++t) gate.Observe(std::array<double, 2>{0.6, 0.3});
    EXPECT_EQ(gate.Selected(), 0);
    for (int t = 1; t <= 1000; ++t) {
      gate.Observe(std::array<double, 2>{0.3, 0.6});
      if (gate.Selected() == 1) return t;
    }
    return 1001;
  };
  const int fast = steps_to_switch(10), mid = steps_to_switch(1000), slow = steps_to_switch(100000);
  EXPECT_LE(fast, 5);
  EXPECT_NEAR(mid, std::log2(2.0 * 1000), 2.0);
  EXPECT_NEAR(slow, std::log2(2.0 * 100000), 2.0);
  EXPECT_LT(fast, mid);
  EXPECT_LT(mid, slow);

  HmmGate gate(2, Hmm(10), GateContext{});
  gate.Observe(std::array<double, 2>{0.9, 0.1});
  const double before = gate.Belief()[0];
  gate.Observe(std::array<double, 2>{0.0, 0.0});  // every module calls it impossible
  EXPECT_NEAR(gate.Belief()[0], 0.9 * before + 0.1 * 0.5, 1e-15);
  gate.Reset();
  EXPECT_DOUBLE_EQ(gate.Belief()[0], 0.5);
}

// A hold of k frames predicts k times and weighs by the hold's product; one frame is one Observe.
TEST(HmmGate, AHoldIsKPredictionsAndOneUpdate) {
  HmmGate one(2, Hmm(5), GateContext{}), held(2, Hmm(5), GateContext{});
  one.Observe(std::array<double, 2>{0.7, 0.2});
  held.ObserveHeld(std::array<double, 2>{std::log(0.7), std::log(0.2)}, 1);
  EXPECT_NEAR(held.Belief()[0], one.Belief()[0], 1e-14);
  // Three frames: stay = 0.8^3 = 0.512; from b = (0.5, 0.5) the prediction is (0.5, 0.5), then
  // (0.7^3, 0.2^3) normalised. Log-probabilities far below the double range still work.
  HmmGate three(2, Hmm(5), GateContext{});
  three.ObserveHeld(std::array<double, 2>{3 * std::log(0.7), 3 * std::log(0.2)}, 3);
  EXPECT_NEAR(three.Belief()[0], 0.343 / (0.343 + 0.008), 1e-14);
  HmmGate tiny(2, Hmm(5), GateContext{});
  tiny.ObserveHeld(std::array<double, 2>{-2000.0, -2001.0}, 200);
  EXPECT_NEAR(tiny.Belief()[0], 1.0 / (1.0 + std::exp(-1.0)), 1e-14);
  tiny.ObserveHeld(std::array<double, 2>{-INFINITY, -INFINITY}, 2);  // impossible: prediction
  EXPECT_TRUE(std::isfinite(tiny.Belief()[0]));
  EXPECT_THROW(tiny.ObserveHeld(std::array<double, 2>{0.0, 0.0}, 0), std::invalid_argument);
}

TEST(HmmGate, RefusesBadPriorsAndSizes) {
  EXPECT_THROW(HmmGate(2, Hmm(5), GateContext{.switch_steps = 0, .prior = {1, 2, 3}}), std::invalid_argument);
  EXPECT_THROW(HmmGate(2, Hmm(5), GateContext{.switch_steps = 0, .prior = {0, 0}}), std::invalid_argument);
  EXPECT_THROW(HmmGate(2, Hmm(5), GateContext{.switch_steps = 0, .prior = {-1, 2}}), std::invalid_argument);
  EXPECT_THROW(HmmGate(0, Hmm(5), GateContext{}), std::invalid_argument);
  HmmGate gate(2, Hmm(5), GateContext{});
  EXPECT_THROW(gate.Observe(std::array<double, 3>{0.1, 0.2, 0.3}), std::invalid_argument);
  EXPECT_TRUE(MakeGate(3, Hmm(30)) != nullptr);
}

}  // namespace
}  // namespace mmrl::core
