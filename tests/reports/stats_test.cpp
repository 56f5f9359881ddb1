#include "reports/stats.h"

#include <gtest/gtest.h>
#include <boost/math/distributions/binomial.hpp>

#include <cmath>
#include <vector>

namespace mmrl::reports {
namespace {

TEST(Wilson, MatchesTheReferenceValue) {
  const Interval i = Wilson(61, 100);
  EXPECT_NEAR(i.lo, 0.512, 5e-4);
  EXPECT_NEAR(i.hi, 0.700, 5e-4);
  const Interval zero = Wilson(0, 2000);
  EXPECT_EQ(zero.lo, 0.0);
  EXPECT_NEAR(zero.hi, 0.00192, 5e-5);  // 3.84 / (2000 + 3.84)
}

TEST(ClopperPearson, MatchesR) {
  // R: binom.test(682, 925) (the example of ?binom.test) -> 95% CI 0.7076683 0.7654066.
  const Interval i = ClopperPearson(682, 925);
  EXPECT_NEAR(i.lo, 0.7076683, 1e-7);
  EXPECT_NEAR(i.hi, 0.7654066, 1e-7);
  // At the bounds the binomial tails are exactly alpha / 2.
  const boost::math::binomial_distribution<double> at_lo(925, i.lo), at_hi(925, i.hi);
  EXPECT_NEAR(boost::math::cdf(boost::math::complement(at_lo, 681.0)), 0.025, 1e-9);
  EXPECT_NEAR(boost::math::cdf(at_hi, 682.0), 0.025, 1e-9);
}

TEST(ClopperPearson, EdgesAreClosedForm) {
  // k = 0: [0, 1 - (alpha/2)^(1/n)]; k = n: [(alpha/2)^(1/n), 1] (R: binom.test(0, 10) -> 0 0.3084971).
  const Interval zero = ClopperPearson(0, 10), all = ClopperPearson(10, 10);
  EXPECT_EQ(zero.lo, 0.0);
  EXPECT_NEAR(zero.hi, 1 - std::pow(0.025, 0.1), 1e-12);
  EXPECT_NEAR(zero.hi, 0.3084971, 1e-7);
  EXPECT_NEAR(all.lo, std::pow(0.025, 0.1), 1e-12);
  EXPECT_EQ(all.hi, 1.0);
  // Wider than Wilson (exact intervals are conservative), and both cover the estimate.
  const Interval cp = ClopperPearson(61, 100), w = Wilson(61, 100);
  EXPECT_LT(cp.lo, w.lo);
  EXPECT_GT(cp.hi, w.hi);
  EXPECT_THROW(ClopperPearson(3, 2), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(1, 2, 1.0), std::invalid_argument);
}

TEST(Fisher, MatchesTheReferenceValue) {
  EXPECT_NEAR(FisherExactTwoSided(61, 100, 50, 100), 0.155, 1e-3);
  EXPECT_NEAR(FisherExactTwoSided(50, 100, 50, 100), 1.0, 1e-12);
  // 3/3 vs 0/3: one table as or more extreme on each side, each with p = 1/20.
  EXPECT_NEAR(FisherExactTwoSided(3, 3, 0, 3), 0.1, 1e-12);
}

TEST(McNemar, IsTheExactBinomialOnDiscordantPairs) {
  // b = 12, c = 3: 2 * P(X <= 3), X ~ Bin(15, 1/2) = 2 * (1 + 15 + 105 + 455) / 32768.
  EXPECT_NEAR(McNemarExact({40, 12, 3, 45}), 2.0 * 576 / 32768, 1e-12);
  EXPECT_EQ(McNemarExact({10, 0, 0, 5}), 1.0);
  EXPECT_EQ(McNemarExact({10, 4, 4, 5}), 1.0);
}

TEST(Newcombe, ReducesToTheUnpairedHybridWhenOutcomesAreUncorrelated) {
  // 25 / 25 / 25 / 25: phi = 0, p_A = p_B = 0.5, so the interval is +-sqrt(2) x the Wilson half-width.
  const PairedCounts c{25, 25, 25, 25};
  const Interval w = Wilson(50, 100);
  const Interval d = NewcombePairedDifference(c);
  EXPECT_NEAR(d.hi, std::sqrt(2.0) * (w.hi - 0.5), 1e-12);
  EXPECT_NEAR(d.lo, -d.hi, 1e-12);
}

TEST(Newcombe, CoversTheEstimateAndNarrowsWithMorePairs) {
  const PairedCounts small{50, 15, 5, 30}, large{500, 150, 50, 300};
  const Interval s = NewcombePairedDifference(small), l = NewcombePairedDifference(large);
  EXPECT_LT(s.lo, 0.10);
  EXPECT_GT(s.hi, 0.10);
  EXPECT_GT(s.lo, 0.0);  // 15 vs 5 discordant pairs of 100 is a clear difference
  EXPECT_LT(l.hi - l.lo, 0.5 * (s.hi - s.lo));
  // Positive correlation between the paired outcomes narrows the interval.
  const Interval uncorrelated = NewcombePairedDifference({25, 25, 15, 35});
  const Interval correlated = NewcombePairedDifference({45, 5, 0, 50});
  EXPECT_LT(correlated.hi - correlated.lo, uncorrelated.hi - uncorrelated.lo);
}

TEST(StudentT, MatchesR) {
  // R: t.test(1:5) -> t = 4.2426, df = 4, p-value = 0.01324, 95% CI 1.036757 4.963243.
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const MeanInterval m = StudentT(x);
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.sd, 1.5811388, 1e-6);
  EXPECT_NEAR(m.ci.lo, 1.036757, 1e-6);
  EXPECT_NEAR(m.ci.hi, 4.963243, 1e-6);
  EXPECT_NEAR(m.p, 0.01324, 1e-5);
  EXPECT_TRUE(m.HasInterval());
}

// TOST: the larger of the two one-sided p's (checked by numerical integration of the t density).
TEST(EquivalenceP, IsTheLargerOneSidedPAndNeedsSpreadAndAMargin) {
  const std::vector<double> x = {1, 2, 3, 4, 5};       // mean 3, se 0.7071, 4 df
  EXPECT_NEAR(EquivalenceP(x, 4.0), 0.1150998, 1e-6);  // P(T < (3 - 4) / se); the other side is 0.00029
  const std::vector<double> small = {0.01, -0.02, 0.015, 0.0, -0.005};  // mean 0, sd 0.0137
  EXPECT_NEAR(EquivalenceP(small, 0.03), 0.0040249, 1e-6);
  EXPECT_GT(EquivalenceP(small, 0.01), 0.05) << "a narrower margin is harder to show";
  EXPECT_TRUE(std::isnan(EquivalenceP(std::vector<double>{0.01}, 0.03))) << "one seed: no test";
  EXPECT_TRUE(std::isnan(EquivalenceP(std::vector<double>{0.01, 0.01}, 0.03))) << "no spread: no test";
  EXPECT_TRUE(std::isnan(EquivalenceP(small, 0.0))) << "no margin: no test";
  // The duality: p < 0.05 exactly when the 90% interval lies inside the margin.
  const MeanInterval m90 = StudentT(small, 0.90);
  const double inside = std::max(-m90.ci.lo, m90.ci.hi);
  EXPECT_LT(EquivalenceP(small, inside * 1.001), 0.05);
  EXPECT_GT(EquivalenceP(small, inside * 0.999), 0.05);
}

TEST(StudentT, OneValueHasNoIntervalAndNoTest) {
  const std::vector<double> x = {0.4};
  const MeanInterval m = StudentT(x);
  EXPECT_FALSE(m.HasInterval());
  EXPECT_TRUE(std::isnan(m.p));
  EXPECT_EQ(m.ci.lo, 0.4);
  EXPECT_THROW(StudentT(std::vector<double>{}), std::invalid_argument);
}

TEST(Holm, StepsDownAndKeepsOrder) {
  // sorted 0.01, 0.03, 0.04 -> 3 x 0.01, max(0.03, 2 x 0.03), max(0.06, 1 x 0.04)
  const std::vector<double> p = {0.01, 0.04, 0.03};
  const std::vector<double> h = Holm(p);
  EXPECT_NEAR(h[0], 0.03, 1e-12);
  EXPECT_NEAR(h[1], 0.06, 1e-12);
  EXPECT_NEAR(h[2], 0.06, 1e-12);
  const std::vector<double> with_nan = {0.2, std::nan(""), 0.6};  // NaN is out of the family of 2
  const std::vector<double> g = Holm(with_nan);
  EXPECT_NEAR(g[0], 0.4, 1e-12);
  EXPECT_TRUE(std::isnan(g[1]));
  EXPECT_NEAR(g[2], 0.6, 1e-12);
  EXPECT_EQ(Holm(std::vector<double>{0.9, 0.8})[0], 1.0) << "capped at 1";
}

TEST(BenjaminiHochberg, StepsUpAndKeepsOrder) {
  // sorted 0.01, 0.03, 0.04 (m = 3): 3/1 x 0.01, 3/2 x 0.03, 3/3 x 0.04 = 0.03, 0.045, 0.04,
  // then the running minimum from the top: 0.03, 0.04, 0.04 (R: p.adjust(c(.01, .04, .03), "BH")).
  const std::vector<double> p = {0.01, 0.04, 0.03};
  const std::vector<double> h = BenjaminiHochberg(p);
  EXPECT_NEAR(h[0], 0.03, 1e-12);
  EXPECT_NEAR(h[1], 0.04, 1e-12);
  EXPECT_NEAR(h[2], 0.04, 1e-12);
  // R: p.adjust(c(.01, .02, .03, .04, .05), "BH") -> 0.05 each.
  const std::vector<double> even = BenjaminiHochberg(std::vector<double>{0.01, 0.02, 0.03, 0.04, 0.05});
  for (double v : even) EXPECT_NEAR(v, 0.05, 1e-12);
  const std::vector<double> with_nan = {0.2, std::nan(""), 0.6};  // family of 2: 0.4, 0.6
  const std::vector<double> g = BenjaminiHochberg(with_nan);
  EXPECT_NEAR(g[0], 0.4, 1e-12);
  EXPECT_TRUE(std::isnan(g[1]));
  EXPECT_NEAR(g[2], 0.6, 1e-12);
  EXPECT_EQ(BenjaminiHochberg(std::vector<double>{0.9, 0.8})[0], 0.9) << "capped by the largest p, never above 1";
  // Never above Holm's adjustment.
  const std::vector<double> holm = Holm(p);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_LE(h[i], holm[i]);
}

TEST(EBenjaminiHochberg, IsBhOnTheReciprocalsAndRejectsByTheERule) {
  // K = 4, alpha = 0.05: e-BH rejects the k largest with e_[k] >= K / (alpha k) = 80 / k: only
  // e = 100 (30 < 40). As levels: BH of 1/e = (0.01, 1/30, 0.5, 1) -> 0.04, 0.0667, 0.667, 1.
  const std::vector<double> e = {100, 30, 2, 0.5};
  const std::vector<double> a = EBenjaminiHochberg(e);
  EXPECT_NEAR(a[0], 0.04, 1e-12);
  EXPECT_NEAR(a[1], 2.0 / 30, 1e-12);
  EXPECT_NEAR(a[2], 2.0 / 3, 1e-12);
  EXPECT_NEAR(a[3], 1.0, 1e-12);
  int rejected = 0;
  for (const double v : a) rejected += v <= 0.05;
  EXPECT_EQ(rejected, 1);
}

TEST(KaplanMeier, HandComputedCurveWithCensoring) {
  // events at 1 and 3 (twice), censored at 2 and 5: S(1) = 4/5, then 3 at risk at t = 3: S = 0.8 x 1/3.
  const std::vector<TimeToEvent> t = {{3, false}, {1, false}, {2, true}, {5, true}, {3, false}};
  const std::vector<SurvivalPoint> s = KaplanMeier(t);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].time, 1);
  EXPECT_NEAR(s[0].survival, 0.8, 1e-12);
  EXPECT_EQ(s[0].at_risk, 5);
  EXPECT_EQ(s[1].time, 3);
  EXPECT_EQ(s[1].at_risk, 3);
  EXPECT_NEAR(s[1].survival, 0.8 / 3, 1e-12);
  EXPECT_EQ(SurvivalQuantile(s, 0.5), 3);
  EXPECT_EQ(SurvivalQuantile(s, 0.9), -1) << "never reaches 0.1";
  EXPECT_NEAR(SurvivalAt(s, 0), 1.0, 1e-12);
  EXPECT_NEAR(SurvivalAt(s, 2), 0.8, 1e-12);
  // An event and a censoring at the same time: the event is counted with the censored one still at risk.
  const std::vector<SurvivalPoint> tie = KaplanMeier(std::vector<TimeToEvent>{{2, true}, {2, false}});
  ASSERT_EQ(tie.size(), 1u);
  EXPECT_NEAR(tie[0].survival, 0.5, 1e-12);
}

}  // namespace
}  // namespace mmrl::reports
