// Statistics for success rates, on Boost.Math distributions:
//   Wilson score interval for one proportion;
//   Fisher's exact test (two-sided, as R's fisher.test: tables no more likely than the observed);
//   McNemar's exact test on paired outcomes (binomial on the discordant pairs);
//   Newcombe's hybrid score interval (method 10, 1998) for a difference of paired proportions.
#pragma once

namespace mmrl::reports {

/// A two-sided interval.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// Wilson score interval of k successes in n trials at `confidence` (e.g. 0.95). n >= 1.
Interval Wilson(long k, long n, double confidence = 0.95);

/// Two-sided Fisher exact p for k1/n1 against k2/n2 (unpaired 2x2 table).
double FisherExactTwoSided(long k1, long n1, long k2, long n2);

/// Paired outcomes of agents A and B on the same trials.
struct PairedCounts {
  long both = 0;    ///< A and B succeed
  long a_only = 0;  ///< A succeeds, B fails
  long b_only = 0;  ///< B succeeds, A fails
  long neither = 0;
  long N() const { return both + a_only + b_only + neither; }
};

/// Exact two-sided McNemar p: 2 * P(X <= min(b, c)), X ~ Binomial(b + c, 1/2), capped at 1.
double McNemarExact(const PairedCounts& c);

/// Newcombe's interval for p_A - p_B with paired data. N >= 1.
Interval NewcombePairedDifference(const PairedCounts& c, double confidence = 0.95);

}  // namespace mmrl::reports
