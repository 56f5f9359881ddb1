#include "reports/barnard.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mmrl::reports {
namespace {

struct Reference {
  long k1, n1, k2, n2;
  double statistic, p;
};

TEST(Barnard, MatchesRsBarnardPackage) {
  // Two-sided, pooled: R's Barnard::barnard.test with dp = 1e-6, as recorded in scipy's
  // test_hypotests.py (TestBarnardExact.test_precise). scipy's table [[a, b], [c, d]] has the
  // arms in its columns: k1 = a of n1 = a + c, k2 = b of n2 = b + d.
  const Reference cases[] = {
      {43, 53, 40, 79, 3.555406779643, 0.000362832367},    // [[43, 40], [10, 39]]
      {100, 1100, 2, 7, -1.776382925679, 0.135126970878},  // [[100, 2], [1000, 5]]
      {2, 10, 7, 9, -2.518474945157, 0.019210815430},      // [[2, 7], [8, 2]]
      {5, 15, 1, 11, 1.449486150679, 0.156277546306},      // [[5, 1], [10, 10]]
      {5, 25, 15, 35, -1.851640199545, 0.066363501421},    // [[5, 15], [20, 20]]
      {5, 6, 0, 4, 2.581988897472, 0.013671875000},        // [[5, 0], [1, 4]]
      {0, 3, 1, 3, -1.095445115010, 0.509667991877},       // [[0, 1], [3, 2]]
  };
  for (const Reference& c : cases) {
    const BarnardResult r = BarnardExact(c.k1, c.n1, c.k2, c.n2);
    EXPECT_NEAR(r.statistic, c.statistic, 1e-9) << c.k1 << "/" << c.n1 << " vs " << c.k2 << "/" << c.n2;
    EXPECT_NEAR(r.p, c.p, 1e-6 * c.p) << c.k1 << "/" << c.n1 << " vs " << c.k2 << "/" << c.n2;
  }
}

TEST(Barnard, VaccineExampleOfScipy) {
  // scipy's docstring: barnard_exact([[7, 12], [8, 3]], alternative="less") -> statistic -1.894,
  // p 0.03407 (it is 0.034077). The table (3, 8) has exactly the observed statistic (both
  // differ by -1/3 with p(1 - p) = 209/900) but scipy's float comparison drops it; counted as a
  // tie, the maximum is 0.034109 at pi = 0.3366 (brute force in Python over a 1e-5 grid).
  const BarnardResult less = BarnardExact(7, 15, 12, 15, Alternative::kLess);
  EXPECT_NEAR(less.statistic, -1.8943380760602, 1e-9);
  EXPECT_NEAR(less.p, 0.034109, 2e-6);
  EXPECT_NEAR(less.p, 0.03407, 1e-4);
  EXPECT_NEAR(less.nuisance, 0.3366, 1e-3);
  // Two-sided: the mirror tables join the region, and p about doubles (0.068218, brute force in
  // Python); "greater" has the rest of the mass, so its p is large.
  const BarnardResult two = BarnardExact(7, 15, 12, 15);
  EXPECT_NEAR(two.p, 0.068218, 2e-6);
  EXPECT_GT(BarnardExact(7, 15, 12, 15, Alternative::kGreater).p, 0.9);
}

TEST(Barnard, HalfIsTheMaximumForASymmetricCase) {
  // 0/10 vs 5/10: the maximum sits at pi = 1/2, where every table has probability C(10,a) C(10,b) / 2^20,
  // so p is a count of those: 13400 / 2^20 (brute force in Python).
  const BarnardResult r = BarnardExact(0, 10, 5, 10);
  EXPECT_NEAR(r.p, 13400.0 / 1048576.0, 1e-12);
  EXPECT_NEAR(r.nuisance, 0.5, 1e-6);
}

TEST(Barnard, EqualRatesGiveOneAndBadInputThrows) {
  // scipy's edge case [[0, 0], [4, 3]]: no successes at all -> statistic 0, p = 1.
  EXPECT_EQ(BarnardExact(0, 4, 0, 3).p, 1.0);
  EXPECT_EQ(BarnardExact(0, 4, 0, 3).statistic, 0.0);
  EXPECT_EQ(BarnardExact(50, 100, 25, 50).p, 1.0);
  EXPECT_EQ(BarnardExact(4, 4, 3, 3).p, 1.0);
  EXPECT_THROW(BarnardExact(1, 0, 0, 3), std::invalid_argument);
  EXPECT_THROW(BarnardExact(5, 4, 0, 3), std::invalid_argument);
  EXPECT_THROW(BarnardExact(1, 20000, 1, 20000), std::invalid_argument);
}

TEST(Barnard, IsNoLessPowerfulThanFisherHere) {
  // 7/15 vs 12/15 is the textbook case: Fisher's one-sided p = 0.0640 (scipy), Barnard's 0.034.
  EXPECT_LT(BarnardExact(7, 15, 12, 15, Alternative::kLess).p, 0.05);
  // A large study: 500/1000 vs 550/1000 (z = 2.24, normal two-sided p = 0.025); exact p close.
  const BarnardResult big = BarnardExact(500, 1000, 550, 1000);
  EXPECT_GT(big.p, 0.02);
  EXPECT_LT(big.p, 0.03);
}

}  // namespace
}  // namespace mmrl::reports
