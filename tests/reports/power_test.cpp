#include "reports/power.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mmrl::reports {
namespace {

TEST(TrialsPerArm, MatchesRsPowerPropTest) {
  // R: power.prop.test(p1 = .50, p2 = .75, power = .90) -> n = 76.7 (the example of
  // ?power.prop.test; 76.70693 from the closed form it solves, strict = FALSE).
  EXPECT_NEAR(TrialsPerArm(0.5, 0.75, {0.9, 0.05, true}).normal, 76.70693, 1e-4);
  // power.prop.test(p1 = .5, p2 = .61, power = .8) -> n = 319.23, so 320 per arm. By hand:
  // [1.959964 sqrt(0.49395) + 0.841621 sqrt(0.4879)]^2 / 0.11^2 = 1.965361^2 / 0.0121.
  const TwoArmSize s = TrialsPerArm(0.5, 0.61);
  EXPECT_NEAR(s.normal, 319.228, 1e-3);
  // Fleiss's correction: 319.228 / 4 x (1 + sqrt(1 + 4 / (319.228 x 0.11)))^2 = 337.165.
  EXPECT_NEAR(s.corrected, 337.165, 1e-3);
  // Symmetric in the two arms and in success/failure.
  EXPECT_DOUBLE_EQ(TrialsPerArm(0.61, 0.5).normal, s.normal);
  EXPECT_NEAR(TrialsPerArm(0.39, 0.5).normal, s.normal, 1e-9);
}

TEST(TrialsPerArm, OneSidedAndLooserTargetsNeedFewer) {
  const double two = TrialsPerArm(0.5, 0.61).normal;
  EXPECT_LT(TrialsPerArm(0.5, 0.61, {0.8, 0.05, false}).normal, two);
  EXPECT_LT(TrialsPerArm(0.5, 0.61, {0.7, 0.05, true}).normal, two);
  EXPECT_GT(TrialsPerArm(0.5, 0.61, {0.8, 0.01, true}).normal, two);
  // One-sided alpha = 0.05 is two-sided 0.10.
  EXPECT_NEAR(TrialsPerArm(0.5, 0.61, {0.8, 0.05, false}).normal, TrialsPerArm(0.5, 0.61, {0.8, 0.1, true}).normal,
              1e-9);
}

TEST(TrialsPerArm, RefusesImpossibleTargets) {
  EXPECT_THROW(TrialsPerArm(0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(TrialsPerArm(0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(TrialsPerArm(0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(TrialsPerArm(0.5, 0.6, {1.0, 0.05, true}), std::invalid_argument);
  EXPECT_THROW(TrialsPerArm(0.5, 0.6, {0.8, 0.0, true}), std::invalid_argument);
  EXPECT_THROW(TrialsPerArm(0.5, 0.6, {0.8, std::nan(""), true}), std::invalid_argument);
}

TEST(PairsForMcNemar, MatchesConnorAndTheExactPower) {
  // psi = 0.2, d = 0.1: [1.959964 sqrt(0.2) + 0.841621 sqrt(0.19)]^2 / 0.01 = 154.599 -> 155 pairs.
  const double n = PairsForMcNemar(0.6, 0.5, 0.2);
  EXPECT_NEAR(n, 154.599, 1e-3);
  // The exact McNemar test with 155 such pairs (p10 = 0.15, p01 = 0.05) has about that power;
  // being exact (conservative) it falls a little short, and more pairs give more power.
  const double exact = McNemarExactPower(155, 0.15, 0.05);
  EXPECT_GT(exact, 0.75);
  EXPECT_LT(exact, 0.85);
  EXPECT_GT(McNemarExactPower(400, 0.15, 0.05), 0.99);
  // Under the null (p10 = p01) the exact test rejects at most alpha of the time.
  EXPECT_LE(McNemarExactPower(155, 0.1, 0.1), 0.05);
  // The fewest pairs at which the exact test reaches 80%: a little above Connor's 155.
  const long exact_n = PairsForExactMcNemar(0.6, 0.5, 0.2);
  EXPECT_GE(exact_n, 155);
  EXPECT_LT(exact_n, 200);
  EXPECT_GE(McNemarExactPower(exact_n, 0.15, 0.05), 0.8);
  EXPECT_LT(McNemarExactPower(exact_n - 1, 0.15, 0.05), 0.8);
  // Agreement helps: fewer discordant trials, fewer pairs; far fewer than two independent arms.
  EXPECT_LT(PairsForMcNemar(0.6, 0.5, 0.12), n);
  EXPECT_LT(n, TrialsPerArm(0.6, 0.5).normal);
}

TEST(PairsForMcNemar, RefusesAnImpossibleDiscordantShare) {
  EXPECT_THROW(PairsForMcNemar(0.6, 0.5, 0.05), std::invalid_argument);  // below |d| = 0.1
  EXPECT_THROW(PairsForMcNemar(0.1, 0.2, 0.5), std::invalid_argument);   // above p1 + p2 = 0.3
  EXPECT_THROW(PairsForMcNemar(0.9, 0.8, 0.5), std::invalid_argument);   // above 2 - p1 - p2 = 0.3
  EXPECT_NO_THROW(PairsForMcNemar(0.6, 0.5, 0.1));                       // every discordant pair one way
  EXPECT_THROW(McNemarExactPower(0, 0.1, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace mmrl::reports
