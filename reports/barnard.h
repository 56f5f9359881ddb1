// Barnard's unconditional exact test of two independent proportions k1/n1 against k2/n2.
//
// Only the arm sizes n1, n2 are fixed (Fisher's test also fixes the total successes). Under the
// null both arms succeed with one unknown rate pi (the nuisance parameter), so a table (x1, x2)
// has probability Bin(x1; n1, pi) Bin(x2; n2, pi). Tables are ordered by the pooled score
// (Wald) statistic
//   T(x1, x2) = (x1/n1 - x2/n2) / sqrt(p (1 - p) (1/n1 + 1/n2)),  p = (x1 + x2) / (n1 + n2),
// with T = 0 where x1/n1 = x2/n2 (as scipy.stats.barnard_exact, pooled=True, and R's
// Barnard::barnard.test). The p-value is the largest, over pi in [0, 1], probability of the tables
// at least as extreme as the observed one. Ties (tables whose T equals the observed T up to a
// relative 1e-7, as in FisherExactTwoSided) count as extreme; scipy compares floats exactly and
// can drop a mathematically tied table, so its p can be slightly lower.
//
// Maximising over pi: a grid of 1000 points in (0, 1) plus both ends, then a golden-section
// search on the two grid cells around each of the 8 highest local maxima of the grid. The
// p(pi) curve is a polynomial of degree n1 + n2 whose bumps are about sqrt(pi (1 - pi) / n)
// wide, much wider than the grid step, so the refinement starts next to the true maximum.
//
// Cost: the rejection region is found once, O(n1 n2) statistic evaluations, and stored as runs
// of consecutive x2 per x1; each pi then costs O(n1 + n2) (binomial pmfs, their prefix sums and
// one sum per run). Measured (release, one core of a busy 2-core machine): 0.03-0.05 s at 1000
// trials per arm, 0.06-0.09 s at 2000, 0.2 s at 5000, 0.7 s at 10000. Tables with
// (n1 + 1)(n2 + 1) > kBarnardMaxTables are refused.
#pragma once

namespace mmrl::reports {

/// Which departure from p1 = p2 a test looks for.
enum class Alternative {
  kTwoSided,  ///< p1 != p2: |T| >= |T_obs|
  kLess,      ///< p1 < p2: T <= T_obs
  kGreater,   ///< p1 > p2: T >= T_obs
};

/// Largest table count (n1 + 1)(n2 + 1) BarnardExact accepts (about 10000 per arm).
inline constexpr double kBarnardMaxTables = 1.0e8;

/// The outcome of Barnard's test.
struct BarnardResult {
  double statistic = 0.0;  ///< the observed pooled score statistic T (0 when k1/n1 = k2/n2)
  double p = 1.0;          ///< the p-value: the maximum over pi of P(T as or more extreme)
  double nuisance = 0.5;   ///< the pi at which that maximum was found
};

/// Barnard's unconditional exact test for k1 of n1 against k2 of n2. std::invalid_argument unless
/// n >= 1, 0 <= k <= n for both arms and (n1 + 1)(n2 + 1) <= kBarnardMaxTables.
BarnardResult BarnardExact(long k1, long n1, long k2, long n2, Alternative alternative = Alternative::kTwoSided);

}  // namespace mmrl::reports
