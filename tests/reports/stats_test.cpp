#include "reports/stats.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace mmrl::reports
