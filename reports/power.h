// How many trials a comparison of two success rates needs: sample sizes for a given power.
//
// Two independent arms (each agent on its own trials), normal approximation to the pooled z
// test (Fleiss, Levin & Paik, Statistical Methods for Rates and Proportions, 3rd ed., ch. 4; the
// same n as R's power.prop.test with strict = FALSE):
//   n = [z_a sqrt(2 pbar qbar) + z_b sqrt(p1 q1 + p2 q2)]^2 / d^2,   d = p1 - p2, pbar = (p1 + p2)/2,
// and Fleiss's continuity correction (Fleiss, Tytun & Ury 1980, Biometrics 36:343, simplifying
// Casagrande, Pike & Smith 1978), which approximates what Fisher's exact test needs:
//   n' = n/4 (1 + sqrt(1 + 4 / (n |d|)))^2.
// z_a = z(1 - alpha/2) two-sided (z(1 - alpha) one-sided), z_b = z(power).
//
// Paired trials (both agents on the same seeds), McNemar's test: parametrised by the marginal
// rates p1, p2 and the discordant share psi = p10 + p01 (the fraction of trials on which exactly
// one agent succeeds), so p10 - p01 = p1 - p2 = d. Connor (1987, Biometrics 43:207):
//   n = [z_a sqrt(psi) + z_b sqrt(psi - d^2)]^2 / d^2  pairs.
// The fewer the discordant trials (the more the agents agree), the fewer pairs are needed.
#pragma once

namespace mmrl::reports {

/// What a sample size is for.
struct PowerOptions {
  double power = 0.8;     ///< probability of detecting the difference, in (0, 1)
  double alpha = 0.05;    ///< significance level, in (0, 1)
  bool two_sided = true;  ///< a two-sided test (alpha split over both tails)
};

/// Trials per arm for two independent arms (not rounded up), two formulas.
struct TwoArmSize {
  double normal = 0.0;     ///< normal approximation, no continuity correction (R power.prop.test)
  double corrected = 0.0;  ///< with Fleiss's continuity correction (for an exact test)
};

/// Sample size per arm to tell p1 from p2. std::invalid_argument unless p1, p2 in (0, 1),
/// p1 != p2 and power, alpha in (0, 1).
TwoArmSize TrialsPerArm(double p1, double p2, const PowerOptions& options = {});

/// Pairs needed for McNemar's test (Connor's formula, not rounded up) given the marginal rates and
/// the discordant share psi. std::invalid_argument unless p1, p2 in (0, 1), p1 != p2, power and
/// alpha in (0, 1), and psi is possible: |p1 - p2| <= psi <= min(p1 + p2, 2 - p1 - p2).
double PairsForMcNemar(double p1, double p2, double discordant, const PowerOptions& options = {});

/// The exact power of McNemarExact at level alpha (two-sided, p <= alpha rejects) with n pairs
/// whose discordant cells have probabilities p10 (A only) and p01 (B only). O(n).
double McNemarExactPower(long n, double p10, double p01, double alpha = 0.05);

/// The fewest pairs at which the two-sided exact McNemar test reaches options.power (searched
/// upwards from Connor's n; the exact test is conservative, so this is usually a few more).
/// Same preconditions as PairsForMcNemar, and options.two_sided; -1 if not reached by 4 n + 100.
long PairsForExactMcNemar(double p1, double p2, double discordant, const PowerOptions& options = {});

}  // namespace mmrl::reports
